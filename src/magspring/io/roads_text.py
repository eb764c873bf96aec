"""Text decoding and table parsing shared by the CSV/TXT road readers, and their atomic writes.

Text files are decoded from their byte-order mark (UTF-8, UTF-16, UTF-32), as UTF-16 without a mark when every other
byte is NUL, else as UTF-8, else Latin-1; user input quoted in messages is capped (:func:`magspring._text.quote`).
Files are parsed as text (never evaluated); writers are atomic (temporary file in the same folder, then
``os.replace``).
"""

from __future__ import annotations

import codecs
import csv
import os
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from magspring._text import quote
from magspring.errors import InputError
from magspring.units import UNITS

_LENGTH = UNITS["length"]
_LABEL = 200  # characters of a file name kept in messages
_NUM = re.compile(r"^[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$")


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


def _atomic_write(path: str | os.PathLike, text: str) -> Path:
    p = Path(path)
    folder = p.parent if str(p.parent) else Path(".")
    if not folder.is_dir():
        raise InputError(f"folder {_ql(str(folder))} does not exist; create it first")
    from magspring.io.results import atomic_write_text  # temporary file + fsync + umask mode + os.replace

    return atomic_write_text(p, text)
