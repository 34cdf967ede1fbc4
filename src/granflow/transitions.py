"""Regime transitions of the gas models: the minima of mu(phi) (dilute gas -> dense gas).

For each gas model, variant and convention, and for every eps of a grid, every
interior minimum of ``mu(phi)`` is located by a fine scan of the slope ``d mu/d phi`` (a sign change
from - to +) refined with Brent's root finder on the slope, and its depth (prominence: the rise of mu to the lower of the two bounding
maxima or scan ends) is recorded.  The minima are shallow (about 0.3 % within
+-0.03 of the minimum, docs/physics.md §K hard spot 4), so depth matters as much as
location.  Where the number of minima changes between neighbouring eps values,
the threshold eps is found with Brent's root finder on the extremum of
``d mu/d phi`` between the vanishing minimum and its partner maximum: at a
saddle-node the two merge and that extremum crosses zero.  A minimum that
instead enters or leaves through an end of the scanned phi range is located by
the root of ``d mu/d phi`` at that end.
"""

from __future__ import annotations

import logging
import time

import numpy as np
import xarray as xr
from scipy.optimize import brentq, minimize_scalar

from . import presets
from .api import MODELS, model_variants
from .registry import GAS_MODELS
from .inelasticity import CONVENTIONS, check_convention
from .variables import Variable, coordinate_attrs

__all__ = ["GAS_MODELS", "gas_cases", "mu_function", "find_minima", "threshold", "gas_transitions"]

log = logging.getLogger(__name__)


def gas_cases() -> list[tuple[str, str]]:
    """Every (model, variant) pair of the gas models."""
    return [(m, v) for m in GAS_MODELS for v in model_variants(m)]


def mu_function(model: str, variant: str, convention: str):
    """``f(phi, d) -> mu``: the model's vectorised friction, bypassing the Dataset layer."""
    import importlib

    check_convention(convention)
    module = importlib.import_module(MODELS[model].split(":")[0])
    return lambda phi, d: module.values(np.asarray(phi, dtype=float), np.asarray(d, dtype=float), convention, variant)["mu"]


def find_minima(f, phi_scan: np.ndarray, d: float, xtol: float = 1e-10) -> list[dict]:
    """Interior minima of ``mu(phi)`` at ``d = 1 - eps``: scan on ``phi_scan``, refine with Brent.

    A minimum is a sign change of ``d mu/d phi`` from negative to non-negative between two scan
    points (central differences); Brent's root finder locates the zero of the slope inside that
    interval.  This sees a minimum as soon as it lies inside the scanned range, also in its first or
    last interval, consistently with :func:`boundary_crossing`.

    Returns a list of dicts with ``phi`` (location), ``mu`` (value), ``depth`` (prominence: the rise
    to the lower of the two bounding maxima, or scan ends), ``side`` (+1 if that maximum lies at
    larger phi, -1 otherwise) and ``partner`` (its scan phi).
    """
    mu = f(phi_scan, d)
    slope = _slope(f, phi_scan, d)
    idx = np.flatnonzero((slope[:-1] < 0) & (slope[1:] >= 0))
    out = []
    for k, i in enumerate(idx):
        phi_min = float(brentq(lambda p: float(_slope(f, p, d)), phi_scan[i], phi_scan[i + 1], xtol=xtol))
        mu_min = float(f(phi_min, d))
        lo = idx[k - 1] + 1 if k > 0 else 0
        hi = idx[k + 1] if k + 1 < len(idx) else len(mu) - 1
        left = lo + int(np.argmax(mu[lo: i + 1]))
        right = i + 1 + int(np.argmax(mu[i + 1: hi + 1]))
        side = 1 if mu[right] <= mu[left] else -1
        partner = right if side == 1 else left
        out.append({"phi": phi_min, "mu": mu_min, "depth": float(mu[partner]) - mu_min,
                    "side": side, "partner": float(phi_scan[partner])})
    return out


def _slope(f, phi, d, h=1e-6):
    return (f(phi + h, d) - f(phi - h, d)) / (2.0 * h)


def threshold(f, minimum: dict, d_with: float, d_without: float, margin: float) -> tuple[float, float, bool]:
    """Threshold ``d*`` between ``d_with`` (minimum present) and ``d_without`` (absent).

    ``h(d) = side * extremum of d mu/d phi`` over the window spanning the minimum
    and its partner maximum (plus ``margin``) is positive while the minimum
    exists and crosses zero where it merges with the maximum.  Returns
    ``(d*, phi*, converged)``; ``converged`` is False (and d* NaN) when ``h`` does
    not change sign, e.g. when the minimum left the scan range instead.
    """
    side = minimum["side"]
    a = min(minimum["phi"], minimum["partner"]) - margin
    b = max(minimum["phi"], minimum["partner"]) + margin
    a = max(a, 2e-6)

    def h(d):
        res = minimize_scalar(lambda p: -side * float(_slope(f, p, d)), bounds=(a, b), method="bounded",
                              options={"xatol": 1e-9})
        return -res.fun, res.x

    h_with, h_without = h(d_with)[0], h(d_without)[0]
    if not (h_with > 0 > h_without):
        return np.nan, np.nan, False
    d_star = brentq(lambda d: h(d)[0], d_with, d_without, xtol=1e-14, rtol=1e-12)
    return float(d_star), float(h(d_star)[1]), True


