"""``magspring.simulate``: the one entry point from a system and an excitation to a SimulationResult."""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from magspring._validate import check_choice, check_nonnegative, check_positive
from magspring.dynamics.packing import (
    PackedExcitation,
    PackedSystem,
    initial_state,
    pack_excitation,
    pack_system,
)
from magspring.errors import InputError
from magspring.excitation.signals import Combined, Excitation, SampledSignal, Sinusoid, WhiteNoise
from magspring.result import SIGNALS, EnergyLedger, SimulationResult
from magspring.solve import kernels as K
from magspring.solve.compiled import RawRun, run_dp54, run_rk4

__all__ = ["MAX_RUN_WORK", "MAX_STORED_BYTES", "METHODS", "MIN_STEPS_PER_PERIOD", "NEAR_CONTACT_GAP",
           "check_run_size", "simulate"]

METHODS: tuple[str, ...] = ("auto", "dp54", "rk4", "reference")
"""Integrators: ``auto`` (DP5(4) for smooth inputs, RK4 for sampled ones), ``dp54`` (compiled scipy-RK45
clone), ``rk4`` (compiled fixed step), ``reference`` (scipy solve_ivp RK45 with a Python right-hand side)."""

_STATUS = {K.ST_OK: "ok", K.ST_CONTACT: "contact", K.ST_RADICAND: "radicand-negative",
           K.ST_STEP: "step-too-small", K.ST_NONFINITE: "non-finite", K.ST_MAXSTEPS: "max-steps"}
_NAMES = tuple(SIGNALS)
assert len(_NAMES) == K.NOBS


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
    method : {"auto", "dp54", "rk4", "reference"}, optional
        Integrator (:data:`METHODS`) [-].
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
        RK4 step [s]; default the input's sample interval (sampled inputs) or 1/(100 f) for sinusoids.
    max_steps : int, optional
        Step limit of the adaptive integrator [-].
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
    check_choice("method", method, METHODS)
    dur = check_positive("duration", duration, "[s]")
    rt = check_positive("rtol", rtol, "[-]")
    if rt < 100 * np.finfo(float).eps:
        raise InputError(f"rtol must be >= {100 * np.finfo(float).eps:.3g} (100 machine epsilons), got {rtol!r}")
    st = check_nonnegative("settle", settle, "[s]")
    if st >= dur:
        raise InputError(f"settle ({st} s) must be shorter than the duration ({dur} s)")
    if not isinstance(max_step, (int, float)) or not max_step > 0:
        raise InputError(f"max_step must be > 0 [s], got {max_step!r}")
    nc = check_nonnegative("near_contact", near_contact, "[m]")
    if not isinstance(excitation, Excitation):
        raise InputError(
            f"excitation must be a magspring excitation (Sinusoid, WhiteNoise, SampledSignal, combine(...)), "
            f"got {type(excitation).__name__}"
        )
    if signals is None:
        sel = None
    else:
        if isinstance(signals, str):
            signals = [signals]
        bad = [x for x in signals if x not in SIGNALS]
        if bad:
            raise InputError(f"unknown signal(s) {bad}; valid signals: {', '.join(SIGNALS)}")
        sel = np.array([_NAMES.index(x) for x in signals], dtype=np.int64)
    psys = pack_system(system)
    if isinstance(excitation, WhiteNoise) and output_rate is not None and excitation.band > output_rate / 2:
        raise InputError(
            f"noise band {excitation.band:g} Hz is above the Nyquist rate of the requested output_rate "
            f"{output_rate:g} Hz; raise output_rate above {2 * excitation.band:g} Hz or lower the band"
        )
    if isinstance(excitation, WhiteNoise):
        excitation.samples_for(dur)  # refuses a noise record too large to synthesise, before allocating it
    sample_dt = _sample_interval(excitation)
    if method == "auto":
        method = "dp54" if isinstance(excitation, Sinusoid) else "rk4"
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
    pexc = pack_excitation(excitation, dur)
    psys = replace(psys, s0=initial_state(psys, pexc))
    if pexc.duration_limit is not None and dur > pexc.duration_limit * (1 + 1e-9) + 1e-12:
        raise InputError(
            f"the excitation record covers {pexc.duration_limit:.6g} s but a duration of {dur:.6g} s was "
            f"requested; shorten the run, or use a longer record (for a road: a longer profile, or a lower speed)"
        )
    if atol is None:
        atol_vec = 1e-3 * rt * psys.scales
    else:
        atol_vec = np.broadcast_to(np.asarray(atol, dtype=float), psys.s0.shape).copy()
        if not np.all(np.isfinite(atol_vec)) or np.any(atol_vec <= 0):
            raise InputError(f"atol must be > 0 for every state component ({', '.join(psys.state_names)})")
    if method == "rk4":
        sos, wk_note = _wk_filter(1.0 / dt_out)
        raw = run_rk4(psys, pexc, dur, h=h, decim=decim, settle=st, store=store, progress=progress, sos=sos,
                      sel=sel)
        solver_info: dict[str, Any] = {"step_s": h, "output_decimation": decim,
                                       "steps_per_sample": (round(pexc.sample_dt / h) if pexc.sample_dt else None),
                                       "local_substeps": int(raw.info[K.I_SUBSTEPS])}
    elif method == "dp54":
        sos, wk_note = _wk_filter(out_rate)
        raw = run_dp54(psys, pexc, dur, rtol=rt, atol=atol_vec, max_step=float(max_step), dt_out=dt_out,
                       settle=st, store=store, max_steps=int(max_steps), progress=progress, sos=sos, sel=sel)
        solver_info = {"rtol": rt, "atol": atol_vec.tolist()}
    else:
        from magspring.solve.reference import run_reference

        sos, wk_note = _wk_filter(out_rate)
        raw = run_reference(psys, pexc, dur, rtol=rt, atol=atol_vec, max_step=float(max_step), dt_out=dt_out,
                            settle=st, store=store, sos=sos, sel=sel)
        solver_info = {"rtol": rt, "atol": atol_vec.tolist(), "solver": "scipy.integrate.solve_ivp RK45"}
    solver_info["wk_filter"] = wk_note
    return build_result(system, psys, pexc, raw, method, dur, st, dt_out, solver_info, near_contact=nc)


