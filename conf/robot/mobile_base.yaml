# Holonomic mobile base (Basket-Ball, paper 3.7): planar x/y slides and a yaw hinge, velocity
# driven; arms attach at its mounts.
name: mobile_base
kind: mobile_base
description: holonomic mobile base, planar x/y velocity and yaw rate
base: {height: 0.35, radius: 0.3}
links:
  - name: chassis
    offset: [0, 0, 0]
    radius: 0.3
    joints:
      - {name: x, type: slide, axis: [1, 0, 0], max_velocity: 1.5}
      - {name: y, type: slide, axis: [0, 1, 0], max_velocity: 1.5}
      - {name: yaw, type: hinge, axis: [0, 0, 1], max_velocity: 2.0}
effector: {type: none}
mounts:
  - {name: left_mount, pos: [0, 0.2, 0.35]}
  - {name: right_mount, pos: [0, -0.2, 0.35]}
actuation: {type: velocity, kv: 400, force_limit: 2000, max_velocity: 1.5, gravity_compensation: false}
