# conda / mamba environment of granflow: the packages and lower bounds of pyproject.toml (its
# dependencies and the dem, test and docs extras; tests/test_environments.py keeps the two equal).
#   conda env create -f environment.yml && conda activate granflow
#   snakemake -j2            # the reproduction;  pytest: the tests
name: granflow
channels:
  - conda-forge
  - bioconda
dependencies:
  - python>=3.10
  - numpy>=1.24
  - scipy>=1.10
  - xarray>=2024.1
  - netcdf4>=1.6
  - dask>=2024.1
  - distributed>=2024.1
  - snakemake>=9
  - matplotlib-base>=3.7
  - pyyaml>=6
  - numba>=0.59
  # test
  - pytest>=7
  - hypothesis>=6
  - sympy>=1.12
  - snakemake-executor-plugin-cluster-generic>=1.0
  # docs
  - sphinx>=7.2
  - myst-nb>=1.1
  - numpydoc>=1.6
  - furo>=2024.1
  - ipykernel>=6.25
  - pip
  - pip:
      # dem: the PyPI wheels of LAMMPS and of the MPI runtime it links against (docs/dem.md §1)
      - lammps>=2024.8.29
      - mpich>=4.1
      # granflow itself, editable, from this folder (conda runs pip in the folder of this file)
      - -e .
