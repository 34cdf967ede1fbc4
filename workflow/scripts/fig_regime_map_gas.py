"""regime_map_gas: phi of the minimum of mu(phi) against 1 - eps for every gas model, variant and convention."""

from granflow.plotting import draw_regime_map, run_scene

run_scene(snakemake, draw_regime_map)  # noqa: F821 (snakemake is injected by the script directive)
