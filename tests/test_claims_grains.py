"""The claims table's simulated-grains column on a synthetic reference with known extrema."""

import numpy as np
import xarray as xr

from granflow.claims_grains import judge_with_grains
from granflow.claims_summary import markdown, summarise


def _reference(mu_085, mu_099=None):
    phi = np.array([0.05, 0.1, 0.2, 0.3, 0.4, 0.45, 0.5, 0.55, 0.58])
    mu_099 = mu_085 if mu_099 is None else mu_099
    eps = [0.85, 0.9, 0.99]
    mu = np.array([mu_085, mu_085, mu_099])
    pe = np.tile(0.33 * np.exp(-5.0 * phi), (3, 1))
    ones = np.ones_like(mu, dtype=bool)
    return xr.Dataset({"mu": (("eps", "phi"), mu), "mu_err": (("eps", "phi"), np.full_like(mu, 0.001)),
                       "pe": (("eps", "phi"), pe), "pe_err": (("eps", "phi"), 0.001 * pe),
                       "valid": (("eps", "phi"), ones)}, coords={"eps": eps, "phi": phi})


def _table(keys, settings=None):
    n = len(keys)
    settings = settings or ["-"] * n
    cols = {"key": keys, "source": ["figMu85"] * n, "statement": [f"s {k}" for k in keys], "convention": ["-"] * n,
            "setting": settings, "value": [0.0] * n, "result": ["FAIL"] * n, "detail": [""] * n}
    return xr.Dataset({k: ("claim", np.array(v, dtype=float if k == "value" else str)) for k, v in cols.items()})


MAX_040 = [0.35, 0.34, 0.33, 0.34, 0.35, 0.348, 0.344, 0.333, 0.305]     # min near 0.2, max near 0.4, falling


def test_extrema_and_falling_branch_are_judged():
    table = judge_with_grains(_table(["gitt_mu_max_085", "lun_minimum", "see_rises", "gitt_pe_decreasing", "de_vs_see"]),
                              _reference(MAX_040), {})
    assert table["dem_result"].values.tolist() == ["PASS", "PASS", "PASS", "PASS", "-"]
    assert abs(float(table["dem_value"][0]) - 0.40) < 0.05
    monotonic = judge_with_grains(_table(["gitt_mu_max_085"]), _reference(list(np.linspace(0.3, 0.5, 9))), {})
    assert monotonic["dem_result"].values.tolist() == ["FAIL"]


def test_enskog_point_uses_the_rows_kappa():
    from granflow.gitt.bagnold import pe_max_enskog

    ref = _reference(MAX_040)
    ref["pe"][2, 0] = float(pe_max_enskog(0.05, 0.01, 1.5))
    table = judge_with_grains(_table(["gitt_enskog_meets_full"] * 2, ["kappa=1.0", "kappa=1.5"]), ref, {})
    assert table["dem_result"].values.tolist() == ["FAIL", "PASS"]
    assert float(table["dem_value"][1]) == 1.0 or abs(float(table["dem_value"][1]) - 1.0) < 1e-12


def test_summary_shows_both_columns():
    table = judge_with_grains(_table(["gitt_mu_max_085", "de_vs_see"]), _reference(MAX_040), {})
    rows = [{n: str(table[n].values[i]) for n in table.data_vars} for i in range(2)]
    text = markdown(summarise(rows))
    assert "| verdict (theory) | simulated grains |" in text
    assert "| **fails** | holds |" in text and text.rstrip().endswith("| **fails** | - |")
    assert "The simulated grains (docs/dem.md) judge 1: 1 hold and 0 fail" in text


def test_master_curve_statements_are_judged_on_the_simulated_flow_curves():
    """Synthetic simulated curves on one master law: they collapse (PASS) and mu rises; with a statistical floor
    above the threshold the collapse gets no verdict, and a curve off the law fails."""
    from granflow.analysis.grain_master_curve import grain_master_curve
    from granflow.dem.flow_curve import flow_reference

    from synthetic_flow import curves

    flow = flow_reference([curves(0.85)])
    keys = ["master_collapse_085", "mu_increasing_085"]
    good = judge_with_grains(_table(keys), _reference(MAX_040), {"grain_master": {0.85: grain_master_curve(0.85, flow=flow)}})
    assert good["dem_result"].values.tolist() == ["PASS", "PASS"]
    noisy = flow.copy(deep=True)
    noisy["mu_err"] = noisy["mu"] * 0.2
    table = judge_with_grains(_table(keys), _reference(MAX_040), {"grain_master": {0.85: grain_master_curve(0.85, flow=noisy)}})
    assert table["dem_result"].values.tolist()[0] == "-"
    off = flow.copy(deep=True)
    off["mu"].loc[{"phi": 0.3, "ratio": 0.3}] = off["mu"].sel(phi=0.3, ratio=0.3) * 1.5
    bad = judge_with_grains(_table(keys), _reference(MAX_040), {"grain_master": {0.85: grain_master_curve(0.85, flow=off)}})
    assert bad["dem_result"].values.tolist()[0] == "FAIL"
    assert judge_with_grains(_table(keys), _reference(MAX_040), {})["dem_result"].values.tolist() == ["-", "-"]


def test_a_flat_top_across_the_window_edge_gives_no_verdict():
    """mu within its errors (0.001) from phi = 0.4 to 0.5: the maximum can be inside 0.40 +- 0.05 or above it.
    A sharp top at 0.5 fails; a sharp top at 0.4 (MAX_040) holds."""
    flat = [0.35, 0.34, 0.33, 0.34, 0.3470, 0.3475, 0.3472, 0.333, 0.305]
    sharp = [0.35, 0.34, 0.33, 0.34, 0.342, 0.345, 0.350, 0.333, 0.305]
    results = [str(judge_with_grains(_table(["gitt_mu_max_085"]), _reference(mu), {})["dem_result"].values[0])
               for mu in (flat, sharp, MAX_040)]
    assert results == ["-", "FAIL", "PASS"]
