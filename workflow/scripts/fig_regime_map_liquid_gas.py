"""regime_map_liquid_gas: phi of the maximum of the GITT Bagnold mu(phi) against eps."""

from granflow.plotting import draw_regime_map_liquid_gas, run_scene

run_scene(snakemake, draw_regime_map_liquid_gas)  # noqa: F821 (snakemake is injected by the script directive)
