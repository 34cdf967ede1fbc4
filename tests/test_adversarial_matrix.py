"""The adversarial matrix: inputs a new user might try, each with its exact outcome.

Every case asserts one of: a refusal whose message names the key and the value, a status in the
result, or a rebuilt/refused file.  Families: the config sections (parsed as Snakemake parses them,
:func:`granflow.pipeline.workflow_config.load_config`), the DEM protocol and states (:mod:`granflow.dem.validity`),
the API (:func:`granflow.evaluate`, :func:`granflow.bagnold`, :func:`granflow.sweep`), the command line
(the same refusals as the API, with the same message) and the result files (:mod:`granflow.io`).
Fast: no GITT solve beyond a draft Bagnold point, no LAMMPS, no Snakemake run (the dry runs are in
``tests/workflow/test_config_refusals.py``).
"""

from __future__ import annotations

import copy
import functools
import math
from pathlib import Path

import numpy as np
import pytest

import granflow
from granflow.pipeline.workflow_config import load_config

REPO = Path(__file__).resolve().parents[1]

# --- 1. config sections ---------------------------------------------------------------------------

#: (id, YAML merged over config.yaml, strings the refusal must contain: the key and the value)
CONFIG_REFUSED = [
    # liquid_gas
    ("liquid_gas phi past rcp", "liquid_gas: {phi: [0.3, 0.7]}", ["liquid_gas.phi", "phi = [0.7]", "0.64"]),
    ("liquid_gas phi 0", "liquid_gas: {phi: [0.0, 0.3]}", ["liquid_gas.phi", "phi = [0.0]"]),
    ("liquid_gas eps 1.5", "liquid_gas: {eps: [0.85, 1.5]}", ["liquid_gas.eps", "eps = [1.5]"]),
    ("liquid_gas eps 1", "liquid_gas: {eps: [1.0]}", ["liquid_gas.eps", "eps = [1.0]"]),
    ("liquid_gas eps negative", "liquid_gas: {eps: [-0.2]}", ["liquid_gas.eps", "eps = [-0.2]"]),
    ("liquid_gas unknown reconstruction", "liquid_gas: {reconstructions: [printed, printd]}",
     ["liquid_gas.reconstructions", "printd"]),
    ("liquid_gas preset typo", "liquid_gas: {accuracy: {preset: standrad}}", ["liquid_gas.accuracy", "standrad"]),
    ("liquid_gas h0 above t_max", "liquid_gas: {accuracy: {h0: 1.0e+11}}", ["liquid_gas.accuracy", "h0 = 1e+11", "t_max"]),
    ("liquid_gas N_min above N_max", "liquid_gas: {accuracy: {min_points_per_block: 2048, max_points_per_block: 1024}}",
     ["liquid_gas.accuracy", "min_points_per_block = 2048", "max_points_per_block = 1024"]),
    ("liquid_gas pe_max_rtol 0.5", "liquid_gas: {accuracy: {pe_max_rtol: 0.5}}", ["liquid_gas.accuracy", "pe_max_rtol = 0.5"]),
    ("liquid_gas extra reconstruction", "liquid_gas: {extra: {two_time: {reconstructions: [nope]}}}",
     ["liquid_gas.extra.two_time.reconstructions", "nope"]),
    ("liquid_gas extra phi", "liquid_gas: {extra: {angles: {reconstructions: [printed], phi: [0.2, 0.9]}}}",
     ["liquid_gas.extra.angles.phi", "0.9"]),
    ("liquid_gas extra accuracy", "liquid_gas: {extra: {angles: {reconstructions: [printed], accuracy: {points_per_block: 18}}}}",
     ["points_per_block", "18"]),
    ("liquid_gas flow phi", "liquid_gas: {flow: {phi: [0.3, 0.65]}}", ["liquid_gas.flow.phi", "0.65"]),
    ("liquid_gas flow ratios", "liquid_gas: {flow: {ratios: [0.1, 0.5]}}", ["liquid_gas.flow.ratios", "0.5"]),
    ("liquid_gas flow eps 1", "liquid_gas: {flow: {eps: 1.0}}", ["liquid_gas.flow.eps", "1.0"]),
    ("liquid_gas flow reconstruction", "liquid_gas: {flow: {reconstructions: [bogus]}}",
     ["liquid_gas.flow.reconstructions", "bogus"]),
    # transitions
    ("transitions eps to 1.5", "transitions: {eps: {start: 0.5, stop: 1.5, num: 5}}", ["transitions.eps", "1.5"]),
    ("transitions eps 1", "transitions: {eps: [0.5, 1.0]}", ["transitions.eps", "eps = [1.0]"]),
    ("transitions eps negative", "transitions: {eps: [-0.1]}", ["transitions.eps", "-0.1"]),
    ("transitions reversed phi_range", "transitions: {phi_range: [0.5, 0.1]}", ["transitions.phi_range", "[0.5, 0.1]"]),
    ("transitions empty phi_range", "transitions: {phi_range: [0.3, 0.3]}", ["transitions.phi_range", "[0.3, 0.3]"]),
    ("transitions phi_range past rcp", "transitions: {phi_range: [0.001, 0.9]}", ["phi_range", "0.9"]),
    ("transitions n_scan", "transitions: {n_scan: 5}", ["n_scan", "5"]),
    # accuracy
    ("accuracy phi 0.9", "accuracy: {phi: [0.3, 0.9]}", ["accuracy.phi", "0.9"]),
    ("accuracy eps 1", "accuracy: {eps: [0.85, 1.0]}", ["accuracy.eps", "eps = [1.0]"]),
    ("accuracy eps 1.2", "accuracy: {eps: [1.2]}", ["accuracy.eps", "1.2"]),
    ("accuracy knob typo", "accuracy: {knobs: {points_per_blok: [64]}}", ["accuracy.knobs.points_per_blok", "points_per_block"]),
    ("accuracy knob value", "accuracy: {knobs: {points_per_block: [18]}}", ["accuracy.knobs.points_per_block", "18"]),
    ("accuracy knob h0", "accuracy: {knobs: {h0: [1.0e+11]}}", ["accuracy.knobs.h0", "t_max"]),
    ("accuracy knob empty", "accuracy: {knobs: {h0: []}}", ["accuracy.knobs.h0", "non-empty"]),
    ("accuracy q_cutoff", "accuracy: {knobs: {q_cutoff: [-1]}}", ["accuracy.knobs.q_cutoff", "-1"]),
    ("accuracy low_pe negative", "accuracy: {low_pe: -1.0}", ["accuracy.low_pe", "-1.0"]),
    ("accuracy low_pe zero", "accuracy: {low_pe: 0.0}", ["accuracy.low_pe", "0.0"]),
    ("accuracy reference typo", "accuracy: {reference: referense}", ["accuracy.reference", "referense"]),
    ("accuracy parts", "accuracy: {parts: {time_grid: [bogus]}}", ["accuracy.parts.time_grid", "bogus"]),
    ("accuracy presets_compared name", "accuracy: {presets_compared: [drafty]}", ["presets_compared", "drafty"]),
    ("accuracy presets_compared knob", "accuracy: {presets_compared: [{x: {preset: standard, h0: -1.0}}]}",
     ["presets_compared.x", "h0", "-1.0"]),
    ("accuracy unknown key", "accuracy: {phii: [0.3]}", ["accuracy", "phii"]),
    ("accuracy gas key", "accuracy: {gas: {nscan: [40]}}", ["accuracy.gas", "nscan"]),
    ("accuracy gas n_scan", "accuracy: {gas: {n_scan: [5]}}", ["accuracy.gas.n_scan", "5"]),
    ("accuracy effect", "accuracy: {effect: enskog}", ["accuracy.effect", "enskog"]),
    ("accuracy repeats", "accuracy: {repeats: 0}", ["accuracy.repeats", "0"]),
    # mct
    ("mct elastic_d 5", "mct: {elastic_d: 5}", ["mct.elastic_d", "5"]),
    ("mct elastic_d 0.01", "mct: {elastic_d: 0.01}", ["mct.elastic_d", "0.01"]),
    ("mct elastic_d 0", "mct: {elastic_d: 0}", ["elastic_d", "0"]),
    ("mct preset typo", "mct: {accuracy: {preset: standrad}}", ["mct.accuracy", "standrad"]),
    ("mct h0 above t_max", "mct: {accuracy: {h0: 1.0e+11}}", ["mct.accuracy", "h0 = 1e+11", "t_max"]),
    ("mct rtol", "mct: {accuracy: {rtol: 0.5}}", ["mct.accuracy", "rtol = 0.5"]),
    ("mct decay threshold", "mct: {accuracy: {decay_threshold: 2.0}}", ["mct.accuracy", "decay_threshold = 2.0"]),
    ("mct points per block", "mct: {accuracy: {points_per_block: 18}}", ["points_per_block", "18"]),
    # dem
    ("dem steps_per_contact 2", "dem: {protocol: {steps_per_contact: 2}}", ["steps_per_contact", "2"]),
    ("dem steps_per_contact 12", "dem: {protocol: {steps_per_contact: 12}}", ["dem.protocol", "steps_per_contact = 12"]),
    ("dem kn 10", "dem: {protocol: {kn: 10}}", ["dem.protocol", "kn = 10"]),
    ("dem kn 100", "dem: {protocol: {kn: 100}}", ["dem.protocol", "kn = 100"]),
    ("dem box 3", "dem: {box: 3}", ["dem.protocol", "box = 3"]),
    ("dem box 4.9", "dem: {box: 4.9}", ["dem.protocol", "box = 4.9"]),
    ("dem box 5 dilute", "dem: {box: 5.0, phi: [0.05, 0.3]}", ["dem.protocol", "box = 5.0", "12 spheres"]),
    ("dem eps 1", "dem: {eps: [1.0]}", ["eps", "1.0"]),
    ("dem phi 0.7", "dem: {phi: [0.7]}", ["phi", "0.7"]),
    ("dem insert_phi 0", "dem: {protocol: {insert_phi: 0}}", ["insert_phi", "0"]),
    ("dem n_blocks 0", "dem: {protocol: {n_blocks: 0}}", ["n_blocks", "0"]),
    ("dem seed 0", "dem: {protocol: {seed: 0}}", ["seed", "0"]),
    ("dem short run", "dem: {protocol: {sample_strain: 1.0}}", ["dem.protocol", "chunk_strain", "chunks"]),
    ("dem stiffness factor 1", "dem: {stiffness_factors: [1.0]}", ["stiffness_factors", "1.0"]),
    ("dem extra ratio past 1", "dem: {flow_curves: {extra_ratios: [{eps: 0.99, phi: 0.1, ratios: [1.5]}]}}",
     ["extra_ratios", "1.5"]),
    ("dem extra ratios at an eps not run", "dem: {flow_curves: {extra_ratios: [{eps: 0.9, phi: 0.1, ratios: [0.5]}]}}",
     ["dem.flow_curves.extra_ratios[0]", "eps = 0.9", "0.85, 0.99"]),
    ("dem longer sampling of a ratio not run",
     "dem: {flow_curves: {longer_sampling: [{eps: 0.99, phi: 0.3, ratios: [0.525], sample_collisions: 400}]}}",
     ["dem.flow_curves.longer_sampling[0]", "[0.525]", "phi = 0.3"]),
    # gitt
    ("gitt h0 above t_max", "gitt: {accuracy: {h0: 1.0e+11}}", ["h0 = 1e+11", "t_max"]),
    ("gitt preset typo", "gitt: {accuracy: {preset: standrad}}", ["standrad", "standard"]),
    ("gitt N_min above N_max", "gitt: {accuracy: {min_points_per_block: 512, max_points_per_block: 256}}",
     ["min_points_per_block = 512", "max_points_per_block = 256"]),
    ("gitt pe_max_rtol 0.5", "gitt: {accuracy: {pe_max_rtol: 0.5}}", ["pe_max_rtol = 0.5"]),
    ("gitt rtol", "gitt: {accuracy: {rtol: 0.2}}", ["rtol = 0.2"]),
    ("gitt fine_grid_phi", "gitt: {accuracy: {fine_grid_phi: 0.9}}", ["fine_grid_phi = 0.9"]),
    ("gitt kappa", "gitt: {switches: {kappa: 2.0}}", ["kappa", "2.0"]),
    ("gitt pipeline preset typo", "preset: standrad", ["standrad"]),
    # presets and models
    ("extra preset h0", "presets: {mine: {h0: 1.0e+11}}", ["presets.mine", "h0 = 1e+11"]),
    ("extra preset redefines standard", "presets: {standard: {h0: 1.0e-4}}", ["standard", "built in"]),
    ("extra preset knob typo", "presets: {mine: {hzero: 1.0e-4}}", ["presets.mine", "hzero"]),
    ("models eps 1", "models: {sheared_enskog: {eps: [1.0]}}", ["eps", "1.0"]),
    # scenes
    ("fixed_pe scene without pe", "scenes: {figNew: {figure: figNew, draw: gitt.correlators, models: [gitt], "
     "eps: [0.85], phi: [0.3], gitt: {run: fixed_pe, correlators: true}}}", ["figNew", "gitt.pe"]),
    ("gas scene eps 1", "scenes: {figMuS1: {eps: [0.85, 1.0]}}", ["figMuS1", "eps = 1"]),
    ("gitt scene phi 0.7", "scenes: {figMu85: {phi: [0.3, 0.7]}}", ["figMu85", "phi = [0.7]"]),
]

