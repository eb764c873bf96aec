"""``magspring frf``: the linear model of a suspension about its static point: modes, transfer functions (Bode plots
with the ISO 2631-1 W_k weighting) and, on an ISO 8608 road at a speed, the output PSDs in closed form."""

from __future__ import annotations

import math
from typing import Annotated, Any, Optional

import typer
from rich.table import Table

from magspring.cli.app import app
from magspring.cli.common import console, print_json, q, refuse_overwriting_input
from magspring.errors import InputError

__all__ = ["frf_cmd"]

MODELS: tuple[str, ...] = ("quarter-car", "physical", "paper", "half-car", "full-car")
"""``--model`` values [-]."""


def _system(model: str, preset: str | None, vehicle: str):
    """The system ``--model`` / ``--preset`` / ``--vehicle`` name."""
    from magspring._validate import check_choice

    mdl = model.strip().lower()
    check_choice("--model", mdl, MODELS)
    if mdl in ("half-car", "full-car"):
        if preset is not None:
            raise InputError(f"--preset applies to --model quarter-car, physical or paper; a {mdl} is built from "
                             f"--vehicle (compact-ev, mid-size-car), got --preset {preset!r}")
        from magspring.vehicle.corners import vehicle_body

        return mdl, vehicle_body(vehicle, mdl), f"{vehicle} ({mdl})"
    from magspring.dynamics.paper_1dof import PaperModel
    from magspring.dynamics.physical_1dof import PhysicalModel
    from magspring.dynamics.quarter_car import QuarterCar
    from magspring.io.schema import DEFAULT_PRESETS

    cls = {"quarter-car": QuarterCar, "physical": PhysicalModel, "paper": PaperModel}[mdl]
    name = preset or DEFAULT_PRESETS[mdl]
    try:
        system = cls.from_preset(name)
    except InputError as exc:
        raise InputError(f"--preset {name!r} does not fit --model {mdl}: {exc} (on the command line: --model "
                         f"quarter-car for a quarter-car preset, --model physical or paper for a 1-DOF one)") from None
    return mdl, system, f"{name} ({mdl})"


def _band(text: str | None) -> tuple[float, float] | None:
    if text is None:
        return None
    parts = [p.strip() for p in text.replace(":", ",").split(",") if p.strip()]
    try:
        lo, hi = (float(p) for p in parts)
    except ValueError:
        raise InputError(f"--band must be LOW,HIGH in cycle/m, e.g. 0.011,2.83; got {text!r}") from None
    if not (0.0 < lo < hi and math.isfinite(hi)):
        raise InputError(f"--band must be LOW,HIGH with 0 < LOW < HIGH [cycle/m], e.g. 0.011,2.83; got {text!r}")
    return lo, hi


def _road_kind(road: str) -> str | None:
    """The ISO 8608 class letter of ``--road``, or None when it names a profile file or a bundled road."""
    r = road.strip().upper()
    return r if len(r) == 1 and r in "ABCDEFGH" else None


def _psd_path(plot: str) -> str:
    from pathlib import Path

    p = Path(plot)
    return str(p.with_name(f"{p.stem}-psd{p.suffix}"))


def _mode_rows(lin) -> list[dict[str, Any]]:
    return [{"frequency_Hz": m["frequency_Hz"], "damped_frequency_Hz": m["damped_frequency_Hz"],
             "damping_ratio": m["damping_ratio"], "eigenvalue_real": m["eigenvalue"].real,
             "eigenvalue_imag": m["eigenvalue"].imag, "dominant": m["dominant"]} for m in lin.modes()]


_SUMMARY = (("RMS body acceleration", "rms_body_acceleration_m_s2", "m/s^2", "{:.4g}"),
            ("a_w (ISO 2631-1 W_k)", "a_w_m_s2", "m/s^2", "{:.4g}"),
            ("RMS suspension travel", "rms_travel_m", "mm", "{:.4g}"),
            ("RMS dynamic tyre force", "rms_dynamic_tyre_force_N", "N", "{:.4g}"),
            ("mean load power", "mean_load_power_W", "W", "{:.4g}"),
            ("mean dissipated power", "mean_total_dissipation_W", "W", "{:.4g}"),
            ("road bound pi^2 k_t Gd(n0) n0^2 V", "bound_W", "W", "{:.4g}"),
            ("band deficit (share of the unbounded band's dissipation)", "band_deficit", "", "{:.3%}"))


def _summary(resp) -> dict[str, Any]:
    """The response's summary, with a body car's heave a_w and each body acceleration's a_w."""
    s = dict(resp.summary())
    if "a_w_m_s2" not in s and "heave_acceleration" in resp.a_w:
        s["a_w_m_s2"] = resp.a_w["heave_acceleration"]
    if "rms_body_acceleration_m_s2" not in s and "heave_acceleration" in resp.variance:
        s["rms_body_acceleration_m_s2"] = math.sqrt(resp.variance["heave_acceleration"])
    if len(resp.a_w) > 1:
        s["a_w_by_output_m_s2"] = dict(resp.a_w)
    for key, prefix in (("rms_travel_by_corner_m", "suspension_travel:"),
                        ("rms_dynamic_tyre_force_by_corner_N", "tyre_force:")):
        per = {k.split(":", 1)[1]: math.sqrt(v) for k, v in resp.variance.items() if k.startswith(prefix)}
        if per:
            s[key] = per
    return s


