"""Coefficients of the quiescent granular MCT correlator equation (docs/physics.md §4.1).

    Phi_q'' + nu_q Phi_q' + Omega_q^2 [Phi_q + int_0^t m_q(t - t') Phi_q'(t') dt'] = 0,

divided by ``Omega_q^2`` to the solver form ``A Phi'' + B Phi' + W Phi + int m Phi' = 0`` with
``A = 1/Omega_q^2``, ``B = nu_q/Omega_q^2``, ``W = 1`` (docs/physics.md §6).

Units: sigma = m = T = 1, so times are in ``sigma sqrt(m/T)`` and rates in its inverse.
"""

from __future__ import annotations

import numpy as np
from scipy.special import spherical_jn

from ..hard_spheres import chi as contact_value

__all__ = ["collision_frequency", "enskog_damping", "sound_frequency_squared", "solver_coefficients"]


def collision_frequency(phi, closure: str = "carnahan_starling"):
    """Enskog collision frequency ``omega_c = 24 phi chi / sqrt(pi)`` (docs/physics.md §2 and item 18, T = m = sigma = 1).

    Units ``sqrt(T/m)/sigma``; a float for scalar ``phi``, an array otherwise.
    """
    value = 24.0 * np.asarray(phi, dtype=float) * contact_value(phi, closure) / np.sqrt(np.pi)
    return float(value) if value.ndim == 0 else value


def enskog_damping(q: np.ndarray, phi: float, eps: float, closure: str = "carnahan_starling") -> np.ndarray:
    """``nu_q = (1+eps)/3 omega_c [1 - j0(q) + 2 j2(q)]`` (docs/physics.md §4.1 and item 12), units ``sqrt(T/m)/sigma``."""
    q = np.asarray(q, dtype=float)
    return (1.0 + eps) / 3.0 * collision_frequency(phi, closure) * (1.0 - spherical_jn(0, q) + 2.0 * spherical_jn(2, q))


def sound_frequency_squared(q: np.ndarray, s: np.ndarray, eps: float) -> np.ndarray:
    """``Omega_q^2 = (q^2 / S_q) [(1+eps)/2 + (1-eps)/2 S_q]`` (docs/physics.md §4.1, T = m = 1), units ``T/(m sigma^2)``."""
    q = np.asarray(q, dtype=float)
    return q * q / s * (0.5 * (1.0 + eps) + 0.5 * (1.0 - eps) * s)


def solver_coefficients(q, s, phi: float, eps: float, closure: str = "carnahan_starling"):
    """``(A, B, W) = (1/Omega^2, nu/Omega^2, 1)`` for :class:`~granflow.mct.timedoubling.MemoryEquation`."""
    omega2 = sound_frequency_squared(q, s, eps)
    nu = enskog_damping(q, phi, eps, closure)
    return 1.0 / omega2, nu / omega2, np.ones_like(omega2)
