# Analyses of the GITT datasets, each its own result file under results/analysis/:
# the master-curve collapse of every flow-curve dataset of a master-curve scene (on the scene's phi), and the
# time-scale law fits (Pade mu(Wi, I), mu(I)) of every toy_model_fit scene, and the liquid-gas transitions
# (maxima of every Bagnold mu(phi)). Helpers in common.smk.


rule master_curve:
    """Rescaled mu/mu(Pe_max) vs Pe/Pe_max, per-phi and global fits of mu2/(1 + Pe0/Pe), collapse metric."""
    input:
        "results/gitt/flow_curve/{stem}.nc",
    output:
        "results/analysis/master_curve/{scene}/{stem}.nc",
    wildcard_constraints:
        stem=r"[^/]+",
    params:
        phi=lambda wc: SCENES[wc.scene].phi.tolist(),
        settings=dict(config.get("master_curve") or {}),
        code=CODE("master_curve.py"),
    log:
        "results/logs/master_curve/{scene}/{stem}.log",
    benchmark:
        "results/benchmarks/master_curve/{scene}/{stem}.tsv"
    threads: 1
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/master_curve.py"


rule toy_model_fit:
    """Pade law mu(Wi, I) and mu(I) law fitted to the scene's GITT flow curves (Wi from the relaxation rate
    of the fixed-Pe correlators, I from Pe and P-bar)."""
    input:
        unpack(lambda wc: PLAN.toy_fit_inputs(wc.scene)),
    output:
        "results/analysis/{scene}.nc",
    wildcard_constraints:
        scene="|".join(TOY_FIT_SCENES) or "no_toy_fit",
    params:
        phi=lambda wc: SCENES[wc.scene].phi.tolist(),
        fit=lambda wc: dict(SCENES[wc.scene].fit),
        code=CODE("toy_model_fit.py"),
    log:
        "results/logs/toy_model_fit/{scene}.log",
    benchmark:
        "results/benchmarks/toy_model_fit/{scene}.tsv"
    threads: 1
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/toy_model_fit.py"


rule liquid_gas_transition:
    """Maximum of the Bagnold mu(phi) (the liquid-gas transition) of every GITT Bagnold dataset of the full
    equations: results/analysis/transitions_liquid_gas.nc, read by the figures and the claims table."""
    input:
        list(LIQUID_GAS_INPUTS.values()),
    output:
        gf_paths.liquid_gas_path(),
    params:
        stems=list(LIQUID_GAS_INPUTS),
        code=CODE("liquid_gas_transition.py"),
    log:
        "results/logs/liquid_gas_transition.log",
    benchmark:
        "results/benchmarks/liquid_gas_transition.tsv"
    threads: 1
    localrule: True
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/liquid_gas_transition.py"