def _respond(system, lin, road: str, v: float, band: tuple[float, float] | None, equivalent: bool):
    """The road response (and the equivalent linearisation) of ``--road`` at ``--speed``."""
    from magspring.spectral import profile_response, road_response

    cls = _road_kind(road)
    if cls is None:
        if equivalent:
            raise InputError("--equivalent needs an ISO 8608 class (--road A-H): the equivalent linearisation uses "
                             "the class's spectrum")
        if band is not None:
            raise InputError("--band applies to an ISO 8608 class (--road A-H); a measured profile has its own band")
        from magspring import roads
        from magspring.cli.common import resolve_road_profile

        prof = roads.read_profile(resolve_road_profile(road))
        return profile_response(lin, prof, speed=v), None
    if not equivalent:
        return road_response(lin, cls, speed=v, band=band), None
    from magspring.dynamics.full_car import FullCar, HalfCar
    from magspring.dynamics.paper_1dof import PaperModel

    if isinstance(system, (HalfCar, FullCar, PaperModel)):
        raise InputError("--equivalent applies to --model quarter-car or physical (the magnetic spring's statistical "
                         "linearisation); drop it for this model")
    try:
        from magspring.spectral.equivalent import equivalent_linearisation
    except ImportError:
        raise InputError("--equivalent needs magspring.spectral.equivalent (the statistical linearisation), which "
                         "this installation does not have; run without --equivalent") from None
    eq = equivalent_linearisation(system, road=cls, speed=v, band=band)
    return eq.response, eq


@app.command("frf")
def frf_cmd(
    preset: Annotated[Optional[str], typer.Option(help="preset of --model quarter-car (medium-car) or physical / paper (paper-n52, bench)")] = None,  # noqa: UP045, E501
    model: Annotated[str, typer.Option(help="quarter-car, physical or paper (1-DOF, base excitation), half-car or full-car (--vehicle's body on a magnetic suspension sized for each corner)")] = "quarter-car",  # noqa: E501
    vehicle: Annotated[str, typer.Option(help="vehicle preset of --model half-car / full-car (compact-ev, mid-size-car)")] = "compact-ev",  # noqa: E501
    road: Annotated[Optional[str], typer.Option(help="ISO 8608 class A-H (or a road profile file or bundled road name, through its PSD) for the road response")] = None,  # noqa: UP045, E501
    speed: Annotated[Optional[str], typer.Option(help="constant speed of the road response, e.g. 80km/h")] = None,  # noqa: UP045
    band: Annotated[Optional[str], typer.Option(help="spatial band of an ISO 8608 road LOW,HIGH [cycle/m], e.g. 0.011,2.83 (default unbounded; prints the band deficit)")] = None,  # noqa: UP045, E501
    equivalent: Annotated[bool, typer.Option("--equivalent", help="use the equivalent (Gaussian statistical) linearisation of the magnetic spring on --road and print its validity")] = False,  # noqa: E501
    plot: Annotated[Optional[str], typer.Option(help="write Bode plots (PNG, SVG, PDF); with --road also the output PSDs to NAME-psd.SUFFIX")] = None,  # noqa: UP045, E501
    json_out: Annotated[bool, typer.Option("--json", help="print one JSON object (modes, peaks, and the road summary)")] = False,  # noqa: E501
) -> None:
    """Linearise a suspension at its static point: print its modes (natural and damped frequency, damping ratio,
    dominant coordinate) and the peaks of its transfer functions per unit road velocity (base acceleration for a
    1-DOF model); with --road and --speed, the closed-form output PSDs' RMS values, a_w and mean powers beside the
    road bound."""
    from magspring.report.spectral_plots import frf_peaks
    from magspring.spectral import linearise

    if (road is None) != (speed is None):
        raise InputError("give --road and --speed together (e.g. --road C --speed 80km/h) for the road response")
    if road is None and (equivalent or band is not None):
        raise InputError(f"{'--equivalent' if equivalent else '--band'} needs --road and --speed, e.g. --road C "
                         f"--speed 80km/h")
    v = None
    if speed is not None:
        v = q(speed, "speed")
        if v is None or not v > 0:
            raise InputError(f"--speed must be > 0, e.g. 80km/h; got {speed!r}")
    rband = _band(band)
    psd_plot = None
    if plot is not None:
        inputs = {"--road": road} if road is not None and _road_kind(road) is None else {}
        refuse_overwriting_input(plot, "--plot", inputs)
        if road is not None:
            psd_plot = _psd_path(plot)
            refuse_overwriting_input(psd_plot, "--plot (its PSD figure)", inputs)
    mdl, system, label = _system(model, preset, vehicle)
    lin = linearise(system)
    resp = eq = None
    if road is not None:
        resp, eq = _respond(system, lin, road, v, rband, equivalent)
    shown = eq.model if eq is not None else lin
    peaks = frf_peaks(shown)
    written = []
    if plot is not None:
        from magspring.report.spectral_plots import bode_figure, psd_figure

        written.append(str(bode_figure(shown, plot)))
        if resp is not None:
            written.append(str(psd_figure(resp, psd_plot)))
    modes = _mode_rows(shown)
    if json_out:
        out: dict[str, Any] = {"model": mdl, "system": label, "name": shown.name,
                               "linearisation_kind": "equivalent" if eq is not None else "tangent",
                               "inputs": list(shown.inputs),
                               "input": shown.meta.get("input"), "modes": modes, "peaks": peaks,
                               "linearisation": {k: v_ for k, v_ in shown.meta.items() if k not in ("dof_masses",)},
                               "leaves_out": list(shown.leaves_out)}
        if resp is not None:
            out["road"] = {"road": road, "speed_m_per_s": v, "band_cycle_per_m": rband,
                           "summary": _summary(resp), "excitation": dict(resp.excitation), "notes": list(resp.notes)}
        if eq is not None:
            from magspring.studies.spectral_check import validity_text

            out["equivalent"] = {**eq.summary(), "warnings": list(eq.warnings), "validity": validity_text(eq)}
        if written:
            out["figures"] = written
        print_json(out)
        return
    _print_tables(shown, label + (", equivalent linearisation" if eq is not None else ""), modes, peaks)
    if resp is not None:
        _print_road(resp, road, v, eq)
    for path in written:
        console.print(f"figure: {path}")


