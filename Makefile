# filament-lab: `make demo` and `make test` set up .venv/ themselves (idempotent) and run.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
PACKAGES := bags analysis sim_node tracker_node
PACKAGE_FILES := $(shell find $(PACKAGES) -path '*/reference' -prune -o \( -name '*.py' -o -name 'setup.cfg' -o -name 'package.xml' \) -print)
RUNS := runs

.PHONY: all setup demo test bench clean

all: setup

setup: $(VENV)/.packages

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip setuptools wheel

$(VENV)/.requirements: requirements.txt | $(BIN)/python
	$(BIN)/pip install --quiet -r requirements.txt
	touch $@

# Non-editable installs: pip then ships each package's ament index marker and package.xml into
# the venv, which makes .venv/ an ament prefix too (see docs/packaging.md).
$(VENV)/.packages: $(VENV)/.requirements $(PACKAGE_FILES)
	$(BIN)/pip install --quiet --no-deps --no-build-isolation --force-reinstall $(addprefix ./,$(PACKAGES))
	touch $@

demo: setup
	$(BIN)/python -m bags.demo --runs $(RUNS)

test: setup
	$(BIN)/python -m pytest

bench: setup
	for b in bench/bench_*.py; do $(BIN)/python $$b || exit 1; done

clean:
	rm -rf $(VENV) $(RUNS) ros_ws/build ros_ws/install ros_ws/log
