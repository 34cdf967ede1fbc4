"""The random driving below the Bagnold point: its closed forms and its LAMMPS fix."""

import math

import pytest

from granflow.dem.driving import (FIX_ID, LangevinDriving, bath_temperature, driven_shear_rate, langevin_driving,
                                  mean_power)
from granflow.mct.dynamics import collision_frequency


def test_ratio_one_is_the_bagnold_state():
    """At Pe = Pe_max the shear heating balances the dissipation: the bath is at the temperature it holds."""
    assert bath_temperature(1.0, 0.1, 1.3, 50.0) == 1.0
    assert bath_temperature(1.0, 0.1, 1.3, 50.0, temperature=0.7) == pytest.approx(0.7)


def test_bath_temperature_closes_the_power_balance():
    """The mean Langevin power 3 n (T_b - T)/tau_L equals the estimated deficit n T omega_c tau_B Pe_max (1 - r^2),
    written independently here from the two powers."""
    phi, ratio, pe_max, tau_b, c, temperature = 0.3, 0.4, 0.117, 1.3, 50.0, 1.2
    driving = langevin_driving(phi, ratio, pe_max, tau_b, c, temperature=temperature)
    omega = collision_frequency(phi) * math.sqrt(temperature)
    assert driving.damping_time == pytest.approx(c / omega)
    n, volume = 573, 1000.0
    supplied = mean_power(driving, n, volume, temperature)
    deficit = (n / volume) * temperature * omega * tau_b * pe_max * (1.0 - ratio**2)
    assert supplied == pytest.approx(deficit, rel=1e-12)


def test_shear_rate_gives_the_peclet_number():
    phi, ratio, pe_max, temperature = 0.2, 0.6, 0.19, 1.7
    gammadot = driven_shear_rate(phi, ratio, pe_max, temperature)
    assert gammadot / (collision_frequency(phi) * math.sqrt(temperature)) == pytest.approx(ratio * pe_max)


def test_driving_commands_damp_only_the_peculiar_velocities():
    text = LangevinDriving(2.5, 3.0, seed=11).commands("tpec")
    assert f"fix {FIX_ID} all langevin 2.5 2.5 3.0 11 zero yes tally yes" in text
    assert f"fix_modify {FIX_ID} temp tpec" in text and f"f_{FIX_ID}" in text
    with pytest.raises(ValueError):
        LangevinDriving(0.0, 1.0)


def test_a_driven_run_measures_the_power_the_driving_supplies():
    """A short driven LAMMPS run: the driving's own tally agrees with the mean Langevin power at the measured T,
    the energy balance closes with it, and the state sits below the Bagnold point (P_D > 0)."""
    pytest.importorskip("lammps")
    from granflow.dem.protocol import ShearProtocol
    from granflow.dem.shear import run_shear
    from granflow.dem.steady_state import summarise

    phi, eps = 0.3, 0.85
    driving = langevin_driving(phi, 0.5, 0.117, 1.3, 20.0)
    pe = 0.5 * 0.117
    protocol = ShearProtocol(transient_strain=10 * pe, sample_strain=30 * pe, chunk_strain=30 * pe / 100,
                             max_extensions=0, start_temperature=1.0, seed=77)
    run = run_shear(phi, eps, protocol, progress=False, gammadot=driven_shear_rate(phi, 0.5, 0.117), driving=driving)
    out = summarise(run, protocol)
    density = run.n / run.volume
    expected = mean_power(driving, run.n, run.volume, out["temperature"]) / (
        density * out["temperature"] * collision_frequency(phi) * math.sqrt(out["temperature"]))
    assert out["power_fluidisation"] > 5 * out["power_fluidisation_err"]
    assert out["power_fluidisation"] == pytest.approx(expected, abs=3 * out["power_fluidisation_err"] + 0.03 * expected)
    assert abs(out["power_balance"] - 1.0) < 3 * out["power_balance_err"] + 0.01
    assert run.power_driving.shape == run.temperature.shape
