"""Sheared Enskog expansion (Montanero, Garzo, Santos & Brey, J. Fluid Mech. 389, 391 (1999)).

Paper subsection "The Sheared Enskog Expansion" (figPS1, figPS2, figMuS1, figMuS2),
with the coefficients as printed, ``upsilon = n chi`` (``n = 6 phi/pi``,
Carnahan-Starling chi) and the fixes of docs/physics.md §0 items 1-4 and K5-K7:

* ``alpha2 = -(tau^{k,(1)} + tau^{c,(1)})/(2 omega0)`` (K5: the printed sign makes
  ``a1`` imaginary);
* ``a1 = 1/sqrt(-alpha2) = sqrt(2 omega0/tau1)`` (paper convention) or
  ``sqrt(omega0/tau1)`` (consistent convention, K6);
* ``a3 = a1^5/(2 omega0) [omega2/a1^2 - tau3]`` (paper eq. a3-bar);
* ``a* = a1 x^(1/2) + a3 x^(3/2)``, ``x = 1 - eps^2`` (eqastar);
* ``tau = a* tau1 + a* (a1 sqrt(x))^2 tau3`` (paper eq. tau_xy);
* ``P^tot = P0 + (a*^2/3) sum_i (tau^{k,(2)}_ii + tau^{c,(2)}_ii)`` (eqPtot with K7),
  ``P0 = 1 + (2 pi/3) upsilon = 1 + 4 phi chi`` (eqP0).

Here ``tau1 = tau^{k,(1)}_xy + tau^{c,(1)}_xy`` (the Enskog shear viscosity in
units of its dilute value) and ``tau3 = tau^{k,(3)}_xy + tau^{c,(3)}_xy``.  Stresses
and pressures are reduced by ``nT``.  The kinetic trace ``sum_i tau^{k,(2)}_ii``
vanishes identically, so ``P^k = P0``; the excess ``Delta P = (a*^2/3) sum`` is
carried separately (docs/physics.md §K hard spot 3).  ``a* = (5/4) Pe``, so the Bagnold
Peclet number is ``Pe(1) = (4/5) a*``; the power balance gives ``Pe(2) = Gamma_d/tau``
with ``Gamma_d = (1 - eps^2)/3``.

Every coefficient function accepts complex ``phi`` so that virial coefficients can
be taken by Cauchy's integral formula (:func:`pressure_virial`).

Domain (:mod:`granflow.domain`, docs/domain.md): 0 < phi < 0.64 (random close packing), 0 <= eps < 1.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..hard_spheres import chi_cs
from ..inelasticity import check_convention, one_minus_eps2
from ..variables import Variable, grid_dataset

__all__ = ["VARIANTS", "OMEGA0", "Coefficients", "coefficients", "a1_squared", "state", "stress_at",
           "pressure_total", "pressure_eps_expanded", "pressure_virial", "taylor_coefficients", "values", "evaluate"]

VARIANTS = ("total", "kinetic", "collisional")

#: omega_0 = 5/8: dilute cooling coefficient, zeta* = (5/12)(1 - eps^2) nu_0 (paper eq. omega_0).
OMEGA0 = 5.0 / 8.0
PI = np.pi


@dataclass(frozen=True)
class Coefficients:
    """Montanero's phi-dependent coefficients (paper eqs. A_xy^(1) ... omega_2), all dimensionless."""

    upsilon: np.ndarray
    tau_k1: np.ndarray
    tau_c1: np.ndarray
    alpha2: np.ndarray
    tau_k3: np.ndarray
    tau_c3: np.ndarray
    omega2: np.ndarray
    trace_k2: np.ndarray
    trace_c2: np.ndarray
    tau_k2: tuple
    tau_c2: tuple
    alpha4: np.ndarray
    pressure_0: np.ndarray

    @property
    def tau1(self):
        """Enskog viscosity ``tau^{k,(1)} + tau^{c,(1)}`` (docs/physics.md §4.4: 1 + 16/5 phi chi + 64/25 (1+12/pi) (phi chi)^2)."""
        return self.tau_k1 + self.tau_c1

    @property
    def tau3(self):
        """Third-order shear coefficient ``tau^{k,(3)} + tau^{c,(3)}`` (dilute value -2/3)."""
        return self.tau_k3 + self.tau_c3


