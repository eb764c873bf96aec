"""Parse quantities with units at the edges (CLI, files) and convert them once to SI.

``parse_quantity("25mm", "length")`` returns 0.025 [m]. A bare number is taken in the SI unit of the kind. Unit
names are case-insensitive, except the resistance prefix ``M`` (mega-) versus ``m`` (milli-); the ohm sign may be
written ``ohm`` or ``\u03a9``.

Temperature is the one affine quantity: :func:`parse_temperature` (also ``parse_quantity(text, "temperature")``)
returns degrees Celsius, the unit every temperature of the API takes (``MagneticSpring(temperature=20.0)``), from
``80``, ``80C``, ``80degC``, ``80\u00b0C`` or ``353.15K``; a bare number is Celsius there, not kelvin.
"""

from __future__ import annotations

import math
import re

from magspring.errors import InputError

__all__ = ["ABSOLUTE_ZERO", "MAX_BARE_SPEED", "TEMPERATURE_UNITS", "UNITS", "parse_quantity", "parse_speed_list",
           "parse_temperature"]

_G0 = 9.80665

UNITS: dict[str, dict[str, float]] = {
    "length": {"m": 1.0, "mm": 1e-3, "cm": 1e-2, "km": 1e3, "um": 1e-6, "in": 0.0254},
    "mass": {"kg": 1.0, "g": 1e-3, "t": 1e3},
    "time": {"s": 1.0, "ms": 1e-3, "min": 60.0, "h": 3600.0},
    "frequency": {"hz": 1.0, "khz": 1e3},
    "speed": {"m/s": 1.0, "km/h": 1 / 3.6, "kmh": 1 / 3.6, "kph": 1 / 3.6, "mph": 0.44704},
    "acceleration": {"m/s2": 1.0, "m/s^2": 1.0, "g": _G0},
    "accel_psd": {"(m/s2)2/hz": 1.0, "(m/s^2)^2/hz": 1.0, "m2/s4/hz": 1.0, "g2/hz": _G0**2, "g^2/hz": _G0**2},
    "resistance": {"ohm": 1.0, "kohm": 1e3, "mohm": 1e-3, "Mohm": 1e6},
    "flux_density": {"t": 1.0, "mt": 1e-3},
    "force": {"n": 1.0, "kn": 1e3},
    "stiffness": {"n/m": 1.0, "kn/m": 1e3, "n/mm": 1e3},
    "power": {"w": 1.0, "kw": 1e3},
}

ABSOLUTE_ZERO = -273.15
"""Absolute zero [C]: a temperature at or below it is refused."""

TEMPERATURE_UNITS: dict[str, tuple[float, float]] = {
    "c": (1.0, 0.0), "degc": (1.0, 0.0), "\u00b0c": (1.0, 0.0), "celsius": (1.0, 0.0),
    "k": (1.0, ABSOLUTE_ZERO), "kelvin": (1.0, ABSOLUTE_ZERO),
}
"""Temperature units (lower case) -> ``(scale, offset)`` with ``T [C] = scale * value + offset`` [-]; a bare
number is Celsius."""

MAX_BARE_SPEED = 70.0
"""Largest bare (unit-less, hence SI) speed accepted [m/s]: 70 m/s = 252 km/h. A bare ``100`` is refused with
"did you mean 100km/h?": road vehicles in this toolkit's scope do not drive at 100 m/s, and the CLI's rule is that a
bare number is SI everywhere."""

_NUM = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


def parse_quantity(text: str | float | int, kind: str) -> float:
    """Parse ``text`` (e.g. ``"25mm"``, ``"100km/h"``, ``"9.8e-4g2/Hz"``) and return it in SI units.

    Parameters
    ----------
    text : str or float
        A number with an optional unit suffix; a bare number is already SI [-].
    kind : str
        Quantity kind [-]: one of the keys of :data:`UNITS`, or ``"temperature"`` (:func:`parse_temperature`).

    Returns
    -------
    float
        Value in SI units (m, kg, s, Hz, m/s, m/s^2, (m/s^2)^2/Hz, ohm, T, N, N/m, W); a temperature in degrees
        Celsius (the API's unit for temperatures).
    """
    if kind == "temperature":
        return parse_temperature(text)
    if kind not in UNITS:
        raise InputError(f"unknown quantity kind {kind!r}; valid: {', '.join(UNITS)}, temperature")
    if isinstance(text, bool):
        raise InputError(f"expected a {kind}, got {text!r}")
    if isinstance(text, (int, float)):
        value, unit = float(text), ""
    else:
        m = _NUM.match(str(text))
        if not m:
            raise InputError(
                f"cannot read {text!r} as a {kind}; write a number with an optional unit, e.g. "
                f"'{_example(kind)}'"
            )
        raw = m.group(2).strip().replace(" ", "").replace("\u2126", "ohm").replace("\u03a9", "ohm")
        unit = raw.lower()
        if kind == "resistance" and raw[:1] == "M":
            # units are case-insensitive except here: "MOhm" is mega-, "mOhm" milli-ohm
            unit = "M" + raw[1:].lower()
        value = float(m.group(1))
    if not math.isfinite(value):
        raise InputError(f"{kind} must be finite, got {text!r}")
    if unit == "":
        if kind == "speed" and abs(value) > MAX_BARE_SPEED:
            raise InputError(
                f"speed {text!r} has no unit, so it is {value:g} m/s = {value * 3.6:g} km/h; did you mean "
                f"{value:g}km/h? A bare number is SI (m/s) everywhere: write '{value:g}km/h' or '{value:g}m/s'"
            )
        return value
    table = UNITS[kind]
    if unit not in table:
        raise InputError(f"unknown {kind} unit {unit!r} in {text!r}; valid units: {', '.join(table)}")
    return value * table[unit]


