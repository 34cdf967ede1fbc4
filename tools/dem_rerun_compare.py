"""Two runs of the same DEM states compared (docs/dem.md §6): bit for bit, or within errors.

For every state file present under both ``results/dem/states`` trees: whether the raw chunk series are
identical, and, where they are not, mu, pe and T of both files analysed again with the current code
(``granflow.dem.steady_state.resummarise``) in units of their combined standard error, with chi^2 per
quantity over those states.

    python tools/dem_rerun_compare.py RESULTS_A RESULTS_B
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import xarray as xr

from granflow.dem.steady_state import resummarise

QUANTITIES = ("mu", "pe", "temperature")


def _value(ds: xr.Dataset, name: str) -> float:
    return float(ds[name].values.ravel()[0])


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("a", type=Path, help="a results directory (holding dem/states)")
    p.add_argument("b", type=Path, help="the other one")
    args = p.parse_args()
    identical, chi2, count = 0, dict.fromkeys(QUANTITIES, 0.0), 0
    for path_a in sorted((args.a / "dem" / "states").glob("L*/*.nc")):
        path_b = args.b / path_a.relative_to(args.a)
        if not path_b.exists():
            continue
        a, b = xr.open_dataset(path_a), xr.open_dataset(path_b)
        series = [k for k in a.data_vars if k.startswith("series_") and k in b]
        if all(np.array_equal(a[k].values, b[k].values, equal_nan=True) for k in series):
            identical += 1
            continue
        ra, rb = resummarise(a), resummarise(b)
        row = []
        for q in QUANTITIES:
            z = (_value(ra, q) - _value(rb, q)) / np.hypot(_value(ra, q + "_err"), _value(rb, q + "_err"))
            chi2[q] += z * z
            row.append(f"{q} {_value(ra, q):.4f} / {_value(rb, q):.4f} ({z:+.1f} errors)")
        count += 1
        print(f"{path_a.relative_to(args.a / 'dem' / 'states')}: " + ", ".join(row))
    print(f"identical raw series: {identical} states; differing: {count}"
          + "".join(f"; chi^2 {q} = {chi2[q]:.1f} for {count}" for q in QUANTITIES if count))


if __name__ == "__main__":
    main()