def coefficients(phi) -> Coefficients:
    """All of Montanero's coefficients at packing fraction ``phi`` (paper subsection sEe, as printed, K5)."""
    phi = np.asarray(phi)
    u = 6.0 * phi * chi_cs(phi) / PI  # upsilon = n chi
    a1xy = -2.0 * PI / 15.0 * u
    a2xx = 128.0 * PI / 1575.0 * u**2
    tau_k1 = 1.0 + 4.0 * PI / 15.0 * u
    one_m_2a1 = 1.0 - 2.0 * a1xy
    tau_c1 = 4.0 * PI / 15.0 * u * (one_m_2a1 + 16.0 / 5.0 * u)
    alpha2 = -(tau_k1 + tau_c1) / (2.0 * OMEGA0)
    a3xy = -2.0 * PI / 105.0 * u * (14.0 * alpha2 + 128.0 * PI / 25.0 * u**2)
    tk2 = (
        4.0 / 3.0 * (1.0 + 4.0 * PI / 15.0 * u + 64.0 * PI / 525.0 * u**2),
        -2.0 / 3.0 * (1.0 + 4.0 * PI / 15.0 * u - 128.0 * PI / 525.0 * u**2),
        -2.0 / 3.0 * (1.0 + 4.0 * PI / 15.0 * u + 256.0 * PI / 525.0 * u**2),
    )
    pre = 16.0 * PI / 45.0 * u
    shift = PI / 3.0 * alpha2 * u
    tc2 = (
        pre * ((1.0 + 36.0 / 35.0 * u) * one_m_2a1 + 144.0 * PI / 175.0 * u**2 + 1.5 * a2xx) + shift,
        pre * (-(0.5 - 36.0 / 35.0 * u) * one_m_2a1 + 144.0 * PI / 175.0 * u**2 + 1.5 * a2xx) + shift,
        pre * (-(0.5 - 12.0 / 35.0 * u) * one_m_2a1 + 48.0 * PI / 175.0 * u**2 - 3.0 * a2xx) + shift,
    )
    tau_k3 = -2.0 / 3.0 * (1.0 + 68.0 * PI / 75.0 * u + 128.0 * PI / 75.0 * (PI / 5.0 - 1.0 / 7.0) * u**2
                           + 256.0 * PI**2 / 1875.0 * (PI / 3.0 + 13.0 / 7.0) * u**3)
    tau_c3 = -pre * ((0.5 - 6.0 / 35.0 * u * a1xy + u / 35.0) * one_m_2a1 - 256.0 * PI / 875.0 * u**3
                     - 1.5 * (1.0 + 32.0 / 35.0 * u) * a2xx + 1.5 * a3xy) + 0.5 * alpha2 * tau_c1
    omega2 = 3.0 / 32.0 + 7.0 * PI / 30.0 * u + PI * (8.0 / 25.0 + PI / 18.0) * u**2
    alpha4 = -(tau_k3 + tau_c3 + alpha2 * (alpha2 * OMEGA0 + 2.0 * omega2)) / (2.0 * OMEGA0)
    return Coefficients(
        upsilon=u, tau_k1=tau_k1, tau_c1=tau_c1, alpha2=alpha2, tau_k3=tau_k3, tau_c3=tau_c3,
        omega2=omega2, trace_k2=tk2[0] + tk2[1] + tk2[2], trace_c2=tc2[0] + tc2[1] + tc2[2],
        tau_k2=tk2, tau_c2=tc2, alpha4=alpha4, pressure_0=1.0 + 2.0 * PI / 3.0 * u,
    )


