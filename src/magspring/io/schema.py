"""The run-config vocabulary: the kinds, the defaults, every table's keys with their units, and parsing one value.

This is what a ``[system]``, ``[excitation]`` or ``[run]`` table may hold (:mod:`magspring.io.config` documents
the schema for users) and how one value is read: quantity strings through :func:`magspring.units.parse_quantity`,
plain numbers, integers, strings, booleans, file names relative to the config's folder. Each key table maps
``key -> (parser, unit shown in messages)``; the parser is a :data:`magspring.units.UNITS` kind or one of
``number``, ``int``, ``str``, ``bool``, ``path``, ``atol``. Run configs (:func:`magspring.io.config.build_config`)
and sweeps (:mod:`magspring.studies.sweep`) read their tables through these functions, so a key means the same
and fails with the same message in both.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from magspring.errors import ConfigError, InputError
from magspring.units import parse_quantity

__all__ = [
    "DEFAULT_DURATIONS",
    "DEFAULT_PRESETS",
    "DEFAULT_ROAD_DX",
    "DEFAULT_ROAD_LENGTH",
    "DEFAULT_SEED",
    "EXCITATION_FIELDS",
    "EXCITATION_KINDS",
    "MAX_SYNTHETIC_ROAD_LENGTH",
    "RUN_FIELDS",
    "SUBTABLES",
    "SYSTEM_FIELDS",
    "SYSTEM_KINDS",
    "SYSTEM_TABLES",
    "Context",
    "RunOptions",
    "check_keys",
    "check_kind",
    "parse_fields",
    "parse_value",
    "suggest",
]

SYSTEM_KINDS: tuple[str, ...] = ("paper", "physical", "quarter-car")
"""``[system] kind`` values: the paper's Eq. (10) model, the physical 1-DOF model, the 2-DOF quarter car."""

EXCITATION_KINDS: tuple[str, ...] = ("sine", "noise", "road")
"""``[excitation] kind`` values."""

DEFAULT_PRESETS: dict[str, str] = {"paper": "paper-n52", "physical": "paper-n52", "quarter-car": "medium-car"}
"""Preset used when ``[system] preset`` is not given."""

DEFAULT_DURATIONS: dict[str, float] = {"sine": 20.0, "noise": 500.0}
"""Default ``[run] duration`` [s] by excitation kind (a road defaults to the time to drive the whole road)."""

DEFAULT_ROAD_LENGTH = 1000.0
"""Default length of a synthetic ISO 8608 road [m] (longer when the run needs more)."""

DEFAULT_ROAD_DX = 0.05
"""Default sample interval of a synthetic ISO 8608 road [m]."""

MAX_SYNTHETIC_ROAD_LENGTH = 1.0e6
"""Longest synthetic road a run may ask for [m] (1000 km: 2e7 samples at the default 0.05 m)."""

DEFAULT_SEED = 1
"""Seed of white noise and synthetic roads when none is given (the same in every command and function); the
seed used is printed and stored in every result's metadata."""

_ROAD_MARGIN_S = 1.0  # extra record synthesised beyond the duration [s], so the last time step is covered

# key -> (parser, unit shown in messages). Parsers: a units.UNITS kind, or number/int/str/bool/path/atol.
_Spec = dict[str, tuple[str, str]]

_SPRING: _Spec = {
    "radius": ("length", "[m]"), "thickness": ("length", "[m]"), "travel": ("length", "[m]"),
    "remanence": ("flux_density", "[T]"), "model": ("str", ""), "fixed_radius": ("length", "[m]"),
    "fixed_thickness": ("length", "[m]"), "fixed_remanence": ("flux_density", "[T]"), "mu0": ("number", "[H/m]"),
}
_DAMPING: _Spec = {"zeta_m": ("number", "[-]"), "zeta_e": ("number", "[-]"), "zeta_p": ("number", "[-]")}
_COIL: _Spec = {"k_t": ("number", "[N/A]"), "r_coil": ("resistance", "[ohm]"), "r_load": ("resistance", "[ohm]"),
                "inductance": ("number", "[H]")}
