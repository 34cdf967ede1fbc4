"""The one table of numerical settings: accuracy presets ``draft``, ``standard``, ``precise``, ``reference`` (docs/numerics.md §4).

Every numerical default of granflow lives here: :data:`PRESETS` (the GITT knobs, the scene grid
densities, the gas-model scan), :data:`DEFAULT_PRESET` (``standard``: what ``granflow.evaluate``,
``granflow.bagnold``, the command line and the pipeline start from) and :data:`MCT_QUIESCENT` (the
settings of the quiescent MCT solver, which the accuracy study does not cover).  ``config.yaml``
only *names* a preset (top-level ``preset:``; a scene may name another) and may override single
knobs; it never copies the table.

A preset is a plain dict of knobs (below).  :func:`resolve` picks one by name (from :data:`PRESETS`,
or a table of extra presets, e.g. a test config) and applies overrides; :func:`solver_knobs` gives the
:class:`~granflow.mct.timedoubling.SolverSettings` fields, :func:`gitt_options` the keyword options of
``granflow.evaluate("gitt", ...)``, :func:`config_accuracy` the plain ``gitt.accuracy`` dict (with
``pe_max_rtol``: the keyword options of ``granflow.bagnold("gitt", ...)`` and the layout of
:meth:`granflow.gitt.rheology.Accuracy.to_dict`); :class:`granflow.gitt.rheology.Accuracy` is the one
type the GITT solvers take (``Accuracy.from_knobs`` of resolved knobs); :func:`record` is what every
result file stores (``accuracy_preset`` and ``accuracy_knobs``).

Knobs
-----
``grid_m``, ``grid_dq``
    Wavenumber grid: M midpoints ``q_i = (i + 1/2) dq``; the cutoff is ``M dq`` (40 for the standard
    grid, ``q_max = (M - 1/2) dq = 39.8``).  An override may also give ``grid`` as a name
    (``standard``, ``coarse``, ``fine``) or ``(M, dq)``.
``points_per_block`` (N), ``h0``, ``t_max``, ``rtol``, ``atol``, ``max_iterations``, ``decay_threshold``, ``sound_fit_step``
    :class:`~granflow.mct.timedoubling.SolverSettings` of the correlator solves.
``points_per_quality`` (k), ``min_points_per_block`` (N_min), ``max_points_per_block`` (N_max)
    The adaptive N of :mod:`granflow.gitt.resolution` (docs/numerics.md §4.1): each GITT solve takes
    ``N = min(N_max, max(N_min, k Q))`` with Q the quality factor of the cutoff sound mode
    (445 at phi = 0.01, 89 at 0.05, 3.4 at 0.4, 0.9 at 0.58); N_max (``points_per_block`` when None) is a
    bound on the cost in the dilute gas.  ``points_per_quality = None``: N = points_per_block everywhere.
``sound_fit_step``
    Largest ``omega_d h`` up to which an underdamped component's stencil is fitted to its free sound
    (:mod:`granflow.mct.stencils`, docs/numerics.md §1.5); None: the backward stencils of Fuchs et al.
    The GITT presets take 2.5.  With the backward stencils the cutoff sound modes of the dilute gas died
    numerically, and no preset resolved the gas at its N (the figMuSto points against the backward stencil
    at N = 8192, docs/numerics.md §4.1).
``pe_max_rtol``
    Relative tolerance on the Bagnold ``Pe_max`` (Brent's ``xtol`` in log Pe).
``phi_density``, ``pe_density``, ``eps_density``
    Scene grid densities, *multipliers* of the ``num`` of a ``{start, stop, num}`` grid
    specification of ``config.yaml`` (``num -> max(2, round(num * density))``, :func:`granflow.grids.scale_grid`);
    explicit value lists are left as they are.  ``eps_density`` also scales the eps grid of the
    gas-model transitions.  Applied only where a scene names a preset itself.
``n_scan``
    Points of the linear phi scan of :func:`granflow.transitions.gas_transitions` (a *count*).

The presets and why
-------------------
Measured by :mod:`granflow.accuracy`, ``snakemake -j2 accuracy``: the largest relative error over the
twelve hard points phi = 0.01, 0.05 (the dilute gas), 0.30, 0.40, 0.55, 0.58 (the densest phi of every
scene) x eps = 0.85, 0.99, in the Bagnold state and at Pe = 1e-5, against ``reference``, and the time of
those 24 evaluations.  The measured errors and times are generated from one run into docs/numerics.md
§4 and the README (:mod:`granflow.accuracy.tables`); each preset keeps its :data:`STATED_ERROR` there
(``tests/test_accuracy_tables.py``).

=============  ===================  ======================
preset         N                    grid (M, dq)
=============  ===================  ======================
``draft``      64                   (100, 0.4)
``standard``   10 Q in [128, 384]   (100, 0.4); (200, 0.2)
               (>= 256 from 0.5)    from phi = 0.5
``precise``    2.5 Q in [512,       (200, 0.2)
               1024]
``reference``  5 Q in [512, 2048]   (200, 0.2)
=============  ===================  ======================

What matters, one knob at a time from the reference (the measured errors, per knob and per hard phi:
docs/numerics.md §4):

* points per block N, in the gas: the weakly damped sound modes ``Omega_q ~ q`` (up to q = 40, period
  ~0.16) outlive many doublings of the time step ``h = 2 t / N``.  The need falls with the quality factor
  Q of the cutoff sound mode, ~1/(phi chi): hence the adaptive N (docs/numerics.md §4.1).
* the wavenumber spacing at fixed cutoff, in the dense liquid and the glass, most at phi = 0.58: hence
  the refined grid from phi = 0.5.
* h0, rtol and decay_threshold matter little in the ranges studied.
* the cutoff ``M dq`` is *not* converged (40 -> 48 moves mu by several per cent): it is part of the
  model (the standard Franosch et al. cutoff, docs/physics.md §5), not a numerical knob, and every
  preset keeps ``M dq = 40``.

Presets:

* ``reference``: grid (200, 0.2), N = 512 raised to 5 Q (at most 2048) in the dilute gas, h0 = 1e-7,
  decay_threshold = 1e-8, pe_max_rtol = 1e-7, no other shortcut (rtol 1e-9 as everywhere: tighter
  changes nothing).  Its own error is in the dilute gas: sound under-sampled past the fitted bound
  (docs/numerics.md §4).
* ``precise`` (~0.1 %): grid (200, 0.2) ("fine"), N = 512 raised to 2.5 Q (at most 1024) in the dilute
  gas, h0 = 1e-5, decay_threshold = 1e-3, pe_max_rtol = 1e-4.  N = 512 in the liquid and the glass: an
  adaptive N of 100 Q in [256, 512] acted only from phi ~ 0.37 on, where the sheared glass needs 512 (the
  pressure_trace reconstruction at phi = 0.58); N = 2.5 Q in the gas, where at N = 512 the kernel-only mu
  at phi = 0.01 moved with h0, set by where the fitted bound falls on the time grid (docs/numerics.md §4).
* ``standard`` (~1 %, the default): the standard grid (100, 0.4) refined to (200, 0.2) from phi = 0.5,
  N = 10 Q within [128, 384] and at least 256 from phi = 0.5 (the glass), h0 = 1e-3 capped at 0.04 over
  the fastest rate, decay_threshold = 1e-3, pe_max_rtol = 1e-3; the standard grid alone does not keep
  the 1 % at phi = 0.58.
* ``draft`` (~5 %): the settings granflow used before the presets (N = 64, h0 = 1e-6), with the fitted
  stencil: a quick look only (on its one grid the liquid-gas reconstructions at phi = 0.58 are up to 25 %
  off the reference).

Scene grid densities are not accuracy-tested (their cost is linear in the number of points,
``benchmarks/scaling.py``): ``standard`` halves the config.yaml grids, ``reference`` doubles them.  The
gas minima of mu(phi) are located by Brent from any scan of >= 40 points at no extra cost (``gas_scan_study``,
measured in docs/numerics.md §4), so ``n_scan`` only needs to be dense enough not to miss a shallow minimum.
"""

