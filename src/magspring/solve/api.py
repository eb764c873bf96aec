"""``magspring.simulate``: the one entry point from a system and an excitation to a SimulationResult."""

from __future__ import annotations

import math
import warnings
from dataclasses import replace
from functools import lru_cache
from typing import Any, NamedTuple

import numpy as np

from magspring._text import fmt_bytes
from magspring._validate import (
    check_atol,
    check_choice,
    check_count,
    check_max_step,
    check_names,
    check_nonnegative,
    check_positive,
)
from magspring.errors import InputError
from magspring.excitation.signals import Combined, Excitation, SampledSignal, Sinusoid, WhiteNoise
from magspring.result import SIGNALS, SimulationResult
from magspring.solve import kernels as K
from magspring.solve._memo import MISSING, BoundedMemo, ObjectMemo
from magspring.solve.assemble import _NAMES, _constants, build_result
from magspring.solve.compiled import SUMMARIES, KernelInputs, kernel_inputs, omit_mask, run_dop853, run_dp54, run_rk4
from magspring.solve.packing import (
    PackedExcitation,
    PackedSystem,
    initial_state,
    pack_excitation,
    shared_pack,
)
from magspring.solve.uncertainty import stochastic_input

__all__ = ["AUTO_DOP853_RTOL", "MAX_RUN_WORK", "MAX_STORED_BYTES", "METHODS", "MIN_STEPS_PER_PERIOD",
           "NEAR_CONTACT_GAP", "auto_method", "check_run_size", "simulate"]

METHODS: tuple[str, ...] = ("auto", "dp54", "dop853", "rk4", "reference")
"""Integrators: ``auto`` (:func:`auto_method`: DOP853 or DP5(4) for sinusoids, RK4 for sampled inputs), ``dp54``
(compiled scipy-RK45 clone, the verification mode), ``dop853`` (compiled DOP853 of Hairer, order 8 with a
7th-order dense output), ``rk4`` (compiled fixed step), ``reference`` (scipy solve_ivp RK45 with a Python
right-hand side)."""

AUTO_DOP853_RTOL: float = 1e-6
"""Loosest rtol [-] at which ``method="auto"`` picks DOP853 for a sinusoid on a smooth system (:func:`auto_method`)."""


