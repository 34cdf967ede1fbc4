"""Master-curve collapse of the friction curves mu(Pe) below the Bagnold point (paper eqMupe, figMas99/85).

The law (paper eqMupe), for one packing fraction phi,

    mu(Pe) = mu2 / (1 + Pe0 / Pe),                                    (1)

with ``mu2`` (dimensionless) and ``Pe0`` (a Peclet number ``gammadot/omega_c``).

Rescaled variables (paper figMas99/85): ``x = Pe / Pe_max`` and ``y = mu / mu(Pe_max)``, with
``Pe_max(phi)`` the Bagnold point.  Inserting (1) and ``mu(Pe_max) = mu2 / (1 + Pe0/Pe_max)``:

    y(x) = [mu2 / (1 + Pe0/(x Pe_max))] / [mu2 / (1 + Pe0/Pe_max)]
         = (1 + x0) / (1 + x0 / x),        x0 = Pe0 / Pe_max.          (2)

``mu2`` drops out, ``y(1) = 1`` identically, and each curve is left with one number, ``x0``.  The
curves of different phi therefore collapse onto one master curve **if and only if**
``x0 = Pe0(phi) / Pe_max(phi)`` does not depend on phi: eqMupe alone does not imply the collapse, it
needs in addition ``Pe0 ∝ Pe_max``.  Limits of (2): ``y -> (1 + x0) x / x0`` for ``x << x0`` (slope 1 in
log-log, so a change of ``x0`` shifts the low-x tail vertically by ``ln[(1 + x0)/x0]``) and
``y -> 1 + x0`` for ``x >> x0``.

Fits are least squares in ``ln mu`` (or ``ln y``), with samples weighted by the width of the cell
they own on the ``ln Pe`` axis (:func:`granflow.analysis.fitting.log_spacing_weights`): the fit
approximates ``int (ln mu_fit - ln mu)^2 d ln Pe``, the natural measure for log-spaced Pe.
Uncertainties are the covariance errors of :mod:`granflow.analysis.fitting` (scaled by the residual
scatter unless ``sigma`` is given).

Collapse quality: for each curve, the weighted RMS of ``ln y - ln y_ref`` over its samples, i.e.
``sqrt( int (ln y - ln y_ref)^2 d ln x / int d ln x )``.  This is a relative (fractional) distance:
0.05 means the curve lies about 5 % from the reference.  Two references are available:

* ``"law"``: the master law (2) with the global ``x0`` fitted over the collapsing set;
* ``"empirical"``: model free, the mean ``ln y`` of the *other* curves of the set at the same
  ``ln x`` (linear interpolation in ``ln x``; points outside every other curve's range are skipped).
  It is zero whenever the curves coincide, whether or not they follow (2).

One module of about 430 lines on purpose: the rescaling, the fits of (2) and the collapse metrics are
one analysis and one dataset (:func:`master_curve_dataset`).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..variables import coordinate_attrs
from .fitting import FitResult, log_spacing_weights, weighted_fit

__all__ = [
    "master_law", "rescaled_law", "rescale", "fit_master_law", "fit_rescaled", "fit_global",
    "collapse_metric", "empirical_collapse_metric", "collapse_range", "master_curve_dataset",
]


def master_law(pe, mu2, pe0):
    """Friction law ``mu = mu2 / (1 + Pe0/Pe)`` (paper eqMupe, eq. (1) of the module). Dimensionless.

    Parameters
    ----------
    pe : array_like
        Peclet number ``Pe = gammadot/omega_c`` (dimensionless).
    mu2 : float
        Large-Pe plateau of mu (dimensionless).
    pe0 : float
        Crossover Peclet number (dimensionless).
    """
    pe = np.asarray(pe, dtype=float)
    return mu2 / (1.0 + pe0 / pe)


def rescaled_law(x, x0):
    """Rescaled master law ``y = (1 + x0) / (1 + x0/x)`` with ``x = Pe/Pe_max`` (eq. (2) of the module).

    ``y(1) = 1`` for every ``x0``; ``x0 = Pe0/Pe_max`` (dimensionless).
    """
    x = np.asarray(x, dtype=float)
    return (1.0 + x0) / (1.0 + x0 / x)


def rescale(pe, mu, pe_max, mu_max):
    """Rescaled curve ``(Pe / Pe_max, mu / mu(Pe_max))`` of figMas99/85. Both dimensionless.

    Parameters
    ----------
    pe, mu : array_like
        Peclet numbers and friction coefficients (broadcast together).
    pe_max : array_like
        Bagnold-point Peclet number ``Pe_max`` (broadcasts against ``pe``).
    mu_max : array_like
        ``mu`` at ``Pe = Pe_max`` (broadcasts against ``mu``).
    """
    return np.asarray(pe, dtype=float) / pe_max, np.asarray(mu, dtype=float) / mu_max


def _positive_finite(*arrays):
    keep = np.ones(np.broadcast(*arrays).shape, dtype=bool)
    for a in arrays:
        keep &= np.isfinite(a) & (a > 0)
    return keep


def fit_master_law(pe, mu, *, sigma=None, p0=None) -> FitResult:
    """Fit ``mu = mu2 / (1 + Pe0/Pe)`` (paper eqMupe) to one curve, in ``ln mu`` with ln-Pe cell weights.

    Parameters
    ----------
    pe, mu : array_like, 1-D
        Samples of one curve (non-finite or non-positive samples are dropped).
    sigma : float or array_like, optional
        Standard deviation of ``ln mu`` (i.e. the relative error of mu).  If given, errors are absolute
        (``absolute_sigma``) and each residual is divided by it; otherwise they are scaled by the
        scatter about the law.
    p0 : (mu2, pe0), optional
        Starting values; by default ``mu2 = max mu`` and ``Pe0`` the Pe where mu is closest to ``mu2/2``.

    Returns
    -------
    FitResult
        Parameters ``mu2`` (dimensionless) and ``pe0`` (dimensionless Peclet number), both positive.
    """
    pe = np.asarray(pe, dtype=float)
    mu = np.asarray(mu, dtype=float)
    sig = None if sigma is None else np.broadcast_to(np.asarray(sigma, dtype=float), pe.shape)
    keep = _positive_finite(pe, mu)
    pe, mu = pe[keep], mu[keep]
    if sig is not None:
        sig = sig[keep]
    if pe.size < 3:
        raise ValueError("fit_master_law needs at least three positive samples")
    if p0 is None:
        mu2 = float(np.max(mu))
        p0 = (mu2, float(pe[np.argmin(np.abs(np.log(mu / (0.5 * mu2))))]))
    lnmu = np.log(mu)
    scale = 1.0 if sig is None else sig

    def residual(p):
        return (np.log(master_law(pe, p[0], p[1])) - lnmu) / scale

    return weighted_fit(residual, p0, ("mu2", "pe0"), weights=log_spacing_weights(pe),
                        log_params=("mu2", "pe0"), absolute_sigma=sig is not None)


def _curve_arrays(x, y):
    """Positive finite samples of a rescaled curve, the trivial point ``x = 1`` removed (it fixes nothing)."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    keep = _positive_finite(x, y) & (np.abs(np.log(np.where(x > 0, x, 1.0))) > 1e-12)
    return x[keep], y[keep]


