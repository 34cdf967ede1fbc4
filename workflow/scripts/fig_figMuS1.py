"""figMuS1: sheared Enskog mu against phi at eps = 0.85 and 0.90."""

from granflow.plotting import draw_curves, run_scene

run_scene(snakemake, draw_curves)  # noqa: F821 (snakemake is injected by the script directive)
