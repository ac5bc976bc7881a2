# colornav: every target creates .venv and installs the project (with dev extras) if needed.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp

.PHONY: venv test lint format demo bench reproduce clean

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

format: $(STAMP)
	$(BIN)/ruff check --fix colornav tests benchmarks
	$(BIN)/ruff format colornav tests benchmarks

demo: $(STAMP)
	$(BIN)/colornav validate scenarios/*.yaml
	$(BIN)/colornav show scenarios/corridors.yaml --out results/demo/corridors.png
	$(BIN)/colornav show scenarios/targets.yaml --out results/demo/targets.png

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache .hypothesis
