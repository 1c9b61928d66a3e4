# @package _global_
# Row biped/unn_original with a task module that does not read the feet's orientation encodings
# (mode.observe_turn=false), through the learned leg modules: the turn-blind counterpart of
# biped_position_no_turn/unn_original with modules that can be fine-tuned. Not in the paper.
defaults:
  - /row/biped/unn_original
mode:
  observe_turn: false
