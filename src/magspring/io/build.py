"""The public builder of run configs: parsed tables -> a system, an excitation, run options.

One function per table: :func:`build_system` (``[system]`` and its sub-tables -> a
:class:`~magspring.PaperModel`, :class:`~magspring.PhysicalModel` or :class:`~magspring.QuarterCar`),
:func:`build_excitation` (``[excitation]`` -> a :class:`~magspring.Sinusoid`, a :class:`~magspring.WhiteNoise`
or a road at its speed, with the duration it implies) and :func:`build_run_options` (``[run]`` -> a
:class:`~magspring.io.schema.RunOptions`). Each takes a :class:`~magspring.io.schema.Context` that names where
the keys came from in its messages. :func:`magspring.io.config.build_config` chains them for one run config;
sweeps (:mod:`magspring.studies.sweep`) call them once per distinct point. The vocabulary (keys, units, parsing)
is :mod:`magspring.io.schema`.

Examples
--------
>>> from magspring.io.schema import Context
>>> system, kind = build_system(Context(None, None), {"kind": "paper", "mass": "400kg"})
>>> kind, system.mass
('paper', 400.0)
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any

from magspring.errors import ConfigError, InputError
from magspring.io.schema import (
    _ROAD_MARGIN_S,
    DEFAULT_DURATIONS,
    DEFAULT_PRESETS,
    DEFAULT_ROAD_DX,
    DEFAULT_ROAD_LENGTH,
    DEFAULT_SEED,
    EXCITATION_FIELDS,
    MAX_SYNTHETIC_ROAD_LENGTH,
    SUBTABLES,
    SYSTEM_FIELDS,
    SYSTEM_KINDS,
    SYSTEM_TABLES,
    Context,
    RunOptions,
    check_keys,
    check_kind,
    parse_fields,
    parse_value,
    suggest,
)

__all__ = ["build_excitation", "build_run_options", "build_system", "synthetic_road_length"]

_REQUIRED_NEW = {"coil": ("k_t", "r_coil", "r_load"), "bump_stop": ("stiffness", "clearance")}


def synthetic_road_length(speed: float, duration: float | None, minimum: float = DEFAULT_ROAD_LENGTH) -> float:
    """Length of a synthetic road that covers ``duration`` at ``speed`` with the record margin (1 s beyond the run).

    Parameters
    ----------
    speed : float
        Vehicle speed [m/s].
    duration : float, optional
        Simulated time [s]; None gives ``minimum``.
    minimum : float, optional
        Shortest road [m].

    Returns
    -------
    float
        The length [m], at least ``minimum``.
    """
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


# -- system ---------------------------------------------------------------------------------------------------------
def build_system(ctx: Context, d: dict[str, Any]) -> tuple[Any, str]:
    """The system of a ``[system]`` table: a preset of its kind with the table's overrides.

    Parameters
    ----------
    ctx : Context
        Where the keys came from [-].
    d : dict
        The ``[system]`` table with its sub-tables (``kind``, ``preset``, fields, ``spring``, ``coil``...) [-].

    Returns
    -------
    tuple
        ``(system, kind)``: a PaperModel, PhysicalModel or QuarterCar, and ``paper``, ``physical`` or
        ``quarter-car`` [-].
    """
    from magspring.presets import get_preset, preset_names

    kind = check_kind(ctx, "system", d, SYSTEM_KINDS, "physical")
    preset = d.get("preset", DEFAULT_PRESETS[kind])
    if not isinstance(preset, str) or preset not in preset_names():
        raise ConfigError(f"unknown {ctx.where('system', 'preset')} {preset!r}{suggest(str(preset), preset_names())}"
                          f"; valid presets: {', '.join(preset_names())}")
    tables = SYSTEM_TABLES[kind]
    spec = SYSTEM_FIELDS[kind]
    scalars = {k: v for k, v in d.items() if k not in ("kind", "preset") and not isinstance(v, Mapping)}
    subs = {k: v for k, v in d.items() if isinstance(v, Mapping)}
    what = f" for kind {kind!r}"
    for k in scalars:
        if k not in spec:
            other = [kk for kk, s in SYSTEM_FIELDS.items() if k in s and kk != kind]
            hint = f" (it applies to kind {' / '.join(repr(o) for o in other)})" if other else suggest(k, tuple(spec))
            raise ConfigError(f"unknown key {k!r} in [system]{what}{hint}; valid keys: kind, preset, "
                              f"{', '.join(spec)}; tables: {', '.join(f'[system.{t}]' for t in tables)}")
    for k in subs:
        if k not in tables:
            other = [kk for kk, ts in SYSTEM_TABLES.items() if k in ts and kk != kind]
            hint = (f" (it applies to kind {' / '.join(repr(o) for o in other)})" if other
                    else suggest(k, tables))
            raise ConfigError(f"unknown table [system.{k}]{what}{hint}; valid tables: "
                              f"{', '.join(f'[system.{t}]' for t in tables)}")
    vals = {k: parse_value(ctx, "system", k, v, spec[k]) for k, v in scalars.items()}
    sub = {k: parse_fields(ctx, f"system.{k}", v, SUBTABLES[k]) for k, v in subs.items()}
    pr = get_preset(preset)
    builder = {"paper": _paper, "physical": _physical, "quarter-car": _quarter_car}[kind]
    return builder(ctx, preset, pr, vals, sub), kind


def _replace_or_new(label: str, cls, current: Any, over: dict[str, Any], table: str) -> Any:
    if current is not None:
        return _build(label, replace, current, **over) if over else current
    missing = [k for k in _REQUIRED_NEW.get(table, ()) if k not in over]
    if missing:
        raise ConfigError(f"[system.{table}] needs {', '.join(missing)} (the preset has no {table.replace('_', ' ')} "
                          f"to start from); valid keys: {', '.join(SUBTABLES[table])}")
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


def _paper(ctx: Context, preset: str, pr: Any, vals: dict[str, Any], sub: dict[str, dict[str, Any]]) -> Any:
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


def _physical(ctx: Context, preset: str, pr: Any, vals: dict[str, Any], sub: dict[str, dict[str, Any]]) -> Any:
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
    if "c_mech" not in vals and not explicit_e and "zeta_e" not in damp_over \
            and getattr(pr, "winding", None) is not None:
        # exactly PhysicalModel.from_preset: the preset's declared winding and guide (issue 17)
        kw: dict[str, Any] = {"spring": spring, "mass": mass, "efficiency": eff, "bump_stop": bump, **g_kw}
        if {"zeta_m", "zeta_p"} & set(damp_over):
            y0 = _build("[system.spring]", spring.equilibrium, mass, **g_kw)
            kw["c_mech"] = zm * 2.0 * math.sqrt(float(spring.stiffness(y0)) * mass)
        return _build("[system]", PhysicalModel.from_preset, preset, **kw)
    if "c_mech" not in vals and not explicit_e:
        # exactly PhysicalModel.from_preset(..., transducer="ratio") / from_damping_ratio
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


def _quarter_car(ctx: Context, preset: str, pr: Any, vals: dict[str, Any], sub: dict[str, dict[str, Any]]) -> Any:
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
def _positive(ctx: Context, table: str, key: str, v: float | None, unit: str, fix: str = "") -> None:
    if v is not None and not v > 0:
        raise ConfigError(f"{ctx.where(table, key)} must be > 0 {unit}, got {v!r}{fix}")


def build_excitation(ctx: Context, kind: str, d: dict[str, Any], duration: float | None,
                     run: dict[str, Any]) -> tuple[Any, Any, float]:
    """The excitation of an ``[excitation]`` table, its road (if any) and the duration of the run.

    Parameters
    ----------
    ctx : Context
        Where the keys came from, and the folder of relative file names [-].
    kind : str
        ``sine``, ``noise`` or ``road`` [-].
    d : dict
        The ``[excitation]`` table (``kind`` may be in it) [-].
    duration : float, optional
        The ``[run]`` duration [s]; None: the default of the kind (the whole road for a road).
    run : dict
        The parsed ``[run]`` table (its ``output_rate`` [Hz] bounds a noise band) [-].

    Returns
    -------
    tuple
        ``(excitation, road, duration)``: a Sinusoid, WhiteNoise or SampledSignal; the RoadProfile of a road
        (else None); the duration of the run [s].
    """
    from magspring.excitation.signals import Sinusoid, WhiteNoise

    body = {k: v for k, v in d.items() if k != "kind"}
    spec = EXCITATION_FIELDS[kind]
    check_keys("excitation", body, ("kind", *spec), f" (kind = {kind!r})")
    vals = {k: parse_value(ctx, "excitation", k, v, spec[k]) for k, v in body.items()}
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


def _road(ctx: Context, vals: dict[str, Any], duration: float | None) -> tuple[Any, Any, float]:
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
def build_run_options(ctx: Context, vals: dict[str, Any], duration: float, exc_kind: str,
                      excitation: Any) -> RunOptions:
    """The checked run options of a parsed ``[run]`` table.

    Parameters
    ----------
    ctx : Context
        Where the keys came from [-].
    vals : dict
        The ``[run]`` table parsed with :data:`~magspring.io.schema.RUN_FIELDS` (SI units) [-].
    duration : float
        Simulated time [s] (from :func:`build_excitation`).
    exc_kind : str
        ``sine``, ``noise`` or ``road`` [-].
    excitation : Any
        The excitation built [-].

    Returns
    -------
    RunOptions
    """
    from magspring.solve.api import METHODS

    w = ctx.where
    _positive(ctx, "run", "duration", duration, "[s]", "; give a positive simulated time, e.g. 20s")
    method = vals.get("method", "auto")
    if method not in METHODS:
        raise ConfigError(f"unknown {w('run', 'method')} {method!r}{suggest(method, METHODS)}; valid methods: "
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
