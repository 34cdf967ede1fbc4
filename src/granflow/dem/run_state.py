"""One sheared state on ``n`` MPI ranks: ``mpiexec -n <ranks> python -m granflow.dem.run_state ...``.

LAMMPS's Python module is launched the way its manual describes for parallel runs: the same Python
program on every rank, each creating its LAMMPS instance on ``MPI_COMM_WORLD`` (the library initialises
MPI itself; no extra binding is needed). Every rank runs :func:`~granflow.dem.shear.run_shear` (the
snapshots are gathered, so the analysis is the same on each); rank 0 logs and writes the state file.
Without ``mpiexec`` the program runs on one rank.

The Snakemake rule ``dem_run`` calls it with ``threads`` ranks (docs/dem.md §6).
"""

from __future__ import annotations

import argparse
import json
import logging

__all__ = ["main"]


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m granflow.dem.run_state", description=__doc__.splitlines()[0])
    p.add_argument("--phi", type=float, required=True, help="packing fraction")
    p.add_argument("--eps", type=float, required=True, help="restitution coefficient")
    p.add_argument("--protocol", default="{}", help="ShearProtocol keyword arguments as JSON")
    p.add_argument("--driven", default=None,
                   help="a driven state below the Bagnold point (granflow.dem.driven_run): JSON with 'ratio' = Pe/Pe_max "
                        "and the DrivenSettings fields")
    p.add_argument("--reference", default=None, help="DEM Bagnold reference of Pe_max (default the package's)")
    p.add_argument("--output", required=True, help="state file (netCDF)")
    p.add_argument("--log", default=None, help="log file (rank 0)")
    return p


def main(argv: list[str] | None = None) -> int:
    """Run one state and write it (rank 0). Returns the exit code."""
    args = _parser().parse_args(argv)
    from .engine import open_lammps
    from .protocol import ShearProtocol
    from .shear import run_shear
    from .steady_state import state_dataset, summarise
    from ..io import write_dataset
    from ..progress import configure_logging

    session = open_lammps()          # kept open: it finalises MPI at the end
    rank, size = int(session.extract_setting("world_rank")), int(session.extract_setting("world_size"))
    version = str(session.version())
    log = configure_logging(args.log if rank == 0 else None, "dem_run",
                            level=logging.INFO if rank == 0 else logging.WARNING)
    options = json.loads(args.protocol)
    driven = _driven(args, options) if args.driven else {}
    protocol = ShearProtocol(**driven.get("protocol", options))
    log.info("DEM state phi=%g eps=%g on %d MPI rank(s), protocol %s%s", args.phi, args.eps, size, protocol,
             f", driven: {driven['attrs']}" if driven else "")
    run = run_shear(args.phi, args.eps, protocol, progress=rank == 0, gammadot=driven.get("gammadot"),
                    driving=driven.get("driving"))
    summary = summarise(run, protocol)
    if rank == 0:
        log.info("mu = %.4f +- %.4f, Pe = %.4g, T = %.4g, P_D/(nT omega_c) = %.4g +- %.2g, power balance %.4f +- %.4f "
                 "(dashpot alone %.3f +- %.3f), relaxation strain %.2f, steady %s, homogeneous %s",
                 summary["mu"], summary["mu_err"], summary["pe"], summary["temperature"], summary["power_fluidisation"],
                 summary["power_fluidisation_err"], summary["power_balance"],
                 summary["power_balance_err"], summary["power_balance_dashpot"], summary["power_balance_dashpot_err"],
                 summary["relaxation_strain"], summary["steady"], summary["homogeneous"])
        kind = "driven" if driven else "Bagnold"
        attrs = {"title": f"granflow DEM {kind} state phi={args.phi:g} eps={args.eps:g}", "lammps_version": version,
                 **protocol.as_attrs(), **driven.get("attrs", {})}
        write_dataset(state_dataset(summary, args.phi, args.eps, attrs, run), args.output,
                      config={"phi": args.phi, "eps": args.eps, "protocol": options}, history="snakemake rule dem_run")
        log.info("wrote %s", args.output)
    if size > 1:
        session.finalize()
    else:
        session.close()
    return 0


def _driven(args, options: dict) -> dict:
    """Shear rate, driving, protocol and attributes of a driven state (``--driven``)."""
    import xarray as xr
    from .driven_run import DrivenSettings, driven_protocol, driven_state
    from .reference import load

    spec = json.loads(args.driven)
    settings = DrivenSettings.from_config(spec)
    if args.reference:
        with xr.open_dataset(args.reference) as ds:
            reference = ds.load()
    else:
        reference = load()
    seed = int(options.get("seed", 12345)) + 7
    pe, gammadot, driving = driven_state(args.phi, args.eps, float(spec["ratio"]), reference, settings, seed)
    attrs = {"driven_phi": args.phi, "driven_eps": args.eps, "driven_ratio": float(spec["ratio"]), "driven_pe": pe,
             **{f"driven_{k}": v for k, v in vars(settings).items()}, **driving.as_attrs()}
    return {"gammadot": gammadot, "driving": driving, "protocol": driven_protocol(options, pe, settings), "attrs": attrs}


if __name__ == "__main__":  # pragma: no cover - exercised through mpiexec in tests/dem/test_run_state.py
    raise SystemExit(main())
