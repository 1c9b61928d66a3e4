# Module recovery (paper 4.4), residual: the new robot's output module rewarded for realising the
# frozen task module's commands, Eq. 15: exp(-alpha * pose distance).
name: recovery_residual
task_module: null             # path of the original stored task module
alpha: 50.0                   # 1/m
angular_weight: 0.1           # m per radian in the pose distance
output_prior: dls             # dls: the MLP corrects the analytic module; null: the paper's plain MLP
