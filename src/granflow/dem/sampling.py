"""Time-series analysis of a sheared simulation: steady-state detection, block averages, homogeneity.

Pure numpy, independent of the engine, so that it is tested on synthetic series with known answers.

* Steady state: the MSER-5 rule (White, Simulation 69, 323 (1997); Hoad, Robinson & Davies,
  J. Oper. Res. Soc. 61, 1389 (2010)) applied to the granular temperature T(t): the truncation point
  ``d`` minimises the squared standard error of the mean of what is left,
  ``MSER(d) = sum_{i >= d} (x_i - mean_d)^2 / (n - d)^2``, over batch means of 5 samples, searched
  over the first half of the series. The retained part counts as steady when the means of its two
  halves agree within three combined block errors or within 2 % (a stationarity test).
* Error bars: block averages (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)): the standard
  error of the mean of ``n_blocks`` contiguous block means.
* Ratios of sums, such as the energy dissipated over the energy supplied: :func:`ratio_of_sums`, the
  ratio of the block totals with a jackknife error over the blocks (Efron & Tibshirani, *An Introduction
  to the Bootstrap*, Chapman & Hall 1993, ch. 11). The mean of the block ratios is biased by about the
  squared relative spread of the denominator (E[a/b] != E[a]/E[b]); the ratio of sums is not, to first order.
* Correlation time: the integrated autocorrelation time with Sokal's self-consistent window
  (A. Sokal, in *Functional Integration*, Plenum 1997, §3): ``tau_int = 1/2 + sum_{t=1}^{W} rho(t)``
  with the smallest window ``W >= 5 tau_int``. For an exponential autocorrelation ``exp(-t/tau)``,
  ``tau_int = tau`` up to ``O(1/tau)``: it is the relaxation time of the series in samples.
* Homogeneity: inelastic shear flow clusters and bands along the gradient direction y. From
  time-averaged profiles across y, the run is *homogeneous* when the density of every bin lies within
  ``density_tolerance`` of the mean and the mean streaming velocity follows the imposed linear profile
  to within ``velocity_tolerance`` of the velocity difference across the box (docs/dem.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["mser_truncation", "block_means", "block_average", "ratio_of_sums", "integrated_autocorrelation",
           "Homogeneity", "homogeneity"]


def mser_truncation(series, batch: int = 5, drift_tolerance: float = 0.02) -> tuple[int, bool]:
    """Index at which the steady state starts (MSER-``batch``), and whether what follows is stationary.

    Parameters
    ----------
    series : array_like
        Time series (e.g. chunk means of the granular temperature), oldest first.
    batch : int
        Batch size of the batch means the rule is applied to (5 in MSER-5).
    drift_tolerance : float
        Relative difference of the two halves' means accepted whatever their errors (see ``steady``).

    Returns
    -------
    start : int
        First sample of the steady state: the truncation minimising the MSER statistic over the
        first half of the series (a multiple of ``batch``).
    steady : bool
        The retained part is stationary: the means of its two halves agree within three combined
        standard errors (5 blocks each), or within ``drift_tolerance`` of their mean. The second
        clause is there because five blocks underestimate the error of a series whose correlation
        time is a sizeable part of a block (slow temperature fluctuations of a small box); a drift
        of T that small does not matter for the Bagnold state, whose mu and Pe do not depend on T in
        the hard-sphere limit. A real drift or an unfinished transient fails both clauses; a minimum
        of the statistic in the second half alone does not (in a small, strongly correlated system
        it is the usual outcome of noise).
    """
    x = np.asarray(series, dtype=float)
    nb = x.size // batch
    if nb < 20:
        raise ValueError(f"MSER needs at least {20 * batch} samples, got {x.size}")
    means = x[: nb * batch].reshape(nb, batch).mean(axis=1)
    tail_count = np.arange(nb, 0, -1, dtype=float)                      # n - d for d = 0 .. nb-1
    tail_sum = np.cumsum(means[::-1])[::-1]
    tail_sq = np.cumsum((means * means)[::-1])[::-1]
    tail_mean = tail_sum / tail_count
    sse = tail_sq - tail_count * tail_mean * tail_mean                 # sum (x - mean_d)^2 over the tail
    mser = sse / tail_count**2
    d = int(np.argmin(mser[: nb // 2 + 1]))
    kept = x[d * batch:]
    half = kept.size // 2
    (m1, e1), (m2, e2) = block_average(kept[:half], 5), block_average(kept[half:], 5)
    close = abs(m1 - m2) <= max(3.0 * np.hypot(e1, e2), drift_tolerance * 0.5 * abs(m1 + m2))
    return d * batch, bool(close)


def block_means(series, n_blocks: int) -> np.ndarray:
    """Means of ``n_blocks`` contiguous blocks along the first axis (samples, or samples x components).

    The samples that do not fill the last block are dropped from the front (the oldest ones).
    """
    x = np.asarray(series, dtype=float)
    if x.shape[0] < n_blocks:
        raise ValueError(f"block averages need at least n_blocks={n_blocks} samples, got {x.shape[0]}")
    size = x.shape[0] // n_blocks
    return x[x.shape[0] - size * n_blocks:].reshape(n_blocks, size, *x.shape[1:]).mean(axis=1)


def block_average(series, n_blocks: int = 10) -> tuple[float, float]:
    """Mean and its standard error from ``n_blocks`` contiguous block means (:func:`block_means`)."""
    blocks = block_means(np.ravel(series), n_blocks)
    return float(blocks.mean()), float(blocks.std(ddof=1) / np.sqrt(n_blocks))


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
        ``tau_int >= 1/2`` (1/2 for independent samples); ``inf`` if the window never closes within
        the series (the series is too short for its correlation time).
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
