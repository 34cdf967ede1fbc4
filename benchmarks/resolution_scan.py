"""Benchmark: the measurements behind the adaptive resolution of GITT solves (docs/numerics.md §4.1).

Each mode prints relative changes of one-solve results (``granflow.gitt.rheology.point``) against the
finest setting of the same run, so nothing depends on the machine's speed:

* ``n`` -- mu against the points per block N at fixed Pe (Pe = 1e-5 and the standard Bagnold Pe_max),
  phi = 0.05 ... 0.55, against the largest N (the table of §4.1; default N up to 768, grid (100, 0.4));
* ``glass`` -- the same at the Bagnold Pe_max for phi = 0.46 ... 0.58, against N = 1024
  (``--grid 200 0.2`` for the fine grid);
* ``dilute`` -- phi = 0.01, 0.02: mu against N up to 3072 (full effect), and the kernel stress of the
  kernel-only Bagnold point at phi = 0.01, eps = 0.99 against N up to 2048;
* ``dilute-grid`` -- the figMuSto gas points (eps = 0.99, kernel-only and full, the standard Bagnold Pe): mu
  on Delta q = 0.4, 0.2, 0.1 against 0.05 (N = 512), with Phi^2 interpolated at the advected wavenumber
  (as the stress does) and with Phi interpolated (as it did before);
* ``dilute-kernel`` -- the kernel stress of one solve at phi = 0.01, eps = 0.99, Pe = 0.544 against N up to
  6144, each also integrated from the finest solution on its own stored times (the quadrature alone), and
  the kernel-only mu at Pe = 1e-3 against N up to 3072;
* ``sound-fit-step`` -- the kernel stress of that solve against N for bounds 1, 2, 2.5, 3 of the fitted stencil
  and for the backward one;
* ``precise-gas`` -- the kernel-only Bagnold point at phi = 0.01, eps = 0.99 at precise with N = 512 (and
  the reference's h0), and with its own N, against the reference;
* ``gas`` -- the figMuSto gas points (eps = 0.99, phi = 0.01 ... 0.1, kernel-only and full): mu of one solve
  at the preset's Bagnold Pe_max, with the preset's N and stencil, and with that N on the backward stencil,
  against the backward stencil at N = ``--n-ref`` (8192; independent of the fitted rows), for ``--presets``
  (default standard, precise, reference);
* ``pressure-trace`` -- the Bagnold mu of the ``pressure_trace`` reconstruction at phi = 0.58 against the
  reference, for ``standard`` and ``precise`` with N in the glass changed (and h0, decay threshold, Pe_max
  tolerance for ``precise``);
* ``grid`` -- the Bagnold mu and Pe_max on (100, 0.4) against (200, 0.2), phi = 0.3 ... 0.58, N fixed;
* ``first-step`` -- mu at Pe = 1e-3 with h0 = 1e-3 against 1e-5, at the standard preset without its
  first-step cap, phi = 0.2, 0.6, 0.63.

Run: ``python benchmarks/resolution_scan.py MODE [--eps 0.85 0.99] [--stencil fitted|backward]``, MODE one of
n, glass, dilute-grid, dilute-kernel, sound-fit-step, precise-gas, gas, pressure-trace, grid,
first-step.
``--stencil backward`` (``sound_fit_step = None``) repeats a mode with the backward stencils (the N table of
docs/numerics.md §4.1); the default is the presets' one.
"""

from __future__ import annotations

import argparse

import numpy as np

import granflow
from granflow.gitt.bagnold import bagnold_point
from granflow.gitt.rheology import Accuracy, point

#: the standard preset with its adaptive rules off, at the first step and decay threshold of the scans
#: quoted in docs/numerics.md §4.1 (made before those two shortcuts)
FIXED = {"points_per_quality": None, "first_step_fraction": None, "fine_grid_phi": None, "h0": 1e-5,
         "decay_threshold": 1e-4}


def accuracy(**knobs) -> Accuracy:
    """:data:`FIXED` with ``knobs`` set (e.g. points_per_block, grid)."""
    return Accuracy.from_options({"preset": "standard", **FIXED, **knobs})[0]


