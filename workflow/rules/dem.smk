# The Bagnold problem simulated with LAMMPS (granflow.dem; docs/dem.md): one job per (eps, phi)
# state, one assembly per eps, the stiffness check at the densest phi (kn x stiffness_factors). Not part of `rule all`: build
# it with `snakemake -j2 dem` (needs the `dem` extra: pip install -e ".[dem]").

from granflow.dem import study as gf_dem

DEM = config.get("dem", {})
#: Modules of a simulation (an edit reruns LAMMPS) and of the analysis of its raw series (an edit
#: reruns only the assembly), derived from the scripts' imports. Left out of a run on purpose: the
#: analysis of the raw series (re-done by dem_assemble) and the shear-rate estimate (gitt/bagnold.py:
#: it only sets the unit of temperature of a Bagnold state).
DEM_RUN_EXCLUDED = ("granflow.dem.steady_state", "granflow.gitt.bagnold")
DEM_RUN_CODE = CODE.modules("dem_run.py", exclude=DEM_RUN_EXCLUDED)
DEM_ANALYSIS_CODE = CODE.modules("dem_assemble.py", "dem_compare.py")


rule dem:
    """Target: every DEM dataset of the study."""
    input:
        gf_dem.study_paths(DEM) if DEM else [],
        [f"results/dem/comparison_eps{eps:g}.nc" for eps in DEM.get("eps", [])],
        [f"results/figures/dem_vs_models_eps{eps:g}.png" for eps in DEM.get("eps", [])],


rule dem_run:
    """One sheared state (phi, eps) in LAMMPS -> its steady-state averages, errors and flags."""
    output:
        "results/dem/states/eps{eps}_phi{phi}{kn}.nc",
    wildcard_constraints:
        eps="[0-9.]+",
        phi="[0-9.]+",
        kn="(_kn[0-9.]+)?",
    params:
        protocol=lambda wc: gf_dem.protocol_options(DEM, float(wc.kn[3:]) if wc.kn else 1.0),
        code=code_hash(*DEM_RUN_CODE),
    log:
        "results/logs/dem/eps{eps}_phi{phi}{kn}.log",
    benchmark:
        "results/benchmarks/dem/eps{eps}_phi{phi}{kn}.tsv"
    threads: 1
    resources:
        runtime=60,
    script:
        "../scripts/dem_run.py"


rule dem_assemble:
    """The states of one eps along phi -> results/dem/bagnold_eps<eps>.nc."""
    input:
        lambda wc: gf_dem.state_paths(DEM, float(wc.eps)),
    output:
        "results/dem/bagnold_eps{eps}.nc",
    wildcard_constraints:
        eps="[0-9.]+",
    params:
        code=code_hash(*DEM_ANALYSIS_CODE),
    log:
        "results/logs/dem/assemble_eps{eps}.log",
    script:
        "../scripts/dem_assemble.py"


rule dem_stiffness:
    """mu at kn and at kn x each stiffness factor, densest phi -> results/dem/stiffness_eps<eps>.nc."""
    input:
        nominal=lambda wc: gf_dem.state_path(float(wc.eps), max(DEM["phi"])),
        stiff=lambda wc: [gf_dem.state_path(float(wc.eps), max(DEM["phi"]), float(f))
                          for f in DEM.get("stiffness_factors", [2.0])],
    output:
        "results/dem/stiffness_eps{eps}.nc",
    wildcard_constraints:
        eps="[0-9.]+",
    params:
        code=code_hash(*DEM_ANALYSIS_CODE),
    log:
        "results/logs/dem/stiffness_eps{eps}.log",
    script:
        "../scripts/dem_assemble.py"


def dem_model_inputs(wildcards):
    """The model datasets the DEM is compared with at its eps (gas models, GITT Bagnold, reconstructions)."""
    eps = float(wildcards.eps)
    inputs = {m: gf_scenes.model_path(m) for m in ("dilute_elastic", "sheared_enskog", "maxwell") if m in GAS_MODELS}
    stem = f"bagnold/full_eps{eps:g}"                 # the reproduction setting (no override tag)
    if stem in GITT_DATASETS:
        inputs["gitt"] = GITT_DATASETS[stem].path
    if config.get("liquid_gas", {}).get("reconstructions"):
        inputs["reconstructions"] = "results/gitt/reconstructions.nc"
    return inputs


rule dem_compare:
    """DEM against every model at one eps: model curves, extrema of mu(phi), closest model per regime."""
    input:
        unpack(lambda wc: {"dem": f"results/dem/bagnold_eps{wc.eps}.nc", **dem_model_inputs(wc)}),
    output:
        "results/dem/comparison_eps{eps}.nc",
        "results/dem/comparison_eps{eps}.csv",
    wildcard_constraints:
        eps="[0-9.]+",
    params:
        code=code_hash(*DEM_ANALYSIS_CODE),
    log:
        "results/logs/dem/compare_eps{eps}.log",
    script:
        "../scripts/dem_compare.py"


rule figure_dem_vs_models:
    """mu(phi) and Pe_max(phi): the DEM states (error bars, flagged runs open) over every model's curve."""
    input:
        dem="results/dem/bagnold_eps{eps}.nc",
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
    script:
        "../scripts/figure.py"
