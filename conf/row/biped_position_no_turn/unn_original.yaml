# @package _global_
# Row biped_position/unn_original with a task module that does not read the feet's orientation
# encodings (mode.observe_turn=false): a round foot's turn does not touch its contact, and it
# differs between legs that put the foot in the same place. Not in the paper.
defaults:
  - /row/biped_position/unn_original
mode:
  observe_turn: false
