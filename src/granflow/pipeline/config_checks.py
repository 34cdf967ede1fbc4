"""The domain rules applied to every section of the workflow config, when it is parsed.

The scenes are checked by :func:`granflow.pipeline.checks.check_scene`; this module checks the other sections
that name a phi, an eps, a Peclet number, a preset, a knob or a reconstruction (``models``, ``presets``,
``gitt``, ``transitions``, ``liquid_gas``, ``accuracy``, ``mct``, ``dem``) with the same rules as the API:
:mod:`granflow.domain` (phi, eps, Pe, knob consistency), :func:`granflow.presets.resolve` (presets and
knobs) and :func:`granflow.dem.validity.check_protocol` (the DEM protocol).  A refusal is a
``ValueError`` naming the section, the key and the value; ``snakemake -n`` stops on it before any job
runs (``workflow/rules/common.smk``), and so does :func:`granflow.pipeline.workflow_config.load_config`.

:func:`check_config_files` refuses a config file that repeats a key in one mapping (YAML keeps the
last silently, e.g. a scene defined twice).

Cheap to import and to run (pure Python + numpy; no model is imported): it runs at every parse.
"""

from __future__ import annotations

from pathlib import Path
from typing import Iterable, Mapping

import numpy as np

from ..domain import check_pe, check_phi, check_restitution
from ..errors import InputError

__all__ = ["check_config", "check_config_files", "DuplicateKeyError", "ELASTIC_D_MAX"]

#: largest ``mct.elastic_d``: the d at which eps = 1 is computed stands in for the elastic point.
ELASTIC_D_MAX = 1e-3


class DuplicateKeyError(ValueError):
    """A config file repeats a key in one mapping."""


def _refuse(section: str, exc: Exception) -> ValueError:
    return ValueError(f"config {section}: {exc}")


def _grid(section: str, spec) -> np.ndarray:
    from ..grids import grid_values

    try:
        return grid_values(spec)
    except (ValueError, TypeError, KeyError) as exc:
        raise _refuse(section, exc) from None


def _phi(section: str, spec, model: str = "gitt") -> np.ndarray:
    values = _grid(section, spec)
    try:
        return check_phi(model, values)
    except ValueError as exc:
        raise _refuse(section, exc) from None


def _eps(section: str, spec) -> np.ndarray:
    try:
        if isinstance(spec, Mapping) and "start" in spec:  # the ends first: a log_d grid past 1 is NaN
            check_restitution(eps=[spec["start"], spec["stop"]])
        values = _grid(section, spec)
        check_restitution(eps=values)
    except ValueError as exc:
        raise _refuse(section, exc) from None
    return values


def _resolve(section: str, preset, overrides=None, table=None) -> dict:
    from ..domain import check_knobs
    from ..presets import resolve

    try:
        knobs = resolve(preset, overrides, table=table)
        check_knobs(knobs)
    except (ValueError, TypeError) as exc:
        raise _refuse(section, exc) from None
    return knobs


def _reconstructions(section: str, names) -> None:
    from .checks import _module_names

    known = _module_names("granflow.studies.reconstructions", "RECONSTRUCTIONS")
    bad = [n for n in names if known is not None and n not in known]
    if bad:
        raise ValueError(f"config {section} = {bad}: unknown reconstruction(s); known: {sorted(known)}")


def _gitt_accuracy(config: Mapping, section: str, accuracy: Mapping | None) -> dict:
    from ..domain import check_knobs
    from .gitt_jobs import gitt_settings

    try:
        resolved, switches = gitt_settings(config, {"accuracy": dict(accuracy or {})})
        check_knobs(resolved)
    except (ValueError, TypeError) as exc:
        raise _refuse(section, exc) from None
    return switches


def _check_presets(config: Mapping) -> None:
    table = config.get("presets") or None
    for name in (table or {}):
        _resolve(f"presets.{name}", name, table=table)


def _check_models(config: Mapping) -> None:
    for model, entry in (config.get("models") or {}).items():
        if (entry or {}).get("eps"):
            _eps(f"models.{model}.eps", entry["eps"])


