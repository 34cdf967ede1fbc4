# GITT grids (paper section III): one job per phi slab of every dataset the scenes need
# (granflow.pipeline.gitt_jobs.gitt_datasets), dask over the points inside a job, then one assemble job per
# dataset of several slabs concatenating them by phi (a dataset of one slab is written by its job). Flow curves
# (run flow_curve) are mu(Pe = x Pe_max) per phi. A Bagnold `enskog` effect is closed form and has no job.
# Helpers (GITT_DATASETS, GITT_JOBS, the job params) are in common.smk.

# One rule per (run, effect) in use, so a job list names what runs (gitt_bagnold_full, ...). Its job writes a
# slab results/gitt/slabs/<run>/<stem>/slabNN.nc, or, for a dataset of one slab, the dataset itself.
for (_run, _effect), _jobs in sorted(GITT_JOBS.items()):

    rule:
        name:
            f"gitt_{_run}_{_effect}"
        output:
            "results/gitt/{target}.nc",
        wildcard_constraints:
            target=_one_of(_jobs),
        params:
            job=_job_params(_run, _effect),
            code=CODE("gitt_slab.py", model_module("gitt")),
        log:
            f"results/logs/gitt_{_run}_{_effect}/{{target}}.log",
        benchmark:
            f"results/benchmarks/gitt_{_run}_{_effect}/{{target}}.tsv"
        threads: 1
        resources:
            runtime=_slab_runtime(_run, _effect),
        conda: "../envs/granflow.yaml"
        script:
            "../scripts/gitt_slab.py"


rule gitt_assemble:
    """Concatenate the phi slabs of one GITT dataset (xr.combine_by_coords, join="exact")."""
    input:
        lambda wc: GITT_DATASETS[wc.stem].slab_paths(),
    output:
        "results/gitt/{stem}.nc",
    wildcard_constraints:
        stem=_one_of(GITT_ASSEMBLED),
    params:
        dataset=lambda wc: gitt_dataset_settings(wc.stem),
        code=CODE("gitt_assemble.py"),
    log:
        "results/logs/gitt_assemble/{stem}.log",
    threads: 1
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/gitt_assemble.py"
