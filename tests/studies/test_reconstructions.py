"""The reconstruction study: names resolve to switches, the summary finds maxima and fits mu(I)."""

import numpy as np
import pytest
import xarray as xr

from granflow.analysis.timescale import inertial_number, mu_of_i
from granflow.studies.reconstructions import RECONSTRUCTIONS, markdown_table, reconstruction_switches, study, summary
from granflow.gitt.rheology import Accuracy

#: a coarse wavenumber grid keeps the Bagnold searches of these layout tests to seconds
COARSE = Accuracy.from_options({"preset": "standard", "grid": (40, 1.0)})[0]
from granflow.gitt.switches import Switches


def test_every_reconstruction_is_a_valid_switch_set_and_printed_is_the_default():
    assert reconstruction_switches("printed") == Switches()
    for name, rec in RECONSTRUCTIONS.items():
        s = reconstruction_switches(name, {"kappa": 1.5})
        assert (s.kappa == 1.5 or rec.switches.get("kappa") == s.kappa) and rec.basis
        # every reading differs from printed on the same base, except `consistent` on a base that is already kappa = 3/2
        assert name == "printed" or s != Switches(kappa=1.5) or rec.switches == {"kappa": 1.5}
    with pytest.raises(ValueError):
        reconstruction_switches("nope")


def _synthetic(mu_rows, phi, pe=None, pressure=None):
    mu = np.asarray(mu_rows, float)[:, None, :]
    n = mu.shape[0]
    names = list(RECONSTRUCTIONS)[:n]
    pe = np.full_like(mu, 0.01) if pe is None else np.broadcast_to(pe, mu.shape)
    pressure = np.full_like(mu, 2.0) if pressure is None else np.broadcast_to(pressure, mu.shape)
    dims = ("reconstruction", "eps", "phi")
    return xr.Dataset({"mu": (dims, mu), "pe_max": (dims, pe), "pressure": (dims, pressure),
                       "converged": (dims, np.ones(mu.shape, bool))},
                      coords={"reconstruction": names, "eps": [0.85], "phi": phi})


def test_summary_finds_an_interior_maximum_and_flags_mu_above_one():
    phi = np.linspace(0.05, 0.58, 12)
    s = summary(_synthetic([0.3 + 0.2 * np.exp(-((phi - 0.4) / 0.1) ** 2), 0.2 + 3 * phi], phi))
    first, second = s.isel(reconstruction=0, eps=0), s.isel(reconstruction=1, eps=0)
    assert bool(first.interior_maximum) and abs(float(first.phi_max) - 0.4) < 0.01 and bool(first.mu_below_1)
    assert not bool(second.interior_maximum) and float(second.phi_max) == pytest.approx(0.58) and not bool(second.mu_below_1)


def test_summary_recovers_the_mu_of_i_law_on_the_liquid_branch():
    phi = np.array([0.3, 0.42, 0.46, 0.5, 0.54, 0.58])
    pe = np.array([0.05, 0.02, 0.01, 0.005, 0.0025, 0.00125])
    pressure = 1 + 4 * phi * 2
    inert = inertial_number(pe, phi, pressure)
    mu = mu_of_i(inert, 0.1, 0.6, 0.5 * np.median(inert))
    s = summary(_synthetic([mu], phi, pe, pressure)).isel(reconstruction=0, eps=0)
    assert bool(s.mu_of_i_fit_ok)
    assert float(s.mu1) == pytest.approx(0.1, rel=1e-4) and float(s.mu2) == pytest.approx(0.6, rel=1e-4)


def test_study_layout_on_one_gas_point():
    ds = study(["printed", "pressure_trace"], [0.05], [0.85], COARSE, rtol=1e-3)
    assert ds.mu.dims == ("reconstruction", "eps", "phi") and bool(ds.converged.all())
    assert list(ds.basis.values) == [RECONSTRUCTIONS[n].basis for n in ("printed", "pressure_trace")]
    # a smaller trace factor lowers P^K1, so mu is larger
    mu = ds.mu.isel(eps=0, phi=0)
    assert float(mu.sel(reconstruction="pressure_trace")) > float(mu.sel(reconstruction="printed"))


def test_markdown_table_names_the_maximum():
    phi = np.linspace(0.05, 0.58, 12)
    ds = _synthetic([0.3 + 0.2 * np.exp(-((phi - 0.4) / 0.1) ** 2), 0.2 + 3 * phi], phi)
    text = markdown_table(ds.merge(summary(ds)))
    rows = text.splitlines()
    assert len(rows) == 4 and "interior, phi 0.40" in rows[2] and "none (largest at phi 0.58)" in rows[3]
    assert rows[3].split("|")[-3].strip() == "no"   # mu < 1 fails for the rising curve


