"""``magspring road``: length, sampling, IRI (whole and per segment), ISO 8608 class and the paper's Table 2 road
types of a profile file, a summary of a per-segment IRI table, or synthesis of an ISO 8608 profile
(``--iso C --length 1km --seed 1 --out c.csv``). FILE may name a bundled road (``magspring road sorel``)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Optional

import numpy as np
import typer

from magspring._text import quote
from magspring.cli.app import app
from magspring.cli.common import console, fmt, print_json, print_table, q, refuse_overwriting_input
from magspring.errors import InputError
from magspring.excitation.iri import IriTable, iri, iri_segments, road_types
from magspring.excitation.roads import RoadProfile, estimate_iso8608, feature_density, iso8608_profile
from magspring.io.roads import (
    read_iri_table,
    read_opencrg,
    read_profile,
    resolve_road,
    road_file_kind,
    write_iri_table,
    write_profile,
)
from magspring.report.numbers import road_class_label, with_class_iri

__all__ = ["iri_table_report", "road_cmd", "road_report"]

DEFAULT_SEED = 1
"""Seed of ``magspring road --iso/--gd0`` when ``--seed`` is not given [-]."""


def _class_iri(letter: str) -> str:
    """``"IRI 8.69 m/km"``: the IRI of an ISO 8608 class's mean level (:func:`road_class_label`) [-]."""
    label = road_class_label(letter)
    return label[label.index("(") + 1:-1]


def road_report(profile: RoadProfile, *, segment_length: float, convention: str = "continuous") -> dict[str, Any]:
    """Everything ``magspring road`` prints, as one dict (SI units in the keys).

    Parameters
    ----------
    profile : RoadProfile
        Uniformly sampled profile.
    segment_length : float
        IRI segment length [m].
    convention : str, optional
        'continuous' or 'restarted' (see :func:`magspring.roads.iri_segments`).

    Returns
    -------
    dict
    """
    whole = iri(profile)
    segs: IriTable = iri_segments(profile, segment_length, convention=convention)
    try:
        est = estimate_iso8608(profile)
        iso: dict[str, Any] | None = {"gd0_m3": est.gd0, "class": est.road_class,
                                      "band_cycle_per_m": list(est.band), "waviness_fit": est.waviness_fit,
                                      "method": "Welch PSD, w = 2 level fit (ISO 8608); class by limits"}
    except InputError as exc:
        iso = {"error": str(exc)}
    types = [t.name for t in road_types(whole)]
    dens = feature_density(profile)
    return {
        "name": profile.name,
        "source": profile.source,
        "n_points": profile.n,
        "start_m": profile.start,
        "end_m": profile.end,
        "length_m": profile.length,
        "dx_m": profile.dx,
        "iri_m_per_km": whole,
        "iri_standard": "ASTM E1926 golden car, 80 km/h, 250 mm moving average, 11 m initialisation",
        "segment_length_m": segment_length,
        "convention": convention,
        "segments": segs.rows(),
        "segments_note": {k: v for k, v in segs.meta.items() if k in ("dropped_m", "merged_tail_m")},
        "iso8608": iso,
        "road_types": types,
        "road_types_source": "the paper's Table 2 (section 3.3): typical IRI ranges; ranges overlap",
        "feature_density_per_m": dens,
        "feature_hit_frequency_Hz": {"50 km/h": dens * 50 / 3.6, "130 km/h": dens * 130 / 3.6},
        "feature_definition": "crest (local maximum) of the profile band-passed to 0.011-2.83 cycle/m "
                              "(magspring.roads.feature_density)",
        "meta": profile.meta,
    }


