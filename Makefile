# eaxle: `make demo` (set-up + the main job) and `make test` (set-up + every test) on a fresh machine.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
PKGS := eaxle_params eaxle_model eaxle_runtime eaxle_plant eaxle_supervisor eaxle_tv eaxle_analysis eaxle_can eaxle_sweep eaxle_bringup
STAMP := $(VENV)/.installed
OUT ?= out

.PHONY: setup test lint pytest demo bench clean help
help:
	@echo "make demo   set up .venv and run the main job (figures and reports in $(OUT)/)"
	@echo "make test   set up .venv and run ruff, mypy and every test"
	@echo "make bench  run the benchmarks (one 'figure <name> <value> <unit>' line each)"
	@echo "make clean  remove .venv and $(OUT)/"

# (Re)create the virtualenv when a package's dependencies change.
$(STAMP): $(wildcard src/*/setup.py) requirements-dev.txt Makefile
	@$(PYTHON) -c 'import sys; v = sys.version_info[:2]; sys.exit(0 if (3, 10) <= v <= (3, 12) else f"eaxle needs Python 3.10-3.12, {sys.executable} is {v[0]}.{v[1]} (set PYTHON=...)")'
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements-dev.txt $(addprefix -e src/,$(PKGS))
	@touch $@

setup: $(STAMP)

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks conftest.py
	$(BIN)/mypy --config-file pyproject.toml conftest.py tests benchmarks
	@for p in $(PKGS); do echo "mypy $$p"; (cd src/$$p && ../../$(BIN)/mypy --config-file ../../pyproject.toml $$p $$(ls test/*.py >/dev/null 2>&1 && echo test)) || exit 1; done

pytest: $(STAMP)
	$(BIN)/python -m pytest -q

test: lint pytest

# The main job: the design, the paper's Scenario I (Mode 1 vs 2B) and Scenario II at 80 km/h, 5°
# (Mode 1 vs 2A) through the closed loop, each recorded as a rosbag2 MCAP bag, then the analysis.
RUNS := scenario1_mode1 scenario1_mode2b scenario2_mode1 scenario2_mode2a
demo: $(STAMP)
	$(BIN)/eaxle design --plot $(OUT)/design
	$(BIN)/eaxle run scenario1_split_mu --mode 1 --record $(OUT)/scenario1_mode1 --overwrite
	$(BIN)/eaxle run scenario1_split_mu --mode 2B --clutch C1 --record $(OUT)/scenario1_mode2b --overwrite
	$(BIN)/eaxle run scenario2_80kmh_5deg --mode 1 --record $(OUT)/scenario2_mode1 --overwrite
	$(BIN)/eaxle run scenario2_80kmh_5deg --mode 2A --clutch C1 --record $(OUT)/scenario2_mode2a --overwrite
	$(BIN)/eaxle analyze $(addprefix $(OUT)/,$(RUNS)) --out $(OUT)/analysis
	@echo
	@echo "Everything is in $(OUT)/:"
	@echo "  $(OUT)/analysis/report.html    the report: every metric, the paper's figures from our runs, the comparison"
	@echo "  $(OUT)/analysis/metrics.json   the metrics;  $(OUT)/analysis/figures/*.png  the figures"
	@echo "  $(OUT)/analysis/figures/modal/ torsional modes: Bode, Campbell, stick-slip maps (c1/, c2/) with the 2A run"
	@echo "  $(OUT)/<run>/                  rosbag2 MCAP bags (ros2 bag info, Foxglove, PlotJuggler) + metrics.json"
	@echo "  $(OUT)/design/                 Figure 6 (indices vs λ) and Figure 7 (boundaries)"

bench: $(STAMP)
	@for b in benchmarks/bench_*.py; do $(BIN)/python $$b || exit 1; done

clean:
	rm -rf $(VENV) $(OUT)