def boundary_crossing(f, phi_edge: float, d_with: float, d_without: float) -> tuple[float, bool]:
    """``d*`` where a minimum enters or leaves the scanned range through ``phi_edge``.

    Root of ``d mu/d phi (phi_edge; d) = 0`` between the two d values (Brent);
    ``(nan, False)`` if not bracketed.
    """
    g = lambda d: float(_slope(f, phi_edge, d))
    if not g(d_with) * g(d_without) < 0:
        return np.nan, False
    return float(brentq(g, d_with, d_without, xtol=1e-14, rtol=1e-12)), True


_META = {
    "phi_min": Variable("packing fraction of the minimum of mu", "1",
                        "location of each interior minimum of mu(phi) (fine scan refined with Brent); undefined (NaN) beyond n_minima"),
    "mu_min": Variable("effective friction at the minimum", "1", "mu at phi_min; undefined (NaN) beyond n_minima"),
    "depth": Variable("depth of the minimum of mu", "1",
                      "prominence: mu of the lower bounding maximum (or scan end) minus mu_min; undefined (NaN) beyond n_minima"),
    "relative_depth": Variable("relative depth of the minimum of mu", "1", "depth / mu_min; undefined (NaN) beyond n_minima"),
    "n_minima": Variable("number of interior minima of mu(phi)", "1", "count of interior minima in the scanned phi range"),
    "eps_threshold": Variable("restitution coefficient where a minimum appears or disappears", "1",
                              "Brent root of the extremum of d mu/d phi between neighbouring eps of the grid; undefined (NaN) where none or not bracketed"),
    "phi_threshold": Variable("packing fraction where the minimum vanishes", "1",
                              "location of the merging minimum and maximum at eps_threshold; undefined (NaN) where none"),
    "threshold_kind": Variable("kind of threshold", "1",
                               "1: saddle-node (the minimum merges with a maximum), 2: the minimum crosses the end of the "
                               "scanned phi range, 0: unresolved; undefined (NaN) for padding"),
}


#: threshold_kind flag values
SADDLE_NODE, BOUNDARY, UNRESOLVED = 1, 2, 0


def _case_transitions(model, variant, convention, d_sorted, phi_scan, xtol):
    f = mu_function(model, variant, convention)
    minima = [find_minima(f, phi_scan, d, xtol) for d in d_sorted]
    thresholds = []
    margin = 3.0 * float(np.max(np.diff(phi_scan)))
    for k in range(len(d_sorted) - 1):
        n0, n1 = len(minima[k]), len(minima[k + 1])
        if n0 == n1:
            continue
        with_idx, without_idx = (k, k + 1) if n0 > n1 else (k + 1, k)
        vanishing = min(minima[with_idx], key=lambda m: m["depth"])
        d_star, phi_star, ok = threshold(f, vanishing, d_sorted[with_idx], d_sorted[without_idx], margin)
        kind = SADDLE_NODE
        if not ok:
            edge = phi_scan[0] if vanishing["phi"] - phi_scan[0] < phi_scan[-1] - vanishing["phi"] else phi_scan[-1]
            d_star, ok = boundary_crossing(f, edge, d_sorted[with_idx], d_sorted[without_idx])
            phi_star, kind = float(edge), BOUNDARY
        if not ok:
            kind = UNRESOLVED
            log.warning("%s/%s/%s: minimum count changes between eps=%.6g and %.6g but neither a saddle-node "
                        "nor a boundary crossing was bracketed", model, variant, convention,
                        1 - d_sorted[k], 1 - d_sorted[k + 1])
        thresholds.append((1.0 - d_star, phi_star, float(kind)))
    return minima, thresholds