def simulate(
    system,
    excitation: Excitation,
    duration: float,
    *,
    method: str = "auto",
    rtol: float = 1e-8,
    atol: float | np.ndarray | None = None,
    output_rate: float | None = None,
    settle: float = 0.0,
    store: bool = True,
    max_step: float = math.inf,
    step: float | None = None,
    max_steps: int = 50_000_000,
    progress: bool = False,
    signals: tuple[str, ...] | list[str] | None = None,
    near_contact: float = 1e-3,
    summary: str = "full",
) -> SimulationResult:
    """Simulate ``system`` driven by ``excitation`` for ``duration`` seconds.

    Parameters
    ----------
    system : PaperModel, PhysicalModel or QuarterCar
        The suspension (paper Eq. 10 as printed, the physical 1-DOF model, or the 2-DOF quarter car) [-].
    excitation : Sinusoid, WhiteNoise, SampledSignal or Combined
        Base motion (see :mod:`magspring.excitation.signals`); a road at speed is a SampledSignal. [-]
    duration : float
        Simulated time [s], > 0.
    method : {"auto", "dp54", "dop853", "rk4", "reference"}, optional
        Integrator (:data:`METHODS`; ``"auto"`` chooses by :func:`auto_method`) [-].
    rtol : float, optional
        Relative tolerance of the adaptive integrators [-] (default 1e-8).
    atol : float or array_like, optional
        Absolute tolerance, one value for every state component or one per component (SI units of each
        state). Default: ``1e-3 * rtol`` times each component's scale (travel [m], travel x natural frequency
        [m/s], m g L [J] for the energy integrals).
    output_rate : float, optional
        Rate [Hz] of the stored samples and of the sample-based metrics. Default: 50 samples per period of the
        faster of the excitation and the natural frequency for sinusoids, the input's sample rate for sampled
        inputs; at least :data:`MIN_OUTPUT_RATE` (256 Hz) in both cases.

    settle : float, optional
        Start of the averaging window [s]: means, RMS, peaks and the energy ledger cover ``[settle, end]``.
    store : bool, optional
        Keep the trajectories (False: summary metrics only, as in sweeps) [-].
    max_step : float, optional
        Largest adaptive step [s].
    step : float, optional
        RK4 step [s], shorter than the duration; default the input's sample interval (sampled inputs) or 1/(100 f)
        for sinusoids.
    max_steps : int, optional
        Step limit of the adaptive integrator [-], an int >= 1; a run whose ``max_step`` cannot cover the duration
        in that many steps is refused.
    progress : bool, optional
        Show a progress bar when the run takes longer than half a second [-].
    signals : sequence of str, optional
        Names of the signals to store (default: all that apply; see :data:`magspring.result.SIGNALS`) [-]. Storing
        fewer saves memory on long runs; summary metrics are unaffected.
    near_contact : float, optional
        Near-contact threshold [m] (default :data:`NEAR_CONTACT_GAP`, 1 mm): a run whose closest approach to a
        fixed magnet (``summary["gap_margin_m"]``, over the averaging window, on the output samples) is below it
        gets ``summary["near_contact"] = True``, the flag ``"near-contact"`` in ``result.flags`` and a message
        that names the distance and the peak magnet force; its status stays ``"ok"``.
    summary : {"full", "power", "unweighted"}, optional
        What the summary covers (:data:`magspring.solve.compiled.SUMMARIES`) [-]: ``"full"`` (default) every
        metric; ``"power"`` the mean powers, ledger, gaps, Eq. 11/13 powers and event counts, without the
        acceleration, a_w and comfort metrics and the peak electrical power (each needs the right-hand side at
        every sample), so that the compiled integrators skip the right-hand side at the output samples (pair it
        with ``store=False`` or a short ``signals=``; the adaptive integrators' samples then rotate a sinusoid's
        cos and sin from sample to sample, so its base acceleration, Eq. 11 power and road agree with the full
        run's to ~1e-14 of their size, all else exactly); ``"unweighted"`` every metric but the ISO 2631
        Wk-weighted ones (a_w, VDV, crest factor, ISO comfort band), skipping the weighting filter. A summary
        leaves out only what no stored signal needs: the default ``store=True`` stores every signal, so its
        summary is the full one whatever ``summary`` says, and a stored signal brings back the metrics of its
        group (``signals=("body_acceleration",)`` the acceleration metrics).

    Returns
    -------
    SimulationResult
        Status, signals, summary metrics, energy ledger and provenance.

    Raises
    ------
    InputError
        Invalid arguments, or a request too large to carry out (:func:`check_run_size`: more than
        :data:`MAX_STORED_BYTES` of stored trajectories or :data:`MAX_RUN_WORK` steps + samples; a noise record
        above :data:`magspring.excitation.signals.MAX_RECORD_SAMPLES`), refused before anything is allocated.

    Examples
    --------
    >>> import magspring as ms
    >>> sys = ms.PhysicalModel.from_preset("paper-n52")
    >>> res = ms.simulate(sys, ms.Sinusoid(frequency=2.0, amplitude=1.0), 5.0)
    >>> res.status
    'ok'
    """
    key = _plan_key(system, excitation, duration, method, rtol, atol, output_rate, settle, store, max_step, step,
                    signals, near_contact, summary, max_steps)
    plan = _PLANS.get(key) if key is not None else None
    psys = None
    if plan is not None:  # arguments validated before: the same plan, if the system and sinusoid are those it has
        psys = shared_pack(system)  # (replays the packing's warnings, as on every run)
        if plan.psys is not psys or plan.pexc is not _packed_sine(excitation):
            plan = None  # another object under a recycled id
    if plan is None:
        plan = _plan(system, excitation, duration, method, rtol, atol, output_rate, settle, store, max_step, step,
                     signals, near_contact, summary, max_steps, psys=psys)
        if key is not None:
            _PLANS.put(key, plan)
    st, nc = float(settle), float(near_contact)  # (what the checks return: -0.0 and 0.0 share a plan, not a value)
    method, run_sys, pexc, dur, sel, omit = plan.method, plan.run_sys, plan.pexc, plan.duration, plan.sel, plan.omit
    if method == "rk4":
        h, decim = plan.h, plan.decim
        raw = run_rk4(run_sys, pexc, dur, h=h, decim=decim, settle=st, store=store, progress=progress, sos=plan.sos,
                      sel=sel, omit=omit, inputs=plan.inputs)
        solver_info: dict[str, Any] = {"step_s": h, "output_decimation": decim,
                                       "steps_per_sample": (round(pexc.sample_dt / h) if pexc.sample_dt else None),
                                       "local_substeps": int(raw.info[K.I_SUBSTEPS])}
    elif method == "reference":
        from magspring.solve.reference import run_reference

        raw = run_reference(run_sys, pexc, dur, rtol=plan.rtol, atol=plan.atol, max_step=plan.max_step,
                            dt_out=plan.dt_out, settle=st, store=store, sos=plan.sos, sel=sel)
        solver_info = {"rtol": plan.rtol, "atol": plan.atol.tolist(), "solver": "scipy.integrate.solve_ivp RK45"}
    else:
        run = run_dop853 if method == "dop853" else run_dp54
        raw = run(run_sys, pexc, dur, rtol=plan.rtol, atol=plan.atol, max_step=plan.max_step, dt_out=plan.dt_out,
                  settle=st, store=store, max_steps=int(max_steps), progress=progress, sos=plan.sos, sel=sel,
                  omit=omit, inputs=plan.inputs)
        solver_info = {"rtol": plan.rtol, "atol": plan.atol.tolist()}
        if method == "dop853":
            solver_info["solver"] = "compiled DOP853 (Hairer's dop853)"
    solver_info["wk_filter"] = plan.wk_note
    return build_result(system, run_sys, pexc, raw, method, dur, st, plan.dt_out, solver_info, near_contact=nc,
                        constants=plan.constants)


