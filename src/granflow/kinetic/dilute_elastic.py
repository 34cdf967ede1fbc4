"""Dilute elastic model of Lun, Savage, Jeffrey & Chepurniy (J. Fluid Mech. 140, 223 (1984)).

Paper section "The Dilute Elastic Model" (figLun1, figLun2), with the fixes of
docs/physics.md §7.1 and K1-K3.  In units ``m = sigma = 1``:

* ``r = (1 + eps)/2``; ``F1 = phi + 4 r phi^2 chi``;
* ``F2 = (5 sqrt(pi)/96) [1/(r(2-r)chi) + (8/5)(3r-1)/(2-r) phi
  + (64/25) r chi ((3r-2)/(2-r) + 12/pi) phi^2]`` (sign of ``12/pi`` fixed, K1:
  the printed minus makes F2 < 0 near phi = 0.3 and mu NaN);
* ``F5 = c5 chi phi^2`` with ``c5 = 96/sqrt(pi)`` (paper) or ``12/sqrt(pi)``
  (consistent, Lun's dissipation, K2);
* ``T = F2 / (x F5)``, ``P = F1 F2 / (phi x F5)``,
  ``tau = F2^(3/2) / (c phi sqrt(x F5))`` with ``c = 2`` (paper) or ``1``
  (consistent, K3), ``x = 1 - eps^2``;
* ``mu = tau / P = sqrt(x F2 (F5/phi^2)) / (c F1/phi)``, the regular form used
  here at every phi (docs/physics.md §K, hard spot 2).

In the ``consistent`` convention ``mu/sqrt(1-eps^2) -> sqrt(5/8)`` as
``phi -> 0, eps -> 1`` (kinetic theory); in ``paper`` it tends to ``sqrt(5/4)``.

Domain (:mod:`granflow.domain`, docs/domain.md): 1e-100 <= phi < 0.64, 0 <= eps < 1; T, P and tau
(reduced by the shear rate) grow as phi^-2, so below 1e-100 they leave float64.
"""

from __future__ import annotations

import numpy as np

from ..hard_spheres import chi_cs
from ..inelasticity import check_convention, one_minus_eps2
from ..variables import Variable, grid_dataset

__all__ = ["VARIANTS", "evaluate", "values", "lun_functions", "mu", "mu_virial2_coefficients", "minimum_u"]

VARIANTS = ("full", "boltzmann", "virial2")

SQRT_PI = np.sqrt(np.pi)


def _convention_constants(convention: str) -> tuple[float, float]:
    """``(c5, c)``: F5 = c5 chi phi^2 and the prefactor c of tau-bar (docs/physics.md K2, K3)."""
    if check_convention(convention) == "paper":
        return 96.0 / SQRT_PI, 2.0
    return 12.0 / SQRT_PI, 1.0


def _f2_bracket(r):
    """``chi F2 / (5 sqrt(pi)/96) = A + B u + C u^2`` with ``u = phi chi`` (Lun F2, K1 fixed).

    Returns the three coefficients ``(A, B, C)``, functions of ``r = (1+eps)/2`` only.
    """
    a = 1.0 / (r * (2.0 - r))
    b = 1.6 * (3.0 * r - 1.0) / (2.0 - r)
    c = 2.56 * r * ((3.0 * r - 2.0) / (2.0 - r) + 12.0 / np.pi)
    return a, b, c


def lun_functions(phi, d, chi):
    """Lun's ``F1, F2`` (dimensionless) and ``r`` for packing fraction ``phi``, ``d = 1 - eps``.

    ``F1 = phi + 4 r phi^2 chi``; ``F2`` as in the module docstring (paper eq. F2 with K1).
    """
    r = 1.0 - 0.5 * np.asarray(d, dtype=float)
    a, b, c = _f2_bracket(r)
    u = phi * chi
    f1 = phi + 4.0 * r * phi * u
    f2 = (5.0 * SQRT_PI / 96.0) * (a / chi + b * phi + c * phi * u)
    return f1, f2, r


def mu(phi, d, convention="paper", chi=None):
    """Effective friction ``mu = tau/P`` of the dilute elastic model (dimensionless).

    Regular form ``sqrt(x c5 chi F2) / (c F1/phi)`` (docs/physics.md §K hard spot 2), finite as phi -> 0.
    ``chi`` defaults to Carnahan-Starling; pass ``chi=1`` for the Boltzmann limit.
    """
    c5, c = _convention_constants(convention)
    phi = np.asarray(phi, dtype=float)
    chi = chi_cs(phi) if chi is None else np.asarray(chi, dtype=float)
    r = 1.0 - 0.5 * np.asarray(d, dtype=float)
    a, b, cc = _f2_bracket(r)
    u = phi * chi
    chi_f2 = (5.0 * SQRT_PI / 96.0) * (a + b * u + cc * u * u)
    return np.sqrt(one_minus_eps2(d) * c5 * chi_f2) / (c * (1.0 + 4.0 * r * u))


