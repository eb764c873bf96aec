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
import time
from collections.abc import Callable, Iterator, Sequence

__all__ = ["COMPILE_MESSAGE", "COMPILE_SECONDS", "announce_compile", "background_compile", "compile_announcer",
           "compile_message", "compile_pending", "recording", "requested_kernels", "wait_background"]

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

WAIT_LIMIT_S = 600.0
"""Longest wait for a kernel a background child is compiling [s]; then this process compiles it itself."""

_lock = threading.Lock()
_announced = False
_announced_kernels: set[str] = set()
_requested: dict[str, None] = {}  # every kernel announced in this process, in the order of first request
_recorders: list[dict[str, None]] = []  # open recording() blocks: the kernels announced inside each
_writers: list[Callable[[str], None]] = []
_background: list = []  # the BackgroundCompile children installed by background_compile (innermost last)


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


def announce_compile(kernels: Sequence | None = None, *, wait: bool = True) -> bool:
    """Print what is about to be compiled, once per process and kernel; wait for a background compile of it.

    With ``kernels``, one line (:func:`compile_message`) per kernel that is neither compiled in this process nor
    cached; without, :data:`COMPILE_MESSAGE` once if any specialised entry is uncached. The lines go to the
    innermost writer installed with :func:`compile_announcer`, else to stderr. While a
    :class:`~magspring.solve.background.BackgroundCompile` is installed (:func:`background_compile`), a kernel the
    child is still compiling is waited for (one line says so) and then loaded from the cache; a kernel the child does
    not cover is compiled here, as without a child.

    Parameters
    ----------
    kernels : sequence of numba dispatchers, optional
        The kernels the caller is about to call [-].
    wait : bool, optional
        Wait for those a background child is compiling [-] (False: only announce; the caller calls
        :func:`wait_background` right before each kernel, e.g. a batch whose groups run one after another).

    Returns
    -------
    bool
        Whether a line was printed by this call.
    """
    global _announced
    if kernels is not None and not _recorders and not compile_pending(kernels):
        return False  # the fast path of every run after the first: compiled or cached, nothing to record
    lines = []
    with _lock:
        for k in kernels or ():
            _requested.setdefault(_name(k), None)
            for rec in _recorders:
                rec.setdefault(_name(k), None)
        write = _writers[-1] if _writers else _default_write
        bg = _background[-1] if _background else None
    printed = False
    if bg is not None and wait:
        for k in kernels or ():
            printed = _wait_for(bg, k, write) or printed
    with _lock:
        if kernels is None:
            if not _announced and compile_pending():
                _announced = True
                lines.append(COMPILE_MESSAGE)
        else:
            for k in kernels:
                name = _name(k)
                if bg is not None and bg.pending(name):
                    continue  # the child compiles it: the wait says so (_wait_for)
                if name not in _announced_kernels and compile_pending([k]):
                    _announced_kernels.add(name)
                    lines.append(compile_message(k))
    for line in lines:
        write(line)
    return bool(lines) or printed


def _wait_for(bg, kernel, write: Callable[[str], None]) -> bool:
    name = _name(kernel)
    if kernel.overloads or not bg.pending(name) or not compile_pending([kernel]):
        return False
    write(f"waiting for {name}, compiling in a second process since {time.perf_counter() - bg.started:.0f} s; "
          f"later runs load it in ~1 s")
    if not bg.wait(name, timeout=WAIT_LIMIT_S):
        write(f"the second process did not deliver {name} (within {WAIT_LIMIT_S:.0f} s or at all); compiling it "
              f"here")
    return True


def wait_background(kernel) -> bool:
    """Right before calling ``kernel``: if a background child (:func:`background_compile`) is still compiling it,
    wait until it is in the cache (one line says so). Cheap when there is no child or the kernel is compiled.

    Parameters
    ----------
    kernel : numba dispatcher
        The kernel about to be called [-].

    Returns
    -------
    bool
        Whether it waited [-].
    """
    if not _background or kernel.overloads:
        return False
    with _lock:
        bg = _background[-1] if _background else None
        write = _writers[-1] if _writers else _default_write
    return False if bg is None else _wait_for(bg, kernel, write)


def requested_kernels() -> list[str]:
    """The kernels :func:`announce_compile` was told about in this process, in the order of first request [-]
    (:mod:`magspring.report.reproduce` declares which each study needs; the tests compare)."""
    with _lock:
        return list(_requested)


@contextlib.contextmanager
def recording() -> Iterator[list[str]]:
    """Collect the kernels announced inside the ``with`` block (by any thread), in the order of first request.

    Yields
    ------
    list of str
        Filled when the block ends [-] (``magspring reproduce`` lists them per study in its manifest).
    """
    rec: dict[str, None] = {}
    out: list[str] = []
    with _lock:
        _recorders.append(rec)
    try:
        yield out
    finally:
        with _lock:
            _recorders.remove(rec)
            out.extend(rec)


@contextlib.contextmanager
def background_compile(names: Sequence[str]) -> Iterator[object | None]:
    """Compile the entries ``names`` in a second process for the duration of the ``with`` block.

    Parameters
    ----------
    names : sequence of str
        Specialised entry names, in the order the block will need them [-]. Those already compiled or cached are
        dropped; with none left, or where background compilation is disabled
        (:func:`magspring.solve.background.enabled`), no child is started.

    Yields
    ------
    BackgroundCompile or None
        The child (None when none was started); :func:`announce_compile` waits for its entries.
    """
    from magspring.solve import background as B
    from magspring.solve import kernels as K

    by_name = {d.py_func.__name__: d for d in K.ENTRIES.values()}
    todo = [n for n in dict.fromkeys(names) if n in by_name and compile_pending([by_name[n]])]
    if not todo or not B.enabled():
        yield None
        return
    bg = B.BackgroundCompile(todo)
    with _lock:
        _background.append(bg)
    try:
        yield bg
    finally:
        with _lock:
            _background.remove(bg)
        bg.close()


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
