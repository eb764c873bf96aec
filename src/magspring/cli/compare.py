"""``magspring compare``: the magnetic quarter car beside conventional suspensions on one road at one speed."""

from __future__ import annotations

import math
from typing import Annotated, Optional

import typer
from rich.table import Table

from magspring.cli.app import app
from magspring.cli.common import console, omit_missing, print_json, q, resolve_road_profile
from magspring.cli.simulate import fmt_pm
from magspring.errors import InputError
from magspring.report.numbers import with_class_iri
from magspring.studies.compare import BASELINES, compare

__all__ = ["compare_cmd"]


def _road(road: str | None, iso: str | None, length: float, seed: int, dx: float, elevation_unit: str | None):
    from magspring import roads

    if (road is None) == (iso is None):
        raise InputError("give exactly one of --road FILE or --iso CLASS (A-H)")
    if road is not None:
        kw = {"elevation_unit": elevation_unit} if elevation_unit else {}
        return roads.read_profile(resolve_road_profile(road), **kw)
    return roads.iso8608_profile(iso.strip().upper(), length=length, dx=dx, seed=seed)


@app.command("compare")
def compare_cmd(
    speed: Annotated[str, typer.Option(help="vehicle speed, e.g. 100km/h or 27.8m/s")],
    road: Annotated[Optional[str], typer.Option(help="road profile file (CSV/TXT: station, elevation) or a bundled road name (magspring info)")] = None,  # noqa: UP045, E501
    iso: Annotated[Optional[str], typer.Option(help="synthetic ISO 8608 road class A-H")] = None,  # noqa: UP045
    length: Annotated[Optional[str], typer.Option(help="length of a synthetic road, e.g. 2km (default: 2 km, or longer to cover --duration)")] = None,  # noqa: UP045, E501
    seed: Annotated[int, typer.Option(help="seed of a synthetic road")] = 1,
    elevation_unit: Annotated[Optional[str], typer.Option(help="elevation unit of --road (m or mm)")] = None,  # noqa: UP045
    duration: Annotated[Optional[str], typer.Option(help="simulated time, e.g. 60s (default: the whole road)")] = None,  # noqa: UP045
    preset: Annotated[str, typer.Option(help="quarter-car preset")] = "medium-car",
    baselines: Annotated[str, typer.Option(help=f"comma-separated baselines ({', '.join(BASELINES)})")] = ",".join(
        BASELINES),
    model: Annotated[str, typer.Option(help="quarter-car (--preset), or half-car / full-car: --vehicle's body on a magnetic suspension sized for each corner")] = "quarter-car",  # noqa: E501
    vehicle: Annotated[str, typer.Option(help="vehicle preset of --model half-car / full-car")] = "compact-ev",
    spectral: Annotated[bool, typer.Option("--spectral", help="the spectral fast path: each suspension by its equivalent linearisation on the road's ISO 8608 spectrum, no time-domain runs (quarter car only)")] = False,  # noqa: E501
    json_out: Annotated[bool, typer.Option("--json", help="print one JSON object")] = False,
) -> None:
    """Run the magnetic quarter car and conventional suspensions (same static load and natural frequency) over the
    same road and speed; print power, comfort, travel, tyre load and the physical road bound side by side."""
    from magspring.dynamics.quarter_car import QuarterCar

    v = q(speed, "speed")
    if v is None or not v > 0:
        raise InputError(f"--speed must be > 0, got {speed!r}")
    dur = q(duration, "time") if duration is not None else None
    if dur is not None and not dur > 0:
        raise InputError(f"--duration must be > 0, got {duration!r}")
    if length is None:
        from magspring.io.build import synthetic_road_length

        L = synthetic_road_length(v, dur, minimum=2000.0)
    else:
        L = q(length, "length")
        if L is None or not L > 0:
            raise InputError(f"--length must be > 0, got {length!r}")
    prof = _road(road, iso, L, seed, 0.05, elevation_unit)
    names = tuple(b.strip() for b in baselines.split(",") if b.strip())
    mdl = model.strip().lower()
    if mdl != "quarter-car":
        if spectral:
            raise InputError("--spectral takes the quarter car (--model quarter-car); the body models run in the time "
                             "domain")
        _compare_body(mdl, vehicle, prof, iso, L, seed, v, dur, names, json_out)
        return
    car = QuarterCar.from_preset(preset)
    df = compare(car, prof, speed=v, unit="m/s", duration=dur, baselines=names,
                 method="spectral" if spectral else "time")
    if spectral:
        _print_spectral(df, prof, road, seed, v, car, json_out)
        return
    if json_out:
        # a quantity that does not apply to a suspension (no coil: no load power) is left out, never null
        rows = {k: omit_missing(r) for k, r in df.to_dict(orient="index").items()}
        seed_kw = {"seed": seed} if road is None else {}
        realised = ({"road_bound_realised_W": df.attrs["road_bound_realised_W"]}
                    if "road_bound_realised_W" in df.attrs else {})
        print_json({"speed_m_per_s": v, **seed_kw, "road_bound_W": df.attrs["road_bound_W"], **realised,
                    "bound_sigmas": df.attrs["bound_sigmas"], "bound_notes": df.attrs["bound_notes"],
                    "standard_error": df.attrs["standard_error"],
                    "gd0_m3": df.attrs["gd0_m3"], "gd0_source": df.attrs["gd0_source"],
                    "tyre_stiffness_N_per_m": car.tyre_stiffness, "duration_s": df.attrs["duration_s"],
                    "settle_s": df.attrs["settle_s"],
                    "suspensions": rows})
        return
    seed_txt = f" (synthetic, seed {seed})" if road is None else ""
    realised = df.attrs.get("road_bound_realised_W")
    realised_txt = f"; realised spectrum {realised:.4g} W" if realised is not None else ""
    road_txt = with_class_iri(prof.name)
    t = Table(title=(f"{road_txt}{seed_txt} at {v * 3.6:.4g} km/h, {df.attrs['duration_s']:.4g} s (averaged after "
                     f"{df.attrs['settle_s']:.3g} s) - road bound "
                    f"{df.attrs['road_bound_W']:.4g} W (Gd(n0) = {df.attrs['gd0_m3']:.3g} m^3, "
                    f"{df.attrs['gd0_source']}{realised_txt}); ± batch-means standard error"))
    cols = [("status", "status", "{}"), ("load power [W]", "mean_load_power_W", "pm"),
            ("dissipated [W]", "mean_total_dissipation_W", "pm"), ("vs bound", "bound_verdict", "{}"),
            ("share of bound", "harvested_share_of_bound", "{:.1%}"), ("a_w [m/s^2]", "a_w_m_s2", "pm"),
            ("ISO comfort", "iso_comfort_band", "{}"), ("max travel [m]", "max_travel_m", "{:.3g}"),
            ("tyre load rms/static", "tyre_load_ratio_rms", "{:.3f}"),
            ("lift-offs", "tyre_liftoff_events", "{}"), ("end-stop hits", "bump_stop_events", "{}"),
            ("demag. margin", "demag_margin_min", "{:+.2f}"), ("friction [W]", "mean_friction_power_W", "{:.3g}"),
            ("coil rise [K]", "coil_temperature_rise_K", "{:.3g}"),
            ("ledger residual", "ledger_residual_rel", "{:.1e}")]
    t.add_column("suspension")
    for label, _, _ in cols:
        t.add_column(label, justify="right")
    for name, row in df.iterrows():
        cells = []
        for _, key, f in cols:
            x = row[key]
            if key == "bound_verdict":  # short in the table: below / within 2 SE / above
                cells.append(str(x).replace("consistent with the bound (", "").replace(")", "")
                             .replace(" the bound", ""))
                continue
            if f == "pm":
                se = row.get(f"{key}_se")
                cells.append(fmt_pm(x, se if se is not None and math.isfinite(se) else None, digits=4))
                continue
            cells.append("-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f.format(x))
        t.add_row(str(name), *cells)
    console.print(t)
    for note in df.attrs.get("bound_notes", []):
        console.print(f"note: {note}")
    worst = df["demag_margin_min"].dropna() if "demag_margin_min" in df else []
    if len(worst) and float(min(worst)) < 0:
        console.print(f"note: demagnetisation margin {float(min(worst)):+.3f} < 0: the magnets' reverse field exceeds "
                      f"H_cj at the nearest approach reached (irreversible loss expected; magspring spring --grade "
                      f"shows which grades survive)")


def _compare_body(model: str, vehicle: str, prof, iso: str | None, length: float, seed: int, v: float,
                  dur: float | None, names: tuple[str, ...], json_out: bool) -> None:
    """``--model half-car|full-car``: the vehicle's body on the magnetic and the conventional suspensions."""
    from magspring._validate import check_choice
    from magspring.studies.compare_body import compare_body
    from magspring.vehicle.corners import BODY_MODELS, vehicle_body

    check_choice("--model", model, ("quarter-car", *BODY_MODELS))
    car = vehicle_body(vehicle, model)
    right = coherence = None
    if iso is not None and model == "full-car":  # a synthetic road: the right track with the isotropic coherence
        from magspring.excitation.two_track import isotropic_coherence, two_track_profiles

        track = float(car.track_front)
        prof, right = two_track_profiles(iso.strip().upper(), length=length, dx=0.05, track_width=track, seed=seed)

        def coherence(n):
            return isotropic_coherence(n, track)
    df = compare_body(car, prof, speed=v, unit="m/s", duration=dur, baselines=names, right=right,
                      coherence=coherence)
    if json_out:
        print_json({"model": model, "vehicle": vehicle, "speed_m_per_s": v, **df.attrs,
                    "suspensions": {k: omit_missing(r) for k, r in df.to_dict(orient="index").items()}})
        return
    t = Table(title=(f"{vehicle} as a {model} on {with_class_iri(prof.name)} at {v * 3.6:.4g} km/h, "
                     f"{df.attrs['duration_s']:.4g} s ({df.attrs['tracks']}); road bound per front contact "
                     f"{df['road_bound_W'].iloc[0]:.4g} W"))
    cols = [("status", "status", "{}"), ("load power [W]", "mean_load_power_W", "{:.4g}"),
            ("dissipated [W]", "mean_dissipated_power_W", "{:.4g}"), ("front contact [W]", "front_input_W", "{:.4g}"),
            ("linear front [W]", "linear_front_input_W", "{:.4g}"), ("rear contact [W]", "rear_input_W", "{:.4g}"),
            ("linear rear [W]", "linear_rear_input_W", "{:.4g}"), ("seat a_w [m/s^2]", "seat_a_w_m_s2", "{:.3f}"),
            ("seat a_v [m/s^2]", "seat_a_v_m_s2", "{:.3f}"), ("max travel [m]", "max_travel_m", "{:.3g}"),
            ("tyre load rms/static", "tyre_load_ratio_rms", "{:.3f}"), ("ledger residual", "ledger_residual_rel",
                                                                        "{:.1e}")]
    t.add_column("suspension")
    for label, _, _ in cols:
        t.add_column(label, justify="right")
    for name, row in df.iterrows():
        t.add_row(str(name), *("-" if isinstance(row[k], float) and not math.isfinite(row[k]) else f.format(row[k])
                               for _, k, f in cols))
    console.print(t)
    console.print(f"note: {df.attrs['road_bound']}; {df.attrs['means']}; seat at {df.attrs['seat_m']} m from the "
                  f"centre of mass (ISO 2631-1 W_k vertical, W_e roll and pitch)")


def _print_spectral(df, prof, road, seed: int, v: float, car, json_out: bool) -> None:
    """The ``--spectral`` table: equivalent-linearisation figures, validity, no standard errors."""
    keys = ("mean_load_power_W", "mean_electrical_power_W", "mean_total_dissipation_W", "harvested_share_of_bound",
            "a_w_m_s2", "iso_comfort_band", "rms_travel_m", "mean_gap_m", "rms_dynamic_tyre_force_N",
            "tyre_load_ratio_rms", "bound_verdict", "valid", "exceedance_probability", "linearisation")
    if json_out:
        rows = {k: omit_missing({c: r[c] for c in keys}) for k, r in df.to_dict(orient="index").items()}
        seed_kw = {"seed": seed} if road is None else {}
        print_json({"method": "spectral", "speed_m_per_s": v, **seed_kw, "road_bound_W": df.attrs["road_bound_W"],
                    "gd0_m3": df.attrs["gd0_m3"], "gd0_source": df.attrs["gd0_source"],
                    "waviness": df.attrs["waviness"], "band_cycle_per_m": df.attrs["band_cycle_per_m"],
                    "linearisation": df.attrs["linearisation"], "standard_error": df.attrs["standard_error"],
                    "tyre_stiffness_N_per_m": car.tyre_stiffness, "notes": df.attrs["spectral_notes"],
                    "suspensions": rows})
        return
    seed_txt = f" (synthetic, seed {seed})" if road is None else ""
    band = df.attrs["band_cycle_per_m"]
    band_txt = f"{band[0]:.3g}-{band[1]:.3g} cycle/m" if band is not None else "unbounded band"
    t = Table(title=(f"SPECTRAL (equivalent linearisation, no time-domain runs): {with_class_iri(prof.name)}{seed_txt} "
                     f"at {v * 3.6:.4g} km/h, Gd(n0) = {df.attrs['gd0_m3']:.3g} m^3 ({df.attrs['gd0_source']}), "
                     f"{band_txt} - road bound {df.attrs['road_bound_W']:.4g} W"))
    cols = [("load power [W]", "mean_load_power_W", "{:.4g}"), ("dissipated [W]", "mean_total_dissipation_W",
                                                                 "{:.4g}"),
            ("share of bound", "harvested_share_of_bound", "{:.1%}"), ("a_w [m/s^2]", "a_w_m_s2", "{:.4g}"),
            ("ISO comfort", "iso_comfort_band", "{}"), ("rms travel [m]", "rms_travel_m", "{:.3g}"),
            ("mean gap [m]", "mean_gap_m", "{:.4g}"), ("tyre load rms/static", "tyre_load_ratio_rms", "{:.3f}"),
            ("P(stops/contact/lift-off)", "exceedance_probability", "{:.2g}"), ("valid", "valid", "{}"),
            ("linearisation", "linearisation", "{}")]
    t.add_column("suspension")
    for label, _, _ in cols:
        t.add_column(label, justify="right")
    for name, row in df.iterrows():
        cells = []
        for _, key, f in cols:
            x = row[key]
            cells.append("-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f.format(x))
        t.add_row(str(name), *cells)
    console.print(t)
    console.print(f"note: {df.attrs['standard_error']}; counts, events and the maximum travel need the time domain "
                  f"(drop --spectral)")
    for note in df.attrs.get("spectral_notes", []):
        console.print(f"note: {note}")
