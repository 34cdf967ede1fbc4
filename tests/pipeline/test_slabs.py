"""Assembly of phi slabs: combined by phi, correlators padded to the longest time grid, t keeps its units."""

import numpy as np
import xarray as xr

from granflow import io
from granflow.pipeline.slabs import combine_slabs

T_ATTRS = {"units": "sigma sqrt(m/T)", "long_name": "time"}


def _slab(phi, nt):
    t = np.array([1e-5, 2e-5, 4e-5, 8e-5])[:nt]
    data = np.ones((1, nt))
    return xr.Dataset({"phi_q": (("phi", "t"), data, {"units": "1", "long_name": "correlator"})},
                      coords={"phi": ("phi", [phi], {"units": "1", "long_name": "packing fraction"}),
                              "t": ("t", t, T_ATTRS)}, attrs={"title": f"slab {phi}", "effect": "full"})


def test_correlator_slabs_keep_the_units_of_t(tmp_path):
    paths = [io.write_dataset(_slab(0.1, 4), tmp_path / "a.nc"), io.write_dataset(_slab(0.3, 2), tmp_path / "b.nc")]
    ds = combine_slabs(paths)
    assert ds.t.attrs["units"] == T_ATTRS["units"] and ds.t.attrs["long_name"] == "time"
    assert ds.phi.values.tolist() == [0.1, 0.3] and ds.phi.attrs["units"] == "1"
    assert np.isnan(ds.phi_q.sel(phi=0.3).values[2:]).all() and (ds.phi_q.sel(phi=0.1) == 1).all()
    assert ds.attrs["effect"] == "full" and "title" not in ds.attrs and "git_commit" not in ds.attrs
    out = io.write_dataset(ds, tmp_path / "all.nc")
    assert io.read_dataset(out).t.attrs["units"] == T_ATTRS["units"]
