"""Input validation helpers shared by the parameter classes and public functions.

Each helper raises :class:`magspring.errors.InputError` naming the parameter, its value, the allowed range and a
hint, so a user never sees a traceback from deep inside numpy.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import os
import sys
import warnings
from collections.abc import Iterable
from numbers import Real
from typing import Any

import numpy as np

from magspring.errors import InputError, UnitsWarning

__all__ = [
    "MAX_PLAUSIBLE_LENGTH",
    "MAX_PLAUSIBLE_MASS",
    "UnitsWarning",
    "as_finite_array",
    "check_choice",
    "check_count",
    "check_finite",
    "check_fraction",
    "check_keywords",
    "check_nonnegative",
    "check_positive",
    "check_real",
    "warn_if_implausible",
]

MAX_PLAUSIBLE_LENGTH = 2.0
"""Largest magnet size, travel or gap [m] a vehicle suspension has; larger ones warn (:func:`warn_if_implausible`)."""

MAX_PLAUSIBLE_MASS = 1.0e5
"""Largest mass [kg] a suspension corner carries (a loaded 40 t truck axle is ~1e4 kg); larger ones warn."""

_PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))
_SKIP_FILES = (os.path.abspath(dataclasses.__file__),)  # dataclasses.replace builds the object for magspring


def check_real(name: str, value: Any, unit: str = "") -> float:
    """Return ``value`` as a float, refusing bools, strings, None and non-finite values."""
    if type(value) is float and math.isfinite(value):  # the common case, without the abstract-class checks
        return value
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


def check_count(name: str, value: Any, *, minimum: int = 1, hint: str = "") -> int:
    """Return ``value`` as an int if it is an integer (not a bool, not a float such as 2.5 or 5e7) >= ``minimum``.

    ``hint`` is the fix shown in the message (default ``"e.g. {name}={minimum}"``) [-].
    """
    if type(value) is int and value >= minimum:  # the common case, without the abstract-class checks
        return value
    fix = hint or f"e.g. {name}={minimum}"
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise InputError(f"{name} must be an integer >= {minimum}, got {value!r} ({type(value).__name__}); {fix}")
    if value < minimum:
        raise InputError(f"{name} must be an integer >= {minimum}, got {value!r}; {fix}")
    return int(value)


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
    if (type(value) is float or type(value) is np.float64) and math.isfinite(value):  # a scalar: no array checks
        return np.array(value)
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


def check_names(name: str, value: Any, valid: Iterable[str], *, example: str = "") -> tuple[str, ...]:
    """Return ``value`` (one name, or an iterable of names) as a tuple of str, refusing anything else.

    Whether each name is one of ``valid`` is the caller's check; ``valid`` is listed in the message as the fix.
    """
    if isinstance(value, str):
        return (value,)
    listed = f"valid {name}: {', '.join(valid)}"
    if isinstance(value, (bytes, bytearray)) or not isinstance(value, Iterable):
        eg = f"e.g. {example} " if example else ""
        raise InputError(f"{name} must be a name or a sequence of names, got {value!r}; {eg}({listed})")
    names = tuple(value)
    for i, x in enumerate(names):
        if not isinstance(x, str):
            raise InputError(f"{name} must be names (str), got {x!r} ({type(x).__name__}) at index {i}; {listed}")
    return names


def check_atol(value: Any, n: int, names: Iterable[str]) -> np.ndarray:
    """Return ``atol`` as one absolute tolerance per state component (a scalar applies to all ``n``), > 0 each.

    ``names`` are the state components (for the message) [-].
    """
    names = ", ".join(names)
    want = f"a number > 0, or {n} of them, one per state component ({names})"
    fix = "e.g. atol=1e-9, or atol=None for the default (1e-3 x rtol x each component's scale)"
    try:
        arr = as_finite_array("atol", value)
    except InputError:
        raise InputError(f"atol must be {want}, got {value!r}; {fix}") from None
    if arr.ndim > 1 or arr.size not in (1, n):
        raise InputError(f"atol must be {want}, got {arr.size} value(s) of shape {arr.shape} ({value!r}); {fix}")
    if np.any(arr <= 0):
        raise InputError(f"atol must be > 0 for every state component ({names}), got {value!r}; {fix}")
    return np.broadcast_to(arr, (n,)).copy()


def check_max_step(value: Any) -> float:
    """Return ``max_step`` [s] as a float: > 0, ``math.inf`` for no limit."""
    if type(value) is float and value > 0.0:  # the common case (inf included; NaN fails the comparison)
        return value
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (Real, np.floating, np.integer)) or not value > 0:
        raise InputError(f"max_step must be > 0 [s] (math.inf: no limit), got {value!r}; give the largest adaptive "
                         f"step in seconds, e.g. max_step=1e-3")
    return float(value)


def check_keywords(where: str, given: Iterable[str], valid: Iterable[str], *, what: str = "field") -> None:
    """Refuse keyword arguments that are not in ``valid``, suggesting the closest valid name.

    Parameters
    ----------
    where : str
        What takes the keywords, e.g. ``"QuarterCar.from_preset('medium-car')"`` [-].
    given : iterable of str
        Keyword names passed [-].
    valid : iterable of str
        Keyword names accepted [-].
    what : str, optional
        What a keyword is called in the message ("field", "override") [-].

    Raises
    ------
    InputError
        Naming the unknown keyword(s), the closest valid one (``difflib.get_close_matches``) and every valid name.
    """
    valid = tuple(valid)
    bad = [k for k in given if k not in valid]
    if not bad:
        return
    hints = []
    for k in bad:
        close = difflib.get_close_matches(str(k), valid, n=1)
        hints.append(f"{k!r} (did you mean {close[0]!r}?)" if close else repr(k))
    s = "s" if len(bad) > 1 else ""
    raise InputError(f"{where}: unknown {what}{s} {', '.join(hints)}; valid {what}s: {', '.join(valid)}")


def _outside_stacklevel() -> int:
    """``stacklevel`` for a warning raised in this module that points at the first caller outside magspring."""
    level, frame = 1, sys._getframe(1)  # frame 1 is the function of this module that calls warnings.warn
    while frame is not None:
        fname = frame.f_code.co_filename
        generated = fname.startswith("<") and frame.f_code.co_name == "__init__"  # a dataclass's __init__
        if not (fname.startswith(_PACKAGE_DIR) or generated or fname in _SKIP_FILES):
            break
        frame = frame.f_back
        level += 1
    return level


def warn_if_implausible(name: str, value: Any, kind: str) -> None:
    """Warn (:class:`UnitsWarning`) if a length or mass is larger than any vehicle suspension's.

    The usual cause is a value in millimetres or grams given where magspring takes metres and kilograms, e.g.
    ``radius=120`` for a 120 mm magnet. The value is still accepted.

    Parameters
    ----------
    name : str
        Parameter name used in the message [-].
    value : float or None
        The value, in SI units ([m] for ``kind="length"``, [kg] for ``kind="mass"``); None is ignored.
    kind : {"length", "mass"}
        What the value is [-]: a length warns above :data:`MAX_PLAUSIBLE_LENGTH` [m], a mass above
        :data:`MAX_PLAUSIBLE_MASS` [kg].
    """
    if value is None or isinstance(value, bool) or not isinstance(value, (Real, np.floating, np.integer)):
        return
    v = float(value)
    if kind == "length":
        limit, unit, small, si = MAX_PLAUSIBLE_LENGTH, "m", "mm", "m"
    elif kind == "mass":
        limit, unit, small, si = MAX_PLAUSIBLE_MASS, "kg", "g", "kg"
    else:
        raise InputError(f"kind must be 'length' or 'mass', got {kind!r}")
    if not (math.isfinite(v) and v > limit):
        return
    warnings.warn(
        f"{name} = {v:g} {unit}: did you mean {v:g} {small} = {v / 1000.0:g} {si}? magspring takes SI units "
        f"(no vehicle suspension has a {name} above {limit:g} {unit}); pass {v / 1000.0:g} to silence this",
        UnitsWarning,
        stacklevel=_outside_stacklevel(),
    )


def _u(unit: str) -> str:
    return f" {unit}" if unit else ""