_BUMP: _Spec = {"stiffness": ("stiffness", "[N/m]"), "clearance": ("length", "[m]"),
                "damping": ("number", "[N s/m]")}
_EFF: _Spec = {"matching": ("number", "[-]"), "mppt": ("number", "[-]"), "system": ("number", "[-]")}
SUBTABLES: dict[str, _Spec] = {"spring": _SPRING, "damping": _DAMPING, "coil": _COIL, "bump_stop": _BUMP,
                               "efficiency": _EFF}
"""Keys of each ``[system.<table>]`` sub-table: ``table -> {key: (parser, unit)}``."""

SYSTEM_FIELDS: dict[str, _Spec] = {
    "paper": {"mass": ("mass", "[kg]"), "force_law": ("str", ""), "gravity_sign": ("int", "[-]"),
              "damping_law": ("str", ""), "radicand_rule": ("str", ""), "mu0": ("number", "[H/m]"),
              "g": ("acceleration", "[m/s^2]")},
    "physical": {"mass": ("mass", "[kg]"), "c_mech": ("number", "[N s/m]"), "c_elec": ("number", "[N s/m]"),
                 "g": ("acceleration", "[m/s^2]")},
    "quarter-car": {"sprung_mass": ("mass", "[kg]"), "unsprung_mass": ("mass", "[kg]"),
                    "tyre_stiffness": ("stiffness", "[N/m]"), "tyre_damping": ("number", "[N s/m]"),
                    "tyre_liftoff": ("bool", ""), "c_mech": ("number", "[N s/m]"),
                    "c_elec": ("number", "[N s/m]"), "g": ("acceleration", "[m/s^2]")},
}
"""Scalar keys of ``[system]`` by system kind (``kind`` and ``preset`` aside): ``kind -> {key: (parser, unit)}``."""
SYSTEM_TABLES: dict[str, tuple[str, ...]] = {
    "paper": ("spring", "damping", "efficiency"),
    "physical": ("spring", "damping", "coil", "bump_stop", "efficiency"),
    "quarter-car": ("spring", "coil", "bump_stop", "efficiency"),
}
"""The ``[system.<table>]`` sub-tables each system kind takes."""
EXCITATION_FIELDS: dict[str, _Spec] = {
    "sine": {"frequency": ("frequency", "[Hz]"), "amplitude": ("acceleration", "[m/s^2]"),
             "displacement": ("length", "[m]"), "phase": ("number", "[rad]")},
    "noise": {"psd": ("accel_psd", "[(m/s^2)^2/Hz]"), "band": ("frequency", "[Hz]"), "seed": ("int", "[-]"),
              "sample_rate": ("frequency", "[Hz]")},
    "road": {"speed": ("speed", "[m/s]"), "file": ("path", ""), "elevation_unit": ("str", ""),
             "iso": ("str", ""), "gd0": ("number", "[m^3]"), "seed": ("int", "[-]"), "length": ("length", "[m]"),
             "dx": ("length", "[m]"), "repeat": ("bool", "")},
}
"""Keys of ``[excitation]`` by excitation kind (``kind`` aside): ``kind -> {key: (parser, unit)}``."""
RUN_FIELDS: _Spec = {
    "duration": ("time", "[s]"), "method": ("str", ""), "rtol": ("number", "[-]"), "atol": ("atol", "[SI]"),
    "output_rate": ("frequency", "[Hz]"), "settle": ("time", "[s]"), "store": ("bool", ""),
    "step": ("time", "[s]"), "max_step": ("time", "[s]"), "max_steps": ("int", "[-]"),
}
"""Keys of ``[run]``: the keywords of :func:`magspring.simulate` a config may set -> (parser, unit)."""


