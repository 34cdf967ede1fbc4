"""The exact angular integral of the stress tensor (switch ``stress_angles = "exact"``) against integrals done here.

What is derived without the code (docs/liquid_gas.md §2.2, docs/physics.md §4.4-4.5): the Fuchs-Cates ITT
stress tensor (its ``T gammadot/2``) with the granular factor ``(1+eps)/2``, reduced by ``nT`` (T = 1), with
``k(-t) = (k_x, k_y + gamma k_x, k_z)``,

    tau(t)  = (1+eps)/2 gammadot/(2n) int d^3k/(2 pi)^3  k_x^2 k_y k_y(-t) /(k |k(-t)|)  V1(k) G_t(|k(-t)|),
    P1(t)   = (1+eps)/2 gammadot/(2n) int d^3k/(2 pi)^3  (k^2/3) k_x k_y(-t) /(k |k(-t)|)  V1(k) G_t(|k(-t)|),
    P2(t)   = (1+eps)/2 gammadot/(2n) int d^3k/(2 pi)^3  k k_x k_y(-t) /(k |k(-t)|)  V2(k) G_t(|k(-t)|),

``V1 = S'/S^2``, ``V2 = (S^2 - S)/S^2``, ``G_t(p) = S'(p) Phi_p(t)^2`` (P2 with the ``pressure_sign`` +1).  Here the
three-dimensional integral is done by brute force: a fine midpoint rule in |k| and a dense product rule over the
directions with the polar axis along x (Gauss-Legendre in cos, trapezoid in the azimuth), none of it the code's
nodes, on a smooth synthetic structure (``S = 1 + A exp(-(k - k0)^2/(2 w^2))``, ``Phi_k(t) = exp(-t - k^2/(2 kappa^2))``,
closed forms at any |k(-t)|).

The limit gamma -> 0 (expanding ``|k(-t)|/k = 1 + gamma x y + O(gamma^2)`` under the angular average, x, y, z the
unit vector; the exact averages are even (tau) and odd (pressure) in gamma, by y -> -y):

* ``tau``: ``<x^2 y (y + gamma x) F(k a)> = F(k)/15 + O(gamma^2)``, as the isotropic reduction: the two agree to
  O(gamma^2);
* pressure: ``<x (y + gamma x) F(k a)> = gamma [5 F(k) + k F'(k)]/15 + O(gamma^3)``, the isotropic reduction keeps
  ``gamma F(k)/3``: both vanish linearly and their slopes differ by the ``k F'/15`` term (the isotropic reduction
  of the trace is wrong at first order, docs/liquid_gas.md §2.2).  ``F(p) = G(p)/p`` per unit k.
"""

from types import SimpleNamespace

import numpy as np
import pytest
from scipy.integrate import dblquad

from granflow.gitt import stress, stress_angles
from granflow.gitt.switches import Switches
from granflow.mct import statics

EPS, PHI = 0.7, 0.3
N_DENSITY = 6 * PHI / np.pi
A_S, K0, W_S, KAPPA = 0.8, 6.0, 1.5, 5.0
DQ, M = 0.05, 600                     # the code's grid: midpoints up to 30, Phi^2 < 1e-15 beyond
Q = (np.arange(M) + 0.5) * DQ
GAMMADOT = 1.0
STRAINS = (0.1, 0.5, 2.0)


def s_of(k):
    return 1.0 + A_S * np.exp(-((k - K0) ** 2) / (2 * W_S**2))


def ds_of(k, phi=None):
    """``S'(k)`` of the synthetic structure (the ``phi`` argument mimics the PY signature)."""
    return -A_S * (k - K0) / W_S**2 * np.exp(-((k - K0) ** 2) / (2 * W_S**2))


def correlator(k, t):
    return np.exp(-t - k**2 / (2 * KAPPA**2))


@pytest.fixture
def synthetic(monkeypatch):
    """The code's statics replaced by the synthetic S'(k) at any wavenumber."""
    monkeypatch.setattr(statics, "structure_factor_derivative", ds_of)


def fake_run(times):
    """The attributes the stress integrands read from a :class:`~granflow.gitt.correlators.ShearedSolve`."""
    t = np.asarray(times, dtype=float)
    kern = SimpleNamespace(q=Q, grid=SimpleNamespace(dq=DQ), phi=PHI, n=N_DENSITY, s=s_of(Q))
    return SimpleNamespace(kernel=kern, solution=SimpleNamespace(t=t, phi=correlator(Q[None, :], t[:, None])),
                           gammadot=GAMMADOT)


def _directions(n):
    """Dense rule over the unit sphere, polar axis along x: (x, y, z, weights summing to 1)."""
    c, wc = np.polynomial.legendre.leggauss(n)
    az = np.arange(2 * n) * np.pi / n
    s = np.sqrt(1 - c * c)[:, None]
    x = np.repeat(c, 2 * n)
    y, z = (s * np.cos(az)).ravel(), (s * np.sin(az)).ravel()
    return x, y, z, np.repeat(wc / (4 * n), 2 * n)


