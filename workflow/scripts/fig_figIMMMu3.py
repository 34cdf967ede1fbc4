"""figIMMMu3: sheared Enskog vs inelastic Maxwell model with the bare pressure P0, eps = 0.85."""

from granflow.plotting import draw_curves, run_scene

run_scene(snakemake, draw_curves)  # noqa: F821 (snakemake is injected by the script directive)
