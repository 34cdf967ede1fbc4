# Quiescent granular MCT correlators (docs/physics.md §4.1): one job for the (eps, phi) of every MCT scene.


rule mct_quiescent:
    """Phi_q(t) of the quiescent granular MCT at every (eps, phi) the MCT scenes ask for."""
    output:
        gf_paths.mct_path(),
    params:
        grid=PLAN.mct_grid,
        code=CODE("mct_quiescent.py", model_module("mct")),
    log:
        "results/logs/mct_quiescent.log",
    benchmark:
        "results/benchmarks/mct_quiescent.tsv"
    threads: 1
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/mct_quiescent.py"
