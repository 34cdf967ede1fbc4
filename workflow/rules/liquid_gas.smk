# The liquid-gas study (docs/liquid_gas.md): what GITT needs for the paper's maximum of the Bagnold mu(phi).
# * mu_decomposition: per (eps, phi) at the Bagnold point (read from the `printed` reconstruction), mu split into
#   tau^E/P, tau^K/P, P^K1/P0, P^K2/P0, the Weissenberg number and the accumulation strains
#   (granflow.studies.mechanism), one job;
# * reconstructions: the Bagnold mu(phi) of every reconstruction of granflow.studies.reconstructions, one job per
#   reconstruction, assembled with the summary (maximum, mu < 1, mu(I) fit) into results/gitt/reconstructions.nc;
#   the readings of `liquid_gas.stored` come from the versioned src/granflow/data/gitt_reconstructions.nc instead
#   (`snakemake -j2 liquid_gas_stored -R reconstructions_stored` recomputes them and writes that file; docs/liquid_gas.md §5);
# * liquid_gas_flow (not in `all`): the figMas85 flow curves of every reconstruction and their master-curve x0.
# Settings: `liquid_gas:` in config.yaml; accuracy defaults to gitt.accuracy.

from granflow.pipeline import versioned as gf_versioned

LIQUID_GAS = config.get("liquid_gas") or {}
LIQUID_GAS_NAMES = list(LIQUID_GAS.get("reconstructions", []))
#: extra reconstruction sets with their own accuracy (e.g. the costly two-time kernel), in `all` only with in_all
LIQUID_GAS_EXTRA = dict(LIQUID_GAS.get("extra") or {})


def liquid_gas_settings(name=None, extra=None):
    """Rule params: the grids, the accuracy knobs (gitt.accuracy unless liquid_gas.accuracy, then the extra
    set's accuracy) and the switches."""
    accuracy = {**(LIQUID_GAS.get("accuracy") or {}), **((LIQUID_GAS_EXTRA.get(extra) or {}).get("accuracy") or {})}
    accuracy, switches = gitt_settings(config, {"accuracy": accuracy})
    own = LIQUID_GAS_EXTRA.get(extra) or {}
    out = {"phi": grid_values(own.get("phi", LIQUID_GAS["phi"])).tolist(),
           "eps": grid_values(own.get("eps", LIQUID_GAS["eps"])).tolist(),
           "accuracy": accuracy, "switches": switches}
    if name is not None:
        out["reconstruction"] = name
    return out


#: the versioned file of the stored readings, in the checkout whatever the working directory (-d)
STORED_RECONSTRUCTIONS_FILE = str(Path(workflow.basedir) / "src/granflow/data/gitt_reconstructions.nc")
#: the readings of `liquid_gas.stored` (the target liquid_gas_stored computes them) and those `all` takes from the
#: versioned file: all of them when the file was computed at this study's grids, accuracy and switches, none otherwise
#: (e.g. `--config preset=precise`: `all` then computes every reading)
STORED_NAMES = [n for n in LIQUID_GAS.get("stored", []) if n in LIQUID_GAS_NAMES]
LIQUID_GAS_STORED = STORED_NAMES if STORED_NAMES and gf_versioned.computed_at(
    STORED_RECONSTRUCTIONS_FILE, liquid_gas_settings(), ("phi", "eps", "accuracy", "switches")) else []
LIQUID_GAS_COMPUTED = [n for n in LIQUID_GAS_NAMES if n not in LIQUID_GAS_STORED]


def liquid_gas_flow_settings():
    flow = dict(LIQUID_GAS.get("flow") or {})
    return {**liquid_gas_settings(), "flow_phi": grid_values(flow["phi"]).tolist(),
            "flow_eps": float(flow.get("eps", 0.85)), "ratios": grid_values(flow["ratios"]).tolist(),
            "reconstructions": list(flow.get("reconstructions", LIQUID_GAS_NAMES)),
            "threshold": float((config.get("master_curve") or {}).get("threshold", 0.05))}


