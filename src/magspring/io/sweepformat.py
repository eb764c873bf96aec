"""The on-disk format of a sweep folder: file names, SHA-256 checksums, and reading and writing manifests and chunks.

Chunk pieces are NetCDF-3 (64-bit offset; :mod:`scipy.io.netcdf_file` writes and reads them, xarray opens them
with its ``scipy`` engine): on this class of machine a small piece takes ~1 ms to write against ~50 ms for
HDF5-based NetCDF-4 through xarray, which matters for sweeps of thousands of chunks. Strings are UTF-8 character
arrays (``_Encoding = "utf-8"``). Point
indices are stored as 32-bit integers (NetCDF-3 has no 64-bit type), so a sweep holds at most 2**31 - 1 points.

The folder's layout and the rules of its use are those of :mod:`magspring.io.sweepstore`.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import os
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from magspring.errors import InputError
from magspring.io.results import atomic_write

__all__ = [
    "CHUNKS_DIR",
    "FORMAT",
    "FORMAT_VERSION",
    "LOCK",
    "MANIFEST",
    "MAX_POINTS",
    "PLOTS_DIR",
    "RESULT",
    "chunk_name",
    "content_sha256",
    "file_sha256",
    "read_chunk",
    "read_manifest",
    "write_chunk_file",
]

FORMAT = "magspring-sweep"
"""``format`` field of a sweep manifest."""

FORMAT_VERSION = 1
"""Version of the folder layout."""

MANIFEST = "manifest.json"
RESULT = "result.nc"
LOCK = "sweep.lock"
CHUNKS_DIR = "chunks"
PLOTS_DIR = "plots"

MAX_POINTS = 2**31 - 1
"""Largest number of points a store holds (NetCDF-3 int32 point indices)."""

_CHUNK_RE = re.compile(r"^chunk-(\d{6,})\.nc$")
# temporary files of magspring.io.results.atomic_write: ".<name>.<random>.tmp<suffix>"
_TEMP_RE = re.compile(r"^\.(?P<base>[^/]+?)\.[A-Za-z0-9_]+\.tmp(\.[A-Za-z0-9]+)?$")
_MANIFEST_KEYS = ("format", "format_version", "magspring_version", "spec_hash", "n_points", "n_chunks", "status")


def file_sha256(path: str | os.PathLike) -> str:
    """SHA-256 of a file's bytes, as hex.

    Parameters
    ----------
    path : str or os.PathLike
        The file [-].

    Returns
    -------
    str
        64 hex digits.
    """
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def content_sha256(rec: Mapping[str, Any]) -> str:
    """SHA-256 of a chunk record's content (chunk id, spec hash, point indices, every variable), as hex.

    The digest is taken over the values as :func:`read_chunk` returns them (int64 indices, float64 metrics,
    strings without trailing NUL), so it is the same before writing and after reading back a sound piece.

    Parameters
    ----------
    rec : mapping
        A chunk record: ``chunk_id``, ``spec_hash``, ``points``, ``floats``, ``strings`` [-].

    Returns
    -------
    str
        64 hex digits.
    """
    h = hashlib.sha256()
    h.update(f"chunk {int(rec['chunk_id'])} spec {rec['spec_hash']}\n".encode())
    h.update(np.ascontiguousarray(np.asarray(rec["points"], dtype="<i8")).tobytes())
    for k in sorted(rec["floats"]):
        h.update(f"\nf {k}\n".encode())
        h.update(np.ascontiguousarray(np.asarray(rec["floats"][k], dtype="<f8")).tobytes())
    for k in sorted(rec["strings"]):
        h.update(f"\ns {k}\n".encode())
        vals = [str(v).rstrip("\x00") for v in np.asarray(rec["strings"][k], dtype=str).tolist()]
        h.update(json.dumps(vals, ensure_ascii=False).encode("utf-8"))
    return h.hexdigest()


def chunk_name(chunk_id: int) -> str:
    """File name of a chunk piece: ``chunk-000123.nc``.

    Parameters
    ----------
    chunk_id : int
        Chunk id [-].

    Returns
    -------
    str
    """
    return f"chunk-{int(chunk_id):06d}.nc"


def _now() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


def read_manifest(path: str | os.PathLike) -> dict[str, Any]:
    """Read and check a sweep manifest.

    Parameters
    ----------
    path : str or os.PathLike
        The sweep folder or its ``manifest.json`` [-].

    Returns
    -------
    dict
        The manifest.

    Raises
    ------
    InputError
        If the file is missing, not JSON, or not a magspring sweep manifest.
    """
    p = Path(path)
    if p.is_dir():
        p = p / MANIFEST
    if not p.is_file():
        raise InputError(f"{str(p)!r} does not exist: {str(p.parent)!r} is not a magspring sweep folder")
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputError(f"the sweep manifest {str(p)!r} is corrupted ({type(exc).__name__}: {exc}); it was not "
                         f"written by magspring or was damaged - restore it, or start over with --overwrite "
                         f"(which clears the folder's sweep files)") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise InputError(f"{str(p)!r} is not a magspring sweep manifest (no format = {FORMAT!r}); this folder "
                         f"belongs to something else - choose another output folder")
    missing = [k for k in _MANIFEST_KEYS if k not in data]
    if missing:
        raise InputError(f"the sweep manifest {str(p)!r} is corrupted: it lacks {', '.join(missing)}; start over "
                         f"with --overwrite")
    return data


def read_chunk(path: str | os.PathLike) -> dict[str, Any]:
    """Read one chunk piece into a chunk record.

    Parameters
    ----------
    path : str or os.PathLike
        A ``chunks/chunk-NNNNNN.nc`` file [-].

    Returns
    -------
    dict
        ``chunk_id``, ``spec_hash``, ``points`` (int64 array), ``floats`` and ``strings`` (name -> array),
        ``session``, ``wall_s`` and ``content_sha256`` (the digest recorded in the piece, ``""`` if none).

    Raises
    ------
    InputError
        If the file cannot be read as a chunk piece.
    """
    from scipy.io import netcdf_file

    p = Path(path)
    fix = "delete it to have it recomputed on --resume, or start over with --overwrite"
    try:
        with netcdf_file(p, "r", mmap=False) as f:
            attrs = {k: _text(v) for k, v in f._attributes.items()}
            floats: dict[str, np.ndarray] = {}
            strings: dict[str, np.ndarray] = {}
            points = np.asarray(f.variables["point"][:], dtype=np.int64)
            for name, var in f.variables.items():
                if name == "point":
                    continue
                data = var[:]
                if data.dtype.kind == "S":
                    n, width = data.shape
                    joined = np.ascontiguousarray(data).view(f"S{width}").reshape(n) if width else np.full(n, b"")
                    strings[name] = np.char.decode(joined, "utf-8").astype(str)
                else:
                    floats[name] = np.asarray(data, dtype=np.float64).copy()
    except Exception as exc:  # any reader failure means a damaged piece
        why = " ".join(str(exc).split())[:200]
        raise InputError(f"chunk piece {str(p)!r} is corrupted ({type(exc).__name__}: {why}); {fix}") from None
    try:
        return {"chunk_id": int(attrs["chunk_id"]), "spec_hash": str(attrs["spec_hash"]), "points": points,
                "floats": floats, "strings": strings, "session": str(attrs.get("session", "")),
                "wall_s": float(attrs.get("wall_s", np.nan)),
                "content_sha256": str(attrs.get("content_sha256", ""))}
    except (KeyError, ValueError, TypeError) as exc:
        raise InputError(f"chunk piece {str(p)!r} is corrupted (missing or bad {exc}); {fix}") from None


def _text(v: Any) -> Any:
    if isinstance(v, bytes):
        return v.decode("utf-8")
    if isinstance(v, np.ndarray) and v.size == 1:
        return v.item()
    return v


def write_chunk_file(path: str | os.PathLike, rec: Mapping[str, Any], units: Mapping[str, tuple[str, str]],
                     attrs: Mapping[str, Any]) -> Path:
    """Write a chunk record as a NetCDF-3 file, atomically (readable with xarray's ``scipy`` engine).

    Parameters
    ----------
    path : str or os.PathLike
        Destination ``.nc`` [-].
    rec : mapping
        Chunk record: ``points``, ``floats``, ``strings`` [-].
    units : mapping
        Variable name -> (units, long_name) [-].
    attrs : mapping
        Global attributes (str, int or float values) [-].

    Returns
    -------
    pathlib.Path
        The file written.
    """
    from scipy.io import netcdf_file

    pts = np.asarray(rec["points"], dtype=np.int64)
    n = len(pts)

    def write(tmp: Path) -> None:
        with netcdf_file(tmp, "w", version=2) as f:
            for k, v in attrs.items():
                setattr(f, k, v)
            f.createDimension("point", n)
            v = f.createVariable("point", "i4", ("point",))
            v[:] = pts.astype(np.int32)
            v.long_name = "point index"
            for k, arr in rec["floats"].items():
                v = f.createVariable(k, "f8", ("point",))
                v[:] = np.asarray(arr, dtype=np.float64)
                u, ln = units.get(k, ("", k))
                v.units = u
                v.long_name = ln
            for k, arr in rec["strings"].items():
                b = np.char.encode(np.asarray(arr, dtype=str), "utf-8")
                width = max(1, b.dtype.itemsize)
                b = b.astype(f"S{width}")
                dim = f"{k}_strlen"
                f.createDimension(dim, width)
                v = f.createVariable(k, "S1", ("point", dim))
                v[:] = b.view("S1").reshape(n, width)
                v._Encoding = "utf-8"
                v.long_name = units.get(k, ("", k))[1]

    return atomic_write(path, write)
