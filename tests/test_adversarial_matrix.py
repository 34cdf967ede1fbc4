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

REPO = Path(__file__).resolve().parents[1]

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
    """summarise() on a synthetic stationary run whose dissipation is 5662 x the shear heating."""
    from granflow.dem.shear import ShearProtocol, ShearRun
    from granflow.dem.steady_state import summarise

    rng = np.random.default_rng(1)
    n_chunks, bins = 300, 5
    pxy = -0.5 + 0.01 * rng.standard_normal(n_chunks)
    kinetic = np.column_stack([np.full(n_chunks, 1.0)] * 3 + [pxy, np.zeros(n_chunks), np.zeros(n_chunks)])
    run = ShearRun(phi=0.3, eps=0.85, gammadot=0.5, n=573, volume=1000.0, strain=np.arange(1, n_chunks + 1) * 0.1,
                   temperature=0.5 + 0.005 * rng.standard_normal(n_chunks), pressure_kinetic=kinetic,
                   pressure_contact=np.zeros((n_chunks, 6)), dissipation=np.full(n_chunks, 5662 * 0.25),
                   density_profile=np.full((n_chunks, bins), 100.0),
                   y_profile=np.tile((np.arange(bins) + 0.5) * 2.0 * 100.0, (n_chunks, 1)),
                   velocity_profile=np.tile(0.5 * (np.arange(bins) + 0.5) * 2.0 * 100.0, (n_chunks, 1)),
                   wall_time=1.0, particle_steps_per_second=1.0)
    protocol = ShearProtocol(kn=4e5)
    broken = summarise(run, protocol)
    assert broken["power_balance"] == pytest.approx(5662, rel=0.01) and broken["steady"] is False
    run.dissipation = np.full(n_chunks, 0.25)
    assert summarise(run, protocol)["steady"] is True


def test_max_overlap_of_a_snapshot_through_the_lees_edwards_image():
    from granflow.dem.validity import max_overlap

    h = np.array([[4.0, 1.0, 0.0], [0.0, 4.0, 0.0], [0.0, 0.0, 4.0]])      # tilted by xy = 1
    x = np.array([[1.0, 3.9, 2.0], [2.0, 0.0, 2.0], [3.0, 2.0, 2.0]])     # 0 and 1 touch through the top face
    # image of sphere 1 at y = 4 is shifted by the tilt: (2 + 1, 4, 2); distance to sphere 0: sqrt(4 + 0.01)
    assert max_overlap(x, h) == 0.0
    x[1, 0] = 0.05                                                        # image at (1.05, 4, 2): r = sqrt(0.0025 + 0.01)
    assert max_overlap(x, h) == pytest.approx(1.0 - math.sqrt(0.0125))
