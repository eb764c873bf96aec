"""``magspring simulate``: one run from a TOML config and/or command-line options, with a summary table or JSON.

Examples::

    magspring simulate --excitation sine --frequency 10 --amplitude 10 --duration 20 --json
    magspring simulate --model paper --excitation noise --psd 9.8e-4g2/Hz --band 2000 --seed 1
    magspring simulate --system quarter-car --iso C --length 2km --speed 100km/h --seed 1 --out run.nc
    magspring simulate run.toml --duration 5 --plot run.png

Command-line options override the config file (:mod:`magspring.io.config`); files are written atomically
(:mod:`magspring.io.results`).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Annotated, Any, Optional

import typer

from magspring.cli.app import app
from magspring.cli.common import (
    console,
    fmt,
    omit_missing,
    print_json,
    print_table,
    refuse_overwriting_input,
    resolve_road_profile,
)
from magspring.errors import InputError
from magspring.io.config import (
    DEFAULT_DURATIONS,
    DEFAULT_PRESETS,
    RunConfig,
    build_config,
    merge_config,
    read_config_dict,
)
from magspring.io.results import FIGURE_FORMATS, RESULT_FORMATS, atomic_savefig, check_output_path, write_result

__all__ = ["config_from_options", "fmt_pm", "simulate_cmd", "simulate_report"]

# option -> the excitation kinds it applies to
_KIND_OPTIONS: dict[str, tuple[str, ...]] = {
    "--frequency": ("sine",), "--amplitude": ("sine",), "--displacement": ("sine",), "--phase": ("sine",),
    "--psd": ("noise",), "--band": ("noise",), "--sample-rate": ("noise",),
    "--road": ("road",), "--iso": ("road",), "--length": ("road",), "--speed": ("road",), "--repeat": ("road",),
    "--seed": ("noise", "road"),
}

# (table, key) -> the option that sets it
_OPTION_KEYS: dict[tuple[str, str], str] = {
    ("system", "kind"): "--model/--system", ("system", "preset"): "--preset",
    ("system.coil", "r_load"): "--load-resistance", ("excitation", "kind"): "--excitation",
    ("excitation", "frequency"): "--frequency", ("excitation", "amplitude"): "--amplitude",
    ("excitation", "displacement"): "--displacement", ("excitation", "phase"): "--phase",
    ("excitation", "psd"): "--psd", ("excitation", "band"): "--band", ("excitation", "sample_rate"): "--sample-rate",
    ("excitation", "seed"): "--seed", ("excitation", "file"): "--road", ("excitation", "iso"): "--iso",
    ("excitation", "gd0"): "gd0 (config file only)", ("excitation", "length"): "--length",
    ("excitation", "speed"): "--speed", ("excitation", "repeat"): "--repeat", ("run", "duration"): "--duration",
    ("run", "method"): "--method", ("run", "rtol"): "--rtol", ("run", "output_rate"): "--output-rate",
    ("run", "settle"): "--settle",
}

_POWER_ROWS: tuple[tuple[str, str, str], ...] = (
    ("electrical c_e v^2 (physical)", "electrical_power_W", "W"),
    ("paper Eq. (11) (not harvestable)", "eq11_power_W", "W"),
    ("paper Eq. (13), y = gap", "eq13_power_gap_W", "W"),
    ("paper Eq. (13), y = deviation", "eq13_power_deviation_W", "W"),
)


def config_from_options(config: str | None, opts: dict[str, Any]) -> RunConfig:
    """Merge a config file (optional) with command-line options and build the run.

    Parameters
    ----------
    config : str, optional
        TOML config file [-].
    opts : dict
        Command-line option values by option name (``"--frequency": "10"``; None = not given) [-].

    Returns
    -------
    RunConfig
    """
    data: dict[str, Any] = read_config_dict(config) if config is not None else {}
    base_dir = Path(config).parent if config is not None else None
    ov: dict[str, Any] = {}
    labels: dict[tuple[str, str], str] = {}

    def put(table: str, key: str, value: Any, opt: str) -> None:
        if value is None:
            return
        t = ov
        for part in table.split("."):
            t = t.setdefault(part, {})
        t[key] = value
        labels[(table, key)] = opt

    # -- system -------------------------------------------------------------------------------------------------
    model, system = opts.get("--model"), opts.get("--system")
    if model is not None and model not in ("paper", "physical"):
        raise InputError(f"unknown --model {model!r}; valid values: paper, physical (the 1-DOF models)")
    if system is not None and system not in ("paper", "physical", "quarter-car"):
        raise InputError(f"unknown --system {system!r}; valid values: quarter-car, physical, paper")
    if model is not None and system is not None and model != system:
        raise InputError(f"--model {model} applies to the 1-DOF system; the quarter car (--system {system}) is "
                         f"always the physical model - give one of them")
    kind = system or model
    file_sys = data.get("system", {}) if isinstance(data.get("system", {}), dict) else {}
    if kind is not None and kind != file_sys.get("kind", "physical") and "preset" in file_sys \
            and opts.get("--preset") is None:
        # the file's preset was chosen for its own kind; let the new kind use its default preset
        data = merge_config(data, {})
        data["system"] = {k: v for k, v in file_sys.items() if k != "preset"}
    put("system", "kind", kind, "--system" if system is not None else "--model")
    put("system", "preset", opts.get("--preset"), "--preset")
    if opts.get("--load-resistance") is not None:
        eff_kind = kind or file_sys.get("kind", "physical")
        if eff_kind != "quarter-car" and "coil" not in file_sys:
            raise InputError("--load-resistance needs a coil: use --system quarter-car (the medium-car preset has "
                             "one), or a config with a [system.coil] table")
        put("system.coil", "r_load", opts["--load-resistance"], "--load-resistance")

    # -- excitation ---------------------------------------------------------------------------------------------
    given = [o for o in _KIND_OPTIONS if opts.get(o) is not None and opts.get(o) is not False]
    exc = opts.get("--excitation")
    file_exc = data.get("excitation", {}) if isinstance(data.get("excitation", {}), dict) else {}
    if exc is None:
        inferred = {k for o in given for k in _KIND_OPTIONS[o] if len(_KIND_OPTIONS[o]) == 1}
        if len(inferred) > 1:
            raise InputError(f"options for different excitations given ({', '.join(given)}); choose one "
                             f"--excitation sine|noise|road")
        if inferred:
            exc = inferred.pop()
        elif not file_exc:
            raise InputError("give an excitation: --excitation sine --frequency 10 --amplitude 10, --excitation "
                             "noise --psd 9.8e-4g2/Hz --band 2000 --seed 1, or --road FILE / --iso C --speed "
                             "100km/h (or a CONFIG.toml with an [excitation] table)")
    if exc is not None and exc not in ("sine", "noise", "road"):
        import difflib

        close = difflib.get_close_matches(str(exc), ["sine", "noise", "road"], n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise InputError(f"unknown --excitation {exc!r}{hint}; valid values: sine, noise, road")
    eff_exc = exc or file_exc.get("kind")
    for o in given:
        if eff_exc not in _KIND_OPTIONS[o]:
            raise InputError(f"{o} applies to --excitation {' or '.join(_KIND_OPTIONS[o])}, not to {eff_exc!r}")
    if exc is not None and exc != file_exc.get("kind"):
        data = merge_config(data, {})
        data["excitation"] = {}  # the file's excitation keys belong to another kind
    put("excitation", "kind", exc, "--excitation")
    for opt, key in (("--frequency", "frequency"), ("--amplitude", "amplitude"), ("--displacement", "displacement"),
                     ("--phase", "phase"), ("--psd", "psd"), ("--band", "band"), ("--sample-rate", "sample_rate"),
                     ("--seed", "seed"), ("--iso", "iso"), ("--length", "length"), ("--speed", "speed")):
        put("excitation", key, opts.get(opt), opt)
    if opts.get("--road") is not None:
        road_file = resolve_road_profile(str(Path(opts["--road"]).expanduser()))
        put("excitation", "file", str(Path(road_file).resolve()), "--road")
    if opts.get("--repeat"):
        put("excitation", "repeat", True, "--repeat")
    cli_exc = ov.get("excitation", {})
    if {"file", "iso"} & cli_exc.keys():
        # a road source on the command line replaces the file's source and the keys that only fit that source
        drop = {"file", "iso", "gd0", "elevation_unit"} | ({"seed", "length", "dx"} if "file" in cli_exc else set())
        data = merge_config(data, {})
        data["excitation"] = {k: v for k, v in data.get("excitation", {}).items() if k not in drop}

    # -- run ----------------------------------------------------------------------------------------------------
    for opt, key in (("--duration", "duration"), ("--method", "method"), ("--rtol", "rtol"),
                     ("--output-rate", "output_rate"), ("--settle", "settle")):
        put("run", key, opts.get(opt), opt)
    if config is None:
        # without a file every key comes from the command line: name the options in every message
        for (table, key), opt in _OPTION_KEYS.items():
            labels.setdefault((table, key), opt)
    merged = merge_config(data, ov)
    return build_config(merged, base_dir=base_dir, source=config, labels=labels)


def fmt_pm(v: float | None, se: float | None, unit: str = "", digits: int = 5) -> str:
    """Format ``value ± standard error`` with the error to two significant digits and the value to the same
    decimal place (no error: the value alone, as :func:`magspring.cli.common.fmt`).

    Parameters
    ----------
    v : float or None
        The value (unit ``unit``) [-].
    se : float or None
        Its standard error (same unit) [-].
    unit : str, optional
        Unit text [-].
    digits : int, optional
        Significant digits of a value without an error [-].

    Returns
    -------
    str

    Examples
    --------
    >>> fmt_pm(186.234, 3.71, "W")
    '186.2 ± 3.7 W'
    """
    if v is None or not math.isfinite(float(v)):
        return "-"
    if se is None or not math.isfinite(float(se)) or not float(se) > 0:
        return fmt(v, unit, digits)
    d = max(0, 1 - math.floor(math.log10(float(se))))
    return f"{float(v):.{d}f} ± {float(se):.{d}f} {unit}".rstrip()


def _finite(v: Any) -> float | None:
    try:
        f = float(v)
    except (TypeError, ValueError):
        return None
    return f if math.isfinite(f) else None


def simulate_report(cfg: RunConfig, res) -> dict[str, Any]:
    """Everything ``magspring simulate --json`` prints, as one dict (SI units in the keys).

    Parameters
    ----------
    cfg : RunConfig
        The run configuration [-].
    res : SimulationResult
        Its result [-].

    Returns
    -------
    dict
        ``status``, ``message``, ``flags`` (e.g. ``near-contact``), every key of ``res.summary`` under its own
        name, the ledger terms, the comfort bands (paper Table 1 on mean |y''|; ISO 2631-1 C.2.3 on the
        Wk-weighted RMS of the absolute body acceleration), the system and excitation kinds and the run
        statistics. A quantity that does not apply to the run (a contact time when there was no contact, the road
        bound of a sine run, a_w when the weighting filter could not run) is omitted: no value is ever null.
    """
    from magspring.metrics.comfort import comfort_band, paper_comfort_band

    s = res.summary
    rep: dict[str, Any] = {"status": res.status, "message": res.message}
    rep.update(s)
    rep["status"], rep["message"] = res.status, res.message
    rep.update({
        "system_kind": cfg.system_kind,
        "preset": cfg.data.get("system", {}).get("preset") or DEFAULT_PRESETS[cfg.system_kind],
        "excitation_kind": cfg.excitation_kind,
        "excitation": res.meta.get("excitation"),
        **({"seed": cfg.seed} if cfg.seed is not None else {}),
        "method": res.method,
        "requested_duration_s": cfg.duration,
        "ledger": res.ledger.as_dict(),
        "trajectories_stored": bool(res.time.size > 0),
        "wall_time_s": res.stats.get("wall_time_s"),
        "steps": res.stats.get("steps"),
    })
    # comfort: the engine's verdicts (summary keys); filled here only where the engine gave none
    if "paper_comfort_band" not in s:
        v = _finite(s.get("mean_abs_relative_acceleration_m_s2"))
        pv = paper_comfort_band(v) if v is not None and v >= 0 else None
        rep["paper_comfort_band"] = pv.primary if pv else None
        rep["paper_comfort_bands"] = list(pv.labels) if pv else []
    if "iso_comfort_band" not in s:
        aw = _finite(s.get("a_w_m_s2"))
        iv = comfort_band(aw) if aw is not None and aw >= 0 else None
        rep["iso_comfort_band"] = iv.primary if iv else None
        rep["iso_comfort_bands"] = list(iv.labels) if iv else []
    rep["paper_comfort_quantity"] = "mean |y''| of the relative acceleration, unweighted [m/s^2] (paper Table 1)"
    rep["iso_comfort_quantity"] = ("ISO 2631-1 Wk-weighted RMS a_w of the absolute body acceleration [m/s^2] "
                                   "(Annex C, C.2.3)")
    rep["iso_comfort_source"] = res.stats.get("wk_filter")
    if cfg.excitation_kind == "noise":
        rep["white_noise_bound_W"] = _white_noise_bound(cfg)
    if cfg.system_kind == "quarter-car":
        rep["tyre_stiffness_N_per_m"] = float(cfg.system.tyre_stiffness)
        rep["gd0_m3"] = _gd0(cfg) if cfg.excitation_kind == "road" else None
        rep["road_bound_W"] = _road_bound(cfg, rep["gd0_m3"])
        b, load = rep["road_bound_W"], rep.get("mean_load_power_W")
        rep["harvested_share_of_bound"] = (load / b) if (b and load is not None) else None
        diss = rep.get("mean_dissipated_power_W")
        rep["dissipated_share_of_bound"] = (diss / b) if (b and diss is not None) else None
        for share, key in (("harvested_share_of_bound", "mean_load_power_W"),
                           ("dissipated_share_of_bound", "mean_dissipated_power_W")):
            if b and rep.get(share) is not None and rep.get(f"{key}_se") is not None:
                rep[f"{share}_se"] = rep[f"{key}_se"] / b
    rep["flags"] = list(getattr(res, "flags", ()))
    # a quantity that does not apply to this run (no contact, no road bound for a sine...) is left out, never null
    return omit_missing(rep)


def _road_bound(cfg: RunConfig, gd0: float | None) -> float | None:
    """Zuo & Zhang's mean total dissipation on an ISO 8608 (w = 2) road, ``pi^2 k_t Gd(n0) n0^2 V`` [W]."""
    speed = _finite(getattr(cfg.excitation, "meta", {}).get("speed_m_per_s"))
    if gd0 is None or speed is None:
        return None
    from magspring.metrics.bound import road_bound

    return float(road_bound(gd0=gd0, speed=speed, tyre_stiffness=float(cfg.system.tyre_stiffness)))


