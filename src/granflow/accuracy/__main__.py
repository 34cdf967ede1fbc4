"""``python -m granflow.accuracy``: the accuracy study from the command line (the workflow runs it with
``snakemake -j2 accuracy``)."""

from __future__ import annotations

import argparse
import logging

import xarray as xr

from . import (combine, evaluate_settings, gas_scan_study, reference_run, study,
               summary_table)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(prog="python -m granflow.accuracy", description="granflow accuracy study (docs/numerics.md §4)")
    parser.add_argument("--config", default="config.yaml", help="the config whose accuracy: section is the study")
    sub = parser.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("reference", help="evaluate the reference setting at the hard points")
    p.add_argument("--out", required=True)
    p = sub.add_parser("study", help="one knob at a time against the reference")
    p.add_argument("--out", required=True)
    p.add_argument("--knobs", default=None, help="comma-separated subset of the configured knobs")
    p.add_argument("--reference", default=None, help="netCDF of a `reference` run to reuse")
    p = sub.add_parser("combine", help="join study parts")
    p.add_argument("parts", nargs="+")
    p.add_argument("--out", required=True)
    p = sub.add_parser("settings", help="named presets / settings against a study's reference")
    p.add_argument("--reference", required=True, help="study or reference netCDF")
    p.add_argument("--names", default="standard,precise", help="comma-separated preset names")
    p.add_argument("--extra", default=None, help="JSON {name: {knob: value}} of candidate settings")
    p.add_argument("--out", required=True)
    p = sub.add_parser("gas", help="gas-model minima against n_scan")
    p.add_argument("--out", required=True)
    p = sub.add_parser("table", help="print the markdown table of a study or settings netCDF")
    p.add_argument("path")
    p = sub.add_parser("tables", help="the generated accuracy blocks of README.md and docs/numerics.md "
                                      "(granflow.accuracy.tables, granflow.accuracy.knob_tables)")
    p.add_argument("--from", dest="source", default=None,
                   help="first rebuild src/granflow/data/accuracy_presets.nc (from DIR/presets.nc) and "
                        "accuracy_knobs.nc (from DIR/study.nc), each where it is there, with DIR/reference.nc")
    p.add_argument("--note", default="", help="with --from: how loaded the machine was during the run")
    p.add_argument("--write", action="store_true", help="rewrite the blocks of --doc and --readme (else print)")
    p.add_argument("--doc", default="docs/numerics.md")
    p.add_argument("--readme", default="README.md")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s")
    if args.cmd == "tables":
        _tables(args)
        return
    import yaml

    settings = yaml.safe_load(open(args.config))["accuracy"]   # the study settings live in config.yaml only
    cfg = {k: v for k, v in settings.items() if k not in ("parts", "gas", "presets_compared")}
    if args.cmd == "reference":
        reference_run(cfg).to_netcdf(args.out)
    elif args.cmd == "study":
        ref = xr.load_dataset(args.reference) if args.reference else None
        knobs = args.knobs.split(",") if args.knobs else None
        ds = study(cfg, knobs, ref)
        ds.to_netcdf(args.out)
        print(summary_table(ds))
    elif args.cmd == "combine":
        ds = combine([xr.load_dataset(p) for p in args.parts])
        ds.to_netcdf(args.out)
        print(summary_table(ds))
    elif args.cmd == "settings":
        import json

        settings = {n: n for n in args.names.split(",") if n}
        if args.extra:
            settings.update(json.loads(args.extra))
        ds = evaluate_settings(settings, xr.load_dataset(args.reference), cfg)
        ds.attrs["settings"] = str(ds.attrs["settings"])
        ds.to_netcdf(args.out)
        print(summary_table(ds))
    elif args.cmd == "gas":
        ds = gas_scan_study(settings["gas"])
        ds.to_netcdf(args.out)
        print(ds[["wall_time", "max_error_phi_min", "max_error_eps_threshold", "total_missed"]].to_dataframe().to_string())
    elif args.cmd == "table":
        print(summary_table(xr.load_dataset(args.path)))


def _tables(args) -> None:
    """The presets summary (:mod:`granflow.accuracy.tables`) and the one-knob summary (:mod:`.knob_tables`): rebuilt from the
    result files of ``--from`` where they are there, then their blocks written (``--write``) or printed."""
    from importlib import resources
    from pathlib import Path

    from ..io import write_dataset
    from . import knob_tables, tables

    if args.source:
        source = Path(args.source)
        history = f"python -m granflow.accuracy tables --from {args.source}"
        with xr.open_dataset(source / "reference.nc") as ref:
            ref = ref.load()
        if (source / "presets.nc").exists():
            with xr.open_dataset(source / "presets.nc") as presets:
                summary = tables.build(presets.load(), ref, note=args.note)
            with resources.as_file(tables.path()) as target:
                write_dataset(summary, target, history=history)
        if (source / "study.nc").exists():
            with xr.open_dataset(source / "study.nc") as study:
                summary = knob_tables.build(study.load(), ref, note=args.note)
            with resources.as_file(knob_tables.path()) as target:
                write_dataset(summary, target, history=history)
    if args.write:
        tables.write(args.doc, args.readme)
        knob_tables.write(args.doc)
        print(f"rewrote the accuracy blocks of {args.doc} and {args.readme}")
    else:
        print(tables.markdown(tables.load()), knob_tables.markdown(knob_tables.load()), sep="\n\n")

main()
