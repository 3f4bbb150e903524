# Two commands on a fresh clone: `make demo` and `make test`. Both set up first (idempotent).
SHELL := /bin/bash
VENV ?= $(CURDIR)/.venv
BIN := $(VENV)/bin
SCENARIO ?= scenarios/maneuver_10deg.yaml
OUT ?= bags/demo
# The demo runs the first DEMO_DURATION s of the scenario (the full 4000 s maneuver: DEMO_DURATION=4000).
DEMO_DURATION ?= 600
PYTEST_ARGS ?=

.PHONY: setup demo test acceptance lint unit integration lock clean

setup:
	@bash tools/setup.sh

# The demo's output folder is replaced on every run.
demo: setup
	rm -rf $(OUT)
	$(BIN)/sil run $(SCENARIO) --out $(OUT) --set duration_s=$(DEMO_DURATION)

lint: setup
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy membrane_sil sil sim_node sensors_node acs_node ground_node

unit: setup
	$(BIN)/python -m pytest -m "not ros" -q $(PYTEST_ARGS)

integration: setup
	$(BIN)/python -m pytest -m ros -q $(PYTEST_ARGS)

# Everything but the orbit-long acceptance runs (< 20 min on a fresh clone, docs/benchmarks.md §6);
# --dist loadfile keeps each test module on one worker, so a module's costly fixture is computed once
# (the xdist_group marks and --dist loadgroup do not group with pytest 9.2 + pytest-xdist 3.8: checked).
test: setup lint
	-$(BIN)/fastdds shm clean >/dev/null 2>&1  # stale segments of killed runs only (safe while others run)
	$(BIN)/python -m pytest -q -n 2 --dist loadfile -m "not acceptance" $(PYTEST_ARGS)

# The whole-graph acceptance runs (tests/acceptance: MANEUVER 10 deg, NOMINAL i = 0 and 10 deg over one
# orbit in the thesis and the realistic world, SAFE detumble Monte Carlo, the fault matrix of
# scenarios/fault_*.yaml) and the Case 2 / Case 3 plant statistics (tests/plant), 30-45 min on two
# cores; the orbit-long ones start first.
acceptance: setup
	-$(BIN)/fastdds shm clean >/dev/null 2>&1
	$(BIN)/python -m pytest -q -n 2 --dist load -m acceptance $(PYTEST_ARGS)

# Re-resolve requirements.txt into the full pinned set (needs the package registry).
lock:
	$(BIN)/python -m pip install -q --dry-run --ignore-installed --report build/pip-report.json -r requirements.txt
	$(BIN)/python tools/write_lock.py build/pip-report.json requirements.lock

clean:
	rm -rf build .pytest_cache
