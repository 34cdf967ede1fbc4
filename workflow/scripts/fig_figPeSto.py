"""figPeSto: GITT Bagnold Pe_max of the full, kernel-only and Enskog-only equations, eps = 0.99, gas."""

from granflow.plotting import draw_bagnold, run_scene

run_scene(snakemake, draw_bagnold)  # noqa: F821 (snakemake is injected by the script directive)
