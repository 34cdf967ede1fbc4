"""The adaptive points per block: the quality factor of the cutoff sound mode and the rule N(phi, eps)."""

import math

import numpy as np
import pytest

from granflow.hard_spheres import chi
from granflow.gitt.resolution import Resolution, sound_quality
from granflow.gitt.rheology import Accuracy, point
from granflow.grids import grid_from_name

Q_MAX = float(grid_from_name((100, 0.4)).q[-1])


@pytest.mark.parametrize("eps", [0.5, 0.85, 1.0 - 1e-9])
def test_quality_factor_at_large_q_is_q_over_the_collisional_damping(eps):
    # S -> 1 and j0, j2 -> 0 at large q: Omega -> q, nu -> (1+eps)/3 omega_c, omega_c = 24 phi chi / sqrt(pi)
    phi, q = 0.3, 4000.0
    omega_c = 24 * phi * chi(phi, "clisby_mccoy") / math.sqrt(math.pi)
    assert sound_quality(phi, eps, q) == pytest.approx(3 * q / ((1 + eps) * omega_c), rel=1e-3)


def test_quality_factor_diverges_as_one_over_phi_chi_in_the_dilute_gas():
    q = [sound_quality(p, 0.85, Q_MAX) * p * chi(p, "clisby_mccoy") for p in (1e-6, 1e-5, 1e-4)]
    np.testing.assert_allclose(q, q[0], rtol=1e-3)
    # and falls through the liquid: the damping grows with phi chi
    qs = [sound_quality(p, 0.85, Q_MAX) for p in (0.05, 0.2, 0.4, 0.58)]
    assert all(a > b for a, b in zip(qs, qs[1:])) and qs[-1] < 1.5 < 50 < qs[0]


def test_the_rule_lies_between_its_bounds_in_multiples_of_four_and_falls_with_phi():
    rule = Resolution(points_per_quality=10.0, min_points_per_block=128)
    n = [rule.points(384, p, 0.85, Q_MAX) for p in np.linspace(0.01, 0.6, 40)]
    assert all(128 <= x <= 384 and x % 4 == 0 for x in n)
    assert all(a >= b for a, b in zip(n, n[1:]))
    assert n[0] == 384 and n[-1] == 128        # the dilute gas keeps the preset's N, the liquid gets N_min
    mid = rule.points(384, 0.2, 0.85, Q_MAX)   # k Q rounded up to a multiple of 4
    assert mid == 4 * math.ceil(10 * sound_quality(0.2, 0.85, Q_MAX) / 4)


def test_the_bound_on_n_is_its_own_knob_and_leaves_the_liquid_alone():
    bounded = Resolution(points_per_quality=10.0, min_points_per_block=128, max_points_per_block=4096)
    # phi = 0.01: k Q ~ 4400 (Q ~ 445) is cut to 4096, not to the preset's fixed N
    assert bounded.points(384, 0.01, 0.99, Q_MAX) == 4096 > 10 * sound_quality(0.02, 0.99, Q_MAX)
    gas = bounded.points(384, 0.05, 0.99, Q_MAX)
    assert gas == 4 * math.ceil(10 * sound_quality(0.05, 0.99, Q_MAX) / 4) > 384
    rule = Resolution(points_per_quality=10.0, min_points_per_block=128)
    for phi in (0.2, 0.4, 0.58):
        assert bounded.points(384, phi, 0.99, Q_MAX) == rule.points(384, phi, 0.99, Q_MAX)
    assert Resolution(max_points_per_block=4096).points(384, 0.01, 0.99, Q_MAX) == 384  # fixed N: the bound is unused


def test_the_dense_floor_acts_only_from_the_refined_grid_on():
    rule = Resolution(points_per_quality=10.0, min_points_per_block=128, dense_min_points_per_block=256, fine_grid_phi=0.5)
    assert [rule.points(384, p, 0.85, Q_MAX) for p in (0.45, 0.49, 0.5, 0.58)] == [128, 128, 256, 256]
    # without a refined grid there is no dense liquid to speak of: the floor is N_min everywhere
    flat = Resolution(points_per_quality=10.0, min_points_per_block=128, dense_min_points_per_block=256)
    assert flat.points(384, 0.58, 0.85, Q_MAX) == 128


def test_no_rule_keeps_the_preset_n_and_bad_knobs_are_refused():
    assert Resolution().points(384, 0.5, 0.85, Q_MAX) == 384
    for bad in ({"points_per_quality": 0.0}, {"points_per_quality": math.inf}, {"min_points_per_block": 30},
                {"min_points_per_block": 128, "max_points_per_block": 64}, {"max_points_per_block": 1002},
                {"dense_min_points_per_block": 8}, {"dense_min_points_per_block": 130}):
        with pytest.raises(ValueError):
            Resolution(**bad)


def test_accuracy_gives_each_solve_its_n_and_the_point_reports_it():
    acc, _ = Accuracy.from_options({"preset": "standard"})
    assert acc.resolution.adaptive
    fixed, _ = Accuracy.from_options({"preset": "standard", "points_per_quality": None, "first_step_fraction": None})
    assert fixed.solver_at(0.5, 0.85) is fixed.solver
    liquid = acc.solver_at(0.45, 0.85)
    assert liquid.points_per_block == acc.resolution.min_points_per_block < acc.solver.points_per_block
    r = point(0.45, 0.85, 1e-2, accuracy=acc)
    assert r["points_per_block"] == liquid.points_per_block and r["converged"]
    # from fine_grid_phi on (the dense liquid and the sheared glass) N_min is the dense one
    dense = acc.solver_at(0.58, 0.85)
    assert dense.points_per_block == acc.resolution.dense_min_points_per_block > acc.resolution.min_points_per_block