def iri_table_report(table: IriTable) -> dict[str, Any]:
    """Everything ``magspring road`` prints for a per-segment IRI table, as one dict (SI units in the keys).

    Parameters
    ----------
    table : IriTable
        The table (IRI in m/km, limits in m).

    Returns
    -------
    dict
    """
    mean = table.mean_iri
    return {
        "kind": "iri_table",
        "name": table.name,
        "source": table.source,
        "n_segments": table.n,
        "start_m": float(table.start[0]),
        "end_m": float(table.end[-1]),
        "length_m": float(np.sum(table.lengths)),
        "contiguous": table.is_contiguous,
        "mean_iri_m_per_km": mean,
        "min_iri_m_per_km": float(table.iri.min()),
        "max_iri_m_per_km": float(table.iri.max()),
        "road_types": [t.name for t in road_types(mean)],
        "road_types_source": "the paper's Table 2 (section 3.3), for the length-weighted mean IRI",
        "segments": table.rows(),
        "meta": table.meta,
    }


def _atomic_savefig(fig, path: str) -> Path:
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in (".png", ".pdf", ".svg"):
        raise InputError(f"--plot must end in .png, .pdf or .svg, got {quote(path, 200)}")
    folder = p.parent if str(p.parent) else Path(".")
    if not folder.is_dir():
        raise InputError(f"folder {quote(str(folder), 200)} for --plot does not exist")
    from magspring.io.results import atomic_write

    return atomic_write(p, lambda tmp: fig.savefig(tmp, format=suffix[1:], dpi=120))


def _plot(profile: RoadProfile, rep: dict[str, Any], path: str) -> Path:
    from magspring.report.road_plots import plot_road_profile

    return _atomic_savefig(plot_road_profile(profile.distance, profile.elevation, rep, profile.name), path)


def _plot_table(rep: dict[str, Any], path: str) -> Path:
    from magspring.report.road_plots import plot_iri_table

    return _atomic_savefig(plot_iri_table(rep), path)


def _read(file: str, unit: str | None, columns: str | None, v: str | None, resample: str | None) -> RoadProfile:
    if file.lower().endswith(".crg"):
        if columns is not None or unit is not None:
            raise InputError("--columns and --unit do not apply to OpenCRG files (units are in the file)")
        prof = read_opencrg(file, v=q(v, "length") if v is not None else 0.0)
        if resample is not None:
            prof = prof.resample(q(resample, "length"))
        return prof
    if v is not None:
        raise InputError("--v (lateral track offset) applies to OpenCRG (.crg) files only")
    cols = None
    if columns is not None:
        parts = [c.strip() for c in columns.split(",")]
        if len(parts) != 2 or not all(parts):
            raise InputError(f"--columns needs two columns 'station,elevation', got {quote(columns)}")
        cols = [int(c) if c.isdigit() else c for c in parts]
    return read_profile(file, elevation_unit=unit, columns=cols,
                        resample=q(resample, "length") if resample is not None else None)


