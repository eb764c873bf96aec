"""TOML run configurations: one file = one system, one excitation, one set of run options.

A run config is data only (read with :mod:`tomllib`, never evaluated). It maps onto the same parameter
dataclasses as the Python API, so ``load_config(path).run()`` is ``magspring.simulate(system, excitation,
duration, ...)`` with the objects you would have built by hand. Values that have a unit may be written as
quantity strings (``"25mm"``, ``"400kg"``, ``"100km/h"``, ``"9.8e-4 g2/Hz"``); bare numbers are SI. Keys
marked *number* below take plain numbers in the SI unit shown. Relative file names are relative to the config
file's folder.

Schema
------
``[system]``
    ``kind`` = ``"paper"`` | ``"physical"`` (default) | ``"quarter-car"``;
    ``preset`` = a preset name (default ``"paper-n52"`` for the 1-DOF models, ``"medium-car"`` for the quarter
    car); then field overrides of the chosen dataclass:

    * paper (:class:`~magspring.PaperModel`): ``mass`` [kg], ``force_law`` (paper | dipole | exact),
      ``gravity_sign`` (+1 as printed | -1), ``damping_law`` (eq9 | eq9-equilibrium | tangent),
      ``radicand_rule`` (stop | abs | zero), ``mu0`` [H/m] (number), ``g`` [m/s^2];
    * physical (:class:`~magspring.PhysicalModel`): ``mass`` [kg], ``c_mech`` [N s/m] (number),
      ``c_elec`` [N s/m] (number), ``g`` [m/s^2]. Damping not given explicitly comes from the damping ratios
      (preset or ``[system.damping]``) on the tangent stiffness at equilibrium, as
      :meth:`PhysicalModel.from_preset` does: ``c_mech = (zeta_m + zeta_p) c_c``, ``c_elec = zeta_e c_c``;
    * quarter-car (:class:`~magspring.QuarterCar`): ``sprung_mass`` [kg], ``unsprung_mass`` [kg],
      ``tyre_stiffness`` [N/m], ``tyre_damping`` [N s/m] (number), ``tyre_liftoff`` (bool), ``c_mech`` and
      ``c_elec`` [N s/m] (numbers; ``c_elec`` replaces the preset's coil), ``g`` [m/s^2].

``[system.spring]`` (:class:`~magspring.MagneticSpring`, all kinds)
    ``radius``, ``thickness``, ``travel`` [m]; ``remanence`` [T]; ``model`` (exact | dipole | paper; ignored by
    the paper model, which uses ``force_law``); ``fixed_radius``, ``fixed_thickness`` [m]; ``fixed_remanence``
    [T]; ``mu0`` [H/m] (number). Keys override the preset's spring.
``[system.damping]`` (:class:`~magspring.DampingSplit`; paper and physical)
    ``zeta_m``, ``zeta_e``, ``zeta_p`` [-].
``[system.coil]`` (:class:`~magspring.Coil`; physical and quarter-car)
    ``k_t`` [N/A] (number), ``r_coil``, ``r_load`` [ohm], ``inductance`` [H] (number). Overrides the preset's
    coil; without one, ``k_t``, ``r_coil`` and ``r_load`` are required.
``[system.bump_stop]`` (:class:`~magspring.BumpStop`; physical and quarter-car)
    ``stiffness`` [N/m], ``clearance`` [m], ``damping`` [N s/m] (number).
``[system.efficiency]`` (:class:`~magspring.Efficiency`, all kinds)
    ``matching``, ``mppt``, ``system`` [-].
``[excitation]``
    ``kind`` = ``"sine"`` | ``"noise"`` | ``"road"`` (required), then

    * sine (:class:`~magspring.Sinusoid`): ``frequency`` [Hz]; ``amplitude`` [m/s^2] (``"1g"`` allowed) *or*
      ``displacement`` [m]; ``phase`` [rad] (number);
    * noise (:class:`~magspring.WhiteNoise`): ``psd`` [(m/s^2)^2/Hz] (``"9.8e-4 g2/Hz"``), ``band`` [Hz],
      ``seed`` (int, default 1), ``sample_rate`` [Hz] (default 2.5 x band);
    * road (:meth:`RoadProfile.at_speed`): ``speed`` [m/s] (``"100 km/h"``, required) and either ``file``
      (profile CSV/TXT, or ``.crg``) with optional ``elevation_unit``, or a synthetic ISO 8608 road: ``iso``
      (class A-H) or ``gd0`` [m^3] (number), ``seed`` (int, default 1), ``length`` [m] (default
      max(1 km, the distance the run needs)), ``dx`` [m] (default 0.05 m); ``repeat`` (bool) loops a profile
      that is shorter than the run.
``[run]`` (keywords of :func:`magspring.simulate`)
    ``duration`` [s] (default: 20 s for a sine, 500 s for noise, the whole road for a road), ``method`` (auto |
    dp54 | rk4 | reference), ``rtol`` [-], ``atol`` (number or list, SI per state), ``output_rate`` [Hz],
    ``settle`` [s], ``store`` (bool), ``step`` [s], ``max_step`` [s], ``max_steps`` (int).

Unknown tables and keys are a :class:`~magspring.errors.ConfigError` naming the key, its table and the valid
keys.

Example
-------
::

    [system]
    kind = "physical"
    preset = "paper-n52"
    mass = "400kg"

    [system.spring]
    travel = "500mm"

    [excitation]
    kind = "sine"
    frequency = "2Hz"
    amplitude = "1 m/s2"

    [run]
    duration = "20s"
    method = "dp54"
"""

