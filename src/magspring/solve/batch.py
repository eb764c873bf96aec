"""Batched simulation: many (system, excitation) points per compiled call, chunked over threads.

Each point is packed exactly as :func:`magspring.simulate` packs it and integrated by the same kernels, so a point
in a batch gives the same summary metrics as a single run with ``store=False`` (tested). Points that fail
(contact, divergence, the paper's radicand rule) carry their own status; one bad point never stops the batch.
The compiled loop releases the GIL, so chunks run in parallel on threads.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from magspring._validate import check_count
from magspring.errors import InputError
from magspring.excitation.signals import Sinusoid, WhiteNoise
from magspring.result import SimulationResult
from magspring.solve import kernels as K
from magspring.solve.api import (
    MIN_OUTPUT_RATE,
    NEAR_CONTACT_GAP,
    _check_run_options,
    _check_step_budget,
    _forcing_frequency,
    _rk4_grid,
    _sample_interval,
    auto_method,
    check_run_size,
    wk_filter_for,
)
from magspring.solve.assemble import build_result
from magspring.solve.compiled import RawRun, omit_mask, weighting_rows
from magspring.solve.jit import announce_compile, wait_background
from magspring.solve.packing import (
    PackedExcitation,
    PackedSystem,
    initial_state,
    pack_excitation,
    pack_system,
)
from magspring.solve.uncertainty import stochastic_input

__all__ = ["BatchPoint", "run_batch", "run_batches"]


@dataclass(frozen=True)
class BatchPoint:
    """One point of a batch: a system and its excitation.

    Parameters
    ----------
    system : PaperModel, PhysicalModel or QuarterCar
        The suspension, as for :func:`magspring.simulate` [-].
    excitation : Excitation
        Its base motion, as for :func:`magspring.simulate` [-].
    """


    system: Any
    excitation: Any


@dataclass
class _Prepared:
    psys: PackedSystem
    pexc: PackedExcitation
    method: str
    h: float
    decim: int
    dt_out: float
    sos: np.ndarray | None
    note: str
    atol: np.ndarray


def _prepare(pt: BatchPoint, duration: float, method: str, rtol: float, output_rate: float | None,
             atol_scale: float, cache: dict, omit: int, summary: str) -> _Prepared:
    """Pack one point; ``cache`` keeps the packed systems and excitations its points share (one pack each); the
    weighting filter only where the batch's ``omit`` mask (of its ``summary``) keeps the weighted acceleration."""
    try:
        key = ("sys", pt.system)
        psys = cache.get(key)
    except TypeError:  # unhashable system: pack every time
        key, psys = None, None
    if psys is None:
        psys = pack_system(pt.system)
        if key is not None:
            cache[key] = psys
    if isinstance(pt.excitation, WhiteNoise):
        pt.excitation.samples_for(duration)  # refuses a noise record too large to synthesise, before allocating
    sample_dt = _sample_interval(pt.excitation)
    m = method if method != "auto" else auto_method(pt.excitation, psys, rtol)
    if m == "reference":
        raise InputError("method='reference' is not available in batches; use simulate(..., method='reference')")
    if m not in ("dp54", "dop853", "rk4"):  # a method simulate() has but the batch kernels do not: refuse it
        raise InputError(f"method={m!r} is not available in batches yet; use method='dp54', 'dop853' or 'rk4' (or "
                         f"'auto')")
    f_exc = float(pt.excitation.frequency) if isinstance(pt.excitation, Sinusoid) else 0.0
    f_n = float(psys.p[K.P_WN]) / (2 * math.pi)
    f_fast = float(psys.meta.get("fastest_frequency_Hz", f_n))
    rate = output_rate
    if rate is None:
        rate = max(MIN_OUTPUT_RATE, 50.0 * max(f_exc, f_n)) if sample_dt is None else max(
            1.0 / sample_dt, MIN_OUTPUT_RATE)
    dt_out = 1.0 / rate
    h, decim = 0.0, 1
    if m == "rk4":
        h, decim = _rk4_grid(None, sample_dt, f_exc, f_fast, dt_out)
        dt_out = h * decim
    check_run_size(duration, dt_out, m, h=h if m == "rk4" else None, f_excitation=_forcing_frequency(pt.excitation),
                   f_fast=f_fast, sample_dt=sample_dt, store=False)
    # points that drive the same excitation object (a road under many suspensions) share one packed record; the
    # kernels only read it (the key holds the object itself, so its id cannot be reused while the cache lives)
    xkey = ("exc", id(pt.excitation), duration)
    hit = cache.get(xkey)
    if hit is None:
        hit = cache[xkey] = (pt.excitation, pack_excitation(pt.excitation, duration))
    pexc = hit[1]
    psys = replace(psys, s0=initial_state(psys, pexc))
    if pexc.duration_limit is not None and duration > pexc.duration_limit * (1 + 1e-9) + 1e-12:
        raise InputError(
            f"an excitation record covers {pexc.duration_limit:.6g} s but the batch duration is {duration:.6g} s; "
            f"shorten the duration or give a longer record (a longer road, or a lower speed)"
        )
    sos, note = wk_filter_for(1.0 / dt_out, omit, summary)
    return _Prepared(psys, pexc, m, h, decim, dt_out, sos, note, atol_scale * rtol * psys.scales)


