# Below the Bagnold point with simulated grains (granflow.dem.flow_curve; docs/dem.md §13): driven LAMMPS states
# at Pe = ratio Pe_max, with Pe_max from the versioned Bagnold reference; their flow curves on (phi, ratio), the
# driving check and the versioned flow-curve file the reproduction draws. Not part of `rule all`: build it with
# `snakemake -j2 dem_flow` (needs the `dem` extra).

from granflow.dem import reference as gf_dem_reference

FLOW = DEM.get("flow_curves", {})


rule dem_flow:
    """Target: the simulated flow curves, the driving check and the versioned flow-curve file."""
    input:
        [gf_dem.flow_curve_path(eps) for eps in gf_dem.flow_curve_eps(DEM)],
        [gf_dem.driving_check_path()] if FLOW.get("driving_check") else [],
        [gf_dem.FLOW_REFERENCE_PATH] if FLOW else [],


rule dem_driven_run:
    """One driven state (box, eps, phi, ratio, drag variant) in LAMMPS on `threads` MPI ranks.

    Pe_max and the Bagnold stress that sets the driving come from the versioned DEM reference (params
    `bagnold`: the values of this state, so that a new reference reruns only the states whose values changed),
    read where the run reads it: the package's data file, whatever the working directory (-d)."""
    output:
        "results/dem/driven/L{box}/eps{eps}_phi{phi}_r{ratio}{variant}.nc",
    wildcard_constraints:
        box="[0-9.]+",
        eps="[0-9.]+",
        phi="[0-9.]+",
        ratio="[0-9.]+",
        variant="(_c[0-9.]+)?",
    params:
        protocol=lambda wc: gf_dem.protocol_json(DEM, float(wc.eps), float(wc.box)),
        driven=lambda wc: gf_dem.driven_json(DEM, float(wc.ratio), wc.variant.lstrip("_"), float(wc.eps), float(wc.phi)),
        bagnold=lambda wc: gf_dem.bagnold_values(str(gf_dem_reference.path()), float(wc.eps), float(wc.phi)),
        code=code_hash(*DEM_RUN_CODE),
    log:
        "results/logs/dem/driven/L{box}/eps{eps}_phi{phi}_r{ratio}{variant}.log",
    benchmark:
        "results/benchmarks/dem/driven/L{box}/eps{eps}_phi{phi}_r{ratio}{variant}.tsv"
    threads: lambda wc: gf_dem.ranks(DEM, float(wc.phi), float(wc.box))
    resources:
        runtime=60,
        tasks=lambda wc, threads: threads,
        mpi="mpiexec",
    conda: "../envs/dem.yaml"
    shell:
        "{resources.mpi} -n {threads} python -m granflow.dem.run_state --phi {wildcards.phi} --eps {wildcards.eps}"
        " --protocol '{params.protocol}' --driven '{params.driven}' --output {output} --log {log}"


rule dem_flow_assemble:
    """The driven states of one eps on (phi, ratio) -> results/dem/flow_curve_eps<eps>.nc."""
    input:
        lambda wc: gf_dem.flow_curve_states(DEM, float(wc.eps)),
    output:
        "results/dem/flow_curve_eps{eps}.nc",
    wildcard_constraints:
        eps="[0-9.]+",
    params:
        grains=GRAINS_BAGNOLD,
        code=code_hash(*DEM_FLOW_CODE),
    log:
        "results/logs/dem/flow_curve_eps{eps}.log",
    conda: "../envs/dem.yaml"
    script:
        "../scripts/dem_flow.py"


rule dem_driving_check:
    """mu against the drag time of the driving, at matched Pe/Pe_max -> results/dem/driving_check.nc."""
    input:
        curves=[gf_dem.flow_curve_path(eps) for eps in FLOW.get("driving_check", {}).get("eps", [])],
        checks=[gf_dem.driven_path(DEM_BOX, eps, phi, ratio, v) for eps, phi, ratio, v in gf_dem.driving_check_states(DEM)],
    output:
        gf_dem.driving_check_path(),
    params:
        nominal=gf_dem.nominal_damping(DEM),
        code=code_hash(*DEM_FLOW_CODE),
    log:
        "results/logs/dem/driving_check.log",
    conda: "../envs/dem.yaml"
    script:
        "../scripts/dem_flow.py"


rule dem_flow_reference:
    """The versioned flow curves src/granflow/data/dem_flow_curves.nc (every eps, with the driving check)."""
    input:
        curves=[gf_dem.flow_curve_path(eps) for eps in gf_dem.flow_curve_eps(DEM)],
        check=[gf_dem.driving_check_path()] if FLOW.get("driving_check") else [],
    output:
        gf_dem.FLOW_REFERENCE_PATH,
    params:
        code=code_hash(*DEM_FLOW_CODE),
    log:
        "results/logs/dem/flow_reference.log",
    conda: "../envs/dem.yaml"
    script:
        "../scripts/dem_flow.py"
