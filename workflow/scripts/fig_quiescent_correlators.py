"""quiescent_correlators: quiescent MCT Phi_q(t) near the S(q) peak for phi around phi_c, eps = 1 and 0.85."""

from granflow.plotting import draw_quiescent_correlators, run_scene

run_scene(snakemake, draw_quiescent_correlators)  # noqa: F821 (snakemake is injected by the script directive)
