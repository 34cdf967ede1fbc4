# GITT grids (paper section III): one job per phi slab of every dataset the scenes need
# (granflow.pipeline.gitt_jobs.gitt_datasets), dask over the points inside a job, then one assemble job per
# dataset concatenating its slabs by phi. Flow curves (run flow_curve) are mu(Pe = x Pe_max) per phi. A Bagnold `enskog` effect is closed form and has no job.
# Helpers (GITT_DATASETS, the slab params) are in common.smk.

# One rule per (run, effect) in use, so a job list names what runs (gitt_bagnold_full, ...).
for _run, _effect in sorted({(d.run, d.effect) for d in GITT_DATASETS.values()}):

    rule:
        name:
            f"gitt_{_run}_{_effect}"
        output:
            f"results/gitt/slabs/{_run}/{_effect}_{{tail}}/slab{{slab}}.nc",
        wildcard_constraints:
            tail=r"eps[^/]+",
            slab=r"\d+",
        params:
            job=_slab_params(_run, _effect),
            code=CODE("gitt_slab.py", model_module("gitt")),
        log:
            f"results/logs/gitt_{_run}_{_effect}/{{tail}}/slab{{slab}}.log",
        benchmark:
            f"results/benchmarks/gitt_{_run}_{_effect}/{{tail}}/slab{{slab}}.tsv"
        threads: 1
        resources:
            runtime=_slab_runtime(_run, _effect),
        conda: "../envs/granflow.yaml"
        script:
            "../scripts/gitt_slab.py"


rule gitt_assemble:
    """Concatenate the phi slabs of one GITT dataset (xr.combine_by_coords, join="exact")."""
    input:
        lambda wc: GITT_DATASETS[f"{wc.run}/{wc.stem}"].slab_paths(),
    output:
        "results/gitt/{run}/{stem}.nc",
    wildcard_constraints:
        run="bagnold|fixed_pe|flow_curve",
        stem=r"[^/]+",
    params:
        dataset=lambda wc: gitt_dataset_settings(f"{wc.run}/{wc.stem}"),
        code=CODE("gitt_assemble.py"),
    log:
        "results/logs/gitt_assemble/{run}/{stem}.log",
    threads: 1
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/gitt_assemble.py"
