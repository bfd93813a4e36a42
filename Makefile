PYTHON ?= python3
PY := .venv/bin/python
STAMP := .venv/.installed

.PHONY: venv .venv test test-slow lab demo bench screenshots book clean

venv .venv: $(STAMP)
	$(PY) scripts/fetch_test_data.py

# Reinstall only when pyproject.toml changes.
$(STAMP): pyproject.toml
	$(PYTHON) -m venv .venv
	$(PY) -m pip install --upgrade pip
	$(PY) -m pip install -e ".[test,peers]"
	touch $@

test: venv
	$(PY) -m pytest -m "not slow"

test-slow: venv
	$(PY) -m pytest -m slow

lab: venv
	.venv/bin/jupyter lab notebooks/

demo: venv
	.venv/bin/sgkit plan sgkit/data/blocks/domain.pddl sgkit/data/blocks/demo.pddl

bench: venv
	$(PY) benchmarks/planner_speed.py

screenshots: venv
	$(PY) scripts/screenshots.py

# The course as a website, every notebook executed (outputs only in build/book, never in git).
book: venv
	$(PY) -m sphinx -b html -c book . build/book

clean:
	rm -rf .venv .cache .pytest_cache build dist tests/data/external
	find . \( -name __pycache__ -o -name '*.egg-info' -o -name .ipynb_checkpoints \) -type d -prune -exec rm -rf {} +
