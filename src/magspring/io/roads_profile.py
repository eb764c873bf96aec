"""Road profiles as CSV/TXT text: read two columns (station, elevation) with unit checks, write them back.

A profile file has a station and an elevation column, comma, semicolon, tab or whitespace separated, with ``#`` or
``%`` comment lines and an optional header; :func:`read_profile` refuses elevations that look like millimetres read
as metres, and :func:`write_profile` writes ``distance_m,elevation_m`` atomically.
"""

from __future__ import annotations

import io
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from magspring._text import quote
from magspring._validate import check_positive
from magspring.errors import InputError
from magspring.excitation.profile import RoadProfile
from magspring.io.roads_text import (
    _atomic_write,
    _column_index,
    _floats,
    _length_factor,
    _ql,
    _read_text,
    _table,
    _unit_from_header,
)

__all__ = ["read_profile", "write_profile"]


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
