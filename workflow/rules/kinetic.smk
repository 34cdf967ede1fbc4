# Gas-model datasets (one job per model) and the regime transitions.


rule kinetic_model:
    """Evaluate one gas model on its (convention, variant, eps, phi) grid."""
    output:
        "results/kinetic/{model}.nc",
    params:
        grid=lambda wc: model_grid(wc.model),
        code=lambda wc: CODE("kinetic_model.py", model_module(wc.model)),
    log:
        "results/logs/kinetic_model/{model}.log",
    benchmark:
        "results/benchmarks/kinetic_model/{model}.tsv"
    threads: 1
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/kinetic_model.py"


rule transitions:
    """Minima of mu(phi) for every gas model, variant and convention on a fine eps grid."""
    output:
        "results/kinetic/transitions.nc",
    params:
        settings=transitions_settings(),
        code=CODE("transitions.py", *GAS_MODEL_MODULES),
    log:
        "results/logs/transitions.log",
    benchmark:
        "results/benchmarks/transitions.tsv"
    threads: 1
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/transitions.py"
