# Leg Type 1, 3 DoF (paper Fig. 6): a 2-DoF hip (pitch, roll) and a knee. Proportions from the
# authors' Leg00.fbx (reference facts 2.2): thigh 2.605, shank 2.58. Hangs down from the hip.
name: leg_type1
kind: leg
description: Leg Type 1, hip pitch/roll and knee pitch (3 DoF)
reach: 0.5
links:
  - name: thigh
    offset: [0, 0, 0]
    radius: 0.045
    joints:
      - {name: hip_pitch, axis: [0, 1, 0], range: [-90, 90]}
      - {name: hip_roll, axis: [1, 0, 0], range: [-30, 30]}
  - {name: shank, offset: [0, 0, -2.605], radius: 0.04, joints: [{name: knee, axis: [0, 1, 0], range: [-150, 0]}]}
effector: {type: foot, offset: [0, 0, -2.58], size: [0.05]}
actuation: {type: velocity, kv: 40, force_limit: 150, max_velocity: 6.0, gravity_compensation: false}
