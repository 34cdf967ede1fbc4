"""The simulated Bagnold state of one run: steady-state averages with errors, homogeneity, power balance.

From a :class:`~granflow.dem.protocol.ShearRun` (LAMMPS sign convention: pressure tensor = minus the
stress), in the reductions the models use (docs/dem.md):

* ``mu = -P_xy / P`` with ``P = (P_xx + P_yy + P_zz)/3``, kinetic + contact parts;
* ``tau = -P_xy/(n T)`` and ``pressure = P/(n T)`` (reduction ``nT``, as the GITT datasets), and the
  kinetic and contact parts of each;
* ``pe = gammadot / omega_c`` with ``omega_c = 24 phi chi_CS sqrt(T/pi)`` (the Enskog collision
  frequency of granflow's models, Carnahan-Starling chi, sigma = m = 1): the simulated Pe_max;
* the Bagnold coefficient ``pressure_bagnold = P/(rho_p sigma^2 gammadot^2)`` and the inertial number
  ``I = gammadot sigma sqrt(rho_p / P)``;
* ``power_fluidisation = P_D/(n T omega_c)``: the power of a random driving (a state below the Bagnold
  point, :mod:`granflow.dem.driving`) from the driving's own energy tally, 0 undriven;
* ``power_balance = D / W``, ``W = -P_xy gammadot + P_D``, with the dissipation from the exact energy
  balance of the discrete dynamics, ``D = W - dE/dt`` per block (E the peculiar kinetic plus spring
  energy): 1 in a steady state (docs/dem.md §8). Two estimators of the dashpot power alone are kept as
  diagnostics: ``power_balance_dashpot`` (the integrator's dashpot, half-step velocities) and
  ``power_balance_snapshot`` (the continuous ``eta v_n^2`` at full-step velocities); in dense states
  they exceed 1 at first order in ``dt/t_c``, by the energy the discrete springs inject (§8);
* ``relaxation_strain``: the integrated autocorrelation strain of T over the steady part, the strain
  over which the temperature forgets a fluctuation (``decorrelated`` when a block is at least twice it).

mu, tau, P and the rest are averaged block by block (``protocol.n_blocks`` blocks of the chunk means over the
steady part); their standard errors are :func:`~granflow.dem.sampling.correlated_error` of the same quantity
chunk by chunk (its integrated autocorrelation time, Sokal's window): 10 block means give an error with a 24 %
spread of its own, and one too small where a block is not much longer than the correlation time (T, Pe;
docs/dem.md §13). The three power balances are ratios of energies summed over the blocks
(:func:`~granflow.dem.sampling.ratio_of_sums`, jackknife errors): with a random driving the power input of a
block fluctuates by about 20 % at eps = 0.99, and the mean of block ratios would be biased by about the
square of that (docs/dem.md §13).
"""

from __future__ import annotations

import logging
from dataclasses import fields

import numpy as np
import xarray as xr

from ..variables import Variable
from .sampling import correlated_error, homogeneity, integrated_autocorrelation, ratio_of_sums
from .stationarity import block_means, mser_truncation
from .energy import shear_heating
from .protocol import GRAIN_DENSITY, ShearProtocol, ShearRun
from .validity import state_is_valid

log = logging.getLogger(__name__)

__all__ = ["summarise", "state_dataset", "resummarise", "assemble_states", "stiffness_check", "METADATA", "MEASURED"]

#: measured quantities, each stored with an ``_err`` twin (standard error).
MEASURED = ("mu", "pe", "temperature", "tau", "pressure", "tau_kinetic", "tau_contact",
            "pressure_kinetic", "pressure_contact", "pressure_bagnold", "inertial_number", "power_fluidisation",
            "power_balance", "power_balance_dashpot", "power_balance_snapshot")
#: the measured ratios of energies summed over the blocks (jackknife errors, granflow.dem.sampling.ratio_of_sums).
_RATIOS = ("power_balance", "power_balance_dashpot", "power_balance_snapshot")

