"""figMas85: GITT master curve at eps = 0.85 (gas and liquid)."""

from granflow.plotting import draw_master_curve, run_scene

run_scene(snakemake, draw_master_curve)  # noqa: F821 (snakemake is injected by the script directive)