def _stack(rows: list[np.ndarray], fill: float = 0.0) -> np.ndarray:
    """Stack 1-D or 2-D arrays into one C-contiguous array, padding to the largest shape."""
    shape = tuple(max(r.shape[i] for r in rows) for i in range(rows[0].ndim))
    out = np.full((len(rows), *shape), fill)
    for k, r in enumerate(rows):
        out[(k, *tuple(slice(0, s) for s in r.shape))] = r
    return np.ascontiguousarray(out)


def _filters(prep: list[_Prepared]) -> np.ndarray:
    rows = [weighting_rows(p.sos) for p in prep]
    ns = max(r.shape[0] for r in rows)
    ident = np.array([1.0, 0, 0, 1.0, 0, 0, 0, 0])
    out = np.empty((len(rows), ns, 8))
    for k, r in enumerate(rows):
        out[k, : r.shape[0]] = r
        out[k, r.shape[0]:] = ident  # identity sections pad shorter designs
        if r.shape[0] == 0:
            out[k] = 0.0  # no filter: zero output (a_w reported as None)
    return out


def _run_chunk(prep: list[_Prepared], duration: float, rtol: float, settle: float, max_step: float,
               max_steps: int, omit: int = 0) -> list[RawRun]:
    n_state = {p.psys.n for p in prep}
    meth = {p.method for p in prep}
    kinds = {(p.psys.model, p.psys.p[K.P_DEV] > 0.0) for p in prep}
    assert len(n_state) == 1 and len(meth) == 1 and len(kinds) == 1
    n = prep[0].psys.n
    npts = len(prep)
    MODEL = np.array([p.psys.model for p in prep], dtype=np.int64)
    P = _stack([p.psys.p for p in prep])
    omits = [omit | (0 if stochastic_input(p.pexc.kind, p.pexc.meta) else K.OMIT_BATCH) for p in prep]
    P[:, K.P_OMIT] = omits
    TAB = _stack([p.psys.tab for p in prep])
    EX = _stack([p.pexc.ex for p in prep])
    EXA = _stack([p.pexc.exa for p in prep])
    EXV = _stack([p.pexc.exv for p in prep])
    EXD = _stack([p.pexc.exd for p in prep])
    S0 = _stack([p.psys.s0 for p in prep])
    ATOL = _stack([p.atol for p in prep])
    DT_OUT = np.array([p.dt_out for p in prep])
    H = np.array([p.h for p in prep])
    DECIM = np.array([p.decim for p in prep], dtype=np.int64)
    FILT = _filters(prep)
    ACC = np.zeros((npts, K.NACC, K.NOBS))
    INFO = np.zeros((npts, K.I_SIZE))
    SF = np.zeros((npts, n))
    SS = np.zeros((npts, n))
    BAT = np.zeros((npts, K.NB + 1, K.NBCOL))
    # one model and device kind per chunk (run_batch groups by them): the entry specialised for the chunk
    fn = K.entry(prep[0].method, *kinds.pop())
    wait_background(fn)  # a second process compiling it on a fresh install (magspring reproduce): load it from there
    if prep[0].method == "rk4":
        fn(MODEL, P, TAB, EX, EXA, EXV, EXD, S0, float(duration), H, DECIM, float(settle), False, np.zeros(1),
           np.zeros((1, 1)), ACC, INFO, SF, SS, BAT, FILT, np.zeros(0, dtype=np.int64), K.workspace(n))
    else:
        fn(MODEL, P, TAB, EX, EXA, EXV, EXD, S0, float(duration), float(rtol), ATOL, float(max_step), DT_OUT,
           float(settle), False, np.zeros(1), np.zeros((1, 1)), ACC, INFO, SF, SS, BAT, FILT,
           np.zeros(0, dtype=np.int64), int(max_steps),
           K.workspace(n, K.WS_ROWS_DOP if prep[0].method == "dop853" else K.WS_ROWS))
    return [RawRun(np.zeros(0), np.zeros((0, 0)), ACC[k], INFO[k], SF[k], SS[k], 0.0, prep[k].dt_out,
                   prep[k].sos is not None and not omit & K.OMIT_AW, np.zeros(0, dtype=np.int64),
                   None if omits[k] & K.OMIT_BATCH else BAT[k], omits[k])
            for k in range(npts)]


