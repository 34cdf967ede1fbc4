"""Accuracy presets ``fast``, ``default`` and ``reference`` for every numerical knob (issue 6 §1).

A preset is a plain dict of knobs (below).  :func:`resolve` picks one by name from a table (the
built-in :data:`PRESETS`, or one read from ``config.yaml``) and applies overrides;
:func:`to_accuracy` turns the result into the GITT :class:`~granflow.gitt.rheology.Accuracy` and the
Bagnold root-finder tolerance; :func:`gitt_options` into the keyword options of
``granflow.evaluate("gitt", ...)`` / ``granflow.bagnold("gitt", ...)`` (the keys of ``config.yaml``
``gitt.accuracy``); :func:`scale_grid` applies a scene grid density to a grid specification.

Knobs
-----
``grid_m``, ``grid_dq``
    Wavenumber grid: M midpoints ``q_i = (i + 1/2) dq``; the cutoff is ``M dq`` (40 for the standard
    grid, ``q_max = (M - 1/2) dq = 39.8``).  An override may also give ``grid`` as a name
    (``standard``, ``coarse``, ``fine``) or ``(M, dq)``.
``points_per_block`` (N), ``h0``, ``t_max``, ``rtol``, ``atol``, ``max_iterations``, ``decay_threshold``
    :class:`~granflow.mct.timedoubling.SolverSettings` of the correlator solves.
``pe_max_rtol``
    Relative tolerance on the Bagnold ``Pe_max`` (Brent's ``xtol`` in log Pe).
``phi_density``, ``pe_density``, ``eps_density``
    Scene grid densities, *multipliers* of the ``num`` of a ``{start, stop, num}`` grid
    specification of ``config.yaml`` (``num -> max(2, round(num * density))``, :func:`scale_grid`);
    explicit value lists are left as they are.  ``eps_density`` also scales the eps grid of the
    gas-model transitions.
``n_scan``
    Points of the linear phi scan of :func:`granflow.transitions.gas_transitions` (a *count*).

The presets and why (measured by :mod:`granflow.accuracy`, ``python -m granflow.accuracy``;
errors are the largest relative error over the six hard points phi = 0.05, 0.40, 0.55 x eps = 0.85,
0.99, in the Bagnold state and at Pe = 1e-5; see ``benchmarks/README.md`` for the table)
-------------------------------------------------------------------------------------------------
The dominant knob by far is the number of points per block N: in the gas (phi = 0.05) the weakly
damped sound modes ``Omega_q ~ q`` up to q = 40 oscillate with period ~0.16 while the correlator
lives to t ~ 1/gammadot ~ 10-20, and the time-doubling step ``h = 2 t / N`` only resolves them for
large N.  The error in mu falls from ~5 % at N = 64 to ~0.2 % at N = 512 (first order in 1/N there,
the N^-2 of the scheme only sets in late).  The wavenumber spacing at fixed cutoff comes second
(~1 % at phi = 0.55 and low Pe for the standard grid against dq = 0.2); h0, the iteration
tolerance and the decay threshold matter little once h0 <= 1e-6, rtol <= 1e-6 and
decay_threshold <= 1e-4.  The cutoff ``M dq`` is *not* converged (mu grows by several per cent
from 40 to 48): it is part of the model (the standard Franosch et al. cutoff, physics.md §5), not a
numerical knob, so every preset keeps ``M dq = 40``.

* ``reference``: grid (200, 0.2), N = 512, h0 = 1e-7, rtol = 1e-9, atol = 1e-12,
  decay_threshold = 1e-8, pe_max_rtol = 1e-7; the finest that the study can afford (N = 1024 at
  M = 200 costs ~12 s a solve, ~1 min a Bagnold point in the gas).  Its own error, from N = 512
  against 1024 at M = 100, is ~0.3 % in mu at (0.05, 0.99) and < 0.02 % at the other points.
* ``default``: the current GITT defaults (standard grid, N = 64, h0 = 1e-6, decay 1e-6, rtol 1e-9,
  atol 1e-12, pe_max_rtol 1e-4) *unchanged*, although they miss the 0.1 % target: see
  :data:`RECOMMENDED` and the report in ``benchmarks/README.md`` for what it costs to meet it.
* ``fast``: the cheapest settings found; see ``benchmarks/README.md`` for its measured errors.
"""