#: (id, the whole text of a second config file, strings of the refusal)
DUPLICATES = [
    ("duplicate scene", "scenes:\n  figMuS1: {eps: [0.85]}\n  figMuS1: {eps: [0.9]}\n", ["duplicate key 'figMuS1'", "line 3", "line 2"]),
    ("duplicate top-level key", "preset: draft\npreset: precise\n", ["duplicate key 'preset'", "line 2"]),
    ("duplicate nested key", "dem:\n  protocol:\n    kn: 4.0e+5\n    kn: 10\n", ["duplicate key 'kn'", "line 4"]),
]

#: configs that are valid: the outcome is acceptance (the checks refuse nothing that is right)
CONFIG_ACCEPTED = [
    ("nothing changed", ""),
    ("liquid_gas inside the domain", "liquid_gas: {phi: [0.1, 0.63], eps: [0.5, 0.999]}"),
    ("points_per_block below the preset's N_min fixes N", "gitt: {accuracy: {points_per_block: 64}}"),
    ("dem at a small valid box", "dem: {box: 6.0, phi: [0.3], knobs: {phi: [0.3]}}"),
    ("mct elastic_d 1e-6", "mct: {elastic_d: 1.0e-6}"),
]


@functools.lru_cache(maxsize=1)
def _base_config() -> dict:
    return load_config([REPO / "config.yaml"], REPO / "workflow")


