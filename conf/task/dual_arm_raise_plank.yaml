# Dual-Arm Raise Plank (unn_rl.envs.tasks.cooperative_plank.DualArmRaisePlank, paper 3.5, Fig. 4e,
# 4.3): two arms on one torso; their suction pads catch the plank only when both touch it. With
# mode=hcl, two HCL virtual effectors take the arms' place. Every key but `name` is an argument.
name: dual_arm_raise_plank
time_limit: 2000              # policy steps, the paper's test limit
reward_weights: {approach: 1.0, carry: 0.05}   # Eq. 9's alpha, beta
goal: [0.5, 0.0, 0.85]        # m, goal of the plank centre
goal_radius: 0.1              # m: the `near_goal` metric (Table 3)
min_goal_distance: 0.05
target_points: {left: [0.0, 0.2, 0.02], right: [0.0, -0.2, 0.02]}
plank_size: [0.05, 0.3, 0.02]
plank_mass: 0.4
support_pos: [0.55, 0.0, 0.27]
support_size: [0.1, 0.35, 0.27]
start_offset: 0.05
start_yaw: 10.0
bases: {left: [0.0, 0.25, 0.1], right: [0.0, -0.25, 0.1]}   # on the torso's top
ready: {left: [0.3, 0.25, 0.8], right: [0.3, -0.25, 0.8]}
pad_size: [0.06, 0.05]
torso_size: [0.1, 0.35, 0.05]  # m, half-sizes of the torso box the arms stand on
grasp_joint: weld            # weld (the authors' prototype) or ball (the object may turn about the pad's centre)
