"""The adversarial matrix: inputs a new user might try, each with its exact outcome.

Every case asserts one of: a refusal whose message names the key and the value, a status in the
result, or a rebuilt/refused file.  Families: the config sections (parsed as Snakemake parses them,
:func:`granflow.workflow_config.load_config`), the DEM protocol and states (:mod:`granflow.dem.validity`),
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
from granflow.workflow_config import load_config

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
    ("dem size-study box 4", "dem: {size_study: {eps: 0.85, boxes: [4, 10]}}", ["dem.protocol (box 4)", "box = 4"]),
    ("dem protocol box", "dem: {protocol: {box: 12}}", ["box"]),
    ("dem eps 1", "dem: {eps: [1.0]}", ["eps", "1.0"]),
    ("dem phi 0.7", "dem: {phi: [0.7]}", ["phi", "0.7"]),
    ("dem insert_phi 0", "dem: {protocol: {insert_phi: 0}}", ["insert_phi", "0"]),
    ("dem n_blocks 0", "dem: {protocol: {n_blocks: 0}}", ["n_blocks", "0"]),
    ("dem seed 0", "dem: {protocol: {seed: 0}}", ["seed", "0"]),
    ("dem short run", "dem: {protocol: {sample_strain: 1.0}}", ["dem.protocol", "chunk_strain", "chunks"]),
    ("dem stiffness factor 1", "dem: {stiffness_factors: [1.0]}", ["stiffness_factors", "1.0"]),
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
    ("dem at the smallest valid box", "dem: {box: 6.0, phi: [0.3], size_study: {eps: 0.85, boxes: [6, 10]}, "
                                      "knobs: {eps: 0.85, phi: [0.3], variants: {kn2: {kn_factor: 2.0}}}}"),
    ("mct elastic_d 1e-6", "mct: {elastic_d: 1.0e-6}"),
]


@functools.lru_cache(maxsize=1)
def _base_config() -> dict:
    return load_config([REPO / "config.yaml"], REPO / "workflow")


def _load(tmp_path, text, whole=False):
    """The config.yaml + ``text`` as Snakemake parses it: the files (repeated keys), the schema, the scenes
    and the other sections.  config.yaml itself is read and validated once (the YAML parse is the slow
    part); a text the schema refuses goes through the whole :func:`load_config`."""
    import yaml
    from snakemake.utils import update_config

    from granflow.config_checks import check_config, check_config_files
    from granflow.scenes import load_scenes

    path = tmp_path / "override.yaml"
    path.write_text(text if whole else (text + "\n" if text else "{}\n"))
    check_config_files([path])
    config = copy.deepcopy(_base_config())
    update_config(config, yaml.safe_load(path.read_text()) or {})
    try:
        _validate_schema(config)
    except ValueError:
        return load_config([REPO / "config.yaml", path], REPO / "workflow")  # the schema's own message
    check_config(config, load_scenes(config))
    return config


def _validate_schema(config):
    import jsonschema
    import yaml

    schema = _schema()
    errors = sorted(jsonschema.Draft202012Validator(schema).iter_errors(config), key=str)
    if errors:
        raise ValueError(errors[0].message)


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
    from granflow.dem.shear import ShearProtocol, run_shear

    with pytest.raises(ValueError) as info:
        run_shear(phi, eps, ShearProtocol(**overrides), progress=False)  # refused before LAMMPS is opened
    for word in expected:
        assert word in str(info.value), f"{case}: {word!r} not in {info.value}"


def test_dem_protocol_defaults_are_valid():
    from granflow.dem.shear import ShearProtocol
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
    """summarise() on a synthetic stationary run that loses 5662 x its shear heating (energy balance)."""
    from granflow.dem.shear import ShearProtocol, ShearRun
    from granflow.dem.steady_state import summarise

    rng = np.random.default_rng(1)
    n_chunks, bins = 300, 5
    pxy = -0.5 + 0.01 * rng.standard_normal(n_chunks)
    kinetic = np.column_stack([np.full(n_chunks, 1.0)] * 3 + [pxy, np.zeros(n_chunks), np.zeros(n_chunks)])
    run = ShearRun(phi=0.3, eps=0.85, gammadot=0.5, n=573, volume=1000.0, strain=np.arange(1, n_chunks + 1) * 0.1,
                   temperature=0.5 + 0.005 * rng.standard_normal(n_chunks), pressure_kinetic=kinetic,
                   pressure_contact=np.zeros((n_chunks, 6)), dissipation=np.full(n_chunks, 5662 * 0.25),
                   dissipation_integrator=np.full(n_chunks, 5662 * 0.25), overlap_max=np.full(n_chunks, 1e-3),
                   energy=-5661 * 0.25 * np.arange(1, n_chunks + 1) * 0.1 / 0.5,      # dE/dt = W - D, D = 5662 W
                   density_profile=np.full((n_chunks, bins), 100.0),
                   y_profile=np.tile((np.arange(bins) + 0.5) * 2.0 * 100.0, (n_chunks, 1)),
                   velocity_profile=np.tile(0.5 * (np.arange(bins) + 0.5) * 2.0 * 100.0, (n_chunks, 1)),
                   wall_time=1.0, particle_steps_per_second=1.0)
    protocol = ShearProtocol(kn=4e5)
    broken = summarise(run, protocol)
    assert broken["power_balance"] == pytest.approx(5662, rel=0.01) and broken["steady"] is False
    run.dissipation = run.dissipation_integrator = np.full(n_chunks, 0.25)
    run.energy = np.zeros(n_chunks)
    assert summarise(run, protocol)["steady"] is True


def test_max_overlap_of_a_snapshot_through_the_lees_edwards_image():
    from granflow.dem.validity import max_overlap

    h = np.array([[4.0, 1.0, 0.0], [0.0, 4.0, 0.0], [0.0, 0.0, 4.0]])      # tilted by xy = 1
    x = np.array([[1.0, 3.9, 2.0], [2.0, 0.0, 2.0], [3.0, 2.0, 2.0]])     # 0 and 1 touch through the top face
    # image of sphere 1 at y = 4 is shifted by the tilt: (2 + 1, 4, 2); distance to sphere 0: sqrt(4 + 0.01)
    assert max_overlap(x, h) == 0.0
    x[1, 0] = 0.05                                                        # image at (1.05, 4, 2): r = sqrt(0.0025 + 0.01)
    assert max_overlap(x, h) == pytest.approx(1.0 - math.sqrt(0.0125))
