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

The vocabulary of these tables (keys, units, parsing) is :mod:`magspring.io.schema`; the builder of each table,
public for every caller that builds systems and excitations from tables (sweeps too), is :mod:`magspring.io.build`.
"""

from __future__ import annotations

import copy
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib  # type: ignore[no-redef]

from magspring.errors import ConfigError
from magspring.io.build import build_excitation, build_run_options, build_system
from magspring.io.build import synthetic_road_length as synthetic_road_length  # importable from here, as before
from magspring.io.schema import _ROAD_MARGIN_S as _ROAD_MARGIN_S  # importable from here, as before
from magspring.io.schema import (
    DEFAULT_DURATIONS,
    DEFAULT_PRESETS,
    DEFAULT_SEED,
    EXCITATION_FIELDS,
    EXCITATION_KINDS,
    RUN_FIELDS,
    SYSTEM_FIELDS,
    SYSTEM_KINDS,
    Context,
    RunOptions,
    check_kind,
    parse_fields,
    suggest,
)
from magspring.io.schema import DEFAULT_ROAD_DX as DEFAULT_ROAD_DX
from magspring.io.schema import DEFAULT_ROAD_LENGTH as DEFAULT_ROAD_LENGTH
from magspring.io.schema import MAX_SYNTHETIC_ROAD_LENGTH as MAX_SYNTHETIC_ROAD_LENGTH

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

_TOP = ("system", "excitation", "run")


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
        from magspring.solve.api import simulate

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
# building (each table through the public builder of magspring.io.build)
# ------------------------------------------------------------------------------------------------------------------
def _table(d: Mapping[str, Any], key: str, parent: str) -> dict[str, Any]:
    v = d.get(key, {})
    if not isinstance(v, Mapping):
        name = f"{parent}.{key}" if parent else key
        raise ConfigError(f"[{name}] must be a table (a [{name}] section), got the value {v!r}")
    return dict(v)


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
    ctx = Context(labels, Path(base_dir) if base_dir is not None else None)
    for k, v in data.items():
        if k not in _TOP:
            hint = suggest(k, _TOP)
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
    run_fields = parse_fields(ctx, "run", run_t, RUN_FIELDS)
    exc_kind = check_kind(ctx, "excitation", exc_t, EXCITATION_KINDS, None)
    system, sys_kind = build_system(ctx, sys_t)
    duration = run_fields.get("duration")
    excitation, road, duration = build_excitation(ctx, exc_kind, exc_t, duration, run_fields)
    options = build_run_options(ctx, run_fields, duration, exc_kind, excitation)
    seed = None
    if exc_kind == "noise" or (exc_kind == "road" and "file" not in exc_t):
        seed = int(getattr(excitation, "seed", None) or exc_t.get("seed", DEFAULT_SEED))
    return RunConfig(system=system, excitation=excitation, options=options, system_kind=sys_kind,
                     excitation_kind=exc_kind, road=road, source=source,
                     data={"system": sys_t, "excitation": exc_t, "run": run_t}, seed=seed)


def _owner(key: str) -> str | None:
    """The table a misplaced top-level key belongs to."""
    if key in RUN_FIELDS:
        return "run"
    if any(key in spec for spec in EXCITATION_FIELDS.values()):
        return "excitation"
    if key in ("kind", "preset") or any(key in spec for spec in SYSTEM_FIELDS.values()):
        return "system"
    return None

