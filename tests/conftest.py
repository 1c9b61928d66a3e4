"""Shared test settings: one torch thread, since the test machine has 2 cores."""
import torch

torch.set_num_threads(1)