from __future__ import annotations

import difflib
import json
from typing import Mapping

from .grids import grid_from_name

__all__ = ["KNOBS", "PRESETS", "PRESET_NAMES", "DEFAULT_PRESET", "MCT_QUIESCENT", "SOLVER_KNOBS", "resolve",
           "solver_knobs", "gitt_options", "config_accuracy", "overrides_of", "record",
           "q_cutoff", "CLOSED_FORM", "inherited", "RESOLUTION_KNOBS", "resolution_knobs",
           "STATED_ERROR", "stated_error"]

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
    "sound_fit_step": (float, "1", "largest sound frequency times step of the fitted stencil",
                       "below it an underdamped component's stencil is exact on its free sound (granflow.mct.stencils); "
                       "none: the backward stencils of Fuchs et al. everywhere"),
    "points_per_quality": (float, "1", "points per block per unit sound-mode quality factor",
                           "k of N = min(max_points_per_block, max(min_points_per_block, k Q)), Q = Omega/nu at q_max "
                           "(granflow.gitt.resolution); none: N = points_per_block everywhere"),
    "min_points_per_block": (int, "1", "fewest points per block of the adaptive N", "N_min of the adaptive N (the liquid)"),
    "dense_min_points_per_block": (int, "1", "fewest points per block of the adaptive N in the dense liquid",
                                   "N_min from fine_grid_phi on (the sheared glass); none: min_points_per_block"),
    "max_points_per_block": (int, "1", "most points per block of the adaptive N", "N_max of the adaptive N (the dilute "
                             "gas); none: points_per_block"),
    "first_step_fraction": (float, "1", "largest first step times the fastest rate", "h0 of a GITT solve is "
                            "min(h0, fraction / max_q max(Omega_q, nu_q)) (granflow.gitt.resolution); none: h0 everywhere"),
    "fine_grid_phi": (float, "1", "packing fraction of the refined grid", "from this phi on a GITT solve uses (2M, dq/2), "
                      "the same cutoff (granflow.gitt.resolution); none: the grid everywhere"),
    "pe_max_rtol": (float, "1", "relative tolerance on Pe_max", "Brent xtol in log Pe of the Bagnold root finder"),
    "phi_density": (float, "1", "phi grid density multiplier", "num of {start, stop, num} phi grids times this (scale_grid)"),
    "pe_density": (float, "1", "Pe grid density multiplier", "num of {start, stop, num} Pe grids times this (scale_grid)"),
    "eps_density": (float, "1", "eps grid density multiplier", "num of {start, stop, num} eps grids (scenes, transitions) times this"),
    "n_scan": (int, "1", "phi scan points of the gas transitions", "linear scan of gas_transitions before the Brent refinement"),
}

