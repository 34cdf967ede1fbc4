"""LAMMPS domain decomposition: wall time of one sheared state on 1 and 2 MPI ranks (docs/dem.md §6).

At about 1,000, 4,000 and 9,000 spheres (phi = 0.4, eps = 0.85, the production contact law), each run
inserts the spheres at phi = 0.3, compresses them to 0.4 and shears them for a fixed number of steps;
only the sheared steps are timed. Each rank count runs with its own LAMMPS settings
(``granflow.dem.shear.decomposition_settings``: Newton flag and neighbour skin), as in production; a third
run gives one rank the two-rank skin (with Newton's third law on, which one rank never loses by), so
that the speedup is also given against the best one-rank settings measured. The
three alternate, ``--repeats`` times; the medians and their ratios are printed. The machine is shared:
run it idle.

    python benchmarks/dem_ranks.py [--repeats 3] [--steps 3000] [--n 1000 4000 9000]
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
import statistics
import subprocess
import sys
import time


def worker(n: int, steps: int, newton: str, skin: float) -> None:
    """One rank of a run (started by mpiexec) with that Newton flag and skin: rank 0 prints the seconds
    of the sheared steps."""
    from granflow.dem.contact import HookeanContact
    from granflow.dem.engine import open_lammps
    from granflow.dem.protocol import ShearProtocol, target_shear_rate
    from granflow.dem.shear import _setup

    phi, eps = 0.4, 0.85
    box = (n * math.pi / 6.0 / phi) ** (1.0 / 3.0)
    protocol = ShearProtocol(box=box, kn=4.0e5, compress_time=1.0, start_temperature=0.6)
    contact = HookeanContact(eps, protocol.kn)
    dt = contact.contact_time / protocol.steps_per_contact
    lmp = open_lammps()
    _setup(lmp, phi, contact, protocol, dt, settings=(newton, skin))
    gammadot = target_shear_rate(phi, eps)
    lmp.commands_string(f"velocity all ramp vx 0 {gammadot * box} y 0 {box} sum yes units box\n"
                        f"fix shear all deform 1 xy erate {gammadot} remap v flip yes\nrun 200")
    start = time.perf_counter()
    lmp.command(f"run {steps}")
    seconds = time.perf_counter() - start
    if lmp.extract_setting("world_rank") == 0:
        print(json.dumps({"n": int(lmp.get_natoms()), "seconds": seconds}), flush=True)
    if lmp.extract_setting("world_size") > 1:
        lmp.finalize()


def _run(ranks: int, n: int, steps: int, settings: tuple[str, float]) -> dict:
    mpiexec = shutil.which("mpiexec")
    out = subprocess.run([mpiexec, "-n", str(ranks), sys.executable, __file__, "--worker", str(n), str(steps),
                          *map(str, settings)],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--steps", type=int, default=3000)
    p.add_argument("--n", type=int, nargs="+", default=[1000, 4000, 9000])
    p.add_argument("--worker", nargs=4, help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.worker:
        n, steps, newton, skin = args.worker
        worker(int(n), int(steps), newton, float(skin))
        return
    from granflow.dem.shear import decomposition_settings

    multi = decomposition_settings(2)
    runs = {"1 rank": (1, decomposition_settings(1)), "2 ranks": (2, multi), "1 rank, 2-rank skin": (1, ("on", multi[1]))}
    print(f"{'spheres':>8} {'1 rank (s)':>11} {'2 ranks (s)':>12} {'speedup':>8} {'1 rank, 2-rank skin (s)':>24}"
          f" {'speedup against it':>19}   (medians of {args.repeats})")
    for n in args.n:
        times = {name: [] for name in runs}
        for _ in range(args.repeats):
            for name, (ranks, settings) in runs.items():
                result = _run(ranks, n, args.steps, settings)
                times[name].append(result["seconds"])
        one, two, same = (statistics.median(times[name]) for name in runs)
        print(f"{result['n']:>8} {one:>11.2f} {two:>12.2f} {one / two:>8.2f} {same:>24.2f} {same / two:>19.2f}", flush=True)


if __name__ == "__main__":
    main()
