# HCL virtual robot (paper 2.3, Fig. 3): the effector alone, free-floating and gravity-compensated,
# driven directly by a 6-D twist (linear velocity in the world frame, angular velocity). Its input
# and output modules are identities. Gravity compensation holds up the effector alone, not what it
# carries. Holding the dual-arm plank (0.2 kg each) under a zero command, two of them let it sink
# 9.2 cm in a second with a translational gain of 20, 1.1 cm with 200, two Kukas through their DLS
# output modules 1.3 cm (tests/test_plank_tasks.py::test_held_plank_sinks_little_under_a_zero_command).
# The rotation keeps a gain of 20: the body's rotational inertia is tiny, and a stiffer rotation
# diverged under random actions in the plank tasks.
name: hcl
kind: virtual
description: HCL virtual effector, free-floating, driven by a 6-D twist
links:
  - {name: effector_body, offset: [0, 0, 0], radius: 0.03, joints: [{name: free, type: free}]}
effector: {type: point, offset: [0, 0, 0]}
actuation: {type: velocity, kv: 200, angular_kv: 20, force_limit: 200, max_velocity: 2.5, gravity_compensation: true}
