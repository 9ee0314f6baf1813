# For `snakemake --use-conda`; the README's quick start uses a virtual environment instead.
channels:
  - conda-forge
dependencies:
  - python =3.11
  - sympy >=1.12
  - python-flint >=0.7
  - pandas >=2.0
  - matplotlib >=3.7
  - pyyaml >=6.0
