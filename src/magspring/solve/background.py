"""Compile the kernels a long job will need in a second process while the job runs (issue 21, point 5: cold start).

A fresh install has an empty JIT cache, and numba compiles in one thread with the GIL held: the first
``magspring reproduce`` spent about half of its two minutes compiling six specialised integrators one after
another while the second core idled. :class:`BackgroundCompile` starts ``python -m magspring.solve.background
NAME ...``, which compiles the named entries of :data:`magspring.solve.kernels.ENTRIES` in that order (one tiny run
each, :func:`compile_entry`) into numba's on-disk cache and prints ``done NAME`` after each. Meanwhile the job runs
in the first process; when it is about to call an entry the child has not finished, :func:`magspring.solve.jit.
announce_compile` waits for it (and says so), then numba loads the entry from the cache instead of compiling it.
A kernel the child does not cover is compiled by the job itself, as without a child.

Two processes writing one numba cache. numba writes each cache file atomically (a temporary file and
``os.replace``), but updating a function's index is a read-modify-write: two processes saving *different*
signatures of one function at the same moment can both pick the same data file name and leave an index entry that
points at the other signature's code. Two signatures of one kernel function do occur (the Python-level calls of
``excite`` and ``tyre_elastic_energy`` pass read-only arrays, the entries writable ones). So while a child runs,
both processes serialise numba's index-and-data save and load of every cache file with an advisory file lock
(:func:`lock_numba_cache`, ``fcntl.flock`` on ``<index>.lock``); where that cannot be installed (no ``fcntl``, or a
numba whose cache class has another layout) no child is started and the job compiles as it always did.

Nothing here changes a result: an entry loaded from the cache is the same compiled code as one compiled in-process
(``tests/test_background_compile.py`` runs the same case both ways). The child inherits the environment (so
``NUMBA_CACHE_DIR``) and imports magspring from the same folder as its parent. It never listens on anything, and it
is terminated when the job ends, whatever it was doing (numba's writes are atomic: an interrupted compile leaves no
partial cache file). ``MAGSPRING_BACKGROUND_COMPILE=0`` turns it off.
"""

from __future__ import annotations

import contextlib
import functools
import os
import subprocess
import sys
import threading
import time
import warnings
from collections.abc import Iterator, Sequence
from pathlib import Path

__all__ = ["ENV_SWITCH", "BackgroundCompile", "compile_entry", "enabled", "entry_names", "lock_numba_cache"]

ENV_SWITCH = "MAGSPRING_BACKGROUND_COMPILE"
"""Environment variable: ``0`` (or ``false``, ``no``, ``off``) disables background compilation [-]."""


def entry_names() -> list[str]:
    """The names of the specialised entries a child can compile (``integrate_<method>_<model>[_plain]``) [-]."""
    from magspring.solve import kernels as K

    return [d.py_func.__name__ for d in K.ENTRIES.values()]


def _entry_key(name: str) -> tuple[str, int, bool]:
    from magspring.solve import kernels as K

    for key, d in K.ENTRIES.items():
        if d.py_func.__name__ == name:
            return key
    raise ValueError(f"no specialised kernel entry named {name!r}; known: {', '.join(entry_names())}")


def compile_entry(name: str) -> bool:
    """Compile (or load from the cache) the specialised entry ``name`` with one tiny run that calls it.

    Parameters
    ----------
    name : str
        An entry name of :func:`entry_names`, e.g. ``"integrate_rk4_2dof"`` [-].

    Returns
    -------
    bool
        True when the entry has a compiled overload in this process afterwards [-].

    Raises
    ------
    ValueError
        For an unknown name (the message lists the known ones).
    """
    import magspring as ms
    from magspring.solve import kernels as K

    method, model, tables = _entry_key(name)
    if model == K.MODEL_1DOF:
        system = ms.PhysicalModel.from_preset("paper-n52") if tables else ms.PaperModel.from_preset("paper-n52")
        exc = ms.Sinusoid(frequency=10.0, amplitude=10.0)
    else:
        system = (ms.QuarterCar.from_preset("medium-car") if tables
                  else ms.QuarterCar.from_preset("medium-car", device=None))
        exc = ms.Sinusoid(frequency=2.0, displacement=0.01)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a tiny run: its physics warnings are not the point
        ms.simulate(system, exc, 0.02, method=method)
    return bool(K.ENTRIES[(method, model, tables)].overloads)


def enabled() -> bool:
    """Whether background compilation may be used here: not switched off by :data:`ENV_SWITCH`, at least two CPUs,
    and the cache lock installable (:func:`lock_numba_cache`)."""
    if os.environ.get(ENV_SWITCH, "1").strip().lower() in ("0", "false", "no", "off"):
        return False
    if (os.cpu_count() or 1) < 2:
        return False
    return lock_numba_cache()


