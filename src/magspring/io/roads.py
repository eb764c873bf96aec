"""Road data readers and writers: profile CSV/TXT, per-segment IRI tables, OpenCRG (optional), bundled roads.

Every reader translates its format into one vocabulary (:class:`~magspring.excitation.roads.RoadProfile` with
stations and elevations in metres, :class:`~magspring.excitation.iri.IriTable` with limits in metres and IRI in
m/km) and refuses malformed input with an :class:`~magspring.errors.InputError` that names the file, the line
and the fix. Nothing is dropped silently: a row that cannot be read stops the read. Files are parsed as text
(never evaluated); writers are atomic (temporary file in the same folder, then ``os.replace``).

Bundled data (``magspring/data/roads``, loaded with :mod:`importlib.resources`):

* ``sorel-profile-1``: a 544 m longitudinal profile at 0.25 m spacing from github.com/michalsorel/iri (MIT,
  Sorel & Sroubek; likely measured, origin not stated) — :func:`load_sorel_profile`.
* ``brisbane-like``: a **synthetic** per-100 m IRI series with the statistics the paper reports for its road
  near Brisbane (mean 2.79 m/km, isolated spikes 19.95 and 13.45 m/km). It is *not* the paper's data, which are
  not available here — :func:`load_brisbane_like_table`.
"""

from __future__ import annotations

import csv
import io
import math
import os
import re
import tempfile
from collections.abc import Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from magspring._validate import check_positive
from magspring.errors import InputError
from magspring.excitation.iri import IriTable
from magspring.excitation.roads import RoadProfile
from magspring.units import UNITS

__all__ = [
    "BUNDLED_ROADS",
    "load_brisbane_like_table",
    "load_sorel_profile",
    "read_iri_table",
    "read_opencrg",
    "read_profile",
    "write_iri_table",
    "write_profile",
]

_LENGTH = UNITS["length"]
_IRI_UNITS = {"m/km": 1.0, "mm/m": 1.0, "in/mi": 0.0254 / 1.609344, "cm/km": 0.01}
_NUM = re.compile(r"^[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$")

BUNDLED_ROADS: dict[str, str] = {
    "sorel-profile-1": "roads/sorel-iri-profile/profile_1.txt",
    "brisbane-like": "roads/brisbane-like/brisbane_like_iri.csv",
}
"""Bundled road data sets (name -> path inside ``magspring/data``)."""


# --------------------------------------------------------------------------------------------------------------
# text parsing
# --------------------------------------------------------------------------------------------------------------


def _read_text(path: Any) -> tuple[str, str]:
    if isinstance(path, (str, os.PathLike)):
        p = Path(path)
        if not p.exists():
            raise InputError(f"file not found: {str(p)!r}; check the path")
        if p.is_dir():
            raise InputError(f"{str(p)!r} is a folder, not a file")
        try:
            raw = p.read_bytes()
        except OSError as exc:
            raise InputError(f"cannot read {str(p)!r}: {exc.strerror}") from None
        label = str(p)
    else:
        raise InputError(f"path must be a file path (str or os.PathLike), got {type(path).__name__}")
    if b"\x00" in raw[:4096]:
        raise InputError(f"{label!r} looks like a binary file, not a CSV/TXT table; for OpenCRG use read_opencrg")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        text = raw.decode("latin-1")
    return text, label


def _split(line: str, delim: str | None) -> list[str]:
    if delim is None:
        return line.split()
    return [c.strip() for c in next(csv.reader([line], delimiter=delim))]


def _sniff_delim(lines: list[str]) -> str | None:
    sample = lines[: min(len(lines), 20)]
    for d in (",", ";", "\t"):
        if all(d in s for s in sample):
            return d
    return None


def _is_number(s: str) -> bool:
    return bool(_NUM.match(s.strip()))


def _table(text: str, label: str, delimiter: str | None) -> tuple[list[str] | None, list[tuple[int, list[str]]]]:
    """Header (or None) and data rows with 1-based line numbers; comments (#, %) and blank lines skipped."""
    body = [(i + 1, ln.strip()) for i, ln in enumerate(text.splitlines())]
    body = [(i, ln) for i, ln in body if ln and not ln.startswith(("#", "%"))]
    if not body:
        raise InputError(f"{label!r} is empty (no data rows); give a file with at least two rows of numbers")
    delim = delimiter if delimiter is not None else _sniff_delim([ln for _, ln in body])
    rows = [(i, _split(ln, delim)) for i, ln in body]
    header = None
    if not all(_is_number(c) for c in rows[0][1] if c != ""):
        header = [c.strip() for c in rows[0][1]]
        rows = rows[1:]
    if not rows:
        raise InputError(f"{label!r} has a header but no data rows")
    return header, rows