class _Plan(NamedTuple):
    """What :func:`simulate` derives from its arguments before the run (:func:`_plan`)."""

    psys: PackedSystem  # the shared packing of the system
    pexc: PackedExcitation  # the packed excitation
    run_sys: PackedSystem  # the packing the run starts from (the quarter car's initial state on its input)
    method: str  # the integrator ("auto" resolved)
    duration: float  # [s]
    rtol: float  # [-]
    atol: np.ndarray  # absolute tolerance of each state component (shared by the plan's runs: the kernels read it)
    max_step: float  # [s]
    dt_out: float  # output interval [s]
    h: float | None  # RK4 step [s]
    decim: int | None  # RK4 output decimation [-]
    sel: np.ndarray | None  # observable index of each stored signal (None: all)
    omit: int  # observable groups not computed (compiled.omit_mask)
    sos: np.ndarray | None  # Wk weighting filter sections
    wk_note: str  # what the Wk filter is, or why not computed
    inputs: KernelInputs | None  # the arrays the compiled kernel only reads (compiled.kernel_inputs)
    constants: Any  # what the summary and the ledger read from the packing (assemble._constants)


_PLANS = BoundedMemo(64)  # argument set -> its _Plan (each holds its packing, like packing._PACKS)


def _plan_key(system, excitation, duration, method, rtol, atol, output_rate, settle, store, max_step, step, signals,
              near_contact, summary, max_steps) -> tuple | None:
    """The memo key of :func:`_plan`'s arguments for a run of a :class:`Sinusoid` with the default ``atol`` (None for
    any other run: its plan is derived afresh). The system and the sinusoid enter by ``id`` (a hit is used only if
    they are the objects the plan was made for); each number with its type (``5`` and ``5.0`` validate differently);
    the module limits the checks read, too. Unhashable arguments give None (the checks then say what is wrong)."""
    if type(excitation) is not Sinusoid or atol is not None:
        return None
    if signals is not None:
        if isinstance(signals, str):
            signals = (signals,)
        elif type(signals) is list:
            signals = tuple(signals)
        elif type(signals) is not tuple:
            return None  # an iterator: read once, by the checks
    try:
        key = (id(system), id(excitation), method, summary, signals, store, type(duration), duration, type(rtol), rtol,
               type(output_rate), output_rate, type(settle), settle, type(max_step), max_step, type(step), step,
               type(near_contact), near_contact, type(max_steps), max_steps, MAX_STORED_BYTES, MAX_RUN_WORK,
               MIN_STEPS_PER_PERIOD, AUTO_DOP853_RTOL, MIN_OUTPUT_RATE)
        hash(key)
    except TypeError:
        return None
    return key


