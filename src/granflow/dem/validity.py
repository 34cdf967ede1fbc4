"""When a DEM run is the hard-sphere Bagnold problem: the limits of a protocol and of a finished state.

The models of granflow describe *hard*, frictionless, inelastic spheres in homogeneous shear.  The
simulation uses soft spheres (Hookean spring-dashpot, :mod:`granflow.dem.contact`) integrated with a
finite time step in a finite periodic box, so it is the models' system only within limits.  They are
the frozen :data:`LIMITS` (each field documents its physical reason; docs/dem.md §12):

* :func:`check_protocol` refuses, before LAMMPS starts, a :class:`~granflow.dem.protocol.ShearProtocol`
  (or a mapping of its overrides) and a state ``(phi, eps)`` outside them, with a ``ValueError`` that
  names the knob and its value;
* :func:`state_problems` judges a finished state (power balance, overlap, particle count); a state with
  a problem is not ``steady`` (:func:`granflow.dem.steady_state.summarise`);
* :func:`max_overlap` measures the largest overlap ``sigma - r_ij`` of one snapshot from the positions
  and the cell matrix (Lees-Edwards images included), for a state that has no ``overlap_max`` of its own.

Cheap to import (no LAMMPS, xarray or scipy): the workflow checks the ``dem:`` section of the config at
parse time with :func:`check_protocol`.  The protocol defaults are read from the source of
:class:`~granflow.dem.protocol.ShearProtocol` (:func:`protocol_defaults`) so they are not written twice.
"""

from __future__ import annotations

import ast
import functools
import importlib.util
import logging
import math
import numbers
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ..hard_spheres import PHI_RCP
from .energy import find_contacts

__all__ = ["Limits", "LIMITS", "check_protocol", "state_problems", "state_is_valid", "max_overlap",
           "typical_overlap", "protocol_defaults"]


@dataclass(frozen=True)
class Limits:
    """The validity limits of a DEM state (sigma = m = 1, lj units)."""

    min_steps_per_contact: int = 20
    """Time steps per binary contact duration t_c.  Velocity Verlet with a velocity-dependent force
    realises the restitution coefficient to first order in dt: at eps = 0.85 the head-on collision gives
    0.8480, 0.8492, 0.8496 at 25, 50, 100 steps (docs/dem.md §3), so 20 steps keep eps within 0.3 %;
    at 2 steps the integration is unstable (measured: T = 1.6e5, power balance 5662)."""

    max_typical_overlap: float = 5e-3
    """Largest typical overlap ``sqrt(m_eff T/kn)`` (in sigma) of the hard-sphere limit, checked before
    the run at the T ~ 1 the shear rate is chosen for (kn >= m_eff / 5e-3^2 = 2e4) and after it at the
    measured T.  The soft-sphere correction to mu is of the order of the overlap: at kn = 2e5 (overlap
    1.6e-3) doubling kn moved mu by 0.8 % (docs/dem.md §7); at kn = 10 (overlap 0.2) the run is a soft
    sphere fluid (mu 0.23-0.25, measured) and not the hard-sphere system."""

    max_overlap: float = 0.02
    """Largest overlap of any contact in a snapshot (in sigma), where measured.  The fastest approaches
    are a few thermal speeds, ``delta_max ~ v_n sqrt(m_eff/kn)``: about 5e-3 at the production kn = 4e5;
    beyond 2 % of a diameter a contact is no longer a hard-sphere collision."""

    min_box: float = 5.0
    """Smallest box edge (sigma).  The pair correlations of the dense liquid decay over about 2.5 sigma;
    below twice that a sphere interacts with its own correlated periodic image (and LAMMPS needs an edge
    above twice the neighbour cutoff 1.2 sigma at all)."""

    min_particles: int = 50
    """Fewest spheres: ten per y bin of the 5-bin homogeneity profile, and the temperature fluctuations
    ~ 1/sqrt(N) stay below 15 %.  A box of 3 sigma at phi = 0.58 holds 30 spheres (measured: reported
    steady and homogeneous, which it cannot show)."""

    max_insert_phi: float = 0.35
    """Densest random insertion without overlap (``create_atoms random ... overlap``), which stalls well
    below the random close packing; denser states are compressed from it."""

    min_chunks: int = 100
    """Fewest chunks of the run: the MSER-5 steady-state rule needs 20 batches of 5
    (:func:`granflow.dem.stationarity.mser_truncation`)."""

    power_balance_tolerance: float = 0.25
    """Largest |power balance - 1| (dissipation from the exact energy balance over shear heating) of a
    steady state, beyond three of its standard errors.  A steady state balances its energy by
    construction, within its statistical error (the dashpot estimators of the earlier protocol were
    within 0.16 of 1 already, docs/dem.md §7); a broken integration is far off (5662 at 2 steps per
    contact)."""