def _fit_x0(curves, sigma=None, x0_start=None) -> FitResult:
    xs, ys, ws = [], [], []
    for x, y in curves:
        x, y = _curve_arrays(x, y)
        if x.size == 0:
            continue
        xs.append(x)
        ys.append(np.log(y))
        ws.append(log_spacing_weights(x) if x.size > 1 else np.ones(1))
    if not xs:
        raise ValueError("no usable samples (need x != 1 and positive finite x, y)")
    x, lny, w = np.concatenate(xs), np.concatenate(ys), np.concatenate(ws)
    if x.size < 2:
        raise ValueError("need at least two usable samples")
    if x0_start is None:
        # invert (2) at every sample with y < 1 + x0 ~ take the median of x0 = x (1 - y)/(y - x)
        with np.errstate(divide="ignore", invalid="ignore"):
            guess = x * (1.0 - np.exp(lny)) / (np.exp(lny) - x)
        guess = guess[np.isfinite(guess) & (guess > 0)]
        x0_start = float(np.median(guess)) if guess.size else 0.1
    scale = 1.0 if sigma is None else sigma

    def residual(p):
        return (np.log(rescaled_law(x, p[0])) - lny) / scale

    return weighted_fit(residual, (x0_start,), ("x0",), weights=w, log_params=("x0",),
                        absolute_sigma=sigma is not None)


