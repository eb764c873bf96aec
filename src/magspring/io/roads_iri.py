"""Per-segment IRI tables as CSV/TXT: read (start, end, IRI) with column and unit detection, write them back.

The header is matched against common survey names (:func:`read_iri_table`); IRI units are m/km (= mm/m), in/mi or
cm/km (:data:`IRI_UNITS`), and a table whose values are impossible in m/km is refused until its unit is given.
"""

from __future__ import annotations

import io
import os
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from magspring._text import quote
from magspring.errors import InputError
from magspring.excitation.iri import IriTable
from magspring.io.roads_text import (
    _atomic_write,
    _column_index,
    _floats,
    _header_text,
    _length_factor,
    _ql,
    _read_text,
    _table,
    _unit_from_header,
)

__all__ = ["IRI_UNITS", "read_iri_table", "write_iri_table"]

IRI_UNITS: dict[str, float] = {"m/km": 1.0, "mm/m": 1.0, "in/mi": 0.0254 / 1.609344, "cm/km": 0.01}
"""IRI units accepted by :func:`read_iri_table` -> factor to m/km (1 in/mi = 0.0254/1.609344 = 0.015783 m/km)."""
_IRI_UNITS = IRI_UNITS
_IRI_ALIASES = {"in/mile": "in/mi", "inch/mile": "in/mi", "in_per_mi": "in/mi", "m_per_km": "m/km",
                "mm_per_m": "mm/m", "cm_per_km": "cm/km"}
_IRI_MAX_M_PER_KM = 30.0
"""Largest plausible median IRI in m/km [m/km]: even very rough unpaved roads stay below about 25 m/km (the paper's
Table 2 ends at 20 m/km); a higher median means another unit (in/mi values are 63.36 times the m/km values)."""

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
