"""Rerun check: after an edit of any one package module, does ``snakemake -n`` schedule exactly the jobs
whose code imports it (and what depends on their outputs), nothing else?

On a finished workflow directory (results and ``.snakemake/metadata`` of a run with this checkout):

1. one dry run in-process records every rerun hash the rules compute and the modules behind it
   (:class:`granflow.pipeline.hashes.CodeHashes`);
2. the metadata of every output gives its rule, its ``code`` param and its inputs: the *predicted* set of
   an edit of module ``m`` is every output whose hash covers ``m``, plus every output downstream of one;
3. for every module, a copy of ``src/`` gets one line appended to that module and ``snakemake -n`` with
   ``PYTHONPATH`` on the copy lists the *scheduled* outputs.

It prints one line per module (predicted, scheduled, equal) and exits 1 on any difference.

Usage (from the repository root; the directory is e.g. a full reproduction)::

    nice -n 10 python tools/rerun_check.py /tmp/run [--configfile extra.yaml ...] [--only granflow.io ...]
"""

from __future__ import annotations

import argparse
import ast
import base64
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from granflow.pipeline.hashes import package_modules  # noqa: E402

_RECORD = """
import json, sys
from granflow.pipeline import hashes
seen = {}
digest = hashes.CodeHashes.digest
def recording(self, modules):
    modules = sorted(modules)
    value = digest(self, modules)
    seen[value] = modules
    return value
hashes.CodeHashes.digest = recording
from snakemake.cli import main
try:
    main(sys.argv[2:])
except SystemExit:
    pass
with open(sys.argv[1], "w") as f:
    json.dump(seen, f)
"""


def snakemake_args(workdir: Path, configfiles) -> list[str]:
    args = ["--snakefile", str(ROOT / "Snakefile"), "--directory", str(workdir)]
    if configfiles:
        args += ["--configfile", str(workdir / "config.yaml"), *map(str, configfiles)]
    return args


def recorded_hashes(workdir: Path, configfiles, env) -> dict[str, list[str]]:
    with tempfile.NamedTemporaryFile(suffix=".json") as out:
        subprocess.run([sys.executable, "-c", _RECORD, out.name, "-n", "--quiet", "all",
                        *snakemake_args(workdir, configfiles)], env=env, check=True, capture_output=True)
        return json.loads(Path(out.name).read_text())


def _literal(text):
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return text


def metadata(workdir: Path) -> dict[str, dict]:
    """output -> {rule, code (the param that is a recorded hash), inputs}."""
    out = {}
    for path in (workdir / ".snakemake" / "metadata").iterdir():
        name = base64.b64decode(path.name.replace("@", "/")).decode()
        record = json.loads(path.read_text())
        params = json.loads(record["params"]) if record.get("params") not in (None, "None") else []
        out[name] = {"rule": record["rule"], "params": [_literal(p) for p in params],
                     "inputs": ast.literal_eval(record["input"]) if record.get("input") else []}
    return out


def scheduled(workdir: Path, configfiles, env) -> set[str]:
    res = subprocess.run([sys.executable, "-m", "snakemake", "-n", *snakemake_args(workdir, configfiles)],
                         env=env, capture_output=True, text=True)
    if res.returncode:
        raise RuntimeError(res.stderr[-3000:])
    outputs = set()
    for line in res.stdout.splitlines():
        if line.startswith("    output: "):
            outputs.update(p.strip() for p in line[len("    output: "):].split(","))
    return outputs


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("workdir", type=Path)
    parser.add_argument("--configfile", nargs="*", default=[], type=Path)
    parser.add_argument("--only", nargs="*", help="modules to check (default: every module)")
    args = parser.parse_args(argv)
    workdir = args.workdir.resolve()
    configs = [c.resolve() for c in args.configfile]
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "src"
        shutil.copytree(ROOT / "src" / "granflow", src / "granflow", ignore=shutil.ignore_patterns("__pycache__"))
        env = {**os.environ, "PYTHONPATH": str(src)}
        hashes = recorded_hashes(workdir, configs, env)
        meta = metadata(workdir)
        covers = {out: set().union(*(hashes[p] for p in m["params"] if isinstance(p, str) and p in hashes)) for out, m in meta.items()}
        baseline = scheduled(workdir, configs, env)
        if baseline:
            raise SystemExit(f"{workdir} is not finished: {len(baseline)} outputs scheduled without an edit")
        modules = package_modules(src / "granflow")
        failures = 0
        for name in args.only or sorted(modules):
            path = modules[name]
            original = path.read_text()
            path.write_text(original + "\n# rerun_check edit\n")
            start = time.perf_counter()
            try:
                got = scheduled(workdir, configs, env)
            finally:
                path.write_text(original)
            predicted = {out for out, mods in covers.items() if name in mods}
            grown = True
            while grown:
                more = {out for out, m in meta.items() if out not in predicted and set(m["inputs"]) & predicted}
                grown, predicted = bool(more), predicted | more
            ok = got == predicted
            failures += not ok
            rules = sorted({meta[o]["rule"] for o in got if o in meta})
            print(f"{'ok  ' if ok else 'DIFF'} {name:40s} predicted {len(predicted):3d} scheduled {len(got):3d} "
                  f"({time.perf_counter() - start:.1f} s) {' '.join(rules)[:200]}", flush=True)
            if not ok:
                print(f"     only predicted: {sorted(predicted - got)[:8]}\n     only scheduled: {sorted(got - predicted)[:8]}")
        print(f"{failures} difference(s) over {len(args.only or modules)} modules")
        return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