def fit_rescaled(x, y, *, sigma=None) -> FitResult:
    """Fit the rescaled law ``y = (1 + x0)/(1 + x0/x)`` (eq. (2)) to one rescaled curve.

    Least squares in ``ln y`` with ln-x cell weights; the sample at ``x = 1`` is dropped (both sides
    equal 1 there by construction).  ``sigma``: standard deviation of ``ln y``, as in
    :func:`fit_master_law`.

    Returns
    -------
    FitResult
        Parameter ``x0 = Pe0/Pe_max`` (dimensionless, positive).
    """
    return _fit_x0([(x, y)], sigma=sigma)


def fit_global(curves, *, sigma=None) -> FitResult:
    """One master law (2) for a set of rescaled curves: a single ``x0`` fitted to all of them.

    Each curve's samples get ln-x cell weights normalised to mean 1 within that curve, so that every
    curve with the same number of samples counts equally.  The error of ``x0`` is the covariance
    error scaled by the residual scatter (which is dominated by the imperfection of the collapse
    unless ``sigma`` is given).

    Parameters
    ----------
    curves : iterable of (x, y)
        Rescaled curves ``x = Pe/Pe_max``, ``y = mu/mu(Pe_max)``.
    """
    return _fit_x0(list(curves), sigma=sigma)


def _weighted_rms(x, r):
    w = log_spacing_weights(x) if x.size > 1 else np.ones_like(x)
    return float(np.sqrt(np.sum(w * r * r) / np.sum(w)))


