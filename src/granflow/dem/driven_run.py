"""The set-up of one driven LAMMPS run below the Bagnold point: its settings, shear rate, driving and protocol.

A driven state of a flow curve (docs/dem.md §13) is a sheared run at temperature ``T ~ 1`` with the shear
rate of ``Pe = ratio Pe_max`` (:func:`~granflow.dem.driving.driven_shear_rate`) and the random driving of
:mod:`granflow.dem.driving` that supplies the rest of the dissipated power. ``Pe_max`` and the Bagnold
stress ``tau-bar_B`` that sets the driving's bath temperature are the simulated Bagnold values of the
versioned reference (:mod:`granflow.dem.reference`). The run length is counted in collision times
``1/omega_c`` (a strain of ``collisions x Pe``): at a fixed shear rate the strain of a low-Pe state is
small, but its collisions are not.

This is what a LAMMPS job (``python -m granflow.dem.run_state --driven``) needs and nothing more: the
analysis of the driven series and the assembly of the flow curves are :mod:`granflow.dem.flow_curve`,
which the rerun hashes of the runs leave out (workflow/rules/dem.smk).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

from .driving import LangevinDriving, driven_shear_rate, langevin_driving
from .study import DAMPING_COLLISIONS

if TYPE_CHECKING:  # pragma: no cover - annotations only: the run set-up does not import xarray
    import xarray as xr

__all__ = ["DrivenSettings", "driven_state", "driven_protocol"]


@dataclass(frozen=True)
class DrivenSettings:
    """How one driven state runs (the config's ``dem.flow_curves``; docs/dem.md §13).

    Attributes
    ----------
    damping_collisions : float
        Drag time of the driving in collision times, ``tau_L omega_c``: the free parameter of the driving.
        Default 200: the driving check measured a drag bias of mu of about -2 % at 50 collision times and
        -7 % at eps = 0.99 (docs/dem.md §13); the bias falls as 1/tau_L, so at 200 it is 4 times smaller.
    transient_collisions, sample_collisions : float
        Collision times before and after the nominal end of the transient (MSER decides the actual start).
    chunks : int
        Chunks of the sampled part (the strain per chunk is ``sample_strain / chunks``).
    temperature : float
        Temperature the driving holds (m sigma^2/t^2): ``T ~ 1`` keeps the stiffness ``kn sigma^2 / T`` of the
        Bagnold states.
    """

    damping_collisions: float = DAMPING_COLLISIONS
    transient_collisions: float = 40.0
    sample_collisions: float = 200.0
    chunks: int = 200
    temperature: float = 1.0

    @classmethod
    def from_config(cls, options: Mapping) -> "DrivenSettings":
        known = {k: options[k] for k in cls.__dataclass_fields__ if k in options}
        return cls(**known)


def driven_protocol(options: Mapping, pe: float, settings: DrivenSettings) -> dict:
    """The :class:`~granflow.dem.protocol.ShearProtocol` keywords of a driven state at Pe ``pe``.

    The strains are ``collisions x pe`` (at the temperature the driving holds, strain = Pe x collision times);
    the preparation starts at that temperature.
    """
    sample = settings.sample_collisions * pe
    return {**dict(options), "transient_strain": settings.transient_collisions * pe, "sample_strain": sample,
            "chunk_strain": sample / settings.chunks, "start_temperature": settings.temperature}


def driven_state(phi: float, eps: float, ratio: float, reference: xr.Dataset, settings: DrivenSettings,
                 seed: int = 4242) -> tuple[float, float, LangevinDriving]:
    """``(Pe, gammadot, driving)`` of the state ``Pe = ratio Pe_max(phi, eps)``, Pe_max and tau-bar_B from ``reference``.

    Raises
    ------
    KeyError
        If the reference has no valid Bagnold state at (phi, eps).
    """
    state = reference.sel(eps=eps, phi=phi, method="nearest")
    if abs(float(state.eps) - eps) > 1e-9 or abs(float(state.phi) - phi) > 1e-9 or not bool(state["valid"]):
        raise KeyError(f"no valid simulated Bagnold state at phi={phi:g}, eps={eps:g} in the DEM reference")
    pe_max, tau_b = float(state["pe"]), float(state["tau"])
    gammadot = driven_shear_rate(phi, ratio, pe_max, settings.temperature)
    driving = langevin_driving(phi, ratio, pe_max, tau_b, settings.damping_collisions, seed, settings.temperature)
    return ratio * pe_max, gammadot, driving
