# pneuservo: `make demo` runs the main job, `make test` runs the tests. Both bootstrap what is missing.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
ENV := ./env.sh
PKGS := pneuservo_sim pneuservo_design pneuservo_ros
SRC := $(shell find $(PKGS) config -type f -not -path '*/__pycache__/*' 2>/dev/null)

.PHONY: all demo lint test test-fast test-portable test-tools bench profile faults design tables params frontier mc build kernels clean

all: build

$(VENV)/.stamp: requirements.txt
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info[:2] == (3, 11) else 1)' || \
	  { echo "error: $(PYTHON) is $$($(PYTHON) --version 2>&1); the ROS 2 Jazzy wheels need Python 3.11 (set PYTHON=python3.11)" >&2; exit 1; }
	@test -x $(VENV)/bin/python || $(PYTHON) -m venv $(VENV) || \
	  { echo "error: could not create $(VENV); on Debian/Ubuntu install python3-venv" >&2; exit 1; }
	@# uv installs the pinned wheels in parallel (a fresh clone: 17 s, where pip took 54 s); pip if uv fails
	@$(VENV)/bin/python -m pip install -q uv==0.13.8 && $(VENV)/bin/uv pip install -q --python $(VENV)/bin/python \
	  --compile-bytecode -r requirements.txt || $(VENV)/bin/python -m pip install -q -r requirements.txt
	@touch $@

# colcon installs the three packages and their bytecode; then the numba kernels that the nodes, sil and
# the metrics run (precompile's demo groups, about 20 s on 2 cores) are compiled into numba's cache
# beside the installed modules (install/*/.../__pycache__), which serves every later process of the
# install, with or without env.sh. The other groups compile on first use, or all at once below.
install/.stamp: $(VENV)/.stamp $(SRC)
	$(ENV) colcon --log-base build/colcon_log build --base-paths $(PKGS) \
	  --build-base build/colcon --install-base install --event-handlers console_cohesion- summary-
	@$(ENV) python -m compileall -q install >/dev/null
	$(ENV) python -m pneuservo_sim.precompile demo
	@touch $@

build: install/.stamp

# Every kernel group (the batch plant, the Monte Carlo lanes) in parallel processes, for the tests,
# benches and runs that use them, so that none of them waits on a compile.
install/.kernels: install/.stamp
	$(ENV) python -m pneuservo_sim.precompile all
	@touch $@

kernels: install/.kernels

# What only the tests need: tcpdump, with which the network test captures DDS traffic.
test-tools:
	@command -v tcpdump >/dev/null || { if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	  echo "installing tcpdump (the network test captures DDS traffic with it)"; apt-get install -y -q tcpdump >/dev/null; \
	  else echo "warning: tcpdump is missing and cannot be installed here (not root): the network test will fail" >&2; fi; }

# Ruff with the repo's own configuration (ruff.toml).
lint: $(VENV)/.stamp
	$(VENV)/bin/ruff check .

# Everything, what .ci/run calls: lint, then the unit tests on every core (pytest-xdist; the tests that share
# the README's qualifications stay on one worker) together with the integration tests that do not run on
# the wall clock (one group, one at a time on one worker: test/conftest.py); then the realtime ones
# (1 kHz nodes, watchdogs) alone, one at a time, and the network check once more. Markers: pytest.ini.
XDIST := -n auto --maxprocesses 4 --dist loadgroup
test: kernels test-tools lint
	@rc=0; $(ENV) python -m pytest test/unit test/integration -m 'not realtime' $(XDIST) || rc=$$?; \
	$(ENV) python -m pytest test/integration -m 'realtime or network' || rc=$$?; exit $$rc

# The edit-run loop: the unit tests without the slow ones (under 2 min).
test-fast: kernels
	$(ENV) python -m pytest test/unit -m 'not slow' $(XDIST)

# The numeric tests (test/unit) on other code paths of the same machine, as another CPU would
# take them: numba compiled for a generic x86-64 (no AVX2/FMA; its own cache), numpy's SIMD
# dispatch limited to x86-64-v2 (no AVX2/FMA/AVX-512 kernels) and one BLAS thread; then the
# default CPU and thread counts. Both must pass. OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE are left
# as the environment has them.
PORTABLE_ENV := NUMBA_CPU_NAME=generic NUMBA_CACHE_DIR=$(CURDIR)/build/numba_cache_generic \
  NPY_DISABLE_CPU_FEATURES=X86_V3 OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
test-portable: kernels
	$(ENV) env $(PORTABLE_ENV) python -m pneuservo_sim.precompile all
	@rc=0; $(ENV) env $(PORTABLE_ENV) python -m pytest test/unit $(XDIST) || rc=$$?; \
	$(ENV) python -m pytest test/unit $(XDIST) || rc=$$?; exit $$rc

