"""GITT rheology at fixed Peclet number: ``granflow.evaluate("gitt", phi, eps, pe, effect=...)``.

For each (phi, eps, Pe) (units sigma = m = T = 1, ``Pe = gammadot/omega_c``) one sheared
correlator solve (:mod:`.correlators`) gives the kernel stress and pressure integrals
(:mod:`.stress`); the Enskog stress is closed form.  ``effect`` selects the stress terms
(figMuSto): ``full`` = tau^K + tau^E, ``kernel`` = tau^K, ``enskog`` = tau^E (no solve at all;
the pressure is then P0).  ``mu = tau-bar / P-bar``.

Domain (:mod:`granflow.domain`, docs/domain.md): 0 < phi < 0.64, 0 <= eps < 1, finite Pe > 0; past random
close packing (``extrapolate=True``) the Bagnold mu grows to 10.6 (phi = 0.74, eps = 0.85; docs/domain.md).
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, replace
from typing import Mapping

import numpy as np
import xarray as xr

from .. import presets
from ..hard_spheres import PHI_RCP
from ..knob_checks import check_knobs
from ..mct.dynamics import collision_frequency
from ..grids import grid_from_name
from ..mct.timedoubling import SolverSettings, shared_times
from ..parallel import map_points
from ..variables import Variable
from .correlators import solve_sheared
from .resolution import Resolution
from .stress import bare_pressure, kernel_integrals, tau_enskog
from .switches import EFFECTS, Switches

__all__ = ["Accuracy", "point", "evaluate", "VARIANTS", "DECAYED_BELOW"]

log = logging.getLogger(__name__)

#: the GITT model has no variants (its alternatives are the switches and ``effect``).
VARIANTS: tuple[str, ...] = ()

#: a solve counts as complete for the stress integrals when ``max_q |Phi_q(t_end)|`` is below this.
DECAYED_BELOW = 1e-3


_GRID_KNOBS = ("grid_m", "grid_dq")


@dataclass(frozen=True, init=False)
class Accuracy:
    """Numerical knobs of GITT: the wavenumber grid, the solver settings, the resolution rules per (phi, eps)
    (``resolution``: adaptive N, refined grid, first step), the Pe_max tolerance of a Bagnold search and the
    preset they started from.

    The one type the settings take from the config (or the API's keywords) to the solver and the file
    attributes.  Build it from a preset and overrides (:meth:`from_preset`, :meth:`from_knobs`), from the
    keyword layout of the API (:meth:`from_options`) or from the plain dict of a rule param
    (:meth:`from_dict`, the inverse of :meth:`to_dict`); :meth:`as_attrs` writes it into a result file.
    The default is :data:`granflow.presets.DEFAULT_PRESET`.  Knobs that differ from the named preset are
    recorded as overrides.  ``solver.points_per_block`` is the largest N; :meth:`solver_at` gives the
    settings of one solve.
    """

    grid: tuple[int, float]
    solver: SolverSettings
    preset: str
    resolution: Resolution
    pe_max_rtol: float

    def __init__(self, grid=None, solver=None, preset: str = presets.DEFAULT_PRESET, resolution=None,
                 pe_max_rtol: float | None = None):
        """Every part not given is the default preset's (``Accuracy()`` is the default accuracy)."""
        knobs = presets.resolve() if None in (grid, solver, resolution, pe_max_rtol) else None
        g = grid_from_name(tuple(grid) if isinstance(grid, list) else grid) if grid is not None else None
        object.__setattr__(self, "grid", (g.m, g.dq) if g is not None else (int(knobs["grid_m"]), float(knobs["grid_dq"])))
        object.__setattr__(self, "solver", solver if solver is not None else SolverSettings(**presets.solver_knobs(knobs)))
        object.__setattr__(self, "preset", preset)
        object.__setattr__(self, "resolution", resolution if resolution is not None
                           else Resolution(**presets.resolution_knobs(knobs)))
        object.__setattr__(self, "pe_max_rtol", float(pe_max_rtol if pe_max_rtol is not None else knobs["pe_max_rtol"]))

    def grid_at(self, phi: float):
        """The wavenumber grid of one solve at phi: :attr:`grid`, refined from ``fine_grid_phi`` on (:mod:`.resolution`)."""
        return self.resolution.grid(self.grid, phi)

    def solver_at(self, phi: float, eps: float, chi: str = "clisby_mccoy") -> SolverSettings:
        """The solver settings of one solve at (phi, eps): N and h0 from :attr:`resolution` (:mod:`.resolution`)."""
        return self.resolution.apply(self.grid, self.solver, phi, eps, chi)[1]

    @classmethod
    def from_knobs(cls, resolved: Mapping, preset: str | None = None) -> "Accuracy":
        """The accuracy of resolved knobs (every knob of :data:`granflow.presets.KNOBS`,
        :func:`granflow.presets.resolve`).

        ``preset`` is the name recorded (default :data:`~granflow.presets.DEFAULT_PRESET`, the knobs that
        differ from it then count as overrides).  Raises ValueError for settings the solver rejects (e.g.
        points_per_block not a multiple of 4), and knobs that do not describe a solve together
        (:func:`granflow.knob_checks.check_knobs`).
        """
        check_knobs(resolved)
        return cls(grid=(int(resolved["grid_m"]), float(resolved["grid_dq"])),
                   solver=SolverSettings(**presets.solver_knobs(resolved)), preset=preset or presets.DEFAULT_PRESET,
                   resolution=Resolution(**presets.resolution_knobs(resolved)),
                   pe_max_rtol=float(resolved["pe_max_rtol"]))

    @classmethod
    def from_preset(cls, preset: str | None = None, overrides: Mapping | None = None) -> "Accuracy":
        """The knobs of ``preset`` (default :data:`~granflow.presets.DEFAULT_PRESET`) with ``overrides``."""
        return cls.from_knobs(presets.resolve(preset, overrides), preset)

    @classmethod
    def from_options(cls, options: Mapping) -> tuple["Accuracy", dict]:
        """Split keyword ``options`` into (Accuracy, the rest): ``preset``, ``grid``, the solver and
        resolution fields and ``pe_max_rtol``.

        A ``preset`` name (:data:`granflow.presets.PRESETS`: ``draft``, ``standard``, ``precise``,
        ``reference``; default :data:`~granflow.presets.DEFAULT_PRESET`) sets every knob; explicit
        ``grid`` or other knobs override it.  A name outside the table (an extra preset of a
        config, already resolved) is accepted when every grid, solver and resolution knob is given.
        ``accuracy=`` hands over an :class:`Accuracy` (or its :meth:`to_dict`) already resolved, instead of
        the knobs.
        """
        names = set(SolverSettings.__dataclass_fields__) | set(presets.RESOLUTION_KNOBS) | {"pe_max_rtol"}
        if options.get("accuracy") is not None:
            knobs = sorted(k for k in options if k in names or k in ("grid", "preset"))
            if knobs:
                raise ValueError(f"give accuracy= or the knobs {knobs}, not both")
            given = options["accuracy"]
            rest = {k: v for k, v in options.items() if k != "accuracy"}
            return (given if isinstance(given, cls) else cls.from_dict(given)), rest
        name = options.get("preset") or presets.DEFAULT_PRESET
        given = {k: options[k] for k in options if k in names}
        if "grid" in options:
            g = grid_from_name(tuple(options["grid"]) if isinstance(options["grid"], list) else options["grid"])
            given.update(grid_m=g.m, grid_dq=g.dq)
        complete = set(presets.SOLVER_KNOBS) | set(_GRID_KNOBS) | set(presets.RESOLUTION_KNOBS) <= set(given)
        if name not in presets.PRESETS and complete:
            knobs = {**presets.resolve(), **given}
        else:
            knobs = {**presets.resolve(name, {k: v for k, v in given.items() if k in presets.KNOBS}),
                     **{k: v for k, v in given.items() if k not in presets.KNOBS}}
        check_knobs(knobs)  # refused by name before the solver settings refuse them without one
        solver = {k: knobs[k] for k in SolverSettings.__dataclass_fields__ if k in knobs}
        resolution = Resolution(**{k: knobs[k] for k in presets.RESOLUTION_KNOBS if k in knobs})
        rest = {k: v for k, v in options.items() if k not in names and k not in ("grid", "preset")}
        return cls(grid=(int(knobs["grid_m"]), float(knobs["grid_dq"])), solver=SolverSettings(**solver), preset=name,
                   resolution=resolution, pe_max_rtol=float(knobs["pe_max_rtol"])), rest

    @classmethod
    def from_dict(cls, data: Mapping) -> "Accuracy":
        """The accuracy of a plain dict (:meth:`to_dict`, the ``gitt.accuracy`` layout of a rule param);
        ValueError naming any key that is not a knob."""
        accuracy, rest = cls.from_options(data)
        if rest:
            raise ValueError(f"unknown accuracy knobs {sorted(rest)}")
        return accuracy

    def to_dict(self) -> dict:
        """Plain (JSON, YAML) form: ``preset``, ``grid`` as ``[M, dq]``, the solver and resolution knobs and
        ``pe_max_rtol`` (:func:`granflow.presets.config_accuracy`)."""
        return {"preset": self.preset, **presets.config_accuracy(self.knobs())}

    def knobs(self) -> dict:
        """Every knob (:data:`granflow.presets.KNOBS` names)."""
        g = grid_from_name(self.grid)
        solver = self.solver.as_attrs()
        return {"grid_m": g.m, "grid_dq": g.dq,
                **{k: (None if solver[k] == "none" else solver[k]) for k in presets.SOLVER_KNOBS},
                **{k: getattr(self.resolution, k) for k in presets.RESOLUTION_KNOBS}, "pe_max_rtol": self.pe_max_rtol}

    def as_attrs(self) -> dict:
        """netCDF attributes: ``grid_M``, ``grid_dq``, ``solver_*``, ``pe_max_rtol`` and the preset record
        (``accuracy_preset``, ``accuracy_knobs``, ``accuracy_overrides``; :func:`granflow.presets.record`)."""
        g = grid_from_name(self.grid)
        return {"grid_M": g.m, "grid_dq": g.dq, **{f"solver_{k}": v for k, v in self.solver.as_attrs().items()},
                "pe_max_rtol": self.pe_max_rtol, **presets.record(self.preset, self.knobs())}


def point(phi: float, eps: float, pe: float, effect: str = "full", switches: Switches | None = None,
          accuracy: Accuracy | None = None, keep_correlators: bool = False) -> dict:
    """GITT rheology at one (phi, eps, Pe).

    Returns
    -------
    dict
        ``mu, tau, tau_kernel, tau_enskog, pressure, pressure_0, pressure_kernel`` (reduced by nT),
        ``omega_c``, ``status`` (the solve's: ``closed_form``, ``converged``, ``decayed``, ``max_iterations``,
        ``non_finite``, or ``not_decayed`` for a solve that reached ``t_max`` with ``phi_end >= DECAYED_BELOW``,
        its stress integrals cut short), ``converged`` (true exactly for the first three), ``phi_end``
        (max_q |Phi_q| at the last time), ``blocks``, ``kernel_calls`` proxy ``iterations``,
        ``max_iterations``, ``wall_time``; with ``keep_correlators`` also ``t`` and ``phi_q``.
    """
    if effect not in EFFECTS:
        raise ValueError(f"effect must be one of {EFFECTS}, got {effect!r}")
    switches = switches or Switches()
    accuracy = accuracy or Accuracy()
    start = time.perf_counter()
    p0 = float(bare_pressure(phi, switches.chi))
    t_e = float(tau_enskog(phi, pe))
    out = {"tau_enskog": t_e, "pressure_0": p0, "tau_kernel": 0.0, "pressure_kernel": 0.0,
           "status": "closed_form", "converged": True, "phi_end": 0.0, "blocks": 0, "iterations": 0,
           "max_iterations": 0, "points_per_block": 0, "grid_m": 0}
    if effect != "enskog":
        settings = accuracy.solver_at(phi, eps, switches.chi)
        run = solve_sheared(phi, eps, pe, switches, accuracy.grid_at(phi), settings)
        rep = run.solution.report
        k = kernel_integrals(run, eps, switches)
        phi_end = run.phi_end()
        converged = bool(rep.converged and phi_end < DECAYED_BELOW)
        out.update(tau_kernel=k["tau_kernel"], pressure_kernel=k["pressure_kernel_1"] + k["pressure_kernel_2"],
                   status=rep.status if converged or not rep.converged else "not_decayed", converged=converged,
                   phi_end=phi_end,
                   blocks=rep.blocks, iterations=int(rep.iterations.sum()), max_iterations=rep.max_iterations,
                   omega_c=run.omega_c, points_per_block=settings.points_per_block, grid_m=run.kernel.q.size)
        if keep_correlators:
            out.update(t=run.solution.t, phi_q=run.solution.phi, q=run.kernel.q)
        if not out["converged"]:
            log.warning("gitt phi=%g eps=%g Pe=%g: %s, max|Phi(t_end)| = %.2g (%s)", phi, eps, pe, out["status"],
                        phi_end, rep.message)
    else:
        out["omega_c"] = collision_frequency(phi, switches.chi)
    tau = out["tau_enskog"] * (effect != "kernel") + out["tau_kernel"]
    pressure = p0 + out["pressure_kernel"]
    out.update(tau=tau, pressure=pressure, mu=tau / pressure, wall_time=time.perf_counter() - start)
    if not np.isfinite(out["mu"]):
        out.update(converged=False, status="non_finite")
        log.warning("gitt phi=%g eps=%g Pe=%g: non-finite mu", phi, eps, pe)
    return out


_META = {
    "mu": Variable("effective friction tau/P", "1", "mu = tau-bar/P-bar (GITT, eqTauGITT and the pressure equation)"),
    "tau": Variable("shear stress tau/(nT)", "1", "tau-bar of the selected effect: full = tau^K + tau^E, kernel = tau^K, enskog = tau^E"),
    "tau_kernel": Variable("kernel shear stress tau^K/(nT)", "1",
                           "(1+eps) gammadot/(120 pi^2 n) int dt int dk k^4 S'(k) S'(k(t))/S(k)^2 Phi^2 / sqrt(1+gamma^2/3) (eqTauGITT, docs/physics.md §4.4); 0 for effect enskog"),
    "tau_enskog": Variable("Enskog shear stress tau^E/(nT)", "1", "(5/4) Pe eta*_E(phi) (docs/physics.md item 15)"),
    "pressure": Variable("pressure P/(nT)", "1", "P0 + the two kernel integrals (docs/physics.md §4.5); P0 for effect enskog"),
    "pressure_0": Variable("bare pressure P0/(nT)", "1", "1 + 4 phi chi (docs/physics.md item 16, chi per switch)"),
    "pressure_kernel": Variable("kernel pressure (P - P0)/(nT)", "1", "sum of the 1/(36 pi^2) and +-1/(12 pi^2) integrals (docs/physics.md §4.5)"),
    "omega_c": Variable("Enskog collision frequency", "sqrt(T/m)/sigma", "omega_c = 24 phi chi/sqrt(pi) (docs/physics.md §2)"),
    "phi_end": Variable("largest |Phi_q| at the last solved time", "1", "max |Phi_q(t_end)| over the q the stress integrals read at t_end (granflow.gitt.correlators.read_by_stress); the stress integrals are complete when small"),
    "converged": Variable("point converged", "1", f"solver converged or decayed and phi_end < {DECAYED_BELOW} (or closed form)",
                          dtype="bool"),
    "blocks": Variable("time-doubling blocks", "1", "number of completed blocks of the solve (0: closed form)", dtype="int64"),
    "iterations": Variable("fixed-point iterations", "1", "total implicit-step iterations of the solve (one kernel call each)",
                           dtype="int64"),
    "max_iterations": Variable("largest iterations per time point", "1", "max over the time points of the solve", dtype="int64"),
    "points_per_block": Variable("points per time-doubling block N", "1",
                                 "N of the solve (adaptive: granflow.gitt.resolution, docs/numerics.md §4.1; 0: closed form)",
                                 dtype="int64"),
    "grid_m": Variable("wavenumbers M of the solve", "1",
                       "M of the solve's grid at the cutoff M dq = 40 (refined from fine_grid_phi on: granflow.gitt.resolution; "
                       "0: closed form)", dtype="int64"),
    "wall_time": Variable("wall time", "s", "wall-clock seconds for this point"),
}


def on_grid(phi_q: np.ndarray, q_from: np.ndarray, q_to: np.ndarray) -> np.ndarray:
    """Correlators ``phi_q (T, M)`` on wavenumbers ``q_from`` moved to ``q_to``, linearly in q (the same
    array if the grids agree).  From the refined midpoint grid to its parent this is the mean of each pair."""
    if q_from.shape == q_to.shape and np.allclose(q_from, q_to):
        return phi_q
    return np.stack([np.interp(q_to, q_from, row) for row in phi_q]) if len(phi_q) else np.empty((0, q_to.size))


def _grid_points(phi, eps, pe):
    return [(a, b, c, float(p), float(e), float(x)) for a, e in enumerate(eps) for b, p in enumerate(phi)
            for c, x in enumerate(pe)]


def evaluate(phi, d, pe=None, *, effect: str = "full", keep_correlators: bool = False, scheduler: str = "synchronous",
             num_workers: int | None = None, convention=None, **options) -> xr.Dataset:
    """GITT rheology on an (eps, phi, pe) grid (registered as ``granflow.evaluate("gitt", ...)``).

    Parameters
    ----------
    phi, d : 1-d arrays
        Packing fractions and ``d = 1 - eps``.
    pe : 1-d array
        Peclet numbers (required).
    effect : {"full", "kernel", "enskog"}
    keep_correlators : bool
        Also return ``phi_q(eps, phi, pe, t, q)`` (NaN after an early stop) on one shared time grid: every
        solve then keeps the preset's points per block, and the first step is the one that resolves the
        densest state of the domain (phi = 0.64, eps = 1; :mod:`.resolution`), whatever the points.
    scheduler, num_workers
        How the points are spread (:func:`granflow.parallel.map_points`).
    convention
        Ignored (gas-model normalisation), accepted for uniform calls.
    **options
        GITT switches (:class:`Switches` fields) and accuracy knobs (``grid`` and
        :class:`~granflow.mct.timedoubling.SolverSettings` fields).
    """
    if pe is None:
        raise ValueError("GITT needs a Peclet number: granflow.evaluate('gitt', phi, eps, pe, ...)")
    switches, rest = Switches.from_options(options)
    accuracy, rest = Accuracy.from_options(rest)
    if rest:
        raise TypeError(f"unknown GITT options: {sorted(rest)}")
    phi = np.atleast_1d(np.asarray(phi, dtype=float))
    eps = 1.0 - np.atleast_1d(np.asarray(d, dtype=float))
    if keep_correlators:
        # stored correlators share one time grid t_i = i h0 2^b (also across the slabs of a dataset): every
        # solve keeps the preset's N and takes the first step that resolves every state of the domain
        h0 = accuracy.resolution.first_step(accuracy.solver.h0, PHI_RCP, 1.0, grid_from_name(accuracy.grid_at(PHI_RCP)).q,
                                            switches.chi)
        accuracy = replace(accuracy, solver=replace(accuracy.solver, h0=h0),
                           resolution=replace(accuracy.resolution, points_per_quality=None, first_step_fraction=None))
    pe = np.atleast_1d(np.asarray(pe, dtype=float))
    if np.any(pe <= 0):
        raise ValueError("Pe must be positive")
    items = _grid_points(phi, eps, pe)
    results = map_points(lambda it: point(it[3], it[4], it[5], effect, switches, accuracy, keep_correlators),
                         items, scheduler, num_workers, label=f"gitt {effect}")
    shape = (eps.size, phi.size, pe.size)
    dims = ("eps", "phi", "pe")
    data = {}
    for name, meta in _META.items():
        arr = np.zeros(shape, dtype=meta.dtype)
        for it, res in zip(items, results):
            arr[it[:3]] = res[name]
        data[name] = (dims, arr, meta.attrs())
    status = np.empty(shape, dtype=object)
    for it, res in zip(items, results):
        status[it[:3]] = res["status"]
    data["status"] = (dims, status.astype(str), {"long_name": "solver status", "units": "1",
                      "description": "closed_form (effect enskog), converged, decayed, max_iterations, non_finite or "
                                     f"not_decayed (t_max reached with phi_end >= {DECAYED_BELOW})"})
    coords = {}
    if keep_correlators and effect != "enskog":
        longest = shared_times(r["t"] for r in results)
        q = grid_from_name(accuracy.grid).q
        phi_q = np.full(shape + (longest.size, q.size), np.nan)
        for it, res in zip(items, results):
            phi_q[it[:3] + (slice(0, res["t"].size),)] = on_grid(res["phi_q"], res["q"], q)
        data["phi_q"] = (dims + ("t", "q"), phi_q, Variable(
            "normalised density correlator Phi_q(t)", "1",
            "sheared granular MCT correlator (eqMCT with the ISHSM kernel, docs/physics.md §4.3), on the preset's grid "
            "(solves on the refined grid interpolated linearly in q); NaN after the solve stopped").attrs())
        coords = {"t": ("t", longest, {"units": "sigma sqrt(m/T)", "long_name": "time"}),
                  "q": ("q", q, {"units": "1/sigma", "long_name": "wavenumber"})}
    n_bad = int(np.sum(~data["converged"][1]))
    if n_bad:
        log.warning("gitt: %d of %d points not converged (see the status variable)", n_bad, len(items))
    ds = xr.Dataset(data, coords={"pe": ("pe", pe), **coords},
                    attrs={"model": "gitt", "effect": effect, "source": "granflow.gitt (paper section III; docs/physics.md §4.3-4.6)",
                           **switches.as_attrs(), **accuracy.as_attrs()})
    return ds
