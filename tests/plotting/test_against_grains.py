"""The figures against the grains (granflow.plotting.dem): the grade of a validity-map cell, and the map drawn."""

import numpy as np
import xarray as xr

from granflow.dem.agreement import NO_VALUE, OUTSIDE, UNDECIDED, WITHIN, validity_map
from granflow.dem.reference import load
from granflow.plotting.dem import _GRADES, draw_validity_map, validity_grade


def test_grade_of_each_pair_of_verdicts():
    v5 = np.array([WITHIN, UNDECIDED, OUTSIDE, OUTSIDE, OUTSIDE, NO_VALUE])
    v20 = np.array([WITHIN, WITHIN, WITHIN, UNDECIDED, OUTSIDE, NO_VALUE])
    names = [_GRADES[g][0] for g in validity_grade(v5, v20)]
    assert names == ["within 5 %", "within 20 %", "within 20 %", "undecided at 20 % (DEM error)", "beyond 20 %",
                     "no value"]


def test_map_of_the_reference_against_itself():
    """The grains as a model: deviation 0, within 20 % everywhere, within 5 % wherever two DEM standard errors are
    within 5 % of the value and undecided elsewhere (never outside)."""
    ref = load()
    curves = {float(e): {"grains": xr.Dataset({v: ("phi", ref[v].sel(eps=e).values) for v in ("mu", "pe")},
                                              coords={"phi": ref["phi"].values})} for e in ref["eps"].values}
    ds = validity_map(ref, curves)
    simulated = ref["valid"].transpose("eps", "phi").values.astype(bool)   # the finer phi exist at some eps only
    for v in ("mu", "pe"):
        assert np.abs(ds[f"{v}_deviation"]).max() < 1e-12
        within_20 = ds[f"{v}_verdict"].sel(threshold=0.2, model="grains").values
        assert (within_20[simulated] == WITHIN).all()
        precise = (2 * ref[f"{v}_err"] / ref[v] <= 0.05).transpose("eps", "phi").values
        verdict = ds[f"{v}_verdict"].sel(threshold=0.05, model="grains").values
        assert (verdict[simulated] == np.where(precise, WITHIN, UNDECIDED)[simulated]).all()
    fig = draw_validity_map({"data": ds})
    assert len(fig.axes) == 2 * ref.sizes["eps"]
