# The calibration map of GITT against the simulated grains (docs/liquid_gas.md §4.5, granflow.studies.calibration):
# * calibration_fit: one parameter of granflow.studies.calibration.CALIBRATIONS scanned and fitted at every DEM eps
#   (Bagnold chains at every valid simulated phi) -> results/calibration/<name>.nc;
# * calibration_data: the parts in the versioned file src/granflow/data/gitt_calibration.nc;
# * calibration (target, not in `all`): both. `all` draws the figure calibration_map and the claims rows from the
#   versioned file (params `calibration`: a new file redraws them), without a GITT run.

CALIBRATION = config.get("calibration") or {}
CALIBRATION_NAMES = list(CALIBRATION.get("names", []))
CALIBRATION_FILE = "src/granflow/data/gitt_calibration.nc"
#: the digest of the versioned calibration file (params of the rules that read it)
CALIBRATION_DATA = _file_digest(CALIBRATION_FILE)


def calibration_settings(name):
    """Rule params: the accuracy (gitt.accuracy with calibration.accuracy), the reproduction switches, the DEM eps and
    the model floor."""
    accuracy, switches = gitt_settings(config, {"accuracy": CALIBRATION.get("accuracy") or {}})
    return {"name": name, "accuracy": accuracy, "switches": switches, "eps": GRAINS_EPS,
            "model_floor": float(CALIBRATION.get("model_floor", 0.05))}


rule calibration_fit:
    """One calibration parameter scanned and fitted at every DEM eps (the valid simulated states)."""
    output:
        "results/calibration/{name}.nc",
    wildcard_constraints:
        name="|".join(CALIBRATION_NAMES) or "no_calibration",
    params:
        job=lambda wc: calibration_settings(wc.name),
        code=CODE("calibration.py"),
        grains=GRAINS_BAGNOLD,
    log:
        "results/logs/calibration/{name}.log",
    benchmark:
        "results/benchmarks/calibration/{name}.tsv"
    threads: 1
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/calibration.py"


rule calibration_data:
    """The calibration parts in the versioned file (granflow.studies.calibration.load)."""
    input:
        expand("results/calibration/{name}.nc", name=CALIBRATION_NAMES),
    output:
        CALIBRATION_FILE,
    params:
        job={"names": CALIBRATION_NAMES},
        code=CODE("calibration.py"),
    log:
        "results/logs/calibration/data.log",
    localrule: True
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/calibration.py"


rule calibration:
    """Target: the calibration map (its versioned file); `snakemake -j2 calibration`."""
    input:
        CALIBRATION_FILE,


rule figure_calibration_map:
    """The calibration map from the versioned file (no GITT run)."""
    output:
        png=report(gf_paths.figure_path("calibration_map", "png"), caption="../report/calibration_map.rst",
                   category="Against the grains", labels={"figure": "calibration_map"}),
        pdf=gf_paths.figure_path("calibration_map", "pdf"),
    params:
        draw="liquid_gas.calibration_map",
        code=CODE("figure.py", draw_module("liquid_gas.calibration_map")),
        calibration=CALIBRATION_DATA,
        grains=GRAINS_DATA,
    log:
        "results/logs/figures/calibration_map.log",
    localrule: True
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/figure.py"


def calibration_targets():
    """What `all` builds from the calibration map: its figure, when the config names calibrations and the file exists."""
    if not CALIBRATION_NAMES or CALIBRATION_DATA == "absent":
        return []
    return [gf_paths.figure_path("calibration_map", ext) for ext in ("png", "pdf")]
