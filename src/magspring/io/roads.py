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

:func:`bundled_roads` lists them by short name ('sorel', 'brisbane-like') with their files and descriptions;
:func:`resolve_road` turns a road argument (an existing path, or a bundled name) into a file, and
:func:`road_file_kind` says whether a file is a profile, an IRI table or OpenCRG.

Text files are decoded from their byte-order mark (UTF-8, UTF-16, UTF-32), as UTF-16 without a mark when every other
byte is NUL, else as UTF-8, else Latin-1; user input quoted in messages is capped (:func:`magspring._text.quote`).
"""

from __future__ import annotations

import codecs
import csv
import io
import math
import os
import re
from collections.abc import Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from magspring._text import quote
from magspring._validate import check_positive
from magspring.errors import InputError
from magspring.excitation.iri import IriTable
from magspring.excitation.roads import RoadProfile
from magspring.units import UNITS

__all__ = [
    "BUNDLED_ROADS",
    "IRI_UNITS",
    "BundledRoad",
    "bundled_roads",
    "load_brisbane_like_table",
    "load_sorel_profile",
    "read_iri_table",
    "read_opencrg",
    "read_profile",
    "resolve_road",
    "road_file_kind",
    "write_iri_table",
    "write_profile",
]

_LENGTH = UNITS["length"]
IRI_UNITS: dict[str, float] = {"m/km": 1.0, "mm/m": 1.0, "in/mi": 0.0254 / 1.609344, "cm/km": 0.01}
"""IRI units accepted by :func:`read_iri_table` -> factor to m/km (1 in/mi = 0.0254/1.609344 = 0.015783 m/km)."""
_IRI_UNITS = IRI_UNITS
_IRI_ALIASES = {"in/mile": "in/mi", "inch/mile": "in/mi", "in_per_mi": "in/mi", "m_per_km": "m/km",
                "mm_per_m": "mm/m", "cm_per_km": "cm/km"}
_IRI_MAX_M_PER_KM = 30.0
"""Largest plausible median IRI in m/km [m/km]: even very rough unpaved roads stay below about 25 m/km (the paper's
Table 2 ends at 20 m/km); a higher median means another unit (in/mi values are 63.36 times the m/km values)."""
_LABEL = 200  # characters of a file name kept in messages
_NUM = re.compile(r"^[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$")

BUNDLED_ROADS: dict[str, str] = {
    "sorel-profile-1": "roads/sorel-iri-profile/profile_1.txt",
    "brisbane-like": "roads/brisbane-like/brisbane_like_iri.csv",
}
"""Bundled road data sets (name -> path inside ``magspring/data``)."""


# --------------------------------------------------------------------------------------------------------------
# text parsing
# --------------------------------------------------------------------------------------------------------------


def _ql(label: str) -> str:
    """A file name for a message (quoted, capped)."""
    return quote(label, _LABEL)


# byte-order marks, longest first (the UTF-32-LE mark starts with the UTF-16-LE one)
_BOMS = (
    (codecs.BOM_UTF32_LE, "utf-32-le", "UTF-32 (little-endian)"),
    (codecs.BOM_UTF32_BE, "utf-32-be", "UTF-32 (big-endian)"),
    (codecs.BOM_UTF8, "utf-8", "UTF-8 with byte-order mark"),
    (codecs.BOM_UTF16_LE, "utf-16-le", "UTF-16 (little-endian)"),
    (codecs.BOM_UTF16_BE, "utf-16-be", "UTF-16 (big-endian)"),
)


def _decode(raw: bytes, label: str, encoding: str | None) -> tuple[str, str]:
    """Text of a file and the encoding used: the given one, else a byte-order mark's, else UTF-16 without a mark
    (ASCII text with every other byte NUL), else UTF-8, else Latin-1 (Windows exports)."""
    if encoding is not None:
        if not isinstance(encoding, str):
            raise InputError(f"encoding must be a codec name such as 'utf-8' or 'utf-16', got {quote(encoding)}")
        try:
            codec = codecs.lookup(encoding).name
        except LookupError:
            raise InputError(
                f"unknown encoding {quote(encoding)}; give a Python codec name such as 'utf-8', 'utf-16' or "
                f"'latin-1'"
            ) from None
        tried, data, how = codec, raw, f"encoding={quote(encoding)}"
        if codec in ("utf-8", "utf-8-sig"):
            data = raw[3:] if raw.startswith(codecs.BOM_UTF8) else raw
    else:
        found = next(((bom, c, h) for bom, c, h in _BOMS if raw.startswith(bom)), None)
        if found is not None:
            bom, tried, how = found
            data = raw[len(bom):]
            how = f"{how}, from its byte-order mark"
        else:
            head = raw[:4096]
            if b"\x00" in head:
                # text in UTF-16 without a mark: NULs only in the high bytes, and most high bytes NUL (Latin text)
                even, odd = head[0::2], head[1::2]
                if len(head) >= 4 and 0 not in even and odd.count(0) > 0.5 * len(odd):
                    tried, how = "utf-16-le", "UTF-16 (little-endian) without byte-order mark"
                elif len(head) >= 4 and 0 not in odd and even.count(0) > 0.5 * len(even):
                    tried, how = "utf-16-be", "UTF-16 (big-endian) without byte-order mark"
                else:
                    i = head.index(0)
                    raise InputError(
                        f"{_ql(label)} looks like a binary file, not a CSV/TXT table (NUL byte at offset {i} and no "
                        f"UTF-16/UTF-32 byte-order mark); if it is text, save it as UTF-8 (or pass its encoding, "
                        f"e.g. encoding='utf-16'); for OpenCRG use read_opencrg"
                    )
                data = raw
            else:
                try:
                    return raw.decode("utf-8"), "utf-8"
                except UnicodeDecodeError:
                    return raw.decode("latin-1"), "latin-1 (not valid UTF-8)"
    try:
        return data.decode(tried), tried
    except UnicodeDecodeError as exc:
        raise InputError(
            f"{_ql(label)} cannot be decoded as {tried} ({how}): {exc.reason} at byte "
            f"{exc.start + len(raw) - len(data)}; save the file as UTF-8, or pass the right encoding (e.g. "
            f"encoding='utf-16' or 'latin-1')"
        ) from None


def _read_text(path: Any, encoding: str | None = None) -> tuple[str, str, str]:
    """Text, label (the path as given) and encoding used of a text file; refuses folders, missing and binary files."""
    if isinstance(path, (str, os.PathLike)):
        p = Path(path)
        if not p.exists():
            raise InputError(f"file not found: {_ql(str(p))}; check the path")
        if p.is_dir():
            raise InputError(f"{_ql(str(p))} is a folder, not a file")
        try:
            raw = p.read_bytes()
        except OSError as exc:
            raise InputError(f"cannot read {_ql(str(p))}: {exc.strerror}") from None
        label = str(p)
    else:
        raise InputError(f"path must be a file path (str or os.PathLike), got {type(path).__name__}")
    text, used = _decode(raw, label, encoding)
    return text, label, used


def _split(line: str, delim: str | None) -> list[str]:
    if delim is None:
        return line.split()
    if '"' not in line:  # no quoting: a plain split (the csv module also limits fields to 128 k characters)
        return [c.strip() for c in line.split(delim)]
    try:
        return [c.strip() for c in next(csv.reader([line], delimiter=delim))]
    except csv.Error as exc:
        raise InputError(f"cannot split the line {quote(line)} at {delim!r}: {exc}; fix the quoting") from None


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
        raise InputError(f"{_ql(label)} is empty (no data rows); give a file with at least two rows of numbers")
    delim = delimiter if delimiter is not None else _sniff_delim([ln for _, ln in body])
    rows = []
    for i, ln in body:
        try:
            rows.append((i, _split(ln, delim)))
        except InputError as exc:
            raise InputError(f"{_ql(label)} line {i}: {exc}") from None
    header = None
    if not all(_is_number(c) for c in rows[0][1] if c != ""):
        header = [c.strip() for c in rows[0][1]]
        rows = rows[1:]
    if not rows:
        raise InputError(f"{_ql(label)} has a header but no data rows")
    return header, rows


def _column_index(spec: int | str, header: list[str] | None, label: str, ncol: int) -> int:
    if isinstance(spec, bool):
        raise InputError(f"column {quote(spec)} must be an index or a header name")
    if isinstance(spec, (int, np.integer)):
        if not 0 <= int(spec) < ncol:
            raise InputError(f"column index {spec} is out of range for {_ql(label)} ({ncol} columns)")
        return int(spec)
    if header is None:
        raise InputError(f"column {quote(spec)} given by name but {_ql(label)} has no header; give a 0-based index")
    if not isinstance(spec, str):
        raise InputError(f"column {quote(spec)} must be a 0-based index or a header name")
    low = [h.lower() for h in header]
    if spec.lower() not in low:
        raise InputError(f"column {quote(spec)} not in the header of {_ql(label)}: {_header_text(header)}")
    return low.index(spec.lower())


def _header_text(header: Sequence[str]) -> str:
    """A header for a message: its names joined, quoted and capped."""
    return quote(", ".join(header), 160)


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
                f"{_ql(label)} line {line}: expected {ncol_expected} columns, found {len(cells)} "
                f"({quote(' | '.join(cells))}); "
                f"fix the row (or pick two of several columns: columns=(station, elevation), CLI --columns "
                f"station,elevation)"
            )
        for k, c in enumerate(cols):
            if c >= len(cells):
                raise InputError(f"{_ql(label)} line {line}: missing column {c} ({names[k]}); every row needs it")
            cell = cells[c].strip()
            if not _is_number(cell):
                what = "empty" if cell == "" else quote(cell)
                if cell.lower() in ("nan", "inf", "-inf", "+inf", "infinity", "na", "null"):
                    raise InputError(
                        f"{_ql(label)} line {line}: {names[k]} is {quote(cell)} (missing/non-finite); fill or "
                        f"remove the row explicitly — magspring does not drop rows silently"
                    )
                raise InputError(f"{_ql(label)} line {line}: {names[k]} is {what}, not a number")
            out[k][r] = float(cell)
    return out


def _length_factor(unit: str | None, what: str) -> float:
    if unit is None:
        return 1.0
    u = str(unit).strip().lower()
    if u not in _LENGTH:
        raise InputError(f"unknown {what} unit {quote(unit)}; valid: {', '.join(_LENGTH)}")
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
    encoding: str | None = None,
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
    encoding : str, optional
        Text encoding [-]. Default: from a byte-order mark (UTF-8, UTF-16, UTF-32), else UTF-16 if the text has
        every other byte NUL, else UTF-8, else Latin-1. A file that cannot be decoded is refused naming the encoding
        tried.

    Returns
    -------
    RoadProfile
        ``meta`` records the file, the encoding, the units, the columns and any resampling.
    """
    text, label, enc = _read_text(path, encoding)
    header, rows = _table(text, label, delimiter)
    ncol = len(rows[0][1])
    if columns is None:
        if ncol != 2:
            raise InputError(
                f"{_ql(label)} line {rows[0][0]}: expected 2 columns (station, elevation), found {ncol}; pass "
                f"columns=(station, elevation) to choose two of them"
            )
        cols, expected = [0, 1], 2
    else:
        if len(columns) != 2:
            raise InputError(f"columns must name 2 columns (station, elevation), got {quote(columns)}")
        cols = [_column_index(c, header, label, ncol) for c in columns]
        expected = ncol
    st, el = _floats(rows, cols, label, expected, ("station", "elevation"))
    if st.size < 2:
        raise InputError(f"{_ql(label)} has {st.size} data row(s); a profile needs at least 2")
    hdr_unit = _unit_from_header(header[cols[1]]) if header is not None else None
    if elevation_unit is None:
        if hdr_unit is not None and hdr_unit != "m":
            raise InputError(
                f"{_ql(label)}: the elevation column header {quote(header[cols[1]])} says {hdr_unit!r}; confirm "
                f"the unit with elevation_unit={hdr_unit!r} (CLI: --unit {hdr_unit})"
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
                    f"{_ql(label)}: elevations look like millimetres, not metres (median |dz/dx| = {med:.3g} m/m over "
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
            f"{_ql(label)} line {rows[i + 1][0]}: station {st[i + 1]:g} {kind} the previous station {st[i]:g}; "
            f"stations must be strictly increasing ({bad.size} such row(s)): sort the file and remove duplicates"
        )
    prof = RoadProfile(
        distance=x,
        elevation=z,
        name=name or Path(label).stem,
        source=f"file {label}",
        meta={"file": label, "encoding": enc, "elevation_unit": unit_used, "station_unit": station_unit,
              "columns": [header[c] if header else c for c in cols], "rows": int(x.size)},
    )
    if resample is not None:
        prof = prof.resample(check_positive("resample", resample, "[m]"))
    return prof


