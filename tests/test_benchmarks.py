"""The benchmark scripts still run (on tiny budgets; their figures are not checked here)."""
from benchmarks.collection_step import collection_step_ms


def test_collection_step_times_a_configured_run():
    assert collection_step_ms(["task=reacher", "env.batch_size=4"], steps=2, warmup=1) > 0