def _load(tmp_path, text, whole=False):
    """The config.yaml + ``text`` as Snakemake parses it: the files (repeated keys), the schema, the scenes
    and the other sections.  config.yaml itself is read and validated once (the YAML parse is the slow
    part); the merged config is checked against the schema with jsonschema directly (the dry runs of
    tests/workflow/test_config_refusals.py show Snakemake's own messages)."""
    import yaml
    from snakemake.utils import update_config

    from granflow.pipeline.config_checks import check_config, check_config_files
    from granflow.pipeline.scenes import load_scenes

    path = tmp_path / "override.yaml"
    path.write_text(text if whole else (text + "\n" if text else "{}\n"))
    check_config_files([path])
    config = copy.deepcopy(_base_config())
    update_config(config, yaml.safe_load(path.read_text()) or {})
    _validate_schema(config)
    check_config(config, load_scenes(config))
    return config


def _validate_schema(config):
    import jsonschema
    import yaml

    schema = _schema()
    errors = sorted(jsonschema.Draft202012Validator(schema).iter_errors(config), key=str)
    if errors:  # what snakemake.utils.validate reports: the key path and the schema's complaint
        raise ValueError("; ".join(f"{'.'.join(map(str, e.absolute_path))}: {e.message}" for e in errors))


@functools.lru_cache(maxsize=1)
def _schema():
    import yaml

    return yaml.safe_load((REPO / "workflow" / "schemas" / "config.schema.yaml").read_text())


@pytest.mark.parametrize("case, text, expected", CONFIG_REFUSED, ids=[c[0] for c in CONFIG_REFUSED])
def test_config_section_refused(tmp_path, case, text, expected):
    with pytest.raises(ValueError) as info:
        _load(tmp_path, text)
    for word in expected:
        assert word in str(info.value), f"{case}: {word!r} not in {info.value}"


@pytest.mark.parametrize("case, text, expected", DUPLICATES, ids=[c[0] for c in DUPLICATES])
def test_duplicate_config_key_refused(tmp_path, case, text, expected):
    with pytest.raises(ValueError) as info:
        _load(tmp_path, text, whole=True)
    for word in expected:
        assert word in str(info.value), f"{case}: {word!r} not in {info.value}"


@pytest.mark.parametrize("case, text", CONFIG_ACCEPTED, ids=[c[0] for c in CONFIG_ACCEPTED])
def test_config_accepted(tmp_path, case, text):
    assert "scenes" in _load(tmp_path, text)


# --- 2. the DEM protocol: refused before LAMMPS starts, naming the knob and its value --------------

