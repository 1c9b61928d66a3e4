# Berkeley-Blue-like arm, 5 revolute DoF (paper Fig. 6). Proportions from the authors' Blue_sk.fbx
# armature (reference facts 2.2): nodes J0..J4_end at heights 0.459, 1.381, 1.480, 2.362, 2.480, 3.213,
# with the lateral offsets -0.108 and -0.145 at J1 and J3; bone frames alternate pitch/roll.
name: berkeley_blue
kind: arm
description: Berkeley-Blue-like arm, 5 revolute DoF, offset shoulder and elbow
reach: 0.9
base: {height: 0.10, radius: 0.10}
links:
  - {name: link0, offset: [0, 0, 0], radius: 0.06, joints: [{name: j0, axis: [0, 0, 1], range: [-170, 170]}]}
  - {name: link1, offset: [-0.108, 0, 0.922], radius: 0.05, joints: [{name: j1, axis: [0, 1, 0], range: [-110, 110]}]}
  - {name: link2, offset: [0.108, 0, 0.099], radius: 0.045, joints: [{name: j2, axis: [0, 0, 1], range: [-170, 170]}]}
  - {name: link3, offset: [-0.145, 0, 0.882], radius: 0.04, joints: [{name: j3, axis: [0, 1, 0], range: [-130, 130]}]}
  - {name: link4, offset: [0.145, 0, 0.118], radius: 0.035, joints: [{name: j4, axis: [0, 0, 1], range: [-170, 170]}]}
effector: {type: point, offset: [0, 0, 0.733]}
actuation: {type: velocity, kv: 60, force_limit: 300, max_velocity: 2.5, gravity_compensation: true}
