"""Python front of the numba integrators: allocate buffers, run (optionally with a progress bar), unpack.

Each run calls the entry specialised for its integrator, model and device tables
(:func:`magspring.solve.kernels.entry`), so a fresh install compiles only the kernels of the runs it makes."""

from __future__ import annotations

import math
import threading
import time as _time
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from magspring.result import _frozen
from magspring.solve import kernels as K
from magspring.solve._memo import BoundedMemo
from magspring.solve.jit import announce_compile
from magspring.solve.packing import PackedExcitation, PackedSystem

__all__ = ["SUMMARIES", "KernelInputs", "RawRun", "kernel_inputs", "omit_mask", "run_adaptive", "run_dop853",
           "run_dp54", "run_rk4", "weighting_rows"]


@dataclass(frozen=True)
class RawRun:
    """Raw kernel output (internal; :func:`magspring.solve.assemble.build_result` turns it into a SimulationResult).

    Parameters
    ----------
    time : numpy.ndarray
        Stored output times [s].
    obs : numpy.ndarray
        Stored observables, shape (len(sel), n_out): one row per signal, each in its unit of
        :data:`magspring.result.SIGNALS` [-].
    acc : numpy.ndarray
        Accumulators over the averaging window, shape (NACC, NOBS): sum, sum of squares, sum of absolute
        values, maximum, minimum, sum of 4th powers of each observable (units of the observable and its
        powers) [-].
    info : numpy.ndarray
        Status and counters in the kernels' ``I_*`` layout (status code, final time [s], steps, event time
        [s] and speed [m/s]...) [-].
    s_final : numpy.ndarray
        State at the end of the run (SI unit of each state component) [-].
    s_settle : numpy.ndarray
        State at the start of the averaging window [-].
    wall_s : float
        Wall-clock time of the kernel call [s].
    dt_out : float, optional
        Output interval [s].
    filt_ok : bool, optional
        Whether the ISO 2631 Wk weighting filter ran in the kernel [-].
    sel : numpy.ndarray, optional
        Observable index of each stored column [-] (default: all).
    batches : numpy.ndarray, optional
        Batch sums of the averaging window, shape (NB + 1, NBCOL) in the kernels' ``B_*`` layout (sample count,
        start time [s] and state of each batch, sums of the ``BATCH_IDX`` observables), for the standard errors
        of :mod:`magspring.solve.uncertainty` [-] (None: not recorded).
    omit : int, optional
        Observable groups the kernel did not compute (``OMIT_*`` bits of :mod:`magspring.solve.kernels.layout`;
        0, the default: all) [-]: their accumulators hold their initial values and the summary leaves out the
        metrics that read them (:func:`omit_mask`).
    """

    time: np.ndarray
    obs: np.ndarray  # (len(sel), n_out): the stored observables, one row per signal
    acc: np.ndarray  # (NACC, NOBS): sum, sum of squares, sum of |.|, max, min, sum of 4th powers
    info: np.ndarray
    s_final: np.ndarray
    s_settle: np.ndarray
    wall_s: float
    dt_out: float = 0.0
    filt_ok: bool = False
    sel: np.ndarray = field(default_factory=lambda: np.arange(K.NOBS))  # observable index of each stored column
    batches: np.ndarray | None = None  # (NB + 1, NBCOL): batch sums for the standard errors
    omit: int = 0  # OMIT_* groups not computed