@app.command("road")
def road_cmd(
    file: Annotated[Optional[str], typer.Argument(  # noqa: UP045
        help="profile (CSV/TXT station,elevation), IRI table (CSV with an IRI column), .crg file, or a bundled "
             "road name: sorel, brisbane-like")] = None,
    segment: Annotated[str, typer.Option(help="IRI segment length, e.g. 100m")] = "100m",
    convention: Annotated[str, typer.Option(help="per-segment IRI: continuous or restarted")] = "continuous",
    unit: Annotated[Optional[str], typer.Option(help="elevation unit of FILE (m, mm, ...)")] = None,  # noqa: UP045
    iri_unit: Annotated[Optional[str], typer.Option(  # noqa: UP045
        "--iri-unit", help="IRI unit of an IRI-table FILE: m/km, mm/m, in/mi, cm/km (given: FILE is an IRI table)")
    ] = None,
    columns: Annotated[Optional[str], typer.Option(help="station,elevation columns (index or name)")] = None,  # noqa: UP045
    v: Annotated[Optional[str], typer.Option(help="OpenCRG lateral track offset, e.g. 0.75m")] = None,  # noqa: UP045
    resample: Annotated[Optional[str], typer.Option(help="resample to this interval, e.g. 0.25m")] = None,  # noqa: UP045
    iso: Annotated[Optional[str], typer.Option(help="synthesise an ISO 8608 class A-H profile")] = None,  # noqa: UP045
    gd0: Annotated[Optional[float], typer.Option(help="synthesise with level Gd(n0) [m^3]")] = None,  # noqa: UP045
    length: Annotated[Optional[str], typer.Option(help="synthetic length, e.g. 1km")] = None,  # noqa: UP045
    dx: Annotated[str, typer.Option(help="synthetic sample interval, e.g. 0.05m")] = "0.05m",
    seed: Annotated[Optional[int], typer.Option(  # noqa: UP045
        help=f"random seed of --iso/--gd0 synthesis (default {DEFAULT_SEED})")] = None,
    out: Annotated[Optional[str], typer.Option(help="write the profile (or IRI table) as CSV (atomic)")] = None,  # noqa: UP045
    plot: Annotated[Optional[str], typer.Option(help="draw elevation and per-segment IRI to a .png")] = None,  # noqa: UP045
    json_out: Annotated[bool, typer.Option("--json", help="print one JSON object (SI units in the keys)")] = False,
) -> None:
    """IRI (ASTM E1926), ISO 8608 class and the paper's Table 2 road types of a road profile; a summary of an IRI
    table; or an ISO 8608 synthetic profile (--iso C --length 1km [--seed 1] --out c.csv). FILE may be a bundled
    road name (magspring road sorel)."""
    synth = iso is not None or gd0 is not None
    if synth and file is not None:
        raise InputError("give either FILE or --iso/--gd0 (synthesis), not both")
    if not synth and file is None:
        raise InputError("give a profile FILE (or a bundled road: sorel, brisbane-like), or --iso CLASS --length L "
                         "[--seed N] [--out file.csv] to synthesise one")
    if synth:
        if length is None:
            raise InputError("synthesis needs --length (e.g. --iso C --length 1km)")
        if iso is not None and gd0 is not None:
            raise InputError("give --iso CLASS or --gd0 LEVEL, not both")
        for opt, val in (("--unit", unit), ("--iri-unit", iri_unit), ("--columns", columns), ("--v", v),
                         ("--resample", resample)):
            if val is not None:
                raise InputError(f"{opt} applies to reading a FILE, not to synthesis (--iso/--gd0)")
        seed_used = DEFAULT_SEED if seed is None else seed
        prof = iso8608_profile(iso, gd0=gd0, length=q(length, "length"), dx=q(dx, "length"), seed=seed_used)
        kind = "synthetic"
    else:
        for opt, val in (("--length", length), ("--seed", seed)):
            if val is not None:
                raise InputError(f"{opt} applies to synthesis (--iso/--gd0) only")
        path = resolve_road(file)
        for opt, target in (("--out", out), ("--plot", plot)):
            refuse_overwriting_input(target, opt, {"FILE": str(path)})
        kind = "iri_table" if iri_unit is not None else road_file_kind(path)
        if kind == "iri_table":
            for opt, val in (("--unit", unit), ("--columns", columns), ("--v", v), ("--resample", resample)):
                if val is not None:
                    raise InputError(f"{opt} applies to profiles; {quote(str(path), 200)} is read as an IRI table")
            _table_cmd(read_iri_table(path, iri_unit=iri_unit), out=out, plot=plot, json_out=json_out)
            return
        prof = _read(str(path), unit, columns, v, resample)
    seg = q(segment, "length")
    rep = road_report(prof, segment_length=seg, convention=convention)  # first: a failing run writes nothing
    rep["kind"] = kind if kind == "synthetic" else "profile"
    if synth:
        rep["seed"] = seed_used
    if out is not None:
        rep["out"] = str(write_profile(prof, out))
    if plot is not None:
        rep["plot"] = str(_plot(prof, rep, plot))
    if json_out:
        print_json(rep)
        return
    iso_rep = rep["iso8608"]
    iso_txt = (f"class {iso_rep['class']} ({_class_iri(iso_rep['class'])} at the class mean; "
               f"Gd(n0) = {iso_rep['gd0_m3']:.3g} m^3, fit "
               f"{iso_rep['band_cycle_per_m'][0]:.3g}-{iso_rep['band_cycle_per_m'][1]:.3g} cycle/m)"
               if "class" in iso_rep else f"n/a ({iso_rep['error']})")
    dens_txt = (f"{rep['feature_density_per_m']:.3g} /m: {rep['feature_hit_frequency_Hz']['50 km/h']:.3g} Hz at "
                f"50 km/h, {rep['feature_hit_frequency_Hz']['130 km/h']:.3g} Hz at 130 km/h")
    rows = [
        ("road", with_class_iri(prof.name)),
        ("source", prof.source or "-"),
    ]
    if synth:
        rows.append(("seed", f"{seed_used}" + (" (default)" if seed is None else "")))
    rows += [
        ("length", f"{fmt(rep['length_m'], 'm')} ({rep['start_m']:g}-{rep['end_m']:g} m)"),
        ("sampling", f"{rep['n_points']} points, dx = {fmt(rep['dx_m'], 'm')}"),
        ("IRI (ASTM E1926)", fmt(rep["iri_m_per_km"], "m/km", 4)),
        ("ISO 8608 estimate", iso_txt),
        ("roughness features", f"{dens_txt} (mean hit frequency V x density)"),
        ("paper Table 2 road types", ", ".join(rep["road_types"]) or "none (IRI beyond the table's 0-20 m/km)"),
    ]
    if out is not None:
        rows.append(("written", rep["out"]))
    if plot is not None:
        rows.append(("plot", rep["plot"]))
    print_table("magspring road", rows)
    _segments_table(rep["segments"], f"IRI per {seg:g} m segment ({convention})")