from __future__ import annotations

import difflib
import math
from typing import Mapping

import numpy as np
import xarray as xr

__all__ = ["KNOBS", "PRESETS", "RECOMMENDED", "PRESET_NAMES", "resolve", "to_accuracy", "gitt_options",
           "config_accuracy", "bagnold_options", "scale_grid", "q_cutoff", "presets_dataset"]

#: knob -> (type, units, long name, description)
KNOBS: dict[str, tuple[type, str, str, str]] = {
    "grid_m": (int, "1", "number of wavenumbers M", "midpoint grid q_i = (i + 1/2) dq, i = 0..M-1"),
    "grid_dq": (float, "1/sigma", "wavenumber spacing dq", "cutoff M dq (40 standard), q_max = (M - 1/2) dq"),
    "points_per_block": (int, "1", "points per time-doubling block N", "a multiple of 4, at least 16; cost ~ N^1.5-2"),
    "h0": (float, "sigma sqrt(m/T)", "initial time step", "step of the first block, doubled every block"),
    "t_max": (float, "sigma sqrt(m/T)", "largest solved time", "the solve stops beyond it (the decay threshold stops it first)"),
    "rtol": (float, "1", "relative iteration tolerance", "point converged when |dPhi| <= atol + rtol |Phi| for all q"),
    "atol": (float, "1", "absolute iteration tolerance", "point converged when |dPhi| <= atol + rtol |Phi| for all q"),
    "max_iterations": (int, "1", "iterations allowed per time point", "beyond it the solve stops (status max_iterations)"),
    "decay_threshold": (float, "1", "decay threshold of the early stop", "stop once every |Phi_q| < threshold at a block end"),
    "pe_max_rtol": (float, "1", "relative tolerance on Pe_max", "Brent xtol in log Pe of the Bagnold root finder"),
    "phi_density": (float, "1", "phi grid density multiplier", "num of {start, stop, num} phi grids times this (scale_grid)"),
    "pe_density": (float, "1", "Pe grid density multiplier", "num of {start, stop, num} Pe grids times this (scale_grid)"),
    "eps_density": (float, "1", "eps grid density multiplier", "num of {start, stop, num} eps grids (scenes, transitions) times this"),
    "n_scan": (int, "1", "phi scan points of the gas transitions", "linear scan of gas_transitions before the Brent refinement"),
}

_SOLVER = ("points_per_block", "h0", "t_max", "rtol", "atol", "max_iterations", "decay_threshold")

#: the built-in table; ``default`` is the current GITT default (granflow.gitt.correlators.DEFAULT_SETTINGS,
#: SolverSettings tolerances, bagnold rtol 1e-4) and the current config.yaml scene grids.
PRESETS: dict[str, dict] = {
    "fast": {
        "grid_m": 50, "grid_dq": 0.8, "points_per_block": 128, "h0": 1e-6, "t_max": 1e10, "rtol": 1e-9,
        "atol": 1e-12, "max_iterations": 10_000, "decay_threshold": 1e-4, "pe_max_rtol": 1e-3,
        "phi_density": 0.5, "pe_density": 0.5, "eps_density": 0.5, "n_scan": 300,
    },
    "default": {
        "grid_m": 100, "grid_dq": 0.4, "points_per_block": 64, "h0": 1e-6, "t_max": 1e10, "rtol": 1e-9,
        "atol": 1e-12, "max_iterations": 10_000, "decay_threshold": 1e-6, "pe_max_rtol": 1e-4,
        "phi_density": 1.0, "pe_density": 1.0, "eps_density": 1.0, "n_scan": 1200,
    },
    "reference": {
        "grid_m": 200, "grid_dq": 0.2, "points_per_block": 512, "h0": 1e-7, "t_max": 1e10, "rtol": 1e-9,
        "atol": 1e-12, "max_iterations": 10_000, "decay_threshold": 1e-8, "pe_max_rtol": 1e-7,
        "phi_density": 2.0, "pe_density": 2.0, "eps_density": 2.0, "n_scan": 4800,
    },
}

