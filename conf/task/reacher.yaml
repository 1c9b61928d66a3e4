# Reacher (unn_rl.envs.tasks.reacher.Reacher): every key but `name` is one of its arguments.
name: reacher
time_limit: 100               # policy steps per episode
reward_weights: {ik_match: 1.0, reach: 1.0, orient: 0.5}  # Eq. 6 (bounded) plus pose shaping
posture: null                 # {limb: [preferred joint positions, one per joint]}; null: home
target_range: 0.7             # fraction of each joint's range targets are drawn from
min_target_height: 0.15       # m above the robot's base
random_start: 0.5             # probability of a random start instead of home
ik_scale: 0.5                 # rad, where ik_match is 1/2
reach_scale: 0.1              # m, where reach is 1/e
orient_scale: 0.3             # rad, where orient is 1/e
spacing: 1.0                  # m between limb bases (several limbs only)
stagger_step: 10              # training's staggered episodes end, and reset, in groups every 10 steps (a reset solves an IK)