#: (id, ShearProtocol overrides, phi, eps, strings of the refusal)
DEM_REFUSED = [
    ("steps_per_contact 2", {"steps_per_contact": 2}, 0.3, 0.85, ["steps_per_contact = 2", "below 20"]),
    ("steps_per_contact 0", {"steps_per_contact": 0}, 0.3, 0.85, ["steps_per_contact = 0"]),
    ("steps_per_contact 19", {"steps_per_contact": 19}, 0.3, 0.85, ["steps_per_contact = 19"]),
    ("steps_per_contact float", {"steps_per_contact": 50.0}, 0.3, 0.85, ["steps_per_contact = 50.0", "integer"]),
    ("kn 10", {"kn": 10.0}, 0.3, 0.85, ["kn = 10.0", "overlap"]),
    ("kn 100", {"kn": 100.0}, 0.3, 0.85, ["kn = 100.0", "overlap"]),
    ("kn 1e4", {"kn": 1e4}, 0.3, 0.85, ["kn = 10000.0", "overlap"]),
    ("kn 0", {"kn": 0.0}, 0.3, 0.85, ["kn = 0.0"]),
    ("kn negative", {"kn": -2e5}, 0.3, 0.85, ["kn = -200000.0"]),
    ("kn nan", {"kn": math.nan}, 0.3, 0.85, ["kn = nan"]),
    ("box 3 at 0.58", {"box": 3.0}, 0.58, 0.85, ["box = 3.0"]),
    ("box 1", {"box": 1.0}, 0.3, 0.85, ["box = 1.0"]),
    ("box 0", {"box": 0.0}, 0.3, 0.85, ["box = 0.0"]),
    ("box -5", {"box": -5.0}, 0.3, 0.85, ["box = -5.0"]),
    ("box 6 dilute", {"box": 6.0}, 0.05, 0.85, ["box = 6.0", "21 spheres", "phi = 0.05"]),
    ("eps 1", {}, 0.3, 1.0, ["eps = 1.0"]),
    ("eps 0", {}, 0.3, 0.0, ["eps = 0.0"]),
    ("eps 1.2", {}, 0.3, 1.2, ["eps = 1.2"]),
    ("eps nan", {}, 0.3, math.nan, ["eps = nan"]),
    ("phi 0", {}, 0.0, 0.85, ["phi = 0.0"]),
    ("phi 0.64", {}, 0.64, 0.85, ["phi = 0.64"]),
    ("phi bool", {}, True, 0.85, ["phi = True"]),
    ("insert_phi 0", {"insert_phi": 0.0}, 0.3, 0.85, ["insert_phi = 0.0"]),
    ("insert_phi 0.5", {"insert_phi": 0.5}, 0.3, 0.85, ["insert_phi = 0.5"]),
    ("n_blocks 0", {"n_blocks": 0}, 0.3, 0.85, ["n_blocks = 0"]),
    ("n_blocks 3", {"n_blocks": 3}, 0.3, 0.85, ["n_blocks = 3"]),
    ("n_blocks above the sample", {"n_blocks": 500}, 0.3, 0.85, ["n_blocks = 500"]),
    ("seed 0", {"seed": 0}, 0.3, 0.85, ["seed = 0"]),
    ("bins 1", {"bins": 1}, 0.3, 0.85, ["bins = 1"]),
    ("max_extensions -1", {"max_extensions": -1}, 0.3, 0.85, ["max_extensions = -1"]),
    ("snapshots 0", {"snapshots_per_chunk": 0}, 0.3, 0.85, ["snapshots_per_chunk = 0"]),
    ("chunk_strain 0", {"chunk_strain": 0.0}, 0.3, 0.85, ["chunk_strain = 0.0"]),
    ("sample_strain 0", {"sample_strain": 0.0}, 0.3, 0.85, ["sample_strain = 0.0"]),
    ("too few chunks", {"transient_strain": 2.0, "sample_strain": 5.0}, 0.3, 0.85, ["chunk_strain = 0.1", "70 chunks"]),
    ("compress_time 0", {"compress_time": 0.0}, 0.3, 0.85, ["compress_time = 0.0"]),
    ("density tolerance 0", {"density_tolerance": 0.0}, 0.3, 0.85, ["density_tolerance = 0.0"]),
]


@pytest.mark.parametrize("case, overrides, phi, eps, expected", DEM_REFUSED, ids=[c[0] for c in DEM_REFUSED])
def test_dem_protocol_refused_before_lammps(case, overrides, phi, eps, expected):
    from granflow.dem.protocol import ShearProtocol
    from granflow.dem.shear import run_shear

    with pytest.raises(ValueError) as info:
        run_shear(phi, eps, ShearProtocol(**overrides), progress=False)  # refused before LAMMPS is opened
    for word in expected:
        assert word in str(info.value), f"{case}: {word!r} not in {info.value}"


def test_dem_protocol_defaults_are_valid():
    from granflow.dem.protocol import ShearProtocol
    from granflow.dem.validity import check_protocol, protocol_defaults

    assert protocol_defaults() == {k: getattr(ShearProtocol(), k) for k in protocol_defaults()}
    assert check_protocol(ShearProtocol(), 0.58, 0.7)["box"] == 10.0
    with pytest.raises(ValueError, match="unknown DEM protocol knob"):
        check_protocol({"stiffness": 4e5}, 0.3, 0.85)


#: a finished state that is steady by MSER and what it measured: (id, changes, problem named, still steady)
_GOOD_STATE = {"power_balance": 1.01, "power_balance_err": 0.02, "n_particles": 573, "temperature": 0.53}
DEM_STATES = [
    ("production state", {}, None, True),
    ("power balance 5662", {"power_balance": 5662.0, "power_balance_err": 40.0}, "power_balance = 5662", False),
    ("power balance 0.5", {"power_balance": 0.5}, "power_balance = 0.5", False),
    ("power balance nan", {"power_balance": math.nan}, "power_balance = nan", False),
    ("power balance within 3 errors", {"power_balance": 0.6, "power_balance_err": 0.15}, None, True),
    ("30 spheres", {"n_particles": 30}, "n_particles = 30", False),
    ("hot soft spheres", {"temperature": 1.6e5}, "typical overlap", False),
    ("measured overlap 0.1", {"max_overlap": 0.1}, "max_overlap = 0.1", False),
    ("measured overlap 5e-3", {"max_overlap": 5e-3}, None, True),
]


@pytest.mark.parametrize("case, changes, problem, steady", DEM_STATES, ids=[c[0] for c in DEM_STATES])
def test_dem_state_judged(case, changes, problem, steady):
    from granflow.dem.validity import state_problems

    changes = dict(changes)
    overlap = changes.pop("max_overlap", None)
    problems = state_problems({**_GOOD_STATE, **changes}, {"kn": 4e5}, overlap)
    assert (not problems) == steady
    if problem:
        assert any(problem in p for p in problems), problems


def test_dem_summary_of_a_broken_run_is_not_steady():
    """summarise() on a synthetic stationary run whose dissipation is 5662 x the shear heating."""
    from granflow.dem.protocol import ShearProtocol, ShearRun
    from granflow.dem.steady_state import summarise

    rng = np.random.default_rng(1)
    n_chunks, bins = 300, 5
    pxy = -0.5 + 0.01 * rng.standard_normal(n_chunks)
    kinetic = np.column_stack([np.full(n_chunks, 1.0)] * 3 + [pxy, np.zeros(n_chunks), np.zeros(n_chunks)])
    strain = np.arange(1, n_chunks + 1) * 0.1
    heating = 0.25                                  # -P_xy gammadot per volume
    run = ShearRun(phi=0.3, eps=0.85, gammadot=0.5, n=573, volume=1000.0, strain=strain,
                   temperature=0.5 + 0.005 * rng.standard_normal(n_chunks), pressure_kinetic=kinetic,
                   pressure_contact=np.zeros((n_chunks, 6)), dissipation=np.full(n_chunks, 5662 * heating),
                   dissipation_integrator=np.full(n_chunks, 5662 * heating),
                   energy=1e6 - 5661 * heating * strain / 0.5, overlap_max=np.full(n_chunks, 1e-3),
                   density_profile=np.full((n_chunks, bins), 100.0),
                   y_profile=np.tile((np.arange(bins) + 0.5) * 2.0 * 100.0, (n_chunks, 1)),
                   velocity_profile=np.tile(0.5 * (np.arange(bins) + 0.5) * 2.0 * 100.0, (n_chunks, 1)),
                   wall_time=1.0, particle_steps_per_second=1.0)
    protocol = ShearProtocol(kn=4e5)
    broken = summarise(run, protocol)
    assert broken["power_balance"] == pytest.approx(5662, rel=0.01) and broken["steady"] is False
    run.energy = np.full(n_chunks, 1e6)            # the energy balance closes: dissipation = heating
    assert summarise(run, protocol)["steady"] is True
    run.overlap_max = np.full(n_chunks, 0.08)       # soft contacts measured in the snapshots
    assert summarise(run, protocol)["steady"] is False