def _atomic_write(path: str | os.PathLike, text: str) -> Path:
    p = Path(path)
    folder = p.parent if str(p.parent) else Path(".")
    if not folder.is_dir():
        raise InputError(f"folder {_ql(str(folder))} does not exist; create it first")
    from magspring.io.results import atomic_write_text  # temporary file + fsync + umask mode + os.replace

    return atomic_write_text(p, text)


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
        Lateral position of the track [m] from the reference line (0: centre; negative: right of it), a real
        number such as ``v=0.0`` or ``v=-0.8`` (not a name such as 'left').
    name : str, optional
        Label [-].

    Returns
    -------
    RoadProfile
        Stations u [m] along the reference line, absolute elevation [m] (reference line + grid). NaN cells on the
        track are refused (crop the file or choose another v).
    """
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise InputError(
            f"v must be the lateral offset of the wheel track from the reference line, a number in metres "
            f"(e.g. v=0.0 for the centre or v=-0.8), got {quote(v)} ({type(v).__name__})"
        )
    vv = float(v)
    if not math.isfinite(vv):
        raise InputError(f"v must be a finite lateral offset in metres (e.g. v=0.0 or v=-0.8), got {quote(v)}")
    try:
        import pyopencrg
    except ImportError:
        raise InputError(
            "reading OpenCRG files needs the optional package pyopencrg: pip install pyopencrg"
        ) from None
    p = Path(path)
    if not p.is_file():
        raise InputError(f"file not found: {_ql(str(p))}")
    try:
        road = pyopencrg.read(str(p))
    except Exception as exc:  # pyopencrg raises its own types
        raise InputError(f"cannot read OpenCRG file {_ql(str(p))}: {quote(str(exc), 300)}") from None
    if not (road.v_min <= vv <= road.v_max):
        raise InputError(f"v = {vv:g} m is outside the road's lateral range [{road.v_min:g}, {road.v_max:g}] m")
    u, z = road.long_section(v=vv, absolute=True)
    u, z = np.asarray(u, dtype=float), np.asarray(z, dtype=float)
    nan = np.flatnonzero(~np.isfinite(z))
    if nan.size:
        raise InputError(
            f"OpenCRG track v = {vv:g} m of {_ql(str(p))} has {nan.size} undefined (NaN) points (first at u = "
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
            "avg_iri", "iri_mri", "mri", "roughness_iri", "iri_value", "iri_in/mi", "iri_in_per_mi",
            "iri_in_per_mile", "iri_inch_per_mile", "iri_inches_per_mile", "iri_mm/m", "iri_cm/km", "iri_cm_per_km"),
}


def _iri_unit_from_header(name: str) -> str | None:
    """IRI unit named by a header such as 'IRI (in/mi)', 'iri_inches_per_mile', 'iri_m_per_km' (None: no unit)."""
    s = _normal_header(name)
    if re.search(r"(?:^|_)in(?:ch|ches)?(?:/|_per_|_)mi(?:le)?s?$", s):
        return "in/mi"
    if re.search(r"(?:^|_)mm(?:/|_per_)m$", s):
        return "mm/m"
    if re.search(r"(?:^|_)cm(?:/|_per_)km$", s):
        return "cm/km"
    if re.search(r"(?:^|_)m(?:/|_per_)km$", s):
        return "m/km"
    return None


def _iri_unit(iri_unit: Any) -> str | None:
    if iri_unit is None:
        return None
    u = iri_unit.strip().lower() if isinstance(iri_unit, str) else None
    u = _IRI_ALIASES.get(u, u)
    if u not in _IRI_UNITS:
        raise InputError(
            f"unknown iri_unit {quote(iri_unit)}; valid: {', '.join(_IRI_UNITS)} (e.g. iri_unit='in/mi', CLI "
            f"--iri-unit in/mi)"
        )
    return u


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
    iri_unit: str | None = None,
    delimiter: str | None = None,
    name: str | None = None,
    encoding: str | None = None,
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
    iri_unit : {'m/km', 'mm/m', 'in/mi', 'cm/km'}, optional
        Unit of the IRI column [-]: 'm/km' (= 'mm/m'), 'in/mi' (1 in/mi = 0.0254/1.609344 = 0.015783 m/km;
        63.36 in/mi = 1 m/km) or 'cm/km'. If omitted, m/km is assumed **unless** the IRI header names another unit
        (e.g. ``IRI (in/mi)``) or the values are impossible in m/km (median above 30 m/km; typical in/mi values are
        60-300): then the read is refused and you must say ``iri_unit='in/mi'`` (CLI: ``--iri-unit in/mi``) or
        ``iri_unit='m/km'``.
    delimiter : str, optional
        Column delimiter; default detected [-].
    name : str, optional
        Table label [-].
    encoding : str, optional
        Text encoding [-]; default detected as in :func:`read_profile` (byte-order mark, UTF-16, UTF-8, Latin-1).

    Returns
    -------
    IriTable
        IRI in m/km; ``meta['iri_unit']`` records the unit read (``'m/km (assumed)'`` when not given).
    """
    unit_given = _iri_unit(iri_unit)
    fi = _IRI_UNITS[unit_given] if unit_given is not None else 1.0
    text, label, enc = _read_text(path, encoding)
    header, rows = _table(text, label, delimiter)
    ncol = len(rows[0][1])
    meta: dict[str, Any] = {"file": label, "encoding": enc,
                            "iri_unit": unit_given if unit_given is not None else "m/km (assumed)"}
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
                f"{_ql(label)} has no header and {ncol} columns; expected 3 (start, end, IRI) or pass columns=..."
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
                meta["iri_from"] = f"mean of {quote(header[left])} and {quote(header[right])}"
        missing = [k for k, v in ci.items() if v is None]
        if missing:
            raise InputError(
                f"{_ql(label)}: cannot find the {', '.join(missing)} column(s) in the header ({_header_text(header)}); "
                f"pass columns={{'start': ..., 'end': ..., 'iri': ...}}"
            )
    names = [header[ci[k]] if header else str(ci[k]) for k in ("start", "end", "iri")]
    meta["columns"] = dict(zip(("start", "end", "iri"), names, strict=False))
    cols = [ci["start"], ci["end"], ci["iri"]] + ([lr[1]] if lr else [])
    vals = _floats(rows, cols, label, ncol, ("start", "end", "IRI") + (("IRI right",) if lr else ()))
    a, b, r = vals[0], vals[1], vals[2]
    if lr:
        r = 0.5 * (vals[2] + vals[3])
    if unit_given is None:
        hdr = [_iri_unit_from_header(header[i]) for i in (cols[2:] if lr else [ci["iri"]])] if header else []
        hu = next((u for u in hdr if u is not None and _IRI_UNITS[u] != 1.0), None)
        if hu is not None:
            raise InputError(
                f"{_ql(label)}: the IRI column header {quote(header[ci['iri']])} says {hu!r}; confirm the unit with "
                f"iri_unit={hu!r} (CLI: --iri-unit {hu}), or iri_unit='m/km' if the values are m/km"
            )
        med = float(np.median(r)) if r.size else 0.0
        if med > _IRI_MAX_M_PER_KM:
            raise InputError(
                f"{_ql(label)}: IRI values look like in/mi, not m/km (median {med:.4g}, range {float(r.min()):.4g}-"
                f"{float(r.max()):.4g}; a road's IRI in m/km stays below about {_IRI_MAX_M_PER_KM:g} even unpaved, and "
                f"1 in/mi = 0.015783 m/km); pass iri_unit='in/mi' (CLI: --iri-unit in/mi), or iri_unit='m/km' if "
                f"they really are m/km"
            )
    du = distance_unit
    if du is None and header is not None:
        u1, u2 = _unit_from_header(names[0]), _unit_from_header(names[1])
        du = u1 if u1 == u2 else None
        if u1 != u2:
            raise InputError(f"{_ql(label)}: start and end headers suggest different units ({u1}, {u2}); pass "
                             f"distance_unit")
    fd = _length_factor(du, "distance")
    meta["distance_unit"] = du or "m (assumed)"
    # row-level checks with line numbers before the table's own checks
    for k in range(a.size):
        if not b[k] > a[k]:
            raise InputError(f"{_ql(label)} line {rows[k][0]}: end {b[k]:g} is not after start {a[k]:g}")
        if r[k] < 0:
            raise InputError(f"{_ql(label)} line {rows[k][0]}: IRI {r[k]:g} is negative")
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


