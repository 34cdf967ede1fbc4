"""Physical domain of every model, and the validation of the inputs at the entry points.

:func:`granflow.evaluate`, :func:`granflow.sweep`, :func:`granflow.bagnold`, the command line and
the workflow's scene parser all call :func:`check_point` (and :func:`check_options`) before any model
runs, so an input outside the physics is refused with a message naming the parameter and its value,
never computed into a number that looks like a result.  The table is ``docs/domain.md``.

Packing fraction (every model)
------------------------------
* ``phi > 0``.  Every model has a regular dilute limit (gas models in closed form, GITT/MCT through
  ``omega_c = 24 phi chi/sqrt(pi)`` and the PY S(q) -> 1), but ``phi = 0`` itself is no gas.  The
  dilute elastic model is reduced by the shear rate: its ``T/(sigma gammadot)^2``, ``P`` and ``tau``
  grow as ``phi^-2`` (shear heats a dilute gas without bound) and their ``phi^3`` denominators
  underflow float64 near ``phi = 1e-108`` (infinite pressure at 1e-120, measured), so it holds for
  ``phi >= PHI_MIN_REDUCED = 1e-100``; its mu has reached the Boltzmann limit long before.
* ``phi < PHI_RCP = 0.64``, random close packing of monodisperse spheres (Scott & Kilgour 1969;
  O'Hern et al. 2003: phi_J = 0.639 for frictionless spheres).  Every model here is a theory of the
  disordered *flowing* state: the Enskog/Lun kinetic theories with the Carnahan-Starling contact value,
  the Clisby-McCoy resummation of the virial series, the Percus-Yevick S(q) of MCT and GITT.  None
  of these closures knows about jamming: chi_CS = (1 - phi/2)/(1 - phi)^3 and the PY coefficients
  diverge only at phi = 1, the Clisby-McCoy [4/4] approximant has no real pole at all, so past random
  close packing they return finite numbers for a state that does not flow.
* ``phi < PHI_CLOSE_PACKED = pi/(3 sqrt 2) = 0.7405`` (Kepler, Hales 2005) is the geometric limit
  of hard spheres: no configuration is denser.  It is never exceeded, not even on request.
* ``extrapolate=True`` opts in to ``PHI_RCP <= phi < PHI_CLOSE_PACKED`` (the closures continued past
  jamming, e.g. to see where a model's trend goes).  GITT there is not safe: at eps = 0.85 (``standard``) its
  Bagnold mu is 5.1, 6.7 and 10.6 with P = 66, 96 and 125 at phi = 0.66, 0.70 and 0.74: finite and
  positive (status converged), but not physics; earlier versions of the solver gave P = -1724 at 0.74,
  which is now status ``non_positive_pressure`` (not converged).

Restitution coefficient
-----------------------
``0 <= eps < 1`` (or ``0 < d = 1 - eps <= 1``) for every model.  ``eps = 1`` is the elastic point:
the sheared steady state has no finite temperature there (Pe_max ~ sqrt(1 - eps^2) -> 0); use ``d``
for near-elastic work.  The gas-model expansions in ``d`` (sheared Enskog a* = a1 x^(1/2) + a3 x^(3/2),
x = 1 - eps^2) stay finite and positive over the whole range; their accuracy degrades with d (the
paper's figures use eps >= 0.5).  One truncation does not stay positive: the IMM/BGK
``eps_expanded`` pressure closure (``O((1 - eps)^2)``) in the ``paper`` convention is negative for
eps < 0.115 and 0.075 < phi < 0.213 (measured), where ``mu ~ 1/sqrt(P)`` is undefined; those points
are refused (:func:`check_point` evaluates that closure pressure).

Peclet number
-------------
GITT at fixed shear rate needs ``Pe = gammadot/omega_c``, finite and ``> 0``.  The gas models are
evaluated in their own Bagnold state and the quiescent MCT has no shear: both refuse ``pe``.

Numerical knobs (:func:`check_knobs`)
-------------------------------------
A knob can be positive and still not describe a solve: the first step must lie below the last time
(``h0 < t_max``), the smallest adaptive N below the largest given (``min_points_per_block <=
max_points_per_block``; without a maximum N_max is ``points_per_block``, and a smaller one fixes N), the refined grid must start inside
the packing-fraction domain (``fine_grid_phi < 0.64``), the early-stop threshold of ``|Phi_q|`` below 1
(the correlators start at 1).  The Bagnold tolerance ``pe_max_rtol`` is the last step in log Pe; the
outputs at the root are interpolated between the two solves nearest to it, which is exact to
``O(rtol^2)`` only for a small step: :data:`PE_MAX_RTOL_RANGE` (at most 0.05, 5 % in Pe; at least 1e-12,
below which log Pe has no more digits).  The solver tolerances ``rtol``/``atol`` lie in ``[0, 0.1]``
(``rtol + atol > 0``): a point whose iteration stops at a 10 % change is no solution.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from .errors import InputError, OptionError, _show, check_choice, real_values
from .knob_checks import PE_MAX_RTOL_RANGE, check_in_range, check_knobs
from .hard_spheres import PHI_CLOSE_PACKED, PHI_RCP
from .registry import GAS_MODELS

__all__ = ["PE_MAX_RTOL_RANGE", "check_knobs", "check_in_range", "PHI_RCP", "PHI_CLOSE_PACKED", "PHI_MIN_REDUCED", "Domain", "DOMAINS", "InputError", "OptionError", "real_values",
           "check_phi", "check_restitution", "check_pe", "check_point", "check_choice", "check_flag",
           "check_options", "domain_table"]

#: smallest phi of the models reduced by the shear rate (T/(sigma gammadot)^2 ~ phi^-2 stays in float64).
PHI_MIN_REDUCED = 1e-100
#: the sane range of the Bagnold tolerance on Pe_max (module docstring, "Numerical knobs").


@dataclass(frozen=True)
class Domain:
    """Where a model means something (see the module docstring for the physics of each bound)."""

    model: str
    phi_max: float = PHI_RCP
    phi_min: float = 0.0  # exclusive if 0, else inclusive
    pe: str = "none"  # "none": refused; "required": finite and > 0
    closures: str = ""  # the closures / structure factor whose validity bounds phi
    note: str = ""


_GAS_CLOSURES = "Enskog kinetic theory, Carnahan-Starling chi"
DOMAINS: dict[str, Domain] = {
    "dilute_elastic": Domain("dilute_elastic", phi_min=PHI_MIN_REDUCED, closures=_GAS_CLOSURES,
                             note="virial2 is an O(phi^2) truncation of mu: quantitative only for small phi"),
    "sheared_enskog": Domain("sheared_enskog", closures=_GAS_CLOSURES,
                             note="expansion in sqrt(1 - eps^2); partial (kinetic, collisional) stresses may be negative"),
    "maxwell": Domain("maxwell", closures=_GAS_CLOSURES + ", sheared Enskog pressure closures",
                      note="eps_expanded (paper): refused where its truncated pressure is <= 0"),
    "bgk": Domain("bgk", closures=_GAS_CLOSURES + ", sheared Enskog pressure closures",
                  note="eps_expanded (paper): refused where its truncated pressure is <= 0"),
    "mct": Domain("mct", closures="Percus-Yevick S(q), Carnahan-Starling or Clisby-McCoy chi in omega_c",
                  note="glass (f_q > 0) above phi_c ~ 0.516 (PY): correlators do not decay"),
    "gitt": Domain("gitt", pe="required", closures="Percus-Yevick S(q), Clisby-McCoy or Carnahan-Starling chi",
                   note="extrapolated past 0.64 the Bagnold mu grows to 10.6 at phi = 0.74 (eps = 0.85): the closures past jamming"),
}


def check_flag(name: str, value) -> bool:
    """A true bool (``True``/``False``), not a number or string standing for one."""
    if not isinstance(value, (bool, np.bool_)):
        raise InputError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def _domain(model: str) -> Domain:
    try:
        return DOMAINS[model]
    except KeyError:
        raise InputError(f"unknown model {model!r}; choose one of {sorted(DOMAINS)}") from None


def check_phi(model: str, phi, extrapolate: bool = False) -> np.ndarray:
    """Packing fractions of ``model``: ``0 < phi < phi_max`` (``< PHI_CLOSE_PACKED`` with ``extrapolate``)."""
    dom = _domain(model)
    arr = real_values("phi", phi)
    upper = PHI_CLOSE_PACKED if check_flag("extrapolate", extrapolate) else dom.phi_max
    bad = (arr <= 0.0) | (arr < dom.phi_min) | (arr >= upper)
    if bad.any():
        close_packed = (f"no hard-sphere packing is denser than pi/(3 sqrt 2) = {PHI_CLOSE_PACKED:.4f}, "
                        "not even with extrapolate=True")
        if np.any(arr[bad] >= upper) and upper == PHI_CLOSE_PACKED:
            why = close_packed
        elif np.any(arr[bad] >= upper):
            low = f"{dom.phi_min:g} <=" if dom.phi_min else "0 <"
            why = (f"{dom.model} holds for {low} phi < {dom.phi_max:g} (random close packing; {dom.closures}); "
                   + (close_packed if np.any(arr[bad] >= PHI_CLOSE_PACKED)
                      else f"extrapolate=True continues it up to {PHI_CLOSE_PACKED:.4f}"))
        elif np.all(arr[bad] > 0.0):
            why = (f"{dom.model} holds for phi >= {dom.phi_min:g}: its quantities reduced by the shear rate grow "
                   "as phi^-2 and leave floating point below")
        else:
            why = "a packing fraction must be > 0"
        raise InputError(f"{_show('phi', arr, bad)} outside the domain of model {dom.model}: {why}")
    return arr


def check_restitution(eps=None, d=None) -> np.ndarray:
    """``d = 1 - eps`` from exactly one of ``eps`` (``0 <= eps < 1``) or ``d`` (``0 < d <= 1``).

    The message names the parameter given and its value.
    """
    if (eps is None) == (d is None):
        raise InputError("give exactly one of eps= or d= (d = 1 - eps)")
    if d is None:
        arr = real_values("eps", eps)
        bad = (arr < 0.0) | (arr >= 1.0)
        if bad.any():
            raise InputError(f"restitution coefficient {_show('eps', arr, bad)} outside 0 <= eps < 1 "
                             "(eps = 1 is the elastic point, singular for a sheared steady state; "
                             "give d = 1 - eps > 0 for near-elastic work)")
        d_arr = 1.0 - arr
    else:
        d_arr = real_values("d", d)
        bad = (d_arr <= 0.0) | (d_arr > 1.0)
        if bad.any():
            raise InputError(f"inelasticity {_show('d', d_arr, bad)} outside 0 < d = 1 - eps <= 1")
        tiny = np.finfo(float).tiny
        sub = (d_arr > 0.0) & (d_arr < tiny)
        if sub.any():
            raise InputError(f"inelasticity {_show('d', d_arr, sub)} is subnormal (below {tiny:.3g}): 1 - eps^2 = d (2 - d) "
                             "loses its precision and the temperature and pressure ~ 1/(1 - eps^2) overflow")
    from .inelasticity import resolve_d

    return resolve_d(d=d_arr)


def check_pe(model: str, pe) -> np.ndarray | None:
    """Peclet numbers: required, finite and ``> 0`` for GITT; refused by the models that do not take one."""
    dom = _domain(model)
    if dom.pe == "none":
        if pe is not None:
            why = ("it is evaluated in its own Bagnold state (see granflow.bagnold)" if model in GAS_MODELS
                   else "the quiescent model has no shear")
            raise OptionError(f"model {model} takes no Peclet number: {why}; got pe = {pe!r}")
        return None
    if pe is None:
        raise InputError(f"model {model} needs a Peclet number pe = gammadot/omega_c > 0")
    arr = real_values("pe", pe)
    bad = arr <= 0.0
    if bad.any():
        raise InputError(f"Peclet number {_show('pe', arr, bad)} must be > 0")
    return arr


def _check_closure_pressure(model: str, phi: np.ndarray, d: np.ndarray, options: Mapping) -> None:
    if model not in ("maxwell", "bgk") or options.get("variant") != "eps_expanded":
        return
    from .kinetic.closures import pressure

    p = pressure(phi[None, :], d[:, None], "eps_expanded", options.get("convention", "paper"))
    bad = ~(p > 0)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise InputError(f"{model} variant eps_expanded: its O((1 - eps)^2) pressure closure is {p[i, j]:.3g} <= 0 "
                         f"at phi = {phi[j]:.6g}, eps = {1.0 - d[i]:.6g} ({int(bad.sum())} point(s)); the "
                         "truncation holds near eps = 1 (use variant bare or virial here)")


def check_point(model: str, phi, eps=None, d=None, pe=None, *, extrapolate: bool = False,
                options: Mapping | None = None, entry: str = "evaluate"):
    """Validated ``(phi, d, pe)`` float arrays of one call of ``model`` (``pe`` None where not taken;
    a Bagnold search, ``entry="bagnold"``, finds its own Pe)."""
    phi_arr = check_phi(model, phi, extrapolate)
    d_arr = check_restitution(eps, d)
    pe_arr = check_pe(model, pe) if entry == "evaluate" else None
    _check_closure_pressure(model, np.atleast_1d(phi_arr), np.atleast_1d(d_arr), options or {})
    return phi_arr, d_arr, pe_arr


def _gitt_option_names() -> set[str]:
    from dataclasses import fields

    from .gitt.switches import Switches
    from .mct.timedoubling import SolverSettings
    from .presets import RESOLUTION_KNOBS

    return ({f.name for f in fields(Switches)} | set(SolverSettings.__dataclass_fields__) | set(RESOLUTION_KNOBS)
            | {"preset", "grid", "convention", "accuracy"})


def check_options(model: str, options: Mapping, entry: str = "evaluate") -> None:
    """Refuse options ``model`` does not take at ``entry`` (``evaluate`` or ``bagnold``), and bad values
    of the shared ones (``convention``, ``variant``, ``effect``, ``scheduler``, ``keep_correlators``)."""
    from .inelasticity import CONVENTIONS
    from .parallel import SCHEDULERS

    _domain(model)
    if model in GAS_MODELS:
        allowed = {"convention", "variant"}
    elif model == "mct":
        from .hard_spheres import CLOSURES
        from .mct.timedoubling import SolverSettings

        allowed = {"grid", "closure", "convention", "preset"} | set(SolverSettings.__dataclass_fields__)
        if "closure" in options:
            check_choice("closure", options["closure"], CLOSURES)
    else:
        own = {"effect", "scheduler", "num_workers", "convention"}
        own |= {"keep_correlators"} if entry == "evaluate" else {"pe_max_rtol", "chains", "continuation", "max_solves"}
        allowed = _gitt_option_names() | own
    unknown = sorted(set(options) - allowed)
    if unknown:
        shown = ", ".join(f"{k}={options[k]!r}" for k in unknown)
        takes = (f"{sorted(own)}, the GITT switches and the accuracy knobs (preset, grid, the solver settings and the adaptive N): "
                 f"{sorted(allowed - own)}") if model == "gitt" else f"{sorted(allowed)}"
        raise OptionError(f"model {model} does not take {shown}; its {entry} options are {takes}")
    if options.get("convention") is not None:
        check_choice("convention", options["convention"], CONVENTIONS)
    if options.get("variant") is not None:
        from .registry import model_variants

        check_choice("variant", options["variant"], model_variants(model), f"{model}")
    if "effect" in options:
        from .gitt.switches import EFFECTS

        check_choice("effect", options["effect"], EFFECTS)
    if "scheduler" in options:
        check_choice("scheduler", options["scheduler"], SCHEDULERS)
    for flag in ("keep_correlators", "continuation"):
        if flag in options:
            check_flag(flag, options[flag])
    for count in ("num_workers", "chains", "max_solves"):
        n = options.get(count)
        if n is not None and (isinstance(n, (bool, np.bool_)) or not isinstance(n, numbers.Integral) or n < 1):
            raise InputError(f"{count} must be a positive integer, got {n!r}")
    if options.get("pe_max_rtol") is not None:
        check_in_range("pe_max_rtol", options["pe_max_rtol"], *PE_MAX_RTOL_RANGE,
                       why="the Bagnold outputs are interpolated between solves at most this far apart in log Pe")


def domain_table() -> list[dict]:
    """The domains as rows (model, phi, eps, pe, closures, note) for documentation and tests."""
    return [{"model": m, "phi": f"{d.phi_min:g} <= phi < {d.phi_max:g}" if d.phi_min else f"0 < phi < {d.phi_max:g}", "eps": "0 <= eps < 1",
             "pe": "required, > 0" if d.pe == "required" else "not taken", "closures": d.closures, "note": d.note}
            for m, d in DOMAINS.items()]