def _column_index(spec: int | str, header: list[str] | None, label: str, ncol: int) -> int:
    if isinstance(spec, bool):
        raise InputError(f"column {spec!r} must be an index or a header name")
    if isinstance(spec, (int, np.integer)):
        if not 0 <= int(spec) < ncol:
            raise InputError(f"column index {spec} is out of range for {label!r} ({ncol} columns)")
        return int(spec)
    if header is None:
        raise InputError(f"column {spec!r} given by name but {label!r} has no header; give a 0-based index")
    low = [h.lower() for h in header]
    if spec.lower() not in low:
        raise InputError(f"column {spec!r} not in the header of {label!r}: {', '.join(header)}")
    return low.index(spec.lower())


def _unit_from_header(name: str) -> str | None:
    """Length unit suggested by a header like 'elevation_mm', 'z [mm]', 'Elevation (m)'."""
    s = name.strip().lower()
    m = re.search(r"[\[(]\s*([a-z]+)\s*[\])]\s*$", s) or re.search(r"[_ ]([a-z]+)$", s)
    if m and m.group(1) in _LENGTH:
        return m.group(1)
    return None


def _floats(rows: list[tuple[int, list[str]]], cols: Sequence[int], label: str, ncol_expected: int | None,
            names: Sequence[str]) -> list[np.ndarray]:
    out = [np.empty(len(rows)) for _ in cols]
    for r, (line, cells) in enumerate(rows):
        if ncol_expected is not None and len(cells) != ncol_expected:
            raise InputError(
                f"{label!r} line {line}: expected {ncol_expected} columns, found {len(cells)} ({' | '.join(cells)}); "
                f"fix the row (or pick two of several columns: columns=(station, elevation), CLI --columns "
                f"station,elevation)"
            )
        for k, c in enumerate(cols):
            if c >= len(cells):
                raise InputError(f"{label!r} line {line}: missing column {c} ({names[k]}); every row needs it")
            cell = cells[c].strip()
            if not _is_number(cell):
                what = "empty" if cell == "" else f"{cell!r}"
                if cell.lower() in ("nan", "inf", "-inf", "+inf", "infinity", "na", "null"):
                    raise InputError(
                        f"{label!r} line {line}: {names[k]} is {cell!r} (missing/non-finite); fill or remove the "
                        f"row explicitly — magspring does not drop rows silently"
                    )
                raise InputError(f"{label!r} line {line}: {names[k]} is {what}, not a number")
            out[k][r] = float(cell)
    return out


def _length_factor(unit: str | None, what: str) -> float:
    if unit is None:
        return 1.0
    u = str(unit).strip().lower()
    if u not in _LENGTH:
        raise InputError(f"unknown {what} unit {unit!r}; valid: {', '.join(_LENGTH)}")
    return _LENGTH[u]


# --------------------------------------------------------------------------------------------------------------
# profiles
# --------------------------------------------------------------------------------------------------------------


