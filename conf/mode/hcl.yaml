# A fresh task module trained on the HCL virtual robot (paper 2.3): identity robot modules.
# Every limb of the task gets the virtual robot named here, whatever `robot` says.
name: hcl
robot: hcl
command_bound: 1.0            # each command component within this share of the encoding's range (2 m/s, 2 rad/s)
command_space: twist          # twist: 6-D commands; linear: each effector's linear velocity only, angular part zero
observe_turn: true            # the task module reads each effector's orientation encoding; false: unread (round feet)
squeeze_weight: 0.0           # reward per m/s of two effectors' commanded stretch they do not carry out
unrealised_weight: 0.0        # reward per m/s of command the effectors do not carry out (Eq. 15's distance / dt)
tracking_weight: 0.0          # Eq. 15 tracking of the task module's own commands, added to the task reward
alpha: 50.0                   # 1/m
angular_weight: 0.25          # m per radian
