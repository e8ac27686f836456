# acs3d: the main commands. `make sweep` is the README's main command.
#
#   make build      the release binary target/release/acs3d (cargo's progress shown; every target
#                   below builds it first)
#   make sweep      the q0 × ρ × μ × t sweep of experiments/sweep.toml and its comparison -> results/sweep/
#                   (--resume: an interrupted sweep continues, a finished one is only re-assembled)
#   make run        one paper run (improved ACS on paper-seabed, raw seed 1: not a sweep's seed index)
#   make test       every test of the workspace, in the release profile (shares make build's dependencies)
#   make bench      criterion benchmarks (engine and runner)
#   make lint       the layer check, rustfmt check + clippy -D warnings
#   make layers     the modules of each crate in one direction (scripts/check-layers.py)
#   make paper      the paper's experiment, comparison, figures and anytime view -> results/paper/
#   make ablation   the ablation of the paper's four changes (comparison, anytime) -> results/ablation/
#   make suite      the benchmark suite, comparisons, anytime view and suite table -> results/suite/
#   make real       basic vs improved on the real Salish Sea example, comparison and figures -> results/real/
#   make currents   basic vs improved on the NorKyst-800m currents (time objective), comparison,
#                   figures and the time- vs length-optimal routes table -> results/currents/;
#                   the tidal example (exact optimum by departure hour, the frozen plan's
#                   error, figure) -> results/currents/tidal/; basic vs improved with the
#                   departure as a grid axis -> results/currents/departures/
#   make tuned      tune basic, improved, as and mmas with the same budget, test the elites -> results/tune/
#   make anytime    ERT and runtime ECDFs of results/paper again (needs its convergence.csv: make paper)
#   make slurm-sweep, make test-slurm: see scripts/slurm/slurm.mk and docs/cluster.md

CARGO ?= cargo
ACS3D := $(CARGO) run --release -q -p acs3d --

.PHONY: build sweep sweep-full run test layers bench lint paper ablation suite real currents tuned anytime route-plan route-map

# Not behind -q: the first build compiles every dependency (about 5 minutes on 2 cores).
build:
	@echo "make: building target/release/acs3d (the first build takes a few minutes; later ones seconds)"
	$(CARGO) build --release -p acs3d

sweep: build
	@echo "make: sweep experiments/sweep.toml -> results/sweep/ (resumes an interrupted sweep)"
	$(ACS3D) sweep experiments/sweep.toml --resume
	@echo "make: compare results/sweep (improved vs basic, every cell)"
	$(ACS3D) compare results/sweep

sweep-full: build
	$(ACS3D) sweep experiments/sweep-full.toml

# --seed 1 is the run's raw generator seed (run's default), not seed index 1 of a sweep: a
# sweep's run of seed index k uses the seed derived from the experiment's master seed and k
# (docs/tables.md, `seed` beside `seed_index` in runs.csv).
run: build
	$(ACS3D) run --scenario paper-seabed --variant improved --seed 1

# --release: the tests share the dependencies `make build` compiled for the release binary
# (a debug test build compiled all ~200 of them again; README "Two commands" has the times).
test: layers
	$(CARGO) test --release --workspace

# The modules of each crate in one direction (the layers written in each lib.rs).
layers:
	python3 scripts/test_check_layers.py
	python3 scripts/check-layers.py

bench:
	$(CARGO) bench --workspace

lint: layers
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --workspace --all-targets -- -D warnings

# The committed results/paper/ and results/ablation/ are what these regenerate (timings aside;
# convergence.csv and the journal are not committed, see .gitignore). --force replaces them.
paper: build
	$(ACS3D) sweep experiments/paper.toml --out results/paper --force
	$(ACS3D) compare results/paper
	$(ACS3D) plot results/paper
	$(ACS3D) anytime results/paper

ablation: build
	$(ACS3D) sweep experiments/ablation.toml --out results/ablation --force
	$(ACS3D) compare results/ablation
	$(ACS3D) anytime results/ablation