_OPTIONS = ("method", "rtol", "output_rate", "settle", "max_step", "max_steps", "chunk_size", "near_contact", "summary",
            "standard_errors")
"""The per-batch keyword arguments of :func:`run_batch` that :func:`run_batches` takes in each job."""


@dataclass
class _Job:
    """One batch planned for execution: its points packed, its chunks (point indices) and its results."""

    pts: list[BatchPoint]
    prep: list[_Prepared]
    dur: float
    rtol: float
    settle: float
    max_step: float
    max_steps: int
    omit: int
    near_contact: float
    tasks: list[list[int]]
    out: list


def _plan(points, duration: float, nw: int, *, method: str = "auto", rtol: float = 1e-8,
          output_rate: float | None = None, settle: float = 0.0, max_step: float = math.inf,
          max_steps: int = 50_000_000, chunk_size: int | None = None, near_contact: float = NEAR_CONTACT_GAP,
          summary: str = "full", standard_errors: bool = True, cache: dict | None = None) -> _Job:
    """Check the arguments of one batch, pack its points and cut them into chunks (:func:`run_batch`); ``cache``
    (:func:`_prepare`'s) may be shared by the batches of one :func:`run_batches` call."""
    dur, rt, st, max_step, max_steps, nc, output_rate = _check_run_options(
        method, summary, duration, rtol, settle, max_step, max_steps, near_contact, output_rate)
    if chunk_size is not None:
        chunk_size = check_count("chunk_size", chunk_size, hint="or chunk_size=None for the automatic size")
    omit = omit_mask(summary) | (0 if standard_errors else K.OMIT_BATCH)
    pts = _points(points)
    cache = {} if cache is None else cache  # systems and excitations shared by many points are packed once
    prep = [_prepare(p, dur, method, rt, output_rate, 1e-3, cache, omit, summary) for p in pts]
    if any(p.method != "rk4" for p in prep):
        _check_step_budget(dur, max_step, max_steps)  # (every adaptive point would stop at max_steps)
    # group points that share a kernel configuration (integrator, state size, model, device tables), keep their order
    groups: dict[tuple, list[int]] = {}
    for i, p in enumerate(prep):
        groups.setdefault((p.method, p.psys.n, p.psys.model, p.psys.p[K.P_DEV] > 0.0), []).append(i)
    announce_compile([K.entry(m, model, dev) for m, _n, model, dev in groups], wait=False)  # each chunk waits
    # ~48 chunks per worker: the last chunk to finish leaves the other threads idle for at most ~1/48 of the run
    cs = chunk_size or max(1, min(64, math.ceil(len(pts) / (48 * nw))))
    # small chunks taken in turn balance the threads when the cost varies across the grid; each chunk strides
    # through its group so that neighbouring (similar-cost) points spread over the chunks
    tasks = []
    for idx in groups.values():
        nch = math.ceil(len(idx) / cs)
        tasks.extend(idx[c::nch] for c in range(nch))
    return _Job(pts, prep, dur, rt, st, max_step, max_steps, omit, nc, tasks, [None] * len(pts))


def _points(points: Any) -> list[BatchPoint]:
    """``points`` as a list of :class:`BatchPoint`, refusing anything but BatchPoints and (system, excitation) pairs."""
    if isinstance(points, (BatchPoint, str, bytes)) or not isinstance(points, Iterable):
        raise InputError(f"points must be a sequence of BatchPoints or (system, excitation) pairs, got "
                         f"{type(points).__name__}; e.g. points=[(system, excitation)]")
    pts = []
    for i, p in enumerate(points):
        if isinstance(p, BatchPoint):
            pts.append(p)
        elif isinstance(p, (tuple, list)) and len(p) == 2:
            pts.append(BatchPoint(*p))
        else:
            raise InputError(f"each point must be a BatchPoint or a (system, excitation) pair, got "
                             f"{type(p).__name__} at index {i}; e.g. points=[(system, excitation), ...]")
    return pts


