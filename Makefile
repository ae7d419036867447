# smartrotor: the whole set-up is `make run` and `make test` (README).
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
HASH   := $(shell cat pyproject.toml | cksum | cut -d' ' -f1)
RUN_STAMP  := $(VENV)/.installed-run-$(HASH)
TEST_STAMP := $(VENV)/.installed-test-$(HASH)
# STRICT=1: `make run` exits non-zero when any record or campaign failed
STRICT ?=
STRICT_FLAG := $(if $(filter-out 0 no false,$(STRICT)),--strict,)

# setuptools prints a notice on every editable install (not a deprecation); keep the output clean
PIP_QUIET := PYTHONWARNINGS=ignore::UserWarning:setuptools.command.editable_wheel

.PHONY: run test lint bench test-browser test-slurm clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

# running needs the package only; the test tools come with `make test`
$(RUN_STAMP): $(BIN)/python pyproject.toml
	$(PIP_QUIET) $(BIN)/python -m pip install --quiet -e .
	rm -f $(VENV)/.installed-run-* && touch $(RUN_STAMP)

$(TEST_STAMP): $(RUN_STAMP)
	$(PIP_QUIET) $(BIN)/python -m pip install --quiet -e '.[test]'
	rm -f $(VENV)/.installed-test-* && touch $(TEST_STAMP)

## run: install if needed, run the pipeline on data/raw/, write reports/index.html (resumes)
run: $(RUN_STAMP)
	$(BIN)/python -m smartrotor.pipeline.runner --cores $${CORES:-2} $(STRICT_FLAG)

## test: install if needed (with test extras), run ruff and the test suite
## (TEST_JOBS pytest workers, default 2; the tests of one file stay on one worker, which keeps
## the module fixtures of the workflow tests single; BLAS single-threaded under the workers)
TEST_JOBS ?= 2
test: $(TEST_STAMP)
	$(BIN)/ruff check .
	OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 \
	  $(BIN)/python -m pytest -n $(TEST_JOBS) --dist loadfile --durations=10

## test-slurm: the bundled campaigns through SLURM and locally; every output table must agree.
## Needs a SLURM cluster (root on Debian: `tools/slurm-local.sh` sets up one here); not in `make test`.
SLURM_STAMP := $(VENV)/.installed-slurm-$(HASH)
$(SLURM_STAMP): $(RUN_STAMP)
	$(PIP_QUIET) $(BIN)/python -m pip install --quiet -e '.[slurm]'
	rm -f $(VENV)/.installed-slurm-* && touch $(SLURM_STAMP)

test-slurm: $(SLURM_STAMP)
	PYTHON=$(CURDIR)/$(BIN)/python CORES=$${CORES:-2} tools/test-slurm.sh

lint: $(TEST_STAMP)
	$(BIN)/ruff check .

## test-browser: every report page in headless Chromium (installs nothing: needs `chromium` or
## `chromium-headless-shell` on the PATH, or CHROMIUM=/path; checks reports/ too after `make run`)
test-browser: $(TEST_STAMP)
	@command -v $${CHROMIUM:-chromium} >/dev/null 2>&1 || command -v chromium-headless-shell >/dev/null 2>&1 \
	  || { echo "test-browser: no Chromium found; Debian: apt-get install chromium (or chromium-headless-shell)"; exit 2; }
	$(BIN)/python -m pytest tests/report/test_browser.py -v

## bench: the benchmarks (pytest-benchmark), timings only here
bench: $(TEST_STAMP)
	$(BIN)/python -m pytest benchmarks --benchmark-enable --benchmark-only

clean:
	rm -rf data/processed/* reports/* .snakemake