rule mu_decomposition:
    """mu = (tau^E + tau^K)/(P0 + P^K) taken apart at the Bagnold point, with Wi and accumulation strains; the
    Bagnold points are those of the `printed` reconstruction (same grid, switches and accuracy)."""
    input:
        bagnold="results/gitt/reconstructions/printed.nc",
    output:
        "results/gitt/mu_decomposition.nc",
    params:
        job=liquid_gas_settings(),
        code=CODE("liquid_gas.py"),
    log:
        "results/logs/liquid_gas/mu_decomposition.log",
    benchmark:
        "results/benchmarks/liquid_gas/mu_decomposition.tsv"
    threads: 1
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/liquid_gas.py"


rule reconstruction:
    """The Bagnold mu(phi) of one reconstruction at every eps of the study."""
    output:
        "results/gitt/reconstructions/{reconstruction}.nc",
    wildcard_constraints:
        reconstruction="|".join(LIQUID_GAS_NAMES) or "no_reconstruction",
    params:
        job=lambda wc: liquid_gas_settings(wc.reconstruction),
        code=CODE("liquid_gas.py"),
    log:
        "results/logs/liquid_gas/reconstruction_{reconstruction}.log",
    benchmark:
        "results/benchmarks/liquid_gas/reconstruction_{reconstruction}.tsv"
    threads: 1
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/liquid_gas.py"


rule reconstruction_extra:
    """The Bagnold mu(phi) of one reconstruction of an extra set (liquid_gas.extra) at that set's accuracy."""
    output:
        "results/gitt/reconstructions_{extra}/{reconstruction}.nc",
    wildcard_constraints:
        extra="|".join(LIQUID_GAS_EXTRA) or "no_extra",
    params:
        job=lambda wc: liquid_gas_settings(wc.reconstruction, wc.extra),
        code=CODE("liquid_gas.py"),
    log:
        "results/logs/liquid_gas/reconstruction_{extra}_{reconstruction}.log",
    benchmark:
        "results/benchmarks/liquid_gas/reconstruction_{extra}_{reconstruction}.tsv"
    threads: 1
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/liquid_gas.py"


def _reconstruction_inputs(wc):
    if not wc.get("extra"):
        return expand("results/gitt/reconstructions/{reconstruction}.nc", reconstruction=LIQUID_GAS_COMPUTED)
    names = LIQUID_GAS_EXTRA[wc.extra]["reconstructions"]
    return expand(f"results/gitt/reconstructions_{wc.extra}/{{reconstruction}}.nc", reconstruction=names)


rule reconstructions_extra:
    """An extra set in one dataset, with the summary (target `liquid_gas_<set>`, not in `all`)."""
    input:
        _reconstruction_inputs,
    output:
        "results/gitt/reconstructions_{extra}.nc",
    wildcard_constraints:
        extra="|".join(LIQUID_GAS_EXTRA) or "no_extra",
    params:
        job={"step": "assemble"},
        code=CODE("liquid_gas.py"),
    log:
        "results/logs/liquid_gas/reconstructions_{extra}.log",
    threads: 1
    localrule: True
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/liquid_gas.py"


for _extra in LIQUID_GAS_EXTRA:

    rule:
        name:
            f"liquid_gas_{_extra}"
        input:
            f"results/gitt/reconstructions_{_extra}.nc",
            gf_paths.figure_path(f"reconstruction_map_{_extra}", "png"),