METADATA = {
    "mu": Variable("effective friction mu", "1", "mu = -P_xy/P, kinetic + contact parts (LAMMPS compute pressure)"),
    "pe": Variable("Peclet number Pe_max", "1",
                   "gammadot/omega_c with omega_c = 24 phi chi_CS sqrt(T/pi) from the measured T: the simulated Pe_max"),
    "temperature": Variable("granular temperature T", "m sigma^2 / t^2 (LAMMPS lj units)",
                            "compute temp/deform: m <|v - u(y)|^2>/3 over 3N degrees of freedom"),
    "tau": Variable("reduced shear stress tau/(nT)", "1", "-P_xy/(n T), kinetic + contact; reduction nT"),
    "pressure": Variable("reduced pressure P/(nT)", "1", "trace(P)/(3 n T), kinetic + contact; reduction nT"),
    "tau_kinetic": Variable("kinetic shear stress tau_k/(nT)", "1", "kinetic (streaming) part of -P_xy/(n T)"),
    "tau_contact": Variable("contact shear stress tau_c/(nT)", "1", "contact-virial part of -P_xy/(n T)"),
    "pressure_kinetic": Variable("kinetic pressure P_k/(nT)", "1", "kinetic part of P/(n T); 1 for an ideal gas"),
    "pressure_contact": Variable("contact pressure P_c/(nT)", "1", "contact-virial part of P/(n T); 4 phi chi for hard spheres at rest"),
    "pressure_bagnold": Variable("Bagnold pressure coefficient P/(rho_p sigma^2 gammadot^2)", "1",
                                 "pressure over rho_p sigma^2 gammadot^2, rho_p = 6 m/(pi sigma^3); reduction rho_p sigma^2 gammadot^2"),
    "inertial_number": Variable("inertial number I", "1", "gammadot sigma sqrt(rho_p/P)"),
    "power_fluidisation": Variable("fluidisation power P_D/(n T omega_c)", "1",
                                  "power per volume of the random driving (its own energy tally) over n T omega_c: "
                                  "the simulated eqPow term; 0 in an undriven Bagnold state (docs/dem.md)"),
    "power_balance": Variable("dissipation over power input", "1",
                              "sum over blocks of (W dt - dE) / sum of W dt, W = -P_xy gammadot + P_D the shear heating "
                              "plus the driving power, E the peculiar kinetic + spring energy per volume at the block "
                              "ends: the exact energy balance, 1 in the steady state (docs/dem.md)"),
    "power_balance_dashpot": Variable("dashpot dissipation over power input", "1",
                                      "eta sum_contacts v_n(t - dt/2) v_n(t) / (W V): the dashpot power of the "
                                      "velocity-Verlet integrator; above 1 at first order in dt in dense states"),
    "power_balance_snapshot": Variable("snapshot dashpot dissipation over power input", "1",
                                       "eta sum_contacts v_n(t)^2 / (W V) at full-step velocities"),
    "relaxation_strain": Variable("relaxation strain of T", "1",
                                  "integrated autocorrelation time of the chunk means of T over the steady part, "
                                  "times the chunk strain (Sokal window)"),
    "decorrelated": Variable("blocks longer than twice the relaxation strain", "1",
                             "the blocks are nearly independent: the jackknife errors of the power balances count them"),
    "overlap_max": Variable("largest overlap", "sigma", "largest sphere overlap over the snapshots of the steady part"),
    "ranks": Variable("MPI ranks", "1", "LAMMPS domain-decomposition ranks of the run"),
    "gammadot": Variable("imposed shear rate", "1/t (LAMMPS lj units)", "fix deform xy erate"),
    "n_particles": Variable("number of spheres", "1", "phi L^3/(pi/6), rounded"),
    "extensions": Variable("run extensions", "1", "times the run was extended by sample_strain because T was not stationary"),
    "steady_strain": Variable("strain at which the steady state starts", "1", "MSER-5 on T(t)"),
    "sampled_strain": Variable("strain of the steady sample", "1", "length of the averaged part of the run"),
    "steady": Variable("steady state reached", "1", "the part after the MSER-5 truncation is stationary (halves agree within 3 errors)"),
    "density_contrast": Variable("density contrast across y", "1",
                                 "max |n_b/<n> - 1| of the time-averaged y profile (5 bins)"),
    "velocity_deviation": Variable("velocity-profile deviation", "1",
                                   "max |u_b - gammadot <y>_b| / (gammadot L) of the time-averaged y profile"),
    "homogeneous": Variable("homogeneous run", "1",
                            "density_contrast <= density tolerance and velocity_deviation <= velocity tolerance"),
    "wall_time": Variable("wall time of the sheared run", "s", "seconds of the sheared part of the LAMMPS run"),
    "particle_steps_per_second": Variable("LAMMPS throughput", "1/s", "particles x time steps per second"),
}