def _check_gitt(config: Mapping, scenes: Mapping) -> None:
    from ..domain import check_knobs
    from ..gitt.switches import Switches

    switches = _gitt_accuracy(config, "gitt.accuracy", None)
    try:
        Switches(**switches)
    except (ValueError, TypeError) as exc:
        raise _refuse("gitt.switches", exc) from None
    for name, scene in scenes.items():
        if scene.gitt is not None:
            try:
                check_knobs(scene.gitt.accuracy)
            except ValueError as exc:
                raise _refuse(f"scenes.{name}.gitt.accuracy", exc) from None


def _check_transitions(config: Mapping) -> None:
    tr = config.get("transitions") or {}
    if "eps" in tr:
        _eps("transitions.eps", tr["eps"])
    if "phi_range" in tr:
        lo, hi = (float(v) for v in tr["phi_range"])
        _phi("transitions.phi_range", [lo, hi], "sheared_enskog")
        if not lo < hi:
            raise ValueError(f"config transitions.phi_range = {list(tr['phi_range'])}: the scan needs phi_min < phi_max")


def _check_liquid_gas(config: Mapping) -> None:
    lg = config.get("liquid_gas")
    if not lg:
        return
    _eps("liquid_gas.eps", lg["eps"])
    _phi("liquid_gas.phi", lg["phi"])
    _reconstructions("liquid_gas.reconstructions", lg.get("reconstructions", []))
    if "printed" not in lg.get("reconstructions", []):
        raise ValueError("config liquid_gas.reconstructions must include 'printed': the mu decomposition "
                         "(rule mu_decomposition) takes its Bagnold points, and the study compares against it")
    _gitt_accuracy(config, "liquid_gas.accuracy", lg.get("accuracy"))
    for name, extra in (lg.get("extra") or {}).items():
        where = f"liquid_gas.extra.{name}"
        _reconstructions(f"{where}.reconstructions", extra.get("reconstructions", []))
        _gitt_accuracy(config, f"{where}.accuracy", {**(lg.get("accuracy") or {}), **(extra.get("accuracy") or {})})
        if "phi" in extra:
            _phi(f"{where}.phi", extra["phi"])
        if "eps" in extra:
            _eps(f"{where}.eps", extra["eps"])
    flow = lg.get("flow")
    if flow:
        _eps("liquid_gas.flow.eps", [flow.get("eps", 0.85)])
        _phi("liquid_gas.flow.phi", flow["phi"])
        ratios = _grid("liquid_gas.flow.ratios", flow["ratios"])
        if not (ratios[0] > 0 and ratios[-1] == 1.0):
            raise ValueError(f"config liquid_gas.flow.ratios = {ratios.tolist()}: Pe/Pe_max in (0, 1], ending at 1")
        _reconstructions("liquid_gas.flow.reconstructions", flow.get("reconstructions", []))