def _plan(system, excitation, duration, method, rtol, atol, output_rate, settle, store, max_step, step, signals,
          near_contact, summary, max_steps=50_000_000, *, psys: PackedSystem | None = None) -> _Plan:
    """Validate :func:`simulate`'s arguments (raising :class:`~magspring.errors.InputError` for the first that is
    wrong) and derive the run's integrator, grid, tolerances, packing and output selection (``psys``: the shared
    packing, when the caller has it)."""
    dur, rt, _st, mx, n_steps, _nc, output_rate = _check_run_options(method, summary, duration, rtol, settle,
                                                                    max_step, max_steps, near_contact, output_rate)
    if not isinstance(excitation, Excitation):
        raise InputError(
            f"excitation must be a magspring excitation (Sinusoid, WhiteNoise, SampledSignal, combine(...)), "
            f"got {type(excitation).__name__}"
        )
    if signals is None:
        sel = None
    else:
        signals = check_names("signals", signals, SIGNALS, example="signals=['gap', 'electrical_power']")
        sel = _selection(signals)
    if psys is None:
        psys = shared_pack(system, stacklevel=4)  # memoised per system object (read only here); its warnings
        # point at simulate's caller
    if sel is not None:
        _warn_unstored(signals, store, _constants(psys).irrelevant)
    if isinstance(excitation, WhiteNoise) and output_rate is not None and excitation.band > output_rate / 2:
        raise InputError(
            f"noise band {excitation.band:g} Hz is above the Nyquist rate of the requested output_rate "
            f"{output_rate:g} Hz; raise output_rate above {2 * excitation.band:g} Hz or lower the band"
        )
    if isinstance(excitation, WhiteNoise):
        excitation.samples_for(dur)  # refuses a noise record too large to synthesise, before allocating it
    sample_dt = _sample_interval(excitation)
    if method == "auto":
        method = auto_method(excitation, psys, rt)
    if method in ("dp54", "dop853"):
        _check_step_budget(dur, mx, n_steps)
        if step is not None:
            warnings.warn(f"step={step!r} is the fixed step of method='rk4'; the {method} run ignores it (bound its "
                          f"steps with max_step=, or pass method='rk4')", UserWarning, stacklevel=3)
    if method == "rk4" and step is not None:
        hs = check_positive("step", step, "[s]")
        if hs >= dur:
            raise InputError(f"the RK4 step ({hs:g} s) must be shorter than the duration ({dur:g} s); give a fraction "
                             f"of the shortest period, or step=None for the default (1/(100 f) for a sinusoid)")
    f_exc = float(excitation.frequency) if isinstance(excitation, Sinusoid) else 0.0
    f_n = float(psys.p[K.P_WN]) / (2 * math.pi)
    f_fast = float(psys.meta.get("fastest_frequency_Hz", f_n))
    if output_rate is None:
        if sample_dt is None:
            output_rate = max(MIN_OUTPUT_RATE, 50.0 * max(f_exc, f_n))
        else:
            output_rate = max(1.0 / sample_dt, MIN_OUTPUT_RATE)
    out_rate = check_positive("output_rate", output_rate, "[Hz]")
    dt_out = 1.0 / out_rate
    h = decim = None
    if method == "rk4":
        h, decim = _rk4_grid(step, sample_dt, f_exc, f_fast, dt_out)
        dt_out = h * decim
    check_run_size(dur, dt_out, method, h=h, f_excitation=_forcing_frequency(excitation), f_fast=f_fast,
                   sample_dt=sample_dt, store=store, n_signals=K.NOBS if sel is None else int(sel.size))
    pexc = _packed_sine(excitation) if type(excitation) is Sinusoid else pack_excitation(excitation, dur)
    run_sys = psys
    if psys.model != K.MODEL_1DOF:  # the 1-DOF models start from the packed state (initial_state is a copy of it)
        run_sys = replace(psys, s0=initial_state(psys, pexc))
    if pexc.duration_limit is not None and dur > pexc.duration_limit * (1 + 1e-9) + 1e-12:
        raise InputError(
            f"the excitation record covers {pexc.duration_limit:.6g} s but a duration of {dur:.6g} s was "
            f"requested; shorten the run, or use a longer record (for a road: a longer profile, or a lower speed)"
        )
    if atol is None:
        atol_vec = 1e-3 * rt * psys.scales
    else:
        atol_vec = check_atol(atol, run_sys.s0.size, psys.state_names)
    omit = (_omit(summary, signals if sel is not None else None, bool(store), stochastic_input(pexc.kind, pexc.meta))
            if method != "reference" else 0)
    sos, wk_note = wk_filter_for(1.0 / dt_out if method == "rk4" else out_rate, omit, summary)
    if method == "reference":
        inputs = None
    elif method == "rk4":
        inputs = kernel_inputs(run_sys, pexc, omit, sel)
    else:
        inputs = kernel_inputs(run_sys, pexc, omit, sel, atol=atol_vec, dt_out=dt_out)
    return _Plan(psys, pexc, run_sys, method, dur, rt, atol_vec, mx, dt_out, h, decim, sel, omit, sos,
                 wk_note, inputs, _constants(run_sys))