log = logging.getLogger(__name__)

#: the frozen limits every DEM run is checked against.
LIMITS = Limits()

#: counts that must be positive integers (``max_extensions`` may be 0; ``snapshots_per_chunk`` may be None).
_COUNTS = {"steps_per_contact": 1, "n_blocks": 4, "bins": 2, "seed": 1, "max_extensions": 0, "snapshots_per_chunk": 1}
_POSITIVE = ("box", "kn", "transient_strain", "sample_strain", "chunk_strain", "insert_phi", "compress_time",
             "start_temperature", "density_tolerance", "velocity_tolerance")


@functools.lru_cache(maxsize=None)
def protocol_defaults() -> dict:
    """The field defaults of :class:`granflow.dem.protocol.ShearProtocol`, read from its source (no import)."""
    tree = ast.parse(open(importlib.util.find_spec("granflow.dem.protocol").origin, encoding="utf-8").read())
    cls = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "ShearProtocol")
    return {n.target.id: ast.literal_eval(n.value) for n in cls.body
            if isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name) and n.value is not None}


def _values(protocol) -> dict:
    if isinstance(protocol, Mapping):
        unknown = sorted(set(protocol) - set(protocol_defaults()))
        if unknown:
            raise ValueError(f"unknown DEM protocol knob(s) {unknown}; ShearProtocol has {sorted(protocol_defaults())}")
        return {**protocol_defaults(), **protocol}
    return {k: getattr(protocol, k) for k in protocol_defaults()}


def typical_overlap(kn: float, temperature: float = 1.0, mass: float = 1.0) -> float:
    """``sqrt(m_eff T / kn)``, m_eff = m/2: the overlap of a contact at the thermal approach speed (sigma)."""
    return math.sqrt(0.5 * mass * temperature / kn)


def check_protocol(protocol, phi: float, eps: float, limits: Limits = LIMITS) -> dict:
    """Refuse a protocol or a state that is not the hard-sphere Bagnold problem (module docstring).

    Parameters
    ----------
    protocol : ShearProtocol or mapping
        The protocol, or overrides of its defaults (the config's ``dem.protocol``).
    phi, eps : float
        The state: ``0 < phi < 0.64`` and ``0 < eps < 1`` (eps = 1 has no dissipation to balance the shear
        heating; eps = 0 no finite damping).

    Returns
    -------
    dict
        Every protocol value (defaults filled in).

    Raises
    ------
    ValueError
        Naming the knob (or ``phi``, ``eps``) and its value.
    """
    v = _values(protocol)
    for name, value in (("phi", phi), ("eps", eps)):
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real) or not math.isfinite(value):
            raise ValueError(f"DEM {name} = {value!r} must be a finite number")
    if not 0.0 < phi < PHI_RCP:
        raise ValueError(f"DEM phi = {phi!r} outside 0 < phi < {PHI_RCP:g} (random close packing: no sheared fluid)")
    if not 0.0 < eps < 1.0:
        raise ValueError(f"DEM eps = {eps!r} outside 0 < eps < 1 (eps = 1: no dissipation balances the shear "
                         "heating; eps = 0: no finite dashpot)")
    for name, low in _COUNTS.items():
        value = v[name]
        if name == "snapshots_per_chunk" and value is None:
            continue
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral) or value < low:
            raise ValueError(f"DEM protocol {name} = {value!r} must be an integer >= {low}")
    for name in _POSITIVE:
        value = v[name]
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real) or not (math.isfinite(value)
                                                                                           and value > 0):
            raise ValueError(f"DEM protocol {name} = {value!r} must be a finite number > 0")
    if v["steps_per_contact"] < limits.min_steps_per_contact:
        raise ValueError(f"DEM protocol steps_per_contact = {v['steps_per_contact']!r} is below "
                         f"{limits.min_steps_per_contact}: the integration does not realise eps (docs/dem.md §12)")
    overlap = typical_overlap(v["kn"])
    if overlap > limits.max_typical_overlap:
        raise ValueError(f"DEM protocol kn = {v['kn']!r} gives a typical overlap sqrt(m_eff T/kn) = {overlap:.3g} "
                         f"sigma at T = 1, above {limits.max_typical_overlap:g}: soft spheres, not the hard-sphere "
                         f"limit (kn >= {0.5 / limits.max_typical_overlap ** 2:g}; docs/dem.md §12)")
    if v["box"] < limits.min_box:
        raise ValueError(f"DEM protocol box = {v['box']!r} is below {limits.min_box:g} sigma: a sphere meets its "
                         "own correlated periodic image (docs/dem.md §12)")
    n = int(round(phi * v["box"] ** 3 / (math.pi / 6.0)))
    if n < limits.min_particles:
        raise ValueError(f"DEM protocol box = {v['box']!r} holds {n} spheres at phi = {phi:g}, fewer than "
                         f"{limits.min_particles} (docs/dem.md §12)")
    if v["insert_phi"] > limits.max_insert_phi:
        raise ValueError(f"DEM protocol insert_phi = {v['insert_phi']!r} is above {limits.max_insert_phi:g}: "
                         "random insertion without overlap stalls")
    chunks = (v["transient_strain"] + v["sample_strain"]) / v["chunk_strain"]
    if chunks < limits.min_chunks:
        raise ValueError(f"DEM protocol transient_strain + sample_strain = {v['transient_strain'] + v['sample_strain']:g} "
                         f"over chunk_strain = {v['chunk_strain']!r} gives {chunks:.0f} chunks, fewer than the "
                         f"{limits.min_chunks} of the steady-state rule")
    if v["sample_strain"] / v["chunk_strain"] < v["n_blocks"]:
        raise ValueError(f"DEM protocol n_blocks = {v['n_blocks']!r} exceeds the chunks of the sample "
                         f"(sample_strain / chunk_strain = {v['sample_strain'] / v['chunk_strain']:.0f})")
    return v