def collapse_metric(x, y, x0) -> float:
    """RMS distance of one rescaled curve to the master law (2) with parameter ``x0``.

    ``d = sqrt( sum_i w_i [ln y_i - ln y_law(x_i; x0)]^2 / sum_i w_i )`` with ln-x cell weights
    ``w_i``: the RMS over ``ln x`` of the relative distance.  Dimensionless; 0 for a curve on the law.
    The sample at ``x = 1`` is kept (its distance is 0 by construction, it is part of the curve).
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    keep = _positive_finite(x, y)
    x, y = x[keep], y[keep]
    if x.size == 0:
        return float("nan")
    return _weighted_rms(x, np.log(y) - np.log(rescaled_law(x, x0)))


def empirical_collapse_metric(curves) -> np.ndarray:
    """Model-free collapse metric: each curve against the mean of the others (see the module doc).

    For curve ``i`` and each of its samples ``(x_j, y_j)``, the reference is the mean over the other
    curves ``k`` that cover ``ln x_j`` of their ``ln y`` linearly interpolated in ``ln x``; the metric is
    the ln-x weighted RMS of ``ln y_j - reference`` over the covered samples.  Dimensionless; NaN for a
    curve no other curve overlaps.

    Parameters
    ----------
    curves : sequence of (x, y)

    Returns
    -------
    ndarray
        One value per curve.
    """
    prepared = []
    for x, y in curves:
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        keep = _positive_finite(x, y)
        u, v = np.log(x[keep]), np.log(y[keep])
        order = np.argsort(u)
        prepared.append((u[order], v[order]))
    out = np.full(len(prepared), np.nan)
    for i, (u, v) in enumerate(prepared):
        total = np.zeros_like(u)
        count = np.zeros_like(u)
        for k, (uk, vk) in enumerate(prepared):
            if k == i or uk.size < 2:
                continue
            inside = (u >= uk[0]) & (u <= uk[-1])
            total[inside] += np.interp(u[inside], uk, vk)
            count[inside] += 1
        covered = count > 0
        if np.any(covered):
            out[i] = _weighted_rms(np.exp(u[covered]), v[covered] - total[covered] / count[covered])
    return out


def collapse_range(phi, metric, threshold):
    """The longest run of consecutive packing fractions whose collapse metric is ``<= threshold``.

    Parameters
    ----------
    phi : array_like
        Packing fractions (any order; sorted internally).
    metric : array_like
        Collapse metric per phi (NaN counts as failing).
    threshold : float
        Largest accepted metric (dimensionless).

    Returns
    -------
    (phi_min, phi_max) : tuple of float
        Ends of the longest run (the first one on ties); ``(nan, nan)`` if no phi passes.  This turns
        "the collapse is good for phi in [0.10, 0.35]" into a measured statement.
    """
    phi = np.asarray(phi, dtype=float)
    metric = np.asarray(metric, dtype=float)
    order = np.argsort(phi)
    ok = (metric[order] <= threshold)
    best, start, best_run = (np.nan, np.nan), None, 0
    for i, good in enumerate(np.append(ok, False)):
        if good and start is None:
            start = i
        elif not good and start is not None:
            if i - start > best_run:
                best_run, best = i - start, (float(phi[order][start]), float(phi[order][i - 1]))
            start = None
    return best


def _attrs(units, long_name, description):
    return {"units": units, "long_name": long_name, "description": description}


def master_curve_dataset(ds: xr.Dataset, *, mu="mu", pe="pe", pe_max="pe_max", mu_max="mu_max",
                         phi="phi", fit_range=None, threshold=0.05, refine=True,
                         max_iterations=10) -> xr.Dataset:
    """Master-curve analysis of a set of friction curves ``mu(phi, Pe)``.

    Parameters
    ----------
    ds : xarray.Dataset
        ``mu`` with dims ``(phi, <pe dim>)``; ``pe`` either the 1-D coordinate of the Pe dimension or a
        2-D variable (Pe values per phi, e.g. when the samples are ``Pe_max(phi)`` times a fixed
        ratio grid); ``pe_max(phi)`` the Bagnold point and ``mu_max(phi)`` = mu at ``Pe_max``.
        NaN samples are ignored.
    fit_range : (phi_lo, phi_hi), optional
        Packing fractions used for the global fit; if given, no refinement is done.
    threshold : float
        Collapse-metric threshold (relative RMS distance) of the "good collapse" range.
    refine : bool
        Without ``fit_range``: if True (default) start from the median of the per-curve ``x0`` (robust
        when most curves collapse), take the longest run of curves within ``threshold`` of that law,
        fit the global ``x0`` on it and repeat until the run no longer changes (at most
        ``max_iterations`` times); if no curve passes, fall back to a fit over all curves.  If False,
        the global fit uses every curve.

    Returns
    -------
    xarray.Dataset
        Rescaled curves ``x``, ``y``; per-phi ``mu2``, ``pe0``, ``x0`` (and ``*_err``), ``fit_rms``;
        global ``x0_global`` (and error), the master curve ``y_master`` on the samples,
        ``collapse_metric`` (against the global law), ``collapse_metric_empirical``,
        ``in_fit_set`` and ``in_collapse_range``; attrs ``collapse_phi_min``/``max`` and ``threshold``.
        Every variable carries ``units``, ``long_name`` and ``description``.
    """
    mu_da = ds[mu]
    if mu_da.ndim != 2 or phi not in mu_da.dims:
        raise ValueError(f"{mu!r} must have two dims, one of them {phi!r}")
    pe_dim = next(d for d in mu_da.dims if d != phi)
    mu_da = mu_da.transpose(phi, pe_dim)
    pe_da = ds[pe].broadcast_like(mu_da).transpose(phi, pe_dim)
    phis = np.asarray(ds[phi].values, dtype=float)
    pe_v, mu_v = np.asarray(pe_da.values, dtype=float), np.asarray(mu_da.values, dtype=float)
    pmax = np.asarray(ds[pe_max].transpose(phi).values, dtype=float)
    mmax = np.asarray(ds[mu_max].transpose(phi).values, dtype=float)
    x, y = rescale(pe_v, mu_v, pmax[:, None], mmax[:, None])

    nphi = phis.size
    per = {k: np.full(nphi, np.nan) for k in ("mu2", "mu2_err", "pe0", "pe0_err", "x0", "x0_err", "fit_rms")}
    for i in range(nphi):
        try:
            res = fit_master_law(pe_v[i], mu_v[i])
        except ValueError:
            continue
        per["mu2"][i], per["mu2_err"][i] = res["mu2"], res.error("mu2")
        per["pe0"][i], per["pe0_err"][i] = res["pe0"], res.error("pe0")
        per["x0"][i], per["x0_err"][i] = res["pe0"] / pmax[i], res.error("pe0") / pmax[i]
        per["fit_rms"][i] = res.rms

    curves = [(x[i], y[i]) for i in range(nphi)]
    if fit_range is not None:
        in_fit = (phis >= fit_range[0]) & (phis <= fit_range[1])
        glob = fit_global([curves[i] for i in np.flatnonzero(in_fit)])
    elif refine:
        # robust start: the median of the per-curve x0 (a majority of collapsing curves fixes it)
        starts = []
        for cx, cy in curves:
            try:
                starts.append(fit_rescaled(cx, cy)["x0"])
            except ValueError:
                pass
        glob = None
        x0_start = float(np.median(starts))
        in_fit = np.zeros(nphi, dtype=bool)
    else:
        in_fit = np.ones(nphi, dtype=bool)
        glob = fit_global(curves)
    lo = hi = np.nan
    for _ in range(max(1, max_iterations)):
        x0_now = x0_start if glob is None else glob["x0"]
        metric = np.array([collapse_metric(cx, cy, x0_now) for cx, cy in curves])
        lo, hi = collapse_range(phis, metric, threshold)
        new_fit = (phis >= lo) & (phis <= hi)
        if not refine or fit_range is not None or not np.any(new_fit) or (
                glob is not None and np.array_equal(new_fit, in_fit)):
            break
        in_fit = new_fit
        glob = fit_global([curves[i] for i in np.flatnonzero(in_fit)])
    if glob is None:  # no curve within the threshold even of the median x0: fall back to all curves
        in_fit = np.ones(nphi, dtype=bool)
        glob = fit_global(curves)
        metric = np.array([collapse_metric(cx, cy, glob["x0"]) for cx, cy in curves])
        lo, hi = collapse_range(phis, metric, threshold)
    in_range = (phis >= lo) & (phis <= hi)
    empirical = empirical_collapse_metric(curves)

    dims2 = (phi, pe_dim)
    out = xr.Dataset(coords={phi: ds[phi], pe_dim: ds[pe_dim]})
    shared = coordinate_attrs()
    for name in (phi, pe_dim):  # the shared CF attributes, unless the input has its own
        if name in shared:
            out[name].attrs = {**shared[name], **ds[name].attrs}
    out["pe_value"] = (dims2, pe_v, _attrs("1", "Peclet number", "Pe = gammadot/omega_c of each sample"))
    out["mu"] = (dims2, mu_v, _attrs("1", "effective friction", "input mu = tau/P"))
    out["x"] = (dims2, x, _attrs("1", "Pe / Pe_max", "rescaled Peclet number (figMas99/85 abscissa)"))
    out["y"] = (dims2, y, _attrs("1", "mu / mu(Pe_max)", "rescaled friction (figMas99/85 ordinate)"))
    out["y_master"] = (dims2, rescaled_law(x, glob["x0"]),
                       _attrs("1", "master curve", "(1 + x0)/(1 + x0/x) with the global x0, at the samples"))
    desc = {
        "mu2": ("1", "mu2", "plateau of mu = mu2/(1 + Pe0/Pe) (eqMupe), fitted per phi in ln mu"),
        "pe0": ("1", "Pe0", "crossover Peclet number of eqMupe, fitted per phi"),
        "x0": ("1", "Pe0 / Pe_max", "per-phi parameter of the rescaled law y = (1 + x0)/(1 + x0/x)"),
        "fit_rms": ("1", "RMS of ln mu residual", "ln-Pe weighted RMS of ln(mu_fit/mu) of the per-phi fit"),
    }
    for k, (u, ln, d) in desc.items():
        out[k] = ((phi,), per[k], _attrs(u, ln, d))
        if k + "_err" in per:
            out[k + "_err"] = ((phi,), per[k + "_err"], _attrs(u, ln + " standard error", "one-sigma covariance error of " + k))
    out["x0_global"] = ((), glob["x0"], _attrs("1", "global Pe0/Pe_max", "single x0 fitted in ln y over the curves in_fit_set"))
    out["x0_global_err"] = ((), glob.error("x0"), _attrs("1", "global x0 standard error", "covariance error scaled by the residual scatter"))
    out["collapse_metric"] = ((phi,), metric, _attrs(
        "1", "collapse metric", "ln-x weighted RMS of ln(y / y_master): relative distance to the global master law"))
    out["collapse_metric_empirical"] = ((phi,), empirical, _attrs(
        "1", "model-free collapse metric", "ln-x weighted RMS of ln y minus the mean ln y of the other curves"))
    out["in_fit_set"] = ((phi,), in_fit, _attrs("1", "in global fit", "curve used for the global x0"))
    out["in_collapse_range"] = ((phi,), in_range, _attrs(
        "1", "in collapse range", "phi inside the longest run with collapse_metric <= threshold"))
    out.attrs.update({"collapse_phi_min": lo, "collapse_phi_max": hi, "threshold": float(threshold),
                      "description": "master-curve collapse of mu(Pe) (paper eqMupe, figMas99/85)"})
    return out
