"""figIMMMuv2: sheared Enskog vs IMM with the pressure expanded to O(phi^4), eps = 0.99."""

from granflow.plotting import draw_curves, run_scene

run_scene(snakemake, draw_curves)  # noqa: F821 (snakemake is injected by the script directive)