def _cost(p: _Prepared, duration: float) -> float:
    """Relative cost of one point for the scheduling of :func:`run_batches` [-]: its RK4 steps plus its output
    samples (about as dear as a step each), or for the adaptive methods twice its output samples."""
    if p.method == "rk4" and p.h > 0:
        return duration / p.h * (1.0 + 1.0 / p.decim)
    return 2.0 * duration / p.dt_out


def _execute(jobs: list[_Job], nw: int, on_chunk: Callable[[int, int], None] | None, longest_first: bool) -> None:
    """Run every chunk of ``jobs`` on one pool of ``nw`` threads, filling each job's ``out``."""
    work_items = [(j, ix) for j, job in enumerate(jobs) for ix in job.tasks]
    if longest_first:  # one pool for batches of unequal cost: the dearest chunks first (LPT) keep the threads busy
        work_items.sort(key=lambda w: -sum(_cost(jobs[w[0]].prep[i], jobs[w[0]].dur) for i in w[1]))
    total = sum(len(job.pts) for job in jobs)
    done = 0

    def result(job: _Job, i: int, raw: RawRun) -> SimulationResult:
        pr = job.prep[i]
        info = {"wk_filter": pr.note, "batched": True}
        if pr.method == "rk4":
            info.update({"step_s": pr.h, "output_decimation": pr.decim})
        else:
            info.update({"rtol": job.rtol})
        return build_result(job.pts[i].system, pr.psys, pr.pexc, raw, pr.method, job.dur, job.settle, pr.dt_out,
                            info, near_contact=job.near_contact)

    def work(item: tuple[int, list[int]]):
        # the results are assembled in the worker, right after its compiled call: this Python work (which holds
        # the GIL) then overlaps the other threads' compiled loops (which release it) instead of running alone
        # after all of them (on the Fig. 5 grid the calling thread's serial share of the CPU time fell from 8.8 %
        # to 1.5 %: an Amdahl bound of 1.97x for 2 threads instead of 1.84x; benchmarks/bench_scaling.py)
        j, ix = item
        job = jobs[j]
        raws = _run_chunk([job.prep[i] for i in ix], job.dur, job.rtol, job.settle, job.max_step, job.max_steps,
                          job.omit)
        return j, ix, [result(job, i, raw) for i, raw in zip(ix, raws, strict=True)]

    with ThreadPoolExecutor(max_workers=nw) as pool:
        for j, ix, chunk in pool.map(work, work_items):
            for i, r in zip(ix, chunk, strict=True):
                jobs[j].out[i] = r
            done += len(ix)
            if on_chunk is not None:
                on_chunk(done, total)


def _workers(workers: int | None) -> int:
    if workers is None:
        return int(os.cpu_count() or 1)
    return check_count("workers", workers, hint="or workers=None for one per CPU")


