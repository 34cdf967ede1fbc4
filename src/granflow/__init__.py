"""granflow: rheology of sheared inelastic hard spheres across the granular liquid-gas transition.

Reproduces and extends O. Coquand, arXiv:2408.17353.  Entry points:
:func:`evaluate` (one model on a (phi, eps[, pe]) grid), :func:`sweep`
(every convention and variant of a model) and :func:`bagnold` (the Bagnold point).
"""

__version__ = "0.1.0"

#: entry point -> the module defining it
_ENTRY_POINTS = {"evaluate": "api", "sweep": "api", "bagnold": "bagnold_state"}


def __getattr__(name):
    """The entry points, imported on first use: ``import granflow.pipeline`` (every Snakefile parse)
    must not import xarray or scipy."""
    if name in _ENTRY_POINTS:
        import importlib

        value = getattr(importlib.import_module(f".{_ENTRY_POINTS[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["evaluate", "sweep", "bagnold", "__version__"]