def n_scan(phis, eps_list, ns, grid, low_pe: bool, effect: str = "full") -> None:
    """Relative change of mu (and P) against the largest N, at Pe = 1e-5 and/or the Bagnold Pe_max."""
    for eps in eps_list:
        for phi in phis:
            pes = ([1e-5] if low_pe else []) + [bagnold_point(phi, eps, effect, None, accuracy(grid=grid))["pe_max"]]
            for pe in pes:
                rows = [point(phi, eps, pe, effect, None, accuracy(grid=grid, points_per_block=n)) for n in ns]
                ref = rows[-1]
                cells = " ".join(f"N{n}:{r['mu'] / ref['mu'] - 1:+.1e}/{r['pressure'] / ref['pressure'] - 1:+.1e}"
                                 for n, r in zip(ns[:-1], rows))
                print(f"eps={eps} phi={phi} Pe={pe:.3g} ({effect}; mu/P against N={ns[-1]}) {cells}", flush=True)


def dilute_solve(**solver):
    """One solve at the dilute point phi = 0.01, eps = 0.99, Pe = 0.544 (the reference's kernel-only Bagnold
    point) on the scans' settings, with SolverSettings fields ``solver`` replaced."""
    from dataclasses import replace

    from granflow.gitt.correlators import solve_sheared

    acc = accuracy()
    return solve_sheared(0.01, 0.99, 0.544, None, acc.grid_at(0.01), replace(acc.solver_at(0.01, 0.99), **solver))


def dilute_kernel() -> None:
    """tau^K against N at the dilute point, and whether the error is in the solve or in the time quadrature."""
    from granflow.gitt.stress import kernel_integrands

    ns = (384, 768, 1536, 2048, 3072, 4096, 6144)
    runs = {n: kernel_integrands(dilute_solve(points_per_block=n), 0.99) for n in ns}
    fine = runs[ns[-1]]
    for n, k in runs.items():
        inside = k["t"] <= fine["t"][-1]            # the solves stop at slightly different times
        on_fine = np.searchsorted(fine["t"], k["t"][inside])
        assert np.allclose(fine["t"][on_fine], k["t"][inside], rtol=1e-12, atol=0)   # the coarse times are fine ones
        quad = np.trapezoid(fine["tau_kernel"][on_fine], fine["t"][on_fine])
        print(f"phi=0.01 eps=0.99 Pe=0.544 N={n}: tau^K = {np.trapezoid(k['tau_kernel'], k['t']):.5f}; the N={ns[-1]} "
              f"solution on these {int(inside.sum())} times: {quad:.5f}", flush=True)
    low = {n: point(0.01, 0.99, 1e-3, "kernel", None, accuracy(points_per_block=n))["mu"] for n in (256, 384, 768, 1536, 3072)}
    print("phi=0.01 eps=0.99 Pe=1e-3 kernel-only mu: " + ", ".join(f"N={n}: {m:.4g}" for n, m in low.items()), flush=True)


def sound_fit_step() -> None:
    """tau^K of the dilute solve against N for bounds of the fitted stencil (None: backward)."""
    from granflow.gitt.stress import kernel_integrals

    ns = (256, 384, 512, 768, 2048)
    for bound in (None, 1.0, 2.0, 2.5, 3.0):
        taus = [kernel_integrals(dilute_solve(points_per_block=n, sound_fit_step=bound), 0.99)["tau_kernel"] for n in ns]
        print(f"phi=0.01 eps=0.99 Pe=0.544 sound_fit_step={bound}: tau^K at N = {', '.join(map(str, ns))}: "
              + ", ".join(f"{x:.5f}" for x in taus), flush=True)


