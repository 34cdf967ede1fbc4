"""Public entry points: :func:`evaluate` one model, :func:`sweep` it over switches.

Models register an *evaluator* under a name.  An evaluator receives 1-d float
arrays ``phi`` and ``d`` (``d = 1 - eps``), the optional Peclet number ``pe`` and
keyword options, and returns an :class:`xarray.Dataset` with dimensions
``("eps", "phi")`` (plus ``"pe"`` or others where the model needs them) whose
variables carry ``units``, ``long_name`` and ``description`` attributes.
:func:`evaluate` adds the coordinates and squeezes the dimensions of scalar
inputs.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .domain import InputError, OptionError, check_options, check_point
from .inelasticity import CONVENTIONS, resolve_d
from .registry import GAS_MODELS, MODELS, evaluator as _evaluator, model_variants, register  # noqa: F401 (public API)
from .variables import coordinate_attrs  # noqa: F401 (public API)

__all__ = ["evaluate", "sweep", "register", "MODELS", "model_variants", "coordinate_attrs", "label_grid"]


def label_grid(ds: xr.Dataset, phi: np.ndarray, d: np.ndarray) -> xr.Dataset:
    """Attach the ``phi``, ``eps`` and ``d`` coordinates (with CF attributes) to a model Dataset on the
    ``(eps, phi)`` grid, and squeeze the dimension of a scalar input."""
    ds = ds.assign_coords(phi=("phi", np.atleast_1d(phi)), eps=("eps", 1.0 - np.atleast_1d(d)),
                          d=("eps", np.atleast_1d(d)))
    for name, attrs in coordinate_attrs().items():
        if name in ds.coords:
            ds[name].attrs.update(attrs)
    if np.ndim(phi) == 0:
        ds = ds.squeeze("phi")
    if np.ndim(d) == 0:
        ds = ds.squeeze("eps")
    return ds


def evaluate(model: str, phi, eps=None, pe=None, *, d=None, extrapolate: bool = False, **options) -> xr.Dataset:
    """Evaluate one model at packing fractions ``phi`` and restitution ``eps`` (or ``d = 1 - eps``).

    Parameters
    ----------
    model : str
        One of :data:`MODELS` (``dilute_elastic``, ``sheared_enskog``, ``maxwell``, ``bgk``, ...).
    phi : float or 1-d array_like
        Packing fraction(s); an array becomes the ``phi`` dimension, a scalar a scalar coordinate.
    eps : float or 1-d array_like, optional
        Restitution coefficient(s), ``0 <= eps < 1``; becomes the ``eps`` dimension.
    pe : float or 1-d array_like, optional
        Peclet number, finite and > 0, for GITT (required there); the gas models are evaluated in
        their own Bagnold state and the quiescent MCT has no shear: both refuse it.
    d : float or 1-d array_like, optional
        ``1 - eps``, instead of ``eps``, for near-elastic work.
    extrapolate : bool
        Opt in to packing fractions past random close packing, up to ``pi/(3 sqrt 2)``
        (:mod:`granflow.domain`; without it ``phi >= 0.64`` is refused).
    **options
        Model options, e.g. ``convention="paper"|"consistent"`` and ``variant=``.

    Raises
    ------
    ValueError
        An input outside the model's domain (:mod:`granflow.domain`, ``docs/domain.md``) or of the wrong
        type, or an option the model does not take (also a ``TypeError``); the message names it and its value.

    Returns
    -------
    xarray.Dataset
        At least ``mu``; coordinates ``phi``, ``eps`` and ``d`` (along ``eps``).
    """
    check_options(model, options)
    phi_in, d_in, pe_in = check_point(model, phi, eps, d, pe, extrapolate=extrapolate, options=options)
    kwargs = dict(options)
    if pe_in is not None:
        kwargs["pe"] = np.atleast_1d(pe_in)
    ds = label_grid(_evaluator(model)(np.atleast_1d(phi_in), np.atleast_1d(d_in), **kwargs), phi_in, d_in)
    if model in GAS_MODELS:  # a closed form returns numbers everywhere: say where they mean something
        from .kinetic.status import closed_form_status

        ds["status"] = closed_form_status(ds, nt_reduced=model != "dilute_elastic")
    if pe is not None and np.ndim(pe) == 0 and "pe" in ds.dims:
        ds = ds.squeeze("pe")
    ds.attrs.setdefault("model", model)
    return ds


def sweep(model: str, phi, eps=None, *, d=None, conventions=None, variants=None, **options) -> xr.Dataset:
    """Evaluate ``model`` for every convention and variant, stacked as dimensions.

    Parameters
    ----------
    model, phi, eps, d, **options
        As in :func:`evaluate`.
    conventions : sequence of str, optional
        Default: both (``paper``, ``consistent``).
    variants : sequence of str, optional
        Default: every variant of the model.

    Raises
    ------
    ValueError
        A model that is not a gas model (GITT and MCT have no variants), empty ``conventions`` or
        ``variants``, or what :func:`evaluate` refuses.

    Returns
    -------
    xarray.Dataset
        Dimensions ``(convention, variant, eps, phi)``; variables that do not
        depend on the variant keep no ``variant`` dimension.
    """
    from .domain import _domain

    _domain(model)
    if model not in GAS_MODELS:
        raise OptionError(f"sweep stacks the conventions and variants of a gas model {list(GAS_MODELS)}; model {model} has no "
                          "variants: call granflow.evaluate (GITT switches: granflow.gitt.switches)")
    for name, given in (("conventions", conventions), ("variants", variants)):
        if given is not None and (isinstance(given, str) or len(given) == 0):
            raise InputError(f"sweep {name} must be a non-empty list of names, got {name} = {given!r}")
    conventions = list(conventions or CONVENTIONS)
    variants = list(variants or model_variants(model))
    per_convention = []
    for convention in conventions:
        parts = [evaluate(model, phi, eps, d=d, convention=convention, variant=v, **options) for v in variants]
        stacked = xr.concat(parts, dim=xr.DataArray(variants, dims="variant", name="variant"),
                            data_vars="different", coords="minimal", compat="equals", join="exact")
        per_convention.append(stacked)
    ds = xr.concat(per_convention, dim=xr.DataArray(conventions, dims="convention", name="convention"),
                   data_vars="all", coords="minimal", compat="equals", join="exact")
    for name, attrs in coordinate_attrs().items():
        if name in ds.coords:
            ds[name].attrs.update(attrs)
    ds.attrs.pop("convention", None)
    ds.attrs.pop("variant", None)
    return ds
