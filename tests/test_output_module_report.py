"""The output-module report: shipped, analytic and candidate rows; bad arguments are named."""
import pytest

from unn_rl.output_module_report import _shipped_path, main


def test_a_candidate_is_measured_beside_the_shipped_and_analytic_modules(capsys):
    main(["--no-update", "--episodes", "2", "--robots", "generic2",
          "--candidate", f"generic2={_shipped_path('generic2')}"])
    rows = [line for line in capsys.readouterr().out.splitlines() if line.startswith("| generic2 |")]
    assert [row.split(" | ")[1] for row in rows] == [
        "shipped (learned)", "analytic (DLS)", f"candidate `{_shipped_path('generic2')}`"]
    # The shipped module measured as a candidate gives the shipped row's figures.
    assert rows[0].split(" | ")[2:] == rows[2].split(" | ")[2:]


@pytest.mark.parametrize("args, message", [
    (["--robots", "hcl"], "no shipped output module for ['hcl']"),
    (["--candidate", "generic2"], "expected ROBOT=PATH"),
    (["--candidate", "generic2=/no/such/file.unnmod"], "expected ROBOT=PATH"),
])
def test_bad_arguments_are_named(args, message, capsys):
    with pytest.raises(SystemExit):
        main(["--no-update", *args])
    assert message in capsys.readouterr().err
