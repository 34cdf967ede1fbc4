"""The simulated grains in the reproduction figures: DEM reference points with error bars.

Every figure that plots a Bagnold mu or Pe_max against phi draws the states of the versioned DEM
reference (:func:`granflow.dem.reference.load`) at its eps, with one standard error: filled markers for
the states the verdicts use (steady, homogeneous, size-converged), open markers for the flagged ones.
Reading the reference runs no simulation.
"""

from __future__ import annotations

import numpy as np

__all__ = ["GRAINS_LABEL", "draw_grains", "grain_extrema"]

GRAINS_LABEL = "simulated grains (DEM)"
_VARIABLES = {"mu": "mu", "mu_bagnold": "mu", "pe_max": "pe", "pe": "pe"}


def _reference():
    from ..dem.reference import load

    return load()


def _at_eps(eps: float):
    from ..dem.comparison import at_eps

    return at_eps(_reference(), eps)


def draw_grains(ax, eps: float, variable: str, color: str = "k", phi_range=None, label: str | None = GRAINS_LABEL) -> bool:
    """Draw the DEM reference states of one eps (``variable``: mu or pe_max); False if none at that eps.

    Parameters
    ----------
    ax : matplotlib Axes
    eps : float
        Restitution coefficient (matched to 1e-9, never the nearest other eps).
    variable : str
        ``mu`` or ``pe_max`` (``pe`` in the reference).
    color : str
        Marker colour.
    phi_range : (float, float), optional
        Only the states inside this closed range.
    label : str or None
        Legend entry of the valid states (flagged ones get "(flagged)").
    """
    ref = _at_eps(eps)
    if ref is None:
        return False
    name = _VARIABLES[variable]
    phi = ref["phi"].values
    inside = np.isfinite(ref[name].values)
    if phi_range is not None:
        inside &= (phi >= phi_range[0] - 1e-9) & (phi <= phi_range[1] + 1e-9)
    valid = ref["valid"].values.astype(bool)
    eps_label = "" if label is None else f"{label}"
    for mask, face, text in ((inside & valid, color, eps_label),
                             (inside & ~valid, "none", None if label is None else f"{label}, flagged")):
        if mask.any():
            ax.errorbar(phi[mask], ref[name].values[mask], yerr=ref[f"{name}_err"].values[mask], fmt="s", ms=5,
                        color=color, mfc=face, mec=color, capsize=2, lw=1.0, zorder=5, label=text)
    return True


def grain_extrema(eps: float) -> dict | None:
    """The interior maximum and minimum of the simulated mu(phi) at eps over the valid states
    (:func:`granflow.dem.comparison.extrema`), or None without states at that eps."""
    ref = _at_eps(eps)
    if ref is None:
        return None
    from ..dem.comparison import extrema

    return extrema(ref)


def draw_grain_transitions(ax, kinds=("maximum", "minimum")) -> None:
    """The extrema of the simulated mu(phi) against ``1 - eps``: the maximum (liquid-gas) as squares,
    the minimum (dilute/dense gas) as diamonds; filled when significant (more than two combined
    standard errors from the extreme points on either side), open when within errors, absent when
    the extremum is not interior."""
    ref = _reference()
    for kind, marker in (("maximum", "s"), ("minimum", "D")):
        if kind not in kinds:
            continue
        points = [(1.0 - float(eps), found[kind]) for eps in ref["eps"].values
                  if (found := grain_extrema(float(eps))) is not None and found[kind]["interior"]]
        what = "liquid-gas: max" if kind == "maximum" else "dilute/dense gas: min"
        for significant, face, text in ((True, "k", "significant"), (False, "none", "within errors")):
            sel = [(x, f["phi"]) for x, f in points if f["significant"] == significant]
            if sel:
                x, y = zip(*sel)
                ax.plot(x, y, marker, ls="none", ms=8, color="k", mfc=face, mew=1.4, zorder=6,
                        label=rf"{what} of simulated $\mu$ ({text})")