@functools.cache
def lock_numba_cache() -> bool:
    """Serialise numba's cache-file save and load across processes with an advisory lock per index file.

    Wraps ``numba.core.caching.IndexDataCacheFile.save`` and ``.load`` (the index read-modify-write and the data
    file that goes with it) in ``fcntl.flock`` on ``<index path>.lock``: exclusive to save, shared to load. Done once
    per process; the same code path then runs as before, one lock call around it.

    Returns
    -------
    bool
        True when the lock is installed; False where it cannot be (no ``fcntl``: Windows; a numba without this
        class or its ``_index_path``), and then nothing is changed.
    """
    try:
        import fcntl

        from numba.core import caching
    except ImportError:
        return False
    cls = getattr(caching, "IndexDataCacheFile", None)
    if cls is None or not all(callable(getattr(cls, m, None)) for m in ("save", "load")):
        return False
    save, load = cls.save, cls.load

    @contextlib.contextmanager
    def locked(self, mode: int) -> Iterator[None]:
        path = getattr(self, "_index_path", None)
        if not path:
            yield
            return
        try:
            fd = os.open(f"{path}.lock", os.O_RDWR | os.O_CREAT, 0o644)
        except OSError:  # a read-only cache folder: numba will not write there either
            yield
            return
        try:
            fcntl.flock(fd, mode)
            yield
        finally:
            os.close(fd)  # closing releases the lock

    def save_locked(self, key, data):
        with locked(self, fcntl.LOCK_EX):
            return save(self, key, data)

    def load_locked(self, key):
        with locked(self, fcntl.LOCK_SH):
            return load(self, key)

    cls.save, cls.load = save_locked, load_locked
    return True


class BackgroundCompile:
    """A child process compiling the entries ``names``, in order, into numba's cache while this process works.

    Parameters
    ----------
    names : sequence of str
        Entry names (:func:`entry_names`) in the order the job will need them [-]; unknown names raise ValueError.

    Notes
    -----
    Use it as a context manager, or call :meth:`close`: the child is terminated when the job no longer needs it.
    """

    def __init__(self, names: Sequence[str]) -> None:
        known = set(entry_names())
        bad = [n for n in names if n not in known]
        if bad:
            raise ValueError(f"no specialised kernel entry named {', '.join(map(repr, bad))}; known: "
                             f"{', '.join(sorted(known))}")
        self.names = tuple(dict.fromkeys(names))
        self.started = time.perf_counter()
        self._done: dict[str, bool] = {}
        self._eof = False
        self._cond = threading.Condition()
        lock_numba_cache()
        pkg_root = str(Path(__file__).resolve().parents[2])  # the folder magspring was imported from
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join([pkg_root, *filter(None, [env.get("PYTHONPATH")])])
        self._proc = subprocess.Popen(
            [sys.executable, "-m", "magspring.solve.background", *self.names], stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, env=env)
        self._reader = threading.Thread(target=self._read, name="magspring-background-compile", daemon=True)
        self._reader.start()

    def _read(self) -> None:
        assert self._proc.stdout is not None
        for line in self._proc.stdout:
            parts = line.split()
            if len(parts) >= 2 and parts[0] in ("done", "failed"):
                with self._cond:
                    self._done[parts[1]] = parts[0] == "done"
                    self._cond.notify_all()
        with self._cond:
            self._eof = True
            self._cond.notify_all()

    def pending(self, name: str) -> bool:
        """Whether the child will still report ``name`` (one of its entries, not reported yet, child alive).

        Parameters
        ----------
        name : str
            An entry name [-].

        Returns
        -------
        bool
        """
        with self._cond:
            return name in self.names and name not in self._done and not self._eof

    @property
    def running(self) -> bool:
        """Whether the child may still compile something [-]."""
        with self._cond:
            return not self._eof

    def wait(self, name: str | None = None, timeout: float | None = None) -> bool:
        """Wait until the child reports ``name`` (None: until it ends).

        Parameters
        ----------
        name : str, optional
            An entry name [-].
        timeout : float, optional
            Longest wait [s] (None: no limit; the child ends by itself after its last entry).

        Returns
        -------
        bool
            True when the child compiled ``name`` (or, for None, ended) within the wait [-].
        """
        with self._cond:
            if name is None:
                return self._cond.wait_for(lambda: self._eof, timeout)
            self._cond.wait_for(lambda: name in self._done or self._eof, timeout)
            return bool(self._done.get(name, False))

    def close(self) -> None:
        """Terminate the child if it still runs, and reap it."""
        if self._proc.poll() is None:
            self._proc.terminate()
            try:
                self._proc.wait(timeout=5.0)
            except subprocess.TimeoutExpired:  # pragma: no cover - a child stuck in a system call
                self._proc.kill()
                self._proc.wait()
        self._reader.join(timeout=5.0)
        if self._proc.stdout is not None:
            self._proc.stdout.close()

    def __enter__(self) -> BackgroundCompile:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def main(argv: Sequence[str] | None = None) -> int:
    """The child: compile each named entry in turn, printing ``done NAME SECONDS`` (or ``failed NAME SECONDS
    REASON``) after each [-]; returns the exit status."""
    names = list(sys.argv[1:] if argv is None else argv)
    lock_numba_cache()
    status = 0
    for name in names:
        t0 = time.perf_counter()
        try:
            ok = compile_entry(name)
            why = "" if ok else " no overload compiled"
        except Exception as exc:  # one entry failing must not stop the others; the parent compiles it itself
            ok, why = False, f" {type(exc).__name__}: {exc}".replace("\n", " ")
        print(f"{'done' if ok else 'failed'} {name} {time.perf_counter() - t0:.3f}{why}", flush=True)
        status = status or (0 if ok else 1)
    return status


if __name__ == "__main__":  # pragma: no cover - run as the child process
    raise SystemExit(main())
