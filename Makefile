# hexadyn: two set-up commands, `make demo` and `make test`, each working from a fresh clone.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: demo test test-all test-slow fuzz lint bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[test,dev,fast,mujoco]"
	touch $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/hexadyn reproduce --out report

# TEST_WORKERS=N runs the tests in N processes (pytest-xdist, one test file per worker; the
# compiled-kernel cache is shared safely). Default 1: on 2 shared, loaded cores two workers
# gained nothing (each loads its kernels and module fixtures again); try it on idle cores.
TEST_WORKERS ?= 1
XDIST := $(if $(filter-out 1,$(TEST_WORKERS)),-n $(TEST_WORKERS) --dist loadfile)

test: $(STAMP)
	$(VENV)/bin/ruff check src tests benchmarks tools
	$(PY) tools/check_layout.py
	$(PY) -m pytest -q $(XDIST) -m "not slow" src tests
	NUMBA_DISABLE_JIT=1 $(PY) -m pytest -q -p no:cacheprovider $(XDIST) -m pure_python tests

# the tests, the checks marked slow (minutes each: real Dask clusters, 2 s power balances of
# every actuator, ...), the large fuzz run, then every benchmark beside its target (pass/fail;
# timings depend on the load)
test-all: test test-slow fuzz bench

test-slow: $(STAMP)
	$(PY) -m pytest -q -p no:cacheprovider $(XDIST) -m slow src tests

# the command-line fuzzing suite (tests/fuzz, docs/guarantees.md) with a large budget:
# 200 cases per fuzz test, 1 000 and more in all (make test runs 4 per test)
FUZZ_EXAMPLES ?= 200
fuzz: $(STAMP)
	HEXADYN_FUZZ_EXAMPLES=$(FUZZ_EXAMPLES) $(PY) -m pytest -q -p no:cacheprovider tests/fuzz

lint: $(STAMP)
	$(VENV)/bin/ruff check src tests benchmarks tools
	$(VENV)/bin/ruff format --check src tests benchmarks tools
	$(PY) tools/check_layout.py

bench: $(STAMP)
	$(PY) benchmarks/run.py

clean:
	rm -rf $(VENV) report .pytest_cache .ruff_cache
