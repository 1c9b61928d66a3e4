# Module recovery (paper 4.4), classic: a new robot's output module learned against a frozen
# task module, with the task's own reward.
name: recovery_classic
task_module: null             # path of the original stored task module
alpha: 50.0                   # unused here (residual recovery's Eq. 15)
angular_weight: 0.1
output_prior: dls             # dls: the MLP corrects the analytic module; null: the paper's plain MLP
