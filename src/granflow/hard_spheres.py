"""Hard-sphere structure: the contact value chi(phi) of the pair correlation function.

(The contact *law* of the simulated soft spheres is :mod:`granflow.dem.contact`.)

Two closures:

* Carnahan-Starling, ``chi_CS = (1 - phi/2) / (1 - phi)**3`` (used by the paper's
  gas models);
* the Clisby-McCoy resummation of the virial series (docs/physics.md §4.8):
  a Pade approximant of ``chi = (Z - 1) / (4 phi)`` built from the virial
  coefficients B2..B10 (Clisby & McCoy, J. Stat. Phys. 122, 15 (2006)).
  The default is the [4/4] approximant; [3/5] and [5/3] are available.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

__all__ = ["PHI_RCP", "PHI_CLOSE_PACKED", "chi_cs", "chi_cm", "chi", "CLOSURES", "REDUCED_VIRIAL_COEFFICIENTS"]

#: random close packing of monodisperse (frictionless) hard spheres: the densest disordered state
#: (the limits of every model, docs/domain.md).
PHI_RCP = 0.64
#: pi / (3 sqrt 2): the densest packing of equal spheres (fcc/hcp).
PHI_CLOSE_PACKED = math.pi / (3.0 * math.sqrt(2.0))

#: Reduced virial coefficients B_k / B_2**(k-1) of hard spheres, k = 3..10
#: (B3, B4 exact; B5..B10 from Clisby & McCoy 2006), as quoted in docs/physics.md §4.8.
REDUCED_VIRIAL_COEFFICIENTS = (
    0.625,
    0.2869495,
    0.110252,
    0.03888198,
    0.01302354,
    0.0041832,
    0.0013094,
    0.0004035,
)

CLOSURES = ("carnahan_starling", "clisby_mccoy")


def chi_cs(phi):
    """Carnahan-Starling contact value ``(1 - phi/2)/(1 - phi)**3`` (dimensionless).

    Accepts complex ``phi`` (used to take virial coefficients by Cauchy's formula).
    """
    phi = np.asarray(phi)
    phi = phi.astype(np.result_type(phi, float))
    return (1.0 - 0.5 * phi) / (1.0 - phi) ** 3


def chi_series_coefficients() -> np.ndarray:
    """Taylor coefficients ``c_j`` of ``chi = sum_j c_j phi**j``, j = 0..8.

    With ``Z = 1 + sum_k b_k phi**k`` and ``b_k = 4**k B_{k+1} / B_2**k``
    (packing-fraction virial series, ``B_2 = 4 v`` per sphere volume ``v``),
    ``chi = (Z - 1)/(4 phi)`` gives ``c_j = b_{j+1} / 4``.
    """
    b = [4.0] + [4.0 ** (k + 2) * bk for k, bk in enumerate(REDUCED_VIRIAL_COEFFICIENTS)]
    return np.asarray(b) / 4.0


def pade_coefficients(c, m: int, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Ascending coefficients ``(p, q)`` of the Pade[m/n] approximant ``p/q`` of ``sum_j c_j x**j``, ``q_0 = 1``.

    The n conditions ``sum_{j=0}^{n} q_j c_{k-j} = 0`` for ``k = m+1..m+n`` (``c_j = 0`` for j < 0) fix q;
    then ``p_k = sum_{j=0}^{min(k, n)} q_j c_{k-j}``, k = 0..m, so that ``p - q c = O(x**(m+n+1))``
    (Baker & Graves-Morris, *Pade Approximants*, 2nd ed., eq. 1.1.5).  The same linear algebra as
    ``scipy.interpolate.pade`` (tested against it), kept here because importing ``scipy.interpolate`` costs
    about 0.5 s in every job that needs a contact value.
    """
    c = np.asarray(c, dtype=float)[: m + n + 1]
    coeff = lambda k: c[k] if k >= 0 else 0.0  # noqa: E731
    a = np.array([[coeff(k - j) for j in range(1, n + 1)] for k in range(m + 1, m + n + 1)])
    q = np.concatenate([[1.0], np.linalg.solve(a, -c[m + 1: m + n + 1])]) if n else np.ones(1)
    p = np.array([sum(q[j] * c[k - j] for j in range(min(k, n) + 1)) for k in range(m + 1)])
    return p, q


@lru_cache(maxsize=None)
def _pade(m: int, n: int):
    p, q = pade_coefficients(chi_series_coefficients(), m, n)
    return np.polynomial.Polynomial(p), np.polynomial.Polynomial(q)


def chi_cm(phi, order: tuple[int, int] = (4, 4)):
    """Clisby-McCoy contact value: Pade[m/n] resummation of the virial series.

    Parameters
    ----------
    phi : array_like
        Packing fraction.
    order : (int, int)
        Numerator and denominator degrees ``(m, n)``, ``m + n <= 8``.
        The default [4/4] has no real pole (docs/physics.md §4.8 table: 6.0060 at phi = 0.5).
    """
    m, n = order
    if m + n > 8:
        raise ValueError("Pade order m + n must not exceed 8 (nine virial terms known)")
    p, q = _pade(m, n)
    phi = np.asarray(phi)
    phi = phi.astype(np.result_type(phi, float))
    return p(phi) / q(phi)


def chi(phi, closure: str = "carnahan_starling"):
    """Contact value for the named ``closure`` (one of :data:`CLOSURES`)."""
    if closure == "carnahan_starling":
        return chi_cs(phi)
    if closure == "clisby_mccoy":
        return chi_cm(phi)
    raise ValueError(f"closure must be one of {CLOSURES}, got {closure!r}")
