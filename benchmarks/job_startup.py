"""What a workflow job costs before its first log line: the adapters of workflow/scripts/ against a baseline revision.

Every job of ``snakemake -j2`` (rule ``all``) is a fresh interpreter that unpickles Snakemake's ``snakemake`` object
(the script preamble), imports its adapter's modules, sets up its log and opens its inputs before it logs anything:
``python benchmarks/reproduction.py --startup DIR`` measured 130 of the run's ~500 CPU-s there.  This benchmark
times that part alone, per adapter, for the code of this checkout and of a baseline revision in the same run:

* The jobs are the real ones: the DAG of ``all`` is built with Snakemake's API from this checkout's Snakefile and
  ``config.yaml`` in a temporary directory, and one job per rule (a few figures: ``--figures``) is kept.  Its inputs
  are copied there from ``--results`` (a finished run's ``results/``, only read; default: this checkout's).
* Each job runs as Snakemake runs a script: a file with the statements of Snakemake's preamble
  (``snakemake.script.PythonScript.generate_preamble``: the pickled ``snakemake`` object) followed by the adapter
  (``workflow/scripts/<name>.py`` of the checkout, or of ``--baseline`` with that revision's ``src/`` on
  ``PYTHONPATH``, both unpacked by ``git archive``).  The first log record of level INFO or above ends the
  interpreter (``os._exit``): wall and CPU time (user + system) of the whole process are the job's start-up.
  Most jobs compute nothing before that line; none writes anything but its log.
* Repeats alternate baseline and current after one untimed warm-up of each (bytecode and numba caches); medians.
* ``--whole``: the jobs run to their end instead (chosen with ``--rules``: a GITT or reconstruction job computes for
  seconds to a minute).
* The total weighs each rule's median CPU-s by its number of jobs in ``all`` (figures: the median of the figures
  timed).  A job whose first log line comes only at its end (``claims``) is timed whole.

Run: ``nice -n 10 python benchmarks/job_startup.py --results DIR/results [--baseline REV] [--repeats 5]
[--figures figMu85 figLun1 ...] [--rules figure kinetic_model ...] [--whole] [--keep]`` (about 8 min at 5 repeats;
default baseline: where HEAD left ``main``).  The machine is shared: the load average before and after is printed.
"""

from __future__ import annotations