def parse_temperature(text: str | float | int, *, what: str = "temperature") -> float:
    """Parse a temperature (``"80"``, ``"80C"``, ``"80degC"``, ``"80\u00b0C"``, ``"353.15K"``) to degrees Celsius.

    Parameters
    ----------
    text : str or float
        A number with an optional unit: ``C`` / ``degC`` / ``\u00b0C`` / ``celsius``, or ``K`` / ``kelvin``
        (case-insensitive); a bare number is degrees Celsius [-].
    what : str, optional
        Name of the option or field, for the error message [-].

    Returns
    -------
    float
        Temperature [C], above absolute zero.

    Examples
    --------
    >>> parse_temperature("80C"), parse_temperature("353.15K"), parse_temperature(-30)
    (80.0, 80.0, -30.0)
    """
    if isinstance(text, bool):
        raise InputError(f"expected a {what}, got {text!r}")
    if isinstance(text, (int, float)):
        value, unit = float(text), ""
    else:
        m = _NUM.match(str(text))
        if not m:
            raise InputError(f"cannot read {text!r} as a {what}; write e.g. 80, 80C, 80degC or 353.15K")
        value, unit = float(m.group(1)), m.group(2).replace(" ", "").lower()
    if not math.isfinite(value):
        raise InputError(f"{what} must be finite, got {text!r}")
    if unit not in ("", *TEMPERATURE_UNITS):
        raise InputError(f"unknown temperature unit {unit!r} in {text!r}; valid units: C, degC, K (a bare number "
                         f"is degrees Celsius), e.g. 80C or 353.15K")
    scale, offset = TEMPERATURE_UNITS.get(unit, (1.0, 0.0))
    celsius = scale * value + offset
    if celsius <= ABSOLUTE_ZERO:
        raise InputError(f"{what} {text!r} is at or below absolute zero ({celsius:g} C); give e.g. 80C or 353.15K")
    return celsius


def _example(kind: str) -> str:
    return {
        "length": "25mm",
        "mass": "400kg",
        "speed": "100km/h",
        "accel_psd": "9.8e-4g2/Hz",
        "resistance": "4ohm",
        "time": "60s",
        "frequency": "10Hz",
        "acceleration": "10m/s2",
    }.get(kind, "1.0")


def parse_speed_list(spec: str, *, what: str = "--speeds", spacing: float = 50 / 3.6) -> list[list[float]]:
    """Speed groups [m/s] from ``a``, ``a:b`` or ``a:b:step`` groups joined by commas.

    Every value follows :func:`parse_quantity` for speeds: a bare number is m/s (and refused above
    :data:`MAX_BARE_SPEED`), a unit may follow each value (``30km/h:130km/h:25km/h``). A range ``a:b`` is sampled
    evenly, ends included, at most ``spacing`` apart; ``a:b:step`` runs from a in steps of step, b included.

    Parameters
    ----------
    spec : str
        The speed list, e.g. ``"30km/h:130km/h"``, ``"8.3:36.1"``, ``"30km/h:60km/h,100km/h:130km/h"`` [-].
    what : str, optional
        Name of the option or field, for the error messages [-].
    spacing : float, optional
        Largest spacing of the speeds sampled from a range ``a:b`` [m/s] (default 50 km/h).

    Returns
    -------
    list of list of float
        One list of speeds [m/s] per comma-separated group, each increasing.

    Examples
    --------
    >>> [[round(v * 3.6) for v in g] for g in parse_speed_list("30km/h:130km/h")]
    [[30, 80, 130]]
    """
    if not isinstance(spec, str) or not spec.strip():
        raise InputError(f"{what} must be a speed list such as 30km/h:130km/h, 30km/h:60km/h,100km/h:130km/h or "
                         f"50km/h,100km/h (a bare number is m/s)")
    if not spacing > 0:
        raise InputError(f"spacing must be > 0 [m/s], got {spacing!r}")
    groups: list[list[float]] = []
    for part in spec.replace(" ", "").split(","):
        if not part:
            raise InputError(f"empty group in {what} {spec!r}; write e.g. 30km/h:60km/h,100km/h:130km/h")
        fields = part.split(":")
        if len(fields) > 3:
            raise InputError(f"{what} group {part!r} has too many ':'; use a, a:b or a:b:step")
        nums = [parse_quantity(f, "speed") for f in fields]
        if any(not v > 0 for v in nums):
            raise InputError(f"{what} values must be > 0, got {part!r}")
        if len(nums) == 1:
            groups.append([nums[0]])
            continue
        a, b = nums[0], nums[1]
        if not a < b:
            raise InputError(f"{what} range {part!r} must be increasing (a < b)")
        if len(nums) == 3:
            step = nums[2]
            n = math.floor((b - a) / step + 1e-9)
            if n > 10_000:
                raise InputError(f"{what} range {part!r} gives {n + 1} speeds; use a larger step")
            vals = [a + i * step for i in range(n + 1)]
            if b - vals[-1] > 1e-9 * b:
                vals.append(b)
        else:
            n = max(1, math.ceil((b - a) / spacing - 1e-9))
            vals = [a + (b - a) * i / n for i in range(n + 1)]
        groups.append(vals)
    return groups
