# Biped Walk (unn_rl.envs.tasks.biped_walk.BipedWalk): every key but `name` is one of its arguments.
# Legs: robot=leg_type1 on both, +robot@limbs.right=leg_type2 for the mixed biped.
name: biped_walk
time_limit: 1000              # policy steps (20 s at 50 Hz)
# Eqs. 10-13; backward (min(V_f, 0), not in the paper) at 1.0 makes forward + backward the signed speed,
# which does not pay a pelvis rocking in place; air_time (not in the paper) pays each foot's touchdown
# its time in the air minus air_time_target; gait (not in the paper) the share of feet whose floor
# contact agrees with the gait clock (0 without one); speed (not in the paper) legged_gym's velocity
# tracking, exp(-((V_f - target_speed) / speed_std)^2), which pays standing little
reward_weights: {forward: 1.0, lateral: 1.0, height: 1.0, backward: 0.0, air_time: 0.0, gait: 0.0, speed: 0.0}
air_time_target: 0.1          # s: a touchdown after less time in the air than this costs reward
gait_period: null             # s per turn of a gait clock the task module observes (sin, cos); null: none
gait_swing_fraction: 0.4      # share of each period the clock swings a foot (the right half a period after the left)
target_speed: 0.15            # length units a second: the forward speed the speed term pays most for
speed_std: 0.1                # length units a second: the speed error at which the speed term falls to exp(-1)
speed_window: null            # policy steps: the speed term's speed is the pelvis's displacement over them; null: its velocity
forward_cap: null             # length units a second: the forward term pays no more above it (not in the paper); null: no cap
# Start stance bias, the knee-back semi-folded postures the leg output modules are trained towards
# (scripts/train_pretrained.sh reads them from here).
posture: {leg_type1: [0.6, 0.0, -1.2], leg_type2: [0.5, 0.0, -1.2, 0.9]}
stance_depth: 0.8             # foot start depth under the hip, fraction of the leg's reach
stance_split: 0.0             # feet's start offset along x, fraction of the reach: left ahead, right behind (negative: the other way)
hip_width: 0.12               # m
pelvis_size: [0.08, 0.16, 0.04]  # m, half length, width, height
pelvis_mass: 4.0              # kg
fall_fraction: 0.6            # the episode ends below this fraction of the start height
fall_tilt: null               # rad: the episode ends when the pelvis tilts more than this (null: never)
platform_halfwidth: 1.0       # m: leaving |y| < this ends the episode
reset_noise: 0.05             # rad, uniform noise on the stance joint positions
sole_size: [0.07, 0.035, 0.008]  # m, half length, width, thickness of each flat sole; null: round feet
planar: false                 # true: the pelvis moves only in the sagittal x-z plane and pitches (no lateral balance)
length_unit: 1.0              # m: the reward's unit of length (0.1: the authors' Unity scale, about 10x ours)
orientation_home: stance      # feet's orientation encoded from the stance (sole level); straight: from the straight leg
observe_tilt: false           # true: the task observation also gives the pelvis's tilt (the world's vertical in its frame, 14-D)
