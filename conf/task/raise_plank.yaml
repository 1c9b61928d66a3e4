# Raise Plank (unn_rl.envs.tasks.raise_plank.RaisePlank, paper 3.4): every key but `name` is one
# of its arguments. One arm's gripper welds to the plank on contact and raises it to h_d.
name: raise_plank
time_limit: 1000              # policy steps (20 s at 50 Hz)
reward_weights: {approach: 1.0, raise: 1.0}  # Eq. 8: -(1 - c) d + c exp(-|h - h_d| / height_scale)
target_height: 0.8            # m, h_d (plank centre)
height_scale: 0.25            # m; the paper's 1 is in Unity units
height_threshold: 0.65        # m: the `raised` metric counts steps above it (Table 5)
plank_size: [0.04, 0.2, 0.015]    # m, half depth, length, thickness
plank_mass: 0.2               # kg
support_pos: [0.55, 0.0, 0.22]    # m, support box centre
support_size: [0.1, 0.25, 0.22]   # m, half-sizes
start_offset: 0.05            # m, largest random x / y shift of the plank's start
start_yaw: 15.0               # degrees, largest random yaw of the plank's start
bases: {arm: [0.0, 0.0, 0.0]}     # m, each limb's robot base
ready: {arm: [0.3, 0.0, 0.7]}     # m, each limb's effector start (arms by IK; HCL placed there)
pad_size: [0.06, 0.06, 0.05]  # m, gripper box half-sizes; must enclose the last link's end
grasp_joint: weld            # weld (the authors' prototype) or ball (the object may turn about the pad's centre)
