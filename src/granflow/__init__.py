"""granflow: rheology of sheared inelastic hard spheres across the granular liquid-gas transition.

Reproduces and extends O. Coquand, arXiv:2408.17353.  Entry points:
:func:`evaluate` (one model on a (phi, eps[, pe]) grid), :func:`sweep`
(every convention and variant of a model) and :func:`bagnold` (the Bagnold point).
"""

from .api import evaluate, sweep
from .bagnold import bagnold

__version__ = "0.1.0"
__all__ = ["evaluate", "sweep", "bagnold", "__version__"]
