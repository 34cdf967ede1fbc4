"""GITT at fixed Pe: switches, effects, dilute scaling, stability."""

import numpy as np
import pytest

import granflow
from granflow.gitt.kernel import ShearedGranularKernel
from granflow.gitt.rheology import Accuracy, point
from granflow.gitt.switches import CHOICES, Switches
from granflow.mct.kernels import GranularMCTKernel
from granflow.presets import resolve

DRAFT = Accuracy.from_knobs(resolve("draft"), "draft")   # seconds, not minutes


def test_sheared_kernel_reduces_to_quiescent_at_t0_and_zero_shear():
    phi = np.random.default_rng(0).uniform(0, 1, 100)
    quiet = GranularMCTKernel(0.5, 0.85)
    sheared = ShearedGranularKernel(0.5, 0.85, gammadot=0.3)
    np.testing.assert_allclose(sheared(phi, 0.0), quiet(phi, 0.0), rtol=1e-13)
    np.testing.assert_allclose(ShearedGranularKernel(0.5, 0.85, 0.0)(phi, 5.0), quiet(phi), rtol=1e-13)
    assert np.abs(sheared(phi, 50.0)).max() < 0.2 * np.abs(quiet(phi)).max()  # advection decorrelates


def test_advected_c_interpolated_matches_exact_on_the_grid_and_vanishes_beyond():
    k = ShearedGranularKernel(0.4, 0.9, gammadot=1.0, c_advected="interpolated")
    exact = ShearedGranularKernel(0.4, 0.9, gammadot=1.0)
    t = 0.5
    w_i, w_e = k.outer_weight(t), exact.outer_weight(t)
    inside = k.q * np.sqrt(1 + t**2 / 3) < k.q[-1]
    assert np.abs(w_i[inside] - w_e[inside]).max() < 0.05 * np.abs(w_e).max()
    assert np.all(w_i[~inside] == 0)


def test_enskog_effect_runs_no_solver():
    r = point(0.3, 0.85, 0.05, "enskog")
    assert r["status"] == "closed_form" and r["blocks"] == 0
    assert r["mu"] == pytest.approx(r["tau_enskog"] / r["pressure_0"])


def test_effects_add_up():
    full, kern = point(0.3, 0.85, 0.02, "full"), point(0.3, 0.85, 0.02, "kernel")
    assert full["tau"] == pytest.approx(kern["tau"] + full["tau_enskog"], rel=1e-12)
    assert full["pressure"] == pytest.approx(kern["pressure"], rel=1e-12)


def test_kernel_stress_vanishes_against_the_enskog_stress_when_dilute():
    """tau^K/tau^E -> 0 as phi -> 0 (paper 'GITT in the dilute limit').

    The vertex is ~ phi^2 and n ~ phi, so tau^K ~ Pe phi at most (the closed form of the dilute
    kernel integrals is tested in test_stress_integrals.py), while tau^E = (5/4) Pe eta*_E -> (5/4) Pe
    (eta*_E(0.04)/eta*_E(0.01) = 1.10).  Over phi = 0.04 -> 0.01 the ratio must therefore fall by at least
    1.1/4 ~ 0.28 in the resolved limit; a coarse time grid only steepens the fall (benchmarks/gitt_dilute.py),
    so the bound 1/2 leaves room without fitting a measured exponent.
    """
    ratio = []
    for p in (0.04, 0.02, 0.01):
        r = point(p, 0.99, 0.05, "kernel", accuracy=DRAFT)
        ratio.append(r["tau_kernel"] / r["tau_enskog"])
    print("tau^K/tau^E at phi = 0.04, 0.02, 0.01:", ratio)
    assert ratio[0] > ratio[1] > ratio[2] > 0 and ratio[2] < 0.5 * ratio[0]


def test_newtonian_at_small_pe():
    # tau^K proportional to Pe and the kernel pressure to Pe^2 when the strain over the decay time is small
    a, b = point(0.2, 0.9, 1e-5, "kernel"), point(0.2, 0.9, 1e-4, "kernel")
    assert b["tau_kernel"] / a["tau_kernel"] == pytest.approx(10, rel=1e-3)
    assert b["pressure_kernel"] / a["pressure_kernel"] == pytest.approx(100, rel=1e-3)



@pytest.mark.parametrize("name", list(CHOICES))
def test_every_switch_branch_runs(name):
    results = []
    for value in CHOICES[name]:
        r = point(0.45, 0.85, 0.01, "full", Switches(**{name: value}), DRAFT)
        assert r["converged"] and np.isfinite(r["mu"]) and r["mu"] > 0
        results.append(r)
    print(name, [(v, round(r["mu"], 5)) for v, r in zip(CHOICES[name], results)])
    if name != "kappa":  # kappa enters only the Bagnold point
        assert results[0]["mu"] != results[1]["mu"]


def test_invalid_switch_and_effect():
    with pytest.raises(ValueError):
        Switches(kappa=2.0)
    with pytest.raises(ValueError):
        point(0.3, 0.85, 0.01, "both")
    with pytest.raises(TypeError):
        granflow.evaluate("gitt", 0.3, 0.85, 0.01, tolerance=1)


def test_evaluate_dataset_and_correlators():
    ds = granflow.evaluate("gitt", [0.05, 0.3], 0.85, [1e-3, 1e-2], keep_correlators=True, preset="draft")
    assert ds.mu.dims == ("phi", "pe") and ds.phi_q.dims == ("phi", "pe", "t", "q")
    assert bool(ds.converged.all()) and set(np.unique(ds.status.values)) <= {"decayed", "converged"}
    for name in ("mu", "tau", "pressure", "tau_kernel", "wall_time"):
        assert ds[name].attrs["units"] and ds[name].attrs["description"]
    assert ds.attrs["switch_kappa"] == 1.0 and ds.attrs["grid_M"] == 100
    np.testing.assert_allclose(ds.phi_q.isel(t=0), 1.0)


def test_a_single_evaluation_names_a_preset_and_overrides_one_knob():
    from granflow.presets import resolve

    ds = granflow.evaluate("gitt", 0.3, 0.85, 0.01, preset="precise", points_per_block=64)
    precise = resolve("precise")
    assert ds.attrs["grid_M"] == precise["grid_m"] and ds.attrs["solver_h0"] == precise["h0"]
    assert ds.attrs["solver_points_per_block"] == 64  # the override wins over the preset
    assert ds.attrs["accuracy_preset"] == "precise+overrides"
    bag = granflow.bagnold("gitt", 0.3, 0.85, effect="enskog", preset="draft")
    assert bag.attrs["pe_max_rtol"] == resolve("draft")["pe_max_rtol"] and bag.attrs["accuracy_preset"] == "draft"
    with pytest.raises(ValueError, match="preset"):
        granflow.evaluate("gitt", 0.3, 0.85, 0.01, preset="fastest")
