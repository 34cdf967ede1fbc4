"""Steady-state detection of a sheared run, used while it runs: the MSER-5 truncation and block averages.

A LAMMPS run is extended until its granular temperature passes this test
(:func:`~granflow.dem.shear.run_shear`), so this module is part of the simulation and of its rerun hash
(workflow/rules/dem.smk); the error analysis of the steady part is :mod:`granflow.dem.sampling`, which the
runs do not hash. Pure numpy, independent of the engine, so that it is tested on synthetic series with
known answers.

* Steady state: the MSER-5 rule (White, Simulation 69, 323 (1997); Hoad, Robinson & Davies,
  J. Oper. Res. Soc. 61, 1389 (2010)) applied to the granular temperature T(t): the truncation point
  ``d`` minimises the squared standard error of the mean of what is left,
  ``MSER(d) = sum_{i >= d} (x_i - mean_d)^2 / (n - d)^2``, over batch means of 5 samples, searched
  over the first half of the series. The retained part counts as steady when the means of its two
  halves agree within three combined block errors or within 2 % (a stationarity test).
* Block averages: the means of ``n_blocks`` contiguous blocks, and the standard error of their mean
  (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)); it is right when a block is much longer than
  the correlation time of the series.
"""

from __future__ import annotations

import numpy as np

__all__ = ["mser_truncation", "block_means", "block_average"]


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