def _warn_unstored(signals: tuple, store: bool, irrelevant: frozenset[str]) -> None:
    """Warn (at simulate's caller) about requested signals a run will not store: all of them with
    ``store=False``, else those that do not apply to the system (a tyre on a 1-DOF model, a coil current without a
    coil circuit, the Eq. 9 radicand under another damping law)."""
    if not store:
        warnings.warn(f"signals={list(signals)} has no effect with store=False (nothing is stored); pass "
                      f"store=True to keep them", UserWarning, stacklevel=4)
        return
    absent = [x for x in signals if x in irrelevant]
    if absent:
        warnings.warn(f"signals {absent} do not apply to this system and are not stored; signals that do not apply "
                      f"to it: {sorted(irrelevant)}", UserWarning, stacklevel=4)


@lru_cache(maxsize=256)
def _selection(signals: tuple) -> np.ndarray:
    """Observable index of each stored signal, memoised per tuple of names (the kernels only read it)."""
    bad = [x for x in signals if x not in SIGNALS]
    if bad:
        raise InputError(f"unknown signal(s) {bad}; valid signals: {', '.join(SIGNALS)}")
    return np.array([_NAMES.index(x) for x in signals], dtype=np.int64)


@lru_cache(maxsize=256)
def _omit(summary: str, signals: tuple | None, store: bool, stochastic: bool) -> int:
    """:func:`~magspring.solve.compiled.omit_mask` of a run, memoised per (summary, signal names, store, random)."""
    return omit_mask(summary, None if signals is None else _selection(signals), store, stochastic)


_SINES = ObjectMemo(256)  # sinusoid -> its PackedExcitation


def _packed_sine(excitation: Sinusoid) -> PackedExcitation:
    """:func:`pack_excitation` of a sinusoid (frozen; its packing does not depend on the duration), memoised per
    object like :func:`magspring.solve.packing.shared_pack`: shared by its runs, which only read it (the kernels
    read the header, :func:`build_result` copies the metadata)."""
    packed = _SINES.lookup(excitation)
    if packed is MISSING:
        packed = pack_excitation(excitation, 0.0)
        _SINES.store(excitation, packed)  # (not weak-referenceable: no memo)
    return packed


def auto_method(excitation: Excitation, psys, rtol: float) -> str:
    """The integrator ``method="auto"`` runs: ``"dop853"``, ``"dp54"`` or ``"rk4"``.

    * Sampled inputs (noise, roads, a sinusoid combined with a record) -> ``"rk4"`` at the sample rate: the input is
      piecewise linear between samples, so a high order buys nothing and the fixed grid steps on its kinks.
    * A pure :class:`~magspring.excitation.signals.Sinusoid` on a smooth system at ``rtol <=``
      :data:`AUTO_DOP853_RTOL` (1e-6) -> ``"dop853"``; otherwise ``"dp54"``.

    Smooth means a closed-form force law (the paper's Eq. 1, the dipole law, the polynomial baseline) with no device
    tables, no end stops (their force is piecewise) and no friction. The tabulated exact force (the physical
    default, which also carries device tables and friction) is a cubic spline in ``sqrt(gap)`` whose higher
    derivatives jump at the nodes: DOP853 then rejects about a third of its steps and needs more evaluations than
    DP5(4) (20 s at 10 Hz / 10 m/s^2, rtol 1e-6: 74,976 against 53,432; scipy's DOP853 73,241), so those runs keep
    DP5(4).

    The threshold, measured on the paper model (Eq. 10, 20 s at 10 Hz / 10 m/s^2; error = largest gap error on the
    output samples against rtol 1e-13): DP5(4) at rtol 1e-4, 1e-5, 1e-6, 1e-8 needs 9,656, 16,718, 26,288, 49,346
    evaluations for errors 4.8e-7, 4.4e-8, 4.9e-9, 5.3e-11 m; DOP853 at the same rtol 9,460, 12,471, 15,285,
    27,546 for 8.3e-7, 4.7e-8, 9.4e-9, 7.1e-11 m (its 7th-order dense output included: 3 more evaluations on every
    step that holds an output sample). At 1e-4 DOP853 needs as many evaluations for 1.7x the error; at about equal
    error 0.75x at 1e-5, 0.79x at 1e-6 (its rtol 1e-7: 20,790 for 7.8e-10 m) and 0.73x at 1e-8 (its 1e-9: 36,247
    for 5.6e-12 m); at the same rtol 0.58x and 0.56x for up to twice DP5(4)'s error (DP5(4) propagates its
    5th-order solution under a 4th-order error estimate, so it lands further inside its tolerance). The rule
    switches at 1e-6, a decade inside the crossover; benchmarks/bench_dop853.py measures evaluations, times and errors.

    Parameters
    ----------
    excitation : Excitation
        The base motion [-].
    psys : PackedSystem
        The packed system (:func:`magspring.solve.packing.pack_system`) [-].
    rtol : float
        Relative tolerance of the run [-].

    Returns
    -------
    str
    """
    if not isinstance(excitation, Sinusoid):
        return "rk4"
    p = psys.p
    smooth = (int(p[K.P_LAW]) in (K.LAW_PAPER, K.LAW_DIPOLE, K.LAW_POLY) and p[K.P_DEV] <= 0.0
              and p[K.P_KB] <= 0.0 and p[K.P_FRT] <= 0.0)
    return "dop853" if smooth and rtol <= AUTO_DOP853_RTOL else "dp54"


