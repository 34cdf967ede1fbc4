"""Symbolic derivations of the truncated gas-model expansions (needs sympy: ``pip install sympy``).

Run ``python -m granflow.kinetic.derivations`` to print them.  The numerical code
in :mod:`granflow.kinetic.dilute_elastic` (virial-2 friction) and
:mod:`granflow.kinetic.sheared_enskog` (virial pressure) is tested against these
expressions, so the derivation stays reproducible.
"""

from __future__ import annotations

__all__ = ["lun_mu_virial2", "sheared_enskog_pressure_series"]


def lun_mu_virial2(convention: str = "paper"):
    """``(m0, m1, m2)``: Taylor coefficients in phi of Lun's mu (CS chi), as sympy expressions in ``r, x``.

    ``mu = sqrt(x c5 chi F2)/(c F1/phi)`` with the module's F1, F2 (K1 fixed),
    ``c5 = 96/sqrt(pi), c = 2`` (paper) or ``12/sqrt(pi), 1`` (consistent),
    ``chi = (1 - phi/2)/(1 - phi)^3``, expanded to O(phi^2) at fixed r.
    """
    import sympy as sp

    phi, r, x = sp.symbols("phi r x", positive=True)
    chi = (1 - phi / 2) / (1 - phi) ** 3
    c5, c = (96 / sp.sqrt(sp.pi), 2) if convention == "paper" else (12 / sp.sqrt(sp.pi), 1)
    f1 = phi + 4 * r * phi**2 * chi
    f2 = 5 * sp.sqrt(sp.pi) / 96 * (1 / (r * (2 - r) * chi) + sp.Rational(8, 5) * (3 * r - 1) / (2 - r) * phi
                                    + sp.Rational(64, 25) * r * chi * ((3 * r - 2) / (2 - r) + 12 / sp.pi) * phi**2)
    mu = sp.sqrt(x * c5 * chi * f2) / (c * f1 / phi)
    series = sp.series(mu, phi, 0, 3).removeO()
    return tuple(sp.simplify(series.coeff(phi, k)) for k in range(3)), (r, x)


def sheared_enskog_pressure_series(x_value, convention: str = "paper", order: int = 4):
    """Exact Taylor coefficients in phi of the sEe ``P^tot`` at ``x = 1 - eps^2 = x_value`` (sympy Rational).

    Rebuilds every Montanero coefficient symbolically (paper sEe equations with
    K5-K7) and expands ``P0 + (a*^2/3) sum_i tau^{(2)}_ii`` with
    ``a*^2 = a1^2 x + 2 a1 a3 x^2 + a3^2 x^3``, in 40-digit arithmetic, as a power-series
    division of the numerator and denominator polynomials.  Returns a list of floats.
    """
    import sympy as sp

    phi = sp.symbols("phi")
    pi = sp.Float(sp.pi.evalf(40), 40)  # 40-digit pi: exact to double precision, and fast to expand
    x = sp.Float(x_value, 40)
    u = 6 * phi * (1 - phi / 2) / (1 - phi) ** 3 / pi
    w0 = sp.Rational(5, 8)
    a1xy = -2 * pi / 15 * u
    a2xx = 128 * pi / 1575 * u**2
    tk1 = 1 + 4 * pi / 15 * u
    tc1 = 4 * pi / 15 * u * (1 - 2 * a1xy + sp.Rational(16, 5) * u)
    alpha2 = -(tk1 + tc1) / (2 * w0)
    a3xy = -2 * pi / 105 * u * (14 * alpha2 + 128 * pi / 25 * u**2)
    om = 1 - 2 * a1xy
    pre = 16 * pi / 45 * u
    shift = pi / 3 * alpha2 * u
    trace_c = (pre * ((1 + sp.Rational(36, 35) * u) * om + 144 * pi / 175 * u**2 + sp.Rational(3, 2) * a2xx)
               + pre * (-(sp.Rational(1, 2) - sp.Rational(36, 35) * u) * om + 144 * pi / 175 * u**2 + sp.Rational(3, 2) * a2xx)
               + pre * (-(sp.Rational(1, 2) - sp.Rational(12, 35) * u) * om + 48 * pi / 175 * u**2 - 3 * a2xx)
               + 3 * shift)
    trace_k = (sp.Rational(4, 3) * (1 + 4 * pi / 15 * u + 64 * pi / 525 * u**2)
               - sp.Rational(2, 3) * (1 + 4 * pi / 15 * u - 128 * pi / 525 * u**2)
               - sp.Rational(2, 3) * (1 + 4 * pi / 15 * u + 256 * pi / 525 * u**2))
    tk3 = -sp.Rational(2, 3) * (1 + 68 * pi / 75 * u + 128 * pi / 75 * (pi / 5 - sp.Rational(1, 7)) * u**2
                                + 256 * pi**2 / 1875 * (pi / 3 + sp.Rational(13, 7)) * u**3)
    tc3 = (-pre * ((sp.Rational(1, 2) - sp.Rational(6, 35) * u * a1xy + u / 35) * om - 256 * pi / 875 * u**3
                   - sp.Rational(3, 2) * (1 + sp.Rational(32, 35) * u) * a2xx + sp.Rational(3, 2) * a3xy)
           + alpha2 * tc1 / 2)
    omega2 = sp.Rational(3, 32) + 7 * pi / 30 * u + pi * (sp.Rational(8, 25) + pi / 18) * u**2
    a1sq = -1 / alpha2 if convention == "paper" else w0 / (tk1 + tc1)
    a1a3 = a1sq**3 / (2 * w0) * (omega2 / a1sq - tk3 - tc3)
    a_sq = a1sq * x + 2 * a1a3 * x**2 + a1a3**2 / a1sq * x**3
    p_tot = 1 + 2 * pi / 3 * u + a_sq / 3 * (trace_k + trace_c)
    numerator, denominator = sp.fraction(sp.together(p_tot))
    num = sp.Poly(sp.expand(numerator), phi).all_coeffs()[::-1]
    den = sp.Poly(sp.expand(denominator), phi).all_coeffs()[::-1]
    coeffs = []  # power-series division num/den, term by term
    for k in range(order + 1):
        acc = (num[k] if k < len(num) else 0) - sum(coeffs[j] * (den[k - j] if k - j < len(den) else 0) for j in range(k))
        coeffs.append(acc / den[0])
    return [float(c) for c in coeffs]


if __name__ == "__main__":
    for conv in ("paper", "consistent"):
        coeffs, _ = lun_mu_virial2(conv)
        print(f"Lun mu virial-2 ({conv}):")
        for k, c in enumerate(coeffs):
            print(f"  m{k} =", c)
        print(f"sEe P^tot phi-series at eps = 0.85 ({conv}):", sheared_enskog_pressure_series(1 - 0.85**2, conv))
