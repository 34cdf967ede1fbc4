"""The stress split at the simulated states: parts add up, the theories meet where they must (granflow.studies.stress_split)."""

import numpy as np
import pytest

from granflow.dem.reference import load
from granflow.studies.stress_split import gitt_pe, stress_split


def test_the_grains_parts_add_up_to_the_total():
    """kinetic + contact = total for tau and P at every valid state of the reference, within two standard errors.
    The parts are those of the production box, so the total is too (at the size study's eps the reference's P is
    the 1/N extrapolation; ``pressure_production`` keeps the box's)."""
    ref = load()
    ok = ref["valid"].values.astype(bool)
    for q in ("tau", "pressure"):
        total = ref[f"{q}_production"] if f"{q}_production" in ref else ref[q]
        parts = ref[f"{q}_kinetic"] + ref[f"{q}_contact"]
        err = np.hypot(ref[f"{q}_kinetic_err"], ref[f"{q}_contact_err"])
        assert (np.abs(parts - total).values[ok] <= 2.0 * err.values[ok] + 1e-9 * np.abs(total.values[ok])).all()
    assert ref["pressure_kinetic"].values[ok] == pytest.approx(1.0, abs=0.05)   # P_k = n T: the definition of T


def test_same_shear_rate_and_temperature():
    """Pe_GITT chi_GITT = Pe_DEM chi_CS (omega_c = 24 phi chi sqrt(T/pi)); with chi_CS itself, Pe is unchanged."""
    assert gitt_pe(0.4, 0.065, "carnahan_starling") == pytest.approx(0.065)
    assert float(gitt_pe(0.58, 1.0)) == pytest.approx(1.0, abs=5e-3)


def test_split_of_one_dilute_state():
    """One state (eps = 0.85, phi = 0.05): GITT's parts add up, its Enskog stress is sheared Enskog's first order
    a* (tau^(1)_k + tau^(1)_c) at the same shear rate, and sheared Enskog is within 20 % of the grains there."""
    ref = load().isel(eps=[1], phi=[0])
    ds = stress_split(ref, ["printed"]).isel(eps=0, phi=0, reading=0)
    assert bool(ds["gitt_converged"])
    assert float(ds["gitt_tau"]) == pytest.approx(float(ds["gitt_tau_enskog"] + ds["gitt_tau_kernel"]))
    assert float(ds["gitt_pressure"]) == pytest.approx(float(ds["gitt_pressure_0"] + ds["gitt_pressure_kernel"]))
    assert float(ds["see_tau"]) == pytest.approx(float(ds["see_tau_kinetic"] + ds["see_tau_collisional"]))
    from granflow.kinetic.sheared_enskog import coefficients

    c = coefficients(0.05)
    a_star = 1.25 * float(ds["gitt_pe"])
    assert float(ds["gitt_tau_enskog"]) == pytest.approx(a_star * float(c.tau1), rel=1e-9)
    assert float(ds["see_tau"]) == pytest.approx(float(ds["dem_tau"]), rel=0.2)
