# Conda environment; keep in sync with pyproject.toml (checked by tests/test_project_setup.py).
# From the checkout's root: conda env create -f environment.yml && conda activate sgkit
# (the pip step installs torch's CPU build and sgkit itself, editable). Then the tests:
#   python scripts/fetch_test_data.py && python -m pytest -m "not slow"
# GPU users: replace the --extra-index-url below by their CUDA build's index.
name: sgkit
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - numpy
  - numba
  - networkx
  - matplotlib
  - pandas
  - tqdm
  - ipywidgets
  - jupyterlab
  - pip:
      - --extra-index-url https://download.pytorch.org/whl/cpu
      - meshcat
      - torch==2.13.0
      # test extra
      - pytest
      - pytest-timeout
      - nbclient
      - nbgrader==0.9.6
      - myst-nb==1.4.0
      - ipykernel
      - nbformat
      - playwright
      - unified-planning
      - pyperplan
      - up-fast-downward
      - dask[distributed]
      # sgkit itself (its dependencies are all above)
      - -e .