def test_relaxation_strain_of_an_anticorrelated_temperature_is_half_a_chunk(caplog):
    """T alternating from chunk to chunk: Sokal's sum is below 0, the relaxation strain half a chunk."""
    from granflow.dem.sampling import integrated_autocorrelation
    from granflow.dem.steady_state import _relaxation_strain

    t = 1.0 + 0.01 * (-1.0) ** np.arange(200)
    assert integrated_autocorrelation(t) < 0.0
    with caplog.at_level("WARNING", logger="granflow.dem.steady_state"):
        assert _relaxation_strain(t, 0.1) == pytest.approx(0.05)
    assert "anticorrelated" in caplog.text
    smooth = 1.0 + 0.01 * np.sin(np.arange(200) / 10.0)                  # correlated over ~10 chunks
    assert _relaxation_strain(smooth, 0.1) > 0.2                          # several chunks, not raised


def test_max_overlap_of_a_snapshot_through_the_lees_edwards_image():
    from granflow.dem.validity import max_overlap

    h = np.array([[4.0, 1.0, 0.0], [0.0, 4.0, 0.0], [0.0, 0.0, 4.0]])      # tilted by xy = 1
    x = np.array([[1.0, 3.9, 2.0], [2.0, 0.0, 2.0], [3.0, 2.0, 2.0]])     # 0 and 1 touch through the top face
    # image of sphere 1 at y = 4 is shifted by the tilt: (2 + 1, 4, 2); distance to sphere 0: sqrt(4 + 0.01)
    assert max_overlap(x, h) == 0.0
    x[1, 0] = 0.05                                                        # image at (1.05, 4, 2): r = sqrt(0.0025 + 0.01)
    assert max_overlap(x, h) == pytest.approx(1.0 - math.sqrt(0.0125))


# --- 3. the API: converged means meaningful, tolerances in range, messages that name the key -------

#: (id, model, phi, eps/d keywords, options, expected status, expected converged)
BAGNOLD_STATUS = [
    ("dilute elastic underflow", "dilute_elastic", 1e-60, {"d": 1e-300}, {}, "non_finite", False),
    ("dilute elastic at its smallest phi", "dilute_elastic", 1e-100, {"eps": 0.85}, {}, "closed_form", True),
    ("dilute elastic ordinary", "dilute_elastic", 0.1, {"eps": 0.85}, {}, "closed_form", True),
    ("dilute elastic virial2", "dilute_elastic", 0.1, {"eps": 0.85}, {"variant": "virial2"}, "undefined", False),
    ("sheared enskog", "sheared_enskog", 0.3, {"eps": 0.85}, {}, "closed_form", True),
    ("sheared enskog near elastic", "sheared_enskog", 0.3, {"d": 1e-12}, {}, "closed_form", True),
    ("IMM eps_expanded near P = 0", "maxwell", 0.12, {"eps": 0.1149}, {"variant": "eps_expanded"}, "pressure_cancelled", False),
    ("BGK eps_expanded near P = 0", "bgk", 0.15, {"eps": 0.1149}, {"variant": "eps_expanded"}, "pressure_cancelled", False),
    ("IMM eps_expanded at eps 0.2", "maxwell", 0.15, {"eps": 0.2}, {"variant": "eps_expanded"}, "closed_form", True),
    ("IMM bare", "maxwell", 0.3, {"eps": 0.5}, {"variant": "bare"}, "closed_form", True),
    ("BGK virial", "bgk", 0.5, {"eps": 0.7}, {"variant": "virial"}, "closed_form", True),
    ("GITT enskog closed form", "gitt", 0.3, {"eps": 0.85}, {"effect": "enskog"}, "closed_form", True),
]


@pytest.mark.parametrize("case, model, phi, eps, options, status, converged", BAGNOLD_STATUS,
                         ids=[c[0] for c in BAGNOLD_STATUS])
def test_bagnold_status(case, model, phi, eps, options, status, converged):
    ds = granflow.bagnold(model, phi, **eps, **options)
    assert str(ds["status"].values) == status and bool(ds["converged"]) is converged
    if converged:
        assert all(math.isfinite(float(ds[k])) for k in ("pe_max", "mu", "tau", "pressure")) and float(ds.pe_max) > 0


#: (id, model, phi, eps, variant, expected evaluate status)
EVALUATE_STATUS = [
    ("IMM eps_expanded cancelled", "maxwell", 0.15, 0.1149, "eps_expanded", "pressure_cancelled"),
    ("BGK eps_expanded cancelled", "bgk", 0.12, 0.1149, "eps_expanded", "pressure_cancelled"),
    ("IMM eps_expanded fine", "maxwell", 0.3, 0.1149, "eps_expanded", "closed_form"),
    ("dilute elastic virial2", "dilute_elastic", 0.2, 0.9, "virial2", "undefined"),
    ("sheared enskog kinetic", "sheared_enskog", 0.5, 0.9, "kinetic", "closed_form"),
]


@pytest.mark.parametrize("case, model, phi, eps, variant, status", EVALUATE_STATUS, ids=[c[0] for c in EVALUATE_STATUS])
def test_evaluate_status(case, model, phi, eps, variant, status):
    assert str(granflow.evaluate(model, phi, eps, variant=variant)["status"].values) == status


