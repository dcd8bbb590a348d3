# Two commands on a fresh machine (see README "Quick start"):
#   make demo   -> creates .venv, installs railregen, runs the demo into demo-output/
#   make test   -> creates .venv, installs railregen[test], runs ruff and the test suite
PYTHON ?= python3
VENV   ?= .venv
BIN     = $(VENV)/bin

.PHONY: demo test venv clean clean-cache

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

demo: $(BIN)/python
	$(BIN)/python -m pip install --quiet -e .
	$(BIN)/railregen demo --out demo-output

test: $(BIN)/python
	$(BIN)/python -m pip install --quiet -e ".[test]"
	$(BIN)/ruff check .
	$(BIN)/python -m pytest -q

clean:
	rm -rf $(VENV) demo-output .pytest_cache

clean-cache:
	find src -name "*.nbi" -delete; find src -name "*.nbc" -delete
