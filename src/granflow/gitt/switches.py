"""The unresolved choices of GITT as named switches with defaults (docs/physics.md §9 table).

Each switch has the default of docs/physics.md §9 and at least one alternative; both branches are run
by the test suite.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import asdict, dataclass, fields
from typing import ClassVar

import numpy as np

from ..errors import InputError, check_choice

__all__ = ["Switches", "CalibratedSwitches", "EFFECTS", "CHOICES", "STRAIN_SCALE_SWITCHES", "CONTINUOUS_SWITCHES",
           "CALIBRATED_SWITCHES", "PHI_MCT_SCALE_BOUNDS"]

#: stress contributions: both terms, the kernel term tau^K only, the Enskog term tau^E only (figMuSto).
EFFECTS = ("full", "kernel", "enskog")

#: allowed values of each switch, default first.
CHOICES = {
    "coefficients": ("fixed", "advected"),
    "stress_correlator": ("advected", "unadvected"),
    "c_advected": ("exact", "interpolated"),
    "kappa": (1.0, 1.5),
    "pressure_sign": (1, -1),
    "chi": ("clisby_mccoy", "carnahan_starling"),
    "memory_kernel": ("one_time", "two_time"),
    # reconstructions of the liquid-gas study (docs/liquid_gas.md); the strain scales are any positive
    # number (see STRAIN_SCALE_SWITCHES), listed here with the values the study uses, default first.
    "gamma_c_kernel": (math.sqrt(3.0), 0.1, 20.0),
    "gamma_c_stress": (math.sqrt(3.0), 0.1, 20.0),
    "stress_vertex": ("advected", "unadvected"),
    "pressure_trace": ("shear_vertex", "stress_vertex"),
    "stress_angles": ("isotropic", "exact"),
    # the MCT density mapping of the calibration map (granflow.studies.calibration): any number within
    # PHI_MCT_SCALE_BOUNDS, listed with the value of the glass-transition mapping 0.516/0.58
    "phi_mct_scale": (1.0, 0.89),
}

#: switches that take any positive number (CHOICES lists the values used by the study).
STRAIN_SCALE_SWITCHES = ("gamma_c_kernel", "gamma_c_stress")

#: range of the MCT density mapping ``phi_MCT = s phi`` (s = 1: no mapping; the upper end keeps s phi of the
#: densest simulated state, 0.58, below random close packing).
PHI_MCT_SCALE_BOUNDS = (0.3, 1.1)

#: switches that take any number of a range (the strain scales: any positive number; phi_mct_scale:
#: PHI_MCT_SCALE_BOUNDS); CHOICES lists the values the studies use.
CONTINUOUS_SWITCHES = STRAIN_SCALE_SWITCHES + ("phi_mct_scale",)

#: switches that :class:`CalibratedSwitches` (and only it) lets take any positive finite number: the
#: calibration map's continuous power-balance factor (granflow.studies.calibration).
CALIBRATED_SWITCHES = ("kappa",)


@dataclass(frozen=True)
class Switches:
    """GITT model choices (docs/physics.md §9).

    Attributes
    ----------
    coefficients : {"fixed", "advected"}
        ``nu_q, Omega_q`` at the fixed q (mctspy ``gitt_model``, default) or at the advected
        ``q(t) = q sqrt(1 + (gammadot t)^2/3)`` (the paper's eqMCT as printed; item 14).
    stress_correlator : {"advected", "unadvected"}
        ``Phi_{k(t)}`` (as printed in eqTauGITT, default) or ``Phi_k`` (mctspy's override) in the
        stress and pressure integrals (§4.4).
    c_advected : {"exact", "interpolated"}
        ``c(k(t))`` of the sheared vertex from the analytic PY form at any k (default), or linear
        interpolation on the grid with zero beyond ``q_max`` (mctspy) (§4.3).
    kappa : {1.0, 1.5}
        Power-balance factor in ``tau-bar Pe + P_D = kappa Gamma_d``: 1 as printed (eqPow2), 3/2 if T
        is the standard granular temperature (items 9, 10; K9).
    pressure_sign : {1, -1}
        Sign of the second pressure integral (F_2, prefactor 1/(12 pi^2)) (§4.5).
    chi : {"clisby_mccoy", "carnahan_starling"}
        Contact value in ``P0^GITT = 1 + 4 phi chi`` and in ``omega_c = 24 phi chi/sqrt(pi)`` (item 16, §9 item 5).
    memory_kernel : {"one_time", "two_time"}
        The one-time isotropically sheared kernel ``m_q(t - t')`` of :mod:`.kernel` (default), or the
        two-time kernel ``m_q(t, tau)`` of the paper's eqmMCT as printed, with its generalised memory
        sums (:mod:`.two_time`, docs/two_time_kernel.md; about N/6 times the cost of a one-time solve).
    gamma_c_kernel : float > 0
        Strain scale of the advection ``q(t) = q sqrt(1 + (gammadot t/gamma_c)^2)`` in the memory kernel
        (``c(k(t))``) and in the advected coefficients.  Default ``sqrt(3)``: the isotropic average
        ``<|q(t)|^2> = q^2 (1 + gamma^2/3)`` of simple shear (paper, after eqmMCT; Fuchs & Cates,
        isotropically sheared hard-sphere model).  The Brownian ISHSM of Fuchs & Cates and its public
        implementation (mctspy ``isotropically_sheared_model``, default ``gammac = 0.1``) treat gamma_c
        as a cage-breaking strain of order 0.1, fixed by fitting (docs/liquid_gas.md §2).
    gamma_c_stress : float > 0
        The same strain scale in the stress and pressure integrands (``S'(k(t))``, ``Phi_{k(t)}`` and
        the ``1/sqrt(1 + (gamma/gamma_c)^2)`` factor of eqTauGITT); default ``sqrt(3)``.  Separate from
        the kernel's so that the two roles can be varied apart (docs/liquid_gas.md §2).
    stress_vertex : {"advected", "unadvected"}
        ``S'(k(t))`` in the stress and pressure integrands as printed (default; Fuchs & Cates ISHSM
        stress), or ``S'(k)``: the quiescent (linear-response) Green-Kubo vertex, the ``gammadot -> 0``
        limit of the advected one.  With ``stress_correlator="unadvected"`` this is the unadvected
        stress-autocorrelation probe of docs/liquid_gas.md §3 (no granular-ITT source found for it).
    pressure_trace : {"shear_vertex", "stress_vertex"}
        Isotropic reduction of the trace of the ITT stress tensor for the first kernel pressure term.
        ``shear_vertex`` (default, as printed): the shear vertex carries the advected wavevector,
        ``<k_x k_y(-t) k^2> = gamma k^4/3``, prefactor ``1/(36 pi^2)``; ``stress_vertex``: the measured
        (stress) vertex carries it, ``<k_x k_y |k(-t)|^2> = 2 gamma k^4/15``, prefactor ``1/(90 pi^2)``.
        Both are isotropic reductions of one exact integral (derivation in docs/liquid_gas.md §2).
    stress_angles : {"isotropic", "exact"}
        ``isotropic`` (default, as printed): the stress and pressure integrands take ``S'``, ``Phi`` and
        ``1/|k(-t)|`` at the isotropic ``k sqrt(1 + gamma^2/3)`` and keep only the angular average of the
        tensor numerators (1/(60 pi^2), 1/(36 pi^2), 1/(12 pi^2)).  ``exact``: the angular integral of the
        ITT stress tensor (Fuchs & Cates generalised Green-Kubo form, the paper's orientation: ``S'(k(-t))``,
        ``Phi_{|k(-t)|}``) done by quadrature over the directions of k with the exact
        ``|k(-t)| = k sqrt(1 + 2 gamma k_x k_y/k^2 + gamma^2 k_x^2/k^2)``, the correlator still the isotropic
        one.  Replaces ``gamma_c_stress``, ``stress_vertex``, ``stress_correlator`` and ``pressure_trace``
        (which must keep their defaults) (docs/liquid_gas.md §2.2).
    phi_mct_scale : float in PHI_MCT_SCALE_BOUNDS
        The MCT density mapping ``phi_MCT = s phi`` of the calibration map (docs/liquid_gas.md §4.5): the
        statics of the memory kernel (``S_k``, ``c_k``, ``c(k(t))``, ``n`` and the prefactor ``A_q n S_q``) are
        those of hard spheres at ``s phi``; everything else (``Omega_q``, ``nu_q``, ``omega_c``, the Enskog
        stress, ``P0`` and the ``S'``, ``S`` of the stress and pressure integrands) stays at the true phi.  The
        standard remedy for MCT's glass transition lying below the measured one (``s ~ 0.516/0.58 = 0.89`` for
        Percus-Yevick hard spheres).  Default 1: no mapping, as printed.  One-time kernel only.
    """

    coefficients: str = "fixed"
    stress_correlator: str = "advected"
    c_advected: str = "exact"
    kappa: float = 1.0
    pressure_sign: int = 1
    chi: str = "clisby_mccoy"
    memory_kernel: str = "one_time"
    gamma_c_kernel: float = math.sqrt(3.0)
    gamma_c_stress: float = math.sqrt(3.0)
    stress_vertex: str = "advected"
    pressure_trace: str = "shear_vertex"
    stress_angles: str = "isotropic"
    phi_mct_scale: float = 1.0

    #: switches this class lets take any positive finite number (none: only :class:`CalibratedSwitches` does)
    _continuous_choices: ClassVar[tuple] = ()

    def __post_init__(self):
        for f in fields(self):  # of the choices' type too: kappa=True or pressure_sign=1.0 are refused
            value = getattr(self, f.name)
            if f.name in CONTINUOUS_SWITCHES or f.name in self._continuous_choices:
                lo, hi = PHI_MCT_SCALE_BOUNDS if f.name == "phi_mct_scale" else (0.0, math.inf)
                if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real) or not lo < value <= hi \
                        or not math.isfinite(value):
                    raise InputError(f"GITT switch {f.name} must be a number in ({lo:g}, {hi:g}], got {value!r}")
                object.__setattr__(self, f.name, float(value))
                continue
            check_choice(f.name, value, CHOICES[f.name], "GITT switch")
        if self.stress_angles == "exact":
            clash = [n for n in ("gamma_c_stress", "stress_vertex", "stress_correlator", "pressure_trace")
                     if getattr(self, n) != CHOICES[n][0]]
            if clash:
                raise InputError(f"GITT switch stress_angles='exact' replaces {', '.join(clash)} (keep their defaults)")

    @classmethod
    def from_options(cls, options: dict) -> tuple["Switches", dict]:
        """Split ``options`` into (Switches, the remaining options)."""
        names = {f.name for f in fields(cls)}
        picked = {k: options[k] for k in options if k in names}
        rest = {k: v for k, v in options.items() if k not in names}
        return cls(**picked), rest

    def as_attrs(self) -> dict:
        """netCDF-friendly attributes ``switch_<name>``."""
        return {f"switch_{k}": v for k, v in asdict(self).items()}


@dataclass(frozen=True)
class CalibratedSwitches(Switches):
    """:class:`Switches` whose :data:`CALIBRATED_SWITCHES` (``kappa``) take any positive finite number.

    The one path to a continuous power-balance factor ``kappa`` in ``tau-bar Pe = kappa Gamma_d`` (eqPow2):
    the calibration map fits it (granflow.studies.calibration, docs/liquid_gas.md §4.5) and reports it; the
    reproduction, the config and the API keep :class:`Switches`, which still accepts only the choices
    ``kappa`` in {1, 3/2}.  Every other switch is validated as in :class:`Switches`.  Result files say
    ``switch_calibrated = "kappa"`` (:meth:`as_attrs`).
    """

    _continuous_choices: ClassVar[tuple] = CALIBRATED_SWITCHES

    def as_attrs(self) -> dict:
        """:meth:`Switches.as_attrs` and ``switch_calibrated``: the switches that may leave their choices."""
        return {**super().as_attrs(), "switch_calibrated": ", ".join(CALIBRATED_SWITCHES)}