MIN_OUTPUT_RATE = 256.0
"""Default lowest output rate [Hz]: the ISO 2631 Wk filter is accurate to 0.5 % at 256 Hz."""

NEAR_CONTACT_GAP = 1e-3
"""Default near-contact threshold [m]: a run that comes closer than this to a fixed magnet (without touching it)
is flagged ``"near-contact"`` (``summary["near_contact"]``, ``result.flags``, the message)."""


_MIN_RTOL = 100 * float(np.finfo(float).eps)


def _check_run_options(method: Any, summary: Any, duration: Any, rtol: Any, settle: Any, max_step: Any,
                      max_steps: Any, near_contact: Any, output_rate: Any) -> tuple:
    """The run options :func:`simulate` and ``run_batch`` share, checked (the first wrong one raises InputError):
    ``method``, ``summary``, ``duration`` [s] > 0, ``rtol`` [-] (:func:`_check_rtol`), ``settle`` [s] in [0,
    duration), ``max_step`` [s] > 0, ``max_steps`` an int >= 1, ``near_contact`` [m] >= 0, ``output_rate`` [Hz] > 0
    or None; returns (duration, rtol, settle, max_step, max_steps, near_contact, output_rate) as checked."""
    check_choice("method", method, METHODS)
    check_choice("summary", summary, SUMMARIES)
    dur = check_positive("duration", duration, "[s]")
    rt = _check_rtol(rtol)
    st = check_nonnegative("settle", settle, "[s]")
    if st >= dur:
        raise InputError(f"settle ({st} s) must be shorter than the duration ({dur} s)")
    mx = check_max_step(max_step)
    n_steps = check_count("max_steps", max_steps, hint="e.g. max_steps=50_000_000 (the default)")
    nc = check_nonnegative("near_contact", near_contact, "[m]")
    if output_rate is not None:
        output_rate = check_positive("output_rate", output_rate, "[Hz]")
    return dur, rt, st, mx, n_steps, nc, output_rate


def _check_rtol(rtol: Any) -> float:
    """``rtol`` [-] as a float: finite, > 0 and at least 100 machine epsilons (:func:`simulate`, ``run_batch``)."""
    rt = check_positive("rtol", rtol, "[-]")
    if rt < _MIN_RTOL:
        raise InputError(f"rtol must be >= {_MIN_RTOL:.3g} (100 machine epsilons), got {rtol!r}; give rtol=1e-12 "
                         f"or looser")
    return rt


def _check_step_budget(duration: float, max_step: float, max_steps: int) -> None:
    """Refuse an adaptive run whose ``max_step`` [s] cannot cover ``duration`` [s] within ``max_steps`` steps.

    Every step is at most ``max_step`` long, so ``duration / max_step`` is a true lower bound of the steps; above
    ``max_steps`` the run could only stop early with status ``"max-steps"`` (or an earlier event).
    """
    need = duration / max_step
    if need > max_steps * (1.0 + 1e-9):
        raise InputError(f"max_step={max_step:g} s over a duration of {duration:g} s needs at least {need:.4g} steps, "
                         f"above max_steps={max_steps}: raise max_steps or max_step, or shorten the duration")


