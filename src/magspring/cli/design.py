"""``magspring design``: size and optimise a magnetic-spring suspension for a corner, a road and a speed range.

Examples::

    magspring design --mass 400 --road C --speeds 30km/h:130km/h
    magspring design --mass 400 --road C --speeds 30km/h:60km/h,100km/h:130km/h --weights 0.7,0.3 \
        --max-aw 1.4 --out design/
    magspring design --mass 400 --frequency 1.5 --max-radius 0.15 --feasibility      # sizing only
    magspring design --mass 400 --road profile.csv --speeds 50km/h,80km/h --json
    magspring design --mass 400 --max-temperature 100C     # grade searched among the table's, none demagnetises
    magspring design --mass 400 --grade N42SH,N38UH,N35EH --max-temperature 100C   # among these grades
    magspring design --mass 400 --no-demag             # the search before issue 17: nominal N52, margin only printed
    magspring design --mass 400 --coil winding        # the coil is a declared winding: build and length searched
    magspring design --mass 400 --vehicle mid-size-car --rank net   # the design with the most net Wh/km on that car

Speeds carry their unit (a bare number is m/s, as everywhere in the CLI; a bare speed above 70 m/s is refused):
``30km/h:130km/h`` is a range sampled at its ends and evenly in between, no more than 50 km/h apart (30, 80, 130);
``30km/h:130km/h:25km/h`` gives the step; ``30km/h:60km/h,100km/h:130km/h`` joins groups; ``50km/h,100km/h`` lists
speeds. The speeds to be run are printed before the search starts. ``--weights``
gives each comma-separated group's share of driving time (split evenly inside a range; default: every speed the
same). The best design, its metrics and margins print as tables (or one JSON object with ``--json``); ``--out DIR``
writes ``design.json``, ``design.nc``, ``pareto.csv``, ``evaluations.csv``, ``per_speed.csv``, ``baselines.csv`` and
``tradeoff.png`` atomically. A request nothing can meet exits with code 3 and one line naming the binding
constraint (the files are still written).

The demagnetisation constraint is on by default: every magnet must survive (margin ``1 - H_rev / H_cj >= 0``) at
``--max-temperature``, at the hot static gap and where the bump stops engage. Without ``--grade`` the grade is
searched among the grade table's grades that can matter (:func:`magspring.studies.design.search_grades`); the
grades searched and the constraint print before the search and in the result. ``--no-demag`` gives the search
without it (nominal N52 without ``--grade``), whose margin is still printed.

Every mass the design adds prints as a table (moving and fixed magnets, coil, guide bushes, housing, power
electronics, each with its side and source), then what carrying it costs on ``--vehicle`` (default compact-ev), its
harvest and net energy per km and its wheel hop with the device on the wheel, a warning when its mass costs more
energy than it harvests, and the feasible designs ranked by net Wh/km beside their harvest rank
(:mod:`magspring.studies.design.net`). ``--rank net`` returns the feasible design with the most net Wh/km (the search
itself still maximises the harvested power).
"""

from __future__ import annotations

import math
import time
from typing import Annotated, Any, Optional

import numpy as np
import typer

from magspring.cli.app import app
from magspring.cli.common import console, fmt, print_json, print_table, q
from magspring.errors import InputError, PhysicsError
from magspring.units import parse_speed_list

__all__ = ["DEFAULT_SPEED_SPACING_KMH", "design_cmd", "parse_speeds"]

DEFAULT_SPEED_SPACING_KMH: float = 50.0
"""Largest spacing [km/h] of the speeds sampled from a range ``a:b`` (ends included, evenly spaced)."""

NET_RANKING_ROWS: int = 5
"""Feasible designs listed by net Wh/km (the table and ``--json``'s ``net_ranking``) [-]."""