# ------------------------------------------------------------------------------------------------------------------
# the run options record
# ------------------------------------------------------------------------------------------------------------------
@dataclass(frozen=True, kw_only=True)
class RunOptions:
    """Keyword options of :func:`magspring.simulate` from a ``[run]`` table.

    Parameters
    ----------
    duration : float
        Simulated time [s], > 0.
    method : str, optional
        Integrator (``auto``, ``dp54``, ``rk4``, ``reference``) [-].
    rtol : float, optional
        Relative tolerance [-].
    atol : float or tuple of float, optional
        Absolute tolerance, one value or one per state component [SI units of each state].
    output_rate : float, optional
        Output sample rate [Hz].
    settle : float, optional
        Start of the averaging window [s].
    store : bool, optional
        Keep the trajectories (None: the simulate default, True) [-].
    step : float, optional
        RK4 step [s].
    max_step : float, optional
        Largest adaptive step [s].
    max_steps : int, optional
        Step limit of the adaptive integrator [-].
    """

    duration: float
    method: str = "auto"
    rtol: float | None = None
    atol: float | tuple[float, ...] | None = None
    output_rate: float | None = None
    settle: float | None = None
    store: bool | None = None
    step: float | None = None
    max_step: float | None = None
    max_steps: int | None = None

    def kwargs(self) -> dict[str, Any]:
        """Keywords for :func:`magspring.simulate` (``duration`` excluded; unset options left at the defaults)."""
        out: dict[str, Any] = {"method": self.method}
        for name in ("rtol", "atol", "output_rate", "settle", "store", "step", "max_step", "max_steps"):
            v = getattr(self, name)
            if v is not None:
                out[name] = list(v) if isinstance(v, tuple) else v
        return out



# ------------------------------------------------------------------------------------------------------------------
# reading one value
# ------------------------------------------------------------------------------------------------------------------
class Context:
    """Error-message context of a build: where each key came from, and the folder of relative file names.

    Parameters
    ----------
    labels : mapping, optional
        ``(table, key) -> label`` used in messages instead of ``[table] key`` (a command-line option such as
        ``"--frequency"``, or a sweep's ``"parameter 'excitation.frequency'"``) [-].
    base_dir : pathlib.Path, optional
        Folder relative file names are resolved against (None: the current folder) [-].

    Examples
    --------
    >>> Context({("excitation", "frequency"): "--frequency"}, None).where("excitation", "frequency")
    '--frequency'
    >>> Context(None, None).where("run", "duration")
    '[run] duration'
    """

    def __init__(self, labels: Mapping[tuple[str, str], str] | None, base_dir: Path | None) -> None:
        self.labels = dict(labels or {})
        self.base_dir = base_dir

    def where(self, table: str, key: str) -> str:
        """How messages name ``key`` of ``table``: its label, or ``[table] key``.

        Parameters
        ----------
        table : str
            Dotted table name (``"system.spring"``) [-].
        key : str
            Key in that table [-].

        Returns
        -------
        str
        """
        return self.labels.get((table, key), f"[{table}] {key}")