def _white_noise_bound(cfg: RunConfig) -> float | None:
    """Mean power ``m G_a / 4`` [W] a white base acceleration delivers to a 1-DOF mass (None for the quarter car)."""
    mass = getattr(cfg.system, "mass", None)
    if mass is None:
        return None
    from magspring.metrics.bound import white_noise_bound

    return float(white_noise_bound(mass=float(mass), psd=float(cfg.excitation.psd)))


def _gd0(cfg: RunConfig) -> float | None:
    """Gd(n0) [m^3] of the road: the synthesis level, or the ISO 8608 estimate of a profile file."""
    if cfg.road is None:
        return None
    g = cfg.road.meta.get("gd0_m3")
    if _finite(g) is not None:
        return float(g)
    from magspring.excitation.roads import estimate_iso8608

    try:
        return float(estimate_iso8608(cfg.road).gd0)
    except InputError:
        return None


def _describe_excitation(cfg: RunConfig) -> str:
    e = cfg.excitation
    if cfg.excitation_kind == "sine":
        amp = (f"{e.amplitude:g} m/s^2" if e.amplitude is not None else f"{e.displacement:g} m displacement")
        return f"sine {e.frequency:g} Hz, {amp} base motion"
    if cfg.excitation_kind == "noise":
        return f"white noise {e.psd:.4g} (m/s^2)^2/Hz over 0-{e.band:g} Hz, seed {e.seed}"
    from magspring.report.numbers import with_class_iri

    name = with_class_iri(str(getattr(e, "name", "road")))
    return name if cfg.seed is None else f"{name} (synthetic, seed {cfg.seed})"


