"""Snakemake adapter: one phi slab of a GITT dataset (Bagnold, fixed-Pe or flow-curve grid) -> results/gitt/slabs/...,
or the whole dataset results/gitt/<run>/<stem>.nc when it is one slab.

The work is in :func:`main`, run only when this file is the main script: with ``gitt.scheduler:
processes`` every spawned dask worker re-imports it (without the injected ``snakemake`` object).
"""

import json

import numpy as np

from granflow.api import evaluate
from granflow.bagnold_state import bagnold
from granflow.gitt.rheology import Accuracy
from granflow.gitt.switches import Switches
from granflow.io import write_dataset
from granflow.progress import configure_logging


def main(smk) -> None:
    """Compute the slab ``smk.params.job`` and write ``smk.output[0]``; progress and any traceback go to
    ``smk.log[0]``."""
    log = configure_logging(smk.log[0], f"gitt.{smk.rule}")
    job = smk.params.job
    gitt_cfg = smk.config.get("gitt") or {}
    scheduler = gitt_cfg.get("scheduler", "synchronous")  # execution only: deliberately not a rule param
    threads = int(smk.threads)
    phi, eps = np.asarray(job["phi"]), float(job["eps"])
    accuracy = Accuracy.from_dict(job["accuracy"])
    log.info("%s %s eps=%g: %d phi %s, scheduler %s (%d thread(s)), accuracy %s, switches %s", job["run"],
             job["effect"], eps, phi.size, phi.tolist(), scheduler, threads, accuracy.to_dict(), job["switches"])
    common = dict(effect=job["effect"], scheduler=scheduler, num_workers=threads)
    if job["run"] == "bagnold":
        ds = bagnold("gitt", phi, [eps], accuracy=accuracy, **common, **job["switches"])
        title = f"granflow GITT Bagnold points, effect {job['effect']}, eps = {eps:g}"
    elif job["run"] == "flow_curve":
        from granflow.gitt.flowcurve import flow_curves

        ds = flow_curves(phi, eps, np.asarray(job["ratios"]), effect=job["effect"], switches=Switches(**job["switches"]),
                         accuracy=accuracy, scheduler=scheduler, num_workers=threads)
        title = f"granflow GITT flow curves mu(Pe) below the Bagnold point, effect {job['effect']}, eps = {eps:g}"
    else:
        ds = evaluate("gitt", phi, [eps], np.asarray(job["pe"]), keep_correlators=job["correlators"], accuracy=accuracy,
                      **common, **job["switches"])
        title = f"granflow GITT at fixed Pe {job['pe']}, effect {job['effect']}, eps = {eps:g}"
    ds.attrs.update(title=title, gitt_run=job["run"], gitt_accuracy=json.dumps(job["accuracy"], sort_keys=True),
                    gitt_switches=json.dumps(job["switches"], sort_keys=True), dask_scheduler=scheduler)
    n_bad = int((~ds["converged"].values).sum())
    log.info("done: %d of %d points converged, wall time %.1f s summed over points, statuses %s",
             ds["converged"].size - n_bad, ds["converged"].size, float(ds["wall_time"].sum()),
             dict(zip(*np.unique(ds["status"].values, return_counts=True))))
    if n_bad:
        log.warning("%d point(s) not converged (kept, flagged by converged/status)", n_bad)
    part = f"slab {job['slab']} of {job['stem']}" if "slab" in job else f"{job['stem']} in one job"
    write_dataset(ds, smk.output[0], config=job, history=f"snakemake rule {smk.rule}, {part}")
    log.info("wrote %s", smk.output[0])


if __name__ == "__main__":  # not when a spawned dask worker (scheduler: processes) re-imports this file
    main(snakemake)  # noqa: F821 (injected by Snakemake)