def _check_accuracy(config: Mapping) -> None:
    acc = config.get("accuracy")
    if not acc:
        return
    from ..presets import KNOBS
    from .checks import _module_names

    table = config.get("presets") or None
    study_keys = set(_module_names("granflow.accuracy.measurement", "STUDY_KEYS") or ())
    allowed = study_keys | {"parts", "presets_compared", "gas"}
    unknown = sorted(set(acc) - allowed)
    if study_keys and unknown:
        raise ValueError(f"config accuracy: unknown key(s) {unknown}; the study takes {sorted(allowed)}")
    if "phi" in acc:
        _phi("accuracy.phi", acc["phi"])
    if "eps" in acc:
        _eps("accuracy.eps", acc["eps"])
    if "low_pe" in acc:
        try:
            check_pe("gitt", acc["low_pe"])
        except ValueError as exc:
            raise _refuse("accuracy.low_pe", exc) from None
    if "effect" in acc and acc["effect"] not in ("full", "kernel"):
        raise ValueError(f"config accuracy.effect = {acc['effect']!r}: choose full or kernel")
    for key in ("repeats",):
        if key in acc and (isinstance(acc[key], bool) or not isinstance(acc[key], int) or acc[key] < 1):
            raise ValueError(f"config accuracy.{key} = {acc[key]!r} must be a positive integer")
    reference = acc.get("reference", "reference")
    ref_knobs = _resolve("accuracy.reference", reference, table=table)
    knobs = acc.get("knobs") or {}
    special = {"grid_m", "q_cutoff"}
    for knob, values in knobs.items():
        where = f"accuracy.knobs.{knob}"
        if knob not in KNOBS and knob not in special:
            _resolve(where, reference, {knob: None}, table)  # the unknown-knob message, with close matches
        if not isinstance(values, list) or not values:
            raise ValueError(f"config {where} = {values!r}: give a non-empty list of values")
        for value in values:
            if knob == "q_cutoff":
                if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
                    raise ValueError(f"config {where} = {value!r}: the wavenumber cutoff must be > 0")
            elif knob == "grid_m":
                _resolve(where, reference, {"grid_m": value}, table)
            else:
                _resolve(where, ref_knobs, {knob: value}, table)
    for part, names in (acc.get("parts") or {}).items():
        bad = [n for n in names if n not in knobs]
        if bad:
            raise ValueError(f"config accuracy.parts.{part} = {bad}: not among accuracy.knobs ({sorted(knobs)})")
    for entry in acc.get("presets_compared") or ():
        if isinstance(entry, str):
            _resolve(f"accuracy.presets_compared.{entry}", entry, table=table)
        elif isinstance(entry, Mapping):
            for name, spec in entry.items():
                spec = dict(spec or {})
                _resolve(f"accuracy.presets_compared.{name}", spec.pop("preset", None), spec, table)
        else:
            raise ValueError(f"config accuracy.presets_compared: {entry!r} is neither a preset name nor "
                             "{name: {preset: ..., knob: value}}")
    gas = acc.get("gas") or {}
    gas_keys = set(_module_names("granflow.accuracy.measurement", "GAS_KEYS") or ())
    if gas_keys and set(gas) - gas_keys:
        raise ValueError(f"config accuracy.gas: unknown key(s) {sorted(set(gas) - gas_keys)}; it takes {sorted(gas_keys)}")
    for n in gas.get("n_scan", []):
        if isinstance(n, bool) or not isinstance(n, int) or n < 10:
            raise ValueError(f"config accuracy.gas.n_scan = {n!r} must be an integer >= 10")
    if "eps" in gas:
        _eps("accuracy.gas.eps", gas["eps"])
    if "phi_range" in gas:
        _phi("accuracy.gas.phi_range", gas["phi_range"], "sheared_enskog")


def _check_mct(config: Mapping) -> None:
    mct = config.get("mct") or {}
    if "elastic_d" in mct:
        d = mct["elastic_d"]
        try:
            check_restitution(d=d)
        except ValueError as exc:
            raise _refuse("mct.elastic_d", exc) from None
        if not float(d) <= ELASTIC_D_MAX:
            raise ValueError(f"config mct.elastic_d = {d!r}: eps = 1 is computed at d = elastic_d, a stand-in for the "
                             f"elastic point; it must be <= {ELASTIC_D_MAX:g}")
    accuracy = dict(mct.get("accuracy") or {})
    if accuracy:
        from ..presets import MCT_QUIESCENT

        preset = accuracy.pop("preset", None)
        _resolve("mct.accuracy", preset if preset is not None else dict(MCT_QUIESCENT), accuracy,
                 config.get("presets") or None)


