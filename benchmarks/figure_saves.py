"""Benchmark: saving a scene's figure to PNG and PDF with the layout solved in each save, or solved once.

A figure job draws a scene once and saves it twice (``results/figures/<scene>.png`` and ``.pdf``).  With the
constrained layout, every ``savefig`` solves the layout again (text extents, tick labels, a few draw passes).
:func:`granflow.plotting.base.save_figure` solves it in the first save and keeps the axes positions for the
second.  This prints, per scene, the median CPU seconds of both ways of saving (repeats alternating, each on a
freshly drawn figure, in this run) and their ratio, and the largest shift of an axes edge between the two
layouts (figure coordinates).

Needs a finished reproduction: run it in its directory (``config.yaml`` and a complete ``results/``), or give
``--workdir`` (e.g. the one ``python benchmarks/reproduction.py --workdir DIR`` keeps).
Run: ``python benchmarks/figure_saves.py [--workdir DIR] [--repeats 5] [--scenes figMas85 regime_map_gas ...]``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from granflow.pipeline.plan import Plan
from granflow.pipeline.workflow_config import load_config
from granflow.plotting.base import SceneData, save_figure
from granflow.plotting.figure import resolve_draw

ROOT = Path(__file__).resolve().parents[1]
SCENES = ["figMas85", "regime_map_gas", "toy_model_fit", "figMu85", "figLun1"]


def _solved_each_time(fig, paths) -> None:
    for path in paths:
        fig.savefig(path, dpi=150)


def _positions(fig) -> np.ndarray:
    return np.array([ax.get_position().bounds for ax in fig.axes])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workdir", type=Path, default=Path.cwd(), help="a finished run: config.yaml, results/")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--scenes", nargs="+", default=SCENES)
    args = parser.parse_args()
    os.chdir(args.workdir)
    plan = Plan(load_config(["config.yaml"], ROOT / "workflow"))
    out = Path(tempfile.mkdtemp(prefix="granflow-figure-saves-"))
    paths = [out / "figure.png", out / "figure.pdf"]
    print(f"{'scene':24s} {'solved each save':>17s} {'solved once':>12s} {'ratio':>6s} {'axes shift':>10s}")
    for name in args.scenes:
        scene = plan.scenes[name]
        data = SceneData.load(scene, plan.scene_inputs(name))
        draw = resolve_draw(scene.draw)
        times = {"each": [], "once": []}
        for _ in range(args.repeats):
            for way, save in (("each", _solved_each_time), ("once", save_figure)):
                fig = draw(data)
                start = time.process_time()
                save(fig, paths)
                times[way].append(time.process_time() - start)
        fig = draw(data)
        fig.savefig(paths[0], dpi=150)
        first = _positions(fig)
        fig.savefig(paths[1], dpi=150)
        shift = float(np.abs(_positions(fig) - first).max())
        each, once = statistics.median(times["each"]), statistics.median(times["once"])
        print(f"{name:24s} {each:15.2f} s {once:10.2f} s {once / each:6.2f} {shift:10.4f}")


if __name__ == "__main__":
    main()