# The demo: config/scenarios/demo.yaml over ROS 2 topics in lockstep (plant, controller, setpoint,
# disturbance and recorder as processes), bags + metrics + report in out/demo (the demo's own
# folder: a second `make demo` replaces it, --force); then friction.yaml, a cylinder with static
# friction with and without the rest band, in out/demo/friction.
demo: build
	$(ENV) sil --scenario config/scenarios/demo.yaml --out out/demo --force
	$(ENV) sil --scenario config/scenarios/friction.yaml --out out/demo/friction --force

bench: kernels
	$(ENV) python bench/plant_bench.py
	$(ENV) python bench/design_bench.py
	$(ENV) python bench/sil_bench.py
	$(ENV) python bench/metrics_bench.py
	$(ENV) python bench/mc_bench.py

# Where one step of the ROS loop goes (bench/loop_profile.py; docs/performance.md).
profile: kernels
	$(ENV) python bench/loop_profile.py

# The counted fault campaign (bench/faults.py): prints a table of case, tried, outcome.
faults: kernels
	$(ENV) python bench/faults.py

# The full design run (a larger swarm than design.yaml's default, which `synthesize` and the bench
# use, then the refinements, then `refine` once more from the written file): rewrites the committed
# config/controllers/{small,wide}.yaml (asked for: --out config/controllers --force), prints its time.
DESIGN_PSO := --swarm 16 --iterations 80 --refine --no-progress --out config/controllers --force
DESIGN_REFINE := --no-progress --out config/controllers --force
design: kernels
	mkdir -p out/design
	@start=$$(date +%s); \
	$(ENV) pneuservo-design verify-paper --json out/design/verify_paper.json && \
	$(ENV) pneuservo-design synthesize --case small $(DESIGN_PSO) --json out/design/small.json && \
	$(ENV) pneuservo-design refine --controller config/controllers/small.yaml $(DESIGN_REFINE) && \
	echo "make design: small case done after $$(( $$(date +%s) - start )) s" && \
	$(ENV) pneuservo-design synthesize --case wide $(DESIGN_PSO) --json out/design/wide.json && \
	$(ENV) pneuservo-design refine --controller config/controllers/wide.yaml $(DESIGN_REFINE) && \
	$(ENV) pneuservo-design report --controller config/controllers/small.yaml --out out/design/report_small --force && \
	$(ENV) pneuservo-design report --controller config/controllers/wide.yaml --out out/design/report_wide --force && \
	$(ENV) pneuservo-design rest-band --controller small --controller small_pressure $(DESIGN_REFINE) && \
	echo "make design: done in $$(( $$(date +%s) - start )) s"

# config/<node>_node.yaml and the README's parameter tables, generated from pneuservo_ros/schema/*.yaml.
params: build
	$(ENV) python -m pneuservo_ros.param_files --write

# The README's verification tables (pneuservo-design table) and Table 3's four columns
# (pneuservo-design compare), as the README quotes them.
tables: kernels
	$(ENV) pneuservo-design table
	$(ENV) pneuservo-design compare

# Which of the design goal sets a global fixed-order search can meet together (10 + 17 min).
frontier: kernels
	$(ENV) python bench/design_frontier.py --case small
	$(ENV) python bench/design_frontier.py --case wide

# The README's Monte Carlo results: every committed controller, 10 000 samples each on the nonlinear
# plant (config/montecarlo.yaml), runs in out/mc/<controller>, then the table the README quotes; then
# the small and wide laws on the standard_seals box (out/mc/standard_seals/<controller>) and the
# restart jumps of friction-limits against the small laws' runs.
MC_CONTROLLERS := small paper_small qft_small small_pressure small_pressure_rest wide paper_wide qft_wide wide_pressure
MC_SEALS := small small_pressure small_pressure_rest wide wide_pressure
MC_SAMPLES ?= 10000
mc: kernels
	@for c in $(MC_CONTROLLERS); do \
	  $(ENV) pneuservo-mc run --controller $$c --samples $(MC_SAMPLES) --seed 0 --out out/mc/$$c --force || exit 1; done
	@for c in $(MC_SEALS); do \
	  $(ENV) pneuservo-mc run --controller $$c --samples $(MC_SAMPLES) --seed 0 --box standard_seals \
	    --out out/mc/standard_seals/$$c --force --no-progress || exit 1; done
	$(ENV) pneuservo-mc table $(addprefix out/mc/,$(MC_CONTROLLERS))
	$(ENV) pneuservo-mc table --no-linear $(addprefix out/mc/standard_seals/,$(MC_SEALS))
	$(ENV) pneuservo-design friction-limits --run out/mc/small --run out/mc/small_pressure --run out/mc/small_pressure_rest

clean:
	rm -rf build install log out
