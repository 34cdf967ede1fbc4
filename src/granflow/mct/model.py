"""``granflow.evaluate("mct", phi, eps, **settings)``: quiescent granular MCT correlators.

For every (eps, phi) the correlator equation of docs/physics.md §4.1,

    Phi_q'' + nu_q Phi_q' + Omega_q^2 [Phi_q + int_0^t m_q(t-t') Phi_q'(t') dt'] = 0,

is solved by the time-doubling scheme (docs/physics.md §6) with the granular MCT kernel (§4.1-4.2) and
PY statics (§3), and the non-ergodicity parameter f_q (§4.1) is computed.  Units: sigma = m = T = 1.

All points share one time grid (same h0 and points per block give the same t_i); where a solve stopped
early (status ``decayed``, ``max_iterations`` or ``non_finite``) the remaining times hold NaN, and
the ``status`` / ``converged`` variables and the log say so.

Domain (:mod:`granflow.domain`, docs/domain.md): 0 < phi < 0.64 (the PY S(q) of a flowing state), 0 <= eps < 1,
no Peclet number.
"""

from __future__ import annotations

import json
import logging
import time

import numpy as np
import xarray as xr

from .. import presets
from ..knob_checks import check_knobs
from . import statics
from .dynamics import collision_frequency, solver_coefficients
from .glass import nonergodicity_parameter
from .kernels import GranularMCTKernel
from ..grids import grid_from_name
from .timedoubling import STATUSES, MemoryEquation, SolverSettings, shared_times, solve

__all__ = ["evaluate", "solve_point", "label_elastic", "VARIANTS"]

log = logging.getLogger(__name__)

#: the MCT model has no variants.
VARIANTS: tuple[str, ...] = ()

_SOURCE = "granflow.mct (docs/physics.md §3, §4.1-4.2, §6)"


def solve_point(phi: float, eps: float, grid="standard", closure: str = "carnahan_starling",
                settings: SolverSettings | None = None):
    """Solve the quiescent granular MCT equation at one (phi, eps); returns (kernel, Solution)."""
    kern = GranularMCTKernel(phi, eps, grid)
    a, b, w = solver_coefficients(kern.q, kern.s, phi, eps, closure)
    return kern, solve(MemoryEquation(a, b, w, kern), settings or SolverSettings())


def label_elastic(ds: xr.Dataset, elastic_d: float) -> xr.Dataset:
    """Store the elastic point as ``eps = 1.0`` exactly (so ``ds.sel(eps=1.0)`` works).

    The solver needs ``d = 1 - eps > 0``: the elastic point is computed at ``d = elastic_d`` (e.g. 1e-9),
    which the ``d`` coordinate keeps and the ``elastic_d`` attribute records; the ``eps`` label of that
    point is 1.0 instead of ``1 - elastic_d``.
    """
    d = np.atleast_1d(ds["d"].values)
    elastic = np.isclose(d, elastic_d, rtol=1e-9, atol=0.0)
    eps = np.where(elastic, 1.0, np.atleast_1d(ds["eps"].values))
    attrs = {**ds["eps"].attrs}
    attrs["description"] = (attrs.get("description", "restitution coefficient")
                            + f"; eps = 1 is computed at d = 1 - eps = {elastic_d:g} (the d coordinate)")
    out = ds.assign_coords(eps=("eps", eps, attrs) if "eps" in ds.dims else ((), float(eps[0]), attrs))
    out.attrs["elastic_d"] = float(elastic_d)
    return out


def _attrs(units, long_name, description):
    return {"units": units, "long_name": long_name, "description": description}