SUMMARIES = ("full", "power", "unweighted")
"""What a run's summary covers (``simulate(..., summary=)``, ``run_batch(..., summary=)``) [-]:

* ``"full"``: every metric (the default);
* ``"power"``: the mean powers and energy ledger (from the energy states), the gap extremes and margin, the peak
  magnet force, the Eq. 11/13 powers, base acceleration, relative velocity, tyre force and the event counters, but
  not the statistics that need the right-hand side at every output sample (relative and body acceleration, the
  electrical power's peak, the ISO 2631 a_w / VDV / crest factor and the comfort bands): the kernels then evaluate
  only the state group of observables at each sample (:data:`~magspring.solve.kernels.layout.OBS_GROUP`), and,
  unless a stored signal is one of them, not even its auxiliary members (``OBS_AUX``: excitation, magnet force,
  base velocity and displacement, coil current and voltage, unsprung displacement): a *lean* sample computes only
  what the power summary reads (``POWER_ACC``, the radicand and the tyre contact) from the positions and velocities
  of the state, interpolating only those components on the dense output (for deterministic input; random input
  keeps the whole state for its batch starts). Every value it reports or stores is the full run's.
* ``"unweighted"``: every metric of ``"full"`` but the ISO 2631 Wk-weighted ones (a_w, its VDV and crest factor,
  the ISO comfort band): the kernels skip the weighting filter (``OMIT_AW``), every other statistic is the same.
"""


def omit_mask(summary: str, sel: np.ndarray | None = None, store: bool = False, stochastic: bool = True) -> int:
    """The observable groups (``OMIT_*`` bits) a run can leave out: those neither its summary nor its stored
    signals read, and the batch sums when the input is deterministic (only random input gets standard errors).

    Parameters
    ----------
    summary : {"full", "power", "unweighted"}
        What the summary covers (:data:`SUMMARIES`) [-].
    sel : numpy.ndarray, optional
        Observable index of each stored signal [-] (None: all of them).
    store : bool, optional
        Whether the run stores trajectories [-].
    stochastic : bool, optional
        Whether the input is random (:func:`magspring.solve.uncertainty.stochastic_input`) [-]; False adds
        ``OMIT_BATCH``.

    Returns
    -------
    int
        0 for a full summary of random input, or when a stored signal needs every group [-].

    Raises
    ------
    ValueError
        For a summary not in :data:`SUMMARIES`.
    """
    if summary not in SUMMARIES:
        raise ValueError(f"summary must be one of {', '.join(map(repr, SUMMARIES))}, got {summary!r}")
    batch = 0 if stochastic else K.OMIT_BATCH
    if summary == "full":
        return batch
    omit = K.OMIT_AW if summary == "unweighted" else K.OMIT_FORCE | K.OMIT_AW
    if store:
        if sel is None:
            return batch  # every signal stored: every group
        for i in np.asarray(sel, dtype=np.int64).tolist():
            omit &= ~_GROUP[i]
        if omit & K.OMIT_AW == 0:
            omit = 0  # a_w filters the body acceleration: it needs the right-hand side too
    return omit | batch


_GROUP = K.OBS_GROUP.tolist()  # the OMIT_* bit of each observable, as Python ints


def _buffers(store: bool, n_out: int, ncols: int):
    if store:  # every sample the run reaches is written; _stored keeps only those (no need to zero megabytes)
        return np.empty(n_out), np.empty((ncols, n_out))
    return np.zeros(1), np.zeros((max(ncols, 1), 1))


def _run(fn, args, info, duration, progress: bool):
    announce_compile([fn])
    t0 = _time.perf_counter()
    if not progress:
        fn(*args)
        return _time.perf_counter() - t0
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    err: list[BaseException] = []

    def target():
        try:
            fn(*args)
        except BaseException as e:  # pragma: no cover - re-raised below
            err.append(e)

    th = threading.Thread(target=target, daemon=True)
    th.start()
    th.join(0.5)
    if th.is_alive():
        with Progress(TextColumn("simulating"), BarColumn(), TextColumn("{task.fields[t]:.1f} / {task.total:.1f} s"),
                      TimeRemainingColumn(), transient=True) as bar:
            task = bar.add_task("sim", total=duration, t=0.0)
            while th.is_alive():
                th.join(0.1)
                bar.update(task, completed=float(info[K.I_PROGRESS]), t=float(info[K.I_PROGRESS]))
    th.join()
    if err:
        raise err[0]
    return _time.perf_counter() - t0


