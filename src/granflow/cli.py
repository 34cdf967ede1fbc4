"""Command line: ``python -m granflow`` / ``granflow``.

Subcommands
-----------
eval MODEL --phi PHI (--eps EPS | --d D) [--pe PE] [--preset P] [--set KNOB=VALUE ...] [--effect E] [--q Q] [--convention C] [--variant V] [--json]
    One point of a model; ``--json`` prints its scalar variables and coordinates as one JSON object
    (``gitt`` needs ``--pe``; ``--q`` picks the wavenumber nearest to Q of q-resolved MCT/GITT outputs;
    variables that still have a dimension, e.g. Phi_q(t), are listed under ``omitted``).
bagnold MODEL --phi PHI (--eps EPS | --d D) [--preset P] [--set KNOB=VALUE ...] [--effect E] [--convention C] [--variant V] [--json]
    The Bagnold point (Pe_max and the rheology there) of GITT or a gas model.

``--preset`` names an accuracy preset of :data:`granflow.presets.PRESETS` (``--set`` overrides one of
its knobs, as ``granflow.evaluate(..., points_per_block=32)`` does); the default is
:data:`granflow.presets.DEFAULT_PRESET`, the same as for ``granflow.evaluate`` / ``granflow.bagnold``
and the pipeline (quiescent MCT: :data:`granflow.presets.MCT_QUIESCENT` unless a preset is named).

glass-transition --eps EPS [--grid NAME] [--json]
    The MCT glass transition at restitution ``eps`` (``granflow.mct.glass.glass_transition``).
claims-table [--claims results/claims.csv] [--write]
    Which of the paper's statements hold (the summary of the claims table), as Markdown; ``--write``
    regenerates the summary blocks of README.md and workflow/report/workflow.rst.
dem-tables [--write] [--doc docs/dem.md] [--readme README.md]
    The measured tables of the simulated grains (states per eps, extrema, size study, power balance; the
    flow curves below the Bagnold point) from the versioned DEM files; ``--write`` regenerates the generated
    blocks of docs/dem.md and README.md.
grain-thinning GITT_MASTER_CURVE [--eps EPS] [--ratio X]
    Shear thinning below the Bagnold point, the simulated grains against GITT: y/x per phi at the grains' x
    (``granflow.analysis.grain_master_curve.thinning``), from the versioned DEM flow curves and a GITT
    master-curve file (e.g. ``results/analysis/master_curve/figMas85/<flow curve>.nc``), as Markdown.
calibration-table [--write] [--doc docs/liquid_gas.md]
    The calibration map of GITT against the grains (best value per parameter and eps, errors, chi^2, residuals
    per regime) from the versioned calibration file; ``--write`` regenerates its block of docs/liquid_gas.md.
figure SCENE [--config config.yaml ...] [--workflow-dir workflow]
    Redraw one scene's figure from existing results without Snakemake: the config files are merged
    and validated as Snakemake does (:func:`granflow.pipeline.workflow_config.load_config`) and the scene is
    drawn by :func:`granflow.plotting.figure.render_scene`, the code of the figure rules.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path
from typing import Sequence

from . import __version__
from .presets import DEFAULT_PRESET, PRESET_NAMES

__all__ = ["main", "build_parser", "point_record"]


def _float(value) -> float | None:
    value = float(value)
    return value if math.isfinite(value) else None


def point_record(ds) -> dict:
    """A point Dataset as a flat dict: 0-d coordinates and variables as floats (NaN/inf -> null), strings,
    booleans and integers (counts) kept; the names of variables that keep a dimension (e.g. ``phi_q(t)``) under ``omitted``."""
    for dim in ("phi", "eps"):
        if dim in ds.dims:
            raise ValueError(f"{dim} is not a single value; give scalar --phi/--eps")
    record: dict = {}
    omitted = []
    for name, var in {**ds.coords, **ds.data_vars}.items():
        if var.ndim:
            omitted += [] if name in ds.dims else [name]
            continue
        value = var.values.item()
        record[name] = value if isinstance(value, (str, bool, int)) else _float(value)
    for key in ("model", "convention", "variant", "effect", "accuracy_preset"):
        if key in ds.attrs and key not in record:
            record[key] = str(ds.attrs[key])
    if omitted:
        record["omitted"] = omitted
    return record


def _options(args, names) -> dict:
    """The model options among ``names`` that were given on the command line, and the ``--set`` knobs."""
    return {**{k: getattr(args, k) for k in names if getattr(args, k, None) is not None}, **dict(args.knobs)}


def _cmd_eval(args) -> int:
    from .api import evaluate

    ds = evaluate(args.model, args.phi, eps=args.eps, pe=args.pe, d=args.d,
                  **_options(args, ("convention", "variant", "preset", "effect", "extrapolate")))
    if args.q is not None:
        ds = ds.sel(q=_check_q(ds, args.q), method="nearest")
    return _print_point(ds, args.json)


def _check_q(ds, q: float) -> float:
    """``--q`` inside the wavenumber grid of a q-resolved result (never clamped to its nearest end)."""
    from .domain import InputError, real_values

    if "q" not in ds.dims:
        raise InputError(f"--q = {q!r}: model {ds.attrs.get('model', '?')} has no q-resolved output")
    value = float(real_values("q", q))
    grid = ds["q"].values
    half = 0.5 * float(grid[1] - grid[0]) if grid.size > 1 else 0.0
    low, high = max(0.0, float(grid[0]) - half), float(grid[-1]) + half
    if not low < value <= high:
        raise InputError(f"--q = {q!r} outside the wavenumber grid ({low:.4g}, {high:.4g}] (1/sigma)")
    return value


def _print_point(ds, as_json: bool) -> int:
    """Print a 0-d Dataset as one JSON object, or one ``name = value  long_name`` line per variable."""
    record = point_record(ds)
    if as_json:
        print(json.dumps(record, sort_keys=False))
    else:
        for name, value in record.items():
            attrs = ds[name].attrs if name in ds.variables else {}
            print(f"{name:>14} = {value}  {attrs.get('long_name', '')}")
    return 0


def _cmd_bagnold(args) -> int:
    from .bagnold_state import bagnold

    options = _options(args, ("convention", "variant", "preset", "extrapolate", "effect"))
    return _print_point(bagnold(args.model, args.phi, eps=args.eps, d=args.d, **options), args.json)


def _jsonable(obj):
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if hasattr(obj, "tolist"):
        return _jsonable(obj.tolist())
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    return obj


def _cmd_glass_transition(args) -> int:
    from .mct.glass import glass_transition

    result = _jsonable(glass_transition(eps=args.eps, grid=args.grid))
    if args.json:
        print(json.dumps(result))
    else:
        for key, value in result.items():
            print(f"{key:>16} = {value}")
    return 0


def _cmd_figure(args) -> int:
    from .plotting.figure import render_scene
    from .pipeline.workflow_config import find_project, load_config

    if args.config is None:  # from any directory: work in the project found from here (results/ is there)
        project = find_project()
        if project != Path.cwd().resolve():
            print(f"granflow: using the project in {project}", file=sys.stderr)
            os.chdir(project)
    workflow_dir = args.workflow_dir or (find_project() / "workflow")
    config = load_config(args.config or ["config.yaml"], workflow_dir)
    for path in render_scene(config, args.scene):
        print(path)
    return 0


def _cmd_claims_table(args) -> int:
    from .claims_summary import generate

    text = generate(args.claims, args.config, *((args.readme, args.report) if args.write else (None, None)))
    print(text)
    return 0


def _cmd_dem_tables(args) -> int:
    from .analysis import grain_flow_tables
    from .dem.reference import load, load_flow
    from .dem.tables import markdown, write

    flow = load_flow()
    print(write(args.doc, readme=args.readme) if args.write else markdown(load()))
    if flow is not None:
        print(grain_flow_tables.write(args.doc, flow) if args.write else grain_flow_tables.markdown(flow))
    return 0


def _cmd_grain_thinning(args) -> int:
    import xarray as xr

    from .analysis.grain_master_curve import grain_master_curve, thinning

    with xr.open_dataset(args.gitt) as gitt:
        eps = float(gitt["eps"]) if args.eps is None else args.eps
        grains = grain_master_curve(eps)
        if grains is None:
            raise ValueError(f"no simulated flow curves at eps = {eps:g}")
        table = thinning(grains, gitt.load(), args.ratio)
    print(f"eps = {eps:g}, nominal ratio {args.ratio:g}\n")
    print("| phi | x | y/x grains | y/x GITT | (y/x - 1) grains / GITT |\n|---|---|---|---|---|")
    for phi in table["phi"].values:
        r = table.sel(phi=phi)
        print(f"| {phi:g} | {float(r.x):.3f} | {float(r.y_over_x):.3f} ± {float(r.y_over_x_err):.3f} | "
              f"{float(r.y_over_x_gitt):.3f} | {float(r.excess_ratio):.2f} ± {float(r.excess_ratio_err):.2f} |")
    return 0


def _cmd_calibration_table(args) -> int:
    from .doc_blocks import write_block
    from .studies.calibration import TABLE_MARKERS, load, markdown_table

    text = markdown_table(load())
    if args.write:
        write_block(args.doc, TABLE_MARKERS, text)
    print(text)
    return 0


def _add_point_arguments(parser: argparse.ArgumentParser, models: str) -> None:
    """MODEL, --phi and one of --eps / --d: the arguments of a one-point subcommand."""
    parser.add_argument("model", help=models)
    parser.add_argument("--phi", type=float, required=True, help="packing fraction, 0 < phi < 0.64 (docs/domain.md)")
    parser.add_argument("--extrapolate", action="store_const", const=True,
                        help="allow phi up to close packing 0.7405 (past random close packing: not physics)")
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--eps", type=float, help="restitution coefficient, 0 <= eps < 1")
    group.add_argument("--d", type=float, help="inelasticity d = 1 - eps (for near-elastic work)")


def _knob(text: str) -> tuple[str, object]:
    """``KNOB=VALUE`` of ``--set`` (the value read as YAML: ``grid=coarse``, ``points_per_block=32``)."""
    import yaml

    name, sep, value = text.partition("=")
    if not sep or not name:
        raise argparse.ArgumentTypeError(f"expected KNOB=VALUE, got {text!r}")
    parsed = yaml.safe_load(value)
    if isinstance(parsed, str):  # YAML 1.1 reads 1e-4 (no dot) as a string; it is the number the API takes
        try:
            parsed = float(parsed)
        except ValueError:
            pass
    return name.strip(), parsed


def _add_preset_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--preset", choices=PRESET_NAMES,
                        help=f"accuracy preset of GITT/MCT (default {DEFAULT_PRESET}, as the API and the pipeline)")
    parser.add_argument("--set", type=_knob, action="append", default=[], metavar="KNOB=VALUE", dest="knobs",
                        help="override one accuracy knob of the preset (e.g. grid=coarse, points_per_block=32)")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of :func:`main`."""
    parser = argparse.ArgumentParser(
        prog="granflow",
        description="Rheology of sheared inelastic hard spheres (arXiv:2408.17353): models and pipeline helpers.",
    )
    parser.add_argument("--version", action="version", version=f"granflow {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    ev = sub.add_parser("eval", help="evaluate one model at one (phi, eps[, pe]) point")
    _add_point_arguments(ev, "dilute_elastic, sheared_enskog, maxwell, bgk, gitt, mct")
    ev.add_argument("--pe", type=float, help="Peclet number gammadot/omega_c (gitt only)")
    _add_preset_argument(ev)
    ev.add_argument("--effect", choices=("full", "kernel", "enskog"), help="GITT stress terms (default full)")
    ev.add_argument("--q", type=float, help="wavenumber (1/sigma) of q-resolved outputs, nearest grid point")
    ev.add_argument("--convention", choices=("paper", "consistent"), help="normalisation (default paper)")
    ev.add_argument("--variant", help="model variant (default: the model's first)")
    ev.add_argument("--json", action="store_true", help="print one JSON object")
    ev.set_defaults(func=_cmd_eval)

    bg = sub.add_parser("bagnold", help="Bagnold point Pe_max of GITT or a gas model at one (phi, eps)")
    _add_point_arguments(bg, "gitt, dilute_elastic, sheared_enskog, maxwell, bgk")
    bg.add_argument("--effect", choices=("full", "kernel", "enskog"), help="GITT stress terms (default full)")
    _add_preset_argument(bg)
    bg.add_argument("--convention", choices=("paper", "consistent"), help="gas-model normalisation")
    bg.add_argument("--variant", help="gas-model variant")
    bg.add_argument("--json", action="store_true", help="print one JSON object")
    bg.set_defaults(func=_cmd_bagnold)

    gt = sub.add_parser("glass-transition", help="MCT glass transition phi_c(eps)")
    gt.add_argument("--eps", type=float, required=True, help="restitution coefficient")
    gt.add_argument("--grid", default="standard", help="wave-number grid name (default standard)")
    gt.add_argument("--json", action="store_true", help="print one JSON object")
    gt.set_defaults(func=_cmd_glass_transition)

    fg = sub.add_parser("figure", help="redraw one scene's figure from existing results (no Snakemake)")
    fg.add_argument("scene", help="scene name of config.yaml, e.g. figMuS1")
    fg.add_argument("--config", action="append", help="workflow config file(s), merged in order (default config.yaml)")
    fg.add_argument("--workflow-dir", help="directory holding schemas/ (default: workflow/ of the project)")
    fg.epilog = ("Without --config it works in the project holding config.yaml: the current directory, "
                 "else its nearest parent with one, else the checkout granflow runs from.")
    fg.set_defaults(func=_cmd_figure)

    ct = sub.add_parser("claims-table", help="which of the paper's statements hold, from results/claims.csv")
    ct.add_argument("--claims", default="results/claims.csv", help="claims table (default results/claims.csv)")
    ct.add_argument("--config", default="config.yaml", help="config whose scenes are linked (default config.yaml)")
    ct.add_argument("--write", action="store_true", help="rewrite the generated blocks of --readme and --report")
    ct.add_argument("--readme", default="README.md", help="Markdown file with the claims-summary markers")
    ct.add_argument("--report", default="workflow/report/workflow.rst", help="RST file with the claims-summary markers")
    ct.set_defaults(func=_cmd_claims_table)

    dt = sub.add_parser("dem-tables", help="the measured DEM tables, from the versioned reference file")
    dt.add_argument("--write", action="store_true", help="rewrite the generated block of --doc")
    dt.add_argument("--doc", default="docs/dem.md", help="Markdown file with the dem-tables markers")
    dt.add_argument("--readme", default="README.md", help="Markdown file with the dem-summary markers")
    dt.set_defaults(func=_cmd_dem_tables)

    gt = sub.add_parser("grain-thinning", help="shear thinning below Pe_max, simulated grains against GITT")
    gt.add_argument("gitt", help="a GITT master-curve file (results/analysis/master_curve/<scene>/<flow curve>.nc)")
    gt.add_argument("--eps", type=float, help="restitution of the grains (default: the GITT file's)")
    gt.add_argument("--ratio", type=float, default=0.3, help="nominal Pe/Pe_max of the grains' state (default 0.3)")
    gt.set_defaults(func=_cmd_grain_thinning)

    cb = sub.add_parser("calibration-table", help="the calibration map of GITT, from the versioned calibration file")
    cb.add_argument("--write", action="store_true", help="rewrite the generated block of --doc")
    cb.add_argument("--doc", default="docs/liquid_gas.md", help="Markdown file with the calibration-table markers")
    cb.set_defaults(func=_cmd_calibration_table)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (errors in the inputs give 2)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, TypeError, KeyError, OSError) as exc:  # bad input: a message, never a traceback
        print(f"granflow: error: {_message(exc)}", file=sys.stderr)
        return 2
    except Exception as exc:  # noqa: BLE001 (anything else: still one line, with its type)
        print(f"granflow: error: {type(exc).__name__}: {_message(exc)}", file=sys.stderr)
        return 1


def _message(exc: BaseException) -> str:
    """The text of an exception (a FileNotFoundError with its path, a KeyError without quotes)."""
    if isinstance(exc, OSError) and exc.filename is not None:
        return f"{exc.strerror or exc}: {exc.filename}"
    if isinstance(exc, KeyError) and exc.args:
        return f"unknown key {exc.args[0]!r}"
    return str(exc)
