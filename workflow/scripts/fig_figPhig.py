"""figPhig: GITT Phi_q(t) near the S(q) peak against omega_c t in the gas (phi down to 0.01), eps = 0.85."""

from granflow.plotting import draw_correlators, run_scene

run_scene(snakemake, draw_correlators)  # noqa: F821 (snakemake is injected by the script directive)
