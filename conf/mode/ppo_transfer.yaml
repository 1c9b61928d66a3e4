# A trained vanilla policy on a new robot: hidden layers copied and frozen, input and output
# layers (their shapes change with the robot) re-learned for finetune_fraction of original_frames.
name: ppo_transfer
vanilla_module: null          # path of the stored baseline (<run>/modules/<task>_vanilla.unnmod)
finetune_fraction: 1.0
original_frames: ${ppo.total_frames}
