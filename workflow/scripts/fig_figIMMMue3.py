"""figIMMMue3: sheared Enskog vs IMM with the pressure expanded to O((eps - 1)^2), eps = 0.85."""

from granflow.plotting import draw_curves, run_scene

run_scene(snakemake, draw_curves)  # noqa: F821 (snakemake is injected by the script directive)