def _state_values(run: ShearRun, part: slice, n_blocks: int) -> dict:
    """mu, Pe, T, the reduced stresses and pressures, the Bagnold coefficient, I and P_D/(n T omega_c) of each of
    ``n_blocks`` blocks of the chunks ``part``, each from the block means of the series (module docstring)."""
    t = block_means(run.temperature[part], n_blocks)
    pk = block_means(run.pressure_kinetic[part], n_blocks)
    pc = block_means(run.pressure_contact[part], n_blocks)
    driving = block_means(run.power_driving[part], n_blocks)
    nt = run.n / run.volume * t
    p_tot = (pk[:, :3].sum(axis=1) + pc[:, :3].sum(axis=1)) / 3.0
    from ..mct.dynamics import collision_frequency  # here: reading DEM summaries (figures) needs no MCT module

    omega = collision_frequency(run.phi) * np.sqrt(t)
    return {
        "mu": -(pk[:, 3] + pc[:, 3]) / p_tot,
        "pe": run.gammadot / omega,
        "temperature": t,
        "tau": -(pk[:, 3] + pc[:, 3]) / nt,
        "pressure": p_tot / nt,
        "tau_kinetic": -pk[:, 3] / nt,
        "tau_contact": -pc[:, 3] / nt,
        "pressure_kinetic": pk[:, :3].sum(axis=1) / (3.0 * nt),
        "pressure_contact": pc[:, :3].sum(axis=1) / (3.0 * nt),
        "pressure_bagnold": p_tot / (GRAIN_DENSITY * run.gammadot**2),
        "inertial_number": run.gammadot * np.sqrt(GRAIN_DENSITY / p_tot),
        "power_fluidisation": driving / (nt * omega),
    }


def summarise(run: ShearRun, protocol: ShearProtocol) -> dict:
    """Steady-state averages (with ``_err``), homogeneity and diagnostics of one run (module docstring)."""
    start, steady = mser_truncation(run.temperature)
    part = slice(start, None)
    nb = protocol.n_blocks
    supply_series = shear_heating(run) + run.power_driving
    supply = block_means(supply_series[part], nb)
    diss = block_means(run.dissipation[part], nb)
    diss_int = block_means(run.dissipation_integrator[part], nb)
    supplied, dissipated = _bookkeeping_blocks(run, supply_series, max(start, 1), nb)
    blocks = _state_values(run, part, nb)
    chunks = _state_values(run, part, run.strain.size - start)       # one block per chunk
    ratios = dict(zip(_RATIOS, ((dissipated, supplied), (diss_int, supply), (diss, supply))))
    out = {}
    for name, values in blocks.items():
        out[name], out[f"{name}_err"] = float(values.mean()), correlated_error(chunks[name])
    for name, (numerator, denominator) in ratios.items():
        out[name], out[f"{name}_err"] = ratio_of_sums(numerator, denominator)
    profile = slice(start, None)
    counts = run.density_profile[profile].sum(axis=0)
    y_mean = run.y_profile[profile].sum(axis=0) / counts
    u_mean = run.velocity_profile[profile].sum(axis=0) / counts
    flags = homogeneity(counts, u_mean, y_mean, run.gammadot, protocol.box,
                        protocol.density_tolerance, protocol.velocity_tolerance)
    chunk_strain = float(run.strain[1] - run.strain[0])
    relaxation = _relaxation_strain(run.temperature[part], chunk_strain)
    block_strain = (run.strain.size - start) // nb * chunk_strain
    out.update(
        gammadot=run.gammadot, n_particles=run.n, steady=steady, extensions=run.extensions,
        relaxation_strain=relaxation, decorrelated=bool(block_strain >= 2.0 * relaxation),
        overlap_max=float(run.overlap_max[part].max()), ranks=run.ranks,
        steady_strain=float(run.strain[start - 1]) if start > 0 else 0.0,
        sampled_strain=float(run.strain[-1] - (run.strain[start - 1] if start > 0 else 0.0)),
        density_contrast=flags.density_contrast, velocity_deviation=flags.velocity_deviation,
        homogeneous=flags.homogeneous, wall_time=run.wall_time,
        particle_steps_per_second=run.particle_steps_per_second,
    )
    out["steady"] = bool(steady and state_is_valid(out, protocol, run))  # granflow.dem.validity
    return out


def _relaxation_strain(temperature: np.ndarray, chunk_strain: float) -> float:
    """Integrated autocorrelation strain of T (``tau_int`` x chunk strain), at least half a chunk.

    A relaxing temperature has positive correlations, ``tau_int >= 1/2`` chunks. An estimate below 1/2
    (anticorrelated chunk means: noise of a series that forgets within a chunk, or an oscillation) is
    logged and raised to half a chunk, the resolution of the series; ``inf`` (the window never closes)
    stays ``inf``, so such a state is never ``decorrelated``.
    """
    tau = integrated_autocorrelation(temperature)
    if tau < 0.5:
        log.warning("relaxation strain: integrated autocorrelation of T is %.3g chunks (anticorrelated); "
                    "taken as half a chunk", tau)
        tau = 0.5
    return tau * chunk_strain