def precise_gas() -> None:
    """The kernel-only Bagnold point at phi = 0.01, eps = 0.99: precise with N = 512 (and the reference's h0)
    and with its own N against the reference, the choice behind their N in the gas."""
    ref = bagnold_point(0.01, 0.99, "kernel", None, Accuracy.from_options({"preset": "reference"})[0])["mu"]
    fixed = {"preset": "precise", "points_per_quality": None}
    for label, opts in (("precise, N = 512", fixed), ("precise, N = 512, h0 = 1e-7", {**fixed, "h0": 1e-7}),
                        ("precise (N = 1024 here)", {"preset": "precise"})):
        mu = bagnold_point(0.01, 0.99, "kernel", None, Accuracy.from_options(opts)[0])["mu"]
        print(f"kernel-only Bagnold mu, phi=0.01 eps=0.99, {label}: {mu / ref - 1:+.2e} against the reference", flush=True)


def gas(presets, n_ref: int) -> None:
    """mu at the preset's own N (its stencil, then backward) against backward N = n_ref, one solve at the
    preset's Bagnold Pe_max (figMuSto's dilute phi)."""
    for preset in presets:
        acc = Accuracy.from_options({"preset": preset})[0]
        for effect in ("kernel", "full"):
            cells = []
            for phi in (0.01, 0.02, 0.04, 0.06, 0.08, 0.1):
                pe = bagnold_point(phi, 0.99, effect, None, acc)["pe_max"]
                own = point(phi, 0.99, pe, effect, None, acc)
                back = point(phi, 0.99, pe, effect, None, Accuracy.from_options({"preset": preset, "sound_fit_step": None})[0])
                fine = point(phi, 0.99, pe, effect, None, Accuracy.from_options(
                    {"preset": preset, "points_per_quality": None, "points_per_block": n_ref, "sound_fit_step": None})[0])
                cells.append(f"{phi}:N{own['points_per_block']}:{own['mu'] / fine['mu'] - 1:+.1e}"
                             f"(backward {back['mu'] / fine['mu'] - 1:+.1e})")
            print(f"{preset} {effect} eps=0.99, mu(own N)/mu(backward N={n_ref}) - 1 at the Bagnold Pe: " + " ".join(cells),
                  flush=True)


def dilute_grid() -> None:
    """The wavenumber-grid error of the dilute gas, with Phi^2 or Phi interpolated at the advected wavenumber."""
    from functools import partial
    from unittest import mock

    from granflow.gitt import stress

    interpolate_phi = mock.patch.object(stress, "_squared_at_advected", partial(stress._squared_at_advected, square_first=False))
    grids = ((100, 0.4), (200, 0.2), (400, 0.1), (800, 0.05))
    acc = Accuracy.from_options({"preset": "standard"})[0]
    for effect in ("kernel", "full"):
        for phi in (0.01, 0.02, 0.05, 0.1):
            pe = bagnold_point(phi, 0.99, effect, None, acc)["pe_max"]
            cells = []
            for label, patch in (("Phi^2", None), ("Phi", interpolate_phi)):
                mus = []
                for g in grids:
                    one = accuracy(points_per_block=512, grid=g)
                    if patch is None:
                        mus.append(point(phi, 0.99, pe, effect, None, one)["mu"])
                    else:
                        with patch:
                            mus.append(point(phi, 0.99, pe, effect, None, one)["mu"])
                cells.append(f"{label} interpolated: " + " ".join(f"dq={g[1]}:{m / mus[-1] - 1:+.1e}" for g, m in zip(grids, mus[:-1])))
            print(f"{effect} eps=0.99 phi={phi} Pe={pe:.3g}, mu/mu(dq=0.05) - 1; " + "; ".join(cells), flush=True)


