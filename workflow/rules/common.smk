# Helpers shared by the rules: scene config -> inputs, grids and code hashes.
# Keep this cheap: it runs at every parse (no model evaluation here).
import gc
from pathlib import Path

from granflow.pipeline import config_checks as gf_config_checks
from granflow.grids import grid_values
from granflow.pipeline import paths as gf_paths
from granflow.pipeline.gitt_jobs import gitt_settings, pipeline_knobs, pipeline_preset
from granflow.pipeline.hashes import draw_module, model_module
from granflow.pipeline.parse_cache import CachedCodeHashes
from granflow.pipeline.plan import Plan
from granflow.pipeline.scenes import scene_master_curves

# What Snakemake and numpy have loaded so far is never garbage: frozen, the collector does not walk it again at
# each full collection while the rules are built (a measurable part of a parse: benchmarks/dry_run.py).
gc.freeze()
gf_config_checks.check_config_files(workflow.configfiles)  # a repeated key is refused, not overwritten
#: everything the rules need from the config, derived once per parse (granflow.pipeline.plan)
PLAN = Plan(config)
SCENES = PLAN.scenes
gf_config_checks.check_config(config, SCENES)  # every other section, by the rules of granflow.domain
GAS_MODELS = PLAN.gas_models

#: The rerun hash of a job (params `code`): the modules its script imports, their import closure, and the
#: modules it loads by name (granflow.pipeline.hashes; `exclude=` leaves code out on purpose, with a reason).
#: The import graph comes from the previous parse where the sources are unchanged (granflow.pipeline.parse_cache).
CODE = CachedCodeHashes(Path(workflow.basedir) / "workflow" / "scripts")
GAS_MODEL_MODULES = [model_module(m) for m in GAS_MODELS]


def _file_digest(path):
    """SHA-256 (16 hex digits) of a data file, or "absent"."""
    import hashlib

    p = Path(workflow.basedir) / path
    return hashlib.sha256(p.read_bytes()).hexdigest()[:16] if p.exists() else "absent"


#: The versioned DEM Bagnold reference (the driven DEM states take their Pe_max from it).
GRAINS_BAGNOLD = _file_digest("src/granflow/data/dem_reference.nc")
#: The versioned DEM files the figures and the claims draw, Bagnold states and flow curves (params `grains`:
#: a new reference redraws them).
GRAINS_DATA = GRAINS_BAGNOLD + "-" + _file_digest("src/granflow/data/dem_flow_curves.nc")


def code_hash(*modules):
    """The hash of a set of modules (e.g. ``CODE.modules(...)``), as a rule param."""
    return CODE.digest(modules)


def model_grid(model):
    """The (phi, eps) values a model dataset holds, as plain lists (rule params)."""
    return {
        "phi": PLAN.model_phi(model).tolist(),
        "eps": PLAN.model_eps(model).tolist(),
        "conventions": list(config["conventions"]),
    }


def transitions_settings():
    """Everything that determines transitions.nc (rule params)."""
    tr = config["transitions"]
    return {
        "cases_models": GAS_MODELS,
        "eps": PLAN.transition_eps().tolist(),
        "phi_range": list(tr.get("phi_range", [0.001, 0.6])),
        "n_scan": int(tr.get("n_scan") or pipeline_knobs(config)["n_scan"]),
        "preset": pipeline_preset(config),
        "conventions": list(tr.get("conventions", ["paper", "consistent"])),
    }


# --- GITT (gitt.smk) ------------------------------------------------------------------------

GITT_DATASETS = PLAN.gitt_datasets


#: {(run, effect): {target: rule params}}: every computing GITT job, by the file it writes without
#: "results/gitt/" and ".nc" (a slab, or a dataset of one slab; GittDataset.jobs)
GITT_JOBS = {}
for _dataset in GITT_DATASETS.values():
    for _path, _settings in _dataset.jobs().items():
        _target = _path.removeprefix("results/gitt/").removesuffix(".nc")
        GITT_JOBS.setdefault((_dataset.run, _dataset.effect), {})[_target] = _settings
#: the datasets joined from several slabs by gitt_assemble
GITT_ASSEMBLED = [stem for stem, d in GITT_DATASETS.items() if d.assembled]


def gitt_dataset_settings(stem):
    return GITT_DATASETS[stem].settings()


def _one_of(names):
    """A wildcard constraint matching exactly one of ``names`` (or nothing)."""
    import re

    return "|".join(re.escape(n) for n in sorted(names)) or "no_job"


def _job_params(run, effect):
    def params(wildcards):
        return GITT_JOBS[(run, effect)][wildcards.target]

    return params


def _slab_runtime(run, effect):
    """Minutes for a cluster job: ~2 s per Bagnold point, ~5 s per fixed-Pe point, with margin."""

    def runtime(wildcards):
        job = GITT_JOBS[(run, effect)][wildcards.target]
        if run == "flow_curve":  # one Bagnold search and one solve per ratio
            per_point, n = 2.0 + 0.5 * len(job["ratios"]), 1
        else:
            per_point, n = (2.0 if run == "bagnold" else 5.0), max(1, len(job["pe"]))
        return max(10, int(10 * per_point * len(job["phi"]) * n / 60))

    return runtime


# --- analyses (analysis.smk) and the claims table (claims.smk) -----------------------------------

#: master-curve analysis paths of every master-curve scene
MASTER_CURVES = [p for s in SCENES.values() for p in scene_master_curves(s).values()]
TOY_FIT_SCENES = [s.name for s in SCENES.values() if s.analysis == "toy_model_fit"]
CLAIMS_INPUTS = PLAN.claims_inputs if config.get("claims") else {}
#: the Bagnold datasets (full equations) whose maxima of mu are the liquid-gas transitions, by stem
LIQUID_GAS_INPUTS = PLAN.liquid_gas_inputs


def all_targets():
    """Every model dataset, the transitions, the GITT and MCT datasets, the analyses, the claims table and
    both formats of every scene figure."""
    targets = [gf_paths.model_path(m) for m in GAS_MODELS]
    targets.append(gf_paths.transitions_path())
    targets += [d.path for d in GITT_DATASETS.values()]
    targets += MASTER_CURVES
    targets += [gf_paths.analysis_path(s) for s in TOY_FIT_SCENES]
    if LIQUID_GAS_INPUTS:
        targets.append(gf_paths.liquid_gas_path())
    if CLAIMS_INPUTS:
        targets += ["results/claims.csv", "results/claims.nc"]
    if PLAN.mct_grid:
        targets.append(gf_paths.mct_path())
    for name in SCENES:
        targets += [gf_paths.figure_path(name, "png"), gf_paths.figure_path(name, "pdf")]
    return targets
