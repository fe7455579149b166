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
	$(BIN)/lgp skeletons scenes/tool_use/problem-01.g domains/tool_use.g --depth 3 --limit 40
	$(BIN)/lgp solve scenes/tool_use/problem-05.g domains/tool_use.g -o lgp-out/demo-throw \
	  --skeleton "(grasp baxterL blueBall) (throw baxterL blueBall) (place3 blueBall bucket)"
	$(BIN)/lgp verify lgp-out/demo-throw/plan.json
	@echo "open lgp-out/demo-throw/replay.html in a browser to watch the throw"

test: $(STAMP)
	$(BIN)/python -m pytest -q

bench: $(STAMP)
	$(BIN)/python benchmarks/symbolic.py

clean:
	rm -rf $(VENV) build *.egg-info
