# The README's two commands: `make demo` runs the main job, `make test` runs the tests.
# Each first runs scripts/setup.sh, which is idempotent.
PY := $(or $(UNN_VENV),.venv)/bin/python

.PHONY: setup demo test
setup:
	@bash scripts/setup.sh

demo: setup
	$(PY) -m unn_rl.robots_report
	$(PY) train.py hydra.run.dir=outputs/demo

test: setup
	$(PY) -m pytest -q
