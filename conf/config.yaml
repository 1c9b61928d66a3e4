# Config of train.py. Every section is checked before any work starts: an unknown key or a wrong
# value fails with a message naming it (e.g. `ppo.lr=-1`, `+ppo.lrr=1`).
defaults:
  - task: reacher
  - robot: kuka
  - mode: primitive
  - logger: local
  - _self_
  - experiment: null                 # experiment=<name>: a whole table's sweep (conf/experiment/)
  - override hydra/launcher: local   # joblib; hydra/launcher=slurm (submitit) or =ray for clusters

ppo:                          # unn_rl.ppo.PPOConfig
  total_frames: 491520        # env steps, summed over the batch of simulations (30 batches)
  frames_per_batch: 16384     # a multiple of env.batch_size (64 steps of 256 simulations)
  epochs: 4
  minibatch_size: 4096
  lr: 3.0e-4
  anneal_lr: true             # linearly to 0 over total_frames
  gamma: 0.99
  lmbda: 0.95
  clip_epsilon: 0.2
  entropy_coef: 1.0e-3
  critic_coef: 0.5
  max_grad_norm: 0.5
  normalize_advantage: true
  critic_hidden: [64, 64]
  checkpoint_every: 10        # batches
  collector_workers: 0        # 0: collect in this process; n: TorchRL MultiSyncCollector, n processes
  init_log_std: null          # the trained networks' starting log-std (exploration); null: their own
  noise_time_constant_s: 0.0  # s, exploration noise correlated in time (AR(1), the policy's own per-step law); 0: white
  reward_scale: 1.0           # rewards x this before GAE (critic targets of order one); logs keep task units
  update_threads: ${env.nthread}  # torch threads for GAE and the updates (the physics cores idle then); 0: torch_threads

env:                          # unn_rl.envs.unn_env.UNNEnv
  batch_size: 256             # simulations stepped together
  substeps: 4                 # physics steps per policy step
  nthread: 2                  # threads stepping the physics
  seed: 0                     # also seeds the networks' initialisation
  stagger_episodes: true      # training's first episodes end at random steps, so no batch holds one episode phase only
  actuator_gains: [1.0, 1.0]  # training: each episode scales each actuator's control by a gain drawn from [low, high]
  actuator_lock_probability: 0.0  # training: chance an actuator's control is zero (its joint held) for an episode
  body_mass_scales: [1.0, 1.0]  # training: each episode scales each robot body's mass and inertia by a factor drawn from [low, high]

eval:                         # after training
  episodes: 100
  batch_size: 50
  seed: 1000                  # other episodes than training's
  deterministic: true         # the trained stage acts at its mode; false: it samples, as in training
  video: true                 # rollout.gif: simulation 0, deterministic actions (OSMesa without a GPU)
  video_steps: 250            # policy steps filmed (5 s at 50 Hz)
  time_limit: null            # test episodes' length in policy steps; null: task.time_limit

torch_threads: 1
resume: true                  # continue from run_dir/checkpoint.pt when there is one
reevaluate: false             # evaluate a finished run again from its final checkpoint, training nothing
run_dir: ${hydra:runtime.output_dir}

hydra:
  run:
    dir: outputs/${mode.name}/${task.name}-${robot.name}/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: multirun/${mode.name}/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
  job:
    chdir: false              # relative paths stay relative to where train.py was started
