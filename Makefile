# brakefiv — two commands: `make run` and `make test`.
# The virtual environment .venv is (re)built from environment.lock whenever the
# lock is newer than the environment's stamp file.
PYTHON ?= python3.11
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
JOBS   ?= 2

.PHONY: run test check lint bench test-slurm lock clean report

$(STAMP): environment.lock pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --require-hashes --no-deps -r environment.lock
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	@touch $(STAMP)

run: $(STAMP)
	$(BIN)/snakemake -j$(JOBS)

report: $(STAMP)
	$(BIN)/snakemake --report results/report.html

test: $(STAMP) check
	$(BIN)/python -m pytest

check: $(STAMP)
	$(BIN)/ruff check src workflow/scripts tests benchmarks
	$(BIN)/ruff format --check src workflow/scripts tests benchmarks
	$(BIN)/snakefmt --check Snakefile workflow/rules

bench: $(STAMP)
	$(BIN)/python benchmarks/run_all.py

test-slurm: $(STAMP)
	bash tests/slurm/run.sh

# Regenerate the lock (needs network access to PyPI and the `uv` tool).
lock:
	uv pip compile --generate-hashes --python-version 3.11 \
	  --python-platform x86_64-unknown-linux-gnu requirements.in -o environment.lock.body
	cat workflow/lock-header.txt environment.lock.body > environment.lock
	rm -f environment.lock.body

clean:
	rm -rf results/* .snakemake
