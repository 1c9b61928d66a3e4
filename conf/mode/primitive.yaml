# The Reacher primitive (paper 3.2): the transparent task module drives a fresh learned output
# module, which is trained, then stored in <run_dir>/modules/<robot>_output.unnmod.
name: primitive
linear_gain: 3.0              # 1/s, transparent task module
angular_gain: 3.0             # 1/s
tracking_weight: 1.0          # Eq. 15 tracking of the transparent module's commands, added to Eq. 6
alpha: 50.0                   # 1/m
angular_weight: 0.25          # m per radian
output_prior: dls             # dls: the MLP corrects the analytic module; null: the paper's plain MLP
