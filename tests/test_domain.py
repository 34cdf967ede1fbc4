"""The physical domain of every model and the input validation of the entry points (granflow.domain)."""

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

import granflow
from granflow.api import MODELS, model_variants
from granflow.domain import DOMAINS, PHI_CLOSE_PACKED, PHI_RCP, check_point, domain_table

GAS = ("dilute_elastic", "sheared_enskog", "maxwell", "bgk")


def test_bounds_are_the_hard_sphere_packings():
    # the densest packing of equal spheres, computed independently: 4 spheres of volume pi/6 sigma^3 in
    # the fcc cube of side sqrt(2) sigma
    assert PHI_CLOSE_PACKED == pytest.approx(4 * (math.pi / 6) / math.sqrt(2) ** 3, rel=1e-15)
    assert PHI_CLOSE_PACKED == pytest.approx(0.7405, abs=5e-5)
    assert 0.63 < PHI_RCP < 0.65 < PHI_CLOSE_PACKED
    assert {row["model"] for row in domain_table()} == set(MODELS)


# --- item 1: bagnold("gitt") validates phi --------------------------------------------------------

@pytest.mark.parametrize("phi", [1.5, 0.0, -0.1, 0.9])
@pytest.mark.parametrize("effect", ["full", "enskog"])
def test_gitt_bagnold_refuses_phi_outside_its_domain(phi, effect):
    with pytest.raises(ValueError, match=rf"phi = {phi!r} outside the domain of model gitt"):
        granflow.bagnold("gitt", phi, 0.85, effect=effect)


# --- item 2: the domain is enforced everywhere, extrapolation is an opt-in ---------------------------

@pytest.mark.parametrize("model", GAS)
def test_gas_models_refuse_jammed_phi_unless_extrapolating(model):
    with pytest.raises(ValueError, match=r"phi = \[0.7\] \(1 of 2 values\).*random close packing.*extrapolate=True"):
        granflow.evaluate(model, [0.3, 0.7], 0.85)
    ds = granflow.evaluate(model, [0.3, 0.7], 0.85, extrapolate=True)
    assert np.all(np.isfinite(ds.mu)) and np.all(ds.mu > 0)
    with pytest.raises(ValueError, match="not even with extrapolate=True"):
        granflow.evaluate(model, 0.75, 0.85, extrapolate=True)
    with pytest.raises(ValueError, match="phi = 0.999"):
        granflow.bagnold(model, 0.999, 0.85)


def test_every_model_has_the_same_packing_bound():
    for model, dom in DOMAINS.items():
        assert dom.phi_max == PHI_RCP, model
        with pytest.raises(ValueError, match="phi = 0.64"):
            check_point(model, 0.64, 0.85, pe=1e-3 if dom.pe == "required" else None)
    with pytest.raises(ValueError, match="True or False"):
        granflow.evaluate("sheared_enskog", 0.3, 0.85, extrapolate="yes")


def test_eps_expanded_closure_refused_where_its_pressure_is_negative():
    # the O(d^2) truncation of the sheared Enskog pressure is negative at eps = 0.05, phi = 0.1 (paper)
    from granflow.kinetic.closures import pressure

    assert pressure(0.1, 0.95, "eps_expanded", "paper") < 0
    for model in ("maxwell", "bgk"):
        with pytest.raises(ValueError, match=r"eps_expanded.*phi = 0.1, eps = 0.05"):
            granflow.evaluate(model, 0.1, 0.05, variant="eps_expanded")
        assert np.isfinite(granflow.evaluate(model, 0.1, 0.05, variant="bare").mu)


# --- item 3: wrong types and ignored options are refused -------------------------------------------

@pytest.mark.parametrize("bad, match", [
    ("0.3", "string '0.3'"), ([], "phi is empty"), (np.array([]), "phi is empty"), (True, "bool"),
    ([0.1, "0.3"], "strings"), (1 + 0j, "real"), ([[0.1, 0.2]], "1-d"), (math.nan, "finite"), (None, "required"),
])
def test_phi_of_the_wrong_type_is_refused(bad, match):
    for call in (lambda: granflow.evaluate("sheared_enskog", bad, 0.85),
                 lambda: granflow.bagnold("gitt", bad, 0.85, effect="enskog")):
        with pytest.raises(ValueError, match=match):
            call()