#: what the study says ``default`` should become to meet 0.1 % (not applied: the lead decides).
RECOMMENDED: dict[str, dict] = {
    "default": {"points_per_block": 512},
}

PRESET_NAMES = tuple(PRESETS)


def _unknown(name: str, known, what: str) -> ValueError:
    close = difflib.get_close_matches(name, list(known), n=3)
    hint = f"; did you mean {', '.join(map(repr, close))}?" if close else ""
    return ValueError(f"unknown {what} {name!r}{hint} (known: {', '.join(sorted(known))})")


def _coerce(knob: str, value):
    kind = KNOBS[knob][0]
    if value is None:
        if knob == "decay_threshold":
            return None
        raise ValueError(f"knob {knob!r} cannot be None")
    if kind is int:
        if isinstance(value, bool) or float(value) != int(float(value)):
            raise ValueError(f"knob {knob!r} must be an integer, got {value!r}")
        value = int(float(value))
    else:
        value = float(value)
    if not value > 0 and not (knob == "atol" and value == 0):
        raise ValueError(f"knob {knob!r} must be positive, got {value!r}")
    return value


def _expand(overrides: Mapping) -> dict:
    """Overrides with ``grid`` (name, Grid or (M, dq)) split into grid_m and grid_dq."""
    out = dict(overrides)
    if "grid" in out:
        from .mct.statics import grid_from_name

        g = grid_from_name(out.pop("grid"))
        out.setdefault("grid_m", g.m)
        out.setdefault("grid_dq", g.dq)
    return out


def resolve(preset: str | Mapping = "default", overrides: Mapping | None = None, table: Mapping | None = None) -> dict:
    """The knobs of a preset with overrides applied: a plain dict of every knob in :data:`KNOBS`.

    Parameters
    ----------
    preset : str or mapping
        A preset name of ``table`` (``fast``, ``default``, ``reference``), or a knob mapping
        (completed from ``default``).
    overrides : mapping, optional
        Knobs to replace (``grid`` may stand for ``grid_m`` and ``grid_dq``).
    table : mapping, optional
        ``{name: {knob: value}}``, e.g. from ``config.yaml``; default :data:`PRESETS`.  An entry may
        be partial: it is completed from the built-in preset of the same name, or from the built-in
        ``default`` for a new name.

    Raises
    ------
    ValueError
        For an unknown preset or knob (with the close matches), or an invalid value.
    """
    table = dict(PRESETS if table is None else table)
    if isinstance(preset, str):
        if preset not in table:
            raise _unknown(preset, table, "preset")
        entry, base = table[preset], PRESETS.get(preset, PRESETS["default"])
    elif isinstance(preset, Mapping):
        entry, base = preset, PRESETS["default"]
    else:
        raise TypeError(f"preset must be a name or a mapping, got {type(preset).__name__}")
    knobs = {**base}
    for source in (entry, overrides or {}):
        for name, value in _expand(source).items():
            if name not in KNOBS:
                raise _unknown(name, KNOBS, "accuracy knob")
            knobs[name] = _coerce(name, value)
    return knobs


def q_cutoff(resolved: Mapping) -> float:
    """Wavenumber cutoff ``M dq`` of resolved knobs (units 1/sigma)."""
    return resolved["grid_m"] * resolved["grid_dq"]