import argparse
import io
import os
import pickle
import resource
import shutil
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: one scene figure per drawing module of the scenes (a figure drawn from named datasets, e.g. validity_map, logged
#: nothing before its save until 2026-12-22: against an older baseline its "start-up" includes drawing and saving)
FIGURES = ("figLun1", "figMu85", "figPhi", "figMas85", "regime_map", "quiescent_correlators")
#: the first log record at INFO or above ends the job (appended after Snakemake's preamble)
HOOK = """
import logging as _bench_logging, os as _bench_os
_bench_handle = _bench_logging.Logger.handle
def _bench_first_line(self, record):
    if record.levelno >= _bench_logging.INFO:
        _bench_os._exit(0)
    return _bench_handle(self, record)
_bench_logging.Logger.handle = _bench_first_line
"""


def unpack(rev: str, dest: Path) -> Path:
    """``src/`` and ``workflow/scripts/`` of git revision ``rev`` in ``dest`` (``git archive``)."""
    data = subprocess.run(["git", "-C", str(ROOT), "archive", rev, "src", "workflow/scripts"], check=True,
                          capture_output=True).stdout
    with tarfile.open(fileobj=io.BytesIO(data)) as tar:
        tar.extractall(dest, filter="data")
    return dest


def _git(*args: str) -> str:
    return subprocess.run(["git", "-C", str(ROOT), *args], check=True, capture_output=True, text=True).stdout.strip()


def dag_jobs(workdir: Path) -> tuple[list, dict]:
    """Every job of the rule ``all`` (forced), built by Snakemake from this checkout's Snakefile in ``workdir``, and
    the config Snakemake hands to them."""
    from snakemake.api import SnakemakeApi
    from snakemake.settings.types import ConfigSettings, DAGSettings, OutputSettings, ResourceSettings

    with SnakemakeApi(OutputSettings(quiet=None)) as api:
        wf = api.workflow(resource_settings=ResourceSettings(cores=1), snakefile=ROOT / "Snakefile", workdir=workdir,
                          config_settings=ConfigSettings(configfiles=[ROOT / "config.yaml"]))
        dag = wf.dag(dag_settings=DAGSettings(forceall=True))
        workflow = wf._workflow  # the API builds a DAG only to run or print it: its own steps, as printdag does
        workflow.dag_settings = dag.dag_settings
        workflow._prepare_dag(forceall=True, ignore_incomplete=True, lock_warn_only=True, nolock=True)
        workflow._build_dag()
        return [j for j in workflow.dag.jobs if j.rule.name != "all"], workflow.config


def job_script(job, config: dict, scripts: Path, whole: bool = False) -> str:
    """The file Snakemake would run for ``job`` with the adapter of ``scripts``: its preamble, the hook (unless
    ``whole``: the job runs to its end), the adapter."""
    from snakemake.iocontainers import Snakemake
    from snakemake.script import get_snakemake_searchpaths

    name = Path(job.rule.script).name
    smk = Snakemake(job.input, job.output, job.params, job.wildcards, job.threads, job.resources, job.log, config,
                    job.rule.name, None, str(scripts))
    preamble = (f"import sys; sys.path.extend({get_snakemake_searchpaths() + [str(scripts)]!r}); import pickle; "
                f"snakemake = pickle.loads({pickle.dumps(smk, protocol=4)!r}); from snakemake.logging import logger; "
                f"from snakemake.iocontainers import Snakemake; __real_file__ = __file__; __file__ = "
                f"{str(scripts / name)!r};\n")
    return preamble + ("" if whole else HOOK) + (scripts / name).read_text()


def run_once(script: Path, workdir: Path, src: Path) -> tuple[float, float]:
    """Wall and CPU seconds of ``python script`` in ``workdir`` with ``src`` first on the path."""
    env = dict(os.environ, PYTHONPATH=str(src))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    proc = subprocess.run([sys.executable, str(script)], cwd=workdir, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode:
        raise RuntimeError(f"{script.name} failed (exit code {proc.returncode}):\n{proc.stderr[-3000:]}")
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def family(rule: str) -> str:
    return "figure" if rule.startswith("figure_") else rule


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--baseline", default=None, help="git revision of the baseline (default: where HEAD left main)")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--results", type=Path, default=ROOT / "results",
                        help="a finished run's results/ to copy the inputs from (only read; default: this checkout's)")
    parser.add_argument("--figures", nargs="*", default=list(FIGURES), help="the scenes whose figure jobs are timed")
    parser.add_argument("--rules", nargs="*", help="only these rules (figure: the --figures)")
    parser.add_argument("--whole", action="store_true",
                        help="run each job to its end (its outputs go to the temporary directory): what a change "
                             "saves over the whole job, e.g. an import no longer made after the first log line")
    parser.add_argument("--keep", action="store_true", help="keep the temporary directory (to profile its job scripts)")
    args = parser.parse_args(argv)
    args.baseline = args.baseline or _git("merge-base", "HEAD", "main")

    tmp = Path(tempfile.mkdtemp(prefix="granflow-startup-"))
    try:
        workdir = tmp / "work"
        workdir.mkdir()
        jobs, config = dag_jobs(workdir)
        counts = Counter(family(j.rule.name) for j in jobs)
        chosen, seen = [], set()
        for job in sorted(jobs, key=lambda j: j.rule.name):
            fam = family(job.rule.name)
            if (fam == "figure" and job.rule.name.removeprefix("figure_") not in args.figures) or \
                    (fam != "figure" and fam in seen) or (args.rules and fam not in args.rules):
                continue
            seen.add(fam)
            chosen.append(job)
        for job in chosen:
            for path in job.input:
                target = workdir / path
                if not target.exists() and (args.results / Path(path).relative_to("results")).exists():
                    target.parent.mkdir(parents=True, exist_ok=True)
                    shutil.copy2(args.results / Path(path).relative_to("results"), target)
        base = unpack(args.baseline, tmp / "baseline")
        sides = {"baseline": (base / "src", base / "workflow" / "scripts"),
                 "current": (ROOT / "src", ROOT / "workflow" / "scripts")}
        scripts = {}
        (workdir / ".snakemake" / "scripts").mkdir(parents=True, exist_ok=True)
        for i, job in enumerate(chosen):
            for side, (src, folder) in sides.items():
                path = workdir / ".snakemake" / "scripts" / f"tmp{i:02d}_{side}.{Path(job.rule.script).name}"
                path.write_text(job_script(job, config, folder, args.whole))
                scripts[job.rule.name, side] = (path, src)
        changes = " + uncommitted changes" if _git("status", "--porcelain", "src", "workflow") else ""
        print(f"baseline {_git('rev-parse', '--short', args.baseline)}, current {ROOT} (HEAD "
              f"{_git('rev-parse', '--short', 'HEAD')}{changes}); {args.repeats} repeats; load average before "
              f"{os.getloadavg()[0]:.2f}")
        times = {key: [] for key in scripts}
        for key, (path, src) in scripts.items():  # warm-up: bytecode of both trees, numba caches
            run_once(path, workdir, src)
        for _ in range(args.repeats):
            for job in chosen:
                for side in (("baseline", "current") if _ % 2 == 0 else ("current", "baseline")):
                    path, src = scripts[job.rule.name, side]
                    times[job.rule.name, side].append(run_once(path, workdir, src))
        print("\n| job (script) | wall baseline | wall current | ratio | CPU baseline | CPU current | ratio |")
        print("|---|---|---|---|---|---|---|")
        cpu = {}
        for job in chosen:
            b = [statistics.median(x) for x in zip(*times[job.rule.name, "baseline"])]
            c = [statistics.median(x) for x in zip(*times[job.rule.name, "current"])]
            cpu.setdefault(family(job.rule.name), []).append((b[1], c[1]))
            print(f"| `{job.rule.name}` ({Path(job.rule.script).name}) | {b[0]:.2f} s | {c[0]:.2f} s | "
                  f"{c[0] / b[0]:.2f} | {b[1]:.2f} s | {c[1]:.2f} s | {c[1] / b[1]:.2f} |")
        print("\n| rule | jobs in all | CPU-s baseline | CPU-s current | saved |\n|---|---|---|---|---|")
        total_b = total_c = 0.0
        for fam, pairs in cpu.items():
            b, c = (counts[fam] * statistics.median(x) for x in zip(*pairs))
            total_b, total_c = total_b + b, total_c + c
            print(f"| `{fam}` | {counts[fam]} | {b:.1f} | {c:.1f} | {b - c:.1f} |")
        timed = sum(counts[f] for f in cpu)
        print(f"| the {timed} jobs of these rules (of {len(jobs)}) | {timed} | {total_b:.1f} | {total_c:.1f} | "
              f"{total_b - total_c:.1f} |")
        print(f"\nload average after {os.getloadavg()[0]:.2f}")
    finally:
        if args.keep:
            print(f"kept {tmp}")
        else:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
