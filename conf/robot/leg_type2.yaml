# Leg Type 2, 4 DoF (paper Fig. 6): a 2-DoF hip (pitch, roll), a knee and an ankle-like third
# fold. Proportions from the authors' "ThreeFoldLeg" Leg01.fbx (reference facts 2.2): segments
# 1.956, 1.394, 3.12. Hangs down from the hip.
name: leg_type2
kind: leg
description: Leg Type 2, hip pitch/roll, knee and ankle pitch (4 DoF)
reach: 0.5
links:
  - name: thigh
    offset: [0, 0, 0]
    radius: 0.045
    joints:
      - {name: hip_pitch, axis: [0, 1, 0], range: [-90, 90]}
      - {name: hip_roll, axis: [1, 0, 0], range: [-30, 30]}
  - {name: shank, offset: [0, 0, -1.956], radius: 0.04, joints: [{name: knee, axis: [0, 1, 0], range: [-150, 0]}]}
  - {name: foot_link, offset: [0, 0, -1.394], radius: 0.035, joints: [{name: ankle, axis: [0, 1, 0], range: [0, 150]}]}
effector: {type: foot, offset: [0, 0, -3.12], size: [0.05]}
actuation: {type: velocity, kv: 40, force_limit: 150, max_velocity: 6.0, gravity_compensation: false}