def gas_transitions(cases=None, eps=None, conventions=CONVENTIONS, phi_range=(1e-3, 0.6),
                    n_scan: int | None = None, xtol: float = 1e-10, preset: str | None = None) -> xr.Dataset:
    """Minima of mu(phi) and their threshold eps for every gas (model, variant) and convention.

    Parameters
    ----------
    cases : list of (model, variant), optional
        Default: :func:`gas_cases`.
    eps : 1-d array_like
        Restitution coefficients (a fine grid, e.g. 0.5 ... 0.9999).
    conventions : sequence of str
    phi_range : (float, float)
        Scanned packing fractions (interior minima only).
    n_scan : int, optional
        Points of the linear phi scan before the Brent refinement; default the ``n_scan`` of
        :data:`granflow.presets.DEFAULT_PRESET`.
    xtol : float
        Brent tolerance on the location of each minimum.
    preset : str, optional
        Accuracy preset of the default ``n_scan`` (default :data:`granflow.presets.DEFAULT_PRESET`);
        recorded with ``n_scan`` in the attributes (:func:`granflow.presets.record`).

    Returns
    -------
    xarray.Dataset
        Dims ``(convention, case, eps, minimum)`` for the minima and
        ``(convention, case, threshold)`` for the thresholds; coordinates
        ``case_model`` and ``case_variant`` along ``case``.
    """
    cases = list(cases or gas_cases())
    preset = preset or presets.DEFAULT_PRESET
    n_scan = int(presets.resolve(preset)["n_scan"]) if n_scan is None else int(n_scan)
    eps = np.asarray(eps, dtype=float)
    order = np.argsort(1.0 - eps)
    d_sorted = (1.0 - eps)[order]
    phi_scan = np.linspace(phi_range[0], phi_range[1], int(n_scan))
    results = {}
    start = time.perf_counter()
    for j, (model, variant) in enumerate(cases):
        for convention in conventions:
            results[(model, variant, convention)] = _case_transitions(model, variant, convention, d_sorted, phi_scan, xtol)
        elapsed = time.perf_counter() - start
        log.info("transitions %s/%s done (%d/%d cases, %.1f s elapsed, ETA %.1f s)", model, variant, j + 1,
                 len(cases), elapsed, elapsed / (j + 1) * (len(cases) - j - 1))
    n_min = max([1] + [len(m) for mins, _ in results.values() for m in mins])
    n_thr = max([1] + [len(t) for _, t in results.values()])
    shape = (len(conventions), len(cases), len(eps), n_min)
    arrays = {k: np.full(shape, np.nan) for k in ("phi_min", "mu_min", "depth")}
    count = np.zeros(shape[:3], dtype=np.int64)
    thr = {k: np.full((len(conventions), len(cases), n_thr), np.nan) for k in ("eps_threshold", "phi_threshold", "threshold_kind")}
    for ic, convention in enumerate(conventions):
        for jc, (model, variant) in enumerate(cases):
            minima, thresholds = results[(model, variant, convention)]
            for k_sorted, mins in enumerate(minima):
                ie = order[k_sorted]
                count[ic, jc, ie] = len(mins)
                for m, entry in enumerate(sorted(mins, key=lambda e: e["phi"])):
                    arrays["phi_min"][ic, jc, ie, m] = entry["phi"]
                    arrays["mu_min"][ic, jc, ie, m] = entry["mu"]
                    arrays["depth"][ic, jc, ie, m] = entry["depth"]
            for t, (e_star, p_star, kind) in enumerate(thresholds):
                thr["eps_threshold"][ic, jc, t] = e_star
                thr["phi_threshold"][ic, jc, t] = p_star
                thr["threshold_kind"][ic, jc, t] = kind
    dims4 = ("convention", "case", "eps", "minimum")
    data = {k: (dims4, v, _META[k].attrs()) for k, v in arrays.items()}
    data["relative_depth"] = (dims4, arrays["depth"] / arrays["mu_min"], _META["relative_depth"].attrs())
    data["n_minima"] = (dims4[:3], count, _META["n_minima"].attrs())
    data["status"] = (dims4[:3], np.where(count > 0, "minimum", "no_minimum").astype(str),
                      {"units": "1", "long_name": "status of the minimum search",
                       "description": "minimum: at least one interior minimum of mu(phi) in the scanned range "
                                      "(phi_min, mu_min hold them); no_minimum: mu(phi) is monotonic there (NaN)"})
    data.update({k: (("convention", "case", "threshold"), v, _META[k].attrs()) for k, v in thr.items()})
    data["threshold_kind"][2].update(flag_values=[UNRESOLVED, SADDLE_NODE, BOUNDARY],
                                     flag_meanings="unresolved saddle_node range_boundary")
    ds = xr.Dataset(data, coords={
        "convention": ("convention", list(conventions)),
        "case": ("case", [f"{m}/{v}" for m, v in cases]),
        "case_model": ("case", [m for m, _ in cases]),
        "case_variant": ("case", [v for _, v in cases]),
        "eps": ("eps", eps),
        "d": ("eps", 1.0 - eps),
        "minimum": ("minimum", np.arange(n_min)),
        "threshold": ("threshold", np.arange(n_thr)),
    }, attrs={"title": "minima of mu(phi) of the gas models (dilute gas -> dense gas transition)",
              "phi_range": list(map(float, phi_range)), "n_scan": int(n_scan), "brent_xtol": float(xtol),
              **presets.record(preset, {"n_scan": int(n_scan)})})
    own = {"case": {"units": "1", "long_name": "gas model/variant", "description": "<model>/<variant> of the case"},
           "case_model": {"units": "1", "long_name": "gas model of the case", "description": "granflow model name"},
           "case_variant": {"units": "1", "long_name": "variant of the case", "description": "the model's variant"},
           "minimum": {"units": "1", "long_name": "index of the minimum", "description": "minima in increasing phi"},
           "threshold": {"units": "1", "long_name": "index of the eps threshold",
                         "description": "eps where the number of minima changes, in the order found"}}
    for name, attrs in {**coordinate_attrs(), **own}.items():
        if name in ds.coords:
            ds[name].attrs.update(attrs)
    return ds
