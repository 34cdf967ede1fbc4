"""figMuMu2: sheared Enskog vs dilute elastic model, transitions marked, eps = 0.99."""

from granflow.plotting import draw_curves_marked, run_scene

run_scene(snakemake, draw_curves_marked)  # noqa: F821 (snakemake is injected by the script directive)
