# Example Snakemake profile for a SLURM cluster (needs `pip install snakemake-executor-plugin-slurm`).
# Use: snakemake --workflow-profile workflow/profiles/slurm
executor: slurm            # submit every non-local job with sbatch
jobs: 50                   # at most this many jobs queued at once
latency-wait: 60           # seconds to wait for outputs on a shared filesystem
default-resources:
  mem_mb: 2000             # per job (the gas-model jobs need ~200 MB)
  runtime: 30              # minutes