def _bookkeeping_blocks(run: ShearRun, heat: np.ndarray, start: int, n_blocks: int) -> tuple[np.ndarray, np.ndarray]:
    """Per block, the energy supplied ``W dt`` and dissipated ``W dt - dE`` (per volume): the energy balance.

    W is the shear heating plus the driving power (0 undriven). ``dE/dt = W - D`` for the peculiar kinetic
    plus spring energy E (docs/dem.md §8), so each block's dissipation is its power input times its
    duration minus its energy change; E is sampled at the chunk ends, so block b spans the chunks
    ``k0 .. k1 - 1`` and ``dE = E[k1 - 1] - E[k0 - 1]`` (hence ``start >= 1``). Their ratio of sums over
    the blocks is the power balance (:func:`~granflow.dem.sampling.ratio_of_sums`).
    """
    count = run.strain.size - start
    size = count // n_blocks
    first = run.strain.size - size * n_blocks
    edges = first + size * np.arange(n_blocks + 1)
    duration = (run.strain[edges[1:] - 1] - run.strain[edges[:-1] - 1]) / run.gammadot
    d_energy = run.energy[edges[1:] - 1] - run.energy[edges[:-1] - 1]
    supplied = np.array([heat[a:b].mean() for a, b in zip(edges[:-1], edges[1:])]) * duration
    return supplied, supplied - d_energy


def state_dataset(summary: dict, phi: float, eps: float, attrs: dict | None = None,
                  run: ShearRun | None = None) -> xr.Dataset:
    """One state as a Dataset with dims ``(eps, phi)`` of length 1 (assembled along phi later).

    With ``run``, the raw series are kept too (:meth:`~granflow.dem.protocol.ShearRun.to_dataset`), so
    that the analysis can be redone from the file; :func:`assemble_states` drops them.
    """
    data = {}
    for name, value in summary.items():
        base = name[:-4] if name.endswith("_err") else name
        meta = METADATA[base]
        if name.endswith("_err"):
            how = ("jackknife over the blocks (granflow.dem.sampling.ratio_of_sums)" if base in _RATIOS else
                   "from the integrated autocorrelation time of its chunk values (granflow.dem.sampling.correlated_error)")
            meta = Variable(f"standard error of {meta.long_name}", meta.units, f"standard error of {base}, {how}")
        dtype = (bool if name in ("steady", "homogeneous", "decorrelated")
                 else np.int64 if name in ("n_particles", "extensions", "ranks") else float)
        data[name] = (("eps", "phi"), np.full((1, 1), value, dtype=dtype), meta.attrs())
    coords = {"eps": ("eps", [float(eps)], {"long_name": "restitution coefficient", "units": "1"}),
              "phi": ("phi", [float(phi)], {"long_name": "packing fraction", "units": "1"})}
    out = xr.Dataset(data, coords=coords, attrs=dict(attrs or {}))
    if run is not None:
        raw = run.to_dataset()
        raw = raw.rename({name: f"series_{name}" for name in raw.data_vars})
        out = xr.merge([out, raw], combine_attrs="no_conflicts")
    return out


#: per-file provenance of the states: replaced by the assembled file's own.
_STATE_ATTRS = ("title", "history", "config_sha256", "config_yaml", "creation_time", "git_commit", "software_versions")


def resummarise(state: xr.Dataset) -> xr.Dataset:
    """A state file analysed again from its raw series with the current analysis (no new simulation)."""
    protocol = ShearProtocol(**{f.name: state.attrs[f"protocol_{f.name}"] for f in fields(ShearProtocol)
                                if f"protocol_{f.name}" in state.attrs})
    run = ShearRun.from_dataset(state, prefix="series_")
    return state_dataset(summarise(run, protocol), run.phi, run.eps, dict(state.attrs))


def _complete_extensions(state: xr.Dataset, states: list[xr.Dataset]) -> xr.Dataset:
    """A state made before runs could be extended (no ``protocol_max_extensions``) counts as made with the
    others' setting when it is steady: the extension is decided by the same stationarity test on the same
    series, so it would not have been triggered. A state that is not steady has to be run again."""
    if "protocol_max_extensions" in state.attrs:
        return state
    values = {ds.attrs["protocol_max_extensions"] for ds in states if "protocol_max_extensions" in ds.attrs}
    if not values:
        return state
    if not bool(state["steady"].squeeze()):
        raise ValueError(f"DEM state phi={float(state.phi.squeeze()):g} predates run extensions and is not steady: "
                         "run it again")
    out = state.copy()
    out.attrs["protocol_max_extensions"] = values.pop()
    return out