rule reconstructions:
    """All reconstructions in one dataset, with the summary: interior maximum, mu < 1, mu(I) fit; the stored readings
    from the versioned file (params `job.stored_data`: a new file reassembles)."""
    input:
        _reconstruction_inputs,
    output:
        "results/gitt/reconstructions.nc",
    params:
        job={"step": "assemble", "names": LIQUID_GAS_NAMES, "stored": LIQUID_GAS_STORED,
             "stored_data": _file_digest(STORED_RECONSTRUCTIONS_FILE) if LIQUID_GAS_STORED else "none"},
        code=CODE("liquid_gas.py"),
    log:
        "results/logs/liquid_gas/reconstructions.log",
    threads: 1
    localrule: True
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/liquid_gas.py"


rule reconstructions_stored:
    """The versioned readings of `liquid_gas.stored` (their Bagnold points on the study's grid, at its accuracy)."""
    input:
        expand("results/gitt/reconstructions/{reconstruction}.nc", reconstruction=STORED_NAMES),
    output:
        STORED_RECONSTRUCTIONS_FILE,
    params:
        job={"step": "stored", "names": STORED_NAMES, **liquid_gas_settings()},
        code=CODE("liquid_gas.py"),
    log:
        "results/logs/liquid_gas/reconstructions_stored.log",
    threads: 1
    localrule: True
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/liquid_gas.py"


rule liquid_gas_stored:
    """Target: the stored readings' versioned file (`snakemake -j2 liquid_gas_stored -R reconstructions_stored`
    recomputes it; without -R only a change of code or config does; not in `all`, which reads the file)."""
    input:
        STORED_RECONSTRUCTIONS_FILE,


rule liquid_gas_flow_curves:
    """figMas85 flow curves of every reconstruction and their master-curve collapse (x0)."""
    output:
        "results/gitt/reconstructions_flow.nc",
    params:
        job={"step": "flow", **liquid_gas_flow_settings()} if LIQUID_GAS.get("flow") else {},
        code=CODE("liquid_gas.py"),
    log:
        "results/logs/liquid_gas/reconstructions_flow.log",
    benchmark:
        "results/benchmarks/liquid_gas/reconstructions_flow.tsv"
    threads: 2
    conda: "../envs/granflow.yaml"
    script:
        "../scripts/liquid_gas.py"


rule liquid_gas_flow:
    """Target: the flow-curve part of the liquid-gas study (`snakemake -j2 liquid_gas_flow`; not in `all`)."""
    input:
        "results/gitt/reconstructions_flow.nc",


_FIGURES = [("mu_decomposition", "mu_decomposition", ["results/gitt/mu_decomposition.nc"]),
            ("reconstruction_map", "reconstruction_map", ["results/gitt/reconstructions.nc"])]
_FIGURES += [(f"reconstruction_map_{e}", "reconstruction_map", [f"results/gitt/reconstructions_{e}.nc"])
             for e in LIQUID_GAS_EXTRA]

for _name, _draw, _inputs in _FIGURES:

    rule:
        name:
            f"figure_{_name}"
        input:
            data=_inputs[0],
        output:
            png=report(gf_paths.figure_path(_name, "png"), caption=f"../report/{_draw}.rst", category="Liquid-gas study",
                       labels={"figure": _name}),
            pdf=gf_paths.figure_path(_name, "pdf"),
        params:
            draw=f"liquid_gas.{_draw}",
            code=CODE("figure.py", draw_module("liquid_gas")),
            grains=GRAINS_DATA,
        log:
            f"results/logs/figures/{_name}.log",
        localrule: True
        conda: "../envs/granflow.yaml"
        script:
            "../scripts/figure.py"


def liquid_gas_targets():
    """What `all` builds of the study (nothing without a liquid_gas: section)."""
    if not LIQUID_GAS_NAMES:
        return []
    in_all = [e for e, own in LIQUID_GAS_EXTRA.items() if own.get("in_all")]
    return ["results/gitt/mu_decomposition.nc", "results/gitt/reconstructions.nc"] + [
        f"results/gitt/reconstructions_{e}.nc" for e in in_all] + [
        gf_paths.figure_path(n, ext) for n in ("mu_decomposition", "reconstruction_map") for ext in ("png", "pdf")]
