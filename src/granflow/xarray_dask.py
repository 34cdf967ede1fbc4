"""xarray's test "is this a dask array?" without importing dask's array module before anything uses it.

xarray asks ``isinstance(data, array_type("dask"))`` whenever it builds a variable from numpy data (decoding a
string variable, a ``.sel`` to a scalar, ...), and the first time it imports ``dask.array`` to get that type when
dask is installed: about 0.45 s of a job's start-up on this machine (dask's array module imports scipy.sparse and
scipy.fft), in the many jobs that never make a dask array (every figure, the assemblies, the analyses;
``benchmarks/job_startup.py``).  An object is an instance of ``dask.array.Array`` only if ``dask.array.core``
defined that class, i.e. was imported; until then the answer is "no" for every object without importing it.

:func:`defer` puts that answer in xarray's cache of duck-array modules (``xarray.namedarray.pycompat``): the
dask entry gives no type while ``dask.array.core`` is not imported, and hands over to xarray's own entry as soon as
it is (a dask scheduler, ``.chunk()``, ``open_dataset(chunks=...)``).  If xarray has no such cache (another
version), nothing changes but the start-up.
"""

from __future__ import annotations

import sys

__all__ = ["defer"]


class _DeferredDask:
    """xarray's cache entry of dask (``DuckArrayModule("dask")``) that imports nothing before dask.array is imported."""

    def __init__(self, cache: dict, module_class: type):
        self._cache, self._module_class = cache, module_class

    def _real(self):
        """xarray's own entry, put in the cache in place of this one."""
        real = self._module_class("dask")
        self._cache["dask"] = real
        return real

    @property
    def type(self) -> tuple:
        """``(dask.array.Array,)`` once dask's array class exists, else ``()`` (no object can be one)."""
        core = sys.modules.get("dask.array.core")
        if core is None or not hasattr(core, "Array"):
            return ()
        if hasattr(sys.modules.get("dask.array"), "Array"):  # dask.array fully imported: xarray's own lookup
            return self._real().type
        return (core.Array,)  # dask.array still importing: its Array is this class

    def __getattr__(self, name):  # module, version, available: xarray's own entry
        return getattr(self._real(), name)


def defer() -> bool:
    """Install the deferred dask entry in xarray's cache unless xarray has already looked dask up; True if installed."""
    try:
        from xarray.namedarray import pycompat

        cache, module_class = pycompat._cached_duck_array_modules, pycompat.DuckArrayModule
    except (ImportError, AttributeError):  # another xarray: it imports dask.array as before
        return False
    if "dask" in cache:
        return isinstance(cache["dask"], _DeferredDask)
    cache["dask"] = _DeferredDask(cache, module_class)
    return True
