# The Bagnold problem simulated with LAMMPS (granflow.dem; docs/dem.md): one job per state (box, eps, phi,
# protocol variant) on `threads` MPI ranks, one assembly per (eps, box), the size study, the stiffness check,
# the knob study and the versioned reference file the reproduction draws. Not part of `rule all`: build it
# with `snakemake -j2 dem` (needs the `dem` extra: pip install -e ".[dem]").

from granflow.dem import study as gf_dem

DEM = config.get("dem", {})
DEM_BOX = gf_dem.production_box(DEM) if DEM else 10.0
#: Modules of a simulation (an edit reruns LAMMPS) and of the analysis of its raw series (an edit
#: reruns only the assembly), derived from what the jobs import. Left out of a run on purpose: the
#: analysis of the raw series (steady_state, re-done by dem_assemble and dem_flow_assemble; a run
#: writes its summary too, but the assemblies replace it) and the shear-rate estimate (gitt/bagnold.py:
#: it only sets the unit of temperature of a Bagnold state). The rest of the analysis (sampling,
#: flow_curve) is out of the closure by construction: a run imports the set-up of a driven state
#: (driven_run) and the steady-state detection that extends it (stationarity), not the estimators
#: (tests/pipeline/test_hashes.py).
DEM_RUN_EXCLUDED = ("granflow.dem.steady_state", "granflow.gitt.bagnold")
DEM_RUN_CODE = CODE.modules("granflow.dem.run_state", exclude=DEM_RUN_EXCLUDED)
DEM_ANALYSIS_CODE = CODE.modules("dem_assemble.py", "dem_compare.py", "dem_size.py", "dem_knobs.py", "dem_reference.py")
DEM_FLOW_CODE = CODE.modules("dem_flow.py")


rule dem:
    """Target: every DEM dataset of the study and the reference file."""
    input:
        gf_dem.study_paths(DEM) if DEM else [],
        gf_dem.size_study_paths(DEM) if DEM else [],
        [gf_dem.knobs_path()] if DEM.get("knobs") else [],
        [f"results/dem/comparison_eps{eps:g}.nc" for eps in DEM.get("eps", [])],
        [f"results/figures/dem_vs_models_eps{eps:g}.png" for eps in DEM.get("eps", [])],
        [gf_dem.REFERENCE_PATH] if DEM else [],
        [f"results/figures/dem_size_eps{DEM['size_study']['eps']:g}.png"] if DEM.get("size_study") else [],
        ["results/figures/dem_accuracy.png"] if DEM.get("knobs") else [],


rule dem_size:
    """Target: the size study alone (results/dem/size_eps<eps>.nc)."""
    input:
        gf_dem.size_study_paths(DEM) if DEM else [],


rule dem_run:
    """One sheared state (box, eps, phi, variant) in LAMMPS on `threads` MPI ranks -> its averages and series.

    On a cluster the ranks are MPI tasks: the slurm profile maps `tasks` to --ntasks and sets mpi="srun"."""
    output:
        "results/dem/states/L{box}/eps{eps}_phi{phi}{variant}.nc",
    wildcard_constraints:
        box="[0-9.]+",
        eps="[0-9.]+",
        phi="[0-9.]+",
        variant="(_[a-z]+[0-9.]+)?",
    params:
        protocol=lambda wc: gf_dem.protocol_json(DEM, float(wc.eps), float(wc.box), wc.variant.lstrip("_")),
        code=code_hash(*DEM_RUN_CODE),
    log:
        "results/logs/dem/L{box}/eps{eps}_phi{phi}{variant}.log",
    benchmark:
        "results/benchmarks/dem/L{box}/eps{eps}_phi{phi}{variant}.tsv"
    threads: lambda wc: gf_dem.ranks(DEM, float(wc.phi), float(wc.box))
    resources:
        runtime=60,
        tasks=lambda wc, threads: threads,
        mpi="mpiexec",
    conda: "../envs/dem.yaml"
    shell:
        "{resources.mpi} -n {threads} python -m granflow.dem.run_state --phi {wildcards.phi} --eps {wildcards.eps}"
        " --protocol '{params.protocol}' --output {output} --log {log}"


