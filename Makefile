# tirerr — set-up, tests, runs. `make test` and `make run` do all the set-up on a fresh machine.
PY      ?= python3
VENV    ?= .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
CONFIG  ?= configs/quickstart.yaml
SPEEDS  ?= 30 60 90
SURFACES ?= smooth_runway rough_runway
SWEEP_BASE ?= configs/quickstart.yaml
PYTEST_ARGS ?=

.PHONY: test test-fast run bench lint docs clean verify sweep paper paper-status paper-quick paper-flat cleats characterize convergence transverse install roughness roughness-status steady

$(BIN)/python:
	$(PY) -m venv $(VENV)

$(STAMP): $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install -q --upgrade pip >/dev/null 2>&1 || true
	$(BIN)/python -m pip install -q -e '.[dev,distributed,crg]'
	touch $(STAMP)

install: $(STAMP)

## make test: create .venv, install with the dev extra, run the whole suite (slow cases at small size) on two pytest-xdist workers (13.0 against 17.1 min in one process, cold numba cache, the 2-core host)
test: $(STAMP)
	@bash scripts/ensure_chromium.sh
	$(BIN)/python -m pytest -q -n 2 $(PYTEST_ARGS)

## make test-fast: skip the end-to-end cases
test-fast: $(STAMP)
	$(BIN)/python -m pytest -q -m "not slow" $(PYTEST_ARGS)

## make run: install, run the quick-start config through every stage, write the report
run: $(STAMP)
	$(BIN)/tirerr run $(CONFIG)

verify: $(STAMP)
	$(BIN)/tirerr verify --json runs/verify.json

## make bench: solver (and stage) benchmarks, printing figures
bench: $(STAMP)
	$(BIN)/tirerr bench --json runs/bench.json
	$(BIN)/python -m tirerr_cli.road.bench
	@if [ -f runs/quickstart/road.h5 ]; then $(BIN)/tirerr bench --tyre runs/quickstart; \
	  $(BIN)/python -m tirerr_cli.sim.bench runs/quickstart; \
	  else echo "sim bench: run 'make run' first (it needs runs/quickstart)"; fi

lint: $(STAMP)
	$(BIN)/ruff check tirerr_cli tests

## make docs: the documentation site from docs/ (mkdocs.yml) into site/, strictly: a broken link or a page missing from the nav fails
docs: $(STAMP)
	$(BIN)/mkdocs build --strict

## make sweep SPEEDS="30 60 90" SURFACES="smooth_runway rough_runway" (parallel with make -j)
SWEEP_POINTS := $(foreach s,$(SPEEDS),$(foreach r,$(SURFACES),sweep-$(s)-$(r)))
sweep: $(SWEEP_POINTS)
	$(BIN)/python -m tirerr_cli.post.sweep_collect runs/sweep
$(SWEEP_POINTS): sweep-%: $(STAMP)
	$(BIN)/tirerr run $(SWEEP_BASE) \
	  --set vehicle.speed_kmh=$(word 1,$(subst -, ,$*)) --set road.surface=$(word 2,$(subst -, ,$*)) \
	  --set name=$(word 2,$(subst -, ,$*))_$(word 1,$(subst -, ,$*)) --out runs/sweep/$*

## make paper: the paper's whole study into one sweep report (5 road seeds per point: ensemble.csv)
paper: $(STAMP)
	$(BIN)/tirerr sweep configs/sweeps/paper.yaml

## make paper-status: the paper study so far, from its archive (studies/paper): every point, then the seeds' means with 95 % intervals, the speed trends and the difference between the runways per speed (Welch)
paper-status: $(STAMP)
	$(BIN)/python -m tirerr_cli.post.sweep_archive studies/paper
	$(BIN)/python -m tirerr_cli.post.sweep_archive studies/paper --ensemble

## make roughness: CRR against IRI over ISO 8608 classes A-E and the smooth runway, 5 seeds, 60 and 90 km/h (the archive studies/roughness gives the finished points in seconds; the rest ~5.7 h on 2 cores)
roughness: $(STAMP)
	$(BIN)/tirerr sweep configs/sweeps/roughness.yaml

## make roughness-status: the roughness study so far, from its archive: every point, then the seeds' means with 95 % intervals
roughness-status: $(STAMP)
	$(BIN)/python -m tirerr_cli.post.sweep_archive studies/roughness
	$(BIN)/python -m tirerr_cli.post.sweep_archive studies/roughness --ensemble

## make steady: the strain-cycle method on the paper mesh (one loaded static state, then every speed in seconds; docs/methods/steady-state.md)
steady: $(STAMP)
	$(BIN)/tirerr steady configs/steady_paper.yaml

## make characterize: the paper tyre's mass, inertia, stiffness, modes and flat-road loss beside PHYSICS §6
characterize: $(STAMP)
	$(BIN)/tirerr run configs/paper/characterize.yaml

## make transverse: the quick-start tyre on the coherent (extruded) and an isotropic 3-D rough runway, 5 seeds each (~1 h)
transverse: $(STAMP)
	$(BIN)/tirerr sweep configs/sweeps/transverse_quickstart.yaml

## make convergence: the tyre-only flat-road loss against element layers, sectors, hourglass form and bulk/shear (hours)
convergence: $(STAMP)
	$(BIN)/tirerr sweep configs/sweeps/convergence.yaml

## make paper-quick: the same grid and seeds on the quick-start mesh (about an hour on 2 cores)
paper-quick: $(STAMP)
	$(BIN)/tirerr sweep configs/sweeps/paper_grid_quickstart.yaml

## make paper-flat: the start / stationarity check on the paper mesh, flat road at 30/60/90 km/h
paper-flat: $(STAMP)
	$(BIN)/tirerr sweep configs/sweeps/paper_flat.yaml

## make cleats: the cleat validation (P Figs 4-6) on the paper mesh
cleats: $(STAMP)
	$(BIN)/tirerr sweep configs/sweeps/cleats_paper.yaml

clean:
	rm -rf runs/* build *.egg-info .pytest_cache .ruff_cache
	touch runs/.gitkeep
	find . -name __pycache__ -prune -exec rm -rf {} +
