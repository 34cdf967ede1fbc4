"""Friction curves below the Bagnold point."""

import numpy as np
import pytest

from granflow.gitt.bagnold import bagnold_point
from granflow.gitt.flowcurve import flow_curves
from granflow.gitt.rheology import Accuracy
from granflow.presets import resolve

DRAFT = Accuracy.from_knobs(resolve("draft"), "draft")   # seconds, not minutes


def test_flow_curve_ends_at_the_bagnold_point_with_nonnegative_fluidisation_power():
    ds = flow_curves([0.1, 0.4], 0.9, np.logspace(-3, 0, 4), accuracy=DRAFT)
    assert ds.mu.dims == ("phi", "ratio") and bool(ds.converged.all()) and bool(ds.bagnold_converged.all())
    gamma_d = (1 - 0.81) / 3
    # P_D = kappa Gamma_d - tau Pe: positive below Pe_max, zero (within the root tolerance) at Pe_max
    assert float(ds.power_fluidisation.isel(ratio=slice(0, -1)).min()) > 0
    np.testing.assert_allclose(ds.power_fluidisation.isel(ratio=-1), 0, atol=1e-3 * gamma_d)
    b = bagnold_point(0.4, 0.9, accuracy=DRAFT)   # alone, where the flow curves continue the search from phi = 0.1
    assert float(ds.mu_max.sel(phi=0.4)) == pytest.approx(b["mu"], rel=1e-4)
    np.testing.assert_allclose(ds.mu.isel(ratio=-1), ds.mu_max, rtol=1e-12)
    # monotone: mu grows with Pe below the Bagnold point (paper: mu(Pe/Pe_max) is increasing)
    assert bool((ds.mu.diff("ratio") > 0).all())


def test_flow_curve_files_keep_coordinate_attributes_status_and_reduction(tmp_path):
    """phi and ratio carry units/long_name through the slab file and the assembly (the status variable is
    built without xr.where, which dropped them); tau and P name their reduction."""
    from granflow import io
    from granflow.pipeline.slabs import combine_slabs

    tiny = Accuracy.from_knobs(resolve("draft", {"grid": (20, 2.0), "points_per_block": 16}), "draft")
    slabs = [io.write_dataset(flow_curves([p], 0.85, [0.1, 1.0], accuracy=tiny), tmp_path / f"s{i}.nc")
             for i, p in enumerate((0.2, 0.3))]
    ds = io.read_dataset(io.write_dataset(combine_slabs(slabs), tmp_path / "all.nc"))
    for name in ("phi", "ratio", "eps"):
        assert ds[name].attrs["units"] == "1" and ds[name].attrs["long_name"], name
    assert set(ds.status.values.ravel()) <= {"converged", "failed"} and ds.status.dims == ("phi", "ratio")
    assert ds.tau.attrs["reduction"] == ds.pressure.attrs["reduction"] == "nT"
    assert ds.attrs["accuracy_preset"] == "draft+overrides"
