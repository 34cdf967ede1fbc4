"""The input errors of granflow, the check of a choice among named values and of real numbers (:func:`real_values`).

A leaf module (no granflow imports): the input checks of :mod:`granflow.domain` and the model options
that validate themselves (:class:`granflow.gitt.switches.Switches`) share it without an import cycle.
"""

from __future__ import annotations

import numbers

import numpy as np

__all__ = ["InputError", "OptionError", "check_choice", "real_values"]


class InputError(ValueError):
    """An input outside a model's domain or of the wrong type; the message names it and its value."""


class OptionError(InputError, TypeError):
    """An option a model does not take (a ``TypeError`` like an unexpected keyword, and a ``ValueError``)."""


def check_choice(name: str, value, choices, what: str = "option"):
    """``value`` if it is one of ``choices`` *and of their type*, else :class:`InputError`.

    String choices need a ``str``; integer choices an integer (``1.0`` is no sign); float choices a
    real number; ``bool`` is refused unless the choices are booleans (``True == 1`` in Python).
    """
    kinds = {type(c) for c in choices}
    if kinds <= {bool}:
        ok = isinstance(value, (bool, np.bool_))
    elif isinstance(value, (bool, np.bool_)):
        ok = False
    elif kinds <= {str}:
        ok = isinstance(value, str)
    elif kinds <= {int}:
        ok = isinstance(value, numbers.Integral)
    elif all(isinstance(c, numbers.Real) for c in choices):
        ok = isinstance(value, numbers.Real)
    else:
        ok = True
    if not ok or value not in choices:
        raise InputError(f"{what} {name} must be one of {tuple(choices)}, got {value!r}"
                         + ("" if ok else f" of type {type(value).__name__}"))
    return value


def _show(name: str, arr: np.ndarray, bad: np.ndarray | None = None) -> str:
    """``name = value`` (scalar) or ``name = [v1, v2, ...] (k of n values)`` for the offending values."""
    if arr.ndim == 0:
        return f"{name} = {arr.item()!r}"
    picked = arr[bad] if bad is not None else arr
    shown = ", ".join(repr(float(v)) for v in picked[:4]) + (", ..." if picked.size > 4 else "")
    return f"{name} = [{shown}] ({picked.size} of {arr.size} values)"


def real_values(name: str, value) -> np.ndarray:
    """``value`` as a float array of ndim <= 1 that is non-empty and finite, else :class:`InputError`.

    Strings (also ``"0.3"``), bytes, booleans, complex numbers, ``None`` and nested sequences are
    refused rather than converted.
    """
    if value is None:
        raise InputError(f"{name} is required")
    if isinstance(value, (str, bytes)):
        raise InputError(f"{name} must be a number or a 1-d array of numbers, got the string {value!r}")
    if isinstance(value, (bool, np.bool_)):
        raise InputError(f"{name} must be a number, got the bool {value!r}")
    try:
        arr = np.asarray(value)
    except (ValueError, TypeError) as exc:  # ragged sequences
        raise InputError(f"{name} must be a number or a 1-d array of numbers, got {value!r} ({exc})") from None
    kind = arr.dtype.kind
    if kind in "US":
        raise InputError(f"{name} must be numbers, got strings {arr.tolist()!r}")
    if kind == "b":
        raise InputError(f"{name} must be numbers, got booleans {arr.tolist()!r}")
    if kind == "c":
        raise InputError(f"{name} must be real, got {arr.tolist()!r}")
    if kind not in "iuf":
        raise InputError(f"{name} must be a number or a 1-d array of numbers, got {value!r}")
    if arr.ndim > 1:
        raise InputError(f"{name} must be a scalar or a 1-d array, got shape {arr.shape}")
    if arr.size == 0:
        raise InputError(f"{name} is empty: give at least one value")
    arr = arr.astype(float)
    bad = ~np.isfinite(arr)
    if bad.any():
        raise InputError(f"{name} must be finite, got {_show(name, arr, bad)}")
    return arr
