# A task module (the UNN) trained with the robot's frozen modules, fresh or from init_task_module;
# stored in <run_dir>/modules/<task>_task.unnmod.
name: unn
output_modules: pretrained    # pretrained (modules/pretrained), analytic (DLS), analytic_position (DLS on position only,
                              # spare joints pulled to task.posture; needs command_space=linear), or a folder of <robot>_output.unnmod
init_task_module: null        # a stored task module (.unnmod) to start from, e.g. to co-train it on a second body; null: fresh
command_bound: 1.0            # each command component within this share of the encoding's range (2 m/s, 2 rad/s)
command_space: twist          # twist: 6-D commands; linear: each effector's linear velocity only, angular part zero
observe_turn: true            # the task module reads each effector's orientation encoding; false: unread (round feet)
squeeze_weight: 0.0           # reward per m/s of two effectors' commanded stretch they do not carry out
unrealised_weight: 0.0        # reward per m/s of command the effectors do not carry out (Eq. 15's distance / dt)
tracking_weight: 0.0          # Eq. 15 tracking of the task module's own commands, added to the task reward
alpha: 50.0                   # 1/m
angular_weight: 0.25          # m per radian
