# The vanilla PPO baseline: one network from the full observation to every joint action.
name: ppo
