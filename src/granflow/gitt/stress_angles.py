"""The exact angular integral of the ITT stress tensor (switch ``stress_angles = "exact"``, docs/liquid_gas.md §2.6).

With the unit vector ``(x, y, z)`` of ``k``, the strain ``gamma = gammadot t`` and
``a = |k(-t)|/k = sqrt(1 + 2 gamma x y + gamma^2 x^2)`` (flow along x, gradient along y), the stress and pressure
integrands of :func:`granflow.gitt.stress.kernel_integrands` take, per wavenumber ``k`` of the grid,

* ``tau-bar^K``: ``15 <x^2 y (y + gamma x) F_t(k a)>`` for the isotropic ``F_t(k sqrt(1 + gamma^2/3))``;
* both pressure terms: ``3 <x (y + gamma x) F_t(k a)>`` for the isotropic ``gamma F_t(k sqrt(1 + gamma^2/3))``;

``F_t(p) = S'(p) Phi^2_p(t) / a`` (``Phi^2`` linear between the grid midpoints, its last value up to the cutoff
``M dq`` and zero beyond, as for the isotropic integrands; docs/numerics.md §4.1).  ``<.>`` is the average over
the unit sphere.  Units: those of :mod:`granflow.gitt.stress` (sigma = m = T = 1).

Quadrature over the directions (:func:`directions`): polar axis along the flow direction x, because ``a``
depends on the direction mainly through x (``a ~ gamma |x|`` at large strain, the integrand lives in
``|x| <~ 1/gamma``): composite Gauss-Legendre in x on the panels ``[0, c1, c2, 1]`` with
``c1 = min(1/gamma, 1/4)``, ``c2 = min(4/gamma, 1/2)``, ``n`` nodes each, and the trapezoid rule (exponentially
accurate for a smooth periodic function) with ``2n`` points in the azimuth about x.  The integrand is invariant
under ``(x, y, z) -> (-x, -y, z)`` and ``z -> -z``, so only ``x > 0`` and the azimuths in ``[0, pi]`` are
evaluated: ``3 n (n + 1)`` directions, ``n`` = :data:`DEFAULT_NODES` (argument ``nodes``).  On the synthetic
structure of ``tests/gitt/test_stress_angles.py`` this rule with n = 12 is 1e-5 off at strain 2 and, with
n = 16, 1e-3 at strain 10, where the former rule (12 Gauss-Legendre nodes in cos(theta) about z x 24 azimuths)
was 27 % off tau at strain 2 and of no use at 10.  On real solves (``benchmarks/gitt_exact_angles.py``) it
converges fast in the liquid (phi = 0.40: 1e-4 at n = 8, 2e-5 at n = 12) but slowly and not monotonically in
the sheared glass (phi = 0.55: errors of a few % in tau^K and P^K1 up to n = 16, 5e-3 at n = 24): there the
correlator lives to strains 10-50 and ``S'(k a) Phi^2_{k a}`` oscillates over the sphere.

``S'`` is tabulated once per call on a uniform grid of spacing :data:`TABLE_STEP` over ``[0, M dq]`` and read
linearly (relative error ~ ``TABLE_STEP^2 |S'''/S'| / 8`` ~ 1e-5), and so is ``S'(p) Phi^2_p`` per time (Phi^2 linear
between the midpoints, the product then read linearly on the same fine grid); the loop over times, directions and
wavenumbers is compiled (numba), builds the rule per time in place and stops along k at the cutoff, or earlier where
the table has decayed: beyond the last node where ``|S' Phi^2|`` exceeds :data:`NEGLIGIBLE` ``max |S'|``, and the
table is filled only that far (the large wavenumbers decay first, so at late times most of the k-sums stop well
inside the cutoff; this changes the sums by ~1e-13 relative on real solves and makes them 1.6-1.8 times faster at
phi = 0.3-0.4, docs/numerics.md §4.2).
"""

from __future__ import annotations

import numba
import numpy as np

from ..mct import statics

__all__ = ["directions", "angular_sums", "DEFAULT_NODES", "TABLE_STEP"]

#: Gauss-Legendre nodes per panel in x (the knob ``stress_angle_nodes`` of the accuracy presets).
DEFAULT_NODES = 8

#: spacing of the S'(k) table (sigma^-1).
TABLE_STEP = 0.01