def read_profile(
    path: str | os.PathLike,
    *,
    elevation_unit: str | None = None,
    station_unit: str = "m",
    columns: Sequence[int | str] | None = None,
    delimiter: str | None = None,
    resample: float | None = None,
    name: str | None = None,
) -> RoadProfile:
    """Read a two-column longitudinal profile (station, elevation) from CSV or whitespace-separated text.

    Lines starting with ``#`` or ``%`` and blank lines are comments. A first row that is not all numbers is a
    header. The delimiter is ``,``, ``;``, tab or whitespace (detected) unless given.

    Parameters
    ----------
    path : str or os.PathLike
        The file [-].
    elevation_unit : str, optional
        Unit of the elevation column ('m', 'mm', 'cm', 'in', ...) [-]. If omitted, metres are assumed **unless** the
        header names another unit (e.g. ``elevation_mm``) or the data look like millimetres (median
        ``|dz/dx| > 0.5`` m/m, impossible for a road in metres): then the read is refused and you must say
        ``elevation_unit='mm'`` (or ``'m'``).
    station_unit : str, optional
        Unit of the station column (default 'm'; 'km', 'mm'...) [-].
    columns : (int or str, int or str), optional
        Station and elevation columns (0-based index or header name) for files with more than two columns [-].
        Without it the file must have exactly two columns on every row.
    delimiter : str, optional
        Column delimiter; default detected [-].
    resample : float, optional
        Resample onto a uniform grid with this interval [m] (linear interpolation) — for irregularly sampled
        files. Without it, irregular files are read as they are, and IRI/PSD/at_speed refuse them with a hint.
    name : str, optional
        Profile label (default: the file name) [-].

    Returns
    -------
    RoadProfile
        ``meta`` records the file, the units, the columns and any resampling.
    """
    text, label = _read_text(path)
    header, rows = _table(text, label, delimiter)
    ncol = len(rows[0][1])
    if columns is None:
        if ncol != 2:
            raise InputError(
                f"{label!r} line {rows[0][0]}: expected 2 columns (station, elevation), found {ncol}; pass "
                f"columns=(station, elevation) to choose two of them"
            )
        cols, expected = [0, 1], 2
    else:
        if len(columns) != 2:
            raise InputError(f"columns must name 2 columns (station, elevation), got {columns!r}")
        cols = [_column_index(c, header, label, ncol) for c in columns]
        expected = ncol
    st, el = _floats(rows, cols, label, expected, ("station", "elevation"))
    if st.size < 2:
        raise InputError(f"{label!r} has {st.size} data row(s); a profile needs at least 2")
    hdr_unit = _unit_from_header(header[cols[1]]) if header is not None else None
    if elevation_unit is None:
        if hdr_unit is not None and hdr_unit != "m":
            raise InputError(
                f"{label!r}: the elevation column header {header[cols[1]]!r} says {hdr_unit!r}; confirm the unit "
                f"with elevation_unit={hdr_unit!r} (CLI: --unit {hdr_unit})"
            )
        # the slope over a baseline of ~1 m (not sample to sample: elevations rounded to whole millimetres at
        # fine spacing have mostly zero step differences). Read as metres, a real road's slope is below 0.3
        # (grade) plus ~1e-3 (roughness: even ISO class A changes by ~2 mm per metre); millimetres read as metres
        # give slopes of order 1 and more
        xs = st * _length_factor(station_unit, "station")
        dd = np.abs(np.diff(xs))
        if np.any(dd > 0):
            dxm = float(np.median(dd[dd > 0]))
            base = min(1.0, 0.25 * float(np.max(xs) - np.min(xs)))
            k = max(1, min(st.size - 1, int(round(base / dxm))))
            dz, dxk = el[k:] - el[:-k], xs[k:] - xs[:-k]
            ok = dxk != 0
            med = float(np.median(np.abs(dz[ok] / dxk[ok]))) if np.any(ok) else 0.0
            if med > 0.5:
                raise InputError(
                    f"{label!r}: elevations look like millimetres, not metres (median |dz/dx| = {med:.3g} m/m over "
                    f"{k * dxm:.3g} m, impossible for a road); pass elevation_unit='mm' (CLI: --unit mm), or "
                    f"elevation_unit='m' if they really are metres"
                )
        ez = 1.0
        unit_used = "m (assumed)"
    else:
        ez = _length_factor(elevation_unit, "elevation")
        unit_used = str(elevation_unit)
    sx = _length_factor(station_unit, "station")
    x = st * sx
    z = el * ez
    d = np.diff(x)
    bad = np.flatnonzero(d <= 0)
    if bad.size:
        i = int(bad[0])
        kind = "repeats" if d[i] == 0 else "decreases from"
        raise InputError(
            f"{label!r} line {rows[i + 1][0]}: station {st[i + 1]:g} {kind} the previous station {st[i]:g}; "
            f"stations must be strictly increasing ({bad.size} such row(s)): sort the file and remove duplicates"
        )
    prof = RoadProfile(
        distance=x,
        elevation=z,
        name=name or Path(label).stem,
        source=f"file {label}",
        meta={"file": label, "elevation_unit": unit_used, "station_unit": station_unit,
              "columns": [header[c] if header else c for c in cols], "rows": int(x.size)},
    )
    if resample is not None:
        prof = prof.resample(check_positive("resample", resample, "[m]"))
    return prof