def a1_squared(c: Coefficients, convention: str):
    """``a1^2``: ``-1/alpha2 = 2 omega0/tau1`` (paper, as printed) or ``omega0/tau1`` (consistent, K6)."""
    if check_convention(convention) == "paper":
        return -1.0 / c.alpha2
    return OMEGA0 / c.tau1


def _a1a3(c: Coefficients, a1sq):
    """``a1 a3 = a1^6/(2 omega0) [omega2/a1^2 - tau3]`` (paper eq. a3-bar), rational in upsilon."""
    return a1sq**3 / (2.0 * OMEGA0) * (c.omega2 / a1sq - c.tau3)


def a_star_squared(c: Coefficients, x, convention: str):
    """``a*^2 = a1^2 x + 2 a1 a3 x^2 + a3^2 x^3`` (square of eqastar), rational in upsilon (complex-safe)."""
    a1sq = a1_squared(c, convention)
    a1a3 = _a1a3(c, a1sq)
    return x * (a1sq + x * (2.0 * a1a3 + x * a1a3**2 / a1sq))


def pressure_total(phi, x, convention="paper"):
    """``P^tot/(nT) = P0 + (a*^2/3)(sum_k + sum_c)`` (eqPtot, K7); complex ``phi`` allowed."""
    c = coefficients(phi)
    return c.pressure_0 + a_star_squared(c, x, convention) / 3.0 * (c.trace_k2 + c.trace_c2)


def pressure_eps_expanded(phi, d, convention="paper"):
    """Pressure truncated at ``O((eps-1)^2)``, non-perturbative in phi (docs/physics.md §K).

    ``P0 + (sum/3) [2 a1^2 d + (8 a1 a3 - a1^2) d^2]`` with ``d = 1 - eps``: the
    expansion of ``a*^2`` in ``d`` using ``x = 2d - d^2``.
    """
    c = coefficients(phi)
    a1sq = a1_squared(c, convention)
    d = np.asarray(d, dtype=float)
    a_sq = 2.0 * a1sq * d + (8.0 * _a1a3(c, a1sq) - a1sq) * d * d
    return c.pressure_0 + a_sq / 3.0 * (c.trace_k2 + c.trace_c2)


def taylor_coefficients(f, order: int, radius: float = 0.05, n: int = 64) -> np.ndarray:
    """Taylor coefficients ``f_k``, ``k = 0..order``, of an analytic ``f(z)`` at ``z = 0``.

    Cauchy's integral formula on the circle ``|z| = radius`` with the trapezoidal
    rule (``n`` nodes, exponentially accurate: the error is
    ``O((radius/R)^n)`` for a radius of convergence ``R``).  ``f`` may return an
    array; the coefficient index is prepended as axis 0.
    """
    z = radius * np.exp(2j * PI * np.arange(n) / n)
    values = np.stack([np.asarray(f(zk)) for zk in z])  # (n, ...)
    fft = np.fft.fft(values, axis=0) / n
    k = np.arange(order + 1).reshape((-1,) + (1,) * (values.ndim - 1))
    return np.real(fft[: order + 1]) / radius**k


@lru_cache(maxsize=None)
def virial_pressure_coefficients(convention: str = "paper", order: int = 4) -> np.ndarray:
    """Matrix ``p[k, j]`` with ``P^tot = sum_k sum_j p[k, j] x^j phi^k + O(phi^(order+1))``.

    ``P^tot`` is ``P0`` plus ``a*^2/3`` times a function of phi, and ``a*^2`` is a
    cubic in ``x`` (:func:`a_star_squared`), so every Taylor coefficient in phi is a
    cubic polynomial in x (docs/physics.md §K).  The phi-coefficients come from Cauchy's
    formula (radius of convergence in phi about 0.2, the nearest complex zero of
    tau1; contour radius 0.05); the x-polynomials are interpolated exactly from
    four values of x.
    """
    check_convention(convention)
    nodes = np.array([0.25, 0.5, 0.75, 1.0])
    coeffs = taylor_coefficients(lambda z: pressure_total(z, nodes, convention), order)  # (order+1, 4)
    vandermonde = np.vander(nodes, 4, increasing=True)
    return np.linalg.solve(vandermonde, coeffs.T).T


