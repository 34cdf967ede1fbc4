"""switch_pressure_sign: GITT Bagnold mu with pressure_sign = -1."""

from granflow.plotting import draw_bagnold, run_scene

run_scene(snakemake, draw_bagnold)  # noqa: F821 (snakemake is injected by the script directive)
