"""Hard cases stay finite: phi -> 0, eps -> 1, strong inelasticity, for every gas model, variant, convention."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import granflow
from granflow.api import model_variants
from granflow.transitions import GAS_MODELS

CASES = [(m, v, c) for m in GAS_MODELS for v in model_variants(m) for c in ("paper", "consistent")]


@settings(max_examples=60, deadline=None)
@given(log_phi=st.floats(min_value=-8, max_value=np.log10(0.6)),
       log_d=st.floats(min_value=-12, max_value=np.log10(0.5)))
@pytest.mark.parametrize("model,variant,convention", CASES)
def test_no_nan_or_inf(model, variant, convention, log_phi, log_d):
    ds = granflow.evaluate(model, 10**log_phi, d=10**log_d, convention=convention, variant=variant)
    assert str(ds["status"].values) == ("undefined" if variant == "virial2" else "closed_form")
    for name, var in ds.data_vars.items():
        if ("undefined" in var.attrs["description"] and variant == "virial2") or name == "status":
            continue
        assert np.isfinite(var.values).all(), (name, float(var))
    assert float(ds.mu) > 0


@pytest.mark.parametrize("model,variant,convention", CASES)
def test_eps_given_as_eps_or_d_agree_and_are_continuous_at_1(model, variant, convention):
    phi = [1e-8, 0.3, 0.6]
    a = granflow.evaluate(model, phi, eps=1 - 1e-12, convention=convention, variant=variant).mu.values
    b = granflow.evaluate(model, phi, d=1e-12, convention=convention, variant=variant).mu.values
    np.testing.assert_allclose(a, b, rtol=1e-3)  # 1 - (1 - 1e-12) carries a 1e-4 rounding error
    # continuity: mu/sqrt(1 - eps^2) has a finite limit, approached smoothly
    d = np.array([1e-6, 1e-9, 1e-12])
    scaled = granflow.evaluate(model, phi, d=d, convention=convention, variant=variant).mu.values / np.sqrt(d * (2 - d))[:, None]
    np.testing.assert_allclose(scaled[1], scaled[2], rtol=1e-6)
    np.testing.assert_allclose(scaled[0], scaled[2], rtol=1e-3)


def test_invalid_inputs_are_rejected():
    with pytest.raises(ValueError):
        granflow.evaluate("sheared_enskog", 0.2, 1.0)
    with pytest.raises(ValueError):
        granflow.evaluate("sheared_enskog", 0.0, 0.9)
    with pytest.raises(ValueError):
        granflow.evaluate("sheared_enskog", 0.2, 0.9, d=0.1)
    with pytest.raises(ValueError):
        granflow.evaluate("sheared_enskog", 0.2, 0.9, convention="other")
