"""figPeMath: GITT full and Enskog-only Pe_max against the sheared Enskog Pe(1) and Pe(2), eps = 0.99, gas."""

from granflow.plotting import draw_bagnold, run_scene

run_scene(snakemake, draw_bagnold)  # noqa: F821 (snakemake is injected by the script directive)