def run_batch(
    points: Sequence[BatchPoint | tuple[Any, Any]],
    duration: float,
    *,
    method: str = "auto",
    rtol: float = 1e-8,
    output_rate: float | None = None,
    settle: float = 0.0,
    max_step: float = math.inf,
    max_steps: int = 50_000_000,
    workers: int | None = None,
    chunk_size: int | None = None,
    on_chunk: Callable[[int, int], None] | None = None,
    near_contact: float = NEAR_CONTACT_GAP,
    summary: str = "full",
    standard_errors: bool = True,
) -> list[SimulationResult]:
    """Simulate many points; return one trajectory-free :class:`SimulationResult` per point, in order.

    Parameters
    ----------
    points : sequence of BatchPoint or (system, excitation)
        The parameter points [-]: each a BatchPoint or a (system, excitation) tuple or list.
    duration : float
        Simulated time of every point [s].
    method : {"auto", "dp54", "dop853", "rk4"}, optional
        Integrator (as :func:`magspring.simulate`, ``"auto"`` by :func:`magspring.solve.api.auto_method`; no
        "reference" in batches) [-].
    rtol : float, optional
        Relative tolerance [-], at least 100 machine epsilons (absolute tolerances as simulate's defaults).
    output_rate : float, optional
        Sample rate of the metrics [Hz] (default as :func:`magspring.simulate`).
    settle : float, optional
        Start of the averaging window [s].
    max_step : float, optional
        Largest adaptive step [s].
    max_steps : int, optional
        Step limit per point [-], an int >= 1 (a ``max_step`` that cannot cover the duration in that many steps is
        refused).
    workers : int, optional
        Threads, an int >= 1 (default None: the number of CPUs) [-].
    chunk_size : int, optional
        Points per compiled call, an int >= 1 (default None: enough for several chunks per worker) [-].
    on_chunk : callable, optional
        Called as ``on_chunk(done, total)`` after each chunk (progress bars) [-].
    near_contact : float, optional
        Near-contact threshold [m] (as :func:`magspring.simulate`; default 1 mm).
    summary : {"full", "power", "unweighted"}, optional
        What each point's summary covers (:data:`magspring.solve.compiled.SUMMARIES`) [-]: ``"power"`` (the mean
        powers, ledger, gaps and event counts) skips the right-hand side at the output samples; ``"unweighted"``
        skips the ISO 2631 weighting filter (no a_w, VDV, crest factor or ISO comfort band).
    standard_errors : bool, optional
        Whether random input gets the batch-means standard errors of its time averages (``*_se`` keys,
        :mod:`magspring.solve.uncertainty`) [-]; False skips their batch sums (the values are unchanged).

    Returns
    -------
    list of SimulationResult
        Summary metrics, ledger, status and message of every point (``time`` and ``signals`` empty).
    """
    nw = _workers(workers)
    job = _plan(points, duration, nw, method=method, rtol=rtol, output_rate=output_rate, settle=settle,
                max_step=max_step, max_steps=max_steps, chunk_size=chunk_size, near_contact=near_contact,
                summary=summary, standard_errors=standard_errors)
    if not job.pts:
        return []
    _execute([job], nw, on_chunk, longest_first=False)
    return job.out  # every slot is filled: each point is in exactly one task


def run_batches(
    jobs: Sequence[tuple[Sequence[BatchPoint | tuple[Any, Any]], float, Mapping[str, Any]]],
    *,
    workers: int | None = None,
    on_chunk: Callable[[int, int], None] | None = None,
) -> list[list[SimulationResult]]:
    """Run several batches (each with its own duration and options) on one pool of threads.

    Each job ``(points, duration, options)`` gives exactly what ``run_batch(points, duration, **options)`` gives
    (the same packing, kernels and summaries: every point is integrated on its own, so the results do not depend on
    which chunk or thread ran it). What differs is the scheduling: the chunks of every job share one pool, dearest
    first (estimated from each point's steps and output samples), so batches of a few points of unequal cost (a
    road at several speeds, each speed its own duration) keep every thread busy instead of running one after the
    other, each leaving threads idle.

    Parameters
    ----------
    jobs : sequence of (points, duration, options)
        ``points`` as :func:`run_batch`'s [-], ``duration`` its simulated time [s] and ``options`` a mapping of
        :func:`run_batch`'s per-batch keywords (``method``, ``rtol``, ``output_rate``, ``settle``, ``max_step``,
        ``max_steps``, ``chunk_size``, ``near_contact``, ``summary``, ``standard_errors``) [-].
    workers : int, optional
        Threads, an int >= 1 (default None: the number of CPUs) [-].
    on_chunk : callable, optional
        Called as ``on_chunk(done, total)`` after each chunk, counting the points of every job [-].

    Returns
    -------
    list of list of SimulationResult
        One list per job, in order, as :func:`run_batch` returns it [-].

    Raises
    ------
    InputError
        For an option :func:`run_batch` does not take per batch, or any argument :func:`run_batch` refuses.
    """
    nw = _workers(workers)
    planned, cache = [], {}  # one packing of each system and excitation (and duration) for every job
    for points, duration, options in jobs:
        bad = sorted(set(options) - set(_OPTIONS))
        if bad:
            raise InputError(f"run_batches job options {bad} are not per-batch options of run_batch; use "
                             f"{', '.join(_OPTIONS)} (workers and on_chunk are arguments of run_batches)")
        planned.append(_plan(points, duration, nw, **options, cache=cache))
    _execute([j for j in planned if j.pts], nw, on_chunk, longest_first=True)
    return [j.out for j in planned]
