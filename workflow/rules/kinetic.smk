# Gas-model datasets (one job per model) and the regime transitions.


rule kinetic_model:
    """Evaluate one gas model on its (convention, variant, eps, phi) grid."""
    output:
        "results/kinetic/{model}.nc",
    params:
        grid=lambda wc: model_grid(wc.model),
        code=code_hash(*GAS_MODEL_CODE),
    log:
        "results/logs/kinetic_model/{model}.log",
    benchmark:
        "results/benchmarks/kinetic_model/{model}.tsv"
    threads: 1
    script:
        "../scripts/kinetic_model.py"


rule transitions:
    """Minima of mu(phi) for every gas model, variant and convention on a fine eps grid."""
    output:
        "results/kinetic/transitions.nc",
    params:
        settings=transitions_settings(),
        code=code_hash("transitions.py", *GAS_MODEL_CODE),
    log:
        "results/logs/transitions.log",
    benchmark:
        "results/benchmarks/transitions.tsv"
    threads: 1
    script:
        "../scripts/transitions.py"
