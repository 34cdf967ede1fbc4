"""Build labelled datasets from model arrays, with CF attributes on every variable."""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np
import xarray as xr

__all__ = ["CONVERGED_STATUSES", "Variable", "coordinate_attrs", "to_dataset", "grid_dataset", "reduction_of", "check_same_reduction"]

_REDUCTION = re.compile(r"/\(([^()]+)\)")

#: The values of a point's ``status`` (the outcome of the computation behind its numbers, in every layer:
#: result dicts, datasets, the command line's records) under which those numbers mean something: a point's
#: ``converged`` is true exactly there.  ``solver_status`` is the outcome of the one correlator solve the
#: numbers of a Bagnold point come from (docs/pipeline.md §2, "Status and solver_status").
CONVERGED_STATUSES = ("converged", "decayed", "closed_form")


def coordinate_attrs() -> dict[str, dict[str, str]]:
    """CF attributes of the shared coordinates."""
    return {
        "phi": {"units": "1", "long_name": "packing fraction", "description": "phi = (pi/6) n sigma^3"},
        "eps": {"units": "1", "long_name": "restitution coefficient", "description": "normal restitution coefficient epsilon"},
        "d": {"units": "1", "long_name": "inelasticity 1 - eps", "description": "d = 1 - eps, the near-elastic parameter (1 - eps^2 = d (2 - d))"},
        "pe": {"units": "1", "long_name": "Peclet number", "description": "Pe = gammadot / omega_c"},
        "ratio": {"units": "1", "long_name": "Pe / Pe_max",
                  "description": "Peclet number over the Bagnold Pe_max of the same (phi, eps); 1 is the Bagnold point"},
        "convention": {"units": "1", "long_name": "gas-model normalisation", "description": "paper: printed formulas with NaN typos fixed; consistent: sqrt(2) normalisation fixed (docs/physics.md §A)"},
        "variant": {"units": "1", "long_name": "model variant", "description": "model-specific variant (see the variable descriptions)"},
    }


def reduction_of(long_name: str) -> str | None:
    """The reduction named in a long name, ``"shear stress tau/(nT)"`` -> ``"nT"`` (None if there is none).

    Stresses and pressures are dimensionless (``units: "1"``) in every model, but reduced differently:
    by ``nT`` (sheared Enskog, IMM, BGK, GITT) or by ``rho sigma^2 gammadot^2`` (dilute elastic).  The
    ``reduction`` attribute (:meth:`Variable.attrs`) says which.
    """
    match = _REDUCTION.search(long_name)
    return match.group(1).strip() if match else None


def check_same_reduction(*arrays) -> str | None:
    """The common ``reduction`` attribute of DataArrays; ValueError if they differ (e.g. P/(nT) vs
    P/(rho sigma^2 gammadot^2)), so that two datasets cannot be compared in different units."""
    found = {a.attrs.get("reduction") for a in arrays}
    if len(found) > 1:
        names = ", ".join(f"{a.name}: {a.attrs.get('reduction')!r}" for a in arrays)
        raise ValueError(f"different reductions cannot be compared ({names})")
    return found.pop() if found else None


@dataclass(frozen=True)
class Variable:
    """CF metadata of one output variable.

    Attributes
    ----------
    long_name : str
        Human-readable name (used for axis labels).
    units : str
        UDUNITS string; ``"1"`` for dimensionless quantities.
    description : str
        What it is, citing the equation (paper label or source).
    may_be_nan : bool
        True where NaN is a documented value (e.g. a variable a variant does not define; the
        description says where); otherwise a non-finite value is an error.
    dtype : str
        Storage type: ``float64``, ``int64`` for counts (solves, blocks, iterations), ``bool`` for flags.
    """

    long_name: str
    units: str
    description: str
    may_be_nan: bool = False
    dtype: str = "float64"

    def attrs(self) -> dict[str, str]:
        """CF attributes; ``reduction`` too when the long name names one (:func:`reduction_of`)."""
        out = {"long_name": self.long_name, "units": self.units, "description": self.description}
        reduction = reduction_of(self.long_name)
        if reduction:
            out["reduction"] = reduction
        return out


def to_dataset(values: dict[str, np.ndarray], metadata: dict[str, Variable],
               dims: tuple[str, ...] = ("eps", "phi"), attrs: dict | None = None) -> xr.Dataset:
    """Wrap broadcastable arrays into a Dataset with dimensions ``dims``.

    Every array is broadcast to the common shape; every variable must have
    metadata, and non-finite values raise unless the metadata says where NaN
    is meaningful (``Variable.may_be_nan``).
    """
    shape = np.broadcast_shapes(*(np.shape(v) for v in values.values()))
    data = {}
    for name, value in values.items():
        meta = metadata[name]
        arr = np.broadcast_to(np.asarray(value, dtype=float), shape).copy()
        if not np.all(np.isfinite(arr)) and not meta.may_be_nan:
            raise FloatingPointError(f"variable {name!r} has non-finite values")
        data[name] = (dims, arr, meta.attrs())
    return xr.Dataset(data, attrs=dict(attrs or {}))


def grid_dataset(values, metadata: dict[str, Variable], phi, d, convention: str, variant: str,
                 attrs: dict | None = None) -> xr.Dataset:
    """A closed-form model on the grid ``(eps, phi)``: ``values(phi[None, :], d[:, None], convention, variant)``.

    ``values`` returns a dict of arrays (the model's variables); ``attrs`` adds global attributes to
    ``convention`` and ``variant``.
    """
    v = values(np.asarray(phi, dtype=float)[None, :], np.asarray(d, dtype=float)[:, None], convention, variant)
    return to_dataset(v, metadata, attrs={"convention": convention, "variant": variant, **(attrs or {})})