def _segments_table(segments: list[dict[str, float]], title: str) -> None:
    from rich.table import Table

    t = Table(title=title)
    t.add_column("start [m]", justify="right")
    t.add_column("end [m]", justify="right")
    t.add_column("IRI [m/km]", justify="right")
    for s in segments:
        t.add_row(f"{s['start_m']:g}", f"{s['end_m']:g}", f"{s['iri_m_per_km']:.3f}")
    console.print(t)


def _table_cmd(table: IriTable, *, out: str | None, plot: str | None, json_out: bool) -> None:
    rep = iri_table_report(table)
    if out is not None:
        rep["out"] = str(write_iri_table(table, out))
    if plot is not None:
        rep["plot"] = str(_plot_table(rep, plot))
    if json_out:
        print_json(rep)
        return
    rows = [
        ("IRI table", table.name),
        ("source", table.source or "-"),
        ("IRI unit read", str(table.meta.get("iri_unit", "m/km"))),
        ("segments", f"{rep['n_segments']} ({'contiguous' if rep['contiguous'] else 'with gaps'})"),
        ("length", f"{fmt(rep['length_m'], 'm')} ({rep['start_m']:g}-{rep['end_m']:g} m)"),
        ("mean IRI (length-weighted)", fmt(rep["mean_iri_m_per_km"], "m/km", 4)),
        ("IRI range", f"{rep['min_iri_m_per_km']:.4g}-{rep['max_iri_m_per_km']:.4g} m/km"),
        ("paper Table 2 road types", ", ".join(rep["road_types"]) or "none (IRI beyond the table's 0-20 m/km)"),
    ]
    if out is not None:
        rows.append(("written", rep["out"]))
    if plot is not None:
        rows.append(("plot", rep["plot"]))
    print_table("magspring road (IRI table)", rows)
    _segments_table(rep["segments"], "IRI per segment (from the table)")