#: the knobs that are :class:`~granflow.mct.timedoubling.SolverSettings` fields.
SOLVER_KNOBS = ("points_per_block", "h0", "t_max", "rtol", "atol", "max_iterations", "decay_threshold", "sound_fit_step")
#: the knobs of the adaptive resolution (:class:`granflow.gitt.resolution.Resolution` fields).
RESOLUTION_KNOBS = ("points_per_quality", "min_points_per_block", "dense_min_points_per_block", "max_points_per_block",
                    "fine_grid_phi", "first_step_fraction")

#: the table (see the module docstring for the measurements behind it), cheapest first.
PRESETS: dict[str, dict] = {
    "draft": {
        "grid_m": 100, "grid_dq": 0.4, "points_per_block": 64, "h0": 1e-6, "t_max": 1e10, "rtol": 1e-9,
        "atol": 1e-12, "max_iterations": 10_000, "decay_threshold": 1e-6, "pe_max_rtol": 1e-4, "sound_fit_step": 2.5,
        "points_per_quality": None, "min_points_per_block": 64, "dense_min_points_per_block": None,
        "max_points_per_block": None, "fine_grid_phi": None, "first_step_fraction": None,
        "phi_density": 1.0, "pe_density": 1.0, "eps_density": 1.0, "n_scan": 1200,
    },
    "standard": {
        "grid_m": 100, "grid_dq": 0.4, "points_per_block": 384, "h0": 1e-3, "t_max": 1e10, "rtol": 1e-9,
        "atol": 1e-12, "max_iterations": 10_000, "decay_threshold": 1e-3, "pe_max_rtol": 1e-3, "sound_fit_step": 2.5,
        "points_per_quality": 10.0, "min_points_per_block": 128, "dense_min_points_per_block": 256,
        "max_points_per_block": None, "fine_grid_phi": 0.5, "first_step_fraction": 0.04,
        "phi_density": 0.5, "pe_density": 0.5, "eps_density": 0.5, "n_scan": 300,
    },
    "precise": {
        "grid_m": 200, "grid_dq": 0.2, "points_per_block": 512, "h0": 1e-5, "t_max": 1e10, "rtol": 1e-9,
        "atol": 1e-12, "max_iterations": 10_000, "decay_threshold": 1e-3, "pe_max_rtol": 1e-4, "sound_fit_step": 2.5,
        "points_per_quality": 2.5, "min_points_per_block": 512, "dense_min_points_per_block": None,
        "max_points_per_block": 1024, "fine_grid_phi": None, "first_step_fraction": None,
        "phi_density": 1.0, "pe_density": 1.0, "eps_density": 1.0, "n_scan": 1200,
    },
    "reference": {
        "grid_m": 200, "grid_dq": 0.2, "points_per_block": 512, "h0": 1e-7, "t_max": 1e10, "rtol": 1e-9,
        "atol": 1e-12, "max_iterations": 10_000, "decay_threshold": 1e-8, "pe_max_rtol": 1e-7, "sound_fit_step": 2.5,
        "points_per_quality": 5.0, "min_points_per_block": 512, "dense_min_points_per_block": None,
        "max_points_per_block": 2048, "fine_grid_phi": None, "first_step_fraction": None,
        "phi_density": 2.0, "pe_density": 2.0, "eps_density": 2.0, "n_scan": 4800,
    },
}

