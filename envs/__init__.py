"""The physical world: robot models, task arenas, dm_control-style tasks and the TorchRL envs."""