def test_status_and_solver_status_mean_the_same_in_the_solver_dicts_and_the_datasets(monkeypatch):
    """status: the outcome behind a point's numbers, converged exactly where it is in CONVERGED_STATUSES; a
    Bagnold point's solver_status is that of its correlator solve (docs/pipeline.md, "Status and solver_status")."""
    from granflow.gitt import correlators
    from granflow.gitt.bagnold import bagnold_point
    from granflow.gitt.rheology import Accuracy, point
    from granflow.variables import CONVERGED_STATUSES

    fast = {"grid": "coarse", "points_per_block": 32}
    # a search out of solves after one converged solve: the point failed, its solve did not
    one = bagnold_point(0.2, 0.85, "full", accuracy=Accuracy.from_options(fast)[0], max_solves=1)
    ds = granflow.bagnold("gitt", 0.2, 0.85, max_solves=1, **fast)
    assert (one["status"], one["converged"]) == (str(ds.status.values), bool(ds.converged)) == ("max_solves", False)
    assert one["solver_status"] == str(ds.solver_status.values) in ("converged", "decayed")
    # a solve that reaches t_max before its correlators decay (the strain horizon disabled): not_decayed
    monkeypatch.setattr(correlators, "STRAIN_HORIZON", 0.0)
    short = {**fast, "h0": 1e-6, "t_max": 1e-3}
    r = point(0.55, 0.85, 1e-3, accuracy=Accuracy.from_options(short)[0])
    ds = granflow.evaluate("gitt", 0.55, 0.85, 1e-3, **short)
    assert (r["status"], r["converged"]) == (str(ds.status.values), bool(ds.converged)) == ("not_decayed", False)
    assert "not_decayed" in ds.status.attrs["description"]
    for case in BAGNOLD_STATUS:  # every status of the Bagnold table: converged exactly in CONVERGED_STATUSES
        assert (case[5] in CONVERGED_STATUSES) is case[6], case[0]


def test_gitt_bagnold_outputs_belong_to_the_returned_pe():
    """One draft Bagnold search at the loosest tolerance allowed: mu, tau and P are those of a solve at Pe_max."""
    b = granflow.bagnold("gitt", 0.3, 0.85, pe_max_rtol=0.05, preset="draft")
    e = granflow.evaluate("gitt", 0.3, 0.85, pe=float(b.pe_max), preset="draft")
    assert bool(b.converged) and str(b.status.values) == "converged"
    for name in ("mu", "tau", "pressure"):
        assert float(b[name]) == pytest.approx(float(e[name]), rel=2e-3), name


#: (id, call, strings of the refusal) -- each refused before any solve
API_REFUSED = [
    ("pe_max_rtol 0.5", lambda: granflow.bagnold("gitt", 0.3, 0.85, pe_max_rtol=0.5), ["pe_max_rtol = 0.5", "0.05"]),
    ("pe_max_rtol 0", lambda: granflow.bagnold("gitt", 0.3, 0.85, pe_max_rtol=0.0), ["pe_max_rtol = 0.0"]),
    ("pe_max_rtol negative", lambda: granflow.bagnold("gitt", 0.3, 0.85, pe_max_rtol=-1e-3), ["pe_max_rtol = -0.001"]),
    ("pe_max_rtol nan", lambda: granflow.bagnold("gitt", 0.3, 0.85, pe_max_rtol=math.nan), ["pe_max_rtol = nan"]),
    ("pe_max_rtol 1e-13", lambda: granflow.bagnold("gitt", 0.3, 0.85, pe_max_rtol=1e-13), ["pe_max_rtol = 1e-13"]),
    ("pe_max_rtol string", lambda: granflow.bagnold("gitt", 0.3, 0.85, pe_max_rtol="0.01"), ["pe_max_rtol", "'0.01'"]),
    ("pe_max_rtol bool", lambda: granflow.bagnold("gitt", 0.3, 0.85, pe_max_rtol=True), ["pe_max_rtol", "True"]),
    ("pe_max_rtol knob 0.5", lambda: granflow.bagnold("gitt", 0.3, 0.85, preset="draft", **{"pe_max_rtol": 0.5}),
     ["pe_max_rtol = 0.5"]),
    ("gitt h0 above t_max", lambda: granflow.evaluate("gitt", 0.3, 0.85, pe=1e-3, h0=1e11), ["h0 = 1e+11", "t_max = 1e+10"]),
    ("gitt N_min above N_max", lambda: granflow.evaluate("gitt", 0.3, 0.85, pe=1e-3, min_points_per_block=512,
                                                         max_points_per_block=256),
     ["min_points_per_block = 512", "max_points_per_block = 256"]),
    ("gitt N not a multiple of 4", lambda: granflow.evaluate("gitt", 0.3, 0.85, pe=1e-3, points_per_block=18),
     ["points_per_block = 18"]),
    ("gitt rtol 0.5", lambda: granflow.evaluate("gitt", 0.3, 0.85, pe=1e-3, rtol=0.5), ["rtol = 0.5"]),
    ("gitt decay threshold 1.5", lambda: granflow.evaluate("gitt", 0.3, 0.85, pe=1e-3, decay_threshold=1.5),
     ["decay_threshold = 1.5"]),
    ("gitt fine_grid_phi 0.9", lambda: granflow.evaluate("gitt", 0.3, 0.85, pe=1e-3, fine_grid_phi=0.9),
     ["fine_grid_phi = 0.9"]),
    ("gitt preset typo", lambda: granflow.evaluate("gitt", 0.3, 0.85, pe=1e-3, preset="standrad"), ["standrad", "standard"]),
    ("gitt bagnold h0 above t_max", lambda: granflow.bagnold("gitt", 0.3, 0.85, h0=1e11), ["h0 = 1e+11"]),
    ("mct h0 above t_max", lambda: granflow.evaluate("mct", 0.3, 0.85, h0=1e11), ["h0 = 1e+11", "t_max"]),
    ("mct rtol 0.5", lambda: granflow.evaluate("mct", 0.3, 0.85, rtol=0.5), ["rtol = 0.5"]),
    ("mct preset typo", lambda: granflow.evaluate("mct", 0.3, 0.85, preset="drafty"), ["drafty"]),
    ("max_solves 0", lambda: granflow.bagnold("gitt", 0.3, 0.85, max_solves=0), ["max_solves", "0"]),
    ("chains 0", lambda: granflow.bagnold("gitt", 0.3, 0.85, chains=0), ["chains", "0"]),
    ("continuation string", lambda: granflow.bagnold("gitt", 0.3, 0.85, continuation="yes"), ["continuation", "'yes'"]),
    ("sweep gitt", lambda: granflow.sweep("gitt", 0.3, 0.85), ["sweep", "model gitt has no variants", "evaluate"]),
    ("sweep mct", lambda: granflow.sweep("mct", 0.3, 0.85), ["model mct has no variants"]),
    ("sweep unknown model", lambda: granflow.sweep("gitts", 0.3, 0.85), ["unknown model 'gitts'"]),
    ("sweep empty variants", lambda: granflow.sweep("sheared_enskog", 0.3, 0.85, variants=[]), ["variants = []"]),
    ("sweep conventions string", lambda: granflow.sweep("sheared_enskog", 0.3, 0.85, conventions="paper"),
     ["conventions = 'paper'"]),
    ("sweep variant typo", lambda: granflow.sweep("sheared_enskog", 0.3, 0.85, variants=["totl"]), ["variant", "'totl'"]),
    ("glass transition eps 1.5", lambda: __import__("granflow.mct.glass", fromlist=["x"]).glass_transition(eps=1.5),
     ["eps = 1.5"]),
    ("glass transition eps string", lambda: __import__("granflow.mct.glass", fromlist=["x"]).glass_transition(eps="0.9"),
     ["eps", "'0.9'"]),
]


