"""The claims table: every statement of the paper that a number can check, measured, PASS or FAIL.

Each :class:`Claim` names its source in the paper, the statement, the result files it reads and a
check ``check(data, convention) -> (value, passed, detail)`` computed from those files only.  Gas
claims are checked in both conventions (docs/physics.md §A); GITT claims once per GITT dataset (its
switch settings are in the dataset attributes and copied to the table).  :func:`claims_table`
refuses to run when any input is missing: a partial table is never written.

One module of about 450 lines on purpose: it is the list of the paper's checkable statements, each with its
source figure and its check, so that the table reads in the paper's order in one place.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Mapping

import numpy as np
import xarray as xr

from .analysis.liquid_gas import INTERIOR, transition_of
from .gitt.bagnold import pe_max_enskog
from .presets import stated_error
from .registry import GAS_MODELS

__all__ = ["Claim", "GAS_CLAIMS", "GITT_CLAIMS", "ANALYSIS_CLAIMS", "setting_claims", "reconstruction_claims",
           "calibration_claims", "CALIBRATION_PREFIX", "claims_table", "write_claims_csv", "MissingInput"]


class MissingInput(FileNotFoundError):
    """An input of the claims table is missing."""


@dataclass(frozen=True)
class Claim:
    """One checkable statement of the paper."""

    key: str
    source: str
    statement: str
    inputs: tuple[str, ...]
    check: Callable[[Mapping[str, xr.Dataset], str], tuple[float, bool, str]]
    per_convention: bool = True
    setting: str = ""  # the table's setting column when the inputs' switch_* attributes do not say it


def _mu(data, model, convention, eps, variant=None):
    ds = data[model].sel(convention=convention)
    if variant is not None:
        ds = ds.sel(variant=variant)
    elif "variant" in ds.mu.dims:
        ds = ds.isel(variant=0)
    return ds.mu.sel(eps=eps, method="nearest")


def _minima(data, model, variant, convention, eps):
    tr = data["transitions"].sel(convention=convention, case=f"{model}/{variant}").sel(eps=eps, method="nearest")
    n = int(tr.n_minima)
    return tr.phi_min.values[:n], tr.relative_depth.values[:n]


def _lun_minimum(data, c):
    phis, _ = _minima(data, "dilute_elastic", "full", c, 0.85)
    value = float(phis[0]) if len(phis) else np.nan
    return value, bool(0.15 < value < 0.25), "phi of the minimum of mu_de at eps = 0.85 (paper: around 0.2)"


def _lun_increasing(data, c):
    mu = _mu(data, "dilute_elastic", c, 0.85, "full")
    phis, _ = _minima(data, "dilute_elastic", "full", c, 0.85)
    upper = mu.where(mu.phi > phis[0] + 0.01, drop=True)
    frac = float((upper.diff("phi") > 0).mean())
    return frac, frac == 1.0, "fraction of the phi grid above the minimum where mu_de increases (up to 0.6)"


def _boltzmann(data, c):
    full, boltz = _mu(data, "dilute_elastic", c, 0.85, "full"), _mu(data, "dilute_elastic", c, 0.85, "boltzmann")
    rel = np.abs(boltz / full - 1)
    lo, hi = float(rel.isel(phi=0)), float(rel.sel(phi=0.1, method="nearest"))
    return hi, bool(lo < 0.01 < hi), f"|mu_B/mu - 1|: {lo:.2e} at phi = {float(full.phi[0]):.3g}, {hi:.3f} at 0.1"


def _virial2(data, c):
    full, v2 = _mu(data, "dilute_elastic", c, 0.85, "full"), _mu(data, "dilute_elastic", c, 0.85, "virial2")
    rel = np.abs(v2 / full - 1)
    a, b = float(rel.sel(phi=0.1, method="nearest")), float(rel.sel(phi=0.3, method="nearest"))
    return a, bool(a < 0.01 and b > 0.05), f"|mu_v2/mu - 1| = {a:.2e} at phi = 0.1, {b:.3f} at 0.3"


def _see(data, c, eps=0.85):
    return data["sheared_enskog"].sel(convention=c).sel(eps=eps, method="nearest")


def _kinetic_pressure(data, c):
    s = _see(data, c)
    dev = float(np.abs(s.pressure.sel(variant="kinetic") - s.pressure_0).max())
    return dev, dev < 1e-12, "max |P^k - P0| on the phi grid"


def _collisional_lowers(data, c):
    s = _see(data, c)
    below = (s.pressure.sel(variant="collisional") < s.pressure_0)
    frac = float(below.mean())
    return frac, frac == 1.0, "fraction of the phi grid where P^c < P0 (fails above phi ~ 0.46, where the collisional trace turns positive)"


def _stress_crossover(data, c):
    s = _see(data, c)
    tk, tc = s.tau.sel(variant="kinetic"), s.tau.sel(variant="collisional")
    phi_x = float(s.phi[int(np.argmax((tc > tk).values))])
    return phi_x, bool(phi_x <= 0.20), "phi where tau^c overtakes tau^k (paper: crossover phi <~ 0.20)"


def _mu_splits(data, c):
    s = _see(data, c)
    mk, mc = s.mu.sel(variant="kinetic"), s.mu.sel(variant="collisional")
    ok = bool((mk.diff("phi") < 0).all() and (mc.diff("phi") > 0).all())
    return float(ok), ok, "mu^k decreasing and mu^c increasing on the whole phi grid"


def _see_minima_close(data, c):
    a = _minima(data, "sheared_enskog", "total", c, 0.85)[0]
    b = _minima(data, "sheared_enskog", "total", c, 0.90)[0]
    diff = abs(float(a[-1]) - float(b[-1]))
    return diff, diff < 0.02, f"|phi_min(0.85) - phi_min(0.90)| (minima at {float(a[-1]):.3f}, {float(b[-1]):.3f})"


def _see_rises(data, c):
    mu = _mu(data, "sheared_enskog", c, 0.85, "total")
    r = float(mu.sel(phi=0.6, method="nearest") / mu.sel(phi=0.4, method="nearest"))
    return r, r > 1, "mu_sEe(0.6)/mu_sEe(0.4) at eps = 0.85 (> 1 contradicts the mu(I) law)"


def _imm_elastic(data, c):
    rel = float(np.abs(_mu(data, "maxwell", c, 0.9999, "bare") / _mu(data, "sheared_enskog", c, 0.9999, "total") - 1).max())
    return rel, rel < 0.01, "max |mu_IMM/mu_sEe - 1| at eps = 0.9999"


def _imm_lost(data, c):
    tr = data["transitions"].sel(convention=c, case="maxwell/bare")
    eps_star = float(tr.eps_threshold[0])
    return 1 - eps_star, bool(0.003 < 1 - eps_star < 0.05), "1 - eps* where the IMM (P0) minimum of mu vanishes (paper: eps - 1 = O(1e-2))"


def _imm_eps_expanded(data, c):
    worst = 0.0
    for eps in (0.9999, 0.99, 0.85):
        worst = max(worst, float(np.abs(_mu(data, "maxwell", c, eps, "eps_expanded") / _mu(data, "maxwell", c, eps, "bare") - 1).max()))
    same = all(len(_minima(data, "maxwell", "eps_expanded", c, e)[0]) == len(_minima(data, "maxwell", "bare", c, e)[0])
               for e in (0.9999, 0.99, 0.85))
    return worst, bool(worst < 0.05 and same), "max |mu^eps_IMM/mu_IMM - 1| over eps = 0.9999, 0.99, 0.85 (and same number of minima)"


def _imm_virial(data, c):
    n99, n85 = len(_minima(data, "maxwell", "virial", c, 0.99)[0]), len(_minima(data, "maxwell", "virial", c, 0.85)[0])
    high = float(np.abs(_mu(data, "maxwell", c, 0.9999, "virial") / _mu(data, "sheared_enskog", c, 0.9999, "total") - 1).isel(phi=-1))
    return high, bool(n99 == 1 and n85 == 0 and high > 0.1), f"minima at 0.99: {n99}, at 0.85: {n85}; |mu^v/mu_sEe - 1| at phi = 0.6, eps = 0.9999"


def _bgk(data, c):
    rel = float(np.abs(data["bgk"].sel(convention=c).mu / data["maxwell"].sel(convention=c).mu - 1).max())
    return rel, rel < 1e-10, "max |mu_BGK/mu_IMM - 1| over every eps, phi and closure"


def _mumu(data, c):
    gap = {e: float(np.abs(_mu(data, "sheared_enskog", c, e, "total") / _mu(data, "dilute_elastic", c, e, "full") - 1).max())
           for e in (0.9999, 0.85)}
    a = _minima(data, "dilute_elastic", "full", c, 0.85)[0][0]
    b = _minima(data, "sheared_enskog", "total", c, 0.85)[0][-1]
    ok = gap[0.9999] < 1e-3 and gap[0.85] > 0.02 and abs(a - b) > 0.005
    return gap[0.85], bool(ok), f"max rel gap de/sEe: {gap[0.9999]:.1e} at 0.9999, {gap[0.85]:.3f} at 0.85; transitions {a:.3f} vs {b:.3f}"


def _mumu_low_phi(data, c):
    gap = np.abs(_mu(data, "sheared_enskog", c, 0.99, "total") / _mu(data, "dilute_elastic", c, 0.99, "full") - 1)
    dilute, dense = float(gap.where(gap.phi < 0.05, drop=True).max()), float(gap.where(gap.phi > 0.4, drop=True).max())
    return dilute / dense, bool(dilute < dense), (f"max rel gap de/sEe at eps = 0.99: {dilute:.2e} for phi < 0.05, "
                                                  f"{dense:.2e} for phi > 0.4 (ratio < 1: better at low phi)")


def _pe12(data, c):
    s = data["sheared_enskog"].sel(convention=c)
    eps = float(s.eps.max())
    r = float((s.pe_max_1 / s.pe_max_2).sel(eps=eps).isel(phi=0))
    return r, bool(abs(r - 1) > 0.1), f"Pe(1)/Pe(2) at eps = {eps}, phi = {float(s.phi[0]):.3g} (3 in the paper convention, 3/2 consistent: a convention artefact)"


def _dilute_limit(data, c):
    s = data["sheared_enskog"].sel(convention=c)
    eps = float(s.eps.max())
    d = 1 - eps
    v = float(s.mu.sel(variant="total", eps=eps).isel(phi=0) / np.sqrt(d * (2 - d)))
    target = np.sqrt(5 / 4) if c == "paper" else np.sqrt(5 / 8)
    return v, bool(abs(v / target - 1) < 0.02), f"mu_sEe/sqrt(1-eps^2) at the smallest phi and eps = {eps} (kinetic theory: sqrt(5/8); paper normalisation sqrt(5/4))"


_K = (*GAS_MODELS, "transitions")

GAS_CLAIMS = (
    Claim("lun_minimum", "figLun1/2", "mu_de has a dilute-gas minimum around phi ~ 0.2", _K, _lun_minimum),
    Claim("lun_increasing", "figLun2", "mu_de increases with phi up to 0.6", _K, _lun_increasing),
    Claim("boltzmann", "figLun1", "the Boltzmann limit (chi = 1) meets mu only when very dilute", _K, _boltzmann),
    Claim("virial2", "figLun1/2", "the O(phi^2) expansion follows mu in the dilute regime only", _K, _virial2),
    Claim("kinetic_pressure", "figPS1", "P^k - P0 = 0 on [0, 0.6]", _K, _kinetic_pressure),
    Claim("collisional_pressure", "figPS1", "the collisional contribution slightly lowers the pressure", _K, _collisional_lowers),
    Claim("stress_crossover", "figPS2", "tau crosses over from kinetic to collisional dominance", _K, _stress_crossover),
    Claim("mu_splits", "figMuS2", "mu^k and mu^c have opposite monotonicities", _K, _mu_splits),
    Claim("see_minima", "figMuS1", "the crossover phi is very close for eps = 0.85 and 0.90", _K, _see_minima_close),
    Claim("see_rises", "figMuS1", "mu_sEe increases at high phi (breaks down around 0.40)", _K, _see_rises),
    Claim("imm_elastic", "figIMMMu1", "IMM and sEe agree at eps = 0.9999", _K, _imm_elastic),
    Claim("imm_monotonicity", "figIMMMu2", "at eps - 1 = O(1e-2) the IMM change of monotonicity is lost", _K, _imm_lost),
    Claim("imm_eps_expanded", "figIMMMue1-3", "the O((eps-1)^2) pressure changes little compared to P0", _K, _imm_eps_expanded),
    Claim("imm_virial", "figIMMMuv1-3", "the O(phi^4) pressure restores the inversion at 0.99, fails at 0.85 and at high phi", _K, _imm_virial),
    Claim("bgk_equals_imm", "BGK paragraph", "the BGK-type model reproduces the IMM", _K, _bgk),
    Claim("de_vs_see", "figMuMu1-3", "de and sEe converge near elastic only, with different transitions at 0.85", _K, _mumu),
    Claim("de_vs_see_low_phi", "figMuMu2", "at eps = 0.99 de and sEe agree better at low phi", _K, _mumu_low_phi),
    Claim("pe1_neq_pe2", "figPeMath text", "Pe(1) = (4/5) a* differs from Pe(2) = Gamma_d/tau", _K, _pe12),
    Claim("dilute_limit", "docs/physics.md §R", "dilute near-elastic mu/sqrt(1-eps^2) = sqrt(5/8) (sqrt(5/4) as printed)", _K, _dilute_limit),
)


# ----------------------------------------------------------------------------------- GITT claims
def _failed(ds: xr.Dataset) -> np.ndarray:
    """Per phi: True where a GITT Bagnold point has no result (NaN Pe_max; its status says why)."""
    pe = ds["pe_max"]
    return ~np.isfinite(pe.values).reshape(pe.shape).all(axis=tuple(i for i, d in enumerate(pe.dims) if d != "phi"))


def _bag(data, key):
    """The Bagnold dataset ``key`` without its failed points (listed in the claim's detail by :func:`_skipped`)."""
    ds = data[key]
    return ds.isel(phi=np.flatnonzero(~_failed(ds)))


def _skipped(data, keys) -> str:
    """``; skipped ...`` naming the failed Bagnold points (phi and status) of the datasets ``keys``, or ``""``."""
    notes = []
    for key in keys:
        ds = data[key]
        if "pe_max" not in ds or "status" not in ds or "phi" not in ds.dims:
            continue
        bad = np.flatnonzero(_failed(ds))
        if bad.size:
            status = ds["status"].isel(phi=bad).transpose("phi", ...).values.reshape(bad.size, -1)[:, 0]
            notes.append(f"{key}: " + ", ".join(f"phi={float(ds.phi[i]):g} ({st})" for i, st in zip(bad, status)))
    return f"; skipped failed Bagnold points {'; '.join(notes)}" if notes else ""


def _mu_max_04(key):
    def check(data, c):
        row = transition_of(data["liquid_gas"], _bag(data, key))
        phi_max, interior, largest = float(row.phi_max), int(row.status) == INTERIOR, bool(row.global_maximum)
        return phi_max, bool(interior and largest and abs(phi_max - 0.40) <= 0.05), (
            f"phi of the maximum of the Bagnold mu (liquid-gas transition, transitions_liquid_gas.nc) on "
            f"{float(row.phi_lo):.2f}..{float(row.phi_hi):.2f} (interior: {interior}; no higher mu above or "
            f"below it: {largest})")
    return check


def _pe_decreasing(key):
    def check(data, c):
        pe = _bag(data, key).pe_max.squeeze(drop=True)
        frac = float((pe.diff("phi") < 0).mean())
        return frac, frac == 1.0, "fraction of phi steps where Pe_max decreases"
    return check


def _kernel_diverges(data, c):
    pe = _bag(data, "bagnold_kernel_gas").pe_max.squeeze(drop=True)
    slope = float(np.log(pe[1] / pe[0]) / np.log(pe.phi[1] / pe.phi[0]))
    return slope, slope < -0.4, "d log Pe_max^K / d log phi at the two smallest phi (divergence as phi -> 0)"


def _enskog_meets_full(data, c):
    full = _bag(data, "bagnold_full_gas")
    pe = full.pe_max.squeeze(drop=True)
    kappa = float(full.attrs.get("switch_kappa", 1.0))
    ratio = pe / pe_max_enskog(pe.phi, float(1 - full.eps.squeeze()), kappa)  # eps: a length-1 dim or scalar
    r0 = float(ratio.isel(phi=0))
    return r0, bool(abs(r0 - 1) < 0.02), f"Pe_max(full)/Pe_max(enskog) at phi = {float(pe.phi[0]):.3g}"


def _full_like_kernel(data, c):
    full = _bag(data, "bagnold_full_gas").pe_max.squeeze(drop=True)
    kern = _bag(data, "bagnold_kernel_gas").pe_max.squeeze(drop=True)
    rel = float(np.abs(full / kern - 1).where(full.phi >= 0.1).max())
    return rel, rel < 0.1, "max |Pe_max(full)/Pe_max(kernel) - 1| for phi >= 0.1 (paper: almost indistinguishable)"


GITT_CLAIMS = (
    Claim("gitt_mu_max_085", "figMu85", "mu_GITT has its maximum near phi = 0.40 at eps = 0.85 and decreases above", ("bagnold_full_085", "liquid_gas"), _mu_max_04("bagnold_full_085"), False),
    Claim("gitt_mu_max_099", "figMu99", "mu_GITT has its maximum near phi = 0.40 at eps = 0.99 and decreases above", ("bagnold_full_099", "liquid_gas"), _mu_max_04("bagnold_full_099"), False),
    Claim("gitt_pe_decreasing", "figPeSto", "Pe_max decreases with phi", ("bagnold_full_gas",), _pe_decreasing("bagnold_full_gas"), False),
    Claim("gitt_kernel_diverges", "figPeSto", "kernel-only Pe_max diverges as phi -> 0", ("bagnold_kernel_gas",), _kernel_diverges, False),
    Claim("gitt_enskog_meets_full", "figPeSto", "Enskog-only and full Pe_max meet as phi -> 0", ("bagnold_full_gas",), _enskog_meets_full, False),
    Claim("gitt_full_like_kernel", "figPeSto", "down to phi ~ 0.1 the full Pe_max is almost the kernel one", ("bagnold_full_gas", "bagnold_kernel_gas"), _full_like_kernel, False),
)


def claims_table(paths: Mapping[str, str | Path], claims=GAS_CLAIMS + GITT_CLAIMS, conventions=("paper", "consistent")) -> xr.Dataset:
    """Evaluate ``claims`` on the result files ``paths`` (key -> netCDF path).

    Raises
    ------
    MissingInput
        If any input a claim needs is not in ``paths`` or does not exist.
    """
    needed = sorted({k for claim in claims for k in claim.inputs})
    missing = [k for k in needed if k not in paths or not Path(paths[k]).exists()]
    if missing:
        raise MissingInput(f"claims table inputs missing: {', '.join(f'{k} ({paths.get(k)})' for k in missing)}")
    data = {k: xr.load_dataset(paths[k]) for k in needed}
    rows = []
    for claim in claims:
        for convention in (conventions if claim.per_convention else ("-",)):
            value, passed, detail = claim.check(data, convention)
            detail += _skipped(data, claim.inputs)
            setting = "-" if claim.per_convention else claim.setting or ", ".join(
                f"{k[7:]}={v}" for k, v in data[claim.inputs[0]].attrs.items() if k.startswith("switch_"))
            rows.append((claim.key, claim.source, claim.statement, convention, setting, float(value),
                         "PASS" if passed else "FAIL", detail))
    cols = list(zip(*rows))
    names = ("key", "source", "statement", "convention", "setting", "value", "result", "detail")
    return xr.Dataset({n: ("claim", np.array(col, dtype=float if n == "value" else str)) for n, col in zip(names, cols)},
                      attrs={"title": "granflow claims table: the paper's checkable statements, measured"})


def write_claims_csv(table: xr.Dataset, path) -> Path:
    """Write the table as CSV (atomically: temporary file, then rename)."""
    path = Path(path)
    tmp = path.with_suffix(path.suffix + ".tmp")
    names = list(table.data_vars)
    with tmp.open("w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(names)
        for i in range(table.sizes["claim"]):
            writer.writerow([table[n].values[i] for n in names])
    tmp.replace(path)
    return path


# ------------------------------------------------- master curves, Pe_E and the GITT switch settings
#: Collapse-metric threshold of the master-curve claims (a relative RMS distance; as the analysis).
COLLAPSE_THRESHOLD = 0.05


def _collapse_range_085(data, c):
    mc = data["master_curve_085"]
    lo, hi = float(mc.attrs["collapse_phi_min"]), float(mc.attrs["collapse_phi_max"])
    thr = float(mc.attrs.get("threshold", COLLAPSE_THRESHOLD))
    metric = mc.collapse_metric
    inside = metric.where((mc.phi >= 0.10 - 1e-9) & (mc.phi <= 0.35 + 1e-9), drop=True)
    worst = float(inside.max())
    ok = bool(worst <= thr)
    return worst, ok, (f"max collapse metric over phi in [0.10, 0.35] (threshold {thr:g}); measured collapse range "
                       f"[{lo:.2f}, {hi:.2f}] on {float(mc.phi.min()):.2f}..{float(mc.phi.max()):.2f}")


def _collapse_gas_099(data, c):
    mc = data["master_curve_099"]
    thr = float(mc.attrs.get("threshold", COLLAPSE_THRESHOLD))
    metric = mc.collapse_metric
    ends = (mc.phi <= 0.01 + 1e-9) | (mc.phi >= 0.40 - 1e-9)
    interior = float(metric.where(~ends, drop=True).max())
    end_values = ", ".join(f"{float(p):.2f}: {float(m):.3f}" for p, m in zip(mc.phi[ends.values], metric[ends.values]))
    worse = bool(metric.where(ends, drop=True).min() > interior) if bool(ends.any()) else False
    return interior, bool(interior <= thr and worse), (
        f"max collapse metric for 0.01 < phi < 0.40 (threshold {thr:g}); end curves {end_values} "
        f"(must be worse than every interior one); measured range [{float(mc.attrs['collapse_phi_min']):.2f}, "
        f"{float(mc.attrs['collapse_phi_max']):.2f}]")


def _mu_increasing(key):
    """mu(Pe/Pe_max) rises along every flow curve: no step falls by more than the numerical resolution
    (the relative error the dataset's preset promises, :func:`granflow.presets.stated_error`; the
    lowest steps rise by ~1e-5, below any preset's error), and each curve rises overall by more than it."""
    def check(data, c):
        mc = data[key]
        tol = stated_error(mc.attrs.get("accuracy_preset", ""))
        mu = mc.mu.where(np.isfinite(mc.mu))
        step = mu.diff(mu.dims[1]) / mu.isel({mu.dims[1]: slice(None, -1)}).values
        rising = (step > -tol) | step.isnull()
        overall = (mu.max(mu.dims[1]) - mu.min(mu.dims[1])) / mu.min(mu.dims[1]) > tol
        per_curve = rising.all(mu.dims[1]) & overall
        frac = float(per_curve.mean())
        bad = [f"{float(p):.2f}" for p in mc.phi[~per_curve.values]]
        worst = float(-step.min()) if bool(step.notnull().any()) else float("nan")
        resolution = f"steps falling by less than {tol:g} (the {mc.attrs.get('accuracy_preset')} preset's error) count as flat; " \
            if tol > 0 else ""
        return frac, frac == 1.0, ("fraction of phi whose mu(Pe/Pe_max) rises at every step (" + resolution
                                   + f"largest relative fall {max(worst, 0.0):.1e})"
                                   + (f" (not: phi = {', '.join(bad)})" if bad else ""))
    return check


def _pe_e_between(data, c):
    s = data["sheared_enskog"].sel(convention=c).sel(eps=0.99, method="nearest")
    eps = float(s.eps)
    pe_e = pe_max_enskog(s.phi, float(s.d) if "d" in s.coords else 1.0 - eps, viscosity=s.viscosity)
    lo, hi = np.minimum(s.pe_max_1, s.pe_max_2), np.maximum(s.pe_max_1, s.pe_max_2)
    gas = s.phi <= 0.40
    inside = ((pe_e >= lo * (1 - 1e-9)) & (pe_e <= hi * (1 + 1e-9))).where(gas, drop=True)
    frac = float(inside.mean())
    return frac, frac == 1.0, (f"fraction of phi <= 0.40 at eps = {eps:g} where Pe_E = sqrt(4 Gamma_d/(5 eta_E)) lies "
                               "between the sEe Pe(1) and Pe(2) (kappa = 1)")


ANALYSIS_CLAIMS = (
    Claim("master_collapse_085", "figMas85", "the master-curve collapse is still good for phi in [0.10, 0.35] at eps = 0.85",
          ("master_curve_085",), _collapse_range_085, False),
    Claim("master_collapse_099", "figMas99", "at eps = 0.99 the collapse is convincing apart from phi = 0.01 and 0.40",
          ("master_curve_099",), _collapse_gas_099, False),
    Claim("mu_increasing_085", "figMas85", "mu increases with Pe/Pe_max below the Bagnold point (eps = 0.85)",
          ("master_curve_085",), _mu_increasing("master_curve_085"), False),
    Claim("mu_increasing_099", "figMas99", "mu increases with Pe/Pe_max below the Bagnold point (eps = 0.99)",
          ("master_curve_099",), _mu_increasing("master_curve_099"), False),
    Claim("pe_e_between", "figPeMath", "the Enskog-only Pe_E lies between the sEe Pe(1) and Pe(2)",
          ("sheared_enskog",), _pe_e_between),
)


def setting_claims(keys) -> tuple[Claim, ...]:
    """The mu-maximum claim (figMu85) once per Bagnold dataset ``keys`` (alternative GITT switch settings,
    eps = 0.85): the table's ``setting`` column copies each dataset's ``switch_*`` attributes."""
    return tuple(Claim(f"gitt_mu_max_085[{key.removeprefix('setting_')}]", "figMu85 (switch setting)",
                       "mu_GITT has its maximum near phi = 0.40 at eps = 0.85 and decreases above",
                       (key, "liquid_gas"), _mu_max_04(key), False) for key in keys)


def _reconstruction_maximum(name):
    def check(data, c):
        s = data["reconstructions"].sel(reconstruction=name)
        parts, ok = [], True
        for e in s.eps.values:
            r = s.sel(eps=e)
            near = bool(r.interior_maximum) and abs(float(r.phi_max) - 0.40) <= 0.05
            ok &= near
            parts.append(f"eps={e:g}: largest mu {float(r.mu_max):.3g} at phi {float(r.phi_max):.3f} "
                         f"(interior: {bool(r.interior_maximum)}), mu < 1: {bool(r.mu_below_1)}, "
                         f"mu(I) mu1 {float(r.mu1):.3g} mu2 {float(r.mu2):.3g}")
        return float(s.phi_max.sel(eps=s.eps.values[0])), bool(ok), "; ".join(parts)
    return check


def reconstruction_claims(names) -> tuple[Claim, ...]:
    """The mu-maximum claim (figMu85, figMu99) once per GITT reconstruction of ``results/gitt/reconstructions.nc``
    (:mod:`granflow.studies.reconstructions`): PASS if at every eps of the study the Bagnold mu has an interior maximum
    within 0.05 of phi = 0.40; ``value`` is its phi at the first eps, the setting column the reconstruction."""
    from .studies.reconstructions import RECONSTRUCTIONS

    return tuple(Claim("gitt_mu_max_reconstructions", "figMu85, figMu99 (reconstruction_map)",
                       "mu_GITT has its maximum near phi = 0.40 at eps = 0.85 and 0.99 and decreases above",
                       ("reconstructions",), _reconstruction_maximum(name), False,
                       setting=", ".join([f"reconstruction={name}"] + [f"{k}={v}" for k, v in
                                                                      RECONSTRUCTIONS[name].switches.items()]))
                 for name in names)


#: key prefix of the rows judged under a calibration of GITT (granflow.studies.calibration): reported, never applied,
#: so they are not verdicts on the paper's statements (granflow.claims_summary leaves them out).
CALIBRATION_PREFIX = "calibration_"


def _calibration_setting(cal: xr.Dataset) -> str:
    """The setting column of a calibration row: the parameter and its best value per eps (with the fit status)."""
    name = str(cal.calibration.values)
    parts = [f"eps {float(e):g}: {float(cal.best.sel(eps=e)):.4g} ({str(cal.fit_status.sel(eps=e).values)})"
             for e in cal.eps.values]
    return f"calibration={name} (fitted per eps against the grains, NOT the reproduction): " + "; ".join(parts)


def _calibrated_mu_max(name):
    def check(data, c):
        from .studies.reconstructions import interior_maximum

        cal = data["calibration"].sel(calibration=name)
        parts, ok, first = [], True, np.nan
        for e in (0.85, 0.99):
            one = cal.sel(eps=e)
            keep = one.used.values.astype(bool) & np.isfinite(one.mu.values)
            p_max, m_max, inner = interior_maximum(one.phi.values[keep], one.mu.values[keep])
            near = bool(inner) and abs(p_max - 0.40) <= 0.05
            ok &= near
            first = p_max if np.isnan(first) else first
            parts.append(f"eps={e:g}: largest calibrated mu {m_max:.3g} at phi {p_max:.3f} (interior: {bool(inner)}), "
                         f"best {name} {float(one.best):.4g}")
        return float(first), bool(ok), "; ".join(parts) + " (Bagnold chain at the best value, the simulated phi)"
    return check


def _calibrated_pe_decreasing(name):
    def check(data, c):
        cal = data["calibration"].sel(calibration=name)
        fractions, parts = [], []
        for e in cal.eps.values:
            one = cal.sel(eps=e)
            keep = one.used.values.astype(bool) & np.isfinite(one.pe_max.values)
            frac = float((np.diff(one.pe_max.values[keep]) < 0).mean())
            fractions.append(frac)
            parts.append(f"eps={float(e):g}: {frac:.2f}")
        worst = min(fractions)
        return worst, worst == 1.0, "fraction of phi steps where the calibrated Pe_max decreases: " + ", ".join(parts)
    return check


def calibration_claims(names) -> tuple[Claim, ...]:
    """The mu-maximum claim (figMu85, figMu99) and the Pe_max claim (figPeSto) re-judged under each calibration of
    GITT in the versioned calibration map (input ``calibration``, :func:`granflow.studies.calibration.load`), on the
    calibrated Bagnold curves at the simulated phi: keys :data:`CALIBRATION_PREFIX` ``mu_max`` / ``pe_decreasing``,
    the setting column the calibration and its best value per eps.  Reported, never applied."""
    from .studies.calibration import load

    cal = load()
    out = []
    for name in names:
        setting = _calibration_setting(cal.sel(calibration=name))
        out.append(Claim(f"{CALIBRATION_PREFIX}mu_max", "figMu85, figMu99 (calibration_map)",
                         "mu_GITT has its maximum near phi = 0.40 at eps = 0.85 and 0.99 and decreases above",
                         ("calibration",), _calibrated_mu_max(name), False, setting=setting))
        out.append(Claim(f"{CALIBRATION_PREFIX}pe_decreasing", "figPeSto (calibration_map)", "Pe_max decreases with phi",
                         ("calibration",), _calibrated_pe_decreasing(name), False, setting=setting))
    return tuple(out)