PRESET_NAMES = tuple(PRESETS)

#: the relative error each preset promises (what each measured at the hard points: docs/numerics.md §4;
#: tests/test_accuracy_tables.py checks it is within this): a difference below it is not resolved by that
#: preset's numerics (e.g. a claim that mu rises at every step of a flow curve, granflow.claims).
STATED_ERROR: dict[str, float] = {"draft": 5e-2, "standard": 1e-2, "precise": 1e-3, "reference": 0.0}


def stated_error(preset: str) -> float:
    """:data:`STATED_ERROR` of a recorded ``accuracy_preset``; 0 (resolve everything) for a preset with
    overrides, an extra preset or a closed-form result."""
    return STATED_ERROR.get(str(preset), 0.0)

#: the record (:func:`record`) of a closed-form result: no numerical knob at all (the gas-model datasets).
CLOSED_FORM = {"accuracy_preset": "none", "accuracy_knobs": "{}", "accuracy_overrides": "{}"}

#: the preset that ``granflow.evaluate``/``granflow.bagnold`` (GITT), the command line and the pipeline start from.
DEFAULT_PRESET = "standard"

#: the quiescent MCT solver (``granflow.evaluate("mct")``, the ``mct_quiescent`` rule, and the
#: :class:`~granflow.mct.timedoubling.SolverSettings` defaults): standard grid, N = 64, h0 = 1e-9 (the
#: correlators are drawn from t = 1e-9), no early stop (the glass plateau runs to t_max).  Not an
#: accuracy-study preset: the study measures sheared GITT; ``granflow.evaluate("mct", ..., preset=...)``
#: takes one of :data:`PRESETS` instead.
MCT_QUIESCENT: dict = {"grid_m": 100, "grid_dq": 0.4, "points_per_block": 64, "h0": 1e-9, "t_max": 1e10,
                       "rtol": 1e-9, "atol": 1e-12, "max_iterations": 10_000, "decay_threshold": None,
                       "sound_fit_step": None}


def _unknown(name: str, known, what: str) -> ValueError:
    close = difflib.get_close_matches(name, list(known), n=3)
    hint = f"; did you mean {', '.join(map(repr, close))}?" if close else ""
    return ValueError(f"unknown {what} {name!r}{hint} (known: {', '.join(sorted(known))})")


#: knobs for which None means "off" (no early stop; fixed N; no separate N_max).
_NONE_ALLOWED = ("decay_threshold", "sound_fit_step", "points_per_quality", "fine_grid_phi", "first_step_fraction", "max_points_per_block",
                 "dense_min_points_per_block")


def _coerce(knob: str, value):
    kind = KNOBS[knob][0]
    if value is None:
        if knob in _NONE_ALLOWED:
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
        g = grid_from_name(out.pop("grid"))
        out.setdefault("grid_m", g.m)
        out.setdefault("grid_dq", g.dq)
    return out


def _table(extra: Mapping | None) -> dict:
    """:data:`PRESETS` plus extra presets (new names only: the built-in entries are not redefined)."""
    extra = dict(extra or {})
    clash = sorted(set(extra) & set(PRESETS))
    if clash:
        raise ValueError(f"presets {clash} are built in (granflow.presets.PRESETS) and cannot be redefined; "
                         "name a new preset, or override single knobs next to `preset:`")
    return {**PRESETS, **extra}


