#!/usr/bin/env bash
# Trains the learned output module of every arm robot on the Reacher primitive and ships it in the
# module store (modules/pretrained/<robot>_output.unnmod). Usage: bash scripts/train_pretrained.sh [ROBOT...]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
robots=("$@")
[ ${#robots[@]} -gt 0 ] || robots=(kuka berkeley_blue generic3 generic2)
for robot in "${robots[@]}"; do
  run="outputs/pretrained/primitive-$robot"
  .venv/bin/python train.py mode=primitive robot="$robot" env.batch_size=256 ppo.frames_per_batch=16384 \
    ppo.minibatch_size=4096 ppo.epochs=4 ppo.total_frames=491520 logger=csv logger.progress_bar=false resume=false \
    hydra.run.dir="$run"
  cp "$run/modules/${robot}_output.unnmod" "modules/pretrained/${robot}_output.unnmod"
done
.venv/bin/python -m unn_rl.store list
