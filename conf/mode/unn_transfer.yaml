# A trained task module on another robot's modules: evaluated zero-shot (eval_zero_shot.json),
# then, if finetune_fraction > 0, the robot modules fine-tuned (task module frozen) for that
# fraction of original_frames and evaluated again (eval.json); an analytic module (output_modules
# analytic or analytic_position) is fine-tuned through a learned correction of it that starts at zero.
name: unn_transfer
task_module: null             # path of the stored task module (<run>/modules/<task>_task.unnmod)
output_modules: pretrained
finetune_fraction: 0.0
original_frames: ${ppo.total_frames}