class BundledRoad(NamedTuple):
    """A bundled road data file: where it is and what it is.

    Parameters
    ----------
    path : pathlib.Path
        The data file inside ``magspring/data/roads/<folder>`` [-].
    description : str
        One line: what the data are, their kind (profile or IRI table) and provenance [-].
    """

    path: Path
    description: str


# short name -> (folder, data file, description); folders not listed here are found too (see bundled_roads)
_BUNDLED = {
    "sorel": ("sorel-iri-profile", "profile_1.txt",
              "longitudinal profile, 544 m at 0.25 m (github.com/michalsorel/iri, MIT; likely measured)"),
    "brisbane-like": ("brisbane-like", "brisbane_like_iri.csv",
                      "SYNTHETIC per-100 m IRI table, 10 km, mean 2.79 m/km (not the paper's data)"),
}
_NOT_DATA = ("license", "licence", "provenance", "readme", "notice", "copying")


def _roads_folder() -> Path:
    return Path(str(resources.files("magspring").joinpath("data", "roads")))


def bundled_roads() -> dict[str, BundledRoad]:
    """The road data bundled with magspring, by short name: ``{'sorel': BundledRoad(path, description), ...}``.

    Every folder of ``magspring/data/roads`` is listed: the known ones under their short names ('sorel',
    'brisbane-like'), any other under its folder name. :func:`resolve_road` accepts the short name, the folder name
    (e.g. 'sorel-iri-profile') and the names of :data:`BUNDLED_ROADS` (e.g. 'sorel-profile-1').

    Returns
    -------
    dict of str to BundledRoad
        Name -> (path of the data file, one-line description).
    """
    root = _roads_folder()
    out: dict[str, BundledRoad] = {}
    known = {folder: (short, fname, desc) for short, (folder, fname, desc) in _BUNDLED.items()}
    for folder in sorted(d for d in root.iterdir() if d.is_dir() and not d.name.startswith((".", "_"))):
        if folder.name in known:
            short, fname, desc = known[folder.name]
            if (folder / fname).is_file():
                out[short] = BundledRoad(folder / fname, desc)
                continue
        files = sorted(f for f in folder.iterdir() if f.is_file() and not f.name.startswith(".")
                       and not f.stem.lower().startswith(_NOT_DATA) and f.suffix.lower() in (".csv", ".txt", ".crg"))
        if files:
            prov = folder / "PROVENANCE.md"
            desc = "bundled road data"
            if prov.is_file():
                first = prov.read_text(encoding="utf-8").splitlines()[:1]
                desc = first[0].lstrip("# ").strip() if first else desc
            out[folder.name] = BundledRoad(files[0], desc)
    return out


