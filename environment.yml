# Conda environment; keep in sync with pyproject.toml (checked by tests/test_project_setup.py).
# Then install the project itself with: pip install --no-deps -e .
name: sgkit
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - numpy
  - networkx
  - matplotlib
  - pandas
  - tqdm
  - ipywidgets
  - jupyterlab
  - pip:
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
