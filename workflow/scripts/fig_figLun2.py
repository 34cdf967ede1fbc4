"""figLun2: mu of the dilute elastic model (full and virial order 2), dilute-gas and dense-gas regimes marked."""

from granflow.plotting import draw_regimes, run_scene

run_scene(snakemake, draw_regimes)  # noqa: F821 (snakemake is injected by the script directive)
