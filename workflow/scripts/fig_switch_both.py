"""switch_both: GITT Bagnold mu with both alternative switches."""

from granflow.plotting import draw_bagnold, run_scene

run_scene(snakemake, draw_bagnold)  # noqa: F821 (snakemake is injected by the script directive)