#: values of ``S'(p) Phi^2_p`` below this fraction of ``max |S'|`` at the decayed (large-p) end of a time's table
#: are left out of the k-sums, and the table is not filled beyond the last midpoint with ``Phi^2`` above it.
NEGLIGIBLE = 1e-13


@numba.njit(cache=True)
def _rule(strain, gl_u, gl_w, cpsi, wpsi, x, y, w):  # pragma: no cover - compiled
    """Fill ``x, y, w`` (size ``3 n (n + 1)``) with the rule of :func:`directions` at ``strain`` from the pieces of
    :func:`_pieces`."""
    n = gl_u.size
    g = abs(strain)
    c1 = 0.25 if g <= 4.0 else 1.0 / g           # panels [0, c1, c2, 1], graded at 1/strain
    c2 = 0.5 if g <= 8.0 else 4.0 / g
    edges = (0.0, c1, c2, 1.0)
    j = 0
    for panel in range(3):
        lo = edges[panel]
        width = edges[panel + 1] - lo
        for ix in range(n):
            xi = lo + width * (gl_u[ix] + 1) / 2
            wx = width * gl_w[ix] / 2            # x in [-1, 1] folded: (wx/2) x 2
            rho = np.sqrt(1.0 - xi * xi)
            for ip in range(n + 1):
                x[j] = xi
                y[j] = rho * cpsi[ip]
                w[j] = wx * wpsi[ip]
                j += 1


def _pieces(nodes: int) -> tuple[np.ndarray, ...]:
    """Gauss-Legendre nodes and weights on [-1, 1] (``nodes``), and the cosines and weights of the azimuths: the
    trapezoid of ``2 nodes`` points on [0, 2 pi) folded onto [0, pi] (``nodes + 1`` points)."""
    gl_u, gl_w = np.polynomial.legendre.leggauss(int(nodes))
    k = np.arange(nodes + 1)
    return gl_u, gl_w, np.cos(k * np.pi / nodes), np.where((k == 0) | (k == nodes), 1.0, 2.0) / (2 * nodes)


