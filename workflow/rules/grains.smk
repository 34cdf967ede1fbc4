# The models against the simulated grains, read from the versioned DEM reference (src/granflow/data/dem_reference.nc:
# no LAMMPS run; params `grains` reruns a job when the reference changes). In `all`, except the targets grains_<set>
# (the validity map and the GITT readings with an extra reconstruction set that is not in `all`).
# * validity_map: per simulated (eps, phi) and model, the deviation of mu and Pe_max from the grains and whether it is
#   within 5 % and 20 % beyond two DEM standard errors (granflow.dem.agreement) -> results/analysis/validity_map.nc;
# * stress_split: at every simulated state (its Pe), the kinetic and contact parts of tau and P of the grains beside
#   GITT's Enskog and kernel parts (one job per GITT reading) and sheared Enskog's kinetic and collisional parts
#   (granflow.studies.stress_split) -> results/analysis/stress_split.nc;
# * gitt_vs_grains: the Bagnold mu(phi), Pe_max(phi) of the GITT readings (printed, consistent, exact_angles in both
#   conventions where built) against the grains, drawn from the curves the validity map keeps.

GRAINS_EPS = [float(e) for e in (config.get("dem") or {}).get("eps", [])]


#: the extra reconstruction sets `all` builds (liquid_gas.extra, in_all: true): every validity map compares them
GRAINS_SETS_IN_ALL = [e for e, own in LIQUID_GAS_EXTRA.items() if own.get("in_all")]


def grains_model_inputs(eps, extra=None):
    """``{key: path}`` of the model datasets compared with the grains at one eps: those of the DEM comparison
    (dem_model_inputs: gas models, GITT printed and consistent, the reconstructions), BGK, the extra sets in `all`
    and the extra set ``extra``."""
    from types import SimpleNamespace

    inputs = dem_model_inputs(SimpleNamespace(eps=f"{eps:g}"))
    if "bgk" in GAS_MODELS:
        inputs["bgk"] = gf_paths.model_path("bgk")
    for name in GRAINS_SETS_IN_ALL + ([extra] if extra else []):
        inputs[f"reconstructions_{name}"] = f"results/gitt/reconstructions_{name}.nc"
    return inputs


def _grains_extra(wc):
    return wc.extra.lstrip("_") or None


rule validity_map:
    """Which model is within 5 % and 20 % of the grains in mu and Pe_max, per simulated (eps, phi); with the suffix
    _<set>, also the extra reconstruction set <set>."""
    input:
        lambda wc: sorted({p for eps in GRAINS_EPS for p in grains_model_inputs(eps, _grains_extra(wc)).values()}),
    output:
        "results/analysis/validity_map{extra}.nc",
    wildcard_constraints:
        extra="|".join(f"_{e}" for e in LIQUID_GAS_EXTRA) + "|",
    params:
        inputs=lambda wc: {f"{eps:g}": grains_model_inputs(eps, _grains_extra(wc)) for eps in GRAINS_EPS},
        code=CODE("validity_map.py"),
        grains=GRAINS_DATA,
    log:
        "results/logs/grains/validity_map{extra}.log",
    threads: 1
    localrule: True
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/validity_map.py"


#: figure -> (draw, dataset); the validity map and the GITT readings also with the suffix of every extra set
_GRAINS_FIGURES = {"stress_split": ("dem.stress_split", "results/analysis/stress_split.nc")}
for _extra in [""] + [f"_{e}" for e in LIQUID_GAS_EXTRA if e not in GRAINS_SETS_IN_ALL]:
    _GRAINS_FIGURES[f"validity_map{_extra}"] = ("dem.validity_map", f"results/analysis/validity_map{_extra}.nc")
    _GRAINS_FIGURES[f"gitt_vs_grains{_extra}"] = ("dem.gitt_vs_grains", f"results/analysis/validity_map{_extra}.nc")

for _name, (_draw, _data) in _GRAINS_FIGURES.items():

    rule:
        name:
            f"figure_{_name}"
        input:
            data=_data,
        output:
            png=report(gf_paths.figure_path(_name, "png"), caption=f"../report/{_draw.split('.')[1]}.rst",
                       category="Against the grains", labels={"figure": _name}),
            pdf=gf_paths.figure_path(_name, "pdf"),
        params:
            draw=_draw,
            code=CODE("figure.py", draw_module(_draw)),
        log:
            f"results/logs/figures/{_name}.log",
        localrule: True
        conda: "../envs/granflow.yaml"
        script:
            "../scripts/figure.py"


for _extra in LIQUID_GAS_EXTRA:
    if _extra not in GRAINS_SETS_IN_ALL:

        rule:
            name:
                f"grains_{_extra}"
            input:
                f"results/analysis/validity_map_{_extra}.nc",
                [gf_paths.figure_path(f"{n}_{_extra}", ext) for n in ("validity_map", "gitt_vs_grains") for ext in ("png", "pdf")],


#: the GITT readings of the split (names of granflow.studies.stress_split.READINGS; not imported: the module loads the
#: solver, which a parse must not pay for)
STRESS_SPLIT_READINGS = ["printed", "exact_angles"]


def stress_split_settings(reading=None):
    """Rule params: the pipeline's GITT accuracy and switches (gitt.accuracy, gitt.switches), and the reading."""
    accuracy, switches = gitt_settings(config)
    return {"accuracy": accuracy, "switches": switches, **({"reading": reading} if reading else {})}


rule stress_split_reading:
    """GITT (one reading) and sheared Enskog at every valid simulated state, beside the grains' parts."""
    output:
        "results/analysis/stress_split/{reading}.nc",
    wildcard_constraints:
        reading="|".join(STRESS_SPLIT_READINGS),
    params:
        job=lambda wc: stress_split_settings(wc.reading),
        code=CODE("stress_split.py"),
        grains=GRAINS_DATA,
    log:
        "results/logs/grains/stress_split_{reading}.log",
    benchmark:
        "results/benchmarks/grains/stress_split_{reading}.tsv"
    threads: 1
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/stress_split.py"


rule stress_split:
    """The readings of the stress split in one dataset."""
    input:
        expand("results/analysis/stress_split/{reading}.nc", reading=list(STRESS_SPLIT_READINGS)),
    output:
        "results/analysis/stress_split.nc",
    params:
        job={"readings": list(STRESS_SPLIT_READINGS)},
        code=CODE("stress_split.py"),
    log:
        "results/logs/grains/stress_split.log",
    threads: 1
    localrule: True
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/stress_split.py"


def grains_targets():
    """What `all` builds against the grains (nothing without DEM eps in the config)."""
    if not GRAINS_EPS:
        return []
    return ["results/analysis/validity_map.nc", "results/analysis/stress_split.nc"] + [
        gf_paths.figure_path(name, ext) for name in ("validity_map", "gitt_vs_grains", "stress_split")
        for ext in ("png", "pdf")]
