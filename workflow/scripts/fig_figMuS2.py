"""figMuS2: sheared Enskog mu^k, mu^c and mu against phi at eps = 0.85."""

from granflow.plotting import draw_curves, run_scene

run_scene(snakemake, draw_curves)  # noqa: F821 (snakemake is injected by the script directive)
