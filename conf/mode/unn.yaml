# A fresh task module (the UNN) trained with the robot's frozen modules; stored in
# <run_dir>/modules/<task>_task.unnmod.
name: unn
output_modules: pretrained    # pretrained (modules/pretrained), analytic (DLS), or a folder of <robot>_output.unnmod