def state_problems(summary: Mapping, protocol, max_overlap_measured: float | None = None,
                   limits: Limits = LIMITS) -> list[str]:
    """Why a finished state is not the hard-sphere Bagnold state (empty: it is), from its summary
    (:func:`granflow.dem.steady_state.summarise` keys ``power_balance``, ``power_balance_err``,
    ``n_particles``, ``temperature``) and the largest overlap measured in its snapshots (None: not
    measured; the typical overlap at the measured T is checked instead)."""
    v = _values(protocol)
    problems = []
    pb, err = float(summary["power_balance"]), float(summary.get("power_balance_err", 0.0))
    if not (math.isfinite(pb) and abs(pb - 1.0) <= max(limits.power_balance_tolerance, 3.0 * err)):
        problems.append(f"power_balance = {pb:.4g} +- {err:.2g}, not 1 within {limits.power_balance_tolerance:g}")
    n = int(summary["n_particles"])
    if n < limits.min_particles:
        problems.append(f"n_particles = {n} < {limits.min_particles}")
    temperature = float(summary["temperature"])
    overlap = typical_overlap(v["kn"], temperature) if math.isfinite(temperature) and temperature > 0 else math.inf
    if overlap > limits.max_typical_overlap:
        problems.append(f"typical overlap sqrt(m_eff T/kn) = {overlap:.3g} at T = {temperature:.3g} > "
                        f"{limits.max_typical_overlap:g}")
    if max_overlap_measured is not None and not max_overlap_measured <= limits.max_overlap:
        problems.append(f"max_overlap = {max_overlap_measured:.3g} > {limits.max_overlap:g}")
    return problems


def state_is_valid(summary: Mapping, protocol, run=None) -> bool:
    """True when :func:`state_problems` finds none, with the measured largest overlap (the summary's
    ``overlap_max``, else the run's per-chunk ``overlap_max``); the problems are logged."""
    measured = summary.get("overlap_max", getattr(run, "overlap_max", None))
    measured = None if measured is None or np.size(measured) == 0 else float(np.max(measured))
    problems = state_problems(summary, protocol, measured)
    if problems:
        log.warning("DEM state is not the hard-sphere Bagnold state (steady = False): %s",
                                            "; ".join(problems))
    return not problems


def max_overlap(x, box_matrix, origin=None, diameter: float = 1.0) -> float:
    """Largest overlap ``diameter - r_ij`` over the touching pairs of one snapshot (0 if none touch).

    The pairs are those of :func:`granflow.dem.energy.find_contacts`, the search of the energy bookkeeping.

    Parameters
    ----------
    x : ndarray (N, 3)
        Positions.
    box_matrix : ndarray (3, 3)
        Upper-triangular cell matrix with the edge vectors as columns (``[[Lx, xy, xz], [0, Ly, yz],
        [0, 0, Lz]]``), as :func:`granflow.dem.energy.find_contacts`; the minimum image through it
        covers the Lees-Edwards images of the tilted box.
    origin : ndarray (3,), optional
        Lower corner of the box (default 0).
    diameter : float
        Contact distance.
    """
    origin = np.zeros(3) if origin is None else np.asarray(origin, dtype=float)
    contacts = find_contacts(np.asarray(x, dtype=float), np.asarray(box_matrix, dtype=float), origin, diameter)
    return float(contacts.overlap.max(initial=0.0))
