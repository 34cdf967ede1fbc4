# The models against the simulated grains, read from the versioned DEM reference (src/granflow/data/dem_reference.nc:
# no LAMMPS run; params `grains` reruns a job when the reference changes). In `all`.
# * validity_map: per simulated (eps, phi) and model, the deviation of mu and Pe_max from the grains and whether it is
#   within 5 % and 20 % beyond two DEM standard errors (granflow.dem.agreement) -> results/analysis/validity_map.nc.

GRAINS_EPS = [float(e) for e in (config.get("dem") or {}).get("eps", [])]


def grains_model_inputs(eps):
    """``{key: path}`` of the model datasets compared with the grains at one eps: those of the DEM comparison
    (dem_model_inputs: gas models, GITT printed and consistent, the reconstructions) and BGK."""
    from types import SimpleNamespace

    inputs = dem_model_inputs(SimpleNamespace(eps=f"{eps:g}"))
    if "bgk" in GAS_MODELS:
        inputs["bgk"] = gf_scenes.model_path("bgk")
    return inputs


rule validity_map:
    """Which model is within 5 % and 20 % of the grains in mu and Pe_max, per simulated (eps, phi)."""
    input:
        lambda wc: sorted({p for eps in GRAINS_EPS for p in grains_model_inputs(eps).values()}),
    output:
        "results/analysis/validity_map.nc",
    params:
        inputs=lambda wc: {f"{eps:g}": grains_model_inputs(eps) for eps in GRAINS_EPS},
        code=CODE("validity_map.py"),
        grains=GRAINS_DATA,
    log:
        "results/logs/grains/validity_map.log",
    threads: 1
    localrule: True
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/validity_map.py"


#: figure -> (draw, dataset)
_GRAINS_FIGURES = {"validity_map": ("dem.validity_map", "results/analysis/validity_map.nc")}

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


def grains_targets():
    """What `all` builds against the grains (nothing without DEM eps in the config)."""
    if not GRAINS_EPS:
        return []
    return ["results/analysis/validity_map.nc"] + [
        gf_paths.figure_path(name, ext) for name in _GRAINS_FIGURES for ext in ("png", "pdf")]
