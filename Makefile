# sphcli top-level tasks. The flume pipeline itself lives in cases/ciem_flume/Makefile.
PYTHON ?= python
THREADS ?=

.PHONY: install test flume smoke validate validate-full bench bench-quick clean

install:
	$(PYTHON) -m pip install -q -e '.[test]'

# The suite is mostly numba compilation and Python (one process used 1.07 of 2 cores): two single-threaded
# workers (pytest-xdist) halve its wall time, where two-threaded runs side by side would oversubscribe the cores.
# tests/test_threads.py runs the parallel loops on two threads in a subprocess.
test:
	NUMBA_NUM_THREADS=1 $(PYTHON) -m pytest -q -n auto --dist worksteal

flume:
	$(MAKE) -C cases/ciem_flume

smoke:
	$(MAKE) -C cases/ciem_flume smoke

# error against run time: the validations against theory that take minutes (pytest -m validation: piston flume H, L at dp 0.04, wave
# generation to second order, AWAS), then the dp lists of the dam break (0.04/0.02/0.01), the hydrostatic tank (0.04/0.02)
# and the piston flume's H and L (0.02/0.01) as sweeps (sph sweep on a dask LocalCluster: validation/sweep_*/sweep.csv
# and sweep_pareto.png, error against wall time; finished runs are skipped on a re-run), then the stiff settings.
# SCHEDULER=tcp://host:8786 sends the sweeps to a running dask cluster.
SCHEDULER ?=
SWEEP = --sweep $(if $(SCHEDULER),--scheduler $(SCHEDULER))
validate:
	$(PYTHON) -m pytest -m validation -v -p no:cacheprovider
	sph validate dambreak $(SWEEP) --out validation
	sph validate hydrostatic $(SWEEP) --out validation
	sph validate waves --check hl $(SWEEP) --out validation
	sph validate stiff --out validation
	sph validate floating --out validation

bench:
	sph bench

bench-quick:
	sph bench --quick

clean:
	rm -rf validation .pytest_cache
