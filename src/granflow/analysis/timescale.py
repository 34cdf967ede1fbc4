"""Time-scale analysis of the decay of Phi (paper section "A time scale analysis of Phi's decay").

Toy model
---------
The correlator of the GITT stress and pressure integrals (paper eqTauGITT; docs/physics.md §4.4-4.5) is
replaced by (Coquand20g, paper eq. before eqMuGITT)

    Phi_q(t) -> exp(-Gamma t) exp(-gammadot^2 t^2 / gamma_c^2),                          (T1)

the same for every q (so ``Phi_{k(t)} = Phi``).  In the strain variable ``gamma = gammadot t`` the
squared correlator is ``exp(-2 gamma/Wi - 2 gamma^2/gamma_c^2)`` with the Weissenberg number
``Wi = gammadot/Gamma = Pe/Gamma_bar`` (``Gamma_bar = Gamma/omega_c``, the relaxation rate in units of
the collision frequency, like ``Pe = gammadot/omega_c``).  With ``f(gamma) = sqrt(1 + gamma^2/3)``
(``|k(t)| = k f``, docs/physics.md item 17) the reduced kernel stress and pressures are

    tau-bar^K = (1+eps)/(120 pi^2 n) int_0^inf dgamma  W(gamma) J1(f(gamma)),                (T2)
    P-bar_1   = (1+eps)/(72 pi^2 n)  int_0^inf dgamma  gamma W(gamma) J1(f(gamma)),          (T3)
    P-bar_2   = +-(1+eps)/(24 pi^2 n) int_0^inf dgamma gamma W(gamma) J2(f(gamma)),          (T4)
    W(gamma)  = exp(-2 gamma/Wi - 2 gamma^2/gamma_c^2) / f(gamma),
    J1(f) = sum_k dk k^4 S'(k) S'(k f) / S(k)^2,   J2(f) = sum_k dk k^3 S'(k f) (S(k)^2 - S(k)) / S(k)^2,

with Percus-Yevick statics on a midpoint grid (:mod:`granflow.mct.statics`) and ``n = 6 phi/pi``
(sigma = m = T = 1).  These are the integrals of ``granflow.gitt.stress.kernel_integrals`` with (T1)
inserted and ``dt = dgamma/gammadot``; the reduced kernel terms depend on Pe and Gamma only through
Wi.  The total toy-model friction adds the Enskog stress ``tau-bar^E = (5/4) Pe eta*_E(phi)``
(docs/physics.md item 15, chi Carnahan-Starling) and the bare pressure ``P0 = 1 + 4 phi chi``
(item 16, chi Clisby-McCoy by default): ``mu = (tau-bar^K + tau-bar^E) / (P0 + P-bar_1 + P-bar_2)``.

The strain integral has no closed form, because ``S'(k f(gamma))`` depends on gamma; it does have
one when the k-part is constant in gamma (used in the tests), e.g. with ``p = 2 sqrt(3)/Wi``,
``b = 6/gamma_c^2``:

    int_0^inf e^{-2 gamma/Wi} dgamma / f            = sqrt(3) (pi/2) [H_0(p) - Y_0(p)],
    int_0^inf gamma e^{-2 gamma/Wi} dgamma / f      = 3 { (pi/2) [H_1(p) - Y_1(p)] - 1 },
    int_0^inf e^{-2 gamma^2/gamma_c^2} dgamma / f   = sqrt(3) e^{b/2} K_0(b/2) / 2,
    int_0^inf gamma e^{-2 gamma^2/gamma_c^2} dgamma / f = (3/2) e^{b} sqrt(pi/b) erfc(sqrt b),

(``H`` Struve, ``Y``/``K`` Bessel functions).  Numerically: composite Gauss-Legendre in gamma on
panels of width ``<= panel`` (default 0.5; ``S'(k f)`` oscillates in gamma with period about
``2 pi sqrt(3)/q_max ~ 0.27``) up to where ``W`` has fallen below ``e^{-40}``, or ``strain_max``.

Cutoff dependence (measured, see tests)
----------------------------------------
With a q-independent correlator the k sum of ``J1`` does not converge: for PY statics
``S'(k) ~ n c'(k) ~ sin(k)/k^2`` at large k, so ``k^4 S'(k) S'(k f)/S^2 = O(1)``.  At small Wi
(``f ~ 1``) ``tau-bar^K`` grows linearly with the grid cutoff ``q_max`` (log-slope 0.985 and 1.005
between q_max = 40, 80, 160); at larger strains the oscillation of ``S'(k f)`` softens it but does
not remove it.  ``P-bar_2`` converges.  The paper's dilute estimate converges only because it keeps
``Phi_q = exp(-D0 q^2 t)``.  Toy-model numbers are therefore tied to the wavenumber grid (default:
the standard GITT grid, q_max = 40); compare them with GITT runs on the same grid only.

Friction laws
-------------
* Pade law (paper eqMuGITT): ``mu(Wi, I) = mu1/(1 + Wi0/Wi) + (mu2 - mu1)/(1 + I0/I)``;
* mu(I) law (paper eqMuI): ``mu(I) = mu1 + (mu2 - mu1)/(1 + I0/I)``;
* inertial number (docs/physics.md §2): ``I = gammadot sigma sqrt(rho_p/P)``, ``rho_p = 6 m/(pi sigma^3)``,
  which with ``Pe = gammadot/omega_c``, ``omega_c = 24 phi chi sqrt(T/(pi m))/sigma`` and
  ``P = P-bar n T`` becomes ``I = Pe 24 sqrt(phi) chi / (sqrt(pi) sqrt(P-bar))``.

One module of about 500 lines on purpose: the toy model, the two laws fitted to it (eqMuGITT, eqMuI) and
their fits share the time-scale reduction above; split, each part would import the others.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..hard_spheres import chi as contact_value
from ..gitt.kernel import advection_factor as gitt_advection_factor
from ..gitt.stress import bare_pressure, enskog_viscosity
from ..mct import statics
from ..variables import Variable
from .fitting import FitResult, log_spacing_weights, weighted_fit

__all__ = [
    "toy_correlator", "advection_factor", "strain_quadrature", "wavenumber_integrals", "toy_integrals",
    "toy_model", "inertial_number",
    "mu_pade", "mu_of_i", "fit_mu_pade", "fit_mu_of_i", "fit_dataset", "toy_model_dataset",
    "fit_mu_of_i_dataset",
]

#: the strain weight W is cut where it has fallen below exp(-WEIGHT_CUT).
WEIGHT_CUT = 40.0


def toy_correlator(t, gamma, gammadot, gamma_c):
    """Toy correlator ``Phi(t) = exp(-Gamma t) exp(-gammadot^2 t^2 / gamma_c^2)`` (eq. (T1)).

    ``t``, ``1/gamma``, ``1/gammadot`` in the same time unit; ``gamma_c`` a strain (dimensionless).
    Dimensionless result.
    """
    t = np.asarray(t, dtype=float)
    return np.exp(-gamma * t - (gammadot * t / gamma_c) ** 2)


def advection_factor(strain):
    """``f = |k(t)|/k = sqrt(1 + gamma^2/3)`` at strain ``gamma`` (docs/physics.md item 17; the GITT kernel's own)."""
    return gitt_advection_factor(1.0, strain)


def strain_quadrature(wi, gamma_c, *, panel=0.5, nodes=20, strain_max=2000.0):
    """Nodes and weights for ``int_0^inf dgamma W(gamma) g(gamma)`` with the toy-model weight.

    ``W(gamma) = exp(-2 gamma/Wi - 2 gamma^2/gamma_c^2)/sqrt(1 + gamma^2/3)`` (eqs. (T2)-(T4)).

    Parameters
    ----------
    wi : float
        Weissenberg number ``gammadot/Gamma`` (may be ``inf``: no structural relaxation).
    gamma_c : float
        Strain scale (may be ``inf``: no advective decay).
    panel : float
        Largest panel width in strain.
    nodes : int
        Gauss-Legendre nodes per panel.
    strain_max : float
        Hard upper limit of the strain integral (reached only if ``Wi`` and ``gamma_c`` are both large).

    Returns
    -------
    gamma, weight : ndarray
        Strain nodes and quadrature weights, ``weight`` including ``W``.
    truncated : bool
        True if the integral was cut at ``strain_max`` rather than by the decay of ``W``.
    """
    if not (wi > 0 and gamma_c > 0):
        raise ValueError("need Wi > 0 and gamma_c > 0")
    decay = min(0.5 * WEIGHT_CUT * wi, np.sqrt(0.5 * WEIGHT_CUT) * gamma_c)   # W < exp(-WEIGHT_CUT) beyond
    truncated = decay > strain_max
    upper = float(min(decay, strain_max))
    n_panels = max(1, int(np.ceil(upper / panel)))
    edges = np.linspace(0.0, upper, n_panels + 1)
    xg, wg = np.polynomial.legendre.leggauss(nodes)
    half = 0.5 * np.diff(edges)
    mid = 0.5 * (edges[1:] + edges[:-1])
    gamma = (mid[:, None] + half[:, None] * xg[None, :]).ravel()
    weight = (half[:, None] * wg[None, :]).ravel()
    inv_wi = 0.0 if not np.isfinite(wi) else 1.0 / wi
    inv_gc2 = 0.0 if not np.isfinite(gamma_c) else 1.0 / gamma_c**2
    weight = weight * np.exp(-2.0 * gamma * inv_wi - 2.0 * gamma**2 * inv_gc2) / advection_factor(gamma)
    return gamma, weight, bool(truncated)


def wavenumber_integrals(phi, f, grid="standard"):
    """``J1(f)`` and ``J2(f)`` of eqs. (T2)-(T4): midpoint sums over the wavenumber grid.

    ``J1(f) = sum dk k^4 S'(k) S'(k f)/S(k)^2`` (units ``sigma^-3``),
    ``J2(f) = sum dk k^3 S'(k f) (S(k)^2 - S(k))/S(k)^2`` (units ``sigma^-3``); PY statics.

    Parameters
    ----------
    phi : float
        Packing fraction.
    f : array_like
        Advection factors ``|k(t)|/k >= 1``.
    grid : str, Grid or (M, dq)
        Wavenumber grid (:func:`granflow.mct.statics.grid_from_name`).

    Returns
    -------
    j1, j2 : ndarray, shape of ``f``
    """
    g = statics.grid_from_name(grid)
    q, dq = g.q, g.dq
    f = np.asarray(f, dtype=float)
    s = statics.structure_factor(q, phi)
    ds = statics.structure_factor_derivative(q, phi)
    a1 = dq * q**4 * ds / s**2
    a2 = dq * q**3 * (s * s - s) / s**2
    flat = f.ravel()
    j1 = np.empty_like(flat)
    j2 = np.empty_like(flat)
    chunk = max(1, 200_000 // q.size)
    for start in range(0, flat.size, chunk):
        sl = slice(start, start + chunk)
        ds_t = statics.structure_factor_derivative(flat[sl, None] * q[None, :], phi)
        j1[sl] = ds_t @ a1
        j2[sl] = ds_t @ a2
    return j1.reshape(f.shape), j2.reshape(f.shape)


def toy_integrals(phi, eps, wi, gamma_c, *, grid="standard", pressure_sign=1.0, **quadrature):
    """Kernel stress and pressure terms of the toy model, eqs. (T2)-(T4). All reduced by ``nT``.

    Parameters
    ----------
    phi, eps : float
        Packing fraction and restitution coefficient.
    wi : float
        Weissenberg number ``gammadot/Gamma`` (``inf`` allowed if ``gamma_c`` is finite).
    gamma_c : float
        Strain scale of the advective decay (``inf`` allowed if ``wi`` is finite).
    grid : str, Grid or (M, dq)
        Wavenumber grid.
    pressure_sign : float
        Sign of the second pressure integral (docs/physics.md §9 item 3: ``+`` default, ``-`` alternative).
    **quadrature
        ``panel``, ``nodes``, ``strain_max`` of :func:`strain_quadrature`.

    Returns
    -------
    dict
        ``tau_kernel``, ``pressure_kernel_1``, ``pressure_kernel_2`` (dimensionless) and
        ``truncated`` (bool, see :func:`strain_quadrature`).
    """
    gam, w, truncated = strain_quadrature(wi, gamma_c, **quadrature)
    j1, j2 = wavenumber_integrals(phi, advection_factor(gam), grid)
    pre = (1.0 + eps) / (np.pi**2 * statics.number_density(phi))
    return {
        "tau_kernel": pre / 120.0 * float(w @ j1),
        "pressure_kernel_1": pre / 72.0 * float((w * gam) @ j1),
        "pressure_kernel_2": pressure_sign * pre / 24.0 * float((w * gam) @ j2),
        "truncated": truncated,
    }


def toy_model(phi, eps, pe, gamma, gamma_c, *, grid="standard", pressure_sign=1.0, enskog=True,
              closure="clisby_mccoy", **quadrature) -> dict:
    """Toy-model rheology at one state: stresses, pressure, mu, Wi and the inertial number.

    Parameters
    ----------
    phi, eps : float
        Packing fraction and restitution coefficient.
    pe : float
        Peclet number ``gammadot/omega_c``.
    gamma : float
        Structural relaxation rate ``Gamma/omega_c`` (in units of the collision frequency).
    gamma_c : float
        Strain scale.
    enskog : bool
        Include ``tau-bar^E = (5/4) Pe eta*_E`` (False: kernel-only stress).
    closure : str
        Contact value in ``P0`` and in ``omega_c`` of the inertial number.

    Returns
    -------
    dict
        ``tau_kernel``, ``tau_enskog``, ``tau``, ``p0``, ``pressure_kernel_1``, ``pressure_kernel_2``,
        ``pressure``, ``mu`` (all reduced by nT, dimensionless), ``wi`` and ``inertial`` (dimensionless).
    """
    wi = pe / gamma if gamma > 0 else np.inf
    out = toy_integrals(phi, eps, wi, gamma_c, grid=grid, pressure_sign=pressure_sign, **quadrature)
    out["tau_enskog"] = float(1.25 * pe * enskog_viscosity(phi)) if enskog else 0.0
    out["tau"] = out["tau_kernel"] + out["tau_enskog"]
    out["p0"] = float(bare_pressure(phi, closure))
    out["pressure"] = out["p0"] + out["pressure_kernel_1"] + out["pressure_kernel_2"]
    out["mu"] = out["tau"] / out["pressure"]
    out["wi"] = float(wi)
    out["inertial"] = float(inertial_number(pe, phi, out["pressure"], closure=closure))
    return out


def inertial_number(pe, phi, pressure, *, chi=None, closure="clisby_mccoy"):
    """Inertial number ``I = Pe 24 sqrt(phi) chi / (sqrt(pi) sqrt(P-bar))`` (docs/physics.md §2).

    Equivalent to ``I = gammadot sigma sqrt(rho_p / P)`` with ``rho_p = 6 m/(pi sigma^3)``,
    ``Pe = gammadot/omega_c`` and ``P-bar = P/(nT)``.

    Parameters
    ----------
    pe : array_like
        Peclet number (dimensionless).
    phi : array_like
        Packing fraction.
    pressure : array_like
        Reduced pressure ``P-bar = P/(nT)`` (dimensionless).
    chi : array_like, optional
        Contact value in ``omega_c``; by default ``granflow.hard_spheres.chi(phi, closure)``.
    closure : str
        Closure used when ``chi`` is not given.

    Returns
    -------
    ndarray
        ``I`` (dimensionless).
    """
    phi = np.asarray(phi, dtype=float)
    if chi is None:
        chi = contact_value(phi, closure)
    return np.asarray(pe, dtype=float) * 24.0 * np.sqrt(phi) * chi / (np.sqrt(np.pi) * np.sqrt(pressure))


def mu_pade(wi, inertial, mu1, mu2, wi0, i0):
    """Pade law ``mu = mu1/(1 + Wi0/Wi) + (mu2 - mu1)/(1 + I0/I)`` (paper eqMuGITT). Dimensionless."""
    wi = np.asarray(wi, dtype=float)
    inertial = np.asarray(inertial, dtype=float)
    return mu1 / (1.0 + wi0 / wi) + (mu2 - mu1) / (1.0 + i0 / inertial)


def mu_of_i(inertial, mu1, mu2, i0):
    """mu(I) law ``mu = mu1 + (mu2 - mu1)/(1 + I0/I)`` (paper eqMuI); the ``Wi -> inf`` limit of eqMuGITT."""
    inertial = np.asarray(inertial, dtype=float)
    return mu1 + (mu2 - mu1) / (1.0 + i0 / inertial)


def _prepare(mu, *rates):
    arrays = [np.asarray(a, dtype=float).ravel() for a in (mu, *rates)]
    keep = np.ones(arrays[0].shape, dtype=bool)
    for a in arrays:
        keep &= np.isfinite(a)
    for a in arrays[1:]:
        keep &= a > 0
    keep &= arrays[0] != 0
    return [a[keep] for a in arrays], keep


#: Residual evaluations before a mu(I) fit stops unconverged.  A fit the data constrain converges in a few
#: tens of evaluations (a one-off count on the reconstruction study's 18 fits of 4-5 liquid points: 8-41);
#: where the law degenerates (I0/I -> 0 or infinity: a constant or a line), a parameter runs off to 1e5-1e7
#: for thousands.  Stopped here such a fit reports ``success`` False instead of a runaway value
#: (tests/analysis/test_timescale.py).
MU_OF_I_MAX_NFEV = 400


def fit_mu_of_i(inertial, mu, *, sigma=None, p0=None) -> FitResult:
    """Fit the mu(I) law (paper eqMuI) in relative residuals ``mu_law/mu - 1`` with ln-I cell weights.

    Parameters
    ----------
    inertial, mu : array_like
        Inertial numbers (positive) and friction coefficients (e.g. the liquid Bagnold branch).
    sigma : float or array_like, optional
        Relative standard error of mu; if given, errors are absolute (see
        :func:`granflow.analysis.fitting.weighted_fit`).
    p0 : (mu1, mu2, i0), optional

    Returns
    -------
    FitResult
        ``mu1``, ``mu2`` (dimensionless, unconstrained) and ``i0`` (positive).
    """
    (mu_v, i_v), keep = _prepare(mu, inertial)
    sig = None if sigma is None else np.broadcast_to(np.asarray(sigma, float), np.shape(mu)).ravel()[keep]
    if mu_v.size < 4:
        raise ValueError("fit_mu_of_i needs at least four samples")
    if p0 is None:
        order = np.argsort(i_v)
        lo, hi = mu_v[order[0]], mu_v[order[-1]]
        p0 = (lo, hi, float(np.exp(np.mean(np.log(i_v)))))
    scale = 1.0 if sig is None else sig

    def residual(p):
        return (mu_of_i(i_v, *p) / mu_v - 1.0) / scale

    w = log_spacing_weights(i_v) if np.unique(i_v).size == i_v.size else None
    return weighted_fit(residual, p0, ("mu1", "mu2", "i0"), weights=w, log_params=("i0",),
                        absolute_sigma=sig is not None, max_nfev=MU_OF_I_MAX_NFEV)


def fit_mu_pade(wi, inertial, mu, *, sigma=None, p0=None) -> FitResult:
    """Fit the Pade law (paper eqMuGITT) in relative residuals ``mu_law/mu - 1``.

    Wi and I must vary independently over the data (if ``Wi0/Wi = I0/I`` throughout, eqMuGITT reduces
    to ``mu2/(1 + I0/I)`` and ``mu1``, ``Wi0`` are not identifiable: the covariance then comes out
    huge or NaN and ``success`` is False).  Samples are weighted equally (they generally do not lie
    on one log-spaced axis).

    Parameters
    ----------
    wi, inertial, mu : array_like (same shape)
        Weissenberg numbers, inertial numbers and friction coefficients.
    sigma : float or array_like, optional
        Relative standard error of mu (absolute errors if given).
    p0 : (mu1, mu2, wi0, i0), optional

    Returns
    -------
    FitResult
        ``mu1``, ``mu2`` (dimensionless), ``wi0``, ``i0`` (positive).
    """
    (mu_v, wi_v, i_v), keep = _prepare(mu, wi, inertial)
    sig = None if sigma is None else np.broadcast_to(np.asarray(sigma, float), np.shape(mu)).ravel()[keep]
    if mu_v.size < 5:
        raise ValueError("fit_mu_pade needs at least five samples")
    if p0 is None:
        p0 = (0.5 * np.max(mu_v), np.max(mu_v), float(np.exp(np.mean(np.log(wi_v)))),
              float(np.exp(np.mean(np.log(i_v)))))
    scale = 1.0 if sig is None else sig

    def residual(p):
        return (mu_pade(wi_v, i_v, *p) / mu_v - 1.0) / scale

    return weighted_fit(residual, p0, ("mu1", "mu2", "wi0", "i0"), log_params=("wi0", "i0"),
                        absolute_sigma=sig is not None)


_PARAMETER_INFO = {
    "mu1": ("1", "mu1", "quasi-static friction of eqMuI / the Wi term of eqMuGITT"),
    "mu2": ("1", "mu2", "large-I friction of eqMuI/eqMuGITT (plateau of eqMupe)"),
    "i0": ("1", "I0", "crossover inertial number"),
    "wi0": ("1", "Wi0", "crossover Weissenberg number of eqMuGITT"),
    "pe0": ("1", "Pe0", "crossover Peclet number of eqMupe"),
    "x0": ("1", "Pe0/Pe_max", "parameter of the rescaled master law"),
}


def fit_dataset(result: FitResult, *, law: str = "") -> xr.Dataset:
    """A :class:`FitResult` as an xarray Dataset: one variable per parameter and one ``<name>_err``.

    Variables carry ``units``, ``long_name`` and ``description``; the dataset attrs hold ``law``,
    ``chi2``, ``dof``, ``rms`` and ``success``.
    """
    ds = xr.Dataset()
    for name, value, err in zip(result.names, result.values, result.stderr):
        units, long_name, desc = _PARAMETER_INFO.get(name, ("1", name, "fitted parameter"))
        ds[name] = ((), float(value), {"units": units, "long_name": long_name, "description": desc})
        ds[name + "_err"] = ((), float(err), {"units": units, "long_name": long_name + " standard error",
                                              "description": "one-sigma covariance error of " + name})
    ds.attrs.update({"law": law, "chi2": result.chi2, "dof": result.dof, "rms": result.rms,
                     "success": int(result.success)})
    return ds


_TOY_VARIABLES = {
    "tau_kernel": ("kernel stress tau^K/(nT)", "eq. (T2), reduced by nT"),
    "tau_enskog": ("Enskog stress tau^E/(nT)", "(5/4) Pe eta*_E(phi), reduced by nT"),
    "tau": ("shear stress tau/(nT)", "tau-bar^K + tau-bar^E"),
    "p0": ("bare pressure P0/(nT)", "1 + 4 phi chi, reduced by nT"),
    "pressure_kernel_1": ("kernel pressure 1 P1/(nT)", "eq. (T3), reduced by nT"),
    "pressure_kernel_2": ("kernel pressure 2 P2/(nT)", "eq. (T4) with the sign switch, reduced by nT"),
    "pressure": ("pressure P/(nT)", "P0 + kernel pressures, reduced by nT"),
    "mu": ("effective friction", "mu = tau/P"),
    "wi": ("Weissenberg number", "Wi = Pe/Gamma_bar"),
    "inertial": ("inertial number", "I = Pe 24 sqrt(phi) chi/(sqrt(pi) sqrt(P-bar))"),
}


def toy_model_dataset(phi, pe, eps, gamma, gamma_c, **options) -> xr.Dataset:
    """The toy model (:func:`toy_model`) on a ``(phi, pe)`` grid as an xarray Dataset.

    Parameters
    ----------
    phi, pe : array_like, 1-D
        Packing fractions and Peclet numbers.
    eps : float
        Restitution coefficient.
    gamma : float or array_like over phi
        Relaxation rate ``Gamma/omega_c`` (per phi if an array).
    gamma_c : float or array_like over phi
        Strain scale (per phi if an array).
    **options
        Passed to :func:`toy_model` (``grid``, ``pressure_sign``, ``enskog``, ``closure``, quadrature).

    Returns
    -------
    xarray.Dataset
        Variables of :func:`toy_model` with dims ``(phi, pe)``, each with units/long_name/description.
    """
    phi = np.atleast_1d(np.asarray(phi, dtype=float))
    pe = np.atleast_1d(np.asarray(pe, dtype=float))
    gamma = np.broadcast_to(np.asarray(gamma, dtype=float), phi.shape)
    gamma_c = np.broadcast_to(np.asarray(gamma_c, dtype=float), phi.shape)
    values = {k: np.empty((phi.size, pe.size)) for k in _TOY_VARIABLES}
    truncated = False
    for i, ph in enumerate(phi):
        for j, p in enumerate(pe):
            out = toy_model(float(ph), eps, float(p), float(gamma[i]), float(gamma_c[i]), **options)
            truncated |= out["truncated"]
            for k in values:
                values[k][i, j] = out[k]
    ds = xr.Dataset(coords={"phi": phi, "pe": pe})
    ds["phi"].attrs.update(units="1", long_name="packing fraction")
    ds["pe"].attrs.update(units="1", long_name="Peclet number", description="gammadot/omega_c")
    for k, (long_name, desc) in _TOY_VARIABLES.items():
        ds[k] = (("phi", "pe"), values[k], Variable(long_name, "1", desc).attrs())
    ds["gamma"] = (("phi",), np.array(gamma), {"units": "1", "long_name": "Gamma/omega_c",
                                                "description": "structural relaxation rate of (T1)"})
    ds["gamma_c"] = (("phi",), np.array(gamma_c), {"units": "1", "long_name": "gamma_c",
                                                    "description": "strain scale of (T1)"})
    ds.attrs.update(eps=float(eps), truncated=int(truncated),
                    description="time-scale toy model of the GITT stress and pressure (Coquand20g)")
    return ds


def fit_mu_of_i_dataset(ds: xr.Dataset, *, mu="mu", pe="pe", pressure="pressure", phi="phi",
                        where=None, sigma=None, closure="clisby_mccoy") -> xr.Dataset:
    """Fit the mu(I) law (eqMuI) to rheology output, with I computed from Pe and P-bar (docs/physics.md §2).

    Parameters
    ----------
    ds : xarray.Dataset
        ``mu``, ``pe``, ``pressure`` (reduced) and ``phi`` broadcastable to a common shape, e.g. one
        Bagnold point per phi (dims ``(phi,)``) or a ``(phi, pe)`` grid.
    where : xarray.DataArray of bool, optional
        Selection of the samples to fit (e.g. the liquid branch ``ds.phi >= 0.45``).
    sigma : float, optional
        Relative standard error of mu (absolute errors if given).

    Returns
    -------
    xarray.Dataset
        :func:`fit_dataset` of the fit plus the samples used: ``inertial`` and ``mu_sample`` along a
        ``sample`` dimension.
    """
    mu_da, pe_da, p_da, phi_da = xr.broadcast(ds[mu], ds[pe], ds[pressure], ds[phi])
    keep = np.ones(mu_da.shape, dtype=bool) if where is None else np.asarray(xr.broadcast(where, mu_da)[0].values, bool)
    inertial = inertial_number(pe_da.values, phi_da.values, p_da.values, closure=closure)
    i_s, mu_s = inertial[keep].ravel(), np.asarray(mu_da.values)[keep].ravel()
    order = np.argsort(i_s)
    res = fit_mu_of_i(i_s[order], mu_s[order], sigma=sigma)
    out = fit_dataset(res, law="eqMuI: mu = mu1 + (mu2 - mu1)/(1 + I0/I)")
    out["inertial"] = (("sample",), i_s[order], {"units": "1", "long_name": "inertial number",
                                                 "description": "I = Pe 24 sqrt(phi) chi/(sqrt(pi) sqrt(P-bar))"})
    out["mu_sample"] = (("sample",), mu_s[order], {"units": "1", "long_name": "effective friction",
                                                   "description": "fitted mu samples"})
    return out
