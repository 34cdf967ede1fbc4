"""Run independent points of a model slab with dask, logging progress with elapsed time and ETA.

One Snakemake job computes a slab (e.g. one phi, all eps and Pe); inside it the points are spread
with dask.  ``scheduler`` selects the executor: ``"synchronous"`` (in-process loop), ``"threads"``,
``"processes"`` (local), or ``"distributed"`` (a dask.distributed cluster: the address is read from
the ``DASK_SCHEDULER_ADDRESS`` environment variable / dask config, so a cluster run needs no code
change).  Results come back in input order; the caller writes them once, from the main thread.
"""

from __future__ import annotations

import logging
import time
from typing import Callable, Sequence

__all__ = ["map_points", "SCHEDULERS"]

log = logging.getLogger(__name__)

SCHEDULERS = ("synchronous", "threads", "processes", "distributed")


class _Progress:
    """Log one line per finished point (at most every ``every`` seconds) with elapsed time and ETA."""

    def __init__(self, total: int, label: str, every: float = 5.0):
        self.total, self.label, self.every = total, label, every
        self.done = 0
        self.start = time.perf_counter()
        self.last = -every

    def tick(self, n: int = 1) -> None:
        self.done += n
        now = time.perf_counter() - self.start
        if now - self.last >= self.every or self.done == self.total:
            self.last = now
            eta = now / self.done * (self.total - self.done)
            log.info("%s: %d/%d points, %.1f s elapsed, ETA %.1f s", self.label, self.done, self.total, now, eta)


def map_points(func: Callable, items: Sequence, scheduler: str = "synchronous", num_workers: int | None = None,
               label: str = "points") -> list:
    """``[func(item) for item in items]``, computed by ``scheduler`` (see module docstring)."""
    if scheduler not in SCHEDULERS:
        raise ValueError(f"scheduler must be one of {SCHEDULERS}, got {scheduler!r}")
    progress = _Progress(len(items), label)
    if scheduler == "synchronous" or len(items) <= 1:
        out = []
        for item in items:
            out.append(func(item))
            progress.tick()
        return out
    import dask

    if scheduler == "distributed":
        from dask.distributed import Client, as_completed

        with Client() as client:
            futures = client.map(func, list(items), pure=False)
            index = {f.key: i for i, f in enumerate(futures)}
            out = [None] * len(items)
            for fut in as_completed(futures):
                out[index[fut.key]] = fut.result()
                progress.tick()
            return out
    from dask.callbacks import Callback

    class _Tick(Callback):
        def _posttask(self, key, result, dsk, state, worker_id):
            progress.tick()

    tasks = [dask.delayed(func, pure=False)(item) for item in items]
    with _Tick():
        return list(dask.compute(*tasks, scheduler=scheduler, num_workers=num_workers))
