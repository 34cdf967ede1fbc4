"""A tiny real LAMMPS run (~100 spheres): steady power balance and the netCDF contract."""

import numpy as np
import pytest

from granflow.dem.protocol import ShearProtocol, ShearRun
from granflow.dem.shear import run_shear
from granflow.dem.steady_state import MEASURED, assemble_states, state_dataset, summarise
from granflow.io import read_dataset, write_dataset

PROTOCOL = ShearProtocol(box=5.5, transient_strain=6.0, sample_strain=14.0, chunk_strain=0.05, seed=7)


@pytest.fixture(scope="module")
def tiny():
    run = run_shear(0.3, 0.7, PROTOCOL, progress=False)
    return run, summarise(run, PROTOCOL)


def test_shear_heating_balances_dissipation(tiny):
    run, s = tiny
    assert run.n == round(0.3 * 5.5**3 / (np.pi / 6)) and s["steady"]
    # the energy balance of the discrete dynamics closes tightly; the dashpot estimators within their noise
    assert abs(s["power_balance"] - 1.0) < 3.0 * s["power_balance_err"]
    assert s["power_balance_err"] < 0.03
    for name in ("power_balance_dashpot", "power_balance_snapshot"):
        assert abs(s[name] - 1.0) < max(3.0 * s[f"{name}_err"], 0.05) and s[f"{name}_err"] < 0.1
    assert 0.0 < s["overlap_max"] < 0.05 and s["relaxation_strain"] > 0 and s["ranks"] == 1


def test_steady_state_is_a_sheared_fluid(tiny):
    _, s = tiny
    assert 0.0 < s["mu"] < 1.0 and s["mu_err"] < 0.1 * s["mu"]
    assert s["pressure_kinetic"] == pytest.approx(1.0, rel=1e-9)          # kinetic trace = 3 n T
    assert s["tau"] == pytest.approx(s["tau_kinetic"] + s["tau_contact"], rel=1e-9)
    assert s["mu"] == pytest.approx(s["tau"] / s["pressure"], rel=0.05)    # block mean of ratios


def test_netcdf_contract(tiny, tmp_path):
    run, s = tiny
    ds = state_dataset(s, 0.3, 0.7, {"lammps_version": "x", **PROTOCOL.as_attrs()}, run)
    path = write_dataset(ds, tmp_path / "state.nc", config={"phi": 0.3})
    back = read_dataset(path)
    assert back.sizes == {"eps": 1, "phi": 1, "strain": run.strain.size, "component": 6, "bin": PROTOCOL.bins}
    assert back["series_temperature"].attrs["units"] and back["strain"].attrs["units"] == "1"
    again = ShearRun.from_dataset(back, prefix="series_")
    assert summarise(again, PROTOCOL)["mu"] == s["mu"]                       # the analysis can be redone
    for name in MEASURED:
        assert back[name].attrs["units"] and back[name].attrs["long_name"]
        assert np.isfinite(back[name]).all() and np.isfinite(back[f"{name}_err"]).all()
    assert back["homogeneous"].dtype == bool and back["n_particles"].dtype.kind == "i"
    assert back.attrs["protocol_kn"] == PROTOCOL.kn and "git_commit" in back.attrs
    other = state_dataset(s, 0.2, 0.7, {"lammps_version": "x", **PROTOCOL.as_attrs()})
    both = assemble_states([other, back])
    assert both.phi.values.tolist() == [0.2, 0.3] and "strain" not in both.dims and "run_n" not in both.attrs
    with pytest.raises(ValueError, match="lammps_version"):
        assemble_states([back, state_dataset(s, 0.2, 0.7, {"lammps_version": "y", **PROTOCOL.as_attrs()})])


def test_sampled_strain_knob_truncates_the_analysis(tiny, tmp_path):
    """The sampled-strain knob reanalyses the first part of the run: less strain, a larger error, less time."""
    from granflow.dem.knobs import truncated_sample

    run, s = tiny
    state = state_dataset(s, 0.3, 0.7, {"lammps_version": "x", **PROTOCOL.as_attrs()}, run)
    half = truncated_sample(state, 0.5)
    whole = truncated_sample(state, 1.0)
    assert whole["mu"] == pytest.approx(s["mu"]) and whole["wall_time"] == pytest.approx(run.wall_time)
    assert half["sampled_strain"] < whole["sampled_strain"] and half["wall_time"] < whole["wall_time"]


def test_decomposition_settings_change_no_force():
    """Newton off and the smaller skin of a multi-rank run give the same forces and contact virial."""
    from granflow.dem.contact import HookeanContact
    from granflow.dem.engine import open_lammps
    from granflow.dem.shear import _gather, _setup, decomposition_settings

    protocol = ShearProtocol(box=6.0)
    contact = HookeanContact(0.85, protocol.kn)
    dt = contact.contact_time / protocol.steps_per_contact
    results = []
    for settings in (decomposition_settings(1), decomposition_settings(2)):
        lmp = open_lammps()
        n = _setup(lmp, 0.3, contact, protocol, dt, settings=settings)   # inserted at phi = 0.3: no dynamics yet
        # the same affine squeeze in both instances overlaps the closest pairs
        lmp.commands_string("change_box all x scale 0.9 y scale 0.9 z scale 0.9 remap\n"
                            "compute pcon all pressure NULL virial\nthermo_style custom step c_pcon\nrun 0")
        results.append((_gather(lmp, "f", n), lmp.extract_compute("pcon", 0, 0)))
        lmp.close()
    (f1, p1), (f2, p2) = results
    assert decomposition_settings(1) != decomposition_settings(2)
    assert np.abs(f1).max() > 1.0                      # contacts are loaded
    np.testing.assert_allclose(f2, f1, rtol=0, atol=1e-9 * np.abs(f1).max())
    assert p2 == pytest.approx(p1, rel=1e-12)


def test_lammps_runs_one_openmp_thread_per_rank(monkeypatch):
    """Snakemake sets OMP_NUM_THREADS to a job's threads (its MPI ranks): LAMMPS must not take them as threads."""
    from granflow.dem.engine import open_lammps

    monkeypatch.setenv("OMP_NUM_THREADS", "2")
    lmp = open_lammps()
    try:
        assert lmp.extract_setting("nthreads") == 1
    finally:
        lmp.close()
