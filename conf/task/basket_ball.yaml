# Basket-Ball (unn_rl.envs.tasks.basket_ball.BasketBall, paper 3.7, Fig. 4g): two hands on a
# holonomic mobile base catch a thrown ball and keep it up. Every key but `name` is one of its
# arguments. Limbs: left and right (arms, or robot=hcl_mounted), and the base itself (`base`).
name: basket_ball
time_limit: 500               # policy steps (10 s at 50 Hz)
# Eq. 14, alpha + exp(-|v_ball|), per step while the ball is above drop_height, and a bounded
# version of the authors' code's ball-to-body nearness term (approach: 0 gives Eq. 14 alone).
reward_weights: {alive: 0.1, ball_still: 1.0, approach: 0.5, intercept: 0.0, hands_home: 0.0}   # alpha, 1, approach, intercept, hands_home
approach_scale: 0.3           # m, length scale of the approach term
intercept_scale: 0.5          # m, length scale of the intercept term
home_scale: 0.2               # m, length scale of the hands_home term (palms near their ready points)
base: mobile_base
ball_radius: 0.12             # m
ball_mass: 0.3                # kg
drop_height: 0.6              # m: the episode ends below it; the `kept` metric counts steps above (Table 5)
hand_reach: 1.05              # m: the episode ends when a palm strays farther from its mount (virtual hands)
reach_limit: end              # end: so it does; tendon: a length-limited tendon holds a virtual hand within hand_reach
base_reach: null              # m: the episode ends when the base strays farther from its start; null: it may roam
ball_frame: world             # the task observation's frame; base: the ball relative to the chassis
throw_from: [1.2, 0.0, 1.0]   # m, world frame (the base starts at the origin, facing +x)
throw_spread: 0.3             # m, random lateral shift of the start
catch_point: [0.3, 0.0, 1.1] # m, centre of the region the ball is thrown through
catch_spread: [0.5, 0.6]      # m, random shift of the catch point along x and y: the base must move
flight_time: [0.8, 1.1]       # s, to reach the catch point
ready: {left: [0.3, 0.12, 0.95], right: [0.3, -0.12, 0.95]}  # m, palms' start, chassis frame
hand_size: [0.07, 0.07, 0.04] # m, half-sizes of each palm box
catch_rule: each              # the ball sticks to a palm it touches; all: only once both palms touch it
held_start: 0.0               # share of training episodes that start with the ball at rest on the palms (tests: all thrown)
