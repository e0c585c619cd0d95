# focontrol developer commands. `make demo` and `make test` work on a fresh
# clone with only python3 and the package registries.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP_CORE := $(VENV)/.installed-core
STAMP_DEV  := $(VENV)/.installed-dev

.PHONY: demo test test-all bench lint typecheck docs clean

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip

$(STAMP_CORE): pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e .
	touch $@

$(STAMP_DEV): pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e '.[dev]'
	touch $@ $(STAMP_CORE)

demo: $(STAMP_CORE)
	MPLBACKEND=Agg $(VENV)/bin/focontrol demo --out out

test: $(STAMP_DEV)
	MPLBACKEND=Agg $(PY) -m pytest -q

test-all: $(STAMP_DEV)
	MPLBACKEND=Agg $(PY) -m pytest -q -m "slow or not slow"

bench: $(STAMP_DEV)
	MPLBACKEND=Agg $(PY) benchmarks/run_all.py

docs: $(STAMP_DEV)
	FOCONTROL_DOCS_GALLERY=full MPLBACKEND=Agg $(VENV)/bin/sphinx-build -W --keep-going -b html docs docs/_build/html
	@echo "open docs/_build/html/index.html"

lint: $(STAMP_DEV)
	$(VENV)/bin/ruff check src tests benchmarks examples
	$(VENV)/bin/mypy --strict src

clean:
	rm -rf $(VENV) out .pytest_cache .mypy_cache .ruff_cache docs/_build docs/api docs/auto_examples
