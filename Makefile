# sphcli top-level tasks. The flume pipeline itself lives in cases/ciem_flume/Makefile.
PYTHON ?= python
THREADS ?=

.PHONY: install test flume smoke validate validate-full bench bench-quick clean

install:
	$(PYTHON) -m pip install -q -e '.[test]'

test:
	$(PYTHON) -m pytest -q

flume:
	$(MAKE) -C cases/ciem_flume

smoke:
	$(MAKE) -C cases/ciem_flume smoke

# error against run time: the validations against theory that take minutes (pytest -m validation: wave
# generation to second order, AWAS), then the dam break at dp 0.04/0.02/0.01, hydrostatic tank, stiff settings
validate:
	$(PYTHON) -m pytest -m validation -v -p no:cacheprovider
	sph validate dambreak --out validation
	sph validate hydrostatic --out validation
	sph validate stiff --out validation

bench:
	sph bench

bench-quick:
	sph bench --quick

clean:
	rm -rf validation .pytest_cache
