#!/usr/bin/env bash
# Trains the learned output module of every arm and leg robot on the Reacher primitive and ships it
# in the module store (modules/pretrained/<robot>_output.unnmod). Usage: bash scripts/train_pretrained.sh [ROBOT...]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
robots=("$@")
[ ${#robots[@]} -gt 0 ] || robots=(kuka berkeley_blue generic3 generic2 leg_type1 leg_type2)
# Legs (paper 4.2, Fig. 9): targets below the hip down to 10 cm above the floor, position only (a
# 3- or 4-DoF leg cannot hold an orientation), and the IK reference q_r of Eq. 6 biased towards a
# knee-back, semi-folded posture (hip pitched back, knee bent forward; Leg Type 2's ankle folds back).
leg_args=("task.reward_weights={ik_match:1.0,reach:1.0,orient:0.0}" task.min_target_height=-0.6
          mode.angular_weight=0 mode.angular_gain=0.001)
# The postures are the ones Biped Walk starts its legs in: read from its task config, one source.
posture_of() {
  .venv/bin/python -c "import sys; from omegaconf import OmegaConf
p = OmegaConf.load('conf/task/biped_walk.yaml').posture
print(str(list(p[sys.argv[1]])).replace(' ', '') if sys.argv[1] in p else '')" "$1"
}
for robot in "${robots[@]}"; do
  run="outputs/pretrained/primitive-$robot"
  extra=()
  posture=$(posture_of "$robot")
  [ -z "$posture" ] || extra=("${leg_args[@]}" "+task.posture={arm:$posture}")
  .venv/bin/python train.py mode=primitive robot="$robot" env.batch_size=256 ppo.frames_per_batch=16384 \
    ppo.minibatch_size=4096 ppo.epochs=4 ppo.total_frames=491520 logger=csv logger.progress_bar=false resume=false \
    hydra.run.dir="$run" "${extra[@]}"
  cp "$run/modules/${robot}_output.unnmod" "modules/pretrained/${robot}_output.unnmod"
done
.venv/bin/python -m unn_rl.store list