def _atomic_write(path: str | os.PathLike, text: str) -> Path:
    p = Path(path)
    folder = p.parent if str(p.parent) else Path(".")
    if not folder.is_dir():
        raise InputError(f"folder {str(folder)!r} does not exist; create it first")
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
        os.replace(tmp, p)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    return p


def write_profile(profile: RoadProfile, path: str | os.PathLike) -> Path:
    """Write a profile as CSV ``distance_m,elevation_m`` (atomic; comment lines carry name and source).

    Parameters
    ----------
    profile : RoadProfile
        The profile [-].
    path : str or os.PathLike
        Output file [-].

    Returns
    -------
    pathlib.Path
    """
    if not isinstance(profile, RoadProfile):
        raise InputError(f"profile must be a RoadProfile, got {type(profile).__name__}")
    buf = io.StringIO()
    buf.write(f"# {profile.name}\n")
    if profile.source:
        buf.write(f"# source: {profile.source}\n")
    for k in ("iso8608_class", "gd0_m3", "waviness", "band_cycle_per_m", "method", "seed"):
        if k in profile.meta:
            buf.write(f"# {k}: {profile.meta[k]}\n")
    buf.write("distance_m,elevation_m\n")
    for xv, zv in zip(profile.distance, profile.elevation, strict=False):
        buf.write(f"{xv:.6f},{zv:.9e}\n")
    return _atomic_write(path, buf.getvalue())


def read_opencrg(path: str | os.PathLike, *, v: float = 0.0, name: str | None = None) -> RoadProfile:
    """One wheel track (long section at lateral offset ``v``) of an ASAM OpenCRG file, via ``pyopencrg``.

    Needs the optional Apache-2.0 package ``pyopencrg`` (``pip install pyopencrg`` or ``magspring[opencrg]``).

    Parameters
    ----------
    path : str or os.PathLike
        The ``.crg`` file [-].
    v : float, optional
        Lateral position of the track [m] from the reference line (0: centre).
    name : str, optional
        Label [-].

    Returns
    -------
    RoadProfile
        Stations u [m] along the reference line, absolute elevation [m] (reference line + grid). NaN cells on the
        track are refused (crop the file or choose another v).
    """
    try:
        import pyopencrg
    except ImportError:
        raise InputError(
            "reading OpenCRG files needs the optional package pyopencrg: pip install pyopencrg"
        ) from None
    p = Path(path)
    if not p.is_file():
        raise InputError(f"file not found: {str(p)!r}")
    vv = float(v)
    if not math.isfinite(vv):
        raise InputError(f"v must be finite [m], got {v!r}")
    try:
        road = pyopencrg.read(str(p))
    except Exception as exc:  # pyopencrg raises its own types
        raise InputError(f"cannot read OpenCRG file {str(p)!r}: {exc}") from None
    if not (road.v_min <= vv <= road.v_max):
        raise InputError(f"v = {vv:g} m is outside the road's lateral range [{road.v_min:g}, {road.v_max:g}] m")
    u, z = road.long_section(v=vv, absolute=True)
    u, z = np.asarray(u, dtype=float), np.asarray(z, dtype=float)
    nan = np.flatnonzero(~np.isfinite(z))
    if nan.size:
        raise InputError(
            f"OpenCRG track v = {vv:g} m of {str(p)!r} has {nan.size} undefined (NaN) points (first at u = "
            f"{u[nan[0]]:g} m); choose another v or fill the holes with pyopencrg (road.fill_nan)"
        )
    return RoadProfile(distance=u, elevation=z, name=name or f"{p.stem} v={vv:g} m", source=f"OpenCRG {p}",
                       meta={"file": str(p), "format": "OpenCRG", "v_m": vv})


# --------------------------------------------------------------------------------------------------------------
# IRI tables
# --------------------------------------------------------------------------------------------------------------