def _bundled_names(roads: Mapping[str, BundledRoad]) -> dict[str, str]:
    """Every accepted name (lower case) -> short name."""
    names = {k.lower(): k for k in roads}
    for short, (folder, _f, _d) in _BUNDLED.items():
        if short in roads:
            names.setdefault(folder.lower(), short)
    for legacy, rel in BUNDLED_ROADS.items():
        folder = rel.split("/")[1]
        short = next((k for k, (fo, _f, _d) in _BUNDLED.items() if fo == folder), None)
        if short in roads:
            names.setdefault(legacy.lower(), short)
    return names


def resolve_road(name_or_path: str | os.PathLike) -> Path:
    """The file meant by a road argument: an existing path unchanged, else a bundled road's data file.

    Parameters
    ----------
    name_or_path : str or os.PathLike
        A path to a profile / IRI table / OpenCRG file, or a bundled road name (see :func:`bundled_roads`:
        'sorel', 'brisbane-like', or a folder name such as 'sorel-iri-profile'; case-insensitive) [-]. An existing
        file or folder of that name wins over a bundled name.

    Returns
    -------
    pathlib.Path
        ``Path(name_or_path)`` if it exists, else the bundled data file.

    Raises
    ------
    InputError
        If it is neither an existing path nor a bundled name; the message lists the bundled names.
    """
    if not isinstance(name_or_path, (str, os.PathLike)) or isinstance(name_or_path, bytes):
        raise InputError(
            f"a road must be a file path or a bundled road name (str), got {type(name_or_path).__name__}"
        )
    p = Path(name_or_path)
    if str(name_or_path).strip() == "":
        raise InputError("the road name/path is empty; give a file path or a bundled road name such as 'sorel'")
    if p.exists():
        return p
    roads = bundled_roads()
    key = str(name_or_path).strip().lower()
    short = _bundled_names(roads).get(key)
    if short is not None:
        return roads[short].path
    listing = "; ".join(f"{k} ({v.description})" for k, v in roads.items())
    raise InputError(
        f"file not found: {_ql(str(p))}, and it is not the name of a bundled road; check the path, or use a bundled "
        f"road: {listing}"
    )