def wk_filter_for(fs: float, omit: int, summary: str) -> tuple[np.ndarray | None, str]:
    """The Wk weighting filter of a run at the output rate ``fs`` [Hz] (:func:`_wk_filter`), or None with the reason
    when the run leaves the weighted acceleration out (``omit`` has ``OMIT_AW``: the kernels never read the filter
    then, so it is not designed; a design costs ~40 ms at each new rate)."""
    if omit & K.OMIT_AW:
        return None, f"not computed: summary={summary!r} does not read the ISO 2631-1 weighted acceleration"
    return _wk_filter(fs)


@lru_cache(maxsize=64)
def _wk_filter(fs: float) -> tuple[np.ndarray | None, str]:
    """Wk weighting filter at the output rate (None, with the reason, when fs is too low for it); the sections
    are the designed filter's own read-only array, memoised per rate."""
    from magspring.metrics.comfort import weighting_filter

    try:
        wf = weighting_filter(fs, "Wk")
    except InputError as exc:
        return None, f"not computed: {exc}"
    return np.asarray(wf.sos), f"ISO 2631-1 Wk, {wf.design} design at {fs:g} Hz, max error {wf.max_error:.2%}"


def _rk4_grid(step, sample_dt: float | None, f_exc: float, f_fast: float, dt_out: float) -> tuple[float, int]:
    """RK4 step: the user's, or the input's sample interval subdivided so that omega_fast h <= 0.25, the kernel's
    local bound (h <= 1 / (8 pi f_fast) on the fastest mode about the static point: RK4 amplitude error per cycle
    below 1e-5; a coil's current decay R/L counts as (R/L) / 8, see ``coil_step_omega``); for
    sinusoids h = 1 / (100 max(f, f_fast)). Where the spring is stiffer (near the magnets, on an end stop) the
    kernel subdivides each grid step so that omega h <= 0.25 holds at both of its ends. ``sample_dt`` is the
    input's sample interval [s] (None for a pure sinusoid)."""
    if step is not None:
        h = check_positive("step", step, "[s]")
        if sample_dt is not None:
            ratio = sample_dt / h
            if abs(ratio - round(ratio)) > 1e-9 * ratio:
                raise InputError(
                    f"the RK4 step {h:g} s must divide the input's sample interval {sample_dt:g} s"
                )
    elif sample_dt is not None:
        sub = max(1, math.ceil(sample_dt * max(8.0 * math.pi * f_fast, 1.0 / dt_out) - 1e-9))
        h = float(sample_dt) / sub
    else:
        h = 1.0 / (100.0 * max(f_exc, f_fast, 1.0))
    decim = max(1, round(dt_out / h))
    return h, int(decim)


def _sample_interval(excitation) -> float | None:
    """Sample interval [s] of the sampled part of an excitation (None for a pure sinusoid), without packing it."""
    if isinstance(excitation, WhiteNoise):
        return 1.0 / excitation.fs
    if isinstance(excitation, SampledSignal):
        return float(excitation.dt)
    if isinstance(excitation, Combined):
        return float(excitation.sampled.dt)
    return None


def _forcing_frequency(excitation) -> float:
    """Frequency [Hz] of the harmonic part of an excitation that moves the base (0 if none)."""
    sine = excitation if isinstance(excitation, Sinusoid) else getattr(excitation, "sine", None)
    if isinstance(sine, Sinusoid) and sine.accel_amplitude > 0:
        return float(sine.frequency)
    return 0.0


MAX_STORED_BYTES: float = 4e9
"""Largest trajectory store a run may allocate [bytes] (4 GB: e.g. 1.7e7 samples of every signal, or 2.5e8
samples of one). Larger requests are refused by :func:`check_run_size` before anything is allocated; this module
attribute may be raised deliberately on a machine with the memory."""

MAX_RUN_WORK: float = 1e10
"""Largest estimated work of one compiled run [integration steps + output samples] (about 3 h at a nominal
1e6 per second; the scipy ``reference`` method gets 1/50 of it). Larger requests are refused by
:func:`check_run_size`."""

MIN_STEPS_PER_PERIOD: int = 10
"""Integration steps per period of the fastest motion [-] that the work estimate of the adaptive methods assumes: an
order of magnitude, not a bound (20 s at 10 Hz / 10 m/s^2 on the paper model, per period: DP5(4) 39 at the default
rtol 1e-8, 2.1 at rtol 1e-2; DOP853 9.0 and 1.8), so it refuses only runs far too long, never one by max_steps."""

