# Generic-3: three joints of 2 DoF each (paper Fig. 6), 6 revolute DoF. Link proportions from the
# authors' "3 DoF Bartender" boxes (reference facts 2.2: links about 3.27 and 3.17 long), with a
# third, shorter wrist segment. Each 2-DoF joint is two hinges at one link origin.
name: generic3
kind: arm
description: Generic-3, three 2-DoF joints (6 revolute DoF)
reach: 0.9
base: {height: 0.10, radius: 0.10}
links:
  - name: link1
    offset: [0, 0, 0]
    radius: 0.05
    joints:
      - {name: j1_yaw, axis: [0, 0, 1], range: [-170, 170]}
      - {name: j1_pitch, axis: [0, 1, 0], range: [-120, 120]}
  - name: link2
    offset: [0, 0, 3.27]
    radius: 0.045
    joints:
      - {name: j2_pitch, axis: [0, 1, 0], range: [-135, 135]}
      - {name: j2_roll, axis: [1, 0, 0], range: [-90, 90]}
  - name: link3
    offset: [0, 0, 3.17]
    radius: 0.04
    joints:
      - {name: j3_pitch, axis: [0, 1, 0], range: [-120, 120]}
      - {name: j3_roll, axis: [1, 0, 0], range: [-90, 90]}
effector: {type: point, offset: [0, 0, 1.6]}
actuation: {type: velocity, kv: 60, force_limit: 300, max_velocity: 2.5, gravity_compensation: true}