def brute_force(strain, t, n_angles=48, dk=0.02, k_max=30.0):
    """tau, P1, P2 at one time by the three-dimensional integral of the module docstring."""
    x, y, z, w = _directions(n_angles)
    kt = np.sqrt(x**2 + (y + strain * x) ** 2 + z**2)            # |k(-t)|/k per direction
    # k_x k_y(-t)/(k |k(-t)|) = x (y + gamma x)/kt; the shear numerator brings k^2 x^2 more, P1 k^2/3, P2 k
    shear_w, trace_w = w * x * x * y * (y + strain * x) / kt, w * x * (y + strain * x) / kt
    shear, trace = [], []
    k = (np.arange(int(round(k_max / dk))) + 0.5) * dk
    for chunk in np.array_split(k, max(1, k.size // 200)):
        p = chunk[:, None] * kt[None, :]
        g = ds_of(p) * correlator(p, t) ** 2                     # G_t(|k(-t)|), (K, D)
        shear.append(g @ shear_w)
        trace.append(g @ trace_w)
    shear, trace = np.concatenate(shear), np.concatenate(trace)
    v1, v2 = ds_of(k) / s_of(k) ** 2, (s_of(k) ** 2 - s_of(k)) / s_of(k) ** 2
    measure = (1 + EPS) / 2 * GAMMADOT / (2 * N_DENSITY) * dk / (2 * np.pi**2)   # int d^3k/(2 pi)^3 = int k^2 dk <.>/(2 pi^2)
    return {"tau_kernel": measure * np.sum(k**4 * v1 * shear),
            "pressure_kernel_1": measure * np.sum(k**4 * v1 * trace) / 3,
            "pressure_kernel_2": measure * np.sum(k**3 * v2 * trace)}


def test_dense_direction_rule_against_scipy_dblquad():
    # the brute-force rule itself: one wavenumber, gamma = 2, against adaptive quadrature over (theta, azimuth)
    k, gamma = 5.0, 2.0
    def f(az, th):
        x, y, z = np.cos(th), np.sin(th) * np.cos(az), np.sin(th) * np.sin(az)
        kt = np.sqrt(x**2 + (y + gamma * x) ** 2 + z**2)
        return x * (y + gamma * x) * ds_of(k * kt) * correlator(k * kt, 0.0) ** 2 / kt * np.sin(th) / (4 * np.pi)
    ref = dblquad(f, 0, np.pi, 0, 2 * np.pi, epsabs=1e-13, epsrel=1e-11)[0]
    x, y, z, w = _directions(64)
    kt = np.sqrt(x**2 + (y + gamma * x) ** 2 + z**2)
    dense = np.sum(w * x * (y + gamma * x) * ds_of(k * kt) * correlator(k * kt, 0.0) ** 2 / kt)
    assert dense == pytest.approx(ref, rel=1e-9, abs=1e-14)


def test_brute_force_reproduces_the_isotropic_prefactors_without_advection():
    # with G independent of |k(-t)| the averages are the tensor numerators: 1/(60 pi^2), gamma/(36 pi^2), gamma/(12 pi^2)
    x, y, z, w = _directions(16)
    for gamma in STRAINS:
        assert np.sum(w * x * x * y * (y + gamma * x)) == pytest.approx(1 / 15, rel=1e-12)
        assert np.sum(w * x * (y + gamma * x)) == pytest.approx(gamma / 3, rel=1e-12)


def test_brute_force_is_converged_in_directions_and_wavenumber():
    coarse, fine = brute_force(2.0, 2.0), brute_force(2.0, 2.0, n_angles=72, dk=0.01)
    for name in stress.KERNEL_TERMS:
        assert coarse[name] == pytest.approx(fine[name], rel=1e-6), name


@pytest.mark.parametrize("strain", STRAINS)
def test_exact_angle_integrands_against_the_brute_force_integral(synthetic, strain):
    t = strain / GAMMADOT
    got = stress.kernel_integrands(fake_run([0.0, t]), EPS, Switches(stress_angles="exact"))
    ref = brute_force(strain, t)
    for name in stress.KERNEL_TERMS:
        # what remains is the code's quadrature: its directions (7e-4 at strain 2 with the default 8 nodes per
        # panel, 1e-5 with 12) and Phi^2 linear on dq = 0.05 (O(dq^2) ~ 1e-4)
        print(f"strain {strain} {name}: code {got[name][1]:.8e} brute force {ref[name]:.8e} "
              f"rel {got[name][1] / ref[name] - 1:+.2e}")
        assert got[name][1] == pytest.approx(ref[name], rel=5e-4 if strain < 1 else 2e-3), name


def _limit(strain):
    """(exact, isotropic) integrands at one small strain."""
    run = fake_run([0.0, strain / GAMMADOT])
    exact = stress.kernel_integrands(run, EPS, Switches(stress_angles="exact"))
    iso = stress.kernel_integrands(run, EPS, Switches())
    return {n: exact[n][1] for n in stress.KERNEL_TERMS}, {n: iso[n][1] for n in stress.KERNEL_TERMS}


def test_exact_shear_stress_tends_to_the_isotropic_one_at_second_order(synthetic):
    (e1, i1), (e2, i2) = _limit(0.08), _limit(0.04)
    d1, d2 = e1["tau_kernel"] / i1["tau_kernel"] - 1, e2["tau_kernel"] / i2["tau_kernel"] - 1
    assert abs(d1) < 1e-2
    assert d1 / d2 == pytest.approx(4.0, rel=0.05)       # O(gamma^2) (at smaller strains Phi^2 linear in k blurs it)


def test_exact_pressure_slopes_at_vanishing_strain(synthetic):
    """Both pressure terms vanish linearly; exact slope ``[5 F + k F']/15``, isotropic ``F/3`` (per unit k)."""
    k, h = Q, 1e-4
    G = ds_of(k) * correlator(k, 0.0) ** 2
    dG = (ds_of(k + h) * correlator(k + h, 0.0) ** 2 - ds_of(k - h) * correlator(k - h, 0.0) ** 2) / (2 * h)
    # per direction G(k a)/a = k F(k a) with F(p) = G(p)/p: k [5 F + k F'] = 5 G + (k G' - G); measure as in brute_force
    measure = (1 + EPS) / 2 * GAMMADOT / (2 * N_DENSITY) * DQ / (2 * np.pi**2)
    v1, v2 = ds_of(k) / s_of(k) ** 2, (s_of(k) ** 2 - s_of(k)) / s_of(k) ** 2
    kdf = k * dG - G
    exact_slope = {"pressure_kernel_1": measure * np.sum(k**4 * v1 * (5 * G + kdf) / 15) / 3,
                   "pressure_kernel_2": measure * np.sum(k**3 * v2 * (5 * G + kdf) / 15)}
    iso_slope = {"pressure_kernel_1": measure * np.sum(k**4 * v1 * G / 3) / 3,
                 "pressure_kernel_2": measure * np.sum(k**3 * v2 * G / 3)}
    for strain in (0.01, 0.005):
        e, i = _limit(strain)
        decay = np.exp(-2 * strain / GAMMADOT)                    # Phi^2 of the stand-in decays as exp(-2 t)
        for name in exact_slope:
            assert e[name] / strain / decay == pytest.approx(exact_slope[name], rel=2e-3), name   # + O(gamma^2) relative
            assert i[name] / strain / decay == pytest.approx(iso_slope[name], rel=2e-3), name
            assert abs(exact_slope[name] / iso_slope[name] - 1) > 0.05     # the isotropic slope is not the exact one


@pytest.mark.parametrize("strain", [0.0, 0.3, 5.0, 80.0])
def test_half_sphere_rule_integrates_even_polynomials_exactly(strain):
    # the code's rule over x > 0, azimuth in [0, pi], stands for the whole sphere: <1>, <x^2>, <x^2 y^2>, <y^4>
    x, y, w = stress_angles.directions(strain, 8)
    assert np.sum(w) == pytest.approx(1.0, rel=1e-13)
    assert np.sum(w * x * x) == pytest.approx(1 / 3, rel=1e-12)
    assert np.sum(w * x * x * y * y) == pytest.approx(1 / 15, rel=1e-12)
    assert np.sum(w * y**4) == pytest.approx(1 / 5, rel=1e-12)
    assert np.all(x > 0) and np.all(w > 0)


def test_compiled_sums_against_the_same_rule_evaluated_directly(synthetic):
    # the compiled loop (tables, cutoff prefix, the decayed end of the table left out) against numpy on the same
    # directions with S' exact and Phi^2 linear between the midpoints: what differs is the S' Phi^2 table (1e-5 to 7e-5)
    times = np.array([0.0, 0.3, 2.0, 8.0])
    phi2 = correlator(Q[None, :], times[:, None]) ** 2
    got = stress_angles.angular_sums(Q, DQ, PHI, s_of(Q), phi2, GAMMADOT * times)
    cutoff = Q[-1] + DQ / 2
    v1, v2 = Q**4 * ds_of(Q) / s_of(Q) ** 2, Q**3 * (s_of(Q) ** 2 - s_of(Q)) / s_of(Q) ** 2
    for i, g in enumerate(GAMMADOT * times):
        x, y, w = stress_angles.directions(g)
        a = np.sqrt(1 + 2 * g * x * y + (g * x) ** 2)
        p = Q[:, None] * a[None, :]
        f = np.where(p <= cutoff, ds_of(p) * np.interp(p, Q, phi2[i]), 0.0) / a        # (M, directions)
        s1, s2 = v1 @ f, v2 @ f
        ref = DQ * np.array([np.sum(w * 15 * x * x * y * (y + g * x) * s1), np.sum(w * 3 * x * (y + g * x) * s1),
                             np.sum(w * 3 * x * (y + g * x) * s2)])
        np.testing.assert_allclose(got[i], ref, rtol=3e-4, atol=1e-12 * np.abs(ref).max(), err_msg=f"t = {times[i]}")
