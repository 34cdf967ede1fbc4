"""figPS1: sheared Enskog pressures P0, P^k, P^c and P^tot against phi at eps = 0.85."""

from granflow.plotting import draw_curves, run_scene

run_scene(snakemake, draw_curves)  # noqa: F821 (snakemake is injected by the script directive)