def _print_summary(cfg: RunConfig, rep: dict[str, Any], written: list[str]) -> None:
    from rich.table import Table

    rows = [
        ("system", f"{rep['system_kind']} (preset {rep.get('preset')})"),
        ("excitation", _describe_excitation(cfg)),
        ("method, duration", f"{rep['method']}, {fmt(rep.get('duration_s'), 's')} of "
                             f"{fmt(rep['requested_duration_s'], 's')}"),
        ("status", rep["status"]),
        ("message", rep["message"]),
        ("energy ledger residual", fmt(rep.get("ledger_residual_rel"), "(relative)", 3)),
    ]
    if rep.get("contact_time_s") is not None:
        rows.append(("contact", f"t = {fmt(rep['contact_time_s'], 's')}, "
                                f"{fmt(rep.get('contact_speed_m_per_s'), 'm/s')} ({rep.get('contact_side')})"))
    if rep.get("system_kind") == "quarter-car":
        rows.append(("tyre stiffness", fmt(rep.get("tyre_stiffness_N_per_m"), "N/m")))
        rows.append(("road Gd(n0)", fmt(rep.get("gd0_m3"), "m^3", 4)))
        rows.append(("road bound (Zuo & Zhang, linear tyre)", fmt(rep.get("road_bound_W"), "W")))
        share = rep.get("harvested_share_of_bound")
        if share is not None:
            rows.append(("harvested (load) / road bound", f"{share:.1%}"))
    if rep.get("white_noise_bound_W") is not None:
        rows.append(("white-noise input bound m G_a / 4", fmt(rep["white_noise_bound_W"], "W")))
    rows += _device_rows(rep)
    rows += [("written", w) for w in written]
    print_table("magspring simulate", rows)
    t = Table(show_header=True, header_style="bold")
    t.add_column("power")
    t.add_column("mean", justify="right")
    t.add_column("peak", justify="right")
    def pm(key, unit):  # value ± batch-means standard error (random input), else the value
        return fmt_pm(rep.get(key), rep.get(f"{key}_se"), unit)

    for label, key, unit in _POWER_ROWS:
        t.add_row(label, pm(f"mean_{key}", unit), fmt(rep.get(f"peak_{key}"), unit))
    t.add_row("load power i^2 R_L", pm("mean_load_power_W", "W"), "")
    t.add_row("recoverable (after electronics)", pm("mean_recoverable_power_W", "W"), "")
    for label, key in (("eddy currents (conductive parts)", "mean_eddy_power_W"),
                       ("guide friction", "mean_friction_power_W")):
        if rep.get(key):
            t.add_row(label, pm(key, "W"), "")
    t.add_row("dissipated (all dampers)", pm("mean_dissipated_power_W", "W"), "")
    console.print(t)
    t = Table(show_header=True, header_style="bold")
    t.add_column("acceleration")
    t.add_column("mean |a|", justify="right")
    t.add_column("RMS", justify="right")
    t.add_column("comfort", justify="left")
    t.add_row("relative y'' (paper)", pm("mean_abs_relative_acceleration_m_s2", "m/s^2"),
              pm("rms_relative_acceleration_m_s2", "m/s^2"),
              f"paper Table 1: {rep.get('paper_comfort_band') or '-'}")
    t.add_row("absolute body y'' + u''", pm("mean_abs_body_acceleration_m_s2", "m/s^2"),
              pm("rms_body_acceleration_m_s2", "m/s^2"),
              (f"ISO 2631-1: {rep['iso_comfort_band']} "
               f"(a_w = {pm('a_w_m_s2', 'm/s^2')})")
              if rep.get("iso_comfort_band") else f"ISO 2631-1: n/a ({rep.get('iso_comfort_source') or '-'})")
    console.print(t)


