"""The benchmark scripts still run (on tiny budgets; their figures are not checked here)."""
from benchmarks.collection_step import collection_step_ms
from benchmarks.kinematics import main as kinematics_main


def test_collection_step_times_a_configured_run():
    assert collection_step_ms(["task=reacher", "env.batch_size=4"], steps=2, warmup=1) > 0


def test_kinematics_benchmark_prints_both_calls(capsys):
    kinematics_main(["--batch", "2", "--calls", "1"])
    assert "pose_and_jacobian float32" in capsys.readouterr().out
