"""figMu85: GITT Bagnold mu against phi at eps = 0.85."""

from granflow.plotting import draw_bagnold, run_scene

run_scene(snakemake, draw_bagnold)  # noqa: F821 (snakemake is injected by the script directive)
