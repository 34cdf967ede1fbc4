"""Synthetic driven DEM states on a known master law, shared by the flow-curve and master-curve tests."""

import numpy as np
import xarray as xr

from granflow.dem.flow_curve import flow_curve_dataset

PE_MAX = {0.1: 0.2, 0.3: 0.1}
MU_MAX = {0.1: 0.36, 0.3: 0.34}


def law(phi, pe, x0=0.5):
    """A master law y = (1 + x0)/(1 + x0/x), the known answer of the synthetic curves."""
    x = pe / PE_MAX[phi]
    return MU_MAX[phi] * (1 + x0) / (1 + x0 / x)


def reference(eps=0.85):
    phis = sorted(PE_MAX)
    data = {"pe": [PE_MAX[p] for p in phis], "pe_err": [0.002] * 2, "mu": [MU_MAX[p] for p in phis],
            "mu_err": [0.003] * 2, "tau": [0.8, 1.3], "valid": [True, True]}
    return xr.Dataset({k: (("eps", "phi"), np.array([v])) for k, v in data.items()},
                      coords={"eps": [eps], "phi": phis})


def state(phi, ratio, eps=0.85, damping=50.0, shift=1.0):
    pe = ratio * PE_MAX[phi] * shift
    values = {"pe": pe, "mu": law(phi, pe), "tau": 1.0, "pressure": 2.0, "power_fluidisation": 0.1 * (1 - ratio**2),
              "temperature": 1.0, "tau_kinetic": 0.5, "tau_contact": 0.5, "pressure_kinetic": 1.0,
              "pressure_contact": 1.0, "power_balance": 1.0, "power_balance_dashpot": 1.01}
    data = {k: (("eps", "phi"), [[v]]) for k, v in values.items()}
    data.update({f"{k}_err": (("eps", "phi"), [[0.01 * abs(v) + 1e-4]]) for k, v in values.items()})
    data.update(steady=(("eps", "phi"), [[True]]), homogeneous=(("eps", "phi"), [[True]]),
                n_particles=(("eps", "phi"), [[191]]), gammadot=(("eps", "phi"), [[0.1]]))
    return xr.Dataset(data, coords={"eps": [eps], "phi": [phi]},
                      attrs={"driven_eps": eps, "driven_phi": phi, "driven_ratio": ratio,
                             "driven_damping_collisions": damping, "driven_sample_collisions": 200.0 if ratio > 0.3 else 800.0,
                             "protocol_kn": 4e5, "lammps_version": "x"})


RATIOS = (0.3, 0.5, 0.7, 1.0)


def curves(eps=0.85):
    return flow_curve_dataset([state(p, r, eps) for p in PE_MAX for r in RATIOS], reference(eps))


def curves_with_extra(eps=0.85, extra=0.6):
    """:func:`curves` plus a state at the ``extra`` ratio at phi 0.1 only (``dem.flow_curves.extra_ratios``): the
    ratio axis is the union, phi 0.3 has no state there."""
    return flow_curve_dataset([state(p, r, eps) for p in PE_MAX for r in RATIOS] + [state(0.1, extra, eps)],
                              reference(eps))
