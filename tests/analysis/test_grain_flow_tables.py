"""The generated tables of the simulated flow curves."""

import numpy as np
import pytest

from granflow.analysis.grain_flow_tables import MARKERS, bagnold_match, lowest_ratio, markdown, write
from granflow.dem.flow_curve import flow_reference

from synthetic_flow import curves, curves_with_extra


def test_lowest_ratio_is_where_every_state_up_to_one_has_five_percent():
    one = flow_reference([curves(0.85)]).sel(eps=0.85)
    low, count = lowest_ratio(one)
    assert low.tolist() == [0.3, 0.3] and count.tolist() == [4, 4]     # 1 % errors everywhere
    one["mu_err"][0, 1] = 0.2 * float(one["mu"][0, 1])           # phi 0.1, ratio 0.5 too noisy
    one["valid"][1, 3] = False                                  # phi 0.3, ratio 1 flagged
    low, count = lowest_ratio(one)
    assert low[0] == 0.7 and count[0] == 2 and np.isnan(low[1]) and count[1] == 0


def test_lowest_ratio_skips_a_ratio_not_run_at_that_phi():
    """The union ratio axis (an extra ratio at phi 0.1 only): phi 0.3 has no state at 0.6, which neither ends its
    run of valid states nor counts; a flagged state that ran does end it."""
    one = flow_reference([curves_with_extra(0.85)]).sel(eps=0.85)
    low, count = lowest_ratio(one)
    assert low.tolist() == [0.3, 0.3] and count.tolist() == [5, 4]
    one["valid"].loc[{"phi": 0.1, "ratio": 0.6}] = False
    low, count = lowest_ratio(one)
    assert low.tolist() == [0.7, 0.3] and count.tolist() == [2, 4]
    assert "phi 0.1: 0.7 (2), phi 0.3: 0.3 (4)" in markdown(one.expand_dims("eps"))


def test_ratio_one_match_and_markdown(tmp_path):
    flow = flow_reference([curves(0.85)])
    match = bagnold_match(flow.sel(eps=0.85))
    assert [round(m[0], 3) for m in match] == [0.1, 0.3]
    assert all(abs(m[1]) < 1e-12 for m in match)                # the synthetic law meets mu_max at x = 1
    text = markdown(flow)
    assert "**eps = 0.85**" in text and "| 0.3 | 0.5 | 0.500 | 0.2550 ± 0.0027 |" in text and "global x0 = 0.5" in text
    doc = tmp_path / "dem.md"
    doc.write_text(f"a\n{MARKERS[0]}\nold\n{MARKERS[1]}\nb\n")
    write(doc, flow)
    assert "\nold\n" not in doc.read_text() and "**eps = 0.85**" in doc.read_text()


def test_power_balance_is_the_inverse_variance_mean_of_the_valid_states():
    from granflow.analysis.grain_flow_tables import power_balance

    one = flow_reference([curves(0.85)]).sel(eps=0.85)
    balance = one["power_balance"].copy(data=np.full(one["power_balance"].shape, 1.0))
    balance[0, 0], balance[0, 1] = 1.03, 0.99
    errors = one["power_balance_err"].copy(data=np.full(balance.shape, 0.01))
    errors[0, 0] = 0.02
    one = one.assign(power_balance=balance, power_balance_err=errors)
    one["valid"][-1, -1] = False
    n = int(one["valid"].sum())
    w = np.full(n, 1e4)
    w[0] = 2500.0                                  # the 0.02 error
    x = np.ones(n)
    x[0], x[1] = 1.03, 0.99
    mean, err, worst, count = power_balance(one)
    assert count == n and mean == pytest.approx((w * x).sum() / w.sum()) and err == pytest.approx(w.sum() ** -0.5)
    assert worst == pytest.approx(1.5)             # 0.03 / 0.02 against 0.01 / 0.01
