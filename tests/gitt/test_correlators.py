"""Sheared correlator solves: which correlators the stress integrals read, and the early stop on them."""

from dataclasses import replace

import numpy as np
import pytest

from granflow.gitt import correlators
from granflow.gitt.correlators import read_by_stress, solve_sheared
from granflow.gitt.rheology import Accuracy, point
from granflow.gitt.stress import kernel_integrals
from granflow.gitt.switches import Switches

Q = (np.arange(100) + 0.5) * 0.4


def test_read_by_stress_at_rest_and_unadvected_reads_everything():
    assert read_by_stress(Q, 0.4, 0.0, 1e6, Switches()).all()
    assert read_by_stress(Q, 0.4, 1.0, 1e3, Switches(stress_correlator="unadvected")).all()


def test_exact_angles_stop_on_the_isotropic_mask():
    for t in (1e-9, 3.0, 1e3):
        np.testing.assert_array_equal(read_by_stress(Q, 0.4, 1.0, t, Switches(stress_angles="exact")),
                                      read_by_stress(Q, 0.4, 1.0, t, Switches()))


def test_read_by_stress_drops_the_wavenumbers_below_the_advected_first_point():
    # a(t) = sqrt(1 + strain^2/3) = 20 at strain sqrt(3 * 399): the integrands read Phi at k >= 20 q_0 = 4
    read = read_by_stress(Q, 0.4, 1.0, np.sqrt(3 * 399.0), Switches())
    np.testing.assert_array_equal(read, Q >= 4.0 - 0.4)
    assert read_by_stress(Q, 0.4, 1.0, 1e-9, Switches()).all()  # no strain: all


def test_phi_end_is_zero_once_the_strain_has_advected_every_wavenumber_off_the_grid():
    # gamma_c_stress = 0.1: q_0 a(t), a = sqrt(1 + (strain/0.1)^2), passes q_max + dq = 40.2 at a strain of 20
    sw = Switches(gamma_c_stress=0.1)
    assert read_by_stress(Q, 0.4, 1.0, 19.0, sw).any() and not read_by_stress(Q, 0.4, 1.0, 21.0, sw).any()
    acc = Accuracy.from_options({"preset": "draft"})[0]
    run = solve_sheared(0.3, 0.85, 0.05, sw, acc.grid_at(0.3), acc.solver_at(0.3, 0.85))
    run = replace(run, gammadot=1e3 / float(run.solution.t[-1]))   # the last time at a strain of 1e3
    assert run.phi_end() == 0.0


def test_stopping_on_the_read_correlators_keeps_the_stress_integrals(monkeypatch):
    # dilute gas at the Bagnold shear rate: the small-q sound modes outlive the stress integrand
    acc = Accuracy.from_options({"preset": "standard"})[0]
    phi, eps, pe = 0.02, 0.99, 0.33
    settings = replace(acc.solver_at(phi, eps), decay_threshold=1e-3)
    short = solve_sheared(phi, eps, pe, Switches(), acc.grid_at(phi), settings)
    assert short.phi_end() < 1e-3 < np.max(np.abs(short.solution.phi[-1]))
    monkeypatch.setattr(correlators, "read_by_stress", lambda q, *args: np.ones(np.size(q), dtype=bool))
    full = solve_sheared(phi, eps, pe, Switches(), acc.grid_at(phi), settings)
    assert short.solution.t.size < 0.9 * full.solution.t.size
    a, b = kernel_integrals(short, eps), kernel_integrals(full, eps)
    for name in a:
        np.testing.assert_allclose(a[name], b[name], rtol=1e-9)


def test_exact_angles_stopping_on_the_isotropic_mask_keeps_their_friction_and_pressure(monkeypatch):
    # gas near its exact-angle Bagnold point: the compressional directions read the small-q sound modes that outlive
    # the isotropic mask; their late tail is 2e-4 of P^K1 there but ~1e-6 of mu and P (docs/numerics.md §4.2)
    phi, eps, pe, exact = 0.1, 0.85, 0.2, Switches(stress_angles="exact")
    short = point(phi, eps, pe, switches=exact)
    monkeypatch.setattr(correlators, "read_by_stress", lambda q, *args: np.ones(np.size(q), dtype=bool))
    full = point(phi, eps, pe, switches=exact)
    assert short["converged"] and full["converged"] and short["blocks"] < full["blocks"]
    for name in ("mu", "pressure", "tau"):
        assert short[name] == pytest.approx(full[name], rel=1e-5), name
