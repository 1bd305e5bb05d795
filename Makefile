# filament-lab: `make demo` and `make test` set up .venv/ themselves (idempotent) and run.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
PACKAGES := bags analysis sim_node tracker_node filament_lab ros_ws/src/filament_lab_bringup
PACKAGE_FILES := $(shell find $(PACKAGES) -path '*/reference' -prune -o -path '*/build' -prune -o \( -name '*.py' -o -name 'setup.cfg' -o -name 'package.xml' -o -name '*.yaml' -o -name '*.json' \) -print)
RUNS := runs

.PHONY: all setup docs demo test bench bench-memory bench-collection mutation clean

all: setup

setup: $(VENV)/.packages

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip setuptools wheel

$(VENV)/.requirements: requirements.txt | $(BIN)/python
	$(BIN)/pip install --quiet -r requirements.txt
	touch $@

# Non-editable installs: pip then ships each package's ament index marker and package.xml into
# the venv, which makes .venv/ an ament prefix too (README, Layout).
$(VENV)/.packages: $(VENV)/.requirements $(PACKAGE_FILES)
	rm -rf $(addsuffix /build,$(PACKAGES))
	$(BIN)/pip install --quiet --no-deps --no-build-isolation --force-reinstall $(addprefix ./,$(PACKAGES))
	touch $@

# The documentation site (mkdocs.yml; docs/gen_reference.py writes the command-line, node and
# API references and the validation page at build time) into runs/site. --strict: a broken
# link, a missing page or a docstring mkdocstrings cannot read fails the build.
DOCS_ENV := NO_MKDOCS_2_WARNING=1 DISABLE_MKDOCS_2_WARNING=true
$(VENV)/.docs: docs/requirements.txt | $(BIN)/python
	$(BIN)/pip install --quiet -r docs/requirements.txt
	touch $@

docs: setup $(VENV)/.docs
	$(DOCS_ENV) $(BIN)/mkdocs build --strict
	@echo "site: runs/site/index.html"

# A short run of the paper's simulation (150 τ̃) through the live nodes: sim_node publishing,
# analysis_node computing online, the recorder writing the bag; then the bag reprocessed; then
# the sweeping model into a bag, reprocessed the same way. A private ROS domain on localhost.
demo: setup
	@set -e; out=$(RUNS)/demo-$$(date +%Y%m%d-%H%M%S); mkdir -p $$out; \
	export ROS_DOMAIN_ID=$$(( 120 + RANDOM % 80 )) ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST \
		ROS_HOME=$$PWD/$$out/ros; \
	$(BIN)/recorder --ros-args -p output:=$$out/sim_bag > $$out/recorder.log 2>&1 & rec=$$!; \
	$(BIN)/analysis_node > $$out/analysis_node.log 2>&1 & ana=$$!; \
	$(BIN)/sim_node --ros-args -p preset:=paper -p duration:=150.0 -p record_every:=1.0 \
		-p wait_for_subscribers:=2; \
	sleep 1; kill -INT $$ana $$rec; wait $$rec; wait $$ana || true; \
	$(BIN)/filament-lab reprocess $$out/sim_bag --out $$out/sim_report; \
	$(BIN)/filament-lab toy --L 100 --nt 800 --w 5 --sweeps 400 --seed 0 \
		--out $$out/toy.csv --bag $$out/toy_bag; \
	$(BIN)/filament-lab reprocess $$out/toy_bag --out $$out/toy_report; \
	echo; echo "demo finished:"; \
	echo "  bags:    $$out/sim_bag (with /analysis/*), $$out/toy_bag"; \
	echo "  reports: $$out/sim_report/report.html, $$out/toy_report/report.html"

# Three workers on two cores, each test file on one (its module fixtures built once): a third of
# the suite waits on ROS discovery and on child processes, and a third worker fills that time
# (9:39 → 7:21 here). ROS tests are isolated by per-worker domain ranges (tests/ros_graph.py).
# glibc returns every freed block over 128 kB to the kernel and maps it again on the next
# allocation; on this VM each fresh page costs a fault, which made the test renderers' image
# arithmetic 5–10× slower. The two MALLOC_ settings keep freed memory in the process.
TEST_MALLOC := MALLOC_MMAP_MAX_=0 MALLOC_TRIM_THRESHOLD_=17179869184
test: setup $(VENV)/.docs
	$(BIN)/ruff check .
	$(BIN)/mypy
	$(DOCS_ENV) $(BIN)/mkdocs build --strict --site-dir $(RUNS)/site-test
	$(TEST_MALLOC) $(BIN)/python -m pytest -n 3 --dist loadfile

bench: setup
	$(BIN)/pip install --quiet -r bench/requirements.txt
	cd bench && for b in bench_*.py; do \
		case $$b in bench_memory.py|bench_collection.py) continue;; esac; \
		../$(BIN)/python $$b || exit 1; done

# The live stack for an hour (sim_node → analysis_node + recorder), resident memory sampled.
bench-memory: setup
	$(BIN)/python bench/bench_memory.py --minutes 60

# The paper-length collection run at κ = 1 (20 000 τ̃, about 20 min), fitted against the paper.
bench-collection: setup
	$(BIN)/python bench/bench_collection.py

# mutmut over the science core, each module against its own tests, in copies under
# runs/mutation/ (resumable); scores into mutation/scores.json, quoted in docs/mutation.md.
mutation: setup
	$(BIN)/pip install --quiet -r mutation/requirements.txt
	$(BIN)/python mutation/run.py $(MODULES)

clean:
	rm -rf $(VENV) $(RUNS) ros_ws/build ros_ws/install ros_ws/log
