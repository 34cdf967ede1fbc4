"""The Bagnold point: power balance at the root, closed-form Enskog branch, budget, API for all models."""

import json
import subprocess
import sys

import numpy as np
import pytest

import granflow
from granflow.gitt.bagnold import bagnold_point, pe_max_enskog
from granflow.gitt.rheology import Accuracy
from granflow.gitt.switches import Switches
from granflow.presets import resolve

DRAFT = Accuracy.from_knobs(resolve("draft"), "draft")   # seconds, not minutes


@pytest.mark.parametrize("effect", ["full", "kernel"])
def test_root_satisfies_the_power_balance(effect):
    r = bagnold_point(0.35, 0.85, effect, accuracy=DRAFT, rtol=1e-6)
    gamma_d = (1 - 0.85**2) / 3
    print(effect, "Pe_max =", r["pe_max"], "solves:", r["n_solves"], "tau Pe / Gamma_d =", r["tau"] * r["pe_max"] / gamma_d)
    assert r["status"] == "converged" and r["n_solves"] <= 12
    assert r["tau"] * r["pe_max"] == pytest.approx(gamma_d, rel=1e-5)


def test_enskog_effect_is_closed_form_and_solves_nothing():
    r = bagnold_point(0.2, 0.9, "enskog")
    assert r["n_solves"] == 0 and r["status"] == "closed_form"
    gamma_d = (1 - 0.81) / 3
    assert r["tau"] * r["pe_max"] == pytest.approx(gamma_d, rel=1e-12)
    assert r["pe_max"] == pytest.approx(float(pe_max_enskog(0.2, 0.1)), rel=1e-12)


def test_kappa_switch_scales_the_enskog_point_exactly():
    a = bagnold_point(0.2, 0.9, "enskog", Switches(kappa=1.0))["pe_max"]
    b = bagnold_point(0.2, 0.9, "enskog", Switches(kappa=1.5))["pe_max"]
    assert b / a == pytest.approx(np.sqrt(1.5), rel=1e-12)


def test_solve_budget_is_reported_and_a_failed_point_holds_no_result():
    r = bagnold_point(0.3, 0.85, "full", accuracy=DRAFT, max_solves=2)
    assert r["status"] == "max_solves" and r["n_solves"] == 2
    for key in ("pe_max", "mu", "tau", "pressure", "tau_kernel", "tau_enskog"):
        assert np.isnan(r[key]), key
    assert r["pressure_0"] > 1          # closed form, kept


def test_failed_points_are_nan_with_their_status_in_the_dataset():
    ds = granflow.bagnold("gitt", [0.2, 0.3], 0.85, max_solves=1, grid="coarse", points_per_block=32)
    assert list(ds.status.values) == ["max_solves", "max_solves"] and not ds.converged.any()
    for name in ("pe_max", "mu", "tau", "pressure"):
        assert ds[name].isnull().all(), name
        assert "NaN where the search failed" in ds[name].attrs["description"]


FAST = dict(grid="coarse", points_per_block=32)


def test_continuation_along_phi_gives_the_cold_results_with_fewer_solves():
    phi = [0.1, 0.2, 0.3, 0.35, 0.4, 0.45]
    warm = granflow.bagnold("gitt", phi, 0.85, pe_max_rtol=1e-5, **FAST)
    cold = granflow.bagnold("gitt", phi, 0.85, pe_max_rtol=1e-5, continuation=False, **FAST)
    print("solves warm", warm.n_solves.values, "cold", cold.n_solves.values)
    assert bool(warm.converged.all()) and bool(cold.converged.all())
    np.testing.assert_allclose(warm.pe_max, cold.pe_max, rtol=2e-5)
    np.testing.assert_allclose(warm.mu, cold.mu, rtol=2e-5)
    assert int(warm.n_solves.sum()) < int(cold.n_solves.sum())
    # once two neighbours are converged: never more solves than a cold start, typically 3 (a point whose
    # last secant step lands just above pe_max_rtol takes one more)
    assert bool((warm.n_solves[2:] <= cold.n_solves[2:]).all())
    assert float(np.median(warm.n_solves[2:])) <= 3


def test_chains_do_not_depend_on_the_scheduler_and_agree_within_tolerance():
    phi = [0.15, 0.3, 0.2, 0.25]
    one = granflow.bagnold("gitt", phi, 0.85, **FAST)
    two = granflow.bagnold("gitt", phi, 0.85, chains=2, **FAST)
    threads = granflow.bagnold("gitt", phi, 0.85, chains=2, scheduler="threads", num_workers=2, **FAST)
    np.testing.assert_array_equal(two.pe_max, threads.pe_max)
    np.testing.assert_array_equal(two.mu, threads.mu)
    np.testing.assert_allclose(one.pe_max, two.pe_max, rtol=2e-4)
    with pytest.raises(ValueError, match="chains"):
        granflow.bagnold("gitt", phi, 0.85, chains=0, **FAST)