def _stored(out_t: np.ndarray, out_obs: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """The first k stored samples (the buffers themselves when the run filled them, as it does unless it stopped)."""
    if out_t.size == k and out_obs.shape[1] == k:
        return out_t, out_obs
    return out_t[:k].copy(), np.ascontiguousarray(out_obs[:, :k])


def _sel(sel: np.ndarray | None) -> np.ndarray:
    return np.arange(K.NOBS, dtype=np.int64) if sel is None else np.ascontiguousarray(sel, dtype=np.int64)


def weighting_rows(sos: np.ndarray | None) -> np.ndarray:
    """Kernel layout of a weighting filter: one row [b0, b1, b2, a0, a1, a2, z0=0, z1=0] per section.

    Parameters
    ----------
    sos : numpy.ndarray or None
        Second-order sections, shape (n, 6), as :func:`scipy.signal.sosfilt` takes them [-]; None gives no
        rows.

    Returns
    -------
    numpy.ndarray
        Shape (n, 8).
    """
    if sos is None:
        return np.zeros((0, 8))
    rows = np.zeros((sos.shape[0], 8))
    rows[:, :6] = sos
    return rows


def run_adaptive(method: str, sys: PackedSystem, exc: PackedExcitation, duration: float, *, rtol: float,
                 atol: np.ndarray, max_step: float, dt_out: float, settle: float, store: bool, max_steps: int,
                 progress: bool = False, sos: np.ndarray | None = None, sel: np.ndarray | None = None,
                 omit: int = 0, inputs: KernelInputs | None = None) -> RawRun:
    """Run an adaptive kernel: the DP5(4) clone of scipy's RK45 or Hairer's DOP853 (order 8, 7th-order dense output,
    PI step control).

    Parameters
    ----------
    method : {"dp54", "dop853"}
        The integrator [-].
    sys : PackedSystem
        The packed system [-].
    exc : PackedExcitation
        The packed excitation [-].
    duration : float
        End time [s].
    rtol : float
        Relative tolerance [-].
    atol : numpy.ndarray
        Absolute tolerance per state component, in each component's SI unit [-].
    max_step : float
        Largest step [s].
    dt_out : float
        Output (and averaging) interval [s].
    settle : float
        Start of the averaging window [s].
    store : bool
        Store the trajectories [-].
    max_steps : int
        Step limit [-].
    progress : bool, optional
        Show a progress bar for runs longer than half a second [-].
    sos : numpy.ndarray, optional
        ISO 2631 Wk weighting filter sections at ``1/dt_out`` [-] (None: not computed).
    sel : numpy.ndarray, optional
        Indices of the observables to store [-] (default: all).
    omit : int, optional
        Observable groups not to compute (:func:`omit_mask`) [-] (default 0: all).
    inputs : KernelInputs, optional
        ``kernel_inputs(sys, exc, omit, sel, atol=atol, dt_out=dt_out)``, when the caller keeps it for its runs [-].

    Returns
    -------
    RawRun
    """
    if inputs is None:
        inputs = kernel_inputs(sys, exc, omit, sel, atol=atol, dt_out=dt_out)
    model, p, tab, ex, exa, exv, exd, s0, atol_row, dt_row, sel, device = inputs
    n_out = math.floor(duration / dt_out + 1e-9) + 1
    out_t, out_obs = _buffers(store, n_out, sel.size)
    acc, info, sf, ss, bat = _outputs(sys.n)
    filt = _filter_rows(sos, omit)
    rows = K.WS_ROWS_DOP if method == "dop853" else K.WS_ROWS
    args = (model, p, tab, ex, exa, exv, exd, s0, float(duration), float(rtol), atol_row, float(max_step), dt_row,
            float(settle), bool(store), out_t, out_obs, acc, info, sf, ss, bat, filt, sel, int(max_steps),
            _workspace(sys.n, rows))
    info0 = info[0]
    wall = _run(K.entry(method, sys.model, device), args, info0, duration, progress)
    k = int(info0[K.I_NOUT]) if store else 0
    return _raw_run(*_stored(out_t, out_obs, k), acc[0], info0, sf[0], ss[0], wall, dt_out, _filtered(sos, omit), sel,
                    bat[0], omit)


def _raw_run(time, obs, acc, info, s_final, s_settle, wall_s, dt_out, filt_ok, sel, batches, omit) -> RawRun:
    """``RawRun(...)`` with every field given, built without the frozen ``__init__`` (``result._frozen``)."""
    return _frozen(RawRun, time=time, obs=obs, acc=acc, info=info, s_final=s_final, s_settle=s_settle, wall_s=wall_s,
                   dt_out=dt_out, filt_ok=filt_ok, sel=sel, batches=batches, omit=omit)


def run_dp54(sys: PackedSystem, exc: PackedExcitation, duration: float, **kw: Any) -> RawRun:
    """Run the adaptive Dormand-Prince 5(4) kernel (a step-for-step clone of scipy's RK45):
    :func:`run_adaptive` with ``method="dp54"``.

    Parameters
    ----------
    sys : PackedSystem
        The packed system [-].
    exc : PackedExcitation
        The packed excitation [-].
    duration : float
        End time [s].
    **kw
        The keyword arguments of :func:`run_adaptive` (``rtol``, ``atol``, ``max_step`` [s], ``dt_out`` [s]...) [-].

    Returns
    -------
    RawRun
    """
    return run_adaptive("dp54", sys, exc, duration, **kw)


def run_dop853(sys: PackedSystem, exc: PackedExcitation, duration: float, **kw: Any) -> RawRun:
    """Run the adaptive DOP853 kernel (Hairer's dop853): :func:`run_adaptive` with ``method="dop853"``.

    Parameters
    ----------
    sys : PackedSystem
        The packed system [-].
    exc : PackedExcitation
        The packed excitation [-].
    duration : float
        End time [s].
    **kw
        The keyword arguments of :func:`run_adaptive` (``rtol``, ``atol``, ``max_step`` [s], ``dt_out`` [s]...) [-].

    Returns
    -------
    RawRun
    """
    return run_adaptive("dop853", sys, exc, duration, **kw)


def _filtered(sos: np.ndarray | None, omit: int) -> bool:
    """Whether the weighting filter ran: sections given and its group not omitted."""
    return sos is not None and not omit & K.OMIT_AW


class KernelInputs(NamedTuple):
    """The arrays a single run's kernel only reads (:func:`kernel_inputs`), as one-point batches.

    Parameters
    ----------
    model : numpy.ndarray
        MODEL, shape (1,): the packed model code [-].
    p : numpy.ndarray
        P, shape (1, P_SIZE): the packed parameters with the run's omit mask in ``P_OMIT`` (SI unit per entry) [-].
    tab : numpy.ndarray
        TAB: the packed force (and device) table [-].
    ex, exa, exv, exd : numpy.ndarray
        EX, EXA, EXV, EXD: the excitation header [-] and the sampled base acceleration [m/s^2], velocity [m/s] and
        displacement [m].
    s0 : numpy.ndarray
        S0: the initial state (SI unit of each component) [-].
    atol : numpy.ndarray or None
        ATOL, shape (1, n): the absolute tolerance of each state component (adaptive runs; its unit) [-].
    dt_out : numpy.ndarray or None
        DT_OUT, shape (1,): the output interval (adaptive runs) [s].
    sel : numpy.ndarray
        The observable index of each stored signal [-].
    device : bool
        ``p[P_DEV] > 0``: the packing has device tables (which :func:`~magspring.solve.kernels.entry` runs) [-].
    """

    model: np.ndarray
    p: np.ndarray
    tab: np.ndarray
    ex: np.ndarray
    exa: np.ndarray
    exv: np.ndarray
    exd: np.ndarray
    s0: np.ndarray
    atol: np.ndarray | None
    dt_out: np.ndarray | None
    sel: np.ndarray
    device: bool


def kernel_inputs(sys: PackedSystem, exc: PackedExcitation, omit: int = 0, sel: np.ndarray | None = None, *,
                  atol: np.ndarray | None = None, dt_out: float | None = None) -> KernelInputs:
    """The arrays a run's kernel only reads, for a batch of one point (row views of 2-D/3-D arrays).

    ``omit`` goes into the copy of p (``P_OMIT``); the rest are views of the packed arrays where these are writable
    and contiguous (never written), else copies (a read-only array would type a new kernel signature). A caller that
    runs the same packing many times (:func:`magspring.simulate`'s plans) may keep them for its runs: nothing
    writes them.

    Parameters
    ----------
    sys : PackedSystem
        The packed system [-].
    exc : PackedExcitation
        The packed excitation [-].
    omit : int, optional
        Observable groups not to compute (:func:`omit_mask`) [-].
    sel : numpy.ndarray, optional
        Indices of the observables to store [-] (default: all).
    atol : numpy.ndarray, optional
        Absolute tolerance per state component (adaptive runs) [-].
    dt_out : float, optional
        Output interval [s] (adaptive runs).

    Returns
    -------
    KernelInputs
    """
    p = sys.p[None, :].copy()
    p[0, K.P_OMIT] = omit
    return KernelInputs(_model_row(sys.model), p, np.ascontiguousarray(sys.tab[None, :, :]), *_excitation_rows(exc),
                        sys.s0[None, :].copy(), None if atol is None else np.array(atol, dtype=float)[None, :],
                        None if dt_out is None else np.array([float(dt_out)]), _sel(sel), bool(p[0, K.P_DEV] > 0.0))


def _outputs(n: int) -> tuple[np.ndarray, ...]:
    """The arrays a one-point run's kernel writes besides the stored samples: ACC, INFO, SF, SS, BAT (new for each
    run; the kernel initialises what it writes)."""
    return np.zeros(_ACC_SHAPE), np.zeros(_INFO_SHAPE), np.zeros((1, n)), np.zeros((1, n)), np.zeros(_BAT_SHAPE)


_ACC_SHAPE, _INFO_SHAPE, _BAT_SHAPE = (1, K.NACC, K.NOBS), (1, K.I_SIZE), (1, K.NB + 1, K.NBCOL)


def _workspace(n: int, rows: int) -> np.ndarray:
    """``K.workspace(n, rows)`` (a new zeroed scratch array), its shape found once per (n, rows)."""
    shape = _WS_SHAPES.get((n, rows))
    if shape is None:
        shape = _WS_SHAPES[(n, rows)] = K.workspace(n, rows).shape
    return np.zeros(shape)


_WS_SHAPES: dict[tuple[int, int], tuple[int, ...]] = {}


def _filter_rows(sos: np.ndarray | None, omit: int) -> np.ndarray:
    """FILT of a one-point run: new rows for a filter (the kernel keeps the filter's state in them); without one, or
    when the run leaves the weighted acceleration out (``OMIT_AW``: the kernel then never reads FILT), no rows and
    nothing to write (shared)."""
    return _NO_FILTER if not _filtered(sos, omit) else weighting_rows(sos)[None, :, :]


_NO_FILTER = np.zeros((1, 0, 8))  # the FILT of every run without a weighting filter (empty: shared)


def _excitation_rows(exc: PackedExcitation) -> tuple[np.ndarray, ...]:
    """The (1, n) rows EX, EXA, EXV, EXD of a packed excitation (:func:`_read_row`), memoised per packed sinusoid
    (``magspring.solve.api`` shares one packing per Sinusoid; its arrays are tiny and never written: a row is a
    view, which sees any change to its array)."""
    if exc.kind != "sine":
        return _read_row(exc.ex), _read_row(exc.exa), _read_row(exc.exv), _read_row(exc.exd)
    hit = _SINE_ROWS.get(id(exc))
    if hit is not None and hit[0] is exc:
        return hit[1]
    rows = _read_row(exc.ex), _read_row(exc.exa), _read_row(exc.exv), _read_row(exc.exd)
    _SINE_ROWS.put(id(exc), (exc, rows))  # holds the packing, so the id stays its own
    return rows


_SINE_ROWS = BoundedMemo(256)  # id of a packed sinusoid -> (it, its rows)


def _read_row(a: np.ndarray) -> np.ndarray:
    """A (1, n) row of a 1-D array the kernel only reads: a view when the array is writable and contiguous."""
    f = a.flags
    return a[None, :] if f.c_contiguous and f.writeable else np.array(a, dtype=float)[None, :]


_MODEL_ROWS: dict[int, np.ndarray] = {}


def _model_row(model: int) -> np.ndarray:
    """The one-point MODEL array of a model code (shared: the kernels only read it)."""
    row = _MODEL_ROWS.get(model)
    if row is None:
        row = _MODEL_ROWS[model] = np.array([model], dtype=np.int64)
    return row


def run_rk4(sys: PackedSystem, exc: PackedExcitation, duration: float, *, h: float, decim: int, settle: float,
            store: bool, progress: bool = False, sos: np.ndarray | None = None,
            sel: np.ndarray | None = None, omit: int = 0, inputs: KernelInputs | None = None) -> RawRun:
    """Run the fixed-step RK4 kernel with step ``h`` [s], storing every ``decim``-th step.

    Parameters
    ----------
    sys : PackedSystem
        The packed system [-].
    exc : PackedExcitation
        The packed excitation [-].
    duration : float
        End time [s].
    h : float
        Step [s] (the kernel subdivides it locally near the magnets and end stops).
    decim : int
        Output decimation: every ``decim``-th step is an output sample [-].
    settle : float
        Start of the averaging window [s].
    store : bool
        Store the trajectories [-].
    progress : bool, optional
        Show a progress bar for runs longer than half a second [-].
    sos : numpy.ndarray, optional
        ISO 2631 Wk weighting filter sections at ``1/(h decim)`` [-] (None: not computed).
    sel : numpy.ndarray, optional
        Indices of the observables to store [-] (default: all).
    omit : int, optional
        Observable groups not to compute (:func:`omit_mask`) [-] (default 0: all).
    inputs : KernelInputs, optional
        ``kernel_inputs(sys, exc, omit, sel)``, when the caller keeps it for its runs [-].

    Returns
    -------
    RawRun
    """
    if inputs is None:
        inputs = kernel_inputs(sys, exc, omit, sel)
    model, p, tab, ex, exa, exv, exd, s0, _atol, _dt, sel, device = inputs
    nsteps = int(np.floor(duration / h * (1 + 1e-12)))
    n_out = nsteps // decim + 1
    out_t, out_obs = _buffers(store, n_out, sel.size)
    acc, info, sf, ss, bat = _outputs(sys.n)
    filt = _filter_rows(sos, omit)
    args = (model, p, tab, ex, exa, exv, exd, s0, float(duration), np.array([float(h)]),
            np.array([int(decim)], dtype=np.int64), float(settle), bool(store), out_t, out_obs, acc, info, sf, ss, bat,
            filt, sel, _workspace(sys.n, K.WS_ROWS))
    info0 = info[0]
    wall = _run(K.entry("rk4", sys.model, device), args, info0, duration, progress)
    k = int(info0[K.I_NOUT]) if store else 0
    return _raw_run(*_stored(out_t, out_obs, k), acc[0], info0, sf[0], ss[0], wall, h * decim, _filtered(sos, omit),
                    sel, bat[0], omit)
