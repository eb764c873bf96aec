"""Input validation helpers shared by the parameter classes and public functions.

Each helper raises :class:`magspring.errors.InputError` naming the parameter, its value, the allowed range and a
hint, so a user never sees a traceback from deep inside numpy.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from numbers import Real
from typing import Any

import numpy as np

from magspring.errors import InputError

__all__ = [
    "as_finite_array",
    "check_choice",
    "check_finite",
    "check_fraction",
    "check_nonnegative",
    "check_positive",
    "check_real",
]


def check_real(name: str, value: Any, unit: str = "") -> float:
    """Return ``value`` as a float, refusing bools, strings, None and non-finite values."""
    if isinstance(value, bool) or not isinstance(value, (Real, np.floating, np.integer)):
        raise InputError(
            f"{name} must be a real number{_u(unit)}, got {value!r} ({type(value).__name__}); "
            f"pass a plain number in SI units"
        )
    v = float(value)
    if not math.isfinite(v):
        raise InputError(f"{name} must be finite, got {value!r}; pass a finite number{_u(unit)}")
    return v


def check_finite(name: str, value: Any, unit: str = "") -> float:
    """Alias of :func:`check_real` (a finite real number)."""
    return check_real(name, value, unit)


def check_positive(name: str, value: Any, unit: str = "") -> float:
    """Return ``value`` as a float if it is finite and > 0."""
    v = check_real(name, value, unit)
    if v <= 0.0:
        raise InputError(f"{name} must be > 0{_u(unit)}, got {v!r}; give a positive value")
    return v


def check_nonnegative(name: str, value: Any, unit: str = "") -> float:
    """Return ``value`` as a float if it is finite and >= 0."""
    v = check_real(name, value, unit)
    if v < 0.0:
        raise InputError(f"{name} must be >= 0{_u(unit)}, got {v!r}; give a non-negative value")
    return v


def check_fraction(name: str, value: Any, *, open_low: bool = True) -> float:
    """Return ``value`` if it is in (0, 1] (or [0, 1] when ``open_low`` is False)."""
    v = check_real(name, value, "[-]")
    lo_ok = v > 0.0 if open_low else v >= 0.0
    if not (lo_ok and v <= 1.0):
        rng = "(0, 1]" if open_low else "[0, 1]"
        raise InputError(f"{name} must be in {rng} [-], got {v!r}; give a fraction such as 0.5")
    return v


def check_choice(name: str, value: Any, choices: Iterable[str]) -> str:
    """Return ``value`` if it is one of ``choices``; otherwise list the valid ones."""
    choices = tuple(choices)
    if not isinstance(value, str) or value not in choices:
        raise InputError(f"unknown {name} {value!r}; valid values: {', '.join(repr(c) for c in choices)}")
    return value


def check_seed(seed: Any, *, name: str = "seed") -> Any:
    """A random seed: an int >= 0 or a ``numpy.random.Generator`` (returned unchanged) [-]."""
    if isinstance(seed, np.random.Generator):
        return seed
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise InputError(f"{name} must be an int or a numpy.random.Generator, got {seed!r}; e.g. {name}=1")
    if seed < 0:
        raise InputError(f"{name} must be >= 0, got {seed!r}; e.g. {name}=1")
    return seed


def rng_from_seed(seed: Any) -> np.random.Generator:
    """The generator of a seed checked by :func:`check_seed` (a Generator is used as it is) [-]."""
    seed = check_seed(seed)
    return seed if isinstance(seed, np.random.Generator) else np.random.default_rng(int(seed))


def as_finite_array(name: str, value: Any, unit: str = "") -> np.ndarray:
    """Return ``value`` as a float64 array, refusing strings, booleans, complex numbers, None, NaN and inf.

    Parameters
    ----------
    name : str
        Parameter name used in the error message [-].
    value : array_like
        A real number or a (nested) sequence / array of real numbers.
    unit : str, optional
        Unit shown in the error message, e.g. ``"[m]"``.

    Returns
    -------
    numpy.ndarray
        ``value`` as float64.
    """
    if isinstance(value, (str, bytes)) or value is None:
        raise InputError(f"{name} must be a number or an array of numbers{_u(unit)}, got {value!r}")
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):
        raise InputError(
            f"{name} must be a number or an array of numbers{_u(unit)}, got {value!r}"
        ) from None
    kind = raw.dtype.kind
    if kind == "O":
        # e.g. a list mixing numbers and None or strings: accept only real, non-boolean numbers
        items = raw.ravel().tolist()
        if not all(isinstance(x, (Real, np.floating, np.integer)) and not isinstance(x, (bool, np.bool_))
                   for x in items):
            raise InputError(f"{name} must contain only real numbers{_u(unit)}, got {value!r}")
        kind = "f"
    if kind == "b":
        raise InputError(f"{name} must be numeric{_u(unit)}, got booleans ({value!r})")
    if kind == "c":
        raise InputError(f"{name} must be real{_u(unit)}, got complex values ({value!r})")
    if kind not in "iuf":
        raise InputError(f"{name} must be a number or an array of numbers{_u(unit)}, got {value!r}")
    arr = np.asarray(raw, dtype=np.float64)
    if not np.all(np.isfinite(arr)):
        bad = arr[~np.isfinite(arr)].ravel()[0]
        raise InputError(f"{name} contains a non-finite value ({bad}); remove NaN/inf values")
    return arr


def _u(unit: str) -> str:
    return f" {unit}" if unit else ""
