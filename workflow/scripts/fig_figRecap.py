"""figRecap: mu against phi at eps = 0.85 of every model, with the transitions."""

from granflow.plotting import draw_recap, run_scene

run_scene(snakemake, draw_recap)  # noqa: F821 (snakemake is injected by the script directive)
