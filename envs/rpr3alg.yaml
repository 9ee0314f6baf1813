# For `snakemake --use-conda`: the dependencies of the package, with the lower bounds of
# pyproject.toml (tests/workflow check that the two agree). The jobs import the package of the
# working tree (the rules put it on PYTHONPATH) with this environment's Python.
channels:
  - conda-forge
dependencies:
  - python >=3.11
  - sympy >=1.14
  - python-flint >=0.9
  - pandas >=3.1
  - matplotlib >=3.11
  - pyyaml >=6.0
  - numpy >=2.0