_ALIASES = {
    "start": ("start", "start_m", "start_km", "from", "from_m", "from_km", "begin", "begin_m", "start_chainage",
              "chainage_start", "start_chainage_m", "start_chainage_km", "station_from", "from_station", "sta_from",
              "startdistance", "start_distance", "start_distance_m", "start_distance_km", "km_from", "m_from"),
    "end": ("end", "end_m", "end_km", "to", "to_m", "to_km", "finish", "end_chainage", "chainage_end",
            "end_chainage_m", "end_chainage_km", "station_to", "to_station", "sta_to", "enddistance", "end_distance",
            "end_distance_m", "end_distance_km", "km_to", "m_to"),
    "iri": ("iri", "iri_m_per_km", "iri_m/km", "iri (m/km)", "iri_mm_per_m", "iri_avg", "iri_mean", "mean_iri",
            "avg_iri", "iri_mri", "mri", "roughness_iri", "iri_value"),
}


def _normal_header(h: str) -> str:
    """'Start Chainage (km)' -> 'start_chainage_km', 'IRI [m/km]' -> 'iri_m/km': a bracketed unit becomes a
    suffix, spaces and dashes become underscores."""
    t = re.sub(r"\s*[\(\[]\s*([^\)\]]*?)\s*[\)\]]\s*", r"_\1", h.strip().lower())
    return re.sub(r"[\s\-]+", "_", t).strip("_")


def _auto_column(header: list[str], role: str) -> int | None:
    for low in ([h.strip().lower() for h in header], [_normal_header(h) for h in header]):
        for a in _ALIASES[role]:
            if a in low:
                return low.index(a)
    return None


def read_iri_table(
    path: str | os.PathLike,
    *,
    columns: Mapping[str, int | str] | None = None,
    distance_unit: str | None = None,
    iri_unit: str = "m/km",
    delimiter: str | None = None,
    name: str | None = None,
) -> IriTable:
    """Read a per-segment IRI table (start, end, IRI) from CSV/TXT.

    Column mapping: by default the header is matched against common survey names (start: ``start``,
    ``start_m``, ``from``, ``start_chainage``, ``station_from``, ``km_from``...; end: ``end``, ``to``,
    ``end_chainage``...; IRI: ``iri``, ``iri_m_per_km``, ``mri``, ``iri_avg``...), case-insensitively and also
    with a bracketed unit or spaces (``Start Chainage (km)`` matches ``start_chainage_km``). Layouts with
    left/right wheel paths (``iri_left``, ``iri_right``) are read as their mean when no single IRI column exists,
    and recorded in ``meta``. Without a header the first three columns are start, end, IRI.

    Parameters
    ----------
    path : str or os.PathLike
        The file [-].
    columns : mapping, optional
        Explicit ``{'start': ..., 'end': ..., 'iri': ...}`` (0-based index or header name) [-].
    distance_unit : str, optional
        Unit of start/end ('m', 'km'); default from a ``_km``/``_m`` suffix in the header, else metres [-].
    iri_unit : str, optional
        'm/km' (= 'mm/m', default), 'in/mi' (63.36 in/mi = 1 m/km) or 'cm/km' [-].
    delimiter : str, optional
        Column delimiter; default detected [-].
    name : str, optional
        Table label [-].

    Returns
    -------
    IriTable
    """
    if not isinstance(iri_unit, str) or iri_unit.strip().lower() not in _IRI_UNITS:
        raise InputError(f"unknown iri_unit {iri_unit!r}; valid: {', '.join(_IRI_UNITS)}")
    fi = _IRI_UNITS[iri_unit.strip().lower()]
    text, label = _read_text(path)
    header, rows = _table(text, label, delimiter)
    ncol = len(rows[0][1])
    meta: dict[str, Any] = {"file": label, "iri_unit": iri_unit}
    lr: tuple[int, int] | None = None
    if columns is not None:
        missing = [k for k in ("start", "end", "iri") if k not in columns]
        if missing:
            raise InputError(f"columns must map start, end and iri; missing {', '.join(missing)}")
        extra = set(columns) - {"start", "end", "iri"}
        if extra:
            raise InputError(f"unknown column role(s) {sorted(extra)}; valid: start, end, iri")
        ci = {k: _column_index(columns[k], header, label, ncol) for k in ("start", "end", "iri")}
    elif header is None:
        if ncol != 3:
            raise InputError(
                f"{label!r} has no header and {ncol} columns; expected 3 (start, end, IRI) or pass columns=..."
            )
        ci = {"start": 0, "end": 1, "iri": 2}
    else:
        ci = {k: _auto_column(header, k) for k in ("start", "end", "iri")}
        if ci["iri"] is None:
            low = [h.lower() for h in header]
            left = next((i for i, h in enumerate(low) if "iri" in h and "left" in h), None)
            right = next((i for i, h in enumerate(low) if "iri" in h and "right" in h), None)
            if left is not None and right is not None:
                lr = (left, right)
                ci["iri"] = left
                meta["iri_from"] = f"mean of {header[left]!r} and {header[right]!r}"
        missing = [k for k, v in ci.items() if v is None]
        if missing:
            raise InputError(
                f"{label!r}: cannot find the {', '.join(missing)} column(s) in the header ({', '.join(header)}); "
                f"pass columns={{'start': ..., 'end': ..., 'iri': ...}}"
            )
    names = [header[ci[k]] if header else str(ci[k]) for k in ("start", "end", "iri")]
    meta["columns"] = dict(zip(("start", "end", "iri"), names, strict=False))
    cols = [ci["start"], ci["end"], ci["iri"]] + ([lr[1]] if lr else [])
    vals = _floats(rows, cols, label, ncol, ("start", "end", "IRI") + (("IRI right",) if lr else ()))
    a, b, r = vals[0], vals[1], vals[2]
    if lr:
        r = 0.5 * (vals[2] + vals[3])
    du = distance_unit
    if du is None and header is not None:
        u1, u2 = _unit_from_header(names[0]), _unit_from_header(names[1])
        du = u1 if u1 == u2 else None
        if u1 != u2:
            raise InputError(f"{label!r}: start and end headers suggest different units ({u1}, {u2}); pass "
                             f"distance_unit")
    fd = _length_factor(du, "distance")
    meta["distance_unit"] = du or "m (assumed)"
    # row-level checks with line numbers before the table's own checks
    for k in range(a.size):
        if not b[k] > a[k]:
            raise InputError(f"{label!r} line {rows[k][0]}: end {b[k]:g} is not after start {a[k]:g}")
        if r[k] < 0:
            raise InputError(f"{label!r} line {rows[k][0]}: IRI {r[k]:g} is negative")
    return IriTable(start=a * fd, end=b * fd, iri=r * fi, name=name or Path(label).stem, source=f"file {label}",
                    meta=meta)