def _device_rows(rep: dict) -> list[tuple[str, str]]:
    """Rows for the device as built (issue 17): the worst demagnetisation margin reached, the coil's current and
    heat (keys from :func:`magspring.solve.device_summary.device_summary`)."""
    rows: list[tuple[str, str]] = []
    m = rep.get("demag_margin_min")
    if m is not None:
        text = (f"{m:+.3f} ({rep.get('demag_worst_magnet')} magnet at gap {rep['demag_worst_gap_m'] * 1e3:.1f} mm, "
                f"{rep.get('demag_grade')} at {rep.get('demag_temperature_C', 20.0):g} C)")
        if m < 0:
            text += ": IRREVERSIBLE LOSS EXPECTED"
        rows.append(("worst demagnetisation margin reached", text))
    if rep.get("coil_current_rms_A") is not None:
        rows.append(("coil current (RMS) / copper loss", f"{fmt(rep['coil_current_rms_A'], 'A')} / "
                                                         f"{fmt(rep.get('coil_loss_W'), 'W')}"))
    if rep.get("coil_current_density_A_per_mm2") is not None:
        rows.append(("coil current density / steady temperature rise",
                     f"{rep['coil_current_density_A_per_mm2']:.3g} A/mm^2 / "
                     f"{rep.get('coil_temperature_rise_K', float('nan')):.3g} K (natural convection)"))
    return rows


