"""Weighted nonlinear least squares with covariance-based uncertainties, shared by the rheology fits.

Every fit of this package minimises

    chi^2(p) = sum_i w_i r_i(p)^2,

where ``r_i`` is a residual (``ln model - ln data`` for the friction laws, whose values span decades)
and ``w_i`` are weights.  For samples log-spaced in a rate (Pe, I, Wi) the natural weights are the
widths of the cells the samples own on the logarithmic axis (:func:`log_spacing_weights`), so that
the fit approximates ``int (ln mu_model - ln mu_data)^2 d ln Pe`` whatever the sampling.

Uncertainties come from the linearised covariance ``C = s^2 (J^T W J)^-1``
(``J`` the Jacobian of the residuals at the optimum).  With ``absolute_sigma=False`` (default),
``s^2 = chi^2_min / (N - p)``: the scatter about the law sets the error bar, as in
``scipy.optimize.curve_fit``; with ``absolute_sigma=True`` the residuals are taken to be already
divided by their standard deviations and ``s^2 = 1``.

Positive parameters are fitted through their logarithm (``log_params``) so that a fit spanning
several decades is well conditioned; their standard error is propagated back to the linear scale by
``sigma_p = p sigma_{ln p}`` (first order), and ``stderr_log`` keeps the error of ``ln p``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["FitResult", "log_spacing_weights", "weighted_fit", "is_constrained"]


@dataclass(frozen=True)
class FitResult:
    """Outcome of :func:`weighted_fit`.

    Attributes
    ----------
    names : tuple of str
        Parameter names, in order.
    values, stderr : ndarray
        Best-fit parameters and their one-sigma standard errors (linear scale).
    stderr_log : ndarray
        Standard error of ``ln p`` for parameters fitted in log (NaN for the others).
    covariance : ndarray
        Covariance of the fitted variables (``ln p`` for log parameters, ``p`` otherwise).
    chi2 : float
        Weighted sum of squared residuals at the optimum.
    dof : int
        Number of residuals minus number of parameters.
    rms : float
        Weighted RMS residual ``sqrt(chi2 / sum w)``.
    success : bool
        Whether the optimiser reported convergence and the covariance is finite.
    """

    names: tuple[str, ...]
    values: np.ndarray
    stderr: np.ndarray
    stderr_log: np.ndarray
    covariance: np.ndarray
    chi2: float
    dof: int
    rms: float
    success: bool
    message: str = ""
    extra: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> float:
        return float(self.values[self.names.index(name)])

    def error(self, name: str) -> float:
        """One-sigma standard error of parameter ``name``."""
        return float(self.stderr[self.names.index(name)])

    def as_dict(self) -> dict[str, float]:
        """``{name: value, name + "_err": stderr}``."""
        out = {}
        for n, v, e in zip(self.names, self.values, self.stderr):
            out[n] = float(v)
            out[n + "_err"] = float(e)
        return out


def log_spacing_weights(x) -> np.ndarray:
    """Widths of the cells owned by the samples ``x`` on a logarithmic axis, normalised to mean 1.

    Interior sample ``i`` owns ``(ln x_{i+1} - ln x_{i-1}) / 2``; the end samples own the full
    distance to their neighbour.  For exactly log-spaced samples every weight is 1.

    Parameters
    ----------
    x : array_like, 1-D, positive, any order
        Sample positions (e.g. Pe, dimensionless).

    Returns
    -------
    ndarray
        Weights in the order of ``x`` (dimensionless).
    """
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or np.any(~(x > 0)):
        raise ValueError("log_spacing_weights needs a 1-D array of positive values")
    if x.size < 2:
        return np.ones_like(x)
    order = np.argsort(x)
    s = np.log(x[order])
    d = np.diff(s)
    cell = np.empty_like(s)
    cell[1:-1] = 0.5 * (d[1:] + d[:-1])
    cell[0], cell[-1] = d[0], d[-1]
    if not np.all(cell > 0):
        raise ValueError("log_spacing_weights needs distinct sample positions")
    w = np.empty_like(cell)
    w[order] = cell
    return w / w.mean()


def weighted_fit(residual, p0, names, *, weights=None, log_params=(), absolute_sigma=False,
                 bounds=None, max_nfev=None) -> FitResult:
    """Minimise ``sum w_i r_i(p)^2`` and return parameters with covariance-based errors.

    Parameters
    ----------
    residual : callable
        ``residual(p) -> ndarray`` of residuals for linear-scale parameters ``p``.
    p0 : sequence of float
        Starting values (linear scale; strictly positive for ``log_params``).
    names : sequence of str
        Parameter names.
    weights : array_like, optional
        Non-negative weights ``w_i`` (default 1).
    log_params : sequence of str
        Parameters fitted as ``ln p`` (constrained positive).
    absolute_sigma : bool
        If True the residuals are already in units of their standard deviation (see module doc).
    bounds : (lower, upper), optional
        Bounds in the fitted variables (``ln p`` for log parameters).
    max_nfev : int, optional
        Most residual evaluations before the fit stops unconverged (``success`` False); default
        ``2000 (k + 1)`` for ``k`` parameters.

    Returns
    -------
    FitResult
    """
    names = tuple(names)
    is_log = np.array([n in log_params for n in names])
    p0 = np.asarray(p0, dtype=float)
    if np.any(p0[is_log] <= 0):
        raise ValueError("log parameters need positive starting values")
    z0 = np.where(is_log, np.log(np.where(is_log, p0, 1.0)), p0)

    def to_p(z):
        return np.where(is_log, np.exp(np.where(is_log, z, 0.0)), z)

    sqrt_w = None if weights is None else np.sqrt(np.asarray(weights, dtype=float))

    def fun(z):
        r = np.asarray(residual(to_p(z)), dtype=float)
        return r if sqrt_w is None else sqrt_w * r

    from scipy.optimize import least_squares  # here: drawing a fitted law (is_constrained) needs no scipy.optimize

    max_nfev = max_nfev or 2000 * (len(p0) + 1)
    if bounds is None:
        sol = least_squares(fun, z0, method="lm", jac="3-point", x_scale="jac", xtol=1e-15, ftol=1e-15, gtol=1e-15,
                            max_nfev=max_nfev)
    else:
        sol = least_squares(fun, z0, method="trf", jac="3-point", bounds=bounds, x_scale="jac", xtol=1e-15,
                            ftol=1e-15, gtol=1e-15, max_nfev=max_nfev)
    r = sol.fun
    chi2 = float(r @ r)
    n, k = r.size, len(p0)
    dof = n - k
    jac = sol.jac
    try:
        cov = np.linalg.pinv(jac.T @ jac)
        rank_ok = np.linalg.matrix_rank(jac) == k
    except np.linalg.LinAlgError:  # pragma: no cover - pinv rarely fails
        cov, rank_ok = np.full((k, k), np.nan), False
    if not absolute_sigma:
        cov = cov * (chi2 / dof if dof > 0 else np.nan)
    if not rank_ok:
        cov = np.full((k, k), np.nan)
    err_z = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    values = to_p(sol.x)
    stderr = np.where(is_log, values * err_z, err_z)
    wsum = float(np.sum(weights)) if weights is not None else float(n)
    return FitResult(
        names=names, values=values, stderr=stderr, stderr_log=np.where(is_log, err_z, np.nan),
        covariance=cov, chi2=chi2, dof=dof, rms=float(np.sqrt(chi2 / wsum)) if wsum > 0 else np.nan,
        success=bool(sol.success and np.all(np.isfinite(cov))), message=str(sol.message),
    )


def is_constrained(value: float, error: float, max_relative_error: float = 1.0) -> bool:
    """Whether the data constrain a fitted parameter: a finite covariance error of at most
    ``max_relative_error`` times the value's magnitude (default 100 %; a rank-deficient fit has NaN errors)."""
    return bool(np.isfinite(value) and np.isfinite(error) and abs(error) <= max_relative_error * abs(value))