def pressure_virial(phi, x, convention="paper", order: int = 4):
    """Virial expansion of ``P^tot`` through ``phi^order`` at fixed ``x = 1 - eps^2`` (docs/physics.md §K).

    Non-perturbative in eps: the coefficients are the exact cubic polynomials in x of
    :func:`virial_pressure_coefficients`.
    """
    p = virial_pressure_coefficients(convention, order)
    x = np.asarray(x, dtype=float)
    phi = np.asarray(phi, dtype=float)
    coeff_k = [p[k, 0] + x * (p[k, 1] + x * (p[k, 2] + x * p[k, 3])) for k in range(order + 1)]
    total = coeff_k[order]
    for k in range(order - 1, -1, -1):
        total = coeff_k[k] + phi * total
    return total


def state(phi, d, convention="paper") -> dict[str, np.ndarray]:
    """The sEe Bagnold state: a*, the stress and pressure splits, mu splits, Pe(1), Pe(2).

    Returns a dict of broadcast arrays: ``a_star``, ``tau_kinetic``, ``tau_collisional``,
    ``tau_total``, ``delta_p_kinetic`` (identically 0), ``delta_p_collisional``,
    ``pressure_0``, ``viscosity`` (tau1), ``pe_max_1``, ``pe_max_2``.
    """
    phi = np.asarray(phi, dtype=float)
    d = np.asarray(d, dtype=float)
    x = one_minus_eps2(d)
    c = coefficients(phi)
    a1sq = a1_squared(c, convention)
    a1 = np.sqrt(a1sq)
    a3 = _a1a3(c, a1sq) / a1
    sx = np.sqrt(x)
    a_star = a1 * sx + a3 * x * sx
    tau_k = a_star * (c.tau_k1 + a1sq * x * c.tau_k3)
    tau_c = a_star * (c.tau_c1 + a1sq * x * c.tau_c3)
    tau = tau_k + tau_c
    dp_c = a_star**2 / 3.0 * c.trace_c2
    return {
        "a_star": a_star, "tau_kinetic": tau_k, "tau_collisional": tau_c, "tau_total": tau,
        "delta_p_kinetic": np.zeros_like(dp_c), "delta_p_collisional": dp_c,
        "pressure_0": c.pressure_0 + 0.0 * x, "viscosity": c.tau1 + 0.0 * x,
        "pe_max_1": 0.8 * a_star, "pe_max_2": (x / 3.0) / tau,
    }



def stress_at(phi, a_star) -> dict[str, np.ndarray]:
    """The sEe stress and pressure at a given reduced shear rate ``a*`` (not the Bagnold one): the shear-rate
    expansion the Bagnold state truncates (Montanero et al. 1999; paper eqs. tau_xy and eqPtot with K7),

        tau^k = a* tau^{k,(1)} + a*^3 tau^{k,(3)},   tau^c = a* tau^{c,(1)} + a*^3 tau^{c,(3)},
        P^k = 1,   P^c = 4 phi chi_CS + (a*^2/3) sum_i tau^{c,(2)}_ii,

    reduced by nT (``P^k + P^c = P0 + Delta P``; the kinetic trace vanishes). At the Bagnold ``a*`` of
    :func:`state` the shear stress differs from ``state``'s only by ``a*^2`` against ``a1^2 (1 - eps^2)`` in the
    cubic term (relative order ``1 - eps^2``). ``a* = (5/4) Pe`` with ``Pe = gammadot/omega_c`` (module docstring).
    """
    c = coefficients(np.asarray(phi, dtype=float))
    a = np.asarray(a_star, dtype=float)
    tau_k = a * (c.tau_k1 + a**2 * c.tau_k3)
    tau_c = a * (c.tau_c1 + a**2 * c.tau_c3)
    p_c = (c.pressure_0 - 1.0) + a**2 / 3.0 * c.trace_c2
    return {"tau_kinetic": tau_k, "tau_collisional": tau_c, "tau_total": tau_k + tau_c,
            "pressure_kinetic": np.ones_like(p_c), "pressure_collisional": p_c, "pressure_total": 1.0 + p_c}