_DUR_HELP = (f"simulated time, e.g. 20s (default: {DEFAULT_DURATIONS['sine']:g} s for a sine, "
             f"{DEFAULT_DURATIONS['noise']:g} s for noise, the whole road for a road)")


@app.command("simulate")
def simulate_cmd(
    config: Annotated[Optional[str], typer.Argument(help="TOML run config (options below override it)")] = None,  # noqa: UP045
    preset: Annotated[Optional[str], typer.Option(help="preset name (default paper-n52; medium-car for the quarter car)")] = None,  # noqa: UP045, E501
    model: Annotated[Optional[str], typer.Option(help="1-DOF model: physical (default) or paper (Eq. 10 as printed)")] = None,  # noqa: UP045, E501
    system: Annotated[Optional[str], typer.Option(help="system: quarter-car (2-DOF, physical), physical or paper")] = None,  # noqa: UP045, E501
    excitation: Annotated[Optional[str], typer.Option(help="sine, noise or road (inferred from the options if omitted)")] = None,  # noqa: UP045, E501
    frequency: Annotated[Optional[str], typer.Option(help="sine frequency, e.g. 10 or 10Hz")] = None,  # noqa: UP045
    amplitude: Annotated[Optional[str], typer.Option(help="sine base-acceleration amplitude, e.g. 10 (m/s^2) or 1g")] = None,  # noqa: UP045, E501
    displacement: Annotated[Optional[str], typer.Option(help="sine base-displacement amplitude instead, e.g. 5mm")] = None,  # noqa: UP045, E501
    phase: Annotated[Optional[str], typer.Option(help="sine phase [rad]")] = None,  # noqa: UP045
    psd: Annotated[Optional[str], typer.Option(help="noise one-sided PSD level, e.g. 9.8e-4g2/Hz (bare: (m/s^2)^2/Hz)")] = None,  # noqa: UP045, E501
    band: Annotated[Optional[str], typer.Option(help="noise upper band edge, e.g. 2000Hz")] = None,  # noqa: UP045
    sample_rate: Annotated[Optional[str], typer.Option(help="noise synthesis rate (default 2.5 x band)")] = None,  # noqa: UP045
    seed: Annotated[Optional[int], typer.Option(help="random seed of noise and synthetic roads (default 1)")] = None,  # noqa: UP045
    road: Annotated[Optional[str], typer.Option(help="road profile file (CSV/TXT station,elevation or .crg) or a bundled road name such as sorel")] = None,  # noqa: UP045, E501
    iso: Annotated[Optional[str], typer.Option(help="synthetic ISO 8608 road class A-H")] = None,  # noqa: UP045
    length: Annotated[Optional[str], typer.Option(help="synthetic road length, e.g. 2km (default max(1 km, speed x duration))")] = None,  # noqa: UP045, E501
    speed: Annotated[Optional[str], typer.Option(help="vehicle speed on the road, e.g. 100km/h")] = None,  # noqa: UP045
    repeat: Annotated[bool, typer.Option("--repeat", help="loop a road profile shorter than the run")] = False,
    load_resistance: Annotated[Optional[str], typer.Option(help="coil load resistance, e.g. 4ohm")] = None,  # noqa: UP045
    duration: Annotated[Optional[str], typer.Option(help=_DUR_HELP)] = None,  # noqa: UP045
    method: Annotated[Optional[str], typer.Option(help="integrator: auto, dp54, dop853, rk4, reference")] = None,  # noqa: UP045
    rtol: Annotated[Optional[float], typer.Option(help="relative tolerance of the adaptive integrators")] = None,  # noqa: UP045
    output_rate: Annotated[Optional[str], typer.Option(help="output sample rate, e.g. 1000Hz")] = None,  # noqa: UP045
    settle: Annotated[Optional[str], typer.Option(help="start of the averaging window, e.g. 5s (default 0)")] = None,  # noqa: UP045
    out: Annotated[Optional[str], typer.Option(help="write the result: run.nc (NetCDF) or run.csv (+ run.summary.json)")] = None,  # noqa: UP045, E501
    plot: Annotated[Optional[str], typer.Option(help="plot the signals to a .png/.pdf/.svg")] = None,  # noqa: UP045
    json_out: Annotated[bool, typer.Option("--json", help="print one JSON object (SI units in the keys)")] = False,
) -> None:
    """Simulate one run: the 1-DOF paper or physical model, or the quarter car, driven by a sine, noise or a road.

    Prints mean and peak power for each definition (physical c_e v^2, the paper's Eq. 11 and Eq. 13), accelerations,
    both comfort verdicts, the energy-ledger residual and the run status. Noise runs without --out/--plot keep no
    trajectories (faster). The exit code is 0 whenever the run was carried out - check "status" (ok, contact, ...).
    """
    if out is not None:
        check_output_path(out, formats=tuple(RESULT_FORMATS), what="--out")
    if plot is not None:
        check_output_path(plot, formats=FIGURE_FORMATS, what="--plot")
    inputs = {"CONFIG": config, "--road": road}
    for opt, target in (("--out", out), ("--plot", plot)):
        refuse_overwriting_input(target, opt, inputs)
    if out is not None and plot is not None:
        refuse_overwriting_input(plot, "--plot", {"--out": out})
    opts = {"--preset": preset, "--model": model, "--system": system, "--excitation": excitation,
            "--frequency": frequency, "--amplitude": amplitude, "--displacement": displacement, "--phase": phase,
            "--psd": psd, "--band": band, "--sample-rate": sample_rate, "--seed": seed, "--road": road,
            "--iso": iso, "--length": length, "--speed": speed, "--repeat": repeat,
            "--load-resistance": load_resistance, "--duration": duration, "--method": method, "--rtol": rtol,
            "--output-rate": output_rate, "--settle": settle}
    cfg = config_from_options(config, opts)
    kw: dict[str, Any] = {}
    if out is not None or plot is not None:
        kw["store"] = True
    elif cfg.excitation_kind == "noise" and cfg.options.store is None:
        kw["store"] = False
    kw["progress"] = bool(not json_out and sys.stdout.isatty())
    res = cfg.run(**kw)
    written: list[str] = []
    rep = simulate_report(cfg, res)
    if out is not None:
        prov = {**cfg.provenance(), "cli": "magspring simulate",
                "cli_options": {k: v for k, v in opts.items() if v is not None and v is not False}}
        p = write_result(res, out, provenance=prov)
        written.append(str(p))
        rep["out"] = str(p)
        if p.suffix.lower() == ".csv":
            from magspring.io.results import sidecar_path

            rep["summary_file"] = str(sidecar_path(p))
            written.append(rep["summary_file"])
    if plot is not None:
        rep["plot"] = str(_plot(res, plot))
        written.append(rep["plot"])
    if json_out:
        print_json(rep)
        return
    _print_summary(cfg, rep, written)


def _plot(res, path: str) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = res.plot()
    try:
        return atomic_savefig(fig, path)
    finally:
        plt.close(fig)