rule dem_assemble:
    """The states of one (eps, box) along phi -> results/dem/L<box>/bagnold_eps<eps>.nc."""
    input:
        lambda wc: gf_dem.state_paths(DEM, float(wc.eps), float(wc.box)),
    output:
        "results/dem/L{box}/bagnold_eps{eps}.nc",
    wildcard_constraints:
        box="[0-9.]+",
        eps="[0-9.]+",
    params:
        code=code_hash(*DEM_ANALYSIS_CODE),
    log:
        "results/logs/dem/L{box}/assemble_eps{eps}.log",
    conda: "../envs/dem.yaml"
    script:
        "../scripts/dem_assemble.py"


rule dem_size_study:
    """The size study at one eps: mu, Pe_max per box and their extrapolation in 1/N -> results/dem/size_eps<eps>.nc."""
    input:
        lambda wc: [gf_dem.dataset_path(float(wc.eps), box) for box in DEM["size_study"]["boxes"]],
    output:
        "results/dem/size_eps{eps}.nc",
    wildcard_constraints:
        eps="[0-9.]+",
    params:
        code=code_hash(*DEM_ANALYSIS_CODE),
    log:
        "results/logs/dem/size_eps{eps}.log",
    conda: "../envs/dem.yaml"
    script:
        "../scripts/dem_size.py"


rule dem_stiffness:
    """mu at kn and at kn x each stiffness factor, densest phi -> results/dem/stiffness_eps<eps>.nc."""
    input:
        nominal=lambda wc: gf_dem.state_path(DEM_BOX, float(wc.eps), max(DEM["phi"])),
        stiff=lambda wc: [gf_dem.state_path(DEM_BOX, float(wc.eps), max(DEM["phi"]), gf_dem.kn_variant(f))
                          for f in DEM.get("stiffness_factors", [2.0])],
    output:
        "results/dem/stiffness_eps{eps}.nc",
    wildcard_constraints:
        eps="[0-9.]+",
    params:
        code=code_hash(*DEM_ANALYSIS_CODE),
    log:
        "results/logs/dem/stiffness_eps{eps}.log",
    conda: "../envs/dem.yaml"
    script:
        "../scripts/dem_assemble.py"


rule dem_knobs:
    """Error and wall time of mu and Pe_max against each protocol knob -> results/dem/knobs.nc."""
    input:
        nominal=lambda wc: list(dict.fromkeys(gf_dem.state_path(DEM_BOX, eps, phi) for eps, phi, _ in gf_dem.knob_states(DEM))),
        variants=lambda wc: [gf_dem.state_path(DEM_BOX, eps, phi, v) for eps, phi, v in gf_dem.knob_states(DEM)],
        size_study=lambda wc: gf_dem.size_study_paths(DEM),
    output:
        gf_dem.knobs_path(),
    params:
        variants=[v for _, _, v in gf_dem.knob_states(DEM)],
        code=code_hash(*DEM_ANALYSIS_CODE),
    log:
        "results/logs/dem/knobs.log",
    conda: "../envs/dem.yaml"
    script:
        "../scripts/dem_knobs.py"


rule dem_reference:
    """The versioned reference file: size-checked mu, Pe_max, P, T per (eps, phi) with errors and protocol."""
    input:
        production=[gf_dem.dataset_path(eps, DEM_BOX) for eps in DEM.get("eps", [])],
        size_study=gf_dem.size_study_paths(DEM) if DEM else [],
    output:
        gf_dem.REFERENCE_PATH,
    params:
        code=code_hash(*DEM_ANALYSIS_CODE),
    log:
        "results/logs/dem/reference.log",
    conda: "../envs/dem.yaml"
    script:
        "../scripts/dem_reference.py"


