"""Error analysis of the steady part of a sheared run: ratios of sums, correlation time, homogeneity.

Pure numpy, independent of the engine, so that it is tested on synthetic series with known answers. It
runs after the simulation (the summary of a state, redone by the assemblies from the stored series), so
the LAMMPS runs do not hash it (workflow/rules/dem.smk); what a run uses while it runs, the steady-state
detection and the block averages, is :mod:`granflow.dem.stationarity`.

* Ratios of sums, such as the energy dissipated over the energy supplied: :func:`ratio_of_sums`, the
  ratio of the block totals with a jackknife error over the blocks (Efron & Tibshirani, *An Introduction
  to the Bootstrap*, Chapman & Hall 1993, ch. 11). The mean of the block ratios is biased by about the
  squared relative spread of the denominator (E[a/b] != E[a]/E[b]); the ratio of sums is not, to first order.
* Correlation time: the integrated autocorrelation time with Sokal's self-consistent window
  (A. Sokal, in *Functional Integration*, Plenum 1997, §3): ``tau_int = 1/2 + sum_{t=1}^{W} rho(t)``
  with the smallest window ``W >= 5 tau_int``. For an exponential autocorrelation ``exp(-t/tau)``,
  ``tau_int = tau`` up to ``O(1/tau)``: it is the relaxation time of the series in samples.
* Error bars of the means: :func:`correlated_error`, ``sqrt(2 tau_int s^2 / (n - 2 tau_int))`` over the
  ``n`` chunk values of a quantity (Sokal §3: ``var(mean) = 2 tau_int sigma^2 / n``; ``E[s^2] = sigma^2
  (1 - 2 tau_int / n)`` to first order). Its relative uncertainty is about ``sqrt((2W + 1)/(2n))``, 14 % for
  200 chunks and ``tau_int ~ 0.6`` (mu): the standard error of 10 block means has ``1/sqrt(18)`` = 24 % with
  the same data, and it is biased low when a block is not much longer than ``tau_int`` (the temperature:
  ``tau_int`` of 3-13 chunks against blocks of 10-40). The Flyvbjerg-Petersen blocking of the stored states
  plateaus at this value (docs/dem.md §13).
* Homogeneity: inelastic shear flow clusters and bands along the gradient direction y. From
  time-averaged profiles across y, the run is *homogeneous* when the density of every bin lies within
  ``density_tolerance`` of the mean and the mean streaming velocity follows the imposed linear profile
  to within ``velocity_tolerance`` of the velocity difference across the box (docs/dem.md).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from .stationarity import block_average

__all__ = ["ratio_of_sums", "integrated_autocorrelation", "correlated_error", "Homogeneity", "homogeneity"]

log = logging.getLogger(__name__)


def ratio_of_sums(numerator, denominator) -> tuple[float, float]:
    """``sum(numerator) / sum(denominator)`` over blocks and its jackknife standard error (module docstring).

    Parameters
    ----------
    numerator, denominator : array_like
        One value per block (e.g. the energy dissipated and the energy supplied in each block); at least 2.

    Returns
    -------
    tuple of float
        The ratio and ``sqrt((n - 1)/n sum_i (r_(i) - mean r_(.))^2)``, ``r_(i)`` the ratio without block i.
    """
    a, b = np.ravel(np.asarray(numerator, dtype=float)), np.ravel(np.asarray(denominator, dtype=float))
    if a.shape != b.shape or a.size < 2:
        raise ValueError(f"ratio_of_sums needs two equal series of at least 2 blocks, got {a.size} and {b.size}")
    n = a.size
    leave_one_out = (a.sum() - a) / (b.sum() - b)
    error = np.sqrt((n - 1) / n * np.sum((leave_one_out - leave_one_out.mean()) ** 2))
    return float(a.sum() / b.sum()), float(error)


def integrated_autocorrelation(series, window_factor: float = 5.0) -> float:
    """Integrated autocorrelation time of a stationary series, in samples (module docstring).

    Parameters
    ----------
    series : array_like
        Stationary samples, oldest first.
    window_factor : float
        Sokal's ``c``: the sum stops at the first lag ``W >= c tau_int(W)``.

    Returns
    -------
    float
        ``tau_int``: 1/2 for independent samples, above it for positively correlated ones, below it (down
        to 0 or less, where the window closes at the first lag) for anticorrelated ones; ``inf`` if the
        window never closes within the series (the series is too short for its correlation time).
    """
    x = np.asarray(series, dtype=float)
    x = x - x.mean()
    n = x.size
    var = float(np.dot(x, x)) / n
    if n < 4 or var == 0.0:
        return 0.5
    spectrum = np.fft.rfft(x, 2 * n)
    acf = np.fft.irfft(spectrum * np.conj(spectrum))[:n] / (n * var)
    tau = 0.5 + np.cumsum(acf[1:])
    lags = np.arange(1, n)
    closed = np.nonzero(lags >= window_factor * tau)[0]
    return float(tau[closed[0]]) if closed.size else float("inf")


def correlated_error(series, window_factor: float = 5.0, fallback_blocks: int = 10) -> float:
    """Standard error of the mean of a stationary, correlated series (module docstring).

    Parameters
    ----------
    series : array_like
        Stationary samples, oldest first (the chunk values of one quantity over the steady part).
    window_factor : float
        Sokal's ``c`` of :func:`integrated_autocorrelation`.
    fallback_blocks : int
        When the window never closes (the series is too short for its correlation time) or the estimate of
        ``tau_int`` is not positive (a strongly anticorrelated series), the error is the block error of this many
        blocks (:func:`~granflow.dem.stationarity.block_average`), with a warning.

    Returns
    -------
    float
        ``sqrt(2 tau_int s^2 / (n - 2 tau_int))``, ``s^2`` the variance of the samples about their mean (over
        ``n``); ``s / sqrt(n - 1)`` for independent samples (``tau_int = 1/2``); 0 for a constant series.
    """
    x = np.ravel(np.asarray(series, dtype=float))
    tau = integrated_autocorrelation(x, window_factor)
    if not (np.isfinite(tau) and 0.0 < 2.0 * tau < x.size):
        log.warning("correlated_error: integrated autocorrelation time %s over %d samples (the window does not "
                    "close, or anticorrelation makes it <= 0); block error of %d blocks instead", tau, x.size,
                    fallback_blocks)
        return block_average(x, fallback_blocks)[1]
    return float(np.sqrt(2.0 * tau * x.var() / (x.size - 2.0 * tau)))


@dataclass(frozen=True)
class Homogeneity:
    """Homogeneity measures of one run (docs/dem.md).

    Attributes
    ----------
    density_contrast : float
        ``max_b |n_b / mean(n) - 1|`` over the y bins of the time-averaged number density.
    velocity_deviation : float
        ``max_b |u_b - gammadot <y>_b| / (gammadot L_y)``, ``<y>_b`` the mean height of bin b: largest departure of the
        time-averaged streaming velocity from the imposed linear profile, relative to the velocity
        difference across the box.
    homogeneous : bool
        Both measures within their tolerances.
    """

    density_contrast: float
    velocity_deviation: float
    homogeneous: bool


def homogeneity(density, velocity, y_mean, gammadot: float, length: float,
                density_tolerance: float = 0.15, velocity_tolerance: float = 0.05) -> Homogeneity:
    """Decide whether time-averaged y-profiles describe homogeneous simple shear.

    Parameters
    ----------
    density : array_like
        Time-averaged number density (or count) per y bin.
    velocity : array_like
        Time-averaged streaming velocity ``u_x`` per y bin.
    y_mean : array_like
        Mean position of the particles in each bin, measured from the lower box face (the imposed
        profile is compared there, not at the bin centre, which a non-uniform density would bias).
    gammadot : float
        Imposed shear rate.
    length : float
        Box length along y.
    density_tolerance, velocity_tolerance : float
        Thresholds on the two measures (defaults of docs/dem.md).
    """
    n = np.asarray(density, dtype=float)
    u = np.asarray(velocity, dtype=float)
    contrast = float(np.max(np.abs(n / n.mean() - 1.0)))
    deviation = float(np.max(np.abs(u - gammadot * np.asarray(y_mean, dtype=float))) / (gammadot * length))
    return Homogeneity(contrast, deviation, contrast <= density_tolerance and deviation <= velocity_tolerance)
