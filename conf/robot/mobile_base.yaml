# Holonomic mobile base (Basket-Ball, paper 3.7): planar x/y slides, velocity driven, so the task
# module's base command is a forward and a lateral velocity; arms attach at its mounts.
name: mobile_base
kind: mobile_base
description: holonomic mobile base, forward and lateral velocity
base: {height: 0.35, radius: 0.3}
links:
  - name: chassis
    offset: [0, 0, 0]
    radius: 0.3
    joints:
      - {name: x, type: slide, axis: [1, 0, 0], max_velocity: 1.5}
      - {name: y, type: slide, axis: [0, 1, 0], max_velocity: 1.5}
effector: {type: none}
mounts:
  - {name: left_mount, pos: [0, 0.2, 0.35]}
  - {name: right_mount, pos: [0, -0.2, 0.35]}
actuation: {type: velocity, kv: 400, force_limit: 2000, max_velocity: 1.5, gravity_compensation: false}
