PYTHON ?= python3
PY := .venv/bin/python
STAMP := .venv/.installed
DATA := tests/data/external/.fetched
# torch comes from PyTorch's CPU wheel index: the same pin on PyPI is, on Linux, the CUDA
# build (gigabytes). GPU users pick their build's index, e.g.
#   make TORCH_INDEX=https://download.pytorch.org/whl/cu128 lab
TORCH_INDEX ?= https://download.pytorch.org/whl/cpu
# Jupyter refuses to start as root (containers, cloud notebooks) unless told it may.
LAB_FLAGS := $(if $(filter 0,$(shell id -u)),--allow-root,)

.PHONY: venv .venv test-data test test-slow lab demo bench screenshots book clean

venv .venv: $(STAMP)

# Reinstall only when pyproject.toml changes. torch first: TORCH_INDEX is an *extra* index,
# so torch's own dependencies still come from PyPI, and its build (2.13.0+cpu) wins over
# PyPI's 2.13.0 because a local version label sorts higher (pip prefers what it finds in a
# local --find-links folder, as on the project's build machine).
$(STAMP): pyproject.toml
	$(PYTHON) -m venv .venv
	$(PY) -m pip install --upgrade pip
	$(PY) -m pip install --extra-index-url $(TORCH_INDEX) "torch==2.13.0"
	$(PY) -m pip install -e ".[test,peers]"
	# Compile the relaxed heuristics' loops once now (numba caches them beside the source),
	# so that no later plan pays the 10-20 s of a first compilation inside its time limit.
	SGKIT_JIT=1 $(PY) -m sgkit.cli plan sgkit/data/blocks/domain.pddl sgkit/data/blocks/demo.pddl > /dev/null
	touch $@

# The public PDDL files of the tests (PDDLGym and ALFWorld wheels): only the tests need them.
test-data: $(DATA)
$(DATA): scripts/fetch_test_data.py | $(STAMP)
	$(PY) scripts/fetch_test_data.py

test: venv test-data
	$(PY) -m pytest -m "not slow"

test-slow: venv test-data
	$(PY) scripts/fetch_book_assets.py
	$(PY) -m pytest -m slow

lab: venv
	.venv/bin/jupyter lab $(LAB_FLAGS) notebooks/

demo: venv
	.venv/bin/sgkit plan sgkit/data/blocks/domain.pddl sgkit/data/blocks/demo.pddl

bench: venv test-data
	$(PY) benchmarks/planner_speed.py

screenshots: venv
	$(PY) scripts/screenshots.py

# The course as a website, every notebook executed (outputs only in build/book, never in git).
# The widgets' and the maths' JavaScript comes from the npm registry, so the book reads offline.
book: venv
	$(PY) scripts/fetch_book_assets.py
	$(PY) -m sphinx -b html -c book . build/book

clean:
	rm -rf .venv .cache .pytest_cache build dist tests/data/external
	find . \( -name __pycache__ -o -name '*.egg-info' -o -name .ipynb_checkpoints \) -type d -prune -exec rm -rf {} +
