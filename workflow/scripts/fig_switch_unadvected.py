"""switch_unadvected: GITT Bagnold mu with the unadvected stress correlator."""

from granflow.plotting import draw_bagnold, run_scene

run_scene(snakemake, draw_bagnold)  # noqa: F821 (snakemake is injected by the script directive)