def resolve(preset: str | Mapping | None = None, overrides: Mapping | None = None, table: Mapping | None = None) -> dict:
    """The knobs of a preset with overrides applied: a plain dict of every knob in :data:`KNOBS`.

    Parameters
    ----------
    preset : str or mapping, optional
        A preset name (:data:`PRESETS` or ``table``), or a knob mapping (completed from
        :data:`DEFAULT_PRESET`).  Default :data:`DEFAULT_PRESET`.
    overrides : mapping, optional
        Knobs to replace (``grid`` may stand for ``grid_m`` and ``grid_dq``).
    table : mapping, optional
        Extra presets ``{name: {knob: value}}`` (e.g. a test config's ``presets:``), with names not in
        :data:`PRESETS`; an entry may be partial and is completed from :data:`DEFAULT_PRESET`.

    Raises
    ------
    ValueError
        For an unknown preset or knob (with the close matches), an extra preset redefining a
        built-in one, or an invalid value.
    """
    table = _table(table)
    preset = DEFAULT_PRESET if preset is None else preset
    if isinstance(preset, str):
        if preset not in table:
            raise _unknown(preset, table, "preset")
        entry = table[preset]
    elif isinstance(preset, Mapping):
        entry = preset
    else:
        raise TypeError(f"preset must be a name or a mapping, got {type(preset).__name__}")
    knobs = dict(PRESETS[DEFAULT_PRESET])
    for source in (entry, overrides or {}):
        for name, value in _expand(source).items():
            if name not in KNOBS:
                raise _unknown(name, KNOBS, "accuracy knob")
            knobs[name] = _coerce(name, value)
    return knobs


def overrides_of(preset: str, resolved: Mapping, table: Mapping | None = None) -> dict:
    """The knobs of ``resolved`` that differ from the preset ``preset`` (what was overridden)."""
    base = resolve(preset, table=table)
    return {k: resolved[k] for k in KNOBS if k in resolved and resolved[k] != base[k]}


def record(preset: str, resolved: Mapping, table: Mapping | None = None) -> dict:
    """Attributes every result file stores about its numerics.

    ``accuracy_preset`` (the preset name, ``"<name>+overrides"`` when knobs were overridden),
    ``accuracy_knobs`` (JSON of every knob given, resolved) and ``accuracy_overrides`` (JSON of the knobs
    that differ from the named preset; ``{}`` if none, or if ``preset`` is a name outside the tables,
    e.g. an extra preset of a config already resolved into ``resolved``).
    """
    known = preset in PRESETS or preset in (table or {})
    changed = overrides_of(preset, resolved, table) if known else {}
    return {"accuracy_preset": preset + ("+overrides" if changed else ""),
            "accuracy_knobs": json.dumps({k: resolved[k] for k in KNOBS if k in resolved}, sort_keys=True),
            "accuracy_overrides": json.dumps(changed, sort_keys=True)}


def inherited(*attrs: Mapping) -> dict:
    """The :func:`record` of a result derived from inputs with attributes ``attrs`` (e.g. an analysis of
    GITT datasets): the inputs' record if they agree, else their presets joined by ``", "`` and
    ``accuracy_knobs`` as the JSON list of the inputs' knobs.  Inputs without a record count as ``none``."""
    records = [{k: a.get(k, v) for k, v in CLOSED_FORM.items()} for a in attrs]
    if not records:
        return dict(CLOSED_FORM)
    if all(r == records[0] for r in records):
        return dict(records[0])
    return {"accuracy_preset": ", ".join(sorted({r["accuracy_preset"] for r in records})),
            "accuracy_knobs": json.dumps([json.loads(r["accuracy_knobs"]) for r in records], sort_keys=True),
            "accuracy_overrides": json.dumps([json.loads(r["accuracy_overrides"]) for r in records], sort_keys=True)}


def solver_knobs(resolved: Mapping) -> dict:
    """The :class:`~granflow.mct.timedoubling.SolverSettings` fields of resolved knobs."""
    return {k: resolved[k] for k in SOLVER_KNOBS}


def q_cutoff(resolved: Mapping) -> float:
    """Wavenumber cutoff ``M dq`` of resolved knobs (units 1/sigma)."""
    return resolved["grid_m"] * resolved["grid_dq"]


def resolution_knobs(resolved: Mapping) -> dict:
    """The :class:`~granflow.gitt.resolution.Resolution` fields of resolved knobs."""
    return {k: resolved[k] for k in RESOLUTION_KNOBS}


def gitt_options(resolved: Mapping) -> dict:
    """Keyword options of ``granflow.evaluate("gitt", ...)``: ``grid`` as ``[M, dq]``, the solver and resolution knobs.

    With ``pe_max_rtol`` added (:func:`config_accuracy`) this is the layout of ``config.yaml`` ``gitt.accuracy``.
    """
    return {"grid": [int(resolved["grid_m"]), float(resolved["grid_dq"])], **solver_knobs(resolved),
            **resolution_knobs(resolved)}


def config_accuracy(resolved: Mapping) -> dict:
    """The ``config.yaml`` ``gitt.accuracy`` mapping of resolved knobs (:func:`gitt_options` plus ``pe_max_rtol``)."""
    return {**gitt_options(resolved), "pe_max_rtol": float(resolved["pe_max_rtol"])}