def write_iri_table(table: IriTable, path: str | os.PathLike) -> Path:
    """Write an IRI table as CSV ``start_m,end_m,iri_m_per_km`` (atomic).

    Parameters
    ----------
    table : IriTable
        The table [-].
    path : str or os.PathLike
        Output file [-].

    Returns
    -------
    pathlib.Path
    """
    if not isinstance(table, IriTable):
        raise InputError(f"table must be an IriTable, got {type(table).__name__}")
    buf = io.StringIO()
    buf.write(f"# {table.name}\n")
    if table.source:
        buf.write(f"# source: {table.source}\n")
    buf.write("start_m,end_m,iri_m_per_km\n")
    for a, b, r in zip(table.start, table.end, table.iri, strict=False):
        buf.write(f"{a:.3f},{b:.3f},{r:.4f}\n")
    return _atomic_write(path, buf.getvalue())


# --------------------------------------------------------------------------------------------------------------
# bundled data
# --------------------------------------------------------------------------------------------------------------


def _data_path(rel: str):
    return resources.files("magspring").joinpath("data", *rel.split("/"))


def load_sorel_profile(*, raw: bool = False) -> RoadProfile:
    """The bundled 544 m profile ``profile_1.txt`` of github.com/michalsorel/iri (MIT, (c) 2023 M. Sorel, F. Sroubek).

    Published with Sroubek, Sorel & Zak, "Precise International Roughness Index Calculation", Int. J. Pavement
    Res. Technol. (2021), doi:10.1007/s42947-021-00097-z. 0.25 m spacing, stations 478-1022 m, absolute
    elevations about 583 m; where and how it was measured is not stated (likely surveyed).

    Parameters
    ----------
    raw : bool, optional
        False (default): stations shifted to start at 0 m and the mean elevation removed (both offsets in
        ``meta``) [-]. True: the file's stations and absolute elevations.

    Returns
    -------
    RoadProfile
    """
    ref = _data_path(BUNDLED_ROADS["sorel-profile-1"])
    with resources.as_file(ref) as p:
        prof = read_profile(p, elevation_unit="m", name="sorel-profile-1")
    src = ("michalsorel/iri profile_1.txt (MIT, Copyright (c) 2023 Michal Sorel, Filip Sroubek); bundled in "
           "magspring/data/roads/sorel-iri-profile with its licence and provenance")
    meta = dict(prof.meta)
    meta["file"] = "magspring/data/" + BUNDLED_ROADS["sorel-profile-1"]
    if raw:
        return RoadProfile(distance=prof.distance, elevation=prof.elevation, name=prof.name, source=src, meta=meta)
    off = float(np.mean(prof.elevation))
    meta.update(station_offset_m=prof.start, elevation_offset_m=off)
    return RoadProfile(distance=prof.distance - prof.start, elevation=prof.elevation - off, name=prof.name,
                       source=src, meta=meta)