def test_the_liquid_needs_few_points_per_block():
    # in the liquid the time-grid error of mu is ~0.03 Q/N (Q ~ 2 at phi = 0.45): N = 128 against 384
    # must agree to well within the standard preset's 1 %
    adaptive, _ = Accuracy.from_options({"preset": "standard"})
    fixed, _ = Accuracy.from_options({"preset": "standard", "points_per_quality": None})
    a, b = point(0.45, 0.85, 1e-2, accuracy=adaptive), point(0.45, 0.85, 1e-2, accuracy=fixed)
    assert (a["points_per_block"], b["points_per_block"]) == (128, 384)
    assert a["mu"] == pytest.approx(b["mu"], rel=1e-3)
    assert a["pressure"] == pytest.approx(b["pressure"], rel=1e-3)


def test_the_refined_grid_keeps_the_cutoff_and_starts_at_fine_grid_phi():
    rule = Resolution(fine_grid_phi=0.5)
    coarse, fine = rule.grid((100, 0.4), 0.49), rule.grid((100, 0.4), 0.5)
    assert (coarse.m, coarse.dq) == (100, 0.4) and (fine.m, fine.dq) == (200, 0.2)
    assert coarse.m * coarse.dq == pytest.approx(fine.m * fine.dq)
    assert Resolution().grid((100, 0.4), 0.6).m == 100
    with pytest.raises(ValueError):
        Resolution(fine_grid_phi=-0.1)


def test_correlators_of_a_refined_solve_come_back_on_the_preset_grid():
    import granflow
    from granflow.gitt.rheology import on_grid

    # on_grid from the refined midpoint grid to its parent is the mean of each pair
    fine, coarse = grid_from_name((200, 0.2)).q, grid_from_name((100, 0.4)).q
    rows = np.vstack([np.cos(fine), fine**2])
    np.testing.assert_allclose(on_grid(rows, fine, coarse), 0.5 * (rows[:, 0::2] + rows[:, 1::2]), rtol=1e-12)
    ds = granflow.evaluate("gitt", [0.3, 0.5], 0.85, 1e-2, preset="draft", fine_grid_phi=0.4, keep_correlators=True)
    assert ds.grid_m.values.ravel().tolist() == [100, 200]
    assert ds.q.size == 100 and np.isfinite(ds.phi_q.isel(t=0)).all()
    np.testing.assert_allclose(ds.phi_q.isel(t=0), 1.0, atol=1e-6)   # Phi_q(0) = 1 on any grid


def test_stored_correlators_share_one_time_grid():
    import granflow

    ds = granflow.evaluate("gitt", [0.05, 0.5], 0.85, 1e-2, preset="draft", points_per_block=128,
                           points_per_quality=10.0, min_points_per_block=64, keep_correlators=True)
    assert ds.points_per_block.values.ravel().tolist() == [128, 128]
    plain = granflow.evaluate("gitt", [0.05, 0.5], 0.85, 1e-2, preset="draft", points_per_block=128,
                              points_per_quality=10.0, min_points_per_block=64)
    assert plain.points_per_block.values.ravel().tolist() == [128, 64]


def test_the_first_step_resolves_the_fastest_rate():
    from granflow.gitt.resolution import fastest_rate

    q = grid_from_name((100, 0.4)).q
    rule = Resolution(first_step_fraction=0.04)
    # the gas: the cutoff sound mode Omega ~ q_max sets the rate; the dense liquid: the collisional damping
    assert fastest_rate(0.05, 0.85, q) == pytest.approx(q[-1], rel=0.02)
    omega_c = 24 * 0.6 * chi(0.6, "clisby_mccoy") / math.sqrt(math.pi)
    assert fastest_rate(0.6, 0.85, q) > (1 + 0.85) / 3 * omega_c > q[-1]
    assert rule.first_step(1e-3, 0.05, 0.85, q) == 1e-3          # h0 r = 0.04 already
    dense = rule.first_step(1e-3, 0.6, 0.85, q)
    assert dense * fastest_rate(0.6, 0.85, q) == pytest.approx(0.04) and dense < 1e-3
    assert Resolution().first_step(1e-3, 0.6, 0.85, q) == 1e-3


def test_correlator_datasets_share_one_first_step_whatever_their_points():
    import granflow

    opts = {"preset": "draft", "h0": 1e-3, "first_step_fraction": 0.04, "keep_correlators": True}
    a = granflow.evaluate("gitt", [0.3, 0.6], 0.85, 1e-2, **opts)
    b = granflow.evaluate("gitt", [0.1], 0.85, 1e-2, **opts)     # another slab of the same dataset
    first = [float(ds.t.values[ds.t.values > 0][0]) for ds in (a, b)]
    acc, _ = Accuracy.from_options({"preset": "draft", "h0": 1e-3, "first_step_fraction": 0.04})
    assert first[0] == first[1] < acc.solver_at(0.6, 0.85).h0 < 1e-3   # the densest state of the domain sets it
    assert np.isfinite(first[0])