def dem_model_inputs(wildcards):
    """The model datasets the DEM is compared with at its eps (gas models, GITT Bagnold, reconstructions)."""
    eps = float(wildcards.eps)
    inputs = {m: gf_paths.model_path(m) for m in ("dilute_elastic", "sheared_enskog", "maxwell") if m in GAS_MODELS}
    stem = f"bagnold/full_eps{eps:g}"                 # the reproduction setting (no override tag)
    if stem in GITT_DATASETS:
        inputs["gitt"] = GITT_DATASETS[stem].path
        default = GITT_DATASETS[stem]
        for other in GITT_DATASETS.values():           # the consistent power balance (kappa = 3/2), same accuracy
            if (other.stem.startswith(stem + "_s") and other.accuracy == default.accuracy
                    and other.switches == {**default.switches, "kappa": 1.5}):
                inputs["gitt_consistent"] = other.path
    if config.get("liquid_gas", {}).get("reconstructions"):
        inputs["reconstructions"] = "results/gitt/reconstructions.nc"
    return inputs


rule dem_compare:
    """DEM against every model at one eps: model curves, extrema of mu(phi), closest model per regime."""
    input:
        unpack(lambda wc: {"dem": gf_dem.dataset_path(float(wc.eps), DEM_BOX), **dem_model_inputs(wc)}),
    output:
        "results/dem/comparison_eps{eps}.nc",
        "results/dem/comparison_eps{eps}.csv",
    wildcard_constraints:
        eps="[0-9.]+",
    params:
        code=code_hash(*DEM_ANALYSIS_CODE),
    log:
        "results/logs/dem/compare_eps{eps}.log",
    conda: "../envs/dem.yaml"
    script:
        "../scripts/dem_compare.py"


rule figure_dem_vs_models:
    """mu(phi) and Pe_max(phi): the DEM states (error bars, flagged runs open) over every model's curve."""
    input:
        dem=lambda wc: gf_dem.dataset_path(float(wc.eps), DEM_BOX),
        comparison="results/dem/comparison_eps{eps}.nc",
    output:
        png=report("results/figures/dem_vs_models_eps{eps}.png", caption="../report/dem_vs_models.rst",
                   category="DEM", labels={"scene": "dem_vs_models"}),
        pdf="results/figures/dem_vs_models_eps{eps}.pdf",
    wildcard_constraints:
        eps="[0-9.]+",
    params:
        draw="dem.vs_models",
        code=CODE("figure.py", draw_module("dem.vs_models")),
    log:
        "results/logs/figures/dem_vs_models_eps{eps}.log",
    localrule: True
    conda: "../envs/dem.yaml"
    script:
        "../scripts/figure.py"


rule figure_dem_size:
    """The size study: mu and Pe_max per box with the 1/N extrapolation."""
    input:
        size_study="results/dem/size_eps{eps}.nc",
    output:
        png="results/figures/dem_size_eps{eps}.png",
        pdf="results/figures/dem_size_eps{eps}.pdf",
    wildcard_constraints:
        eps="[0-9.]+",
    params:
        draw="dem.size",
        code=CODE("figure.py", draw_module("dem.size")),
    log:
        "results/logs/figures/dem_size_eps{eps}.log",
    localrule: True
    conda: "../envs/dem.yaml"
    script:
        "../scripts/figure.py"


rule figure_dem_accuracy:
    """Error against wall time per protocol knob (beside the solvers' accuracy_pareto)."""
    input:
        knobs=gf_dem.knobs_path(),
    output:
        png="results/figures/dem_accuracy.png",
        pdf="results/figures/dem_accuracy.pdf",
    params:
        draw="dem.accuracy",
        code=CODE("figure.py", draw_module("dem.accuracy")),
    log:
        "results/logs/figures/dem_accuracy.log",
    localrule: True
    conda: "../envs/dem.yaml"
    script:
        "../scripts/figure.py"
