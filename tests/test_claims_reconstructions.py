"""Claims rows of the reconstruction study: one row per reconstruction, PASS only for a maximum near 0.40."""

import numpy as np
import xarray as xr

from granflow.claims import claims_table, reconstruction_claims
from granflow.studies.reconstructions import summary


def _study(tmp_path):
    phi = np.linspace(0.05, 0.58, 12)
    peaked = 0.3 + 0.2 * np.exp(-((phi - 0.41) / 0.08) ** 2)
    rising = 0.3 + 3 * phi**3
    mu = np.array([[rising, rising], [peaked, peaked]])
    dims = ("reconstruction", "eps", "phi")
    ds = xr.Dataset({"mu": (dims, mu), "pe_max": (dims, np.full(mu.shape, 0.01)),
                     "pressure": (dims, np.full(mu.shape, 2.0)), "converged": (dims, np.ones(mu.shape, bool))},
                    coords={"reconstruction": ["printed", "gamma_c_kernel_0.1"], "eps": [0.85, 0.99], "phi": phi})
    path = tmp_path / "reconstructions.nc"
    ds.merge(summary(ds)).to_netcdf(path)
    return path


def test_one_row_per_reconstruction_with_its_setting(tmp_path):
    table = claims_table({"reconstructions": str(_study(tmp_path))},
                         reconstruction_claims(["printed", "gamma_c_kernel_0.1"]))
    assert list(table.result.values) == ["FAIL", "PASS"]
    assert list(table.setting.values) == ["reconstruction=printed", "reconstruction=gamma_c_kernel_0.1, gamma_c_kernel=0.1"]
    assert abs(float(table.value.values[1]) - 0.41) < 0.01 and "interior: True" in str(table.detail.values[1])
