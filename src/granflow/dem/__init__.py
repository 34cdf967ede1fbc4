"""Discrete-element simulation of the Bagnold problem with LAMMPS (docs/dem.md).

Frictionless, inelastic soft spheres (Hookean normal contact with viscous damping) in homogeneous
simple shear with Lees-Edwards boundaries, no thermostat: shear heating balances collisional
cooling, which is the Bagnold state every model of granflow describes. The engine is LAMMPS,
driven through its Python interface (:mod:`granflow.dem.engine`); this package only sets up the
protocol (:mod:`~granflow.dem.protocol`, :mod:`~granflow.dem.shear`), maps the restitution coefficient to
the contact law (:mod:`~granflow.dem.contact`), and analyses the time series
(:mod:`~granflow.dem.stationarity`, :mod:`~granflow.dem.sampling`).

Install with the ``dem`` extra (``pip install -e ".[dem]"``; the ``test`` extra includes it).

Modules: :mod:`~granflow.dem.engine` (loading LAMMPS), :mod:`~granflow.dem.contact` (contact law),
:mod:`~granflow.dem.collision` (binary-collision check), :mod:`~granflow.dem.protocol` (the parameters of a
run and the record of its output), :mod:`~granflow.dem.shear` (the run), :mod:`~granflow.dem.energy` (the
contacts and the energy bookkeeping of a snapshot, the terms of the power balance),
:mod:`~granflow.dem.stationarity` (steady-state detection, used while a run runs),
:mod:`~granflow.dem.sampling` and :mod:`~granflow.dem.steady_state` (analysis),
:mod:`~granflow.dem.study` (the workflow's states and paths; cheap to import). Below the Bagnold point:
:mod:`~granflow.dem.driving` (the random driving that supplies the fluidisation power),
:mod:`~granflow.dem.driven_run` (the set-up of a driven run) and :mod:`~granflow.dem.flow_curve` (the
analysis of the driven states: their flow curves and the driving check).
"""
