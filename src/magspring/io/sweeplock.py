"""Ownership of a sweep folder: its lock file, taken exclusively, and whether the writer that holds it is still alive.

``DIR/sweep.lock`` holds the pid, host and process start time of the writer; it is created complete and exclusively
with a hard link. A lock whose writer is gone (its pid is not running on this host, or runs a process started after
the lock was taken) is stale and removed, while the lock of a live sweep is refused.
"""

from __future__ import annotations

import json
import os
import socket
import tempfile
import threading
import time
from pathlib import Path

from magspring.errors import InputError
from magspring.io.sweepformat import LOCK, _now

__all__ = ["check_lock", "release_lock", "take_lock"]

_EMPTY_LOCK_GRACE_S = 10.0
# sweep folders locked by a live SweepStore of this process (a lock with our own pid that is not here is stale)
_HELD: set[str] = set()
_HELD_LOCK = threading.Lock()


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



def _key(p: Path) -> str:
    try:
        return str(p.resolve())
    except OSError:
        return str(p.absolute())



def check_lock(p: Path) -> None:
    """Refuse a sweep folder whose lock is held by a live writer; remove a stale lock.

    Parameters
    ----------
    p : pathlib.Path
        The sweep folder [-].

    Raises
    ------
    InputError
        If a live sweep (on this host, or on another host) holds the lock, or the lock cannot be read.
    """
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


def take_lock(path: Path, session: str) -> None:
    """Lock a sweep folder for this process (the lock file is written complete, then hard-linked into place).

    Parameters
    ----------
    path : pathlib.Path
        The sweep folder [-].
    session : str
        Id of the writing session, recorded in the lock [-].

    Raises
    ------
    InputError
        If another sweep took the lock first.
    """
    lk = path / LOCK
    text = json.dumps({"pid": os.getpid(), "host": socket.gethostname(), "proc_start": _proc_start(os.getpid()),
                       "started_utc": _now(), "session": session})
    busy = (f"another magspring sweep just started writing to {str(path)!r}; wait for it to finish, then use "
            f"--resume")
    # the lock is written complete under a temporary name, then hard-linked into place: creation is exclusive
    # and a kill never leaves a lock without its pid
    fd, tmp_name = tempfile.mkstemp(prefix=f".{LOCK}.", suffix=".tmp.lock", dir=path)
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
        _HELD.add(_key(path))


def release_lock(path: Path) -> None:
    """Remove the lock of a sweep folder this process holds.

    Parameters
    ----------
    path : pathlib.Path
        The sweep folder [-].
    """
    (path / LOCK).unlink(missing_ok=True)
    with _HELD_LOCK:
        _HELD.discard(_key(path))