def directions(strain: float, nodes: int = DEFAULT_NODES) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Directions ``(x, y)`` and weights of the half-sphere rule at ``strain`` (module docstring).

    The weights sum to 1: each node stands for itself and its images under ``(x, y, z) -> (-x, -y, z)`` and
    ``z -> -z`` (the azimuths 0 and pi are their own images in z).
    """
    x, y, w = (np.empty(3 * nodes * (nodes + 1)) for _ in range(3))
    _rule(float(strain), *_pieces(nodes), x, y, w)
    return x, y, w


@numba.njit(cache=True, fastmath=True)
def _product_table(dq, phi2_row, table, step, n_fine, out):  # pragma: no cover - compiled
    """``S'(p) Phi^2_p`` at ``p = (l + 1/2) step`` for ``l < n_fine``: S' from its table, Phi^2 linear between the
    midpoints (its end values beyond them), filled cell by cell of the midpoint grid."""
    m = phi2_row.size
    c = step / dq                                # v = p/dq - 1/2 = (l + 1/2) c - 1/2: Phi^2 cell j holds j <= v < j + 1
    start = 0
    for j in range(-1, m):
        end = n_fine if j == m - 1 else min(n_fine, max(start, int(np.ceil((j + 1.5) / c - 0.5))))
        if j < 0 or j == m - 1:                  # before the first midpoint, after the last: the end values
            f = phi2_row[max(j, 0)]
            for l in range(start, end):
                out[l] = table[l] * f
        else:
            f0 = phi2_row[j]
            df = phi2_row[j + 1] - f0
            for l in range(start, end):
                out[l] = table[l] * (f0 + ((l + 0.5) * c - 0.5 - j) * df)
        start = end


@numba.njit(cache=True, fastmath=True)
def _sums(q, dq, cutoff, phi2, strains, gl_u, gl_w, cpsi, wpsi, table, step, v1, v2):  # pragma: no cover - compiled
    """Per time: the table of ``S' Phi^2``, the rule of :func:`_rule`, then per direction the k-sums over the prefix
    of the grid with ``k a`` inside the cutoff (and inside the decayed end of the table), the table read linearly."""
    nt = strains.size
    m = q.size
    m_phi = phi2.shape[1]
    n_fine = table.size
    last = n_fine - 1
    prod = np.empty(n_fine)
    nd = 3 * gl_u.size * (gl_u.size + 1)
    xs = np.empty(nd)
    ys = np.empty(nd)
    ws = np.empty(nd)
    floor = NEGLIGIBLE * np.max(np.abs(table))
    out = np.zeros((nt, 3))
    for i in range(nt):
        # the decayed end of S' Phi^2: from the first fine node `end` past the last midpoint J with Phi^2 > NEGLIGIBLE
        # (v >= J + 1) every table value is below the floor; the table is filled up to there and two nodes more, hi
        # is the last node before `end` above the floor, and the k with k a > (hi + 3/2) step (both nodes they read
        # beyond hi, at most node hi + 2) are left out
        row = phi2[i]
        big = m_phi - 1
        while big > 0 and abs(row[big]) <= NEGLIGIBLE:
            big -= 1
        end = int(np.ceil((big + 1.5) / (step / dq) - 0.5))
        _product_table(dq, row, table, step, min(n_fine, end + 2), prod)
        hi = min(n_fine, end) - 1
        while hi > 0 and abs(prod[hi]) <= floor:
            hi -= 1
        reach = min(cutoff, (hi + 1.5) * step)
        g = strains[i]
        _rule(g, gl_u, gl_w, cpsi, wpsi, xs, ys, ws)
        tot_t = 0.0
        tot_p1 = 0.0
        tot_p2 = 0.0
        for j in range(nd):
            x = xs[j]
            y = ys[j]
            a = np.sqrt(1.0 + 2.0 * g * x * y + g * g * x * x)
            # the wavenumbers with k a inside the cutoff: q ascending, so a prefix of the grid
            top = min(m, int((reach / a) / dq + 0.5) + 1)
            while top > 0 and q[top - 1] * a > reach:
                top -= 1
            s1 = 0.0
            s2 = 0.0
            for k in range(top):
                u = q[k] * a / step - 0.5
                l = min(max(int(u), 0), last - 1)
                r = min(max(u - l, 0.0), 1.0)
                gk = prod[l] + r * (prod[l + 1] - prod[l])
                s1 += v1[k] * gk
                s2 += v2[k] * gk
            w = ws[j] / a
            tot_t += w * 15.0 * x * x * y * (y + g * x) * s1
            tot_p1 += w * 3.0 * x * (y + g * x) * s1
            tot_p2 += w * 3.0 * x * (y + g * x) * s2
        out[i, 0] = tot_t
        out[i, 1] = tot_p1
        out[i, 2] = tot_p2
    return out


def angular_sums(q: np.ndarray, dq: float, phi: float, s: np.ndarray, phi2: np.ndarray, strain: np.ndarray,
                 nodes: int = DEFAULT_NODES) -> np.ndarray:
    """The k-sums of the three integrands with the exact angular average, per time.

    Parameters
    ----------
    q, dq : midpoint grid (sigma^-1); phi : packing fraction (for S'); s : S(q) on the grid;
    phi2 : ``Phi_q(t)^2``, shape (T, M); strain : ``gammadot t``, shape (T,); nodes : per x panel.

    Returns
    -------
    ndarray (T, 3)
        ``dq sum_k k^4 S'(k)/S^2 15 <x^2 y (y + gamma x) F>``, ``dq sum_k k^4 S'(k)/S^2 3 <x (y + gamma x) F>`` and
        ``dq sum_k k^3 (S^2 - S)/S^2 3 <x (y + gamma x) F>`` (``F`` of the module docstring): the ``I1`` of tau-bar^K
        and the ``gamma I1``, ``gamma I2`` of the pressure terms of :mod:`granflow.gitt.stress`, each direction with
        its own ``1/a`` (the isotropic ``1/sqrt(1 + gamma^2/3)``).
    """
    q = np.ascontiguousarray(q, dtype=float)
    cutoff = float(q[-1] + 0.5 * dq)
    n_table = int(np.ceil(cutoff / TABLE_STEP)) + 1
    table = np.ascontiguousarray(statics.structure_factor_derivative((np.arange(n_table) + 0.5) * TABLE_STEP, phi),
                                 dtype=float)
    ds = statics.structure_factor_derivative(q, phi)
    v1 = np.ascontiguousarray(q**4 * ds / s**2, dtype=float)
    v2 = np.ascontiguousarray(q**3 * (s * s - s) / s**2, dtype=float)
    strain = np.ascontiguousarray(strain, dtype=float)
    out = _sums(q, float(dq), cutoff, np.ascontiguousarray(phi2, dtype=float), strain, *_pieces(nodes), table,
                TABLE_STEP, v1, v2)
    return dq * out