def load_brisbane_like_table() -> IriTable:
    """The bundled **synthetic** "Brisbane-like" IRI series (100 x 100 m; NOT the paper's data).

    Made by :func:`_brisbane_like_iri` (seed 20240308) to match only the statistics the paper states for its
    Queensland road (section 3.3, Fig. 8): length-weighted mean 2.79 m/km and two isolated spikes of 19.95 and
    13.45 m/km. Assumed (not from the paper): 100 m segments, a 10 km road, a log-normal background with
    coefficient of variation 0.3, spikes in segments 31 and 72.

    Returns
    -------
    IriTable
    """
    ref = _data_path(BUNDLED_ROADS["brisbane-like"])
    with resources.as_file(ref) as p:
        t = read_iri_table(p, name="brisbane-like (SYNTHETIC)")
    meta = dict(t.meta)
    meta["synthetic"] = True
    meta["file"] = "magspring/data/" + BUNDLED_ROADS["brisbane-like"]
    return IriTable(start=t.start, end=t.end, iri=t.iri, name=t.name, meta=meta,
                    source="SYNTHETIC: magspring.io.roads._brisbane_like_iri(seed=20240308); statistics from the "
                           "paper's section 3.3 text, not its data")


def _brisbane_like_iri(seed: int = 20240308, *, n: int = 100, segment: float = 100.0, mean: float = 2.79,
                       spikes: Sequence[tuple[int, float]] = ((31, 19.95), (72, 13.45)),
                       cv: float = 0.3) -> IriTable:
    """Recipe of the bundled synthetic table: log-normal background, rounded to 0.01 m/km, exact mean.

    Parameters
    ----------
    seed : int
        Random seed.
    n : int
        Number of segments [-].
    segment : float
        Segment length [m].
    mean : float
        Target length-weighted mean IRI including the spikes [m/km].
    spikes : sequence of (int, float)
        (segment index, IRI [m/km]) of the isolated spikes.
    cv : float
        Coefficient of variation of the background [-].

    Returns
    -------
    IriTable
    """
    if isinstance(n, bool) or not isinstance(n, int) or n <= len(spikes):
        raise InputError(f"n must be an integer > the number of spikes ({len(spikes)}), got {n!r}")
    rng = np.random.default_rng(seed)
    sig = math.sqrt(math.log(1 + cv * cv))
    bg = rng.lognormal(-0.5 * sig * sig, sig, n)
    idx = [i for i, _ in spikes]
    mask = np.ones(n, bool)
    mask[idx] = False
    target_bg = (mean * n - sum(v for _, v in spikes)) / (n - len(spikes))
    vals = np.zeros(n)
    vals[mask] = np.round(bg[mask] / bg[mask].mean() * target_bg, 2)
    for i, v in spikes:
        vals[i] = v
    # fix the rounding residual in 0.01 steps on the background values closest to the background median
    resid = round((mean * n - vals.sum()) * 100)
    order = np.argsort(np.abs(vals - np.median(vals[mask])))
    order = [i for i in order if mask[i]]
    step = 0.01 if resid > 0 else -0.01
    for k in range(abs(resid)):
        vals[order[k % len(order)]] += step
    vals = np.round(vals, 2)
    start = segment * np.arange(n)
    return IriTable(start=start, end=start + segment, iri=vals, name="brisbane-like (SYNTHETIC)",
                    source=f"synthetic, seed {seed}", meta={"synthetic": True})
