"""The accuracy study (docs/numerics.md §4): what each numerical knob buys in accuracy and costs in time.

Starting from a reference preset (:mod:`granflow.presets`), one knob at a time is set to a few
values; at every hard point (phi, eps) the GITT model is evaluated in the Bagnold state
(:func:`granflow.gitt.bagnold.bagnold_point`: ``Pe_max``, mu and P-bar there) and at a low Peclet
number (:func:`granflow.gitt.rheology.point`), and the relative errors of mu, P-bar and Pe_max
against the reference, the wall time and the peak memory are recorded.

* :func:`study` -> Dataset with dims ``(knob, setting, regime, phi, eps)``.  A configuration is a plain dict, the
  ``accuracy:`` section of ``config.yaml`` (the only place of its values; keys :data:`STUDY_KEYS`).
* :func:`evaluate_settings` -> the same measurements for named complete settings (the presets
  themselves, candidate presets) against a reference taken from a study dataset.
* :func:`pareto_front` (arrays) and :func:`pareto` (a study dataset): the non-dominated (error, time)
  settings for each observable.
* :func:`gas_scan_study`: how the phi scan density ``n_scan`` of
  :func:`granflow.transitions.gas_transitions` moves the located minima of mu(phi), against cost.

Knob values
-----------
A knob is any :data:`granflow.presets.KNOBS` entry, set to the value given, except
``grid_m`` (M at the *fixed cutoff* ``M dq`` of the reference: ``dq = cutoff / M``), ``q_cutoff``
(the cutoff ``M dq`` at the reference's fixed dq: ``M = round(cutoff / dq)``) and ``rtol`` (with
``atol`` scaled along, keeping the reference's ratio atol/rtol).  ``pe_max_rtol`` changes only the
Bagnold root finder, so the low-Pe results of the reference are reused for it.

Measurements
------------
``wall_time`` is ``time.perf_counter`` around each evaluation, the median over ``repeats`` (a
machine shared with other work: expect ~30 % noise).  ``peak_memory`` is the ``tracemalloc`` peak of
Python/numpy allocations during one extra low-Pe solve at the last hard point (the longest solve),
run separately so that tracing does not distort the wall times; it is not the process RSS.
The errors are ``|x / x_ref - 1|``; the reference setting itself reuses the reference run (error 0).

Run the full study: ``snakemake -j2 accuracy`` (the study settings are the ``accuracy:`` section of
``config.yaml``), or ``python -m granflow.accuracy study --out results/accuracy/study.nc`` (``--knobs a,b``
for a part, ``--reference ref.nc`` to reuse a reference run; see ``--help``).

Modules: :mod:`.measurement` (the study settings, one setting measured at the hard points),
:mod:`.study` (the reference, the one-knob study, named settings, the presets table), :mod:`.pareto`
(fronts and the markdown table), :mod:`.gas_scan` (the gas-model scan study), :mod:`.tables` (the
measured accuracy of the presets, generated into README.md and docs/numerics.md §4 from the versioned
``src/granflow/data/accuracy_presets.nc``); the command line is ``__main__``.
"""

from .gas_scan import gas_scan_study
from .measurement import GAS_KEYS, OBSERVABLES, REGIMES, STUDY_KEYS, knob_setting
from .pareto import pareto, pareto_front, summary_table
from .study import combine, evaluate_settings, named_settings, presets_dataset, reference_run, study
from ..presets import resolve  # noqa: F401 (for the scripts)

__all__ = ["STUDY_KEYS", "GAS_KEYS", "REGIMES", "OBSERVABLES", "knob_setting", "study", "resolve",
           "reference_run", "named_settings", "evaluate_settings", "combine", "pareto_front", "pareto", "summary_table",
           "gas_scan_study", "presets_dataset"]
