"""regime_map: both transition lines of every model against eps."""

from granflow.plotting import draw_regime_map_all, run_scene

run_scene(snakemake, draw_regime_map_all)  # noqa: F821 (snakemake is injected by the script directive)
