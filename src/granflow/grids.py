"""Grids: the parameter grids of the config (phi, eps, Pe values) and the wavenumber grids of MCT/GITT.

A leaf module (numpy only), so that the presets, the workflow and the solvers share one definition:

* :func:`grid_values` -- a config grid specification (values, or ``{start, stop, num, spacing}``) as
  sorted unique values; :func:`scale_grid` -- its density scaled (a preset's grid densities);
* :class:`Grid` -- a midpoint wavenumber grid ``q_i = (i + 1/2) dq`` (docs/physics.md §4.2), by name
  (:func:`grid_from_name`: ``standard``, ``coarse``, ``fine``) or ``(M, dq)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

__all__ = ["DIGITS", "grid_values", "scale_grid", "midpoint_grid", "Grid", "STANDARD_GRID", "grid_from_name"]

#: significant digits of grid values (grids built from the same decimals compare equal)
DIGITS = 12


def grid_values(spec) -> np.ndarray:
    """Sorted unique grid values from a grid specification.

    Parameters
    ----------
    spec : list of float or mapping
        Either explicit values, ``{"values": [...]}``, or
        ``{"start", "stop", "num", "spacing"}`` with ``spacing`` ``linear``
        (default), ``log`` (geometric in the value) or ``log_d`` (geometric in
        ``1 - value``, dense towards 1: for ``eps`` grids reaching the elastic
        limit).

    Returns
    -------
    numpy.ndarray
        Values rounded to 12 significant digits so that grids built from the
        same decimals compare equal.
    """
    if isinstance(spec, Mapping) and "values" in spec:
        spec = spec["values"]
    if isinstance(spec, Mapping):
        start, stop, num = float(spec["start"]), float(spec["stop"]), int(spec["num"])
        spacing = spec.get("spacing", "linear")
        if spacing == "linear":
            values = np.linspace(start, stop, num)
        elif spacing == "log":
            values = np.geomspace(start, stop, num)
        elif spacing == "log_d":
            values = 1.0 - np.geomspace(1.0 - start, 1.0 - stop, num)
        else:
            raise ValueError(f"unknown grid spacing {spacing!r} (linear, log, log_d)")
    else:
        values = np.atleast_1d(np.asarray(spec, dtype=float))
    values = np.array([float(f"{v:.{DIGITS}g}") for v in values])
    return np.unique(values)


def scale_grid(spec, density: float):
    """A scene grid specification with its density scaled.

    ``{start, stop, num[, spacing]}`` gets ``num -> max(2, round(num * density))``; an explicit list
    (or ``{"values": [...]}``) is returned unchanged: its points were chosen by hand.
    """
    if not density > 0:
        raise ValueError("density must be positive")
    if density == 1.0:
        return spec
    if isinstance(spec, Mapping) and "num" in spec:
        return {**spec, "num": max(2, int(round(int(spec["num"]) * density)))}
    return spec


def midpoint_grid(m: int, dq: float) -> np.ndarray:
    """Midpoint wavenumber grid ``q_i = (i + 1/2) dq``, ``i = 0..m-1`` (docs/physics.md §4.2), units ``1/sigma``."""
    if m < 1 or not dq > 0:
        raise ValueError("need m >= 1 and dq > 0")
    return (np.arange(m) + 0.5) * dq


@dataclass(frozen=True)
class Grid:
    """A midpoint wavenumber grid: ``m`` points spaced ``dq`` (units ``1/sigma``)."""

    m: int
    dq: float

    @property
    def q(self) -> np.ndarray:
        return midpoint_grid(self.m, self.dq)


#: the standard grid of Franosch et al., PRE 55, 7153 (1997): q = 0.2 ... 39.8 (docs/physics.md §4.2).
STANDARD_GRID = Grid(100, 0.4)

_NAMED_GRIDS = {"standard": STANDARD_GRID, "coarse": Grid(50, 0.8), "fine": Grid(200, 0.2)}


def grid_from_name(grid) -> Grid:
    """Resolve ``"standard"`` / ``"coarse"`` / ``"fine"``, a :class:`Grid`, or ``(m, dq)``."""
    if isinstance(grid, Grid):
        return grid
    if isinstance(grid, str):
        try:
            return _NAMED_GRIDS[grid]
        except KeyError:
            raise ValueError(f"unknown grid {grid!r}; choose one of {sorted(_NAMED_GRIDS)} or (M, dq)") from None
    m, dq = grid
    return Grid(int(m), float(dq))
