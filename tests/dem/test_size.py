"""The size study: the 1/N extrapolation against an exact law, and the convergence verdict."""

import numpy as np
import pytest
import xarray as xr

from granflow.dem.size import extrapolate_inverse_n, size_study


def test_extrapolation_is_exact_for_the_law():
    n = np.array([500.0, 1700.0, 4000.0])
    q = 0.35 + 12.0 / n
    value, err, slope, chi2 = extrapolate_inverse_n(n, q, np.full(3, 1e-3))
    assert value == pytest.approx(0.35, abs=1e-12) and slope == pytest.approx(12.0, rel=1e-9) and chi2 < 1e-12
    assert err == pytest.approx(np.sqrt(np.linalg.inv(np.array([[3, (1 / n).sum()], [(1 / n).sum(), (1 / n**2).sum()]]) * 1e6)[0, 0]))
    assert np.isnan(extrapolate_inverse_n([500.0], [0.3], [0.01])[0])          # one box: no extrapolation


def _box(box, mu, homogeneous=(True, True)):
    phi = np.array([0.1, 0.4])
    n = np.round(phi * box**3 / (np.pi / 6)).astype(int)
    data = {"mu": mu, "mu_err": [0.002, 0.002], "pe": [0.28, 0.065], "pe_err": [0.002, 0.001],
            "pressure": [1.5, 6.0], "pressure_err": [0.01, 0.02], "temperature": [0.55, 0.54],
            "temperature_err": [0.005, 0.005], "n_particles": n, "homogeneous": list(homogeneous), "steady": [True, True]}
    ds = xr.Dataset({k: (("eps", "phi"), np.asarray(v)[None, :]) for k, v in data.items()},
                    coords={"eps": [0.85], "phi": phi})
    ds.attrs = {"protocol_box": float(box), "protocol_kn": 4e5, "title": "x, eps = 0.85"}
    return ds


def test_size_study_flags_a_size_effect_and_skips_flagged_boxes():
    # phi = 0.1: no size effect; phi = 0.4: mu(L=10) 0.02 above a clean 1/N law (10 errors)
    n10, n20 = (np.round(0.4 * b**3 / (np.pi / 6)) for b in (10, 20))
    law = lambda n: 0.33 + 0.02 * n10 / n  # noqa: E731
    ds = size_study([_box(20, [0.348, law(n20)]), _box(10, [0.348, law(n10)]),
                     _box(15, [0.30, law(np.round(0.4 * 15**3 / (np.pi / 6)))], homogeneous=(False, True))], 10.0)
    assert ds.box.values.tolist() == [10.0, 15.0, 20.0] and ds["box"].attrs["units"] == "sigma"
    assert ds["mu_boxes_used"].values.tolist() == [2, 3]                        # the clustered L = 15 gas box left out
    assert ds["mu_inf"].sel(phi=0.1) == pytest.approx(0.348)
    assert bool(ds["size_converged"].sel(phi=0.1)) and not bool(ds["size_converged"].sel(phi=0.4))
    assert float(ds["mu_size_shift"].sel(phi=0.4)) > 2.0