def test_eps_errors_report_eps_and_d_errors_report_d():
    with pytest.raises(ValueError, match=r"eps = 1.5 outside 0 <= eps < 1"):
        granflow.evaluate("maxwell", 0.2, 1.5)
    with pytest.raises(ValueError, match=r"eps = \[-0.2\] \(1 of 2 values\)"):
        granflow.evaluate("maxwell", 0.2, [0.5, -0.2])
    with pytest.raises(ValueError, match=r"d = 0.0 outside 0 < d"):
        granflow.evaluate("maxwell", 0.2, d=0.0)
    with pytest.raises(ValueError, match="eps.*string"):
        granflow.evaluate("maxwell", 0.2, "0.85")


@pytest.mark.parametrize("option, match", [
    (dict(kappa=True), "kappa.*True of type bool"), (dict(pressure_sign=1.0), "pressure_sign.*1.0 of type float"),
    (dict(convention="bogus"), "convention.*'bogus'"), (dict(chi=1), "chi"), (dict(variant="total"), "variant='total'"),
    (dict(effect="both"), "effect"), (dict(scheduler="bogus"), "scheduler"), (dict(keep_correlators=1), "True or False"),
])
def test_gitt_evaluate_refuses_bad_options(option, match):
    with pytest.raises(ValueError, match=match):
        granflow.evaluate("gitt", 0.3, 0.85, 1e-3, **option)


@pytest.mark.parametrize("pe", [math.nan, math.inf, -1e-3, 0.0, "1e-3", []])
def test_gitt_refuses_non_physical_pe(pe):
    with pytest.raises(ValueError, match="pe"):
        granflow.evaluate("gitt", 0.3, 0.85, pe, effect="enskog")


def test_models_refuse_options_they_ignore():
    with pytest.raises(ValueError, match=r"effect='kernel'.*scheduler='bogus'"):
        granflow.bagnold("sheared_enskog", 0.3, 0.85, effect="kernel", scheduler="bogus")
    with pytest.raises(ValueError, match="pe_max_rtol"):
        granflow.bagnold("maxwell", 0.3, 0.85, pe_max_rtol=1e-3)
    with pytest.raises(ValueError, match="chains=2"):
        granflow.bagnold("bgk", 0.3, 0.85, chains=2)
    with pytest.raises(ValueError, match="max_solves must be a positive integer"):
        granflow.bagnold("gitt", 0.3, 0.85, effect="enskog", max_solves=0)
    with pytest.raises(ValueError, match="takes no Peclet number.*pe = 0.01"):
        granflow.evaluate("sheared_enskog", 0.3, 0.85, 0.01)
    with pytest.raises(ValueError, match="variant.*'totl'"):
        granflow.evaluate("sheared_enskog", 0.3, 0.85, variant="totl")
    with pytest.raises(TypeError):  # an unknown keyword is still a TypeError too
        granflow.evaluate("gitt", 0.3, 0.85, 0.01, tolerance=1)
    # the valid spellings still work, numpy scalars included (switches read back from netCDF attributes)
    out = granflow.bagnold("gitt", 0.3, 0.85, effect="enskog", kappa=np.float64(1.5), pressure_sign=np.int64(-1))
    assert out.attrs["switch_kappa"] == 1.5 and bool(out.converged)


# --- property: any finite input is refused by name, or gives finite values with a status ------------

_finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
_NAMES = ("phi", "eps", "pe", "eps_expanded")


def _refused_by_name(exc: ValueError) -> bool:
    return any(name in str(exc) for name in _NAMES)


@settings(max_examples=300, deadline=None)
@given(model=st.sampled_from(GAS), phi=_finite, eps=_finite, variant_index=st.integers(0, 2),
       convention=st.sampled_from(["paper", "consistent"]))
