# Generic-2: Generic-3 less one segment (paper Table 5 note): two joints of 2 DoF, 4 revolute DoF.
name: generic2
kind: arm
description: Generic-2, two 2-DoF joints (4 revolute DoF)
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
effector: {type: point, offset: [0, 0, 3.17]}
actuation: {type: velocity, kv: 60, force_limit: 300, max_velocity: 2.5, gravity_compensation: true}