def assemble_states(states: list[xr.Dataset]) -> xr.Dataset:
    """Concatenate single-state datasets of one eps along phi (sorted); attributes that differ are dropped.

    States that carry their raw series are analysed again (:func:`resummarise`), so the assembled
    file always reflects the current analysis. The protocol and LAMMPS version must agree across
    states (``combine_attrs="drop_conflicts"`` would silently drop a mismatch, so it is checked first).
    """
    states = [resummarise(ds) if "series_temperature" in ds else ds for ds in states]
    states = [_complete_extensions(ds, states) for ds in states]
    keys = [k for k in states[0].attrs if k.startswith("protocol_") and k != "protocol_kn"] + ["lammps_version"]
    for ds in states[1:]:
        for key in keys:
            if ds.attrs.get(key) != states[0].attrs.get(key):
                raise ValueError(f"DEM states disagree on {key}: {states[0].attrs.get(key)!r} vs {ds.attrs.get(key)!r}")
    cleaned = []
    for ds in states:
        ds = ds.drop_dims(["strain", "component", "bin"], errors="ignore")
        ds.attrs = {k: v for k, v in ds.attrs.items() if not k.startswith("run_")}
        for key in _STATE_ATTRS:
            ds.attrs.pop(key, None)
        cleaned.append(ds)
    out = xr.combine_by_coords(cleaned, join="outer", combine_attrs="drop_conflicts").sortby("phi")
    out.attrs["title"] = f"granflow DEM Bagnold states, eps = {float(out.eps[0]):g}"
    out.attrs["homogeneity_criterion"] = (
        f"density_contrast <= {states[0].attrs.get('protocol_density_tolerance')} and "
        f"velocity_deviation <= {states[0].attrs.get('protocol_velocity_tolerance')} (docs/dem.md)")
    return out


def stiffness_check(nominal: xr.Dataset, stiffer: list[xr.Dataset]) -> xr.Dataset:
    """mu at the nominal and at raised stiffnesses: differences, combined errors, hard-sphere extrapolation.

    The hard-sphere limit holds at a stiffness when ``|mu(kn') - mu(kn)|`` is below the combined standard
    error (``within_error``). The soft-sphere correction to a hard-sphere stress is of the order of the
    overlap, ``delta/sigma ~ (T/kn)^(1/2)``; ``mu_hard_sphere`` is the weighted straight-line fit of mu against
    ``kn^(-1/2)`` extrapolated to ``kn -> infinity`` (with its standard error), when there are at least two
    stiffer runs.
    """
    states = [nominal, *stiffer]
    mu = np.array([float(ds["mu"].squeeze()) for ds in states])
    err = np.array([float(ds["mu_err"].squeeze()) for ds in states])
    kn = np.array([float(ds.attrs["protocol_kn"]) for ds in states])
    diff = np.abs(mu - mu[0])
    combined = np.hypot(err, err[0])
    data = {
        "mu": (("kn",), mu, METADATA["mu"].attrs()),
        "mu_err": (("kn",), err, {"long_name": "standard error of mu", "units": "1"}),
        "mu_difference": (("kn",), diff, {"long_name": "|mu(kn) - mu(nominal kn)|", "units": "1"}),
        "mu_difference_err": (("kn",), combined, {"long_name": "combined standard error of the two mu", "units": "1"}),
        "within_error": (("kn",), diff <= combined,
                         {"long_name": "stiffness change below the statistical error", "units": "1"}),
    }
    if len(states) >= 3:
        x = kn ** -0.5
        (slope, intercept), cov = np.polyfit(x, mu, 1, w=1.0 / err, cov="unscaled")
        data["mu_hard_sphere"] = ((), intercept, {"long_name": "mu extrapolated to kn -> infinity", "units": "1",
                                                  "description": "weighted linear fit of mu against kn^(-1/2)"})
        data["mu_hard_sphere_err"] = ((), float(np.sqrt(cov[1, 1])), {"long_name": "standard error of mu_hard_sphere",
                                                                        "units": "1"})
    coords = {"kn": ("kn", kn, {"long_name": "normal stiffness kn", "units": "m/t^2 (LAMMPS lj units)"}),
              "phi": ((), float(nominal.phi.squeeze()), {"long_name": "packing fraction", "units": "1"}),
              "eps": ((), float(nominal.eps.squeeze()), {"long_name": "restitution coefficient", "units": "1"})}
    return xr.Dataset(data, coords=coords, attrs={"title": "granflow DEM stiffness check",
                                                  "lammps_version": nominal.attrs.get("lammps_version", "")})
