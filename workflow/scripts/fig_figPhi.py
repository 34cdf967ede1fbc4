"""figPhi: GITT Phi_q(t) near the S(q) peak against omega_c t, eps = 0.85, Pe = 2e-7, phi across gas and liquid."""

from granflow.plotting import draw_correlators, run_scene

run_scene(snakemake, draw_correlators)  # noqa: F821 (snakemake is injected by the script directive)