@pytest.mark.parametrize("case, call, expected", API_REFUSED, ids=[c[0] for c in API_REFUSED])
def test_api_refused_by_name(case, call, expected):
    with pytest.raises((ValueError, TypeError)) as info:
        call()
    for word in expected:
        assert word in str(info.value), f"{case}: {word!r} not in {info.value}"


# --- 4. the command line: the API's refusals, with the same message ---------------------------------

#: (id, argv, the API call it stands for, or None when the option is the command line's own; strings)
CLI_REFUSED = [
    ("bagnold gas model with --effect", ["bagnold", "sheared_enskog", "--phi", "0.3", "--eps", "0.85", "--effect", "kernel"],
     lambda: granflow.bagnold("sheared_enskog", 0.3, eps=0.85, effect="kernel"), ["effect='kernel'"]),
    ("bagnold gas model with --preset", ["bagnold", "maxwell", "--phi", "0.3", "--eps", "0.85", "--preset", "draft"],
     lambda: granflow.bagnold("maxwell", 0.3, eps=0.85, preset="draft"), ["preset='draft'"]),
    ("eval gas model with --pe", ["eval", "bgk", "--phi", "0.3", "--eps", "0.85", "--pe", "1"],
     lambda: granflow.evaluate("bgk", 0.3, 0.85, pe=1.0), ["pe = 1.0"]),
    ("eval phi past rcp", ["eval", "sheared_enskog", "--phi", "0.7", "--eps", "0.85"],
     lambda: granflow.evaluate("sheared_enskog", 0.7, 0.85), ["phi = 0.7"]),
    ("eval eps 1", ["eval", "sheared_enskog", "--phi", "0.3", "--eps", "1"],
     lambda: granflow.evaluate("sheared_enskog", 0.3, 1.0), ["eps = 1.0"]),
    ("eval phi nan", ["eval", "maxwell", "--phi", "nan", "--eps", "0.85"],
     lambda: granflow.evaluate("maxwell", math.nan, 0.85), ["phi", "nan"]),
    ("eval d 0", ["eval", "maxwell", "--phi", "0.3", "--d", "0"], lambda: granflow.evaluate("maxwell", 0.3, d=0.0), ["d = 0.0"]),
    ("eval gitt without pe", ["eval", "gitt", "--phi", "0.3", "--eps", "0.85"],
     lambda: granflow.evaluate("gitt", 0.3, 0.85), ["needs a Peclet number"]),
    ("eval gitt h0 above t_max", ["eval", "gitt", "--phi", "0.3", "--eps", "0.85", "--pe", "1e-3", "--set", "h0=1e11"],
     lambda: granflow.evaluate("gitt", 0.3, 0.85, pe=1e-3, h0=1e11), ["h0 = 1e+11"]),
    ("bagnold gitt pe_max_rtol 0.5", ["bagnold", "gitt", "--phi", "0.3", "--eps", "0.85", "--set", "pe_max_rtol=0.5"],
     lambda: granflow.bagnold("gitt", 0.3, 0.85, pe_max_rtol=0.5), ["pe_max_rtol = 0.5"]),
    ("bagnold gitt knob typo", ["bagnold", "gitt", "--phi", "0.3", "--eps", "0.85", "--set", "hzero=1e-4"],
     lambda: granflow.bagnold("gitt", 0.3, 0.85, hzero=1e-4), ["hzero"]),
    ("eval variant typo", ["eval", "sheared_enskog", "--phi", "0.3", "--eps", "0.85", "--variant", "totl"],
     lambda: granflow.evaluate("sheared_enskog", 0.3, 0.85, variant="totl"), ["'totl'"]),
    ("glass transition eps 1.5", ["glass-transition", "--eps", "1.5"],
     lambda: __import__("granflow.mct.glass", fromlist=["x"]).glass_transition(eps=1.5), ["eps = 1.5"]),
    ("eval --q on a gas model", ["eval", "sheared_enskog", "--phi", "0.3", "--eps", "0.85", "--q", "3"], None,
     ["--q = 3.0", "no q-resolved output"]),
    ("eval --q above the grid", ["eval", "mct", "--phi", "0.3", "--eps", "0.85", "--q", "500", "--preset", "draft"], None,
     ["--q = 500.0", "outside the wavenumber grid"]),
    ("eval --q negative", ["eval", "mct", "--phi", "0.3", "--eps", "0.85", "--q", "-1", "--preset", "draft"], None,
     ["--q = -1.0", "outside the wavenumber grid"]),
]


@pytest.mark.parametrize("case, argv, call, expected", CLI_REFUSED, ids=[c[0] for c in CLI_REFUSED])
def test_cli_refuses_what_the_api_refuses(capsys, case, argv, call, expected):
    from granflow.cli import main

    assert main(argv) == 2
    err = capsys.readouterr().err
    for word in expected:
        assert word in err, f"{case}: {word!r} not in {err}"
    if call is not None:
        with pytest.raises((ValueError, TypeError)) as info:
            call()
        assert err.strip() == f"granflow: error: {info.value}"


