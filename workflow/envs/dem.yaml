# Environment of the DEM rules (workflow/rules/dem.smk) for `snakemake --sdm conda`: granflow's
# runtime dependencies plus the `dem` extra of pyproject.toml (tests/test_environments.py keeps them
# equal). LAMMPS and its MPI runtime are the PyPI wheels granflow.dem loads (docs/dem.md §1).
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
  - pip
  - pip:
      - lammps>=2024.8.29
      - mpich>=4.1
      # granflow from the project folder: ../.. as in granflow.yaml
      - -e ../..
