# colornav: every target creates .venv and installs the project (with dev extras) if needed.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp

.PHONY: venv test lint format docs demo bench bench-memory bench-reproduce reproduce audit sensitivity reliability long-run clean

venv: $(STAMP)

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[dev]'
	touch $(STAMP)

test: $(STAMP)
	$(BIN)/python -m pytest -q

lint: $(STAMP)
	$(BIN)/ruff check colornav tests benchmarks
	$(BIN)/ruff format --check colornav tests benchmarks
	$(BIN)/mypy colornav
	$(BIN)/lint-imports

format: $(STAMP)
	$(BIN)/ruff check --fix colornav tests benchmarks
	$(BIN)/ruff format colornav tests benchmarks

# The documentation site in site/ (mkdocs-material + mkdocstrings: the docs extra): docs/*.md,
# the tutorial (tests/docs/test_tutorial.py runs it) and API pages from the docstrings.
docs: $(STAMP)
	$(BIN)/python -m pip install -q -e '.[docs]'
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build -d site

# Train the corridor curriculum, compare the trained brain with the untrained control (one pass
# per stage, learning off), then draw it; the last lines printed are the pictures' paths.
DEMO_RUN := results/demo/corridors

demo: $(STAMP)
	rm -rf $(DEMO_RUN)
	$(BIN)/colornav train scenarios/corridors.yaml --out $(DEMO_RUN) --quiet
	$(BIN)/colornav eval --checkpoint $(DEMO_RUN) --passes 1
	$(BIN)/colornav compare $(DEMO_RUN) --save
	$(BIN)/colornav plot $(DEMO_RUN)
	$(BIN)/colornav animate $(DEMO_RUN)

# Performance (docs/performance.md): sweep/step times at 40-10,000 edges against naive shapely and
# the NumPy reference, IR-SIM side by side when it can run (pip install '.[bench]', or a venv named
# by COLORNAV_IRSIM_PYTHON), train iterations/s; results/bench.json and a table. Not run by CI.
bench: $(STAMP)
	$(BIN)/python benchmarks/bench.py

# Peak RSS of a 1,000,000-iteration training run (a few minutes); merged into results/bench.json.
bench-memory: $(STAMP)
	$(BIN)/python benchmarks/bench.py --memory

# Wall time of the confirmation run (`colornav reproduce`: 40 seeds, every claim and null) into
# results/bench.json (a fresh output folder); BENCH_SEEDS=20 for the first 20 tuning seeds. Also
# projects the 40-seed wall on 2 workers from the jobs' own CPU times (benchmarks/reproduce_projection.py).
BENCH_SEEDS ?= confirmation
bench-reproduce: $(STAMP)
	$(BIN)/python benchmarks/bench.py --reproduce $(BENCH_SEEDS)

# The paper's claims on the protocol's confirmation seeds (resumable: a rerun skips finished jobs).
reproduce: $(STAMP)
	$(BIN)/colornav reproduce --out results/reproduce

# Decision audit (issue 15, item 6): each decision D1-D32 left out of the default and added alone
# to the literal preset, 6 tuning seeds (resumable; SEEDS=confirmation for the reported run).
SEEDS ?= 6
audit: $(STAMP)
	$(BIN)/colornav audit --seeds $(SEEDS) --out results/audit

# Sensitivity (issue 15, item 7): one-at-a-time +-50% over 10 seeds and a 50-point Latin
# hypercube x 10 seeds (730 jobs; resumable). QUICK=--quick for the smoke-test size.
sensitivity: $(STAMP)
	$(BIN)/colornav sensitivity $(QUICK) --out results/sensitivity

# The reliability tests at full size (3000 fuzzed scenarios, 100 SIGKILL points, ...); their
# figures go to results/reliability/figures.jsonl (docs/reliability.md quotes them).
reliability: $(STAMP)
	rm -f results/reliability/figures.jsonl
	COLORNAV_RELIABILITY=full COLORNAV_RELIABILITY_REPORT=results/reliability/figures.jsonl \
		$(BIN)/python -m pytest -q tests/reliability/

# One 10-million-iteration run (not in CI): memory must stay flat and metrics.csv must grow as it
# goes. LONG_RUN_ITERATIONS=1000000 for a shorter check.
LONG_RUN_ITERATIONS ?= 10000000

long-run: $(STAMP)
	rm -rf results/long-run
	$(BIN)/python benchmarks/long_run.py --iterations $(LONG_RUN_ITERATIONS) --out results/long-run

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache .hypothesis
