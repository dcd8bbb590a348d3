# Two commands on a fresh machine (see README "Quick start"):
#   make demo   -> creates .venv, installs railregen, runs the demo into demo-output/
#   make test   -> creates .venv, installs railregen[test], runs ruff and the test suite
# Both install the exact versions CI tests (constraints.txt). Drift check:
#   make test-newest -> a separate .venv-newest with the newest versions pyproject.toml allows
#                       (no constraints), then the unit tests
PYTHON ?= python3
VENV   ?= .venv
BIN     = $(VENV)/bin
NEWEST ?= .venv-newest
# the suite on the machine's cores (pytest-xdist, at most 4 workers: each compiles numba's
# kernels on a cold cache); the tests of a file marked xdist_group (the README's and the
# tutorial's commands, which build on each other's outputs) run on one worker in their order;
# PYTEST_PARALLEL= runs the suite serially
PYTEST_PARALLEL ?= -n auto --maxprocesses 4 --dist loadgroup

.PHONY: demo test test-newest venv clean clean-cache

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

demo: $(BIN)/python
	$(BIN)/python -m pip install --quiet -c constraints.txt -e .
	$(BIN)/railregen demo --out demo-output

test: $(BIN)/python
	$(BIN)/python -m pip install --quiet -c constraints.txt -e ".[test]"
	$(BIN)/ruff check .
	$(BIN)/python -m pytest -q $(PYTEST_PARALLEL)

# numba's caches: where numba, numpy and llvmlite are the versions of $(VENV) (as in CI while
# no newer release exists), the newest run shares $(VENV)'s compiled kernels beside the sources
# (numba keys its cache on its own version and the sources, so they are valid; this saves the
# 4-5 minutes of a second compile). Otherwise they go to their own folder, by absolute path
# (tests that start railregen in another working directory would create the cache there), so
# that they do not replace those of $(VENV)'s numba.
VERSIONS = -c "import numba, numpy, llvmlite; print(numba.__version__, numpy.__version__, llvmlite.__version__)"
test-newest:
	$(PYTHON) -m venv $(NEWEST)
	$(NEWEST)/bin/python -m pip install --quiet --upgrade pip
	$(NEWEST)/bin/python -m pip install --quiet --upgrade --upgrade-strategy eager -e ".[test]"
	$(NEWEST)/bin/python -m pip list --format=freeze | grep -iE "^(numpy|scipy|numba|llvmlite|xarray|pandas|pydantic)=="
	@if [ -x $(BIN)/python ] && [ "$$($(BIN)/python $(VERSIONS))" = "$$($(NEWEST)/bin/python $(VERSIONS))" ]; then \
		echo "numba, numpy and llvmlite as in $(VENV): sharing its compiled kernels"; \
		$(NEWEST)/bin/python -m pytest -q $(PYTEST_PARALLEL) tests/unit; \
	else \
		NUMBA_CACHE_DIR=$(abspath $(NEWEST))/numba-cache $(NEWEST)/bin/python -m pytest -q $(PYTEST_PARALLEL) tests/unit; \
	fi

clean:
	rm -rf $(VENV) $(NEWEST) demo-output .pytest_cache

clean-cache:
	find src -name "*.nbi" -delete; find src -name "*.nbc" -delete