def _check_dem(config: Mapping) -> None:
    dem = config.get("dem")
    if not dem:
        return
    from ..dem.study import kn_variant, knob_states, phi_values, production_box, protocol_options, size_phi
    from ..dem.validity import check_protocol

    box = production_box(dem)
    states = [(eps, phi, box, "") for eps in dem["eps"] for phi in phi_values(dem, eps)]
    states += [(eps, max(dem["phi"]), box, kn_variant(f)) for eps in dem["eps"] for f in dem.get("stiffness_factors", [2.0])]
    size = dem.get("size_study")
    if size:
        states += [(size["eps"], phi, b, "") for b in size["boxes"] for phi in size_phi(dem, b)]
    states += [(eps, phi, box, variant) for eps, phi, variant in knob_states(dem)]
    for eps, phi, b, variant in states:
        try:
            check_protocol(protocol_options(dem, eps, b, variant), phi, eps)
        except ValueError as exc:
            where = "dem.protocol" + (f" (variant {variant})" if variant else "") + (f" (box {b:g})" if b != box else "")
            raise _refuse(where, exc) from None
    _check_flow_curves(dem.get("flow_curves"))


def _check_flow_curves(flow: Mapping | None) -> None:
    """Every ``extra_ratios`` entry names an (eps, phi) of the flow curves, and every ``longer_sampling`` entry a
    state that runs (:func:`granflow.dem.study.flow_ratios`): a state that is not run would be a silent no-op."""
    if not flow:
        return
    from ..dem.study import flow_ratios, same_value

    grid = {"eps": [float(e) for e in flow["eps"]], "phi": [float(p) for p in flow["phi"]]}
    for key in ("extra_ratios", "longer_sampling"):
        for k, entry in enumerate(flow.get(key) or []):
            where = f"dem.flow_curves.{key}[{k}]"
            for name, values in grid.items():
                if not any(same_value(entry[name], v) for v in values):
                    raise _refuse(where, ValueError(f"{name} = {entry[name]} is not one of flow_curves.{name} = {values}"))
            if key == "longer_sampling":
                run = flow_ratios({"flow_curves": flow}, float(entry["eps"]), float(entry["phi"]))
                missing = [r for r in entry["ratios"] if not any(same_value(r, q) for q in run)]
                if missing:
                    raise _refuse(where, ValueError(
                        f"ratios {missing} are not run at eps = {entry['eps']}, phi = {entry['phi']} (its ratios: {run}; "
                        "add them to flow_curves.ratios or extra_ratios)"))


def check_config(config: Mapping, scenes: Mapping | None = None) -> None:
    """Every section's phi, eps, Pe, presets, knobs, reconstructions and DEM protocol (module docstring).

    ``scenes`` are the parsed scenes (:func:`granflow.pipeline.scenes.load_scenes`; parsed here when not given),
    whose GITT accuracies are checked too.

    Raises
    ------
    ValueError
        ``config <section>[.<key>]: ...`` with the value.
    """
    if scenes is None:
        from .scenes import load_scenes

        scenes = load_scenes(config)
    _check_gitt(config, scenes)
    for check in (_check_presets, _check_models, _check_transitions, _check_liquid_gas, _check_accuracy,
                  _check_mct, _check_dem):
        check(config)


def _duplicate_checking_loader():
    import yaml

    class Loader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
        pass

    def construct_mapping(loader, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            key = loader.construct_object(key_node, deep=deep)
            if key in seen:
                raise DuplicateKeyError(f"duplicate key {key!r} at line {key_node.start_mark.line + 1} "
                                        f"(first at line {seen[key] + 1}): YAML would keep only the last one")
            seen[key] = key_node.start_mark.line
        return yaml.constructor.SafeConstructor.construct_mapping(loader, node, deep=deep)

    Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, construct_mapping)
    return Loader


def check_config_files(paths: Iterable) -> None:
    """Refuse a config file (YAML or JSON) that repeats a key in one mapping.

    Raises
    ------
    DuplicateKeyError
        Naming the file, the key and both lines.
    """
    import yaml

    loader = _duplicate_checking_loader()
    for path in paths:
        text = Path(path).read_text(encoding="utf-8")
        try:
            yaml.load(text, Loader=loader)  # noqa: S506 (a SafeLoader subclass)
        except DuplicateKeyError as exc:
            raise DuplicateKeyError(f"config file {path}: {exc}") from None
        except yaml.YAMLError:
            pass  # not YAML: Snakemake's own loader reports it
