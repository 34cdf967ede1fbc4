"""What a time-doubling solve returns: the stored points, the report of how it went, and the shared time grid
of several solves (:func:`shared_times`)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["STATUSES", "SolveReport", "Solution", "shared_times"]

#: possible values of :attr:`SolveReport.status`; the first two count as converged.
STATUSES = ("converged", "decayed", "max_iterations", "non_finite")


@dataclass
class SolveReport:
    """How a solve went: iterations per point, last fixed-point change per point, status."""

    status: str
    iterations: np.ndarray
    residual: np.ndarray
    blocks: int
    elapsed: float
    message: str = ""

    @property
    def converged(self) -> bool:
        return self.status in ("converged", "decayed")

    @property
    def max_iterations(self) -> int:
        return int(self.iterations.max()) if self.iterations.size else 0

    @property
    def max_residual(self) -> float:
        return float(self.residual.max()) if self.residual.size else 0.0

    @property
    def mean_iterations(self) -> float:
        return float(self.iterations.mean()) if self.iterations.size else 0.0


@dataclass
class Solution:
    """Stored points of a solve: the whole first block, then the upper half of every later block.

    Attributes
    ----------
    t : ndarray (T,)
    phi, m : ndarray (T, M)
        Correlator and memory kernel.
    index : ndarray (T,)
        Index i of each point inside its block (its parity matters for the memory split).
    report : SolveReport
    """

    t: np.ndarray
    phi: np.ndarray
    m: np.ndarray
    index: np.ndarray
    report: SolveReport
    settings: SolverSettings = field(repr=False, default=None)


def shared_times(time_grids) -> np.ndarray:
    """The longest of several stored time grids, checking that every other one is a prefix of it.

    Solves with the same ``h0`` and ``points_per_block`` store the same times and differ only in where
    they stop (early decay, failure); results from several solves are stacked on this grid with NaN
    after each one's last time.

    Raises
    ------
    ValueError
        If a grid is not a prefix of the longest (different settings).
    """
    grids = [np.asarray(t, dtype=float) for t in time_grids]
    longest = max(grids, key=len)
    for t in grids:
        if not np.allclose(t, longest[: t.size], rtol=1e-12, atol=0):
            raise ValueError("time grids differ: the solves must share h0 and points_per_block")
    return longest