def suggest(key: str, valid: tuple[str, ...] | list[str]) -> str:
    """The ``" (did you mean 'x'?)"`` part of a message for a misspelt ``key``, or ``""`` if nothing is close.

    Parameters
    ----------
    key : str
        The key given [-].
    valid : sequence of str
        The keys allowed there [-].

    Returns
    -------
    str
    """
    close = difflib.get_close_matches(key, list(valid), n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def check_keys(table: str, d: Mapping[str, Any], valid: tuple[str, ...] | list[str], what: str = "") -> None:
    """Raise a :class:`~magspring.errors.ConfigError` for the first key of ``d`` not in ``valid``.

    Parameters
    ----------
    table : str
        Table name for the message [-].
    d : mapping
        The table [-].
    valid : sequence of str
        The keys allowed [-].
    what : str, optional
        Text after the table name (``" (kind = 'sine')"``) [-].
    """
    for k in d:
        if k not in valid:
            raise ConfigError(
                f"unknown key {k!r} in [{table}]{what}{suggest(k, valid)}; valid keys: {', '.join(valid)}"
            )


def parse_value(ctx: Context, table: str, key: str, value: Any, spec: tuple[str, str]) -> Any:
    """One value of a table in SI units, or a :class:`~magspring.errors.ConfigError` naming where it came from.

    Parameters
    ----------
    ctx : Context
        Where the key came from, and the folder of relative file names [-].
    table : str
        Dotted table name (``"excitation"``, ``"system.spring"``) [-].
    key : str
        The key [-].
    value : Any
        The value as written (a number, a quantity string such as ``"25mm"``, a string, a bool, a list) [-].
    spec : tuple of str
        ``(parser, unit)``: a :data:`magspring.units.UNITS` kind or ``number``, ``int``, ``str``, ``bool``,
        ``path``, ``atol``; and the unit shown in messages [-].

    Returns
    -------
    Any
        The parsed value: a float in SI units, an int, a str (a path made absolute against ``ctx.base_dir``), a
        bool, or a tuple of floats (``atol``) [SI].
    """
    kind, unit = spec
    where = ctx.where(table, key)
    if kind == "str":
        if not isinstance(value, str):
            raise ConfigError(f"{where} must be a string, got {value!r}")
        return value
    if kind == "path":
        if not isinstance(value, str) or not value.strip():
            raise ConfigError(f"{where} must be a file name (string), got {value!r}")
        p = Path(value).expanduser()
        if not p.is_absolute() and ctx.base_dir is not None:
            p = ctx.base_dir / p
        return str(p)
    if kind == "bool":
        if not isinstance(value, bool):
            raise ConfigError(f"{where} must be true or false, got {value!r}")
        return value
    if kind == "int":
        if isinstance(value, str):
            try:
                value = int(value.strip())
            except ValueError:
                raise ConfigError(f"{where} must be an integer, got {value!r}") from None
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{where} must be an integer, got {value!r}")
        return value
    if kind == "atol":
        if isinstance(value, list):
            return tuple(_number(where, v, unit) for v in value)
        return _number(where, value, unit)
    if kind == "number":
        return _number(where, value, unit)
    try:
        return parse_quantity(value, kind)
    except InputError as exc:
        raise ConfigError(f"{where}: {exc}") from None


def _number(where: str, value: Any, unit: str) -> float:
    if isinstance(value, str):
        try:
            value = float(value.strip())
        except ValueError:
            raise ConfigError(
                f"{where} must be a plain number in {unit} (this key takes no unit suffix), got {value!r}"
            ) from None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"{where} must be a number {unit}, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ConfigError(f"{where} must be finite {unit}, got {value!r}")
    return v



def parse_fields(ctx: Context, table: str, d: Mapping[str, Any], spec: _Spec, what: str = "") -> dict[str, Any]:
    """Check a table's keys against ``spec`` and parse every value (:func:`parse_value`).

    Parameters
    ----------
    ctx : Context
        Where the keys came from [-].
    table : str
        Dotted table name (``"run"``, ``"system.spring"``) [-].
    d : mapping
        The table [-].
    spec : dict
        ``key -> (parser, unit)`` (:data:`RUN_FIELDS`, a :data:`SUBTABLES` entry...) [-].
    what : str, optional
        Text after the table name in messages [-].

    Returns
    -------
    dict
        ``key -> value`` in SI units [SI].
    """
    check_keys(table, d, tuple(spec), what)
    return {k: parse_value(ctx, table, k, v, spec[k]) for k, v in d.items()}


def check_kind(ctx: Context, table: str, d: Mapping[str, Any], kinds: tuple[str, ...], default: str | None) -> str:
    """The ``kind`` of a table, checked against ``kinds``.

    Parameters
    ----------
    ctx : Context
        Where the keys came from [-].
    table : str
        Table name (``"system"``, ``"excitation"``) [-].
    d : mapping
        The table [-].
    kinds : tuple of str
        Valid kinds (:data:`SYSTEM_KINDS`, :data:`EXCITATION_KINDS`) [-].
    default : str, optional
        Kind when the table has none (None: ``kind`` is required) [-].

    Returns
    -------
    str
    """
    k = d.get("kind", default)
    if k is None:
        raise ConfigError(f"{ctx.where(table, 'kind')} is required; valid kinds: {', '.join(kinds)}")
    if not isinstance(k, str) or k not in kinds:
        raise ConfigError(f"unknown {ctx.where(table, 'kind')} {k!r}{suggest(str(k), kinds)}; valid kinds: "
                          f"{', '.join(kinds)}")
    return k
