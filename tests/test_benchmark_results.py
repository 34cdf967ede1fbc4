"""Benchmark numbers quoted in the docs are generated from the benchmarks' saved result files
(benchmarks/results/), never typed: each block is what its ``--write`` command writes today."""

import importlib.util
import json
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "benchmarks"))  # the scripts import benchmarks/saved_runs.py


def _script(name):
    spec = importlib.util.spec_from_file_location(name, REPO / "benchmarks" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_dry_run_table_is_made_from_the_run():
    dry_run = _script("dry_run")
    run = {"measured": "2026-12-22T08:40:00+00:00", "commit": "abc" * 8, "repeats": 3, "nice": "niceness 10",
           "load_before": [0.5, 1, 1], "load_after": [0.7, 1, 1],
           "times": {"the whole workflow": [[2.5, 2.4], [2.6, 2.5], [2.7, 2.6]],
                     "a one-rule Snakefile, same config": [[1.5, 1.5], [1.6, 1.6], [1.9, 1.7]]}}
    table = dry_run.markdown(run)
    assert "| the whole workflow | 2.60 s | 2.50 s | 2.70 s | 2.50 s | 2.40 s | 2.60 s |" in table
    assert "1.00 s wall, 0.90 s CPU" in table and "load average 0.50 before, 0.70 after" in table


def test_the_dry_run_block_is_current():
    """Run `python benchmarks/dry_run.py --write` after saving a run (`--save` does both)."""
    dry_run = _script("dry_run")
    block = dry_run.markdown(_script("saved_runs").load(dry_run.RESULT))
    begin, end = dry_run.MARKERS
    assert f"{begin}\n\n{block}\n\n{end}" in (REPO / "benchmarks" / "README.md").read_text()



def test_the_reproduction_table_sums_the_jobs_of_each_rule(tmp_path):
    import base64

    reproduction = _script("reproduction")
    meta = tmp_path / ".snakemake" / "metadata"
    meta.mkdir(parents=True)
    jobs = [("results/kinetic/maxwell.nc", "kinetic_model", "1", 0.0, 4.0),
            ("results/kinetic/bgk.nc", "kinetic_model", "2", 1.0, 3.0),
            ("results/figures/a.png", "figure_a", "3", 5.0, 7.5), ("results/figures/a.pdf", "figure_a", "3", 5.0, 7.5),
            ("results/figures/b.png", "figure_b", "4", 6.0, 6.5)]
    for path, rule, job, start, end in jobs:
        name = base64.b64encode(path.encode()).decode().replace("/", "@")
        (meta / name).write_text(json.dumps({"rule": rule, "job_hash": job, "starttime": start, "endtime": end}))
    rows = reproduction.by_rule(reproduction.job_times(tmp_path))
    assert rows == [{"rule": "kinetic_model", "jobs": 2, "seconds": 6.0, "longest": 4.0},
                    {"rule": "figure_* (one rule per figure)", "jobs": 2, "seconds": 3.0, "longest": 2.5}]
    run = {"measured": "2026-12-22T08:40:00+00:00", "commit": "abc" * 8, "jobs": 2, "config": [],
           "load_before": [0.5, 1, 1], "load_after": [1.5, 1, 1], "wall": 100.0, "cpu": 150.0, "rules": rows}
    table = reproduction.markdown(run)
    assert "ran 4 jobs in **1 min 40 s** (150 CPU-s; 9 job-seconds)" in table
    assert "| `kinetic_model` | 2 | 6 | 67 % | 4.0 s |" in table


def test_the_reproduction_block_is_current():
    """Run `python benchmarks/reproduction.py --write` after saving a run (`--save` does both); without a saved
    run the block says so."""
    reproduction = _script("reproduction")
    block = reproduction.markdown(_script("saved_runs").load(reproduction.RESULT))  # None: says there is no run yet
    begin, end = reproduction.MARKERS
    assert f"{begin}\n\n{block}\n\n{end}" in (REPO / "README.md").read_text()


def test_the_start_up_of_a_job_is_its_time_before_the_log_begins(tmp_path):
    reproduction = _script("reproduction")
    meta = tmp_path / ".snakemake" / "metadata"
    meta.mkdir(parents=True)
    (tmp_path / "results/logs").mkdir(parents=True)
    for name, rule, seconds, stamps in (("a", "figure_x", 3.0, [0.02, 1.0]), ("b", "figure_y", 2.5, [0.5]),
                                        ("c", "gitt_bagnold_full", 10.0, [0.01, 8.5]), ("d", "claims", 4.0, [])):
        log = f"results/logs/{name}.log"
        (tmp_path / log).write_text("".join(f"12:00:00 [{t:9.2f}s] INFO x: line\n" for t in stamps))
        (meta / name).write_text(json.dumps({"rule": rule, "job_hash": name, "starttime": 100.0,
                                             "endtime": 100.0 + seconds, "log": [log]}))
    rows = {r["rule"]: r for r in reproduction.startup(tmp_path)}
    assert set(rows) == {"figure_* (one rule per figure)", "gitt_bagnold_full"}   # no log line: left out
    figures = rows["figure_* (one rule per figure)"]
    assert figures["jobs"] == 2 and figures["startup"] == 4.0 and figures["median"] == 2.0 and figures["logged"] == 1.5
    assert rows["gitt_bagnold_full"]["startup"] == 1.5