@example(model="maxwell", phi=0.125, eps=0.125, variant_index=1, convention="paper")  # eps_expanded: P = 0.02 P0
def test_gas_models_refuse_by_name_or_return_finite_values(model, phi, eps, variant_index, convention):
    variant = model_variants(model)[variant_index]
    try:
        ds = granflow.evaluate(model, phi, eps, convention=convention, variant=variant)
    except ValueError as exc:
        assert _refused_by_name(exc), exc
        return
    assert DOMAINS[model].phi_min <= phi < PHI_RCP and 0 < phi and 0 <= eps < 1
    for name in ("mu", "tau", "pressure"):
        if name in ds and not (model == "dilute_elastic" and variant == "virial2" and name != "mu"):
            assert np.isfinite(float(ds[name])), (name, float(ds[name]))
    bag = granflow.bagnold(model, phi, eps, convention=convention, variant=variant)
    if model == "dilute_elastic" and variant == "virial2":  # mu only: no temperature, no Pe_max
        assert not bool(bag.converged) and str(bag.status.values) == "undefined"
    elif str(bag.status.values) == "pressure_cancelled":  # the O((1 - eps)^2) closure cancels the bare pressure
        assert not bool(bag.converged) and variant == "eps_expanded" and str(ds.status.values) == "pressure_cancelled"
    else:
        assert bool(bag.converged) and str(bag.status.values) == "closed_form" and np.isfinite(float(bag.pe_max))


@settings(max_examples=200, deadline=None)
@given(phi=_finite, eps=_finite, pe=_finite)
def test_gitt_validation_refuses_by_name_or_passes_a_physical_point(phi, eps, pe):
    try:
        check_point("gitt", phi, eps, pe=pe)
    except ValueError as exc:
        assert _refused_by_name(exc), exc
        return
    assert 0 < phi < PHI_RCP and 0 <= eps < 1 and pe > 0
    # the closed-form Enskog effect runs the whole entry point without a correlator solve
    ds = granflow.evaluate("gitt", phi, eps, pe, effect="enskog")
    if np.isfinite(float(ds.mu)):
        assert bool(ds.converged) and str(ds.status.values) == "closed_form"
    else:  # the Enskog stress (5/4) Pe eta_E overflows near Pe = 1e306: flagged, not silent
        assert not bool(ds.converged) and str(ds.status.values) == "non_finite"


@settings(max_examples=3, deadline=None)
@given(phi=st.floats(0.05, 0.6), eps=st.floats(0.5, 0.99), log_pe=st.floats(-6, 0))
def test_gitt_solves_return_finite_values_or_say_they_did_not_converge(phi, eps, log_pe):
    ds = granflow.evaluate("gitt", phi, eps, 10.0 ** log_pe, grid="coarse", points_per_block=32)  # cheap numerics
    assert np.isfinite(float(ds.mu)) or not bool(ds.converged)
    assert str(ds.status.values) in ("converged", "decayed", "max_iterations", "non_finite")


def test_dilute_elastic_refuses_phi_where_its_reduced_stresses_leave_float64():
    # T/(sigma gammadot)^2 ~ phi^-2: finite at the bound, an infinite pressure at phi = 1e-120 before
    ds = granflow.evaluate("dilute_elastic", 1e-100, 0.85)
    assert all(np.isfinite(float(ds[n])) for n in ("temperature", "pressure", "tau", "mu"))
    with pytest.raises(ValueError, match=r"phi = 1e-120 outside.*phi >= 1e-100"):
        granflow.evaluate("dilute_elastic", 1e-120, 0.85)
    assert np.isfinite(float(granflow.evaluate("sheared_enskog", 1e-300, 0.85).mu))


def test_subnormal_d_is_refused_with_its_value():
    # d = 1e-310 is subnormal: 1 - eps^2 = d (2 - d) and 1/(1 - eps^2) overflow (infinite dilute-elastic pressure)
    with pytest.raises(ValueError, match=r"subnormal"):
        granflow.evaluate("dilute_elastic", 0.2, d=1e-310)
    assert np.isfinite(granflow.evaluate("dilute_elastic", 0.2, d=1e-300).pressure).all()


def test_granflow_bagnold_stays_the_function_after_its_module_is_imported():
    import importlib

    importlib.import_module("granflow.bagnold_state")  # e.g. by the CLI
    assert callable(granflow.bagnold) and granflow.bagnold.__name__ == "bagnold"
    assert callable(granflow.bagnold)  # a second access too
