"""audit_conventions: every gas model in the paper and consistent conventions, with their ratio."""

from granflow.plotting import draw_convention_audit, run_scene

run_scene(snakemake, draw_convention_audit)  # noqa: F821 (snakemake is injected by the script directive)