MIN_OUTPUT_RATE = 256.0
"""Default lowest output rate [Hz]: the ISO 2631 Wk filter is accurate to 0.5 % at 256 Hz."""

NEAR_CONTACT_GAP = 1e-3
"""Default near-contact threshold [m]: a run that comes closer than this to a fixed magnet (without touching it)
is flagged ``"near-contact"`` (``summary["near_contact"]``, ``result.flags``, the message)."""


def _wk_filter(fs: float) -> tuple[np.ndarray | None, str]:
    """Wk weighting filter at the output rate (None, with the reason, when fs is too low for it)."""
    from magspring.metrics.comfort import weighting_filter

    try:
        wf = weighting_filter(fs, "Wk")
    except InputError as exc:
        return None, f"not computed: {exc}"
    return np.asarray(wf.sos), f"ISO 2631-1 Wk, {wf.design} design at {fs:g} Hz, max error {wf.max_error:.2%}"


def _rk4_grid(step, sample_dt: float | None, f_exc: float, f_fast: float, dt_out: float) -> tuple[float, int]:
    """RK4 step: the user's, or the input's sample interval subdivided so that h <= 1 / (25 f_fast)
    (omega h <= 0.25 on the fastest mode about the static point: RK4 amplitude error per cycle below 1e-5); for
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
        sub = max(1, math.ceil(sample_dt * max(25.0 * f_fast, 1.0 / dt_out) - 1e-9))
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
"""Fewest integration steps per period of the fastest motion [-] that the work estimate of the adaptive methods
assumes (the DP5(4) engine takes about 35 at the default rtol, so the estimate is a lower bound)."""

_NOMINAL_RATE = {"dp54": 1e6, "rk4": 1e6, "reference": 2e4}  # steps or samples per second, for the message only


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
    method : {"dp54", "rk4", "reference"}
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
            how = (f"at least {steps:.3g} integration steps ({MIN_STEPS_PER_PERIOD} per period of the fastest "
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
            f"{1.0 / dt_out:g} Hz) needs {_fmt_bytes(stored)}, above the limit of {_fmt_bytes(MAX_STORED_BYTES)} "
            f"(magspring.solve.api.MAX_STORED_BYTES): shorten the duration, lower output_rate (CLI --output-rate), "
            f"store fewer signals (signals=[...]) or pass store=False to keep only the summary metrics"
        )
    if problems:
        raise InputError("refusing a run too large to carry out: " + "; and ".join(problems))
    return est


def build_result(system, psys: PackedSystem, pexc: PackedExcitation, raw: RawRun, method: str, duration: float,
                 settle: float, dt_out: float, solver_info: dict, *,
                 near_contact: float = NEAR_CONTACT_GAP) -> SimulationResult:
    """Turn raw kernel output into a SimulationResult (summary metrics, ledger, provenance).

    Summary keys that do not apply to a run (no contact: no ``contact_time_s``; no Wk filter: no ``a_w_m_s2``;
    a non-finite ledger residual...) are omitted, never None, so JSON output has no null values.
    """
    from magspring import __version__

    info = raw.info
    code = int(info[K.I_STATUS])
    if code == K.ST_CONTACT and not abs(float(info[K.I_EVENT_V])) < 1e4:
        code = K.ST_NONFINITE  # a "contact" at an absurd speed is a numerical blow-up, not a contact
        info[K.I_STATUS] = code
    status = _STATUS.get(code, "non-finite")
    t_end = float(info[K.I_T])
    summary = summarize(system, psys, raw, settle, t_end)
    ledger = ledger_from(psys, pexc, raw, t_end)
    res_rel = ledger.residual_rel
    summary.update({"status": status, "duration_s": t_end,
                    "ledger_residual_rel": res_rel if math.isfinite(res_rel) else None})
    msg = _message(status, info, t_end, duration)
    flags: list[str] = []
    margin = summary.get("gap_margin_m")
    if margin is not None:
        near = status == "contact" or bool(margin < near_contact)
        summary["near_contact"] = near
        summary["near_contact_threshold_m"] = float(near_contact)
        if near and status != "contact":
            flags.append("near-contact")
            side = "bottom" if summary["min_gap_m"] <= float(psys.p[K.P_L]) - summary["max_gap_m"] else "top"
            summary["near_contact_side"] = side
            fpk = summary.get("peak_magnetic_force_N")
            force = f" (peak magnet force {_fmt_force(fpk)})" if fpk is not None else ""
            msg += (f"; came within {margin * 1e3:.3g} mm of contact with the {side} magnet{force} - below the "
                    f"near-contact threshold of {near_contact * 1e3:g} mm")
    summary = {k: v for k, v in summary.items() if not _missing(v)}
    signals = {_NAMES[j]: raw.obs[c] for c, j in enumerate(raw.sel)} if raw.time.size else {}  # rows: no copy
    if signals:
        signals = {k: v for k, v in signals.items() if _relevant(k, psys)}
    stats = {"steps": int(info[K.I_NSTEP]), "rejected_steps": int(info[K.I_NREJ]),
             "function_evaluations": int(info[K.I_NFEV]), "wall_time_s": raw.wall_s,
             "output_interval_s": dt_out, **solver_info}
    meta = {"magspring_version": __version__, "method": method, **psys.meta, **pexc.meta,
            "settle_s": settle, "requested_duration_s": duration}
    return SimulationResult(status=status, message=msg, time=raw.time, signals=signals, summary=summary,
                            ledger=ledger, system=system, method=method, stats=stats, meta=meta,
                            flags=tuple(flags))


def _missing(v: Any) -> bool:
    """A summary value that does not apply: None or a non-finite float."""
    if v is None:
        return True
    return isinstance(v, (float, np.floating)) and not math.isfinite(float(v))


def _fmt_bytes(n: float) -> str:
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n:.3g} bytes"


def _fmt_force(f: float) -> str:
    return f"{f / 1e3:.3g} kN" if abs(f) >= 1e3 else f"{f:.3g} N"


def _relevant(name: str, psys: PackedSystem) -> bool:
    two = psys.model == K.MODEL_2DOF
    if name in ("tyre_force", "tyre_contact", "unsprung_displacement") and not two:
        return False
    if name == "eq9_radicand" and int(psys.p[K.P_DLAW]) != K.DAMP_EQ9:
        return False
    return not (name in ("coil_current", "load_voltage") and psys.p[K.P_RTOT] <= 0)


def _message(status: str, info: np.ndarray, t_end: float, duration: float) -> str:
    if status == "ok":
        return f"completed {duration:g} s"
    if status == "contact":
        side = "bottom" if info[K.I_EVENT_SIDE] < 0 else "top"
        return (f"contact with the {side} magnet at t = {info[K.I_EVENT_T]:.6g} s, relative speed "
                f"{abs(info[K.I_EVENT_V]):.4g} m/s; the run stopped there (the spring cannot hold this input)")
    if status == "radicand-negative":
        return (f"the paper's Eq. (9) radicand turned negative at t = {info[K.I_EVENT_T]:.6g} s (the secant "
                f"'stiffness' changed sign); rule 'stop' ended the run - use radicand_rule='abs' or 'zero' to "
                f"continue with an explicit rule")
    if status == "max-steps":
        return f"step limit reached at t = {t_end:.6g} s of {duration:g} s; raise max_steps or loosen rtol"
    if status == "step-too-small":
        return f"step size underflow at t = {t_end:.6g} s (the response is too stiff or singular)"
    return f"the state became non-finite at t = {t_end:.6g} s (divergence)"


def _window_means(raw: RawRun, psys: PackedSystem, t_end: float) -> tuple[np.ndarray, float]:
    ts = float(raw.info[K.I_SETTLE_T])
    if ts < 0:
        return np.zeros(psys.n), 0.0
    return raw.s_final - raw.s_settle, max(t_end - ts, 0.0)


def summarize(system, psys: PackedSystem, raw: RawRun, settle: float, t_end: float) -> dict[str, Any]:
    """Summary metrics (units in the keys) from the accumulators and the energy integrals."""
    acc = raw.acc
    n = float(raw.info[K.I_NACC])
    out: dict[str, Any] = {"samples_averaged": int(n)}
    two = psys.model == K.MODEL_2DOF
    ds, tw = _window_means(raw, psys, t_end)
    if two:
        iw, im, ie, ib, it = K.S2_WIN, K.S2_EM, K.S2_EE, K.S2_EB, K.S2_ET
    else:
        iw, im, ie, ib, it = K.S1_WIN, K.S1_EM, K.S1_EE, K.S1_EB, None
    def rate(i):
        return float(ds[i] / tw) if (i is not None and tw > 0) else None
    pe = rate(ie)
    out["mean_input_power_W"] = rate(iw)
    out["mean_electrical_power_W"] = pe
    out["mean_mechanical_power_W"] = rate(im)
    diss = [rate(i) for i in (im, ie, ib, it) if i is not None]
    out["mean_dissipated_power_W"] = float(sum(diss)) if None not in diss else None
    # the same total under the name the road bound is stated for: suspension (mechanical + electrical + end stops)
    # and tyre damping; on an ISO 8608 road its mean cannot exceed metrics.bound.road_bound
    out["mean_total_dissipation_W"] = out["mean_dissipated_power_W"]
    if it is not None:
        out["mean_tyre_dissipation_W"] = rate(it)
    p = psys.p
    load_frac = p[K.P_RLOAD] / p[K.P_RTOT] if p[K.P_RTOT] > 0 else 1.0
    out["mean_load_power_W"] = pe * load_frac if pe is not None else None
    eff = getattr(system, "efficiency", None)
    if eff is not None:
        if p[K.P_RTOT] > 0:
            out["mean_recoverable_power_W"] = (out["mean_load_power_W"] * eff.mppt * eff.system
                                               if pe is not None else None)
            out["recoverable_power_definition"] = "load power x MPPT x system efficiency (coil sets the split)"
        else:
            out["mean_recoverable_power_W"] = pe * eff.total if pe is not None else None
            out["recoverable_power_definition"] = (
                "electrical dissipation x matching x MPPT x system (the paper's chain, 0.5 x 0.9 x 0.25)"
            )
    if n > 0:
        mean = acc[0] / n
        rms = np.sqrt(np.maximum(acc[1] / n, 0.0))
        mabs = acc[2] / n
        pk = np.maximum(np.abs(acc[3]), np.abs(acc[4]))
        def put(name, key, unit, *, signed_mean=True, with_rms=True, with_abs=True, with_peak=True):
            i = _NAMES.index(name)
            if signed_mean:
                out[f"mean_{key}_{unit}"] = float(mean[i])
            if with_abs:
                out[f"mean_abs_{key}_{unit}"] = float(mabs[i])
            if with_rms:
                out[f"rms_{key}_{unit}"] = float(rms[i])
            if with_peak:
                out[f"peak_{key}_{unit}"] = float(pk[i])
        put("relative_acceleration", "relative_acceleration", "m_s2")
        put("body_acceleration", "body_acceleration", "m_s2")
        put("base_acceleration", "base_acceleration", "m_s2")
        put("electrical_power", "electrical_power", "W", signed_mean=False, with_abs=False, with_rms=False)
        put("eq11_power", "eq11_power", "W")
        put("eq13_power_gap", "eq13_power_gap", "W", with_abs=False)
        put("eq13_power_deviation", "eq13_power_deviation", "W", with_abs=False)
        put("velocity", "relative_velocity", "m_s", signed_mean=False)
        gi = _NAMES.index("gap")
        out["min_gap_m"] = float(acc[4, gi])
        out["max_gap_m"] = float(acc[3, gi])
        y0 = psys.y0
        out["max_travel_m"] = float(max(acc[3, gi] - y0, y0 - acc[4, gi]))
        out["gap_margin_m"] = float(min(acc[4, gi], p[K.P_L] - acc[3, gi]))
        # the net spring force is monotonic in the gap, so its largest magnitude is at one of the extreme gaps
        fpk = [abs(float(K.spring_force(g, p, psys.tab)[0])) for g in (float(acc[4, gi]), float(acc[3, gi]))
               if 0.0 < g < p[K.P_L]]
        if fpk and all(math.isfinite(f) for f in fpk):
            out["peak_magnetic_force_N"] = max(fpk)
        if two:
            ti = _NAMES.index("tyre_force")
            out["rms_dynamic_tyre_force_N"] = float(rms[ti])
            out["static_tyre_load_N"] = float(p[K.P_KTYRE] * p[K.P_XU0])
            out["tyre_load_ratio_rms"] = float(rms[ti] / (p[K.P_KTYRE] * p[K.P_XU0]))
            out["tyre_liftoff_samples"] = int(raw.info[K.I_LIFTOFF_N])
            out["tyre_liftoff_first_s"] = float(raw.info[K.I_LIFTOFF_T]) if raw.info[K.I_LIFTOFF_T] >= 0 else None
            out["tyre_liftoff_events"] = int(raw.info[K.I_LIFTOFF_EV])
        wi = _NAMES.index("weighted_body_acceleration")
        if raw.filt_ok:
            dt = float(raw.dt_out)
            out["a_w_m_s2"] = float(rms[wi])
            out["vdv_m_s175"] = float((acc[5, wi] * dt) ** 0.25)
            out["crest_factor_weighted"] = float(pk[wi] / rms[wi]) if rms[wi] > 0 else None
        else:
            out["a_w_m_s2"] = None
        if eff is not None:
            out["mean_eq11_recoverable_W"] = float(mean[_NAMES.index("eq11_power")] * eff.total)
            out["mean_eq13_gap_recoverable_W"] = float(mean[_NAMES.index("eq13_power_gap")] * eff.total)
            out["mean_eq13_deviation_recoverable_W"] = float(mean[_NAMES.index("eq13_power_deviation")] * eff.total)
    ev_t = float(raw.info[K.I_EVENT_T])
    out["contact_time_s"] = ev_t if int(raw.info[K.I_STATUS]) == K.ST_CONTACT else None
    out["contact_speed_m_per_s"] = abs(float(raw.info[K.I_EVENT_V])) if out["contact_time_s"] is not None else None
    out["contact_side"] = (("bottom" if raw.info[K.I_EVENT_SIDE] < 0 else "top")
                           if out["contact_time_s"] is not None else None)
    out["radicand_negative_time_s"] = ev_t if int(raw.info[K.I_STATUS]) == K.ST_RADICAND else None
    out["bump_stop_first_s"] = float(raw.info[K.I_BUMP_T]) if raw.info[K.I_BUMP_T] >= 0 else None
    # contact events in the averaging window, counted on the output samples (an engagement shorter than one output
    # interval can be missed; bump_stop_first_s is from every integration step)
    out["bump_stop_samples"] = int(raw.info[K.I_BUMP_N])
    out["bump_stop_events"] = int(raw.info[K.I_BUMP_EV])
    out["equilibrium_gap_m"] = psys.y0
    if int(psys.p[K.P_DLAW]) == K.DAMP_EQ9 and n > 0:
        out["eq9_radicand_negative_fraction"] = float(raw.info[K.I_RADNEG_N] / n)
    from magspring.metrics.comfort import comfort_band, paper_comfort_band

    if "mean_abs_relative_acceleration_m_s2" in out:
        v = paper_comfort_band(out["mean_abs_relative_acceleration_m_s2"])
        out["paper_comfort_band"] = v.primary
        out["paper_comfort_bands"] = list(v.labels)
    if out.get("a_w_m_s2") is not None:
        v = comfort_band(out["a_w_m_s2"])
        out["iso_comfort_band"] = v.primary
        out["iso_comfort_bands"] = list(v.labels)
    return out


def ledger_from(psys: PackedSystem, pexc: PackedExcitation, raw: RawRun, t_end: float) -> EnergyLedger:
    """Energy ledger over the averaging window from the energy states and the stored energy at both ends."""
    ds, tw = _window_means(raw, psys, t_end)
    if tw <= 0:
        return EnergyLedger(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    ts = float(raw.info[K.I_SETTLE_T])
    law = int(psys.p[K.P_LAW])
    singular = law in (K.LAW_PAPER, K.LAW_DIPOLE)

    def stored(s, t):
        if singular:
            y = float(psys.y0 + (s[0] if psys.model == K.MODEL_1DOF else s[0] - s[2]))
            if not 0.0 < y < float(psys.p[K.P_L]):
                return math.inf  # the dipole laws' potential is infinite at contact
        e = float(K.stored_energy(psys.model, s, psys.p, psys.tab))
        if psys.model == K.MODEL_2DOF:
            e += float(K.tyre_elastic_energy(s, psys.p, t, pexc.ex, pexc.exa, pexc.exv, pexc.exd))
        return e

    change = stored(raw.s_final, t_end) - stored(raw.s_settle, ts)
    if psys.model == K.MODEL_2DOF:
        return EnergyLedger(float(ds[K.S2_WIN]), float(ds[K.S2_EM]), float(ds[K.S2_EE]), float(ds[K.S2_EB]),
                            float(ds[K.S2_ET]), change, tw)
    return EnergyLedger(float(ds[K.S1_WIN]), float(ds[K.S1_EM]), float(ds[K.S1_EE]), float(ds[K.S1_EB]), 0.0,
                        change, tw)


_ = SampledSignal  # re-exported type for annotations in docs
