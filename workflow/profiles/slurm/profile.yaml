# Example Snakemake profile for a SLURM cluster (needs `pip install snakemake-executor-plugin-slurm`).
# Use: snakemake --workflow-profile workflow/profiles/slurm
executor: slurm            # submit every non-local job with sbatch
jobs: 50                   # at most this many jobs queued at once
latency-wait: 60           # seconds to wait for outputs on a shared filesystem
default-resources:
  mem_mb: 2000             # per job (the gas-model jobs need ~200 MB)
  runtime: 30              # minutes
set-resources:
  dem_run:                 # one LAMMPS state on `threads` MPI ranks (docs/dem.md §6): the ranks are SLURM tasks
    mpi: "srun"            # the rule runs `{resources.mpi} -n {threads} python -m granflow.dem.run_state ...`
    cpus_per_task: 1       # --ntasks = resources.tasks = threads, one core each (not --cpus-per-task = threads)
    runtime: 120
