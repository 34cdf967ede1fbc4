"""The DEM study's paths and protocol options, and the comparison figure on synthetic data."""

import numpy as np
import pytest
import xarray as xr
from matplotlib.figure import Figure

from granflow.dem import study
from granflow.dem.comparison import comparison_table
from granflow.dem.protocol import ShearProtocol
from granflow.plotting.figure import resolve_draw

DEM = {"eps": [0.85, 0.99], "phi": [0.05, 0.3, 0.58], "box": 10, "protocol": {"kn": 1.0e5, "sample_strain": 24.0},
       "by_eps": {0.99: {"transient_strain": 14.0}},
       "size_study": {"eps": 0.85, "boxes": [10, 20], "by_box": {20: {"sample_strain": 10.0}}},
       "knobs": {"eps": 0.85, "phi": [0.3], "variants": {"kn2": {"kn_factor": 2.0}, "spc100": {"steps_per_contact": 100}}},
       "mpi_min_particles": 3000}


def test_paths_and_options():
    assert study.state_paths(DEM, 0.85) == [f"results/dem/states/L10/eps0.85_phi{p:g}.nc" for p in DEM["phi"]]
    assert study.state_path(10, 0.85, 0.58, "kn2") == "results/dem/states/L10/eps0.85_phi0.58_kn2.nc"
    assert study.study_paths(DEM) == ["results/dem/L10/bagnold_eps0.85.nc", "results/dem/stiffness_eps0.85.nc",
                                      "results/dem/L10/bagnold_eps0.99.nc", "results/dem/stiffness_eps0.99.nc"]
    assert study.size_study_paths(DEM) == ["results/dem/size_eps0.85.nc"]
    assert study.protocol_options(DEM, 0.85, variant="kn2") == {"kn": 2.0e5, "sample_strain": 24.0, "box": 10.0}
    assert study.protocol_options(DEM, 0.99)["transient_strain"] == 14.0          # eps override
    assert study.protocol_options(DEM, 0.85, 20)["sample_strain"] == 10.0         # box override
    assert study.protocol_options(DEM, 0.85, variant="spc100")["steps_per_contact"] == 100
    assert study.knob_states(DEM) == [(0.85, 0.3, "kn2"), (0.85, 0.3, "spc100")]
    for eps in DEM["eps"]:
        ShearProtocol(**study.protocol_options(DEM, eps, 20, "spc100"))      # every option is a protocol field
    with pytest.raises(ValueError, match="unknown DEM protocol variant 'dt3'"):
        study.protocol_options(DEM, 0.85, variant="dt3")


def test_ranks_follow_the_particle_count():
    assert study.ranks(DEM, 0.05, 20) == 1                 # 764 spheres
    assert study.ranks(DEM, 0.3, 20) == 2                  # 4584 spheres
    assert study.ranks({**DEM, "ranks": 4}, 0.58, 20) == 4


def test_figure_draws_points_and_curves():
    phi = np.array([0.05, 0.3, 0.58])
    n = phi.size
    fields = {"mu": [0.33, 0.36, 0.2], "mu_err": [0.01] * n, "pe": [0.3, 0.1, 0.02], "pe_err": [0.001] * n,
              "homogeneous": [True, True, False], "steady": [True] * n}
    dem = xr.Dataset({k: (("eps", "phi"), np.asarray(v)[None, :]) for k, v in fields.items()},
                     coords={"eps": [0.85], "phi": phi})
    fine = np.linspace(0.01, 0.6, 50)
    curve = xr.Dataset({"mu": ("phi", 0.3 + 0 * fine), "pe": ("phi", 0.01 / fine)}, coords={"phi": fine})
    table = comparison_table(dem, {"sheared_enskog (consistent)": curve})
    comparison = xr.merge([curve.expand_dims(model=["sheared_enskog (consistent)"]), table])
    fig = resolve_draw("dem.vs_models")({"dem": dem, "comparison": comparison})
    assert isinstance(fig, Figure)
    left = fig.axes[0]
    assert len(left.lines) >= 1 and len(left.containers) == 2     # model curve; good and flagged DEM points