def pressure_trace(eps_list) -> None:
    """The N^-2 error of the sheared glass, amplified by the small pressure of the pressure_trace reconstruction."""
    from granflow.gitt.switches import Switches

    sw = Switches(pressure_trace="stress_vertex")
    variants = [("standard", {}), ("standard, N = 384 from phi = 0.5", {"dense_min_points_per_block": 384}),
                ("standard, N_min = 128 everywhere", {"dense_min_points_per_block": None}),
                ("precise", {"preset": "precise"}),
                ("precise, adaptive N (100 Q in [256, 512])", {"preset": "precise", "points_per_quality": 100.0,
                                                                "min_points_per_block": 256}),
                ("precise, h0 = 1e-7", {"preset": "precise", "h0": 1e-7}),
                ("precise, decay threshold 1e-8", {"preset": "precise", "decay_threshold": 1e-8}),
                ("precise, Pe_max rtol 1e-7", {"preset": "precise", "pe_max_rtol": 1e-7})]
    for eps in eps_list:
        ref = bagnold_point(0.58, eps, "full", sw, Accuracy.from_options({"preset": "reference"})[0])
        for label, over in variants:
            acc, rest = Accuracy.from_options({"preset": "standard", **over})
            r = bagnold_point(0.58, eps, "full", sw, acc, rtol=rest.get("pe_max_rtol"))
            print(f"eps={eps} pressure_trace phi=0.58 {label}: mu/mu_ref - 1 = {r['mu'] / ref['mu'] - 1:+.1e}", flush=True)


def grid_scan(eps_list) -> None:
    phis = [0.3, 0.4, 0.45, 0.48, 0.5, 0.52, 0.54, 0.56, 0.58]
    for eps in eps_list:
        coarse, fine = (granflow.bagnold("gitt", phis, [eps], preset="standard", grid=list(g), **FIXED)
                        for g in ((100, 0.4), (200, 0.2)))
        for name in ("mu", "pe_max"):
            rel = (coarse[name].values / fine[name].values - 1).ravel()
            print(f"eps={eps} {name} on (100, 0.4) against (200, 0.2): "
                  + " ".join(f"{p}:{x:+.1e}" for p, x in zip(phis, rel)), flush=True)


def first_step() -> None:
    """The standard preset as it is (adaptive N: 128 at these phi but 0.2), with the first-step cap removed."""
    for phi in (0.2, 0.6, 0.63):
        mu = {h0: point(phi, 0.85, 1e-3, "full", None, Accuracy.from_options(
            {"preset": "standard", "first_step_fraction": None, "h0": h0})[0])["mu"] for h0 in (1e-5, 1e-3)}
        print(f"phi={phi} eps=0.85 Pe=1e-3: mu(h0=1e-3)/mu(h0=1e-5) - 1 = {mu[1e-3] / mu[1e-5] - 1:+.1e}", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("mode", choices=["n", "glass", "dilute-grid", "dilute-kernel", "sound-fit-step", "precise-gas", "gas",
                                         "pressure-trace", "grid", "first-step"])
    parser.add_argument("--stencil", choices=["fitted", "backward"], default="fitted")
    parser.add_argument("--presets", nargs="+", default=["standard", "precise", "reference"])
    parser.add_argument("--n-ref", type=int, default=8192)
    parser.add_argument("--eps", type=float, nargs="+", default=[0.85, 0.99])
    parser.add_argument("--grid", type=float, nargs=2, default=[100, 0.4], metavar=("M", "DQ"))
    args = parser.parse_args()
    grid = (int(args.grid[0]), float(args.grid[1]))
    if args.stencil == "backward":
        FIXED["sound_fit_step"] = None
    if args.mode == "n":
        n_scan([0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.55], args.eps, [64, 128, 192, 256, 384, 768], grid, low_pe=True)
    elif args.mode == "glass":
        n_scan([0.46, 0.5, 0.54, 0.58], args.eps, [64, 128, 192, 256, 384, 512, 1024], grid, low_pe=False)
    elif args.mode == "precise-gas":
        precise_gas()
    elif args.mode == "sound-fit-step":
        sound_fit_step()
    elif args.mode == "dilute-grid":
        dilute_grid()
    elif args.mode == "dilute-kernel":
        dilute_kernel()
    elif args.mode == "gas":
        gas(args.presets, args.n_ref)
    elif args.mode == "pressure-trace":
        pressure_trace(args.eps)
    elif args.mode == "grid":
        grid_scan(args.eps)
    else:
        first_step()


if __name__ == "__main__":
    np.seterr(all="ignore")
    main()