def _settings(preset, grid, settings) -> tuple[statics.Grid, SolverSettings, dict]:
    """(grid, SolverSettings, preset record) from a preset name (default :data:`~granflow.presets.MCT_QUIESCENT`)."""
    base = dict(presets.MCT_QUIESCENT) if preset is None else presets.resolve(preset)
    knobs = {k: base[k] for k in ("grid_m", "grid_dq", *presets.SOLVER_KNOBS)}
    if grid is not None:
        g = grid_from_name(tuple(grid) if isinstance(grid, list) else grid)
        knobs.update(grid_m=g.m, grid_dq=g.dq)
    knobs.update({k: v for k, v in settings.items() if k in knobs})
    changed = {k: v for k, v in knobs.items() if v != base[k]}
    record = {"accuracy_preset": (preset or "mct_quiescent") + ("+overrides" if changed else ""),
              "accuracy_knobs": json.dumps(knobs, sort_keys=True), "accuracy_overrides": json.dumps(changed, sort_keys=True)}
    check_knobs(knobs)
    cfg = SolverSettings(**{**presets.solver_knobs(knobs), **{k: v for k, v in settings.items() if k not in knobs}})
    return statics.Grid(int(knobs["grid_m"]), float(knobs["grid_dq"])), cfg, record


def evaluate(phi, d, grid=None, closure: str = "carnahan_starling", pe=None, convention=None, preset=None,
             **settings) -> xr.Dataset:
    """Quiescent granular MCT correlators on an (eps, phi) grid.

    Parameters
    ----------
    phi, d : 1-d float arrays
        Packing fractions and inelasticities ``d = 1 - eps`` (as passed by :func:`granflow.evaluate`).
    grid : str, statics.Grid or (M, dq)
        Wavenumber grid, default that of the preset (standard: M = 100, dq = 0.4).
    closure : str
        Contact value chi in omega_c (``granflow.hard_spheres.chi``), default Carnahan-Starling.
    pe : ignored unless given
        Shear is not part of this model (quiescent); a Peclet number raises ValueError.
    convention : ignored
        Accepted for :func:`granflow.sweep`; the gas-model normalisation does not enter MCT.
    preset : str, optional
        An accuracy preset of :data:`granflow.presets.PRESETS` (grid and solver knobs); default the
        quiescent MCT settings :data:`granflow.presets.MCT_QUIESCENT`.
    **settings
        :class:`~granflow.mct.timedoubling.SolverSettings` fields overriding the preset
        (``points_per_block``, ``h0``, ``t_max``, ``rtol``, ``atol``, ``max_iterations``,
        ``decay_threshold``, ``start_points``, ``anderson_depth``, ``plain_iterations``).

    Returns
    -------
    xarray.Dataset
        ``phi_q(eps, phi, t, q)``, ``m_q``, ``f_q(eps, phi, q)``, ``s_q(phi, q)``, ``status``, ``converged``,
        ``iterations(eps, phi, t)``, ``max_iterations``, ``mean_iterations``, ``max_residual``, ``omega_c``;
        settings as attributes.
    """
    if pe is not None:
        raise ValueError("the quiescent MCT model takes no Peclet number (shear belongs to GITT)")
    phi = np.atleast_1d(np.asarray(phi, dtype=float))
    eps = 1.0 - np.atleast_1d(np.asarray(d, dtype=float))
    g, cfg, record = _settings(preset, grid, settings)
    q = g.q
    shape = (eps.size, phi.size)

    results = {}
    start = time.perf_counter()
    for a, e in enumerate(eps):
        for b, p in enumerate(phi):
            kern, sol = solve_point(p, e, g, closure, cfg)
            nep = nonergodicity_parameter(kern)
            results[a, b] = (sol, nep)
            log.info("mct eps=%g phi=%g: %s, %d blocks, max %d iterations/point, %.2f s (total %.1f s)",
                     e, p, sol.report.status, sol.report.blocks, sol.report.max_iterations,
                     sol.report.elapsed, time.perf_counter() - start)
            if not sol.report.converged:
                log.warning("mct eps=%g phi=%g not converged: %s", e, p, sol.report.message)
            if not nep.converged:
                log.warning("mct eps=%g phi=%g: f_q iteration not converged (%d iterations)", e, p, nep.iterations)

    t_longest = shared_times(sol.t for sol, _ in results.values())
    nt = t_longest.size
    phi_q = np.full(shape + (nt, q.size), np.nan)
    m_q = np.full_like(phi_q, np.nan)
    iterations = np.zeros(shape + (nt,), dtype=np.int64)
    f_q = np.zeros(shape + (q.size,))
    status = np.empty(shape, dtype=object)
    max_residual = np.zeros(shape)
    nep_ok = np.zeros(shape, dtype=bool)
    omega_c = np.zeros(phi.size)
    s_q = np.stack([statics.structure_factor(q, p) for p in phi])
    for (a, b), (sol, nep) in results.items():
        n = sol.t.size
        phi_q[a, b, :n] = sol.phi
        m_q[a, b, :n] = sol.m
        iterations[a, b, :n] = sol.report.iterations
        f_q[a, b] = nep.f
        status[a, b] = sol.report.status
        max_residual[a, b] = sol.report.max_residual
        nep_ok[a, b] = nep.converged
        omega_c[b] = collision_frequency(phi[b], closure)
    converged = np.isin(status.astype(str), STATUSES[:2])
    if not np.all(np.isfinite(phi_q[..., :1, :])):
        raise RuntimeError("non-finite initial values")  # cannot happen: Phi(0) = 1

    dims2, dims4 = ("eps", "phi"), ("eps", "phi", "t", "q")
    ds = xr.Dataset(
        {
            "phi_q": (dims4, phi_q, _attrs("1", "normalised density correlator Phi_q(t)",
                      "solution of docs/physics.md §4.1 (KSZ granular MCT, Phi_q(0)=1) by the Fuchs et al. 1991 "
                      "time-doubling scheme (docs/physics.md §6); NaN after a solve stopped early (see status)")),
            "m_q": (dims4, m_q, _attrs("1", "memory kernel m_q(t)",
                    "granular MCT kernel docs/physics.md §4.1-4.2 (factor 1/2 restored, A_q(eps)) at Phi(t); NaN after an early stop")),
            "f_q": (("eps", "phi", "q"), f_q, _attrs("1", "non-ergodicity parameter f_q",
                    "largest solution of f/(1-f) = m[f] (docs/physics.md §4.1), iterated from f = 1; 0 in the liquid")),
            "s_q": (("phi", "q"), s_q, _attrs("1", "static structure factor S(q)", "Percus-Yevick, docs/physics.md §3")),
            "status": (dims2, status.astype(str), {"long_name": "solver status",
                       "description": "converged (reached t_max), decayed (early stop below decay_threshold), "
                                      "max_iterations or non_finite (solve stopped; see log)", "units": "1"}),
            "converged": (dims2, converged, _attrs("1", "solve converged", "status is converged or decayed")),
            "nep_converged": (dims2, nep_ok, _attrs("1", "f_q iteration converged", "within its iteration limit")),
            "iterations": (("eps", "phi", "t"), iterations, _attrs("1", "fixed-point iterations per time point",
                           "Anderson-accelerated iteration of the implicit step, docs/physics.md §6 step 4; 0 for short-time points")),
            "max_iterations": (dims2, iterations.max(axis=-1), _attrs("1", "largest iterations per point", "max over t")),
            "mean_iterations": (dims2, iterations.mean(axis=-1), _attrs("1", "mean iterations per point",
                                "mean over the stored t grid (padding counts as 0)")),
            "max_residual": (dims2, max_residual, _attrs("1", "largest last fixed-point change",
                             "max over t and q of |Phi^(k+1) - Phi^(k)| at the accepted iterate")),
            "omega_c": (("phi",), omega_c, _attrs("sqrt(T/m)/sigma", "Enskog collision frequency",
                        f"omega_c = 24 phi chi/sqrt(pi), chi = {closure} (docs/physics.md §2)")),
        },
        coords={
            "t": ("t", t_longest, _attrs("sigma sqrt(m/T)", "time", "stored points of the time-doubling grid")),
            "q": ("q", q, _attrs("1/sigma", "wavenumber", f"midpoint grid q_i = (i + 1/2) dq, M = {g.m}, dq = {g.dq}")),
        },
        attrs={"source": _SOURCE, "grid_M": g.m, "grid_dq": g.dq, "closure": closure,
               **{f"solver_{k}": v for k, v in cfg.as_attrs().items()}, **record},
    )
    return ds
