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
    p.add_argument("--output", required=True, help="state file (netCDF)")
    p.add_argument("--log", default=None, help="log file (rank 0)")
    return p


def main(argv: list[str] | None = None) -> int:
    """Run one state and write it (rank 0). Returns the exit code."""
    args = _parser().parse_args(argv)
    from .engine import open_lammps
    from .shear import ShearProtocol, run_shear
    from .steady_state import state_dataset, summarise
    from ..io import write_dataset
    from ..progress import configure_logging

    session = open_lammps()          # kept open: it finalises MPI at the end
    rank, size = int(session.extract_setting("world_rank")), int(session.extract_setting("world_size"))
    version = str(session.version())
    log = configure_logging(args.log if rank == 0 else None, "dem_run",
                            level=logging.INFO if rank == 0 else logging.WARNING)
    options = json.loads(args.protocol)
    protocol = ShearProtocol(**options)
    log.info("DEM state phi=%g eps=%g on %d MPI rank(s), protocol %s", args.phi, args.eps, size, protocol)
    run = run_shear(args.phi, args.eps, protocol, progress=rank == 0)
    summary = summarise(run, protocol)
    if rank == 0:
        log.info("mu = %.4f +- %.4f, Pe = %.4g, T = %.4g, power balance %.4f +- %.4f (dashpot alone %.3f +- %.3f), "
                 "relaxation strain %.2f, steady %s, homogeneous %s",
                 summary["mu"], summary["mu_err"], summary["pe"], summary["temperature"], summary["power_balance"],
                 summary["power_balance_err"], summary["power_balance_dashpot"], summary["power_balance_dashpot_err"],
                 summary["relaxation_strain"], summary["steady"], summary["homogeneous"])
        attrs = {"title": f"granflow DEM Bagnold state phi={args.phi:g} eps={args.eps:g}", "lammps_version": version,
                 **protocol.as_attrs()}
        write_dataset(state_dataset(summary, args.phi, args.eps, attrs, run), args.output,
                      config={"phi": args.phi, "eps": args.eps, "protocol": options}, history="snakemake rule dem_run")
        log.info("wrote %s", args.output)
    if size > 1:
        session.finalize()
    else:
        session.close()
    return 0


if __name__ == "__main__":  # pragma: no cover - exercised through mpiexec in tests/dem/test_run_state.py
    raise SystemExit(main())
