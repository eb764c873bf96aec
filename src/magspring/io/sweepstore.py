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

This module opens, verifies and writes a sweep folder (:class:`SweepStore`); the file format and checksums are
:mod:`magspring.io.sweepformat`, the lock :mod:`magspring.io.sweeplock`.
"""

from __future__ import annotations

import json
import os
import shutil
import socket
import time
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from magspring.errors import InputError
from magspring.io.results import atomic_write_text, to_jsonable, write_dataset
from magspring.io.sweepformat import (
    _CHUNK_RE,
    _TEMP_RE,
    CHUNKS_DIR,
    FORMAT,
    FORMAT_VERSION,
    LOCK,
    MANIFEST,
    MAX_POINTS,
    PLOTS_DIR,
    RESULT,
    _now,
    chunk_name,
    content_sha256,
    file_sha256,
    read_chunk,
    read_manifest,
    write_chunk_file,
)
from magspring.io.sweeplock import _proc_start, check_lock, release_lock, take_lock  # noqa: F401 - _proc_start: old path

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

_THROTTLE_S = 1.0


class SweepStoreWarning(UserWarning):
    """A sweep folder held something that was repaired (a damaged chunk piece recomputed or rewritten)."""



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
        check_lock(p)  # refuses a live lock, removes a stale one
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
        take_lock(self.path, self.session)
        self._locked = True

    def _unlock(self) -> None:
        if self._locked:
            release_lock(self.path)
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