def to_accuracy(resolved: Mapping):
    """``(Accuracy, pe_rtol)``: the GITT accuracy of resolved knobs and the Bagnold Pe_max tolerance.

    Raises ValueError for settings the solver rejects (e.g. points_per_block not a multiple of 4).
    """
    from .gitt.rheology import Accuracy
    from .mct.timedoubling import SolverSettings

    solver = SolverSettings(**{k: resolved[k] for k in _SOLVER})
    return Accuracy(grid=(int(resolved["grid_m"]), float(resolved["grid_dq"])), solver=solver), float(resolved["pe_max_rtol"])


def gitt_options(resolved: Mapping) -> dict:
    """Keyword options of ``granflow.evaluate("gitt", ...)``: ``grid`` as ``[M, dq]`` and the solver knobs.

    With ``pe_max_rtol`` added (:func:`config_accuracy`) this is the layout of ``config.yaml`` ``gitt.accuracy``.
    """
    return {"grid": [int(resolved["grid_m"]), float(resolved["grid_dq"])], **{k: resolved[k] for k in _SOLVER}}


def config_accuracy(resolved: Mapping) -> dict:
    """The ``config.yaml`` ``gitt.accuracy`` mapping of resolved knobs (:func:`gitt_options` plus ``pe_max_rtol``)."""
    return {**gitt_options(resolved), "pe_max_rtol": float(resolved["pe_max_rtol"])}


def bagnold_options(resolved: Mapping) -> dict:
    """Keyword options of ``granflow.bagnold("gitt", ...)``: ``rtol`` there is the Pe_max tolerance.

    ``granflow.bagnold`` takes ``rtol`` for Pe_max, so the *solver* rtol cannot be passed through it and
    stays at the SolverSettings default (1e-9).  A resolved solver rtol other than that raises
    ValueError: use ``granflow.gitt.bagnold.bagnold_point(..., accuracy=to_accuracy(r)[0], rtol=...)``.
    """
    from .mct.timedoubling import SolverSettings

    default_rtol = SolverSettings.__dataclass_fields__["rtol"].default
    if not math.isclose(resolved["rtol"], default_rtol, rel_tol=1e-12):
        raise ValueError(f"granflow.bagnold cannot take a solver rtol (its rtol is the Pe_max tolerance): solver rtol "
                         f"{resolved['rtol']:g} != {default_rtol:g}; call granflow.gitt.bagnold.bagnold_point with "
                         "accuracy=to_accuracy(resolved)[0] instead")
    opts = gitt_options(resolved)
    opts.pop("rtol")
    return {**opts, "rtol": float(resolved["pe_max_rtol"])}


def scale_grid(spec, density: float):
    """A scene grid specification with its density scaled.

    ``{start, stop, num[, spacing]}`` gets ``num -> max(2, round(num * density))``; an explicit list
    (or ``{"values": [...]}``) is returned unchanged: its points were chosen by hand.
    """
    if not density > 0:
        raise ValueError("density must be positive")
    if isinstance(spec, Mapping) and "num" in spec:
        return {**spec, "num": max(2, int(round(int(spec["num"]) * density)))}
    return spec


def presets_dataset(table: Mapping | None = None) -> xr.Dataset:
    """Every knob of every preset of ``table`` as a Dataset over ``preset`` (CF attrs on each knob)."""
    table = PRESETS if table is None else table
    names = list(table)
    resolved = [resolve(n, table=table) for n in names]
    data = {}
    for knob, (kind, units, long_name, description) in KNOBS.items():
        values = np.array([np.nan if r[knob] is None else r[knob] for r in resolved], dtype=float)
        data[knob] = ("preset", values, {"units": units, "long_name": long_name, "description": description})
    data["q_cutoff"] = ("preset", np.array([q_cutoff(r) for r in resolved]),
                        {"units": "1/sigma", "long_name": "wavenumber cutoff M dq", "description": "grid_m * grid_dq"})
    return xr.Dataset(data, coords={"preset": ("preset", names, {"long_name": "accuracy preset"})},
                      attrs={"title": "granflow accuracy presets", "source": "granflow.presets"})
