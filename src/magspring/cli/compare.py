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
    car = QuarterCar.from_preset(preset)
    df = compare(car, prof, speed=v, unit="m/s", duration=dur, baselines=names)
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