from __future__ import annotations

import copy
import difflib
import functools
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib  # type: ignore[no-redef]

from magspring.errors import ConfigError, InputError
from magspring.units import parse_quantity

__all__ = [
    "DEFAULT_DURATIONS",
    "DEFAULT_PRESETS",
    "DEFAULT_SEED",
    "EXCITATION_KINDS",
    "SYSTEM_KINDS",
    "RunConfig",
    "RunOptions",
    "build_config",
    "load_config",
    "merge_config",
    "read_config_dict",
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
_SUBTABLES: dict[str, _Spec] = {"spring": _SPRING, "damping": _DAMPING, "coil": _COIL, "bump_stop": _BUMP,
                                "efficiency": _EFF}
_REQUIRED_NEW = {"coil": ("k_t", "r_coil", "r_load"), "bump_stop": ("stiffness", "clearance")}

_SYSTEM_FIELDS: dict[str, _Spec] = {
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
_SYSTEM_TABLES: dict[str, tuple[str, ...]] = {
    "paper": ("spring", "damping", "efficiency"),
    "physical": ("spring", "damping", "coil", "bump_stop", "efficiency"),
    "quarter-car": ("spring", "coil", "bump_stop", "efficiency"),
}
_EXCITATION_FIELDS: dict[str, _Spec] = {
    "sine": {"frequency": ("frequency", "[Hz]"), "amplitude": ("acceleration", "[m/s^2]"),
             "displacement": ("length", "[m]"), "phase": ("number", "[rad]")},
    "noise": {"psd": ("accel_psd", "[(m/s^2)^2/Hz]"), "band": ("frequency", "[Hz]"), "seed": ("int", "[-]"),
              "sample_rate": ("frequency", "[Hz]")},
    "road": {"speed": ("speed", "[m/s]"), "file": ("path", ""), "elevation_unit": ("str", ""),
             "iso": ("str", ""), "gd0": ("number", "[m^3]"), "seed": ("int", "[-]"), "length": ("length", "[m]"),
             "dx": ("length", "[m]"), "repeat": ("bool", "")},
}
_RUN: _Spec = {
    "duration": ("time", "[s]"), "method": ("str", ""), "rtol": ("number", "[-]"), "atol": ("atol", "[SI]"),
    "output_rate": ("frequency", "[Hz]"), "settle": ("time", "[s]"), "store": ("bool", ""),
    "step": ("time", "[s]"), "max_step": ("time", "[s]"), "max_steps": ("int", "[-]"),
}
_TOP = ("system", "excitation", "run")


# ------------------------------------------------------------------------------------------------------------------
# records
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


@dataclass(frozen=True, kw_only=True)
class RunConfig:
    """A loaded run configuration: the system, the excitation and the run options.

    Parameters
    ----------
    system : PaperModel, PhysicalModel or QuarterCar
        The suspension [-].
    excitation : Sinusoid, WhiteNoise or SampledSignal
        The base motion (a road is already a SampledSignal at the given speed) [-].
    options : RunOptions
        Keywords of :func:`magspring.simulate` [-].
    system_kind : str
        ``paper``, ``physical`` or ``quarter-car`` [-].
    excitation_kind : str
        ``sine``, ``noise`` or ``road`` [-].
    road : RoadProfile, optional
        The road profile of a road excitation [-].
    source : str, optional
        The config file, if any [-].
    data : dict
        The (merged) tables the config was built from, for provenance [-].
    seed : int, optional
        Seed of the white noise or the synthetic road (given, or :data:`DEFAULT_SEED`); None for a sine or a
        road file [-].
    """

    system: Any
    excitation: Any
    options: RunOptions
    system_kind: str
    excitation_kind: str
    road: Any = None
    source: str | None = None
    data: dict[str, Any] = field(default_factory=dict)
    seed: int | None = None

    @property
    def duration(self) -> float:
        """Simulated time [s]."""
        return self.options.duration

    def run(self, **overrides: Any):
        """Run :func:`magspring.simulate` with this configuration.

        Parameters
        ----------
        **overrides
            Keywords passed on to :func:`magspring.simulate` over the config's own (e.g. ``progress=True``,
            ``store=False``), each in that function's units [-].


        Returns
        -------
        SimulationResult
        """
        from magspring import simulate

        kw = self.options.kwargs()
        kw.update(overrides)
        return simulate(self.system, self.excitation, self.options.duration, **kw)

    def provenance(self) -> dict[str, Any]:
        """Where this run came from: the config file and the tables (for result metadata) [-]."""
        out = {"config_file": self.source, "config": copy.deepcopy(self.data),
               "system_kind": self.system_kind, "excitation_kind": self.excitation_kind}
        if self.seed is not None:
            out["seed"] = self.seed
        return out


# ------------------------------------------------------------------------------------------------------------------
# reading and merging
# ------------------------------------------------------------------------------------------------------------------
def read_config_dict(path: str | os.PathLike) -> dict[str, Any]:
    """Read a TOML config file into plain tables (no validation beyond TOML syntax).

    Parameters
    ----------
    path : str or os.PathLike
        The ``.toml`` file [-].

    Returns
    -------
    dict
        The tables.
    """
    p = Path(path)
    if not p.is_file():
        raise ConfigError(f"config file {str(p)!r} does not exist (or is not a file); give the path of a .toml file")
    try:
        with open(p, "rb") as fh:
            return tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"config file {str(p)!r} is not valid TOML: {exc}") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(f"config file {str(p)!r} is not UTF-8 text: {exc}") from None


def merge_config(base: Mapping[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    """Deep-merge two config dicts: tables merge key by key, ``override`` wins on scalar values.

    Parameters
    ----------
    base : mapping
        Tables from the file [-].
    override : mapping
        Tables from the command line (or code) [-].

    Returns
    -------
    dict
        A new merged dict (inputs unchanged).
    """
    out = copy.deepcopy(dict(base))
    for k, v in override.items():
        if isinstance(v, Mapping) and isinstance(out.get(k), Mapping):
            out[k] = merge_config(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def load_config(path: str | os.PathLike, *, overrides: Mapping[str, Any] | None = None,
                labels: Mapping[tuple[str, str], str] | None = None) -> RunConfig:
    """Load a TOML run config and build its system, excitation and run options.

    Parameters
    ----------
    path : str or os.PathLike
        The ``.toml`` file (schema: module docstring) [-].
    overrides : mapping, optional
        Tables merged over the file's (:func:`merge_config`), e.g. from command-line options [-].
    labels : mapping, optional
        ``(table, key) -> label`` used in error messages instead of ``[table] key`` (e.g. ``"--frequency"``) [-].

    Returns
    -------
    RunConfig
    """
    p = Path(path)
    data = read_config_dict(p)
    if overrides:
        data = merge_config(data, overrides)
    return build_config(data, base_dir=p.parent, source=str(p), labels=labels)


# ------------------------------------------------------------------------------------------------------------------
# building
# ------------------------------------------------------------------------------------------------------------------
class _Ctx:
    """Error-message context: where each key came from."""

    def __init__(self, labels: Mapping[tuple[str, str], str] | None, base_dir: Path | None) -> None:
        self.labels = dict(labels or {})
        self.base_dir = base_dir

    def where(self, table: str, key: str) -> str:
        return self.labels.get((table, key), f"[{table}] {key}")


def synthetic_road_length(speed: float, duration: float | None, minimum: float = DEFAULT_ROAD_LENGTH) -> float:
    """Length of a synthetic road that covers ``duration`` [s] at ``speed`` [m/s] with the record margin
    (1 s beyond the run), and at least ``minimum`` [m]; ``duration`` None gives ``minimum``."""
    if duration is None:
        return float(minimum)
    length = float(max(minimum, math.ceil(speed * (duration + _ROAD_MARGIN_S))))
    if length > MAX_SYNTHETIC_ROAD_LENGTH:
        raise InputError(
            f"a {duration:g} s run at {speed * 3.6:.4g} km/h drives {speed * duration:.4g} m of road, more than the "
            f"{MAX_SYNTHETIC_ROAD_LENGTH / 1e3:g} km a synthetic road may have (its samples would not fit in "
            f"memory); shorten the duration (--duration, [run] duration), e.g. to "
            f"{MAX_SYNTHETIC_ROAD_LENGTH / speed / 2:.3g} s, or loop a shorter road (--repeat)"
        )
    return length


def _set_true(label: str) -> str:
    """How to switch a boolean on where it came from: a CLI flag as it is, a TOML key as ``key = true``."""
    return label if label.startswith("--") else f"{label} = true"


def _suggest(key: str, valid: tuple[str, ...] | list[str]) -> str:
    close = difflib.get_close_matches(key, list(valid), n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _check_keys(table: str, d: Mapping[str, Any], valid: tuple[str, ...] | list[str], what: str = "") -> None:
    for k in d:
        if k not in valid:
            raise ConfigError(
                f"unknown key {k!r} in [{table}]{what}{_suggest(k, valid)}; valid keys: {', '.join(valid)}"
            )


def _table(d: Mapping[str, Any], key: str, parent: str) -> dict[str, Any]:
    v = d.get(key, {})
    if not isinstance(v, Mapping):
        name = f"{parent}.{key}" if parent else key
        raise ConfigError(f"[{name}] must be a table (a [{name}] section), got the value {v!r}")
    return dict(v)


def _parse(ctx: _Ctx, table: str, key: str, value: Any, spec: tuple[str, str]) -> Any:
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


def _fields(ctx: _Ctx, table: str, d: Mapping[str, Any], spec: _Spec, what: str = "") -> dict[str, Any]:
    _check_keys(table, d, tuple(spec), what)
    return {k: _parse(ctx, table, k, v, spec[k]) for k, v in d.items()}


def _synthetic_road(road_class: Any, **kw: Any):
    """:func:`~magspring.excitation.roads.iso8608_profile`, kept for the last two recipes: a sweep over speeds
    on one synthetic road then synthesises it once, and the road's memo of its spline and samples
    (:meth:`RoadProfile.at_speed`) serves every speed. The profile is immutable (read-only arrays)."""
    from magspring.excitation.roads import iso8608_profile

    try:
        hash((road_class, *kw.items()))
    except TypeError:  # not a valid recipe: let the builder say what is wrong with it
        return iso8608_profile(road_class, **kw)
    return _synthetic_road_cached(road_class, **kw)


@functools.lru_cache(maxsize=2)
def _synthetic_road_cached(road_class: Any, **kw: Any):
    from magspring.excitation.roads import iso8608_profile

    return iso8608_profile(road_class, **kw)


def _build(label: str, fn, *args: Any, **kw: Any) -> Any:
    """Call a constructor, turning its InputError into a ConfigError that names the table."""
    try:
        return fn(*args, **kw)
    except ConfigError:
        raise
    except InputError as exc:
        raise ConfigError(f"{label}: {exc}") from None


def build_config(data: Mapping[str, Any], *, base_dir: str | os.PathLike | None = None, source: str | None = None,
                 labels: Mapping[tuple[str, str], str] | None = None) -> RunConfig:
    """Build a :class:`RunConfig` from config tables (as read from TOML).

    Parameters
    ----------
    data : mapping
        Tables ``system``, ``excitation``, ``run`` (schema: module docstring) [-].
    base_dir : str or os.PathLike, optional
        Folder relative file names are resolved against [-] (default: the current folder).
    source : str, optional
        Where the tables came from, for provenance [-].
    labels : mapping, optional
        ``(table, key) -> label`` for error messages [-].

    Returns
    -------
    RunConfig
    """
    if not isinstance(data, Mapping):
        raise ConfigError(f"a config must be a table of tables, got {type(data).__name__}")
    ctx = _Ctx(labels, Path(base_dir) if base_dir is not None else None)
    for k, v in data.items():
        if k not in _TOP:
            hint = _suggest(k, _TOP)
            if not isinstance(v, Mapping):
                owner = _owner(k)
                if owner:
                    hint = f" (it belongs in the [{owner}] table)"
            raise ConfigError(
                f"unknown {'table' if isinstance(v, Mapping) else 'key'} {k!r} at the top level{hint}; "
                f"valid tables: {', '.join(f'[{t}]' for t in _TOP)}"
            )
    sys_t = _table(data, "system", "")
    exc_t = _table(data, "excitation", "")
    run_t = _table(data, "run", "")
    if not exc_t:
        raise ConfigError(
            "the config has no [excitation] table; add one with kind = \"sine\", \"noise\" or \"road\" "
            "(e.g. kind = \"sine\", frequency = \"2Hz\", amplitude = \"1m/s2\")"
        )
    run_fields = _fields(ctx, "run", run_t, _RUN)
    exc_kind = _kind(ctx, "excitation", exc_t, EXCITATION_KINDS, None)
    system, sys_kind = _system(ctx, sys_t)
    duration = run_fields.get("duration")
    excitation, road, duration = _excitation(ctx, exc_kind, exc_t, duration, run_fields)
    options = _run_options(ctx, run_fields, duration, exc_kind, excitation)
    seed = None
    if exc_kind == "noise" or (exc_kind == "road" and "file" not in exc_t):
        seed = int(getattr(excitation, "seed", None) or exc_t.get("seed", DEFAULT_SEED))
    return RunConfig(system=system, excitation=excitation, options=options, system_kind=sys_kind,
                     excitation_kind=exc_kind, road=road, source=source,
                     data={"system": sys_t, "excitation": exc_t, "run": run_t}, seed=seed)


def _owner(key: str) -> str | None:
    """The table a misplaced top-level key belongs to."""
    if key in _RUN:
        return "run"
    if any(key in spec for spec in _EXCITATION_FIELDS.values()):
        return "excitation"
    if key in ("kind", "preset") or any(key in spec for spec in _SYSTEM_FIELDS.values()):
        return "system"
    return None


def _kind(ctx: _Ctx, table: str, d: Mapping[str, Any], kinds: tuple[str, ...], default: str | None) -> str:
    k = d.get("kind", default)
    if k is None:
        raise ConfigError(f"{ctx.where(table, 'kind')} is required; valid kinds: {', '.join(kinds)}")
    if not isinstance(k, str) or k not in kinds:
        raise ConfigError(f"unknown {ctx.where(table, 'kind')} {k!r}{_suggest(str(k), kinds)}; valid kinds: "
                          f"{', '.join(kinds)}")
    return k


# -- system ---------------------------------------------------------------------------------------------------------
def _system(ctx: _Ctx, d: dict[str, Any]) -> tuple[Any, str]:
    from magspring.presets import get_preset, preset_names

    kind = _kind(ctx, "system", d, SYSTEM_KINDS, "physical")
    preset = d.get("preset", DEFAULT_PRESETS[kind])
    if not isinstance(preset, str) or preset not in preset_names():
        raise ConfigError(f"unknown {ctx.where('system', 'preset')} {preset!r}{_suggest(str(preset), preset_names())}"
                          f"; valid presets: {', '.join(preset_names())}")
    tables = _SYSTEM_TABLES[kind]
    spec = _SYSTEM_FIELDS[kind]
    scalars = {k: v for k, v in d.items() if k not in ("kind", "preset") and not isinstance(v, Mapping)}
    subs = {k: v for k, v in d.items() if isinstance(v, Mapping)}
    what = f" for kind {kind!r}"
    for k in scalars:
        if k not in spec:
            other = [kk for kk, s in _SYSTEM_FIELDS.items() if k in s and kk != kind]
            hint = f" (it applies to kind {' / '.join(repr(o) for o in other)})" if other else _suggest(k, tuple(spec))
            raise ConfigError(f"unknown key {k!r} in [system]{what}{hint}; valid keys: kind, preset, "
                              f"{', '.join(spec)}; tables: {', '.join(f'[system.{t}]' for t in tables)}")
    for k in subs:
        if k not in tables:
            other = [kk for kk, ts in _SYSTEM_TABLES.items() if k in ts and kk != kind]
            hint = (f" (it applies to kind {' / '.join(repr(o) for o in other)})" if other
                    else _suggest(k, tables))
            raise ConfigError(f"unknown table [system.{k}]{what}{hint}; valid tables: "
                              f"{', '.join(f'[system.{t}]' for t in tables)}")
    vals = {k: _parse(ctx, "system", k, v, spec[k]) for k, v in scalars.items()}
    sub = {k: _fields(ctx, f"system.{k}", v, _SUBTABLES[k]) for k, v in subs.items()}
    pr = get_preset(preset)
    builder = {"paper": _paper, "physical": _physical, "quarter-car": _quarter_car}[kind]
    return builder(ctx, preset, pr, vals, sub), kind


def _replace_or_new(label: str, cls, current: Any, over: dict[str, Any], table: str) -> Any:
    if current is not None:
        return _build(label, replace, current, **over) if over else current
    missing = [k for k in _REQUIRED_NEW.get(table, ()) if k not in over]
    if missing:
        raise ConfigError(f"[system.{table}] needs {', '.join(missing)} (the preset has no {table.replace('_', ' ')} "
                          f"to start from); valid keys: {', '.join(_SUBTABLES[table])}")
    return _build(label, cls, **over)


def _one_dof_preset(preset: str, pr: Any, kind: str) -> Any:
    from magspring.presets import Preset, presets_of_kind

    if not isinstance(pr, Preset):
        ok = list(presets_of_kind("1-dof"))
        raise ConfigError(
            f"[system] preset {preset!r} is a quarter car; use kind = \"quarter-car\" with it, or a 1-DOF preset "
            f"for kind {kind!r}: {', '.join(ok)}"
        )
    return pr


def _paper(ctx: _Ctx, preset: str, pr: Any, vals: dict[str, Any], sub: dict[str, dict[str, Any]]) -> Any:
    from magspring.dynamics.paper_1dof import PaperModel
    from magspring.physics.spring import MagneticSpring
    from magspring.physics.transducer import DampingSplit, Efficiency

    pr = _one_dof_preset(preset, pr, "paper")
    kw: dict[str, Any] = {
        "spring": _replace_or_new("[system.spring]", MagneticSpring, pr.spring, sub.get("spring", {}), "spring"),
        "mass": pr.mass,
        "damping": _replace_or_new("[system.damping]", DampingSplit, pr.damping, sub.get("damping", {}), "damping"),
        "efficiency": _replace_or_new("[system.efficiency]", Efficiency, pr.efficiency, sub.get("efficiency", {}),
                                      "efficiency"),
    }
    kw.update(vals)
    return _build("[system]", PaperModel, **kw)


def _physical(ctx: _Ctx, preset: str, pr: Any, vals: dict[str, Any], sub: dict[str, dict[str, Any]]) -> Any:
    from magspring.dynamics.common import BumpStop
    from magspring.dynamics.physical_1dof import PhysicalModel
    from magspring.physics.spring import MagneticSpring
    from magspring.physics.transducer import Coil, DampingSplit, Efficiency

    pr = _one_dof_preset(preset, pr, "physical")
    spring = _replace_or_new("[system.spring]", MagneticSpring, pr.spring, sub.get("spring", {}), "spring")
    damp_over = sub.get("damping", {})
    damping = _replace_or_new("[system.damping]", DampingSplit, pr.damping, damp_over, "damping")
    eff = _replace_or_new("[system.efficiency]", Efficiency, pr.efficiency, sub.get("efficiency", {}), "efficiency")
    coil = _replace_or_new("[system.coil]", Coil, None, sub["coil"], "coil") if "coil" in sub else None
    bump = (_replace_or_new("[system.bump_stop]", BumpStop, None, sub["bump_stop"], "bump_stop")
            if "bump_stop" in sub else None)
    mass = vals.get("mass", pr.mass)
    g_kw = {"g": vals["g"]} if "g" in vals else {}
    explicit_e = "c_elec" in vals or coil is not None
    if "c_mech" in vals and ({"zeta_m", "zeta_p"} & set(damp_over)):
        raise ConfigError("[system] c_mech and [system.damping] zeta_m/zeta_p both set the mechanical damping of "
                          "the physical model; give one of them")
    if explicit_e and "zeta_e" in damp_over:
        raise ConfigError("[system.damping] zeta_e and [system] c_elec / [system.coil] both set the electrical "
                          "damping of the physical model; give one of them")
    if "c_elec" in vals and coil is not None:
        raise ConfigError("[system] c_elec and [system.coil] both set the electrical damping; give c_elec or a coil "
                          "(the coil defines c_e = K_t^2/(R_c + R_L))")
    zm = damping.zeta_m + damping.zeta_p
    if "c_mech" not in vals and not explicit_e:
        # exactly PhysicalModel.from_preset / from_damping_ratio
        return _build("[system]", PhysicalModel.from_damping_ratio, spring, mass, zeta_m=zm,
                      zeta_e=damping.zeta_e, efficiency=eff, bump_stop=bump, **g_kw)
    c_mech = vals.get("c_mech")
    c_elec = vals.get("c_elec")
    if c_mech is None or (c_elec is None and coil is None):
        y0 = _build("[system.spring]", spring.equilibrium, mass, **g_kw)
        cc = 2.0 * math.sqrt(float(spring.stiffness(y0)) * mass)
        if c_mech is None:
            c_mech = zm * cc
        if c_elec is None and coil is None:
            c_elec = damping.zeta_e * cc
    return _build("[system]", PhysicalModel, spring=spring, mass=mass, c_mech=c_mech, c_elec=c_elec, coil=coil,
                  bump_stop=bump, efficiency=eff, **g_kw)


def _quarter_car(ctx: _Ctx, preset: str, pr: Any, vals: dict[str, Any], sub: dict[str, dict[str, Any]]) -> Any:
    from magspring.dynamics.common import BumpStop
    from magspring.dynamics.quarter_car import QuarterCar
    from magspring.physics.spring import MagneticSpring
    from magspring.physics.transducer import Coil, Efficiency

    if not isinstance(pr, QuarterCar):
        from magspring.presets import get_preset, preset_names

        ok = [n for n in preset_names() if isinstance(get_preset(n), QuarterCar)]
        raise ConfigError(f"[system] preset {preset!r} is not a quarter car; quarter-car presets: {', '.join(ok)} "
                          f"(or use kind = \"physical\" / \"paper\" with it)")
    qc = pr
    if not isinstance(qc.suspension_spring, MagneticSpring) and "spring" in sub:
        raise ConfigError("[system.spring] overrides a MagneticSpring, but this preset's suspension is "
                          f"{type(qc.suspension_spring).__name__}")
    changes: dict[str, Any] = dict(vals)
    if "spring" in sub:
        changes["suspension_spring"] = _replace_or_new("[system.spring]", MagneticSpring, qc.suspension_spring,
                                                       sub["spring"], "spring")
    if "efficiency" in sub:
        changes["efficiency"] = _replace_or_new("[system.efficiency]", Efficiency, qc.efficiency, sub["efficiency"],
                                                "efficiency")
    if "bump_stop" in sub:
        changes["bump_stop"] = _replace_or_new("[system.bump_stop]", BumpStop, qc.bump_stop, sub["bump_stop"],
                                               "bump_stop")
    coil_over = sub.get("coil")
    if "c_elec" in vals:
        if coil_over is not None:
            raise ConfigError("[system] c_elec and [system.coil] both set the electrical damping; give one of them")
        changes["coil"] = None  # an explicit viscous electrical damping replaces the preset's coil
    car = _build("[system]", replace, qc, **changes) if changes else qc
    if coil_over is not None:
        if set(coil_over) == {"r_load"} and car.coil is not None:
            car = _build("[system.coil]", car.with_load_resistance, coil_over["r_load"])
        else:
            coil = _replace_or_new("[system.coil]", Coil, car.coil, coil_over, "coil")
            car = _build("[system.coil]", replace, car, coil=coil)
    return car


# -- excitation -----------------------------------------------------------------------------------------------------
def _positive(ctx: _Ctx, table: str, key: str, v: float | None, unit: str, fix: str = "") -> None:
    if v is not None and not v > 0:
        raise ConfigError(f"{ctx.where(table, key)} must be > 0 {unit}, got {v!r}{fix}")


def _excitation(ctx: _Ctx, kind: str, d: dict[str, Any], duration: float | None,
                run: dict[str, Any]) -> tuple[Any, Any, float]:
    from magspring.excitation.signals import Sinusoid, WhiteNoise

    body = {k: v for k, v in d.items() if k != "kind"}
    spec = _EXCITATION_FIELDS[kind]
    _check_keys("excitation", body, ("kind", *spec), f" (kind = {kind!r})")
    vals = {k: _parse(ctx, "excitation", k, v, spec[k]) for k, v in body.items()}
    if duration is not None:
        _positive(ctx, "run", "duration", duration, "[s]", "; give a positive simulated time, e.g. 20s")
    if kind == "sine":
        if "frequency" not in vals:
            raise ConfigError(f"{ctx.where('excitation', 'frequency')} is required for a sine (e.g. 10Hz)")
        _positive(ctx, "excitation", "frequency", vals["frequency"], "[Hz]", "; give a positive frequency")
        if ("amplitude" in vals) == ("displacement" in vals):
            raise ConfigError(
                f"a sine needs exactly one of {ctx.where('excitation', 'amplitude')} [m/s^2] or "
                f"{ctx.where('excitation', 'displacement')} [m]"
            )
        for k in ("amplitude", "displacement"):
            if k in vals and vals[k] < 0:
                raise ConfigError(f"{ctx.where('excitation', k)} must be >= 0, got {vals[k]!r}")
        exc = _build("[excitation]", Sinusoid, **vals)
        return exc, None, DEFAULT_DURATIONS["sine"] if duration is None else duration
    if kind == "noise":
        vals.setdefault("seed", DEFAULT_SEED)
        for k in ("psd", "band"):
            if k not in vals:
                eg = {"psd": "9.8e-4 g2/Hz", "band": "2000Hz"}[k]
                raise ConfigError(f"{ctx.where('excitation', k)} is required for noise (e.g. {eg})")
        _positive(ctx, "excitation", "psd", vals["psd"], "[(m/s^2)^2/Hz]",
                  "; give a positive one-sided PSD level, e.g. 9.8e-4 g2/Hz")
        _positive(ctx, "excitation", "band", vals["band"], "[Hz]", "; give the upper band edge, e.g. 2000Hz")
        _positive(ctx, "excitation", "sample_rate", vals.get("sample_rate"), "[Hz]")
        if vals["seed"] < 0:
            raise ConfigError(f"{ctx.where('excitation', 'seed')} must be >= 0, got {vals['seed']!r}")
        rate = run.get("output_rate")
        if rate is not None and rate > 0 and vals["band"] > rate / 2:
            raise ConfigError(
                f"{ctx.where('excitation', 'band')} {vals['band']:g} Hz is above the Nyquist frequency "
                f"{rate / 2:g} Hz of {ctx.where('run', 'output_rate')} {rate:g} Hz; raise the output rate above "
                f"{2 * vals['band']:g} Hz or lower the band"
            )
        exc = _build("[excitation]", WhiteNoise, **vals)
        return exc, None, DEFAULT_DURATIONS["noise"] if duration is None else duration
    return _road(ctx, vals, duration)


def _road(ctx: _Ctx, vals: dict[str, Any], duration: float | None) -> tuple[Any, Any, float]:
    from magspring.io.roads import read_opencrg, read_profile

    w = ctx.where
    if "speed" not in vals:
        raise ConfigError(f"{w('excitation', 'speed')} is required for a road (e.g. 100 km/h)")
    v = vals["speed"]
    _positive(ctx, "excitation", "speed", v, "[m/s]", "; the vehicle drives forwards, e.g. 100 km/h")
    sources = [k for k in ("file", "iso", "gd0") if k in vals]
    if len(sources) != 1:
        raise ConfigError(
            f"a road needs exactly one of {w('excitation', 'file')} (a profile), {w('excitation', 'iso')} "
            f"(ISO 8608 class A-H) or {w('excitation', 'gd0')} [m^3]; got "
            f"{', '.join(sources) if sources else 'none'}"
        )
    repeat = bool(vals.get("repeat", False))
    if "file" in vals:
        for k in ("seed", "length", "dx"):
            if k in vals:
                raise ConfigError(f"{w('excitation', k)} applies to a synthetic road (iso / gd0), not to a file")
        f = vals["file"]
        if not Path(f).is_file():
            raise ConfigError(f"{w('excitation', 'file')}: road profile {f!r} does not exist")
        if f.lower().endswith(".crg"):
            if "elevation_unit" in vals:
                raise ConfigError(f"{w('excitation', 'elevation_unit')} does not apply to OpenCRG files")
            prof = _build(w("excitation", "file"), read_opencrg, f)
        else:
            prof = _build(w("excitation", "file"), read_profile, f, elevation_unit=vals.get("elevation_unit"))
    else:
        if "elevation_unit" in vals:
            raise ConfigError(f"{w('excitation', 'elevation_unit')} applies to a profile file only")
        vals.setdefault("seed", DEFAULT_SEED)
        if vals["seed"] < 0:
            raise ConfigError(f"{w('excitation', 'seed')} must be >= 0, got {vals['seed']!r}")
        _positive(ctx, "excitation", "length", vals.get("length"), "[m]")
        _positive(ctx, "excitation", "dx", vals.get("dx"), "[m]")
        _positive(ctx, "excitation", "gd0", vals.get("gd0"), "[m^3]")
        length = vals.get("length")
        if length is None:
            length = synthetic_road_length(v, duration if duration is not None and duration > 0 else None)
        src_label = w("excitation", "iso" if "iso" in vals else "gd0")
        prof = _build(src_label, _synthetic_road, vals.get("iso"), gd0=vals.get("gd0"), length=length,
                      dx=vals.get("dx", DEFAULT_ROAD_DX), seed=vals["seed"])
    label = "[excitation] road"
    if duration is None:
        sig = _build(label, prof.at_speed, v)
        return sig, prof, sig.duration
    _positive(ctx, "run", "duration", duration, "[s]")
    want = duration + _ROAD_MARGIN_S
    if v * want <= prof.length or repeat:
        sig = _build(label, prof.at_speed, v, duration=want, repeat=repeat)
    else:
        sig = _build(label, prof.at_speed, v)
        if sig.duration < duration:
            raise ConfigError(
                f"road {prof.name!r} is {prof.length:.6g} m long: {sig.duration:.6g} s at {v * 3.6:.4g} km/h, "
                f"shorter than the requested {w('run', 'duration')} {duration:g} s; shorten the run, lower the "
                f"speed, use a longer road, or loop it ({_set_true(w('excitation', 'repeat'))})"
            )
    return sig, prof, duration


# -- run ------------------------------------------------------------------------------------------------------------
def _run_options(ctx: _Ctx, vals: dict[str, Any], duration: float, exc_kind: str, excitation: Any) -> RunOptions:
    from magspring.solve.api import METHODS

    w = ctx.where
    _positive(ctx, "run", "duration", duration, "[s]", "; give a positive simulated time, e.g. 20s")
    method = vals.get("method", "auto")
    if method not in METHODS:
        raise ConfigError(f"unknown {w('run', 'method')} {method!r}{_suggest(method, METHODS)}; valid methods: "
                          f"{', '.join(METHODS)}")
    for k, unit in (("rtol", "[-]"), ("output_rate", "[Hz]"), ("step", "[s]"), ("max_step", "[s]")):
        _positive(ctx, "run", k, vals.get(k), unit)
    settle = vals.get("settle")
    if settle is not None:
        if settle < 0:
            raise ConfigError(f"{w('run', 'settle')} must be >= 0 [s], got {settle!r}")
        if settle >= duration:
            raise ConfigError(f"{w('run', 'settle')} ({settle:g} s) must be shorter than the duration "
                              f"({duration:g} s)")
    atol = vals.get("atol")
    if atol is not None:
        items = atol if isinstance(atol, tuple) else (atol,)
        if not items or any(a <= 0 for a in items):
            raise ConfigError(f"{w('run', 'atol')} must be > 0 (one value, or one per state component), "
                              f"got {atol!r}")
    ms = vals.get("max_steps")
    if ms is not None and ms <= 0:
        raise ConfigError(f"{w('run', 'max_steps')} must be a positive integer, got {ms!r}")
    return RunOptions(duration=float(duration), method=method, rtol=vals.get("rtol"), atol=atol,
                      output_rate=vals.get("output_rate"), settle=settle, store=vals.get("store"),
                      step=vals.get("step"), max_step=vals.get("max_step"), max_steps=ms)
