"""Tasks: arenas, episode starts, task observations, rewards and terminations."""
