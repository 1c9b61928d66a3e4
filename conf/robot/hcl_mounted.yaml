# HCL virtual effector for a robot with a body (paper 2.3; the Basket-Ball HCL, two virtual hands
# on the mobile base): the effector alone, moved relative to the body it is mounted on by three
# slides and a ball joint, so that it rides along with that body (a free joint cannot). Driven by
# a 6-D twist in the mount's frame; its input and output modules are identities.
name: hcl_mounted
kind: virtual
description: HCL virtual effector on a mount, 3 slides and a ball joint, driven by a 6-D twist
links:
  - name: effector_body
    offset: [0, 0, 0]
    radius: 0.03
    joints:
      - {name: x, type: slide, axis: [1, 0, 0]}
      - {name: y, type: slide, axis: [0, 1, 0]}
      - {name: z, type: slide, axis: [0, 0, 1]}
      - {name: rot, type: ball}
effector: {type: point, offset: [0, 0, 0]}
actuation: {type: velocity, kv: 100, force_limit: 200, max_velocity: 2.5, gravity_compensation: true}