def test_a_near_elastic_glass_is_bracketed_and_its_pe_max_scales_with_one_minus_eps2():
    # phi = 0.55 is above the glass transition: the stress tends to a yield stress tau_y as Pe -> 0, so
    # tau_y Pe_max = kappa Gamma_d makes Pe_max proportional to 1 - eps^2 (not to its square root) as d -> 0
    a = bagnold_point(0.55, 1 - 1e-6, "full", accuracy=DRAFT, d=1e-6)
    b = bagnold_point(0.55, 1 - 1e-9, "full", accuracy=DRAFT, d=1e-9)
    print("Pe_max", a["pe_max"], b["pe_max"], "solves", a["n_solves"], b["n_solves"])
    assert a["status"] == b["status"] == "converged"
    ratio = b["pe_max"] / a["pe_max"] / ((1e-9 * (2 - 1e-9)) / (1e-6 * (2 - 1e-6)))
    assert ratio == pytest.approx(1.0, rel=2e-3)


def test_bagnold_api_gas_models_match_their_own_definitions():
    see = granflow.bagnold("sheared_enskog", [0.1, 0.3], 0.85)
    ev = granflow.evaluate("sheared_enskog", [0.1, 0.3], 0.85)
    np.testing.assert_allclose(see.pe_max, 0.8 * ev.a_star)
    imm = granflow.bagnold("maxwell", 0.3, 0.85)
    bgk = granflow.bagnold("bgk", 0.3, 0.85)
    assert float(imm.pe_max) == pytest.approx(float(bgk.pe_max), rel=1e-12)
    lun = granflow.bagnold("dilute_elastic", 0.2, 0.85)
    assert bool(lun.converged) and float(lun.pe_max) > 0


def test_bagnold_api_gitt_dataset():
    ds = granflow.bagnold("gitt", [0.1, 0.3], 0.85, effect="full", preset="draft")
    assert ds.pe_max.dims == ("phi",) and bool(ds.converged.all())
    for name in ("pe_max", "mu", "tau", "pressure", "n_solves", "wall_time"):
        assert ds[name].attrs["units"] and ds[name].attrs["description"]


def test_cli_bagnold_json():
    out = subprocess.run([sys.executable, "-m", "granflow", "bagnold", "gitt", "--phi", "0.3", "--eps", "0.85",
                          "--effect", "enskog", "--json"], capture_output=True, text=True, check=True)
    record = json.loads(out.stdout)
    assert record["status"] == "closed_form" and record["n_solves"] == 0
    assert record["pe_max"] == pytest.approx(float(pe_max_enskog(0.3, 0.15)), rel=1e-12)


def test_counts_are_stored_as_integers(tmp_path):
    """n_solves, blocks and iterations are counts: int64 in memory and in the netCDF file."""
    from granflow import io

    tiny = {"preset": "draft", "grid": (20, 2.0), "points_per_block": 16}
    bag = granflow.bagnold("gitt", [0.3], 0.85, **tiny)
    fixed = granflow.evaluate("gitt", [0.3], 0.85, [1e-3], **tiny)
    gas = granflow.bagnold("sheared_enskog", [0.3], 0.85)
    for ds, names in ((bag, ("n_solves", "blocks")), (fixed, ("blocks", "iterations", "max_iterations")),
                      (gas, ("n_solves",))):
        back = io.read_dataset(io.write_dataset(ds, tmp_path / "counts.nc"))
        for name in names:
            assert ds[name].dtype == back[name].dtype == np.int64, name
    assert int(bag.n_solves.squeeze()) >= 2 and int(fixed.iterations.squeeze()) > 0


def test_the_cheap_predictor_starts_the_search_and_changes_nothing_beyond_the_tolerance():
    from granflow.gitt.bagnold import bagnold_chain
    from granflow.gitt.rheology import Accuracy
    from granflow.mct.timedoubling import SolverSettings

    fine = Accuracy(grid="coarse", solver=SolverSettings(points_per_block=64, h0=1e-6, decay_threshold=1e-6))
    cheap = Accuracy(grid=(25, 1.6), solver=SolverSettings(points_per_block=16, h0=1e-6, decay_threshold=1e-4))
    phi = [0.2, 0.3, 0.4, 0.45]
    warm = bagnold_chain(phi, 0.85, accuracy=fine, rtol=1e-5, predictor=cheap)
    cold = bagnold_chain(phi, 0.85, accuracy=fine, rtol=1e-5, continuation=False)
    print("fine solves", [r["n_solves"] for r in warm], "predictor", [r["n_predictor_solves"] for r in warm],
          "cold", [r["n_solves"] for r in cold])
    assert all(r["status"] == "converged" for r in warm + cold)
    assert all(r["n_predictor_solves"] > 0 for r in warm)
    for w, c in zip(warm, cold):
        assert w["pe_max"] == pytest.approx(c["pe_max"], rel=2e-5) and w["mu"] == pytest.approx(c["mu"], rel=2e-5)
    assert sum(r["n_solves"] for r in warm) < sum(r["n_solves"] for r in cold)
