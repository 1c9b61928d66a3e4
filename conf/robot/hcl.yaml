# HCL virtual robot (paper 2.3, Fig. 3): the effector alone, free-floating and gravity-compensated,
# driven directly by a 6-D twist (linear velocity in the world frame, angular velocity). Its input
# and output modules are identities.
name: hcl
kind: virtual
description: HCL virtual effector, free-floating, driven by a 6-D twist
links:
  - {name: effector_body, offset: [0, 0, 0], radius: 0.03, joints: [{name: free, type: free}]}
effector: {type: point, offset: [0, 0, 0]}
actuation: {type: velocity, kv: 20, force_limit: 200, max_velocity: 2.5, gravity_compensation: true}