def test_cli_json_counts_are_integers(capsys):
    import json

    from granflow.cli import main

    assert main(["bagnold", "sheared_enskog", "--phi", "0.3", "--eps", "0.85", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["n_solves"] == 0 and type(record["n_solves"]) is int
    assert record["converged"] is True and record["status"] == "closed_form"


# --- 5. result files: a corrupt one is refused by name and moved aside for the rebuild -------------

@functools.lru_cache(maxsize=1)
def _good_bytes() -> bytes:
    import tempfile

    from granflow.io import write_dataset

    ds = granflow.sweep("sheared_enskog", np.linspace(0.01, 0.6, 400), [0.7, 0.85, 0.99])
    with tempfile.TemporaryDirectory() as tmp:
        return write_dataset(ds, Path(tmp) / "x.nc", config={"model": "sheared_enskog"}).read_bytes()


def _good_file(tmp_path):
    """A gas-model result file as the pipeline writes it (written once, copied per case)."""
    path = tmp_path / "results" / "sheared_enskog.nc"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(_good_bytes())
    return path


#: (id, how the bytes of a good file are spoiled)
CORRUPTIONS = [
    ("truncated to half", lambda b: b[: len(b) // 2]),
    ("truncated by 10 bytes", lambda b: b[:-10]),
    ("truncated to the header", lambda b: b[:512]),
    ("empty", lambda b: b""),
    ("random bytes", lambda b: np.random.default_rng(0).bytes(len(b))),
    ("text", lambda b: b"mu,phi\n0.3,0.1\n"),
    ("zeroed data chunk", lambda b: b[: len(b) // 2] + bytes(4096) + b[len(b) // 2 + 4096:]),
    ("zeroed tail", lambda b: b[: -4096] + bytes(4096)),
]


@pytest.mark.parametrize("case, spoil", CORRUPTIONS, ids=[c[0] for c in CORRUPTIONS])
def test_corrupt_file_refused_by_name(tmp_path, case, spoil):
    from granflow.io import CorruptResultError, read_dataset

    path = _good_file(tmp_path)
    path.write_bytes(spoil(path.read_bytes()))
    with pytest.raises(CorruptResultError) as info:
        read_dataset(path)
    assert str(path) in str(info.value) and "rebuild it with `snakemake" in str(info.value)


@pytest.mark.parametrize("case, spoil", CORRUPTIONS[:3], ids=[c[0] for c in CORRUPTIONS[:3]])
def test_job_start_moves_a_corrupt_input_aside(tmp_path, case, spoil):
    from granflow.io import CorruptResultError, check_inputs

    path = _good_file(tmp_path)
    good = tmp_path / "results" / "good.nc"
    good.write_bytes(path.read_bytes())
    path.write_bytes(spoil(path.read_bytes()))
    with pytest.raises(CorruptResultError) as info:
        check_inputs([good, path, tmp_path / "notes.csv"])
    message = str(info.value)
    assert f"input {path} is corrupt" in message and f"moved to {path}.corrupt" in message and "rebuilds it" in message
    assert not path.exists() and path.with_name(path.name + ".corrupt").exists() and good.exists()


def test_a_good_file_passes_and_a_missing_one_is_named(tmp_path):
    from granflow.io import check_inputs, read_dataset

    path = _good_file(tmp_path)
    check_inputs([path])
    assert read_dataset(path)["status"].dtype.kind == "U"
    with pytest.raises(FileNotFoundError) as info:
        read_dataset(tmp_path / "missing.nc")
    assert "missing.nc" in str(info.value)


def _tiny_accuracy():
    from granflow.gitt.rheology import Accuracy

    return Accuracy.from_preset("draft", {"grid_m": 20, "grid_dq": 2.0, "points_per_block": 16})


def _transitions():
    from granflow.transitions import gas_transitions

    return gas_transitions([("sheared_enskog", "total"), ("maxwell", "bare")], np.array([0.85, 0.9]), n_scan=40)


def _flow_curves():
    from granflow.gitt.flowcurve import flow_curves

    return flow_curves([0.3], 0.85, np.array([0.1, 1.0]), accuracy=_tiny_accuracy())


def _mechanism():
    from granflow.studies.mechanism import mechanism_dataset

    return mechanism_dataset([0.3], [0.85], accuracy=_tiny_accuracy())


#: (id, a per-point result as the pipeline stores it)
RESULTS = [
    *[(f"sweep {m}", lambda m=m: granflow.sweep(m, [0.05, 0.3], [0.7, 0.85])) for m in
      ("dilute_elastic", "sheared_enskog", "maxwell", "bgk")],
    *[(f"bagnold {m}", lambda m=m: granflow.bagnold(m, [0.05, 0.3], [0.7, 0.85])) for m in
      ("dilute_elastic", "sheared_enskog", "maxwell", "bgk")],
    ("bagnold gitt", lambda: granflow.bagnold("gitt", [0.3], [0.85], preset="draft", grid=(20, 2.0), points_per_block=16)),
    ("evaluate gitt", lambda: granflow.evaluate("gitt", 0.3, 0.85, pe=[1e-3, 1e-2], preset="draft", grid=(20, 2.0))),
    ("evaluate mct", lambda: granflow.evaluate("mct", [0.3], [0.85], preset="draft", grid=(20, 2.0))),
    ("gas transitions", _transitions),
    ("flow curves", _flow_curves),
    ("mechanism", _mechanism),
]
_COUNTS = ("n_solves", "blocks", "iterations", "max_iterations", "n_minima", "points_per_block", "grid_m",
           "n_predictor_solves")


@pytest.mark.parametrize("case, make", RESULTS, ids=[c[0] for c in RESULTS])
def test_result_contract_units_long_names_integer_counts_status(case, make):
    ds = make()
    for name, var in {**ds.coords, **ds.data_vars}.items():
        assert var.attrs.get("units") and var.attrs.get("long_name"), f"{case}: {name}"
    for name in _COUNTS:
        if name in ds.data_vars:
            assert ds[name].dtype.kind == "i", f"{case}: {name} is {ds[name].dtype}"
    assert "status" in ds and ds["status"].dtype.kind == "U", case


def test_reconstruction_files_have_units_long_names_integer_counts_and_status():
    from granflow.studies.reconstructions import study, summary

    ds = study(["printed"], [0.3], [0.85], accuracy=_tiny_accuracy(), rtol=1e-2)
    ds = ds.merge(summary(ds))
    for name, var in {**ds.coords, **ds.data_vars}.items():
        assert var.attrs.get("units") and var.attrs.get("long_name"), name
    assert ds["n_solves"].dtype.kind == "i" and ds["converged"].dtype == bool
    assert set(np.unique(ds["status"].values)) <= {"converged", "not_bracketed", "max_solves", "solver_failed",
                                                   "non_finite", "non_positive_pressure"}
