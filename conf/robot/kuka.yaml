# KUKA-LWR-like arm, 5 revolute DoF (paper Fig. 6). Proportions from the authors' Kuka_sk.fbx
# armature (reference facts 2.2): collinear joint nodes 0.644, 0.374, 0.367, 0.3815 apart, tip
# 0.37 beyond the last; axes alternate yaw/pitch as on the LWR.
name: kuka
kind: arm
description: KUKA-LWR-like arm, 5 revolute DoF, alternating roll/pitch axes
reach: 0.9
base: {height: 0.10, radius: 0.09}
links:
  - {name: link1, offset: [0, 0, 0], radius: 0.055, joints: [{name: a1, axis: [0, 0, 1], range: [-170, 170]}]}
  - {name: link2, offset: [0, 0, 0.644], radius: 0.05, joints: [{name: a2, axis: [0, 1, 0], range: [-120, 120]}]}
  - {name: link3, offset: [0, 0, 0.374], radius: 0.045, joints: [{name: a3, axis: [0, 0, 1], range: [-170, 170]}]}
  - {name: link4, offset: [0, 0, 0.367], radius: 0.04, joints: [{name: a4, axis: [0, 1, 0], range: [-120, 120]}]}
  - {name: link5, offset: [0, 0, 0.3815], radius: 0.035, joints: [{name: a5, axis: [0, 0, 1], range: [-170, 170]}]}
effector: {type: point, offset: [0, 0, 0.37]}
actuation: {type: velocity, kv: 60, force_limit: 300, max_velocity: 2.5, gravity_compensation: true}
