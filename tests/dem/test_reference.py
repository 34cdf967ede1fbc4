"""The versioned DEM reference: its contract, and a short fresh simulation agreeing with it within errors."""

import numpy as np
import pytest

from granflow.dem.reference import load, path
from granflow.dem.reference_build import REFERENCE_VARIABLES
from granflow.dem.protocol import ShearProtocol
from granflow.dem.shear import run_shear
from granflow.dem.steady_state import summarise


def test_reference_contract():
    ref = load()
    assert path().stat().st_size < 300_000                       # small enough to version
    assert ref["eps"].values.tolist() == [0.7, 0.85, 0.9, 0.99]
    assert ref["valid"].dtype == bool and ref["n_particles"].dtype.kind == "i"
    for name in REFERENCE_VARIABLES:
        for var in (name, f"{name}_err"):
            assert ref[var].attrs["units"] and ref[var].attrs["long_name"], var
    valid = ref["valid"].values
    simulated = np.isfinite(ref["mu"].values)                  # phi is the union of the eps' grids (finer points)
    assert valid.sum() >= 0.75 * simulated.sum() and not (valid & ~simulated).any()   # most states are usable
    for name in ("mu", "pe", "pressure", "temperature"):
        assert np.isfinite(ref[name].values[valid]).all() and (ref[f"{name}_err"].values[valid] > 0).all()
    assert {"mu_by_box", "mu_inf", "size_converged"} <= set(ref.data_vars)
    assert ref.attrs["regenerate"].startswith("snakemake") and "git_commit" in ref.attrs


def test_a_short_fresh_run_agrees_with_the_reference():
    """phi = 0.3, eps = 0.85 at the production protocol, a third of the sample, against the production-box
    state: mu within 3 combined errors; Pe_max and P within 3 errors or 3 % (the temperature of a 573-sphere
    box drifts by a few per cent over strains longer than a short run, so its block errors are too small)."""
    ref = load().sel(eps=0.85, phi=0.3)
    protocol = ShearProtocol(box=float(ref.attrs.get("protocol_box", 10.0)), kn=float(ref.attrs["protocol_kn"]),
                             transient_strain=4.0, sample_strain=8.0, max_extensions=0, compress_time=5.0,
                             start_temperature=0.6, seed=2024)
    fresh = summarise(run_shear(0.3, 0.85, protocol, progress=False), protocol)
    for name, floor in (("mu", 0.0), ("pe", 0.03), ("pressure", 0.03)):
        value = float(ref[f"{name}_production"] if f"{name}_production" in ref else ref[name])
        err = float(np.hypot(fresh[f"{name}_err"], ref[f"{name}_err_production"] if f"{name}_err_production" in ref
                             else ref[f"{name}_err"]))
        assert abs(fresh[name] - value) < max(3.0 * err, floor * value), (name, fresh[name], value, err)