# steps or samples per second, for the message only
_NOMINAL_RATE = {"dp54": 1e6, "dop853": 1e6, "rk4": 1e6, "reference": 2e4}


def check_run_size(duration: float, dt_out: float, method: str, *, h: float | None = None,
                   f_excitation: float = 0.0, f_fast: float = 0.0, sample_dt: float | None = None,
                   store: bool = True, n_signals: int = K.NOBS) -> dict[str, float]:
    """Estimate the memory and work of a run and refuse one that cannot fit in memory or finish in hours.

    Parameters
    ----------
    duration : float
        Simulated time [s].
    dt_out : float
        Output (and metric) sample interval [s].
    method : {"dp54", "dop853", "rk4", "reference"}
        Integrator [-].
    h : float, optional
        RK4 step [s] (required for ``"rk4"``).
    f_excitation : float, optional
        Frequency of the harmonic forcing [Hz] (0: none).
    f_fast : float, optional
        Fastest natural frequency of the system [Hz].
    sample_dt : float, optional
        Sample interval of a sampled input [s].
    store : bool, optional
        Whether the trajectories are kept [-].
    n_signals : int, optional
        Stored signals (besides time) [-].

    Returns
    -------
    dict
        ``output_samples`` [-], ``stored_bytes`` [bytes], ``integration_steps`` [-] (RK4: the grid steps;
        adaptive: ``duration x MIN_STEPS_PER_PERIOD x the fastest frequency``, and at least one step per input
        sample) and ``work`` (steps + output samples) [-].

    Raises
    ------
    InputError
        When the stored trajectories would exceed :data:`MAX_STORED_BYTES` or the work :data:`MAX_RUN_WORK`; the
        message gives the samples, bytes and steps requested and the fix (shorter duration, lower output_rate,
        store=False, fewer signals).
    """
    n_out = math.floor(duration / dt_out + 1e-9) + 1 if math.isfinite(duration / dt_out) else math.inf
    stored = 8.0 * n_out * (n_signals + 1) if store else 0.0
    if method == "rk4":
        steps = duration / float(h)
    else:
        f = max(f_excitation, f_fast)
        steps = max(duration * MIN_STEPS_PER_PERIOD * f, duration / sample_dt if sample_dt else 0.0, 1.0)
    work = steps + n_out
    limit = MAX_RUN_WORK if method != "reference" else MAX_RUN_WORK / 50
    est = {"output_samples": float(n_out), "stored_bytes": stored, "integration_steps": float(steps),
           "work": float(work)}
    problems = []
    if work > limit:
        hours = work / _NOMINAL_RATE.get(method, 1e6) / 3600.0
        if method == "rk4":
            how = f"{steps:.3g} RK4 steps of {h:.3g} s"
        else:
            how = (f"about {steps:.3g} integration steps ({MIN_STEPS_PER_PERIOD} per period of the fastest "
                   f"motion, {max(f_excitation, f_fast):.4g} Hz, over {duration:g} s)")
        fix = ["shorten the duration (CLI --duration)"]
        if f_excitation > 0 and f_excitation >= 10.0 * f_fast:
            fix.append("lower the excitation frequency")
        if n_out > steps:
            fix.append("lower output_rate (CLI --output-rate)")
        problems.append(
            f"the run needs {how} and {n_out:.3g} output samples, roughly {hours:.3g} h at a nominal "
            f"{_NOMINAL_RATE.get(method, 1e6):.0e} per second - above the limit of {limit:.3g} steps + samples "
            f"(magspring.solve.api.MAX_RUN_WORK): {', '.join(fix)}"
        )
    if stored > MAX_STORED_BYTES:
        problems.append(
            f"storing {n_out:.3g} samples of {n_signals} signals and time (duration {duration:g} s x output rate "
            f"{1.0 / dt_out:g} Hz) needs {fmt_bytes(stored)}, above the limit of {fmt_bytes(MAX_STORED_BYTES)} "
            f"(magspring.solve.api.MAX_STORED_BYTES): shorten the duration, lower output_rate (CLI --output-rate), "
            f"store fewer signals (signals=[...]) or pass store=False to keep only the summary metrics"
        )
    if problems:
        raise InputError("refusing a run too large to carry out: " + "; and ".join(problems))
    return est


_ = SampledSignal  # re-exported type for annotations in docs
