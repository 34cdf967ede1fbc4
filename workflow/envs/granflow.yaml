# Environment of every rule family but the DEM simulations (kinetic, gitt, mct, analysis,
# liquid_gas, claims, figures, accuracy) for `snakemake --sdm conda`: granflow's runtime
# dependencies as in pyproject.toml [project] dependencies (tests/test_environments.py keeps them
# equal), and granflow itself. Every rule of these families runs a script that imports granflow,
# and pip installs granflow with all of its dependencies, so a narrower list per family would not
# give a narrower environment.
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
      # granflow from the project folder. conda runs pip in the folder of the environment file;
      # Snakemake creates the environment from a copy in .snakemake/conda/ of the working directory,
      # two levels below the project as this file is, so ../.. is the project in both cases
      # (run Snakemake from the project folder and keep the default --conda-prefix).
      - -e ../..
