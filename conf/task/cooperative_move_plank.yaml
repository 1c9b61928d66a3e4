# Cooperative Move Plank (unn_rl.envs.tasks.cooperative_plank.CooperativeMovePlank, paper 3.5,
# Fig. 4d): two separate arms with suction pads carry a large plank from its support to a goal.
# Every key but `name` is one of its arguments. Limbs: left (+y), right (-y).
name: cooperative_move_plank
time_limit: 1000              # policy steps (20 s at 50 Hz)
# Eq. 9: -alpha (D_1 + D_2) with no pad holding, 0 with one, beta / max(D_t, min_goal_distance) with both.
reward_weights: {approach: 1.0, carry: 0.05}   # alpha, beta
goal: [0.4, 0.0, 0.75]        # m, goal of the plank centre
goal_radius: 0.1              # m: the `near_goal` metric counts steps this close (Table 5)
min_goal_distance: 0.05       # m, floor of D_t
target_points: {left: [0.0, 0.35, 0.02], right: [0.0, -0.35, 0.02]}  # m, in the plank's frame
plank_size: [0.05, 0.45, 0.02]
plank_mass: 0.5
support_pos: [0.55, 0.0, 0.22]
support_size: [0.1, 0.5, 0.22]
start_offset: 0.05
start_yaw: 10.0
bases: {left: [0.0, 0.45, 0.0], right: [0.0, -0.45, 0.0]}
ready: {left: [0.3, 0.4, 0.7], right: [0.3, -0.4, 0.7]}
pad_size: [0.06, 0.05]        # m, suction cylinder radius and half height
grasp_joint: weld            # weld (the authors' prototype) or ball (the object may turn about the pad's centre)
