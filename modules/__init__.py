"""The policy stages: FK input module, task module, output modules, HCL identities, PPO baseline."""