_META = {
    "mu": Variable("effective friction tau/P^tot", "1",
                   "mu = tau_xy/P^tot (paper sEe mu eq.); variant kinetic: tau^k/P^tot, collisional: tau^c/P^tot, total: tau/P^tot"),
    "tau": Variable("shear stress tau_xy/(nT)", "1",
                    "tau_xy = a* (tau^(1) + a1^2 x tau^(3)) (paper sEe tau_xy eq.); variant selects the kinetic (k) or collisional (c) coefficients, or both"),
    "pressure": Variable("pressure P/(nT)", "1",
                         "P = P0 + (a*^2/3) sum_i tau^(2)_ii (eqPtot with docs/physics.md K7); kinetic: P^k = P0 (kinetic trace is 0), collisional: P^c"),
    "a_star": Variable("reduced shear rate a*", "1", "a* = a1 (1-eps^2)^(1/2) + a3 (1-eps^2)^(3/2) (eqastar; a1 per convention, docs/physics.md K6)"),
    "pressure_0": Variable("bare pressure P0/(nT)", "1", "P0 = 1 + (2 pi/3) n chi = 1 + 4 phi chi (eqP0)"),
    "viscosity": Variable("Enskog shear viscosity tau^{k,(1)} + tau^{c,(1)}", "1",
                          "eta*_E = 1 + (16/5) phi chi + (64/25)(1 + 12/pi)(phi chi)^2 in units of the dilute viscosity (docs/physics.md §4.4, item 15)"),
    "pe_max_1": Variable("Bagnold Peclet number Pe(1) = (4/5) a*", "1", "Pe(1) = (4/5) a*, from a* = (5/4) Pe (paper, 'GITT in the dilute limit')"),
    "pe_max_2": Variable("Bagnold Peclet number Pe(2) = Gamma_d/tau", "1",
                         "Pe(2) = Gamma_d / tau-bar with Gamma_d = (1-eps^2)/3 (power balance eqPow with P_D = 0)"),
}


def values(phi, d, convention="paper", variant="total") -> dict[str, np.ndarray]:
    """The model's variables on the broadcast grid of ``phi`` and ``d = 1 - eps`` (see :func:`evaluate`)."""
    if variant not in VARIANTS:
        raise ValueError(f"sheared_enskog variant must be one of {VARIANTS}, got {variant!r}")
    s = state(phi, d, convention)
    p_tot = s["pressure_0"] + s["delta_p_kinetic"] + s["delta_p_collisional"]
    if variant == "total":
        tau, pressure = s["tau_total"], p_tot
    else:
        tau = s[f"tau_{variant}"]
        pressure = s["pressure_0"] + s[f"delta_p_{variant}"]
    out = {"mu": tau / p_tot, "tau": tau, "pressure": pressure}
    out.update({k: s[k] for k in ("a_star", "pressure_0", "viscosity", "pe_max_1", "pe_max_2")})
    return out


def evaluate(phi, d, *, convention="paper", variant="total"):
    """Dataset of the sheared Enskog expansion on the grid ``(eps, phi)``.

    Parameters
    ----------
    phi, d : 1-d arrays
        Packing fractions and ``d = 1 - eps``.
    convention : {"paper", "consistent"}
    variant : {"total", "kinetic", "collisional"}
        Which contributions enter ``tau``, ``pressure`` and the numerator of ``mu``
        (the denominator of ``mu`` is always ``P^tot``, as in the paper's figMuS2).
    """
    return grid_dataset(values, _META, phi, d, convention, variant, {"model": "sheared_enskog", "chi": "carnahan_starling"})