def _print_tables(lin, label: str, modes: list[dict[str, Any]], peaks: list[dict[str, Any]]) -> None:
    t = Table(title=f"{label}: modes of the model linearised at its static point ({lin.name})")
    for col in ("mode", "natural frequency [Hz]", "damped frequency [Hz]", "damping ratio", "dominant coordinate"):
        t.add_column(col, justify="left" if col in ("mode", "dominant coordinate") else "right")
    for i, m in enumerate(modes, start=1):
        kind = "first order" if m["damped_frequency_Hz"] == 0.0 else "oscillatory"
        t.add_row(f"{i} ({kind})", f"{m['frequency_Hz']:.4g}", f"{m['damped_frequency_Hz']:.4g}",
                  f"{m['damping_ratio']:.3f}", str(m["dominant"]))
    console.print(t)
    from magspring.report.spectral_plots import frf_input

    kind = frf_input(lin)
    src = "road velocity" if kind == "velocity" else "base acceleration"
    if len(lin.inputs) > 1:
        src += f" at contact {lin.inputs[0]}"
    p = Table(title=f"peaks of the transfer functions per unit {src}")
    for col in ("output", "frequency [Hz]", "magnitude", "phase [deg]"):
        p.add_column(col, justify="left" if col == "output" else "right")
    for r in peaks:
        where = f"{r['frequency_Hz']:.4g}" + (" (band edge: no peak)" if r["edge"] else "")
        phase = "-" if r["phase_deg"] is None else f"{r['phase_deg']:.0f}"
        p.add_row(r["output"], where, f"{r['magnitude']:.4g} {r['unit']}", phase)
    console.print(p)
    console.print("leaves out: " + "; ".join(lin.leaves_out))


def _print_road(resp, road: str, v: float, eq) -> None:
    s = _summary(resp)
    exc = resp.excitation
    level = exc.get("level") or exc.get("profile") or road
    t = Table(title=(f"{'equivalent-linearised' if eq is not None else 'linearised'} response on {level} at "
                     f"{v * 3.6:.4g} km/h (one-sided PSDs, closed form)"))
    t.add_column("quantity")
    t.add_column("value", justify="right")
    for lab, key, unit, f in _SUMMARY:
        if key not in s or s[key] is None:
            continue
        x = float(s[key])
        if not math.isfinite(x):
            t.add_row(lab, "diverges")
            continue
        if unit == "mm":
            x *= 1e3
        t.add_row(lab, f"{f.format(x)} {unit}".rstrip())
    console.print(t)
    for k, val in s.get("a_w_by_output_m_s2", {}).items():
        console.print(f"a_w of {k}: {val:.4g} m/s^2")
    for c, val in s.get("rms_travel_by_corner_m", {}).items():
        tyre = s.get("rms_dynamic_tyre_force_by_corner_N", {}).get(c, math.nan)
        console.print(f"{c}: RMS travel {1e3 * val:.4g} mm, RMS dynamic tyre force {tyre:.4g} N")
    for note in resp.notes:
        console.print(f"note: {note}")
    if eq is not None:
        from magspring.studies.spectral_check import validity_text

        console.print(f"equivalent linearisation: {validity_text(eq)}")
        console.print(f"equivalent stiffness {eq.stiffness:.5g} N/m (tangent {eq.tangent_stiffness:.5g} N/m), "
                      f"extra damping {eq.damping:.4g} N s/m")
