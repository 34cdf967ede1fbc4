# The accuracy study (docs/numerics.md §4): what each numerical knob buys and what it costs.
# Not part of `rule all` (tens of minutes on 2 cores; the tables of docs/numerics.md §4 name their runs and
# times): build it with `snakemake -j2 accuracy`.

ACCURACY = config.get("accuracy", {})
ACCURACY_PARTS = ACCURACY.get("parts", {"time_grid": ["points_per_block", "grid_m", "q_cutoff", "pe_max_rtol"],
                                        "tolerances": ["h0", "rtol", "decay_threshold"]})
ACCURACY_STUDY = {k: v for k, v in ACCURACY.items() if k not in ("parts", "gas", "presets_compared")}
ACCURACY_CODE = CODE("accuracy_run.py")


rule accuracy:
    """Target: the study datasets and their figures."""
    input:
        "results/accuracy/study.nc",
        "results/accuracy/presets.nc",
        "results/accuracy/gas.nc",
        "results/figures/accuracy_pareto.png",
        "results/figures/accuracy_gas.png",


rule accuracy_reference:
    """The reference setting (accuracy.reference) at the hard points (accuracy.phi x accuracy.eps; Bagnold and low Pe):
    what every error of the study is measured against (the measured tables: docs/numerics.md §4)."""
    output:
        "results/accuracy/reference.nc",
    params:
        mode="reference",
        study=ACCURACY_STUDY,
        presets=config.get("presets"),
        code=ACCURACY_CODE,
    log:
        "results/logs/accuracy/reference.log",
    benchmark:
        "results/benchmarks/accuracy/reference.tsv"
    threads: 1
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/accuracy_run.py"


rule accuracy_study:
    """One group of knobs varied one at a time from the reference."""
    input:
        "results/accuracy/reference.nc",
    output:
        "results/accuracy/study_{part}.nc",
    wildcard_constraints:
        part="|".join(ACCURACY_PARTS),
    params:
        mode="study",
        knobs=lambda wc: ACCURACY_PARTS[wc.part],
        study=ACCURACY_STUDY,
        presets=config.get("presets"),
        code=ACCURACY_CODE,
    log:
        "results/logs/accuracy/study_{part}.log",
    benchmark:
        "results/benchmarks/accuracy/study_{part}.tsv"
    threads: 1
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/accuracy_run.py"


rule accuracy_combine:
    """Join the knob groups into one study dataset."""
    input:
        expand("results/accuracy/study_{part}.nc", part=list(ACCURACY_PARTS)),
    output:
        "results/accuracy/study.nc",
    params:
        mode="combine",
        code=ACCURACY_CODE,
    log:
        "results/logs/accuracy/combine.log",
    localrule: True
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/accuracy_run.py"


rule accuracy_presets:
    """Every preset measured against the reference."""
    input:
        "results/accuracy/reference.nc",
    output:
        "results/accuracy/presets.nc",
    params:
        mode="presets",
        names=ACCURACY.get("presets_compared", ["draft", "standard", "precise"]),
        study=ACCURACY_STUDY,
        presets=config.get("presets"),
        code=ACCURACY_CODE,
    log:
        "results/logs/accuracy/presets.log",
    benchmark:
        "results/benchmarks/accuracy/presets.tsv"
    threads: 1
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/accuracy_run.py"


rule accuracy_gas:
    """Gas models: how the phi scan density moves the located minima of mu(phi), against cost."""
    output:
        "results/accuracy/gas.nc",
    params:
        mode="gas",
        gas=ACCURACY.get("gas", {}),
        code=CODE("accuracy_run.py", *GAS_MODEL_MODULES),
    log:
        "results/logs/accuracy/gas.log",
    benchmark:
        "results/benchmarks/accuracy/gas.tsv"
    threads: 1
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/accuracy_run.py"


rule figure_accuracy_pareto:
    """Error against wall time for mu, P and Pe_max: one curve per knob, the Pareto front, the presets."""
    input:
        study="results/accuracy/study.nc",
        presets="results/accuracy/presets.nc",
    output:
        png=report("results/figures/accuracy_pareto.png", caption="../report/accuracy_pareto.rst",
                   category="Accuracy", labels={"scene": "accuracy_pareto"}),
        pdf="results/figures/accuracy_pareto.pdf",
    params:
        draw="accuracy.pareto",
        code=CODE("figure.py", draw_module("accuracy")),
    log:
        "results/logs/figures/accuracy_pareto.log",
    localrule: True
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/figure.py"


rule figure_accuracy_gas:
    """Gas models: error of the located minima and threshold eps, and the cost, against the phi scan density."""
    input:
        gas="results/accuracy/gas.nc",
    output:
        png=report("results/figures/accuracy_gas.png", caption="../report/accuracy_gas.rst",
                   category="Accuracy", labels={"scene": "accuracy_gas"}),
        pdf="results/figures/accuracy_gas.pdf",
    params:
        draw="accuracy.gas_scan",
        code=CODE("figure.py", draw_module("accuracy")),
    log:
        "results/logs/figures/accuracy_gas.log",
    localrule: True
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/figure.py"
