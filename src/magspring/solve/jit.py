"""Tell the user, once per kernel, when a compiled integrator is about to be compiled (the first run on a machine).

The numba kernels (:mod:`magspring.solve.kernels`) are compiled on their first call and cached on disk
(``cache=True``, next to the installed sources or in ``NUMBA_CACHE_DIR``); later processes load the cache in about a
second. Each run calls only the entry specialised for its integrator and model
(:func:`magspring.solve.kernels.entry`), so a first run compiles one entry (5-25 s on a 2-core machine, see
:data:`COMPILE_SECONDS`), not all of them. Without a word the first run looks hung, so every path that calls a
kernel first calls :func:`announce_compile` with the kernels it is about to call; it prints, once per process and
kernel, which kernel compiles and roughly how long (:func:`compile_message`) when the cache holds no compiled entry
for it. Called without kernels (a study about to run many paths) it prints :data:`COMPILE_MESSAGE` once if any entry
is uncached. Progress displays (``magspring reproduce``, ``magspring sweep``) route the lines into their display with
:func:`compile_announcer`.
"""

from __future__ import annotations

import contextlib
import sys
import threading
from collections.abc import Callable, Iterator, Sequence

__all__ = ["COMPILE_MESSAGE", "COMPILE_SECONDS", "announce_compile", "compile_announcer", "compile_message",
           "compile_pending"]

COMPILE_MESSAGE = "compiling the integrators a run needs, once (5-25 s each); later runs start in ~1 s"
"""The line printed before a study's first kernel call when some compiled entry is not cached yet."""

COMPILE_SECONDS: dict[str, tuple[str, float]] = {
    "integrate_dp54_1dof_plain": ("the adaptive DP5(4) integrator for the 1-DOF models", 12.0),
    "integrate_dp54_1dof": ("the adaptive DP5(4) integrator for the 1-DOF models with device tables", 15.0),
    "integrate_dp54_2dof_plain": ("the adaptive DP5(4) integrator for the quarter car", 12.0),
    "integrate_dp54_2dof": ("the adaptive DP5(4) integrator for the quarter car with device tables", 15.0),
    "integrate_rk4_1dof_plain": ("the fixed-step RK4 integrator for the 1-DOF models", 12.0),
    "integrate_rk4_1dof": ("the fixed-step RK4 integrator for the 1-DOF models with device tables", 15.0),
    "integrate_rk4_2dof_plain": ("the fixed-step RK4 integrator for the quarter car", 12.0),
    "integrate_rk4_2dof": ("the fixed-step RK4 integrator for the quarter car with device tables", 15.0),
    "integrate_dop853_1dof_plain": ("the adaptive DOP853 integrator for the 1-DOF models", 20.0),
    "integrate_dop853_1dof": ("the adaptive DOP853 integrator for the 1-DOF models with device tables", 25.0),
    "integrate_dop853_2dof_plain": ("the adaptive DOP853 integrator for the quarter car", 20.0),
    "integrate_dop853_2dof": ("the adaptive DOP853 integrator for the quarter car with device tables", 25.0),
    "integrate_dp54": ("the generic DP5(4) integrator (every model)", 30.0),
    "integrate_rk4": ("the generic RK4 integrator (every model)", 30.0),
    "integrate_body": ("the half/full-car body integrator", 15.0),
}
"""Kernel name -> (what it is, rough cold compile time on an idle 2-core machine [s]) for the compile line."""

_lock = threading.Lock()
_announced = False
_announced_kernels: set[str] = set()
_writers: list[Callable[[str], None]] = []


def _entry_kernels() -> list:
    from magspring.solve import kernels as K

    return list(K.ENTRIES.values())


def _cached(disp) -> bool:
    """Whether ``disp`` is compiled in this process or has an entry in its on-disk cache for this source."""
    if disp.overloads:
        return True
    try:
        # numba's index is keyed by the source file's stamp: a stale or missing index loads as {}
        return bool(disp._cache._cache_file._load_index())
    except Exception:  # a numba without this private layout: say nothing rather than guess
        return True


def compile_pending(kernels: Sequence | None = None) -> bool:
    """Whether calling ``kernels`` will compile (no compiled entry in memory or in the on-disk cache).

    Parameters
    ----------
    kernels : sequence of numba dispatchers, optional
        The kernels about to be called [-] (default: every specialised entry,
        :data:`magspring.solve.kernels.ENTRIES`).

    Returns
    -------
    bool
        True when at least one of them has neither a compiled overload in this process nor a cache index for the
        current source; False otherwise (also when numba's cache layout is unknown).
    """
    return not all(_cached(d) for d in (_entry_kernels() if kernels is None else kernels))


def _name(disp) -> str:
    return getattr(getattr(disp, "py_func", None), "__name__", str(disp))


def compile_message(kernel) -> str:
    """The line announcing the compile of ``kernel``: what it is, its name and the rough time.

    Parameters
    ----------
    kernel : numba dispatcher
        A compiled kernel [-].

    Returns
    -------
    str
    """
    name = _name(kernel)
    what, secs = COMPILE_SECONDS.get(name, ("a compiled kernel", 15.0))
    return f"compiling {what} ({name}), once: ~{secs:.0f} s on 2 cores; later runs load it in ~1 s"


def _default_write(msg: str) -> None:
    sys.stderr.write(f"magspring: {msg}\n")
    sys.stderr.flush()


def announce_compile(kernels: Sequence | None = None) -> bool:
    """Print what is about to be compiled, once per process and kernel.

    With ``kernels``, one line (:func:`compile_message`) per kernel that is neither compiled in this process nor
    cached; without, :data:`COMPILE_MESSAGE` once if any specialised entry is uncached. The lines go to the
    innermost writer installed with :func:`compile_announcer`, else to stderr.

    Parameters
    ----------
    kernels : sequence of numba dispatchers, optional
        The kernels the caller is about to call [-].

    Returns
    -------
    bool
        Whether a line was printed by this call.
    """
    global _announced
    lines = []
    with _lock:
        if kernels is None:
            if not _announced and compile_pending():
                _announced = True
                lines.append(COMPILE_MESSAGE)
        else:
            for k in kernels:
                name = _name(k)
                if name not in _announced_kernels and compile_pending([k]):
                    _announced_kernels.add(name)
                    lines.append(compile_message(k))
        write = _writers[-1] if _writers else _default_write
    for line in lines:
        write(line)
    return bool(lines)


@contextlib.contextmanager
def compile_announcer(write: Callable[[str], None]) -> Iterator[None]:
    """Route the compile line to ``write`` (e.g. a progress display's console) inside the ``with`` block.

    Parameters
    ----------
    write : callable
        Called with the message text (no prefix, no newline) [-].
    """
    with _lock:
        _writers.append(write)
    try:
        yield
    finally:
        with _lock:
            _writers.remove(write)


def _reset_for_tests() -> None:
    """Forget which lines were printed (tests only)."""
    global _announced
    with _lock:
        _announced = False
        _announced_kernels.clear()
