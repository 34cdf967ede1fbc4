"""The versioned flow curves below the Bagnold point: their contract, their checks, and a short fresh run."""

import numpy as np
import pytest

from granflow.dem.reference import flow_path, load, load_flow


@pytest.fixture(scope="module")
def flow():
    ds = load_flow()
    if ds is None:
        pytest.fail("src/granflow/data/dem_flow_curves.nc is missing: snakemake -j2 dem_flow")
    return ds


def test_flow_file_contract(flow):
    assert flow_path().stat().st_size < 300_000
    assert flow["mu"].dims == ("eps", "phi", "ratio") and flow["ratio"].values.max() == 1.0
    for name in ("pe", "mu", "tau", "pressure", "power_fluidisation", "temperature"):
        assert flow[name].attrs["units"] and flow[name].attrs["long_name"], name
        assert f"{name}_err" in flow, name
    ran = np.isfinite(flow["n_particles"].values)      # the ratio axis is the union of the ratios run per phi
    assert ran.mean() >= 0.6 and not flow["valid"].values[~ran].any()
    assert flow["valid"].values[ran].mean() >= 0.9
    ref = load()
    for eps in flow.eps.values:    # Pe_max and mu_max are the simulated Bagnold values of the reference
        np.testing.assert_allclose(flow["pe_max"].sel(eps=eps), ref["pe"].sel(eps=eps, phi=flow.phi.values))


def test_six_ratios_with_five_percent_mu_errors_on_every_curve(flow):
    """Every (eps, phi) has at least six valid states from its lowest ratio with mu within 5 % up to 1, that lowest
    ratio at most 0.6 (docs/dem.md §13)."""
    from granflow.analysis.grain_flow_tables import lowest_ratio

    for eps in flow.eps.values:
        lowest, count = lowest_ratio(flow.sel(eps=eps))
        assert (lowest <= 0.6 + 1e-9).all() and (count >= 6).all(), (float(eps), lowest, count)


def test_the_energy_balance_closes_with_the_driving(flow):
    """(W + P_D - dE/dt)/(W + P_D) = 1 within three errors in every valid state, two in nine of ten."""
    ok = flow["valid"].values
    z = np.abs(flow["power_balance"].values - 1.0)[ok] / flow["power_balance_err"].values[ok]
    assert (z <= 3.0).all() and (z <= 2.0).mean() >= 0.9


def test_ratio_one_meets_the_bagnold_state(flow):
    """At Pe = Pe_max the driving supplies no net power (3 errors), and mu is the undriven Bagnold mu of the same box
    within 3 errors once the drag bias the driving check measures at that eps (its largest, plus 2 errors) is
    allowed for: two independent measurements of the same effect agree."""
    top = flow.sel(ratio=1.0)
    ok = top["valid"].values
    pd = np.abs(top["power_fluidisation"].values)[ok] / top["power_fluidisation_err"].values[ok]
    assert (pd <= 3.0).all()
    check = flow["check_drag_bias"].sel(check_ratio=1.0)
    for eps in flow.eps.values:
        bias = check.sel(check_eps=eps)
        allowed = float(np.max(np.abs(bias) + 2.0 * flow["check_drag_bias_err"].sel(check_ratio=1.0, check_eps=eps)))
        one = top.sel(eps=eps)
        good = one["valid"].values
        diff = np.abs(one["mu"] - one["mu_max_box"]).values[good]
        err = np.hypot(one["mu_err"], one["mu_max_box_err"]).values[good]
        assert (diff <= 3.0 * err + allowed * one["mu_max_box"].values[good]).all(), (eps, diff, err, allowed)
        assert allowed < 0.15


def test_the_driving_supplies_what_the_shear_does_not(flow):
    """Below the Bagnold point P_D > 0 and falls towards the Bagnold point along every curve (eqPow)."""
    ok = (flow["valid"] & (flow.ratio < 0.8)).values & np.isfinite(flow["power_fluidisation"].values)
    assert (flow["power_fluidisation"].values[ok] > 0).all()
    first, last = flow["power_fluidisation"].isel(ratio=0), flow["power_fluidisation"].sel(ratio=1.0)
    assert (first > last).all()


def test_a_short_fresh_driven_run_agrees_with_the_file(flow):
    """phi = 0.4, eps = 0.85, ratio 0.45, a third of the sampled collisions and another seed: mu and P_D within 3
    combined errors of the shipped state, and the reached Pe within 3 errors or 2 % (Pe ~ T^(-1/2) and the block
    errors of T over a short run are too small: T wanders over the drag time of the file)."""
    pytest.importorskip("lammps")
    from granflow.dem.driven_run import DrivenSettings, driven_protocol, driven_state
    from granflow.dem.protocol import ShearProtocol
    from granflow.dem.shear import run_shear
    from granflow.dem.steady_state import summarise

    phi, eps, ratio = 0.4, 0.85, 0.45
    shipped = flow.sel(eps=eps, phi=phi, ratio=ratio)
    settings = DrivenSettings(damping_collisions=float(flow.attrs["driven_damping_collisions"]),
                              transient_collisions=40.0, sample_collisions=70.0, chunks=100)
    pe, gammadot, driving = driven_state(phi, eps, ratio, load(), settings, seed=991)
    protocol = ShearProtocol(**driven_protocol({"max_extensions": 0, "seed": 2025}, pe, settings))
    fresh = summarise(run_shear(phi, eps, protocol, progress=False, gammadot=gammadot, driving=driving), protocol)
    for name, floor in (("mu", 0.0), ("power_fluidisation", 0.0), ("pe", 0.02)):
        err = float(np.hypot(fresh[f"{name}_err"], shipped[f"{name}_err"]))
        value = float(shipped[name])
        assert abs(fresh[name] - value) < max(3.0 * err, floor * value), (name, fresh[name], value, err)
