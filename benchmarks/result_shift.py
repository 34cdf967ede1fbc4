"""How far the figure-grid results of one reproduction moved against another (e.g. before a shortcut).

Compares every GITT dataset under ``results/gitt`` of two result trees (the same file names), variable by
variable (``mu``, ``pressure``, ``pe_max``, ``tau``, ``mu_max``), and prints per dataset the largest
relative change ``|new/old - 1|`` over the points both converged, with where it is; then the largest over
all.  Points converged in one run only are counted apart.
Run: ``python benchmarks/result_shift.py OLD/results NEW/results [--tolerance 0.01]``.
"""

from __future__ import annotations

import argparse
import pathlib

import numpy as np
import xarray as xr

VARIABLES = ("mu", "pressure", "pe_max", "tau", "mu_max")


def _ok(ds: xr.Dataset, var: str) -> xr.DataArray:
    ok = np.isfinite(ds[var])
    for flag in ("converged", "bagnold_converged"):
        if flag in ds and set(ds[flag].dims) <= set(ds[var].dims):
            ok = ok & ds[flag].astype(bool)
    return ok


def shift(old: xr.Dataset, new: xr.Dataset) -> dict:
    """``{var: (largest |new/old - 1|, its coordinates, points compared, points converged in one run only)}``."""
    out = {}
    for var in VARIABLES:
        if var not in old or var not in new or old[var].shape != new[var].shape:
            continue
        both = _ok(old, var) & _ok(new, var)
        one = int((_ok(old, var) ^ _ok(new, var)).sum())
        rel = np.abs(new[var] / old[var] - 1.0).where(both)
        if int(both.sum()) == 0:
            continue
        where = rel.where(rel == rel.max(), drop=True)
        coords = {k: float(v.values.ravel()[0]) for k, v in where.coords.items() if v.size and v.dtype.kind == "f"}
        out[var] = (float(rel.max()), coords, int(both.sum()), one)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("old", type=pathlib.Path)
    parser.add_argument("new", type=pathlib.Path)
    parser.add_argument("--tolerance", type=float, default=None, help="flag datasets moving more than this")
    args = parser.parse_args()
    worst, flagged = 0.0, []
    for path in sorted((args.old / "gitt").rglob("*.nc")):
        rel = path.relative_to(args.old)
        if "slabs" in rel.parts:   # intermediate files, removed once assembled
            continue
        other = args.new / rel
        if not other.exists():
            print(f"{rel}: missing in {args.new}")
            continue
        with xr.open_dataset(path) as a, xr.open_dataset(other) as b:
            moved = shift(a.load(), b.load())
        if not moved:
            continue
        line = "; ".join(f"{v} {m:.1e} at {c} ({n} points{f', {one} converged in one run only' if one else ''})"
                         for v, (m, c, n, one) in moved.items())
        big = max(m for m, *_ in moved.values())
        worst = max(worst, big)
        mark = " <-- beyond tolerance" if args.tolerance is not None and big > args.tolerance else ""
        if mark:
            flagged.append(str(rel))
        print(f"{rel}: {line}{mark}")
    print(f"largest relative change over all datasets: {worst:.2e}")
    if args.tolerance is not None:
        print(f"datasets beyond {args.tolerance:g}: {len(flagged)}" + (f" ({', '.join(flagged)})" if flagged else ""))


if __name__ == "__main__":
    main()
