"""figLun1: mu of the dilute elastic model (full, Boltzmann limit, virial order 2) against phi at eps = 0.85."""

from granflow.plotting import draw_curves, run_scene

run_scene(snakemake, draw_curves)  # noqa: F821 (snakemake is injected by the script directive)