# The benchmark suite (docs/suite.md): basic, improved and its ablations at dead_ends die and
# prune, tuned AS and MMAS at prune; the comparisons with basic (per dead_ends) and with tuned
# MMAS and AS (same cell, --match cell), the turning comparison, the anytime view and the suite
# table summary.md (shown in docs/suite.md) -> results/suite/.
suite: build
	$(ACS3D) sweep experiments/suite.toml --out results/suite --force
	$(ACS3D) compare results/suite
	$(ACS3D) compare results/suite --metric success
	$(ACS3D) compare results/suite --metric turning
	$(ACS3D) compare results/suite --baseline mmas-tuned --match cell --metric final --metric success --out results/suite/vs-mmas-tuned
	$(ACS3D) compare results/suite --baseline as-tuned --match cell --metric final --metric success --out results/suite/vs-as-tuned
	$(ACS3D) anytime results/suite
	$(ACS3D) summary results/suite --out results/suite/summary.md

real: build
	$(ACS3D) sweep experiments/real.toml --out results/real --force
	$(ACS3D) compare results/real
	$(ACS3D) plot results/real

# docs/currents.md: the shortest-time route through real currents; routes.md sets the exact time
# optimum beside the exact length optimum of the same scenario (objective = "length").
currents: build
	$(ACS3D) sweep experiments/currents.toml --out results/currents --force
	$(ACS3D) compare results/currents
	$(ACS3D) plot results/currents
	$(ACS3D) optimum --scenario experiments/scenarios/norkyst-currents.toml --routes results/currents/routes.md > /dev/null
	mkdir -p results/currents/energy
	$(ACS3D) optimum --scenario experiments/scenarios/norkyst-energy.toml --routes results/currents/energy/routes.md > /dev/null
	$(ACS3D) sweep experiments/currents-energy.toml --out results/currents/energy-sweep --force
	$(ACS3D) compare results/currents/energy-sweep
	$(ACS3D) plot results/currents/energy-sweep
	@mkdir -p results/currents/tidal
	$(ACS3D) optimum --scenario experiments/scenarios/norkyst-tidal.toml --departures 2015-11-16T00:00Z..2015-11-17T00:00Z/1h --frozen --figure results/currents/tidal > results/currents/tidal/departures.csv
	$(ACS3D) sweep experiments/currents-departures.toml --out results/currents/departures --force
	$(ACS3D) compare results/currents/departures
	$(ACS3D) summary results/currents/departures --out results/currents/departures/summary.md

# Fair comparison (docs/tuning.md): each variant tuned by iterated racing with the same budget on
# training seeds, then its elite run on test seeds fixed in experiments/tune.toml. A finished
# tuning in results/tune/ is continued from its journal, so this only re-runs the test.
tuned: build
	$(ACS3D) tune experiments/tune.toml --out results/tune --test

# docs/anytime.md. Rewrites results/paper/anytime*.csv and figures/anytime_* (committed, and
# written by make paper too). convergence.csv is not committed, so `make paper` must have run here.
anytime: build
	@test -f results/paper/convergence.csv || { echo "make: results/paper/convergence.csv is missing (it is not committed): run make paper first" >&2; exit 2; }
	$(ACS3D) anytime results/paper

# docs/routes.md: the Salish Sea route (the exact optimum, thinned at 200 m) as a QGroundControl
# mission and as GPX, and the map drawn from the GPX (scripts/routes/map.py, Python from PyPI).
route-plan: build
	$(ACS3D) optimum --scenario experiments/scenarios/salish-sea.toml --simplify-m 200 --waypoints docs/routes/salish-sea.plan > /dev/null
	$(ACS3D) optimum --scenario experiments/scenarios/salish-sea.toml --simplify-m 200 --waypoints docs/routes/salish-sea.gpx > /dev/null

route-map: route-plan
	bash scripts/routes/route-map.sh

include scripts/slurm/slurm.mk
