# For `snakemake --use-conda`: the dependencies of the package, with the lower bounds of
# pyproject.toml (tests/workflow check that the two agree). The jobs import the package of the
# working tree (the rules put it on PYTHONPATH) with this environment's Python.
channels:
  - conda-forge
dependencies:
  - python >=3.11
  - sympy >=1.12
  - python-flint >=0.9
  - pandas >=2.2
  - matplotlib >=3.8
  - pyyaml >=6.0.1
  - numpy >=1.26
  - tqdm >=4.66
  - plotly >=7.2