def minimum_u(d):
    """Location ``u* = (phi chi)*`` of the minimum of mu, in closed form (docs/physics.md §K hard spot 2).

    With ``chi F2 ∝ A + B u + C u^2`` and ``F1/phi = 1 + 4 r u``, ``mu^2 ∝ (A + B u + C u^2)/(1 + 4 r u)^2``
    depends on phi only through ``u = phi chi``; ``d mu/du = 0`` is linear:
    ``u* = (8 r A - B) / (2 C - 4 r B)``.  The same holds in both conventions and for any chi.
    """
    r = 1.0 - 0.5 * np.asarray(d, dtype=float)
    a, b, c = _f2_bracket(r)
    return (8.0 * r * a - b) / (2.0 * c - 4.0 * r * b)


def mu_virial2_coefficients(d, convention="paper"):
    """Coefficients ``(m0, m1, m2)`` of ``mu = m0 + m1 phi + m2 phi^2 + O(phi^3)`` (CS chi).

    Derivation (reproduced symbolically by :mod:`granflow.kinetic.derivations`):
    ``mu = K sqrt(A + B u + C u^2) / (1 + 4 r u)`` with ``K = sqrt(x c5 5 sqrt(pi)/96)/c``,
    ``u = phi chi_CS = phi + (5/2) phi^2 + O(phi^3)``.  Expanding in u,
    ``mu/(K sqrt(A)) = 1 + f1 u + f2 u^2`` with ``f1 = B/(2A) - 4r`` and
    ``f2 = C/(2A) - B^2/(8A^2) - 2 r B/A + 16 r^2``; then
    ``mu/(K sqrt(A)) = 1 + f1 phi + (f2 + (5/2) f1) phi^2``.
    """
    c5, c = _convention_constants(convention)
    r = 1.0 - 0.5 * np.asarray(d, dtype=float)
    a, b, cc = _f2_bracket(r)
    m0 = np.sqrt(one_minus_eps2(d) * c5 * (5.0 * SQRT_PI / 96.0) * a) / c
    f1 = b / (2.0 * a) - 4.0 * r
    f2 = cc / (2.0 * a) - b * b / (8.0 * a * a) - 2.0 * r * b / a + 16.0 * r * r
    return m0, m0 * f1, m0 * (f2 + 2.5 * f1)


_META = {
    "mu": Variable("effective friction tau/P", "1",
                   "mu = tau-bar/P-bar of Lun et al. (paper subsection 'The Dilute Elastic Model', mu eq.); "
                   "variant full: chi = Carnahan-Starling; boltzmann: chi = 1; virial2: mu expanded to O(phi^2)"),
    "temperature": Variable("granular temperature T/(sigma^2 gammadot^2)", "1",
                            "T-bar = F2/((1-eps^2) F5) (paper eq. T-bar); undefined (NaN) for variant virial2", may_be_nan=True),
    "pressure": Variable("pressure P/(rho sigma^2 gammadot^2)", "1",
                         "P-bar = F1 F2/(phi (1-eps^2) F5) (paper eq. P-bar), rho = rho_p phi the bulk mass density (Lun: P = rho_p F1 T); undefined (NaN) for variant virial2", may_be_nan=True),
    "tau": Variable("shear stress tau/(rho sigma^2 gammadot^2)", "1",
                    "tau-bar = F2^(3/2)/(c phi sqrt((1-eps^2) F5)), c = 2 (paper) or 1 (consistent), rho = rho_p phi "
                    "(paper eq. tau-bar, docs/physics.md K3); undefined (NaN) for variant virial2", may_be_nan=True),
}


def values(phi, d, convention="paper", variant="full") -> dict[str, np.ndarray]:
    """The model's variables on the broadcast grid of ``phi`` and ``d = 1 - eps`` (see :func:`evaluate`)."""
    if variant not in VARIANTS:
        raise ValueError(f"dilute_elastic variant must be one of {VARIANTS}, got {variant!r}")
    phi = np.asarray(phi, dtype=float)
    d = np.asarray(d, dtype=float)
    if variant == "virial2":
        m0, m1, m2 = mu_virial2_coefficients(d, convention)
        nan = np.full(np.broadcast_shapes(phi.shape, d.shape), np.nan)
        return {"mu": m0 + phi * (m1 + phi * m2), "temperature": nan, "pressure": nan, "tau": nan}
    chi = chi_cs(phi) if variant == "full" else np.ones_like(phi)
    c5, c = _convention_constants(convention)
    x = one_minus_eps2(d)
    f1, f2, _ = lun_functions(phi, d, chi)
    f5 = c5 * chi * phi * phi
    return {
        "mu": mu(phi, d, convention, chi=chi),
        "temperature": f2 / (x * f5),
        "pressure": f1 * f2 / (phi * x * f5),
        "tau": f2 ** 1.5 / (c * phi * np.sqrt(x * f5)),
    }


def evaluate(phi, d, *, convention="paper", variant="full"):
    """Dataset of the dilute elastic model on the grid ``(eps, phi)``.

    Parameters
    ----------
    phi, d : 1-d arrays
        Packing fractions and ``d = 1 - eps``.
    convention : {"paper", "consistent"}
    variant : {"full", "boltzmann", "virial2"}
    """
    return grid_dataset(values, _META, phi, d, convention, variant,
                        {"model": "dilute_elastic", "chi": "1" if variant == "boltzmann" else "carnahan_starling"})
