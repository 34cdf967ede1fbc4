"""Mode-coupling theory (MCT) for quiescent granular hard spheres.

Modules, named after the physics they implement:

* :mod:`~granflow.mct.statics` -- Percus-Yevick structure factor on midpoint grids (docs/physics.md §3);
* :mod:`~granflow.mct.timedoubling` -- the Fuchs et al. (1991) time-doubling solver (with
  :mod:`~granflow.mct.memory_equation`, :mod:`~granflow.mct.iteration`, :mod:`~granflow.mct.solution`) for
  ``A Phi'' + B Phi' + W Phi + int m Phi' = 0`` (docs/physics.md §6);
* :mod:`~granflow.mct.kernels` -- memory kernels: granular MCT (docs/physics.md §4.1-4.2) and schematic ones;
* :mod:`~granflow.mct.glass` -- non-ergodicity parameter, phi_c(eps) and the exponent parameter lambda;
* :mod:`~granflow.mct.model` -- ``granflow.evaluate("mct", ...)``.

Submodules are imported lazily so that ``import granflow`` stays light.
"""
