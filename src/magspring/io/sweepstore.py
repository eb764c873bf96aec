"""The on-disk store of a sweep: a manifest, one NetCDF piece per finished chunk, the final dataset.

Layout of a sweep folder ``DIR``::

    DIR/manifest.json            what this folder holds: format, spec hash, magspring version, chunk layout,
                                 chunks done, status, sessions (written atomically, refreshed as chunks finish)
    DIR/chunks/chunk-000123.nc   one finished chunk: its point indices and per-point metrics (written atomically)
    DIR/result.nc                the assembled xarray.Dataset (NetCDF-4), written when every chunk is done
    DIR/sweep.lock               present while a sweep writes to the folder (pid, host and process start time of
                                 the writer; created complete and exclusively with a hard link)
    DIR/plots/*.png              maps drawn by ``magspring sweep --plot DIR``

Rules (DESIGN.md section 3, *Files*): every file is written to a temporary name in its own folder and moved into
place with :func:`os.replace`, so a killed sweep leaves only complete chunk pieces. The chunk pieces are the
truth: on resume every piece is read and checked (spec hash, chunk id, point indices, checksum) and only the missing
chunks are computed. A folder that holds something else (unknown files, another study, a damaged manifest or piece, a
different magspring version) is refused with an :class:`~magspring.errors.InputError` that says what was found
and what to do; nothing in it is overwritten. ``overwrite=True`` clears a sweep folder (manifest, chunks, result,
plots) but never deletes files magspring did not write.

A kill at any moment leaves a folder that ``resume=True`` completes: temporary files of interrupted atomic writes
are removed; a lock whose writer is gone (its pid is not running on this host, or runs a process started after the
lock was taken) is stale and removed, while the lock of a live sweep is refused; a folder killed before its first
manifest (only a lock, a temporary manifest, an empty ``chunks/``) is started afresh.

Checksums: the manifest records the SHA-256 of every finished piece (``chunk_sha256``, chunk id -> hex digest) and
every piece carries the SHA-256 of its own content (attribute ``content_sha256``), which covers the pieces
finished after the last (throttled) manifest refresh. On resume a readable piece whose bytes do not match is
damaged: it is reported (:class:`SweepStoreWarning` naming the piece) and recomputed, never used. Before
``result.nc`` is written every piece on disk is checked again and a damaged one is rewritten from the verified
data in memory.

Chunk pieces are NetCDF-3 (64-bit offset; :mod:`scipy.io.netcdf_file` writes and reads them, xarray opens them
with its ``scipy`` engine): on this class of machine a small piece takes ~1 ms to write against ~50 ms for
HDF5-based NetCDF-4 through xarray, which matters for sweeps of thousands of chunks. Strings are UTF-8 character
arrays (``_Encoding = "utf-8"``). Point
indices are stored as 32-bit integers (NetCDF-3 has no 64-bit type), so a sweep holds at most 2**31 - 1 points.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import os
import re
import shutil
import socket
import tempfile
import threading
import time
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from magspring.errors import InputError
from magspring.io.results import atomic_write, atomic_write_text, to_jsonable, write_dataset

__all__ = [
    "CHUNKS_DIR",
    "FORMAT",
    "LOCK",
    "MANIFEST",
    "PLOTS_DIR",
    "RESULT",
    "SweepStore",
    "SweepStoreWarning",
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
_THROTTLE_S = 1.0
_EMPTY_LOCK_GRACE_S = 10.0
# sweep folders locked by a live SweepStore of this process (a lock with our own pid that is not here is stale)
_HELD: set[str] = set()
_HELD_LOCK = threading.Lock()


class SweepStoreWarning(UserWarning):
    """A sweep folder held something that was repaired (a damaged chunk piece recomputed or rewritten)."""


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


def _pid_alive(pid: int) -> bool:
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    except OSError:
        return False
    return True


def _proc_start(pid: int) -> str | None:
    """Start time of a process (clock ticks since boot, from /proc; None where unavailable)."""
    try:
        with open(f"/proc/{int(pid)}/stat", "rb") as fh:
            stat = fh.read().decode("ascii", "replace")
        return stat.rsplit(")", 1)[1].split()[19]
    except (OSError, IndexError, ValueError):
        return None


class SweepStore:
    """A sweep folder opened for writing (use :meth:`open`).

    Parameters
    ----------
    path : pathlib.Path
        The folder [-].
    manifest : dict
        The manifest being maintained [-].
    chunks : sequence of numpy.ndarray
        Point indices of every chunk, by chunk id [-].
    units : mapping
        Variable name -> (units, long_name) for the chunk pieces [-].
    session : str
        Id of this writing session [-].
    """

    def __init__(self, path: Path, manifest: dict[str, Any], chunks: Sequence[np.ndarray],
                 units: Mapping[str, tuple[str, str]], session: str) -> None:
        self.path = path
        self.manifest = manifest
        self.chunks = chunks
        self.units = dict(units)
        self.session = session
        self.done: set[int] = set(int(c) for c in manifest.get("chunks_done", []))
        self.sha: dict[int, str] = {int(k): str(v) for k, v in (manifest.get("chunk_sha256") or {}).items()}
        self.damaged: list[int] = []
        self._computed = 0
        self._last_write = 0.0
        self._locked = False

    # -- opening ----------------------------------------------------------------------------------------------
    @classmethod
    def open(cls, path: str | os.PathLike, *, spec_hash: str, version: str, chunks: Sequence[np.ndarray],
             units: Mapping[str, tuple[str, str]], meta: Mapping[str, Any], session: str, resume: bool = False,
             overwrite: bool = False) -> tuple[SweepStore, dict[int, dict[str, Any]]]:
        """Open (or create) a sweep folder; return the store and the chunk records already finished.

        Parameters
        ----------
        path : str or os.PathLike
            The folder; created (with its parents) if missing [-].
        spec_hash : str
            Hash of the study specification [-].
        version : str
            magspring version of this run [-].
        chunks : sequence of numpy.ndarray
            Point indices of every chunk, by chunk id (the deterministic layout of the spec) [-].
        units : mapping
            Variable name -> (units, long_name) [-].
        meta : mapping
            Extra manifest fields (study name, the spec as data and TOML, executor...) [-].
        session : str
            Id of this session (recorded in each piece it writes) [-].
        resume : bool, optional
            Continue a sweep of the same spec in this folder (skip its finished chunks) [-].
        overwrite : bool, optional
            Clear an existing sweep folder first (never deletes files magspring did not write) [-].

        Returns
        -------
        (SweepStore, dict)
            The store (locked until :meth:`close`) and ``chunk_id -> record`` of the verified finished chunks
            (a damaged piece is left out, so that its chunk is recomputed, and named in a
            :class:`SweepStoreWarning`).

        Raises
        ------
        InputError
            For a foreign, corrupted, locked or different-spec folder (nothing is modified).
        """
        p = Path(path).expanduser()
        n_points = int(sum(len(c) for c in chunks))
        if n_points > MAX_POINTS:
            raise InputError(f"a sweep store holds at most {MAX_POINTS} points; this study has {n_points}")
        if p.exists() and not p.is_dir():
            raise InputError(f"--out {str(p)!r} is a file, not a folder; give a folder for the sweep")
        if not p.exists():
            try:
                p.mkdir(parents=True)
            except OSError as exc:
                raise InputError(f"cannot create the sweep folder {str(p)!r}: {exc}") from None
        cls._check_lock(p)  # refuses a live lock, removes a stale one
        entries = sorted(os.listdir(p))
        existing: dict[int, dict[str, Any]] = {}
        old: dict[str, Any] | None = None
        clear = False
        if entries:
            unknown = cls._unknown_files(p, len(chunks))
            has_manifest = (p / MANIFEST).is_file()
            if not has_manifest and unknown:
                shown = ", ".join(entries[:5]) + (" ..." if len(entries) > 5 else "")
                raise InputError(f"output folder {str(p)!r} is not empty and is not a magspring sweep folder (it "
                                 f"holds {shown}); refusing to write into it - choose a new or empty folder")
            if unknown:
                shown = ", ".join(unknown[:5]) + (" ..." if len(unknown) > 5 else "")
                raise InputError(f"sweep folder {str(p)!r} holds files magspring did not write ({shown}); refusing "
                                 f"to touch it - move them away or choose another folder")
            if overwrite:
                clear = True
            elif not has_manifest:
                if cls._has_results(p):
                    raise InputError(f"output folder {str(p)!r} holds sweep files but no {MANIFEST}; it is "
                                     f"corrupted - pass --overwrite to clear it, or choose another folder")
                # only the leftovers of a sweep killed before its first manifest (temporary files, an empty
                # chunks/ folder): nothing was computed, start afresh
            else:
                old = read_manifest(p)
                cls._check_same(p, old, spec_hash, version, n_points, len(chunks), meta)
                if not resume:
                    nd = len(old.get("chunks_done", []))
                    raise InputError(
                        f"sweep folder {str(p)!r} already holds this study ({nd} of {old['n_chunks']} chunks done, "
                        f"status {old['status']!r}); pass --resume (resume=True) to continue it - finished chunks "
                        f"are kept - or --overwrite to start over")
        store_manifest: dict[str, Any] = {
            "format": FORMAT,
            "format_version": FORMAT_VERSION,
            "magspring_version": version,
            "spec_hash": spec_hash,
            "n_points": n_points,
            "n_chunks": len(chunks),
            "chunk_points": [int(len(c)) for c in chunks],
            "chunks_done": [],
            "chunk_sha256": dict(old.get("chunk_sha256") or {}) if old else {},
            "status": "running",
            "created_utc": old.get("created_utc", _now()) if old else _now(),
            "updated_utc": _now(),
            "sessions": list(old.get("sessions", [])) if old else [],
            **{k: to_jsonable(v) for k, v in meta.items()},
        }
        store = cls(p, store_manifest, chunks, units, session)
        store._lock()
        try:
            if clear:
                cls._clear(p)
                store.sha.clear()
            (p / CHUNKS_DIR).mkdir(exist_ok=True)
            store._remove_stale_temps()
            if old is not None:
                existing = store._verify_chunks(spec_hash, old)
            store.done = set(existing)
            store.manifest["sessions"].append({"session": session, "started_utc": _now(), "host": socket.gethostname(),
                                               "pid": os.getpid(), "chunks_reused": len(existing),
                                               "chunks_computed": 0, **{k: to_jsonable(v) for k, v in
                                                                        meta.get("session_info", {}).items()}})
            if store.damaged:
                store.manifest["sessions"][-1]["chunks_damaged"] = sorted(store.damaged)
            store.manifest.pop("session_info", None)
            store._write_manifest(force=True)
        except BaseException:
            store._unlock()
            raise
        return store, existing

    @staticmethod
    def _check_lock(p: Path) -> None:
        lk = p / LOCK
        if not lk.exists():
            return
        try:
            text = lk.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError):
            text = None
        if text is not None and not text.strip():
            # created but never filled: a writer killed in that instant (magspring < this store creates the lock
            # complete); a live writer fills it at once, so an empty lock older than a few seconds is stale
            try:
                age = time.time() - lk.stat().st_mtime
            except OSError:
                return
            if age > _EMPTY_LOCK_GRACE_S:
                lk.unlink(missing_ok=True)
                return
            raise InputError(f"sweep folder {str(p)!r} has an empty lock file {LOCK} (a sweep is just starting, or "
                             f"was killed while starting); retry in {_EMPTY_LOCK_GRACE_S:.0f} s")
        try:
            info = json.loads(text or "")
            pid, host = int(info["pid"]), str(info["host"])
        except (ValueError, KeyError, TypeError):
            raise InputError(f"sweep folder {str(p)!r} has an unreadable lock file {LOCK}; if no sweep is writing "
                             f"to it, delete {str(lk)!r} and retry") from None
        if host != socket.gethostname():
            raise InputError(f"sweep folder {str(p)!r} is locked by a sweep on host {host!r} (pid {pid}); if no "
                             f"sweep is running there, delete {str(lk)!r} and retry")
        if pid == os.getpid():
            with _HELD_LOCK:
                held = _key(p) in _HELD
            if held:
                raise InputError(f"this process already writes to the sweep folder {str(p)!r} (another run_sweep on "
                                 f"it has not finished); wait for it, or use another folder")
        elif _pid_alive(pid):
            recorded, now = info.get("proc_start"), _proc_start(pid)
            if recorded is None or now is None or str(recorded) == now:
                raise InputError(f"another magspring sweep (pid {pid}) is writing to {str(p)!r}; wait for it to "
                                 f"finish or stop it, then use --resume")
            # the pid now belongs to a process started after the lock was taken: the writer is gone
        lk.unlink(missing_ok=True)  # stale: its writer is gone (e.g. killed)

    @staticmethod
    def _unknown_files(p: Path, n_chunks: int) -> list[str]:
        bad: list[str] = []
        for name in sorted(os.listdir(p)):
            f = p / name
            m = _TEMP_RE.match(name)
            if name in (MANIFEST, RESULT, LOCK) and f.is_file():
                continue
            if m and m.group("base") in (MANIFEST, RESULT, LOCK) and f.is_file():
                continue
            if name == CHUNKS_DIR and f.is_dir():
                for sub in sorted(os.listdir(f)):
                    cm = _CHUNK_RE.match(sub)
                    tm = _TEMP_RE.match(sub)
                    if cm and (f / sub).is_file():
                        continue
                    if tm and _CHUNK_RE.match(tm.group("base")) and (f / sub).is_file():
                        continue
                    bad.append(f"{CHUNKS_DIR}/{sub}")
                continue
            if name == PLOTS_DIR and f.is_dir():
                for sub in sorted(os.listdir(f)):
                    tm = _TEMP_RE.match(sub)
                    ok = sub.endswith(".png") or (tm is not None and tm.group("base").endswith(".png"))
                    if not (ok and (f / sub).is_file()):
                        bad.append(f"{PLOTS_DIR}/{sub}")
                continue
            bad.append(name)
        return bad

    @staticmethod
    def _has_results(p: Path) -> bool:
        """Whether a folder holds computed results (``result.nc`` or a chunk piece), not just leftovers."""
        if (p / RESULT).is_file():
            return True
        folder = p / CHUNKS_DIR
        return folder.is_dir() and any(_CHUNK_RE.match(name) for name in os.listdir(folder))

    @staticmethod
    def _clear(p: Path) -> None:
        # the manifest goes last: a clearing killed half-way still leaves a recognisable sweep folder
        (p / RESULT).unlink(missing_ok=True)
        for sub in (PLOTS_DIR, CHUNKS_DIR):
            if (p / sub).is_dir():
                shutil.rmtree(p / sub)
        for name in os.listdir(p):
            if _TEMP_RE.match(name):
                (p / name).unlink(missing_ok=True)
        (p / MANIFEST).unlink(missing_ok=True)

    @staticmethod
    def _check_same(p: Path, old: Mapping[str, Any], spec_hash: str, version: str, n_points: int, n_chunks: int,
                    meta: Mapping[str, Any]) -> None:
        if old["spec_hash"] != spec_hash:
            diff = _spec_diff(old.get("spec"), meta.get("spec"))
            raise InputError(
                f"sweep folder {str(p)!r} holds a different study ({old.get('study', '?')!r}, spec hash "
                f"{str(old['spec_hash'])[:12]} vs {spec_hash[:12]}{'; differs in ' + diff if diff else ''}); "
                f"refusing to mix them - use another --out folder, or --overwrite to discard the old sweep")
        if old["magspring_version"] != version:
            raise InputError(
                f"sweep folder {str(p)!r} was started with magspring {old['magspring_version']}, this is {version}; "
                f"results would mix versions - finish it with {old['magspring_version']}, or --overwrite to start "
                f"over")
        if int(old["n_points"]) != n_points or int(old["n_chunks"]) != n_chunks:
            raise InputError(f"the sweep manifest in {str(p)!r} is inconsistent with its spec hash (points/chunks "
                             f"differ); it is corrupted - start over with --overwrite")

    def _remove_stale_temps(self) -> None:
        for folder in (self.path, self.path / CHUNKS_DIR, self.path / PLOTS_DIR):
            if folder.is_dir():
                for name in os.listdir(folder):
                    # (a lock's temporary file too: we hold the lock, so it is a killed writer's, or one whose
                    # hard link will now fail and refuse the folder)
                    if _TEMP_RE.match(name):
                        (folder / name).unlink(missing_ok=True)

    def _damaged(self, f: Path, cid: int, why: str) -> None:
        self.damaged.append(cid)
        warnings.warn(f"chunk piece {str(f)!r} is damaged ({why}); it is not used - chunk {cid} is recomputed",
                      SweepStoreWarning, stacklevel=4)

    def _verify_chunks(self, spec_hash: str, old: Mapping[str, Any]) -> dict[int, dict[str, Any]]:
        out: dict[int, dict[str, Any]] = {}
        recorded = {int(k): str(v) for k, v in (old.get("chunk_sha256") or {}).items()}
        folder = self.path / CHUNKS_DIR
        for name in sorted(os.listdir(folder)):
            m = _CHUNK_RE.match(name)
            if not m:
                continue
            cid = int(m.group(1))
            f = folder / name
            if cid >= len(self.chunks):
                raise InputError(f"chunk piece {str(f)!r} has an id beyond this study's {len(self.chunks)} chunks; "
                                 f"the folder is corrupted - delete the piece, or start over with --overwrite")
            rec = read_chunk(f)
            digest = file_sha256(f)
            want = recorded.get(cid)
            if want is not None and digest != want:
                self._damaged(f, cid, f"its SHA-256 {digest[:12]}... differs from the {want[:12]}... recorded in "
                                      f"{MANIFEST} when it was written")
                continue
            if want is None and rec["content_sha256"] and rec["content_sha256"] != content_sha256(rec):
                self._damaged(f, cid, "its content does not match the SHA-256 stored in it")
                continue
            fix = "delete it to have it recomputed on --resume, or start over with --overwrite"
            if rec["spec_hash"] != spec_hash:
                raise InputError(f"chunk piece {str(f)!r} belongs to another study (spec hash "
                                 f"{rec['spec_hash'][:12]}); {fix}")
            if rec["chunk_id"] != cid or not np.array_equal(rec["points"], self.chunks[cid]):
                raise InputError(f"chunk piece {str(f)!r} does not hold the points of chunk {cid}; it is corrupted - "
                                 f"{fix}")
            missing = [k for k in self.units if k not in rec["floats"] and k not in rec["strings"]]
            bad_len = [k for k, v in (*rec["floats"].items(), *rec["strings"].items()) if len(v) != len(rec["points"])]
            if missing or bad_len:
                raise InputError(f"chunk piece {str(f)!r} lacks or has damaged variables "
                                 f"({', '.join(missing + bad_len)}); {fix}")
            out[cid] = rec
            self.sha[cid] = digest
        return out

    # -- lock -------------------------------------------------------------------------------------------------
    def _lock(self) -> None:
        lk = self.path / LOCK
        text = json.dumps({"pid": os.getpid(), "host": socket.gethostname(), "proc_start": _proc_start(os.getpid()),
                           "started_utc": _now(), "session": self.session})
        busy = (f"another magspring sweep just started writing to {str(self.path)!r}; wait for it to finish, then use "
                f"--resume")
        # the lock is written complete under a temporary name, then hard-linked into place: creation is exclusive
        # and a kill never leaves a lock without its pid
        fd, tmp_name = tempfile.mkstemp(prefix=f".{LOCK}.", suffix=".tmp.lock", dir=self.path)
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                fh.write(text)
            try:
                os.link(tmp_name, lk)
            except FileExistsError:
                raise InputError(busy) from None
            except OSError:  # no hard links on this file system: exclusive create, then fill
                try:
                    fd2 = os.open(lk, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
                except FileExistsError:
                    raise InputError(busy) from None
                with os.fdopen(fd2, "w", encoding="utf-8") as fh:
                    fh.write(text)
        finally:
            Path(tmp_name).unlink(missing_ok=True)
        with _HELD_LOCK:
            _HELD.add(_key(self.path))
        self._locked = True

    def _unlock(self) -> None:
        if self._locked:
            (self.path / LOCK).unlink(missing_ok=True)
            with _HELD_LOCK:
                _HELD.discard(_key(self.path))
            self._locked = False

    # -- writing ----------------------------------------------------------------------------------------------
    def _write_manifest(self, *, force: bool = False) -> None:
        now = time.monotonic()
        if not force and now - self._last_write < _THROTTLE_S:
            return
        self.manifest["chunks_done"] = sorted(self.done)
        self.manifest["chunk_sha256"] = {str(k): self.sha[k] for k in sorted(self.sha)}
        self.manifest["updated_utc"] = _now()
        self.manifest["sessions"][-1]["chunks_computed"] = self._computed
        atomic_write_text(self.path / MANIFEST, json.dumps(to_jsonable(self.manifest), indent=1) + "\n")
        self._last_write = now

    def _write_piece(self, rec: Mapping[str, Any]) -> Path:
        cid = int(rec["chunk_id"])
        attrs = {"spec_hash": str(rec["spec_hash"]), "chunk_id": cid, "session": self.session,
                 "wall_s": float(rec.get("wall_s", 0.0)),
                 "magspring_version": str(self.manifest["magspring_version"]),
                 "content_sha256": content_sha256(rec)}
        path = write_chunk_file(self.path / CHUNKS_DIR / chunk_name(cid), rec, self.units, attrs)
        self.sha[cid] = file_sha256(path)
        return path

    def write_chunk(self, rec: Mapping[str, Any]) -> Path:
        """Write one finished chunk atomically and note it in the manifest (refreshed at most once a second).

        The piece carries the SHA-256 of its content; the manifest records the SHA-256 of the file.

        Parameters
        ----------
        rec : mapping
            A chunk record (``chunk_id``, ``spec_hash``, ``points``, ``floats``, ``strings``, ``wall_s``) [-].

        Returns
        -------
        pathlib.Path
            The piece written.
        """
        cid = int(rec["chunk_id"])
        pts = np.asarray(rec["points"], dtype=np.int64)
        if not np.array_equal(pts, self.chunks[cid]):
            raise InputError(f"chunk {cid} returned points that are not its own; refusing to store it")
        path = self._write_piece(rec)
        self.done.add(cid)
        self._computed += 1
        self._write_manifest()
        return path

    def verify_pieces(self, records: Mapping[int, Mapping[str, Any]]) -> list[int]:
        """Check every finished piece on disk against its recorded SHA-256; rewrite a damaged or missing one.

        Parameters
        ----------
        records : mapping
            ``chunk_id -> record`` of the verified chunk data in memory (what the dataset is assembled from) [-].

        Returns
        -------
        list of int
            Ids of the chunks whose pieces were rewritten (each also named in a :class:`SweepStoreWarning`).
        """
        fixed: list[int] = []
        for cid in sorted(records):
            f = self.path / CHUNKS_DIR / chunk_name(cid)
            want = self.sha.get(cid)
            try:
                ok = want is not None and file_sha256(f) == want
            except OSError:
                ok = False
            if ok:
                continue
            warnings.warn(f"chunk piece {str(f)!r} changed on disk after it was written (missing, or its SHA-256 "
                          f"differs from the recorded one); it is rewritten from the verified data of chunk {cid}",
                          SweepStoreWarning, stacklevel=3)
            self._write_piece(records[cid])
            fixed.append(cid)
        return fixed

    def finish(self, ds: Any, records: Mapping[int, Mapping[str, Any]] | None = None) -> Path:
        """Write the assembled dataset as ``result.nc`` and mark the sweep complete.

        Parameters
        ----------
        ds : xarray.Dataset
            The final dataset [-].
        records : mapping, optional
            ``chunk_id -> record`` the dataset was assembled from; when given, the pieces on disk are checked
            first (:meth:`verify_pieces`) [-].

        Returns
        -------
        pathlib.Path
            ``DIR/result.nc``.
        """
        if records is not None:
            fixed = self.verify_pieces(records)
            if fixed:
                self.manifest["sessions"][-1]["chunks_rewritten"] = fixed
        out = write_dataset(ds, self.path / RESULT)
        self.manifest["status"] = "complete"
        self.manifest["result"] = RESULT
        self.manifest["sessions"][-1]["finished_utc"] = _now()
        self._write_manifest(force=True)
        return out

    def close(self, status: str | None = None) -> None:
        """Release the folder; record ``status`` (``"interrupted"``, ``"failed"``) if the sweep did not finish.

        Parameters
        ----------
        status : str, optional
            Final status when the sweep stopped early [-].
        """
        try:
            if status is not None and self.manifest.get("status") != "complete":
                self.manifest["status"] = status
                self.manifest["sessions"][-1]["finished_utc"] = _now()
                self._write_manifest(force=True)
        finally:
            self._unlock()


def _key(p: Path) -> str:
    try:
        return str(p.resolve())
    except OSError:
        return str(p.absolute())


def _spec_diff(a: Any, b: Any, prefix: str = "") -> str:
    """The first few dotted keys where two spec dicts differ (for the different-spec message)."""
    if not isinstance(a, Mapping) or not isinstance(b, Mapping):
        return ""
    out: list[str] = []

    def walk(x: Any, y: Any, pre: str) -> None:
        if isinstance(x, Mapping) and isinstance(y, Mapping):
            for k in list(dict.fromkeys([*x, *y])):
                walk(x.get(k), y.get(k), f"{pre}.{k}" if pre else str(k))
        elif x != y:
            out.append(pre or "(root)")

    walk(a, b, prefix)
    return ", ".join(out[:4]) + (" ..." if len(out) > 4 else "")
