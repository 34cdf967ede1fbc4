"""toy_model_fit: Pade mu(Wi, I) and mu(I) laws fitted to GITT output."""

from granflow.plotting import draw_toy_model_fit, run_scene

run_scene(snakemake, draw_toy_model_fit)  # noqa: F821 (snakemake is injected by the script directive)