def _number(text: str, what: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise InputError(f"cannot read {text!r} in {what} as a number") from None
    if not math.isfinite(v):
        raise InputError(f"{what} must be finite, got {text!r}")
    return v


def parse_speeds(spec: str, weights: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Speeds [m/s] and time-share weights [-] from a ``--speeds`` / ``--weights`` pair.

    Parameters
    ----------
    spec : str
        Comma-separated groups, each value with a unit (``30km/h``, ``25m/s``, ``60mph``) or bare in m/s (a bare
        speed above 70 m/s is refused: "did you mean km/h?"): ``a`` (one speed), ``a:b`` (a range: ends included,
        evenly spaced at most :data:`DEFAULT_SPEED_SPACING_KMH` apart) or ``a:b:step`` (from a in steps of step up
        to b, b included); see :func:`magspring.units.parse_speed_list` [-].
    weights : str, optional
        One weight per group, comma-separated (split evenly among the group's speeds); default: equal per speed [-].

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Speeds [m/s] (increasing, unique) and weights summing to 1 [-].

    Examples
    --------
    >>> v, w = parse_speeds("30km/h:130km/h")
    >>> [round(x * 3.6) for x in v], [round(x, 3) for x in w]
    ([30, 80, 130], [0.333, 0.333, 0.333])
    """
    groups = parse_speed_list(spec, what="--speeds", spacing=DEFAULT_SPEED_SPACING_KMH / 3.6)
    if weights is None:
        gw = [float(len(g)) for g in groups]
    else:
        parts = [p for p in weights.replace(" ", "").split(",")]
        if len(parts) != len(groups):
            raise InputError(f"--weights needs one value per --speeds group ({len(groups)}: {spec!r}), got "
                             f"{len(parts)} ({weights!r})")
        gw = [_number(p, "--weights") for p in parts]
        if any(v < 0 for v in gw) or sum(gw) <= 0:
            raise InputError(f"--weights must be >= 0 with a positive sum, got {weights!r}")
    acc: dict[float, float] = {}
    for g, w in zip(groups, gw, strict=True):
        for v in g:
            key = round(v, 12)
            acc[key] = acc.get(key, 0.0) + w / len(g)
    speeds = np.array(sorted(acc))
    wts = np.array([acc[v] for v in speeds])
    if wts.sum() <= 0:
        raise InputError(f"--weights give every speed zero weight ({weights!r})")
    return speeds, wts / wts.sum()


def _frequency(text: str | None) -> float | tuple[float, float] | None:
    if text is None:
        return None
    if ":" in text:
        lo, _, hi = text.partition(":")
        return (q(lo, "frequency"), q(hi, "frequency"))
    return q(text, "frequency")


def _base_car(unsprung_mass: str | None, tyre_stiffness: str | None):
    from dataclasses import replace

    from magspring.dynamics.quarter_car import QuarterCar

    base = QuarterCar.from_preset("medium-car")
    kw: dict[str, Any] = {}
    if unsprung_mass is not None:  # the wheel's own mass; each design adds its device's unsprung parts
        kw["unsprung_mass"] = q(unsprung_mass, "mass") + (0.0 if base.masses is None else base.masses.unsprung)
    if tyre_stiffness is not None:
        kw["tyre_stiffness"] = q(tyre_stiffness, "stiffness")
    return replace(base, **kw) if kw else base


def _feasibility_rows(rep) -> list[tuple[str, str]]:
    rows = [("corner mass", fmt(rep.mass, "kg")), ("magnets", f"{rep.grade or '-'}, B_r = {rep.remanence:g} T"),
            ("natural frequency band", f"{rep.frequency_band[0]:g} - {rep.frequency_band[1]:g} Hz"),
            ("load margin, stroke", f"{rep.load_margin:g}, {fmt(rep.min_stroke, 'm')}"),
            ("feasible geometries", str(len(rep.family)))]
    b = rep.lightest
    if b is not None:
        rows += [("lightest: R, h, L", f"{b['radius_m']:.3f} m, {b['thickness_m']:.3f} m, {b['travel_m']:.3f} m"),
                 ("lightest: static gap", fmt(b["static_gap_m"], "m")),
                 ("lightest: natural frequency", fmt(b["natural_frequency_Hz"], "Hz", 4)),
                 ("lightest: NdFeB mass, volume", f"{b['magnet_mass_kg']:.1f} kg, {b['magnet_volume_m3']:.4g} m^3")]
    return rows


@app.command("design")
def design_cmd(
    mass: Annotated[str, typer.Option(help="corner (sprung) mass on the spring, moving magnet included, e.g. 400 or 400kg")],  # noqa: E501
    road: Annotated[str, typer.Option(help="ISO 8608 class A-H (synthesised with --seed) or a profile file")] = "C",
    speeds: Annotated[str, typer.Option(help="speeds: 30km/h:130km/h (range, <= 50 km/h apart), 30km/h:130km/h:25km/h, 30km/h:60km/h,100km/h:130km/h, 50km/h,100km/h; a bare number is m/s")] = "30km/h:130km/h",  # noqa: E501
    weights: Annotated[Optional[str], typer.Option(help="time share of each --speeds group, e.g. 0.7,0.3 (default equal per speed)")] = None,  # noqa: UP045, E501
    max_aw: Annotated[Optional[str], typer.Option(help="comfort limit on ISO 2631-1 a_w, e.g. 0.315 (default 1.6 m/s^2)")] = None,  # noqa: UP045, E501
    aw_measure: Annotated[str, typer.Option(help="a_w over the speeds: exposure (time-weighted r.m.s.) or worst")] = "exposure",  # noqa: E501
    grade: Annotated[Optional[str], typer.Option(help="NdFeB grade(s), e.g. N52 (that grade alone) or N42SH,N38UH,N35EH (searched), each at its datasheet minimum B_r and H_cj; default: searched among the grade table's grades that can matter (N52, N45SH, N42SH, N38UH, N35EH; N42 and N35 have the B_r of N42SH and N35EH and less H_cj), or with --no-demag N52 at its nominal 1.45 T")] = None,  # noqa: UP045, E501
    demag: Annotated[bool, typer.Option("--demag/--no-demag", help="keep only designs whose magnets survive at --max-temperature (demagnetisation margin >= 0 at the hot static gap and the bump stops; default on); --no-demag: the unconstrained search, the margin only printed")] = True,  # noqa: E501
    temperature: Annotated[Optional[str], typer.Option(help="operating magnet temperature where the ride height is set, e.g. 20C (default 20C)")] = None,  # noqa: UP045, E501
    max_temperature: Annotated[Optional[str], typer.Option(help="highest magnet temperature the design must survive (load margin, demagnetisation), e.g. 100C (default: --temperature)")] = None,  # noqa: UP045, E501
    coil: Annotated[str, typer.Option(help="coil technology: constant (K_t searched, R_coil = K_t^2/2812.5) or winding (a two-section winding around the moving magnet; its radial build and length searched, K_t(y0) from the field, copper counted in --max-magnet-mass, current density and coil temperature checked)")] = "constant",  # noqa: E501
    max_radius: Annotated[str, typer.Option(help="magnet radius limit, e.g. 0.15 or 150mm")] = "0.15",
    max_thickness: Annotated[str, typer.Option(help="magnet thickness limit")] = "0.15",
    max_travel: Annotated[str, typer.Option(help="travel limit between the fixed magnets")] = "0.6",
    max_magnet_mass: Annotated[Optional[str], typer.Option(help="NdFeB budget of the three magnets (with --coil winding: magnets + copper), e.g. 120kg")] = None,  # noqa: UP045, E501
    frequency: Annotated[Optional[str], typer.Option(help="natural-frequency limit or band, e.g. 2 or 1:2 (Hz)")] = None,  # noqa: UP045, E501
    max_tyre_ratio: Annotated[float, typer.Option(help="RMS dynamic tyre load / static limit")] = 1.0 / 3.0,
    travel_margin: Annotated[str, typer.Option(help="clearance kept from the bump stops")] = "10mm",
    load_margin: Annotated[float, typer.Option(help="largest spring load / corner weight")] = 1.5,
    unsprung_mass: Annotated[Optional[str], typer.Option(  # noqa: UP045
        help="the wheel's own mass without the device (default 40 kg, medium-car); each design adds "
             "its device's unsprung parts")] = None,
    tyre_stiffness: Annotated[Optional[str], typer.Option(help="tyre stiffness (default 200 kN/m)")] = None,  # noqa: UP045
    duration: Annotated[str, typer.Option(help="simulated time per speed, e.g. 30s")] = "20s",
    seed: Annotated[int, typer.Option(help="seed of the road synthesis and the optimiser")] = 1,
    maxiter: Annotated[int, typer.Option(help="optimiser generations (cost ~ (maxiter + 1) x popsize x 6 runs per speed)")] = 15,  # noqa: E501
    popsize: Annotated[int, typer.Option(help="population per variable (6 variables)")] = 5,
    feasibility_only: Annotated[bool, typer.Option("--feasibility", help="only size the magnets (no road runs)")] = False,  # noqa: E501
    out: Annotated[Optional[str], typer.Option(help="folder for design.json/.nc, pareto.csv, tradeoff.png ...")] = None,  # noqa: UP045
    json_out: Annotated[bool, typer.Option("--json", help="print one JSON object (SI units in the keys)")] = False,
    vehicle: Annotated[str, typer.Option(help="vehicle that carries the design: its mass cost and net Wh/km (compact-ev, mid-size-car)")] = "compact-ev",  # noqa: E501
    rank: Annotated[str, typer.Option(help="which feasible design to return: harvest (most power, the objective) or net (most net Wh/km on --vehicle)")] = "harvest",  # noqa: E501
    housing: Annotated[str, typer.Option(help="where each design's housing, fixed magnets and coil sit: wheel (the paper's arrangement) or body (only the moving magnet on the wheel)")] = "wheel",  # noqa: E501
    spectral: Annotated[bool, typer.Option("--spectral", help="spectral pre-screen: the same search scores every design by its equivalent linearisation instead of time-domain runs (seconds), then the best --confirm are simulated; prints both figures")] = False,  # noqa: E501
    confirm: Annotated[int, typer.Option(help="with --spectral: designs confirmed in the time domain per round (at most two rounds)")] = 5,  # noqa: E501
    confidence: Annotated[float, typer.Option(help="one-sided confidence with which comfort and road holding must hold for the road, given one record's statistical error (0.5: judge the record's estimates themselves)")] = 0.95,  # noqa: E501
    screen_size: Annotated[Optional[int], typer.Option(help="with --spectral: screen this many Latin-hypercube designs instead of the optimiser's search")] = None,  # noqa: UP045, E501
) -> None:
    """Size a magnetic-spring suspension for a corner and optimise it for a road and a speed range.

    Prints the best design (magnet radius, thickness and travel, coil constant, load and damping), its harvested
    power beside the physical road bound, its comfort a_w and every constraint with its margin; writes the power
    vs comfort trade-off (Pareto front, conventional baselines, road bound) with --out. Every mass the design adds
    (magnets, coil, guide, housing, electronics, by side) prints with what carrying it costs on --vehicle, its net
    Wh/km (flagged when its mass costs more energy than it harvests) and the feasible designs ranked by net Wh/km.
    """
    from pathlib import Path

    from magspring.report.design_plots import write_design
    from magspring.studies.design import DesignBounds, feasibility, optimise_design
    from magspring.studies.design.coil import check_coil
    from magspring.studies.design.net import check_energy_options

    t0 = time.perf_counter()
    m = q(mass, "mass")
    rmax, hmax, lmax = q(max_radius, "length"), q(max_thickness, "length"), q(max_travel, "length")
    mmax = q(max_magnet_mass, "mass")
    band = _frequency(frequency)
    if out is not None:
        d = Path(out)
        if d.exists() and not d.is_dir():
            raise InputError(f"--out {out!r} exists and is not a folder; give a folder for the design files")
        if not d.parent.is_dir():
            raise InputError(f"folder {str(d.parent)!r} for --out does not exist; create it first")
    # every option is checked whatever the mode (a typo under --feasibility must not pass silently)
    sp, wts = parse_speeds(speeds, weights)
    coil = check_coil(coil)
    veh = check_energy_options(vehicle, rank)
    if not json_out and not feasibility_only:
        console.print("speeds: " + ", ".join(f"{v * 3.6:.4g} km/h" for v in sp)
                      + (" (weights " + ", ".join(f"{w:.3g}" for w in wts) + ")" if weights is not None else ""))
    aw_limit = q(max_aw, "acceleration") if max_aw is not None else 1.6
    if aw_limit is None or not aw_limit > 0:
        raise InputError(f"--max-aw must be > 0 [m/s^2], got {max_aw!r}; e.g. 0.315 or 1.6")
    grades = None if grade is None else [g.strip() for g in grade.split(",") if g.strip()]
    t_op, t_max = q(temperature, "temperature"), q(max_temperature, "temperature")
    if not json_out and not feasibility_only:
        console.print(_search_text(grades, demag, t_op, t_max))
    if feasibility_only:
        if grades is not None and len(grades) > 1:
            raise InputError(f"--feasibility sizes one grade at a time, got --grade {grade!r}; give one grade")
        rep = feasibility(m, frequency=band if band is not None else (1.0, 2.0),
                          grade=None if grades is None else grades[0],
                          load_margin=load_margin, min_stroke=0.05, max_radius=rmax, max_thickness=hmax,
                          max_travel=lmax, max_magnet_mass=mmax)
        if out is not None:
            _write_feasibility(rep, Path(out))
        if json_out:  # also when infeasible: the object says so, and the exit status is non-zero
            print_json({**rep.to_dict(), "wall_time_s": time.perf_counter() - t0})
        if not rep.feasible:
            raise PhysicsError(rep.message)
        if json_out:
            return
        print_table("magspring design --feasibility", _feasibility_rows(rep))
        console.print(rep.message)
        return
    defaults = DesignBounds()
    bounds = DesignBounds(radius=(min(defaults.radius[0], 0.5 * rmax), rmax),
                          thickness=(min(defaults.thickness[0], 0.5 * hmax), hmax),
                          travel=(min(defaults.travel[0], 0.5 * lmax), lmax))
    res = optimise_design(
        m, road, sp, wts, grade=None if grades is None else (grades[0] if len(grades) == 1 else grades),
        temperature=t_op, max_temperature=t_max, max_aw=aw_limit,
        aw_measure=aw_measure, max_tyre_ratio=max_tyre_ratio, travel_margin=q(travel_margin, "length"),
        load_margin=load_margin, max_magnet_mass=mmax, frequency=band, bounds=bounds,
        base=_base_car(unsprung_mass, tyre_stiffness), duration=q(duration, "time"), seed=seed, popsize=popsize,
        maxiter=maxiter, allow_infeasible=True, coil=coil, demag=demag, vehicle=veh, rank=rank, housing=housing,
        confidence=confidence,
        **({"prescreen": "spectral", "confirm": confirm, "screen_size": screen_size} if spectral else {}),
    )
    written = write_design(res, out) if out is not None else {}
    rep = res.to_dict()
    rep["wall_time_s"] = time.perf_counter() - t0
    rep["written"] = written
    if res.energy:
        rep["net_ranking"] = res.net_ranking(NET_RANKING_ROWS).to_dict(orient="records")
    if json_out:  # also when infeasible ("feasible": false, the binding constraint), with a non-zero exit
        print_json(rep)
    if not res.feasible:
        raise PhysicsError(res.message)
    if json_out:
        return
    _print_design(res, written, rep["wall_time_s"])


def _search_text(grades: list[str] | None, demag: bool, t_op: float | None, t_max: float | None) -> str:
    """``"grades searched: N52, ...; demagnetisation constraint on at 20 C ..."`` printed before the search."""
    from magspring.studies.design import search_grades

    t0 = 20.0 if t_op is None else t_op
    t1 = t0 if t_max is None else t_max
    if grades is None and demag:
        names, left_out = search_grades(t0, t1)
        which = (f"grades searched: {', '.join(names)} (the grade table's, less {', '.join(sorted(left_out))}: each "
                 "has another grade's B_r and less H_cj)" if left_out else f"grades searched: {', '.join(names)}")
    elif grades is None:
        which = "grade: N52 at its nominal B_r = 1.45 T (the search without the demagnetisation constraint)"
    else:
        which = ("grade: " if len(grades) == 1 else "grades searched: ") + ", ".join(grades)
    return which + "; demagnetisation constraint " + (
        f"on (margin >= 0 at {t1:g} C, at the hot static gap and the bump stops)" if demag
        else "off (--no-demag: the margin is printed, not imposed)")


def _write_feasibility(rep, d) -> None:
    import json

    from magspring.io.results import atomic_write, atomic_write_text, to_jsonable, write_dataset

    d.mkdir(exist_ok=True)
    atomic_write_text(d / "feasibility.json", json.dumps(to_jsonable(rep.to_dict()), indent=2, allow_nan=False))
    atomic_write(d / "feasible_family.csv", lambda tmp: rep.family.to_csv(tmp, index=False))
    write_dataset(rep.grid, d / "feasibility.nc")


def _road_iri(road: str) -> str:
    """``"IRI 8.69 m/km; "`` when ``road`` names an ISO 8608 class, else ``""``."""
    import re

    from magspring.cli.road import _class_iri

    m = re.search(r"\bclass ([A-H])\b", road)
    return f"{_class_iri(m.group(1))}; " if m else ""


def _demag_text(d: dict) -> str:
    """``"0.192 at 100 C (moving magnet at the bottom stop ...); axis screen 0.192"`` from ``DesignResult.demag``."""
    if not d.get("where"):
        return "-"
    txt = (f"{d['margin']:.3f} at {d['max_temperature_C']:g} C, H_cj {d['hcj_A_per_m'] / 1e3:.0f} kA/m "
           f"({d['where']}); axis screen {d['axis_margin']:.3f}")
    if not d.get("constraint", True):
        txt += " [not imposed]"
    if d.get("rejected"):
        txt += f"; {len(d['rejected'])} better design(s) failed the full-face check"
    return txt


def _winding_rows(c: dict) -> list[tuple[str, str]]:
    """Rows of the chosen winding (``DesignResult.coil`` with ``coil="winding"``), else none."""
    if c.get("model") != "winding":
        return []
    kt = ", ".join(f"{k:.1f}" for k in c["k_t_stroke_N_per_A"])
    off = c["stroke_offsets_m"]
    rows = [("winding: turns, wire", f"{c['turns']} ({c['sections']} counter-wound sections of "
                                     f"{c['turns_per_section']}), {c['wire_diameter_m'] * 1e3:.3f} mm bare copper, "
                                     f"fill {c['fill_factor']:g}"),
            ("winding: bore, build, length", f"r = {c['inner_radius_m'] * 1e3:.1f} mm (magnet + "
                                             f"{c['clearance_m'] * 1e3:g} mm), {c['radial_build_m'] * 1e3:.2f} mm, "
                                             f"{c['length_m'] * 1e3:.1f} mm"),
            ("winding: R, L, copper", f"{c['resistance_ohm']:.4g} ohm at {c['temperature_C']:g} C (target "
                                      f"{c['resistance_target_ohm']:g}), {c['inductance_H'] * 1e3:.3g} mH (not in "
                                      f"the runs), {c['copper_mass_kg']:.2f} kg"),
            ("winding: K_t(y0)", f"{c['k_t_static_N_per_A']:.2f} N/A at y0 = {c['static_gap_m']:.4f} m (runs: "
                                 f"{c['runs_use']})"),
            (f"winding: K_t over y0 {off[0] * 1e3:+.0f}..{off[-1] * 1e3:+.0f} mm", kt + " N/A"),
            ("winding: K_t at the largest excursion", f"{c['k_t_at_largest_excursion_ratio']:.0%} of K_t(y0) at "
                                                      f"+-{c['largest_excursion_m'] * 1e3:.1f} mm"),
            ("winding: current density, temperature",
             f"{c['current_density_worst_A_per_m2'] / 1e6:.3g} A/mm^2 (limit "
             f"{c['current_density_limit_A_per_m2'] / 1e6:g}), {c['coil_temperature_worst_C']:.4g} C (limit "
             f"{c['temperature_limit_C']:g}; ambient {c['ambient_C']:g} C), worst speed")]
    return rows


def _print_design(res, written: dict[str, str], wall: float) -> None:
    from rich.table import Table

    p, s = res.params, res.statics
    rows = [
        ("corner mass, magnets", f"{res.limits['mass_kg']:g} kg, {res.limits['grade'] or '-'} "
                                 f"(B_r = {res.limits['remanence_T']:.4g} T at {res.limits['temperature_C']:g} C)"),
        ("temperature: ride height set, max", f"{res.limits['temperature_C']:g} C, "
                                              f"{res.limits['max_temperature_C']:g} C"),
        ("grades searched", ", ".join(res.limits["grades_offered"]) + f" ({res.limits['grades_source']})"),
        ("demagnetisation constraint", "on" if res.limits["demag_constraint"] else "off (--no-demag)"),
        ("road", f"{res.road['road']} ({_road_iri(res.road['road'])}Gd(n0) = {res.road['gd0_m3']:.4g} m^3, "
                 f"{res.road['gd0_source']}), "
                 f"seed {res.road['seed']}, {res.road['duration_s']:g} s per speed"),
        ("speeds [km/h] (weights)", ", ".join(f"{v:.0f} ({w:.2f})" for v, w in
                                              zip(res.road["speeds_km_h"], res.road["weights"], strict=True))),
        ("magnet radius R, thickness h", f"{p['radius_m']:.3f} m, {p['thickness_m']:.3f} m"),
        ("travel L, static gap y0", f"{p['travel_m']:.3f} m, {s['static_gap_m']:.3f} m"),
        ("NdFeB mass, volume (cost proxy)", f"{s['magnet_mass_kg']:.1f} kg, {s['magnet_volume_m3']:.4g} m^3"),
        ("natural / ride frequency", f"{s['natural_frequency_Hz']:.3f} Hz / {s['ride_frequency_Hz']:.3f} Hz"),
        ("coil K_t, R_coil, R_load", f"{p['k_t_N_per_A']:.1f} N/A, {p['r_coil_ohm']:.3g} ohm, "
                                     f"{p['r_load_ohm']:.3g} ohm"),
        *_winding_rows(res.coil),
        ("damping c_e, c_m (ratio)", f"{p['c_elec_N_s_per_m']:.0f}, {p['c_mech_N_s_per_m']:.0f} N s/m "
                                     f"(zeta = {s['damping_ratio']:.3f})"),
        ("harvested (load) power", fmt(res.mean_load_power_W, "W")
         + (f" +- {fmt(res.mean_load_power_W_se, 'W')} (1 SE of the record)"
            if math.isfinite(res.mean_load_power_W_se) else "")),
        ("electrical power c_e v^2", fmt(res.mean_electrical_power_W, "W")),
        ("road bound (Zuo & Zhang)", f"{fmt(res.road_bound_W, 'W')} ({res.mean_load_power_W / res.road_bound_W:.0%} "
                                     f"harvested)"),
        (f"a_w ({res.limits['aw_measure']})", fmt(res.a_w_m_s2, "m/s^2", 4)),
        ("demagnetisation margin (worst)", _demag_text(res.demag)),
        ("optimiser", f"{res.optimiser['evaluations']} designs, {res.optimiser['runs']} runs, seed "
                      f"{res.optimiser['seed']}, {wall:.1f} s"
                      + (" (spectral pre-screen + time-domain confirmation)" if res.prescreen is not None else "")),
    ]
    rows += [("written", v) for v in written.values()]
    print_table("magspring design", rows)
    t = Table(show_header=True, header_style="bold", title="constraints")
    conf = res.limits.get("confidence")
    bound_col = f"{conf:.0%} bound" if conf is not None else "bound"
    for c in ("constraint", "value", bound_col, "limit", "margin", "ok"):
        t.add_column(c, justify="left" if c == "constraint" else "right")
    for name, c in res.constraints.items():
        u = c["unit"] if c["unit"] != "-" else ""
        t.add_row(name, fmt(c["value"], u, 4) + (f" +- {fmt(c['standard_error'], '', 2)}" if "standard_error" in c
                                                 else ""),
                  fmt(c["upper_confidence_bound"], u, 4) if "upper_confidence_bound" in c else "",
                  fmt(c["limit"], u, 4), fmt(c["margin"], "", 3), "yes" if c["satisfied"] else "NO")
    console.print(t)
    t = Table(show_header=True, header_style="bold", title="per speed")
    for c in ("km/h", "weight", "load W", "bound W", "share", "a_w", "tyre ratio", "gap margin m", "status"):
        t.add_column(c, justify="right")
    for _, r in res.per_speed.iterrows():
        t.add_row(f"{r.speed_km_h:.0f}", f"{r.weight:.2f}", f"{r.mean_load_power_W:.1f}", f"{r.road_bound_W:.1f}",
                  f"{r.harvested_share_of_bound:.0%}", f"{r.a_w_m_s2:.3f}", f"{r.tyre_load_ratio_rms:.3f}",
                  f"{r.gap_margin_m:.3f}", str(r.status))
    console.print(t)
    if not res.baselines.empty:
        t = Table(show_header=True, header_style="bold", title="baselines (same stiffness and damping)")
        for c in ("suspension", "load W", "a_w exposure", "a_w worst", "tyre ratio"):
            t.add_column(c, justify="left" if c == "suspension" else "right")
        for name, r in res.baselines.iterrows():
            t.add_row(str(name), f"{r.mean_load_power_W:.1f}", f"{r.a_w_exposure_m_s2:.3f}",
                      f"{r.a_w_worst_m_s2:.3f}", f"{r.tyre_load_ratio_rms_worst:.3f}")
        console.print(t)
    _print_energy(res)
    _print_prescreen(res)
    console.print(res.message)


def _print_prescreen(res) -> None:
    """``--spectral``: the confirmed designs, spectral figure beside the time-domain one."""
    if res.prescreen is None:
        return
    from rich.table import Table

    st = res.optimiser["prescreen"]
    t = Table(show_header=True, header_style="bold",
              title=(f"spectral pre-screen ({st['search']}): {st['unique_candidates']} designs, {st['screened']} "
                     f"pass the statics ({st['spectral_s']:.2f} s), {st['spectral_feasible']} feasible spectrally; "
                     f"best {st['confirmed']} confirmed in the time domain ({st['time_domain_s']:.1f} s)"))
    for c in ("rank", "R, h, L [mm]", "load W spectral", "load W time", "a_w spectral", "a_w time",
              "gap margin m spectral", "gap margin m time", "feasible spectral / time"):
        t.add_column(c, justify="right")
    for _, r in res.prescreen[res.prescreen["confirmed"]].iterrows():
        t.add_row(str(r["rank"]), f"{r.radius_m * 1e3:.0f}, {r.thickness_m * 1e3:.0f}, {r.travel_m * 1e3:.0f}",
                  f"{r.spectral_mean_load_power_W:.1f}", f"{r.time_mean_load_power_W:.1f}",
                  f"{r.spectral_a_w_m_s2:.3f}", f"{r.time_a_w_m_s2:.3f}", f"{r.spectral_gap_margin_min_m:.3f}",
                  f"{r.time_gap_margin_min_m:.3f}",
                  f"{'yes' if r.spectral_feasible else 'no'} / {'yes' if r.time_feasible else 'no'}")
    console.print(t)


def _print_energy(res) -> None:
    """The masses the design adds (the budget, by side), its energy per km on the vehicle, and the feasible designs
    ranked by net Wh/km beside their harvest."""
    from rich.table import Table

    e = res.energy
    if not e:
        return
    t = Table(show_header=True, header_style="bold",
              title=f"masses the design adds (housing on the {e.get('housing', 'wheel')})")
    for c in ("component", "mass kg", "side", "source"):
        t.add_column(c, justify="right" if c == "mass kg" else "left")
    for c in e["budget"]:
        t.add_row(c["name"], f"{c['mass_kg']:.2f}", c["side"], c["source"])
    t.add_row("total", f"{e['added_mass_kg']:.2f}", f"{e['unsprung_added_kg']:.1f} unsprung, "
              f"{e['sprung_added_kg']:.1f} sprung", f"coil: {e['copper_source']}")
    console.print(t)
    print_table(f"energy per km on the {e['vehicle']}", [
        ("harvested (recoverable)", f"{e['harvest_wh_per_km']:.4g} Wh/km"),
        ("cost of carrying the added mass", f"{e['mass_cost_wh_per_km']:.4g} Wh/km ({e['added_mass_kg']:.1f} kg)"),
        ("net", f"{e['net_wh_per_km']:.4g} Wh/km" + (" - its mass costs more energy than it harvests"
                                                     if e["costs_more_than_it_harvests"] else "")),
        ("wheel hop with the device's unsprung parts", f"{e['wheel_hop_Hz']:.2f} Hz"),
        ("break-even device mass (same harvest)", f"{e['break_even_mass_kg']:.3g} kg"),
    ])
    rk = res.net_ranking(NET_RANKING_ROWS)
    if rk.empty:
        return
    t = Table(show_header=True, header_style="bold", title="feasible designs ranked by net Wh/km (and by harvest)")
    for c in ("net rank", "R, h, L mm", "grade", "load W", "harvest rank", "harvest Wh/km", "added kg",
              "cost Wh/km", "net Wh/km"):
        t.add_column(c, justify="right")
    for _, r in rk.iterrows():
        t.add_row(f"{r.net_rank:.0f}", f"{r.radius_m * 1e3:.0f}, {r.thickness_m * 1e3:.0f}, {r.travel_m * 1e3:.0f}",
                  str(r.get("grade", "-")), f"{r.mean_load_power_W:.1f}",
                  f"{r.harvest_rank:.0f}", f"{r.harvest_wh_per_km:.3g}",
                  f"{r.added_mass_kg:.0f}", f"{r.mass_cost_wh_per_km:.3g}", f"{r.net_wh_per_km:.3g}")
    console.print(t)
    if e["costs_more_than_it_harvests"]:
        console.print(f"warning: the chosen design: {e['flag']}")
