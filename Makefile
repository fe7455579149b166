# The two commands a new machine needs: `make demo` and `make test`. Both set up .venv first.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test install bench clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

install: $(STAMP)

demo: $(STAMP)
	$(BIN)/lgp skeletons scenes/tool_use/problem-01.g domains/tool_use.g --depth 3 --limit 10
	$(BIN)/lgp solve scenes/tool_use/problem-01.g domains/tool_use.g --max-depth 3 -o lgp-out/demo-01
	$(BIN)/lgp verify lgp-out/demo-01/sol-1/plan.json
	@echo "open lgp-out/demo-01/sol-1/replay.html in a browser to watch the plan"

test: $(STAMP)
	$(BIN)/python -m pytest -q

bench: $(STAMP)
	$(BIN)/python benchmarks/symbolic.py
	$(BIN)/python benchmarks/optimize.py
	$(BIN)/python benchmarks/skeletons.py
	$(BIN)/python benchmarks/search.py
	$(BIN)/python benchmarks/creation.py

clean:
	rm -rf $(VENV) build *.egg-info