def road_file_kind(path: str | os.PathLike) -> str:
    """What a road file holds, from its name and header: 'opencrg', 'iri_table' or 'profile'.

    ``.crg`` files are OpenCRG; a CSV/TXT file whose header names an IRI column (as :func:`read_iri_table` finds
    it, or left/right IRI columns) is an IRI table; anything else is read as a profile (and its reader refuses it
    if it is not one).

    Parameters
    ----------
    path : str or os.PathLike
        The file [-].

    Returns
    -------
    str
        'opencrg', 'iri_table' or 'profile'.
    """
    if str(path).lower().endswith(".crg"):
        return "opencrg"
    text, _label, _enc = _read_text(path)
    body = []
    for ln in text.splitlines():
        t = ln.strip()
        if t and not t.startswith(("#", "%")):
            body.append(t)
            if len(body) >= 20:
                break
    if not body:
        return "profile"
    first = _split(body[0], _sniff_delim(body))
    if all(_is_number(c) for c in first if c != ""):
        return "profile"
    header = [c.strip() for c in first]
    if _auto_column(header, "iri") is not None:
        return "iri_table"
    low = [h.lower() for h in header]
    if any("iri" in h and "left" in h for h in low) and any("iri" in h and "right" in h for h in low):
        return "iri_table"
    return "profile"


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