def test_two_time_runs_with_its_own_points_per_block():
    from granflow.studies.reconstructions import reconstruction_accuracy

    assert reconstruction_accuracy("two_time", COARSE).solver.points_per_block == 64
    assert reconstruction_accuracy("printed", COARSE) is COARSE
    std = Accuracy.from_options({"preset": "standard"})[0]
    two = reconstruction_accuracy("two_time", std)
    assert two.grid_at(0.58) == std.grid_at(0.58) != std.grid_at(0.3)   # the preset's refined grid
    assert two.preset == "standard" and two.resolution.first_step_fraction == std.resolution.first_step_fraction
    # N = 64 at every phi, also where the preset's adaptive rule would go beyond it (the gas)
    assert [two.solver_at(p, 0.99).points_per_block for p in (0.01, 0.05, 0.3, 0.58)] == [64] * 4


def test_consistent_readings_change_only_the_power_balance():
    """consistent and exact_angles_consistent: kappa = 3/2 (docs/physics.md §4.6) on top of printed and exact_angles."""
    from granflow.studies.reconstructions import reconstruction_switches

    base = {"kappa": 1.0}
    for name, plain in (("consistent", "printed"), ("exact_angles_consistent", "exact_angles")):
        one, other = reconstruction_switches(name, base), reconstruction_switches(plain, base)
        assert one.kappa == 1.5 and other.kappa == 1.0
        assert one.stress_angles == other.stress_angles


# -- the stored readings (versioned file, regenerated by `snakemake -j2 liquid_gas_stored`) ----------------------

def _study_config():
    from pathlib import Path

    from granflow.pipeline.workflow_config import load_config

    repo = Path(__file__).resolve().parents[2]
    return load_config([repo / "config.yaml"], repo / "workflow")["liquid_gas"]


def test_the_stored_readings_are_the_configured_study():
    from granflow.grids import grid_values
    from granflow.studies.reconstructions import load_stored

    cfg, ds = _study_config(), load_stored()
    assert list(ds.reconstruction.values) == cfg["stored"] and set(cfg["stored"]) <= set(cfg["reconstructions"])
    np.testing.assert_allclose(ds.phi.values, grid_values(cfg["phi"]), atol=1e-12)
    np.testing.assert_allclose(ds.eps.values, grid_values(cfg["eps"]), atol=1e-12)
    assert ds.attrs["accuracy_preset"] == "standard" and ds.attrs["accuracy_overrides"] == "{}"
    assert ds.attrs["git_commit"] and bool(ds.converged.all())


def test_the_stored_readings_agree_with_a_fresh_run():
    """One point of every stored reading recomputed from cold at the file's numerics: within the Bagnold search's
    tolerance (the file's points are continued along phi), so a change of the code that moves them fails here."""
    from granflow.studies.reconstructions import load_stored

    ds = load_stored()
    acc = Accuracy.from_options({"preset": "standard"})[0]
    fresh = study(list(ds.reconstruction.values), [0.3], [0.85], acc, rtol=acc.pe_max_rtol)
    stored = ds.sel(eps=0.85, phi=0.3)
    for var in ("pe_max", "mu"):
        np.testing.assert_allclose(fresh[var].isel(eps=0, phi=0).values, stored[var].values, rtol=1e-3, err_msg=var)


def test_the_study_takes_the_stored_readings_only_on_their_grid_and_numerics():
    from granflow.studies.reconstructions import with_stored

    phi = np.linspace(0.05, 0.58, 4)
    computed = _synthetic([0.3 + phi], phi).assign_attrs(accuracy_preset="standard")
    stored = _synthetic([0.3 + phi, 0.2 + phi], phi).isel(reconstruction=[1]).assign_attrs(accuracy_preset="standard")
    names = list(computed.reconstruction.values) + list(stored.reconstruction.values)
    both = with_stored(computed, stored, names)
    assert list(both.reconstruction.values) == names
    np.testing.assert_allclose(both.mu.isel(reconstruction=1, eps=0).values, 0.2 + phi)
    with pytest.raises(ValueError, match="liquid_gas_stored"):
        with_stored(computed, stored.assign_attrs(accuracy_preset="draft"), names)
    with pytest.raises(ValueError, match="phi"):
        with_stored(computed, stored.assign_coords(phi=phi + 0.01), names)
    with pytest.raises(ValueError, match="lack"):
        with_stored(computed, stored, names + ["two_time"])
