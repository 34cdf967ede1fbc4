"""The maximum of a sampled curve, refined by a parabola: the liquid-gas transition of a Bagnold mu(phi).

A leaf module (numpy only): the liquid-gas analysis (:mod:`granflow.analysis.liquid_gas`), the
reconstruction study and the DEM comparison all locate the maximum of mu(phi) the same way:

* only finite (and ``valid``, e.g. converged) points are used;
* every interior discrete local maximum (a point larger than its left neighbour and at least its right
  one) is refined by the parabola through it and its two neighbours (vertex clipped to that interval);
  the result is the highest refined maximum;
* without an interior local maximum the curve is monotonic on the computed range: the largest value
  sits at an end of the grid (``status`` :data:`RISING` or :data:`FALLING`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["locate_maximum", "NO_DATA", "INTERIOR", "RISING", "FALLING"]

#: ``status`` flag values: an interior maximum, largest mu at the largest / smallest phi, no valid point.
NO_DATA, INTERIOR, RISING, FALLING = 0, 1, 2, 3


def _refine(phi: np.ndarray, values: np.ndarray, i: int) -> tuple[float, float]:
    """Vertex of the parabola through points i-1, i, i+1 (clipped to their interval); the point if not concave."""
    a, b, c = np.polyfit(phi[i - 1:i + 2], values[i - 1:i + 2], 2)
    if a >= 0:
        return float(phi[i]), float(values[i])
    x = float(np.clip(-b / (2 * a), phi[i - 1], phi[i + 1]))
    return x, float(np.polyval([a, b, c], x))


def locate_maximum(phi, values, valid=None) -> dict:
    """The liquid-gas maximum of ``values(phi)`` over the ``valid`` finite points.

    Parameters
    ----------
    phi, values : 1-d array_like
        Grid (any order) and the Bagnold friction on it.
    valid : 1-d array_like of bool, optional
        Points to use (e.g. ``converged``); default all.

    Returns
    -------
    dict
        ``phi_max``, ``mu_max`` (refined), ``phi_max_grid``, ``status`` (:data:`INTERIOR`,
        :data:`RISING`, :data:`FALLING`, :data:`NO_DATA`), ``interior`` (bool), ``global_maximum`` (bool: no
        converged point is higher), ``n_local_maxima``,
        ``n_points``, ``phi_lo``, ``phi_hi``.
    """
    phi, values = np.asarray(phi, dtype=float), np.asarray(values, dtype=float)
    ok = np.isfinite(values) & np.isfinite(phi)
    if valid is not None:
        ok &= np.asarray(valid, bool)
    order = np.argsort(phi[ok])
    phi, values = phi[ok][order], values[ok][order]
    nan = float("nan")
    out = {"phi_max": nan, "mu_max": nan, "phi_max_grid": nan, "status": NO_DATA, "interior": False,
           "global_maximum": False, "n_local_maxima": 0, "n_points": int(phi.size), "phi_lo": nan, "phi_hi": nan}
    if phi.size == 0:
        return out
    out.update(phi_lo=float(phi[0]), phi_hi=float(phi[-1]))
    inner = [i for i in range(1, phi.size - 1) if values[i] > values[i - 1] and values[i] >= values[i + 1]]
    out["n_local_maxima"] = len(inner)
    if inner:
        refined = [(_refine(phi, values, i), i) for i in inner]
        (x, m), i = max(refined, key=lambda r: r[0][1])
        out.update(phi_max=x, mu_max=m, phi_max_grid=float(phi[i]), status=INTERIOR, interior=True,
                   global_maximum=bool(values[i] >= values.max()))
        return out
    i = int(np.argmax(values))
    out.update(phi_max=float(phi[i]), mu_max=float(values[i]), phi_max_grid=float(phi[i]), global_maximum=True,
               status=RISING if i == phi.size - 1 else FALLING)
    return out
