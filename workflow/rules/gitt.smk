# GITT grids (paper section III): one job per phi slab of every dataset the scenes need
# (granflow.scenes.gitt_datasets), dask over the points inside a job, then one assemble job per
# dataset concatenating its slabs by phi. A Bagnold `enskog` effect is closed form and has no job.

GITT_DATASETS = gf_scenes.gitt_datasets(config)

#: Package sources the GITT datasets depend on (an edit reruns their jobs).
GITT_CODE = ("gitt/*.py", "mct/*.py", "bagnold.py", "parallel.py", "contact.py", "inelasticity.py",
             "variables.py", "api.py", "io.py")


def gitt_slab_settings(stem, slab):
    """Rule params of one slab: the dataset settings with the slab's phi values."""
    return GITT_DATASETS[stem].settings(int(slab))


def gitt_dataset_settings(stem):
    return GITT_DATASETS[stem].settings()


def _slab_params(run, effect):
    def params(wildcards):
        return gitt_slab_settings(f"{run}/{effect}_{wildcards.tail}", wildcards.slab)

    return params


def _slab_runtime(run, effect):
    """Minutes for a cluster job: ~2 s per Bagnold point, ~5 s per fixed-Pe point, with margin."""

    def runtime(wildcards):
        job = gitt_slab_settings(f"{run}/{effect}_{wildcards.tail}", wildcards.slab)
        per_point = 2.0 if run == "bagnold" else 5.0
        return max(10, int(10 * per_point * len(job["phi"]) * max(1, len(job["pe"])) / 60))

    return runtime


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
            code=code_hash(*GITT_CODE),
        log:
            f"results/logs/gitt_{_run}_{_effect}/{{tail}}/slab{{slab}}.log",
        benchmark:
            f"results/benchmarks/gitt_{_run}_{_effect}/{{tail}}/slab{{slab}}.tsv"
        threads: 1
        resources:
            runtime=_slab_runtime(_run, _effect),
        script:
            "../scripts/gitt_slab.py"


rule gitt_assemble:
    """Concatenate the phi slabs of one GITT dataset (xr.combine_by_coords, join="exact")."""
    input:
        lambda wc: GITT_DATASETS[f"{wc.run}/{wc.stem}"].slab_paths(),
    output:
        "results/gitt/{run}/{stem}.nc",
    wildcard_constraints:
        run="bagnold|fixed_pe",
        stem=r"[^/]+",
    params:
        dataset=lambda wc: gitt_dataset_settings(f"{wc.run}/{wc.stem}"),
        code=code_hash("io.py"),
    log:
        "results/logs/gitt_assemble/{run}/{stem}.log",
    threads: 1
    script:
        "../scripts/gitt_assemble.py"
