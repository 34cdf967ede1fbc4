"""Benchmark: what the preset shortcuts (docs/numerics.md §4.1) buy on a figure grid, and what they move.

For each preset, the Bagnold chain of a scene's phi grid (``granflow.bagnold``, one chain as in a job
with continuation) is run with the preset, with each shortcut undone alone (fixed N, one grid, the
former decay threshold, h0 = 1e-5, the early stop waiting for every correlator) and with all of them undone, alternating, ``--repeats`` times.  Prints the median wall time, its
ratio to the preset without shortcuts measured in the same run, the largest relative change of mu and
Pe_max over the grid against that baseline, and of mu against the preset itself (what undoing one
shortcut moves), and the N of each point.
Run: ``python benchmarks/shortcuts.py [--presets standard precise] [--scene figMu85] [--repeats 3]``.
"""

from __future__ import annotations

import argparse
import contextlib
import statistics
import time
from unittest import mock

import numpy as np

import granflow
from granflow.gitt import correlators

GRIDS = {  # (eps, phi grid) of the GITT Bagnold scenes of config.yaml
    "figMu85": (0.85, [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.34, 0.38, 0.42, 0.46, 0.5, 0.54, 0.58]),
    "figMu99": (0.99, [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.34, 0.38, 0.42, 0.46, 0.5, 0.54, 0.58]),
    "figMuSto": (0.99, [0.01, 0.02, 0.04, 0.06, 0.08, 0.1, 0.15, 0.2, 0.3, 0.4]),
}
#: pseudo-knob of :data:`UNDONE`: the early stop waits for every correlator, not only those the stress integrals read
ALL_CORRELATORS = "_stop_on_all_correlators"
#: the shortcuts undone: the presets' values before the adaptive N and the earlier stop.
UNDONE = {
    "standard": {"adaptive N": {"points_per_quality": None}, "refined grid": {"fine_grid_phi": None},
                 "earlier stop": {"decay_threshold": 1e-4}, "larger first step": {"h0": 1e-5, "first_step_fraction": None},
                 "stop on the read correlators": {ALL_CORRELATORS: True}},
    "precise": {"earlier stop": {"decay_threshold": 1e-6},
                "stop on the read correlators": {ALL_CORRELATORS: True}},
}


def variants(preset: str) -> dict:
    """``{label: overrides}``: the preset, each shortcut undone alone, and all undone (the baseline)."""
    undone = UNDONE.get(preset, {})
    out = {"no shortcut": {k: v for over in undone.values() for k, v in over.items()}, "preset": {}}
    out.update({f"without {name}": over for name, over in undone.items()})
    return out


def run(phis, eps, preset: str, over: dict):
    """The Bagnold chain with the overrides ``over`` (:data:`ALL_CORRELATORS` patched in, not passed on)."""
    over = dict(over)
    every = over.pop(ALL_CORRELATORS, False)
    patch = (mock.patch.object(correlators, "read_by_stress", lambda q, *args: np.ones(np.size(q), dtype=bool))
             if every else contextlib.nullcontext())
    with patch:
        return granflow.bagnold("gitt", phis, [eps], preset=preset, **over)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--presets", nargs="+", default=["standard", "precise"])
    parser.add_argument("--scene", default="figMu85", choices=sorted(GRIDS))
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    eps, phis = GRIDS[args.scene]
    granflow.evaluate("gitt", 0.3, 0.85, 0.05)  # warm-up (numba compilation, imports)
    for preset in args.presets:
        runs = variants(preset)
        walls = {name: [] for name in runs}
        results = {}
        for _ in range(args.repeats):
            for name, over in runs.items():
                start = time.perf_counter()
                results[name] = run(phis, eps, preset, over)
                walls[name].append(time.perf_counter() - start)
        base = results["no shortcut"]
        t0 = statistics.median(walls["no shortcut"])
        print(f"{args.scene} eps={eps} preset={preset} ({len(phis)} phi, median of {args.repeats})")
        print(f"{'variant':>36} {'wall s':>7} {'ratio':>6} {'max dmu':>8} {'max dPe':>8} {'dmu vs preset':>13}  N per phi")
        for name, ds in results.items():
            dmu, dpe, own = (float(np.nanmax(np.abs(ds[v].values / ref[v].values - 1)))
                             for v, ref in (("mu", base), ("pe_max", base), ("mu", results["preset"])))
            t = statistics.median(walls[name])
            print(f"{name:>36} {t:7.2f} {t0 / t:6.2f} {dmu:8.1e} {dpe:8.1e} {own:13.1e}  "
                  f"{ds.points_per_block.values.ravel().tolist()}")


if __name__ == "__main__":
    main()
