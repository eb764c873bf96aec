"""From a raw kernel run to a SimulationResult: the status and its message, the summary metrics and the energy ledger.

Both the single run (:func:`magspring.simulate`) and the batch (:func:`magspring.solve.batch.run_batch`) end here,
whichever integrator ran (compiled DP5(4) or RK4, or the scipy reference).
"""

from __future__ import annotations

import math
from bisect import bisect_left
from collections.abc import Callable
from functools import cache, lru_cache
from itertools import pairwise
from operator import itemgetter
from typing import Any, NamedTuple

import numpy as np

from magspring.result import LEDGER_OPEN_REL, SIGNALS, EnergyLedger, SimulationResult, _frozen
from magspring.solve import kernels as K
from magspring.solve._memo import BoundedMemo
from magspring.solve.compiled import RawRun
from magspring.solve.device_summary import device_summary
from magspring.solve.packing import PackedExcitation, PackedSystem
from magspring.solve.uncertainty import batch_means, rms_standard_error, standard_error, stochastic_input

_STATUS = {K.ST_OK: "ok", K.ST_CONTACT: "contact", K.ST_RADICAND: "radicand-negative",
           K.ST_STEP: "step-too-small", K.ST_NONFINITE: "non-finite", K.ST_MAXSTEPS: "max-steps"}
_NAMES = tuple(SIGNALS)
assert len(_NAMES) == K.NOBS
_GAP, _TYRE, _WEIGHTED = _NAMES.index("gap"), _NAMES.index("tyre_force"), _NAMES.index("weighted_body_acceleration")
_EQ11, _EQ13G, _EQ13D = (_NAMES.index(k) for k in ("eq11_power", "eq13_power_gap", "eq13_power_deviation"))


def _put_row(name: str, key: str, unit: str, *, signed_mean: bool = True, with_rms: bool = True,
             with_abs: bool = True, with_peak: bool = True) -> tuple:
    i = _NAMES.index(name)
    return (i, i in K.BATCH_IDX, f"mean_{key}_{unit}" if signed_mean else None,
            f"mean_abs_{key}_{unit}" if with_abs else None, f"rms_{key}_{unit}" if with_rms else None,
            f"peak_{key}_{unit}" if with_peak else None)


# per-signal statistics of the summary, in their order: (observable index, has batch sums, key of the mean, of the
# mean absolute value, of the RMS, of the peak |value|; None: not reported)
_PUT: tuple[tuple, ...] = (
    _put_row("relative_acceleration", "relative_acceleration", "m_s2"),
    _put_row("body_acceleration", "body_acceleration", "m_s2"),
    _put_row("base_acceleration", "base_acceleration", "m_s2"),
    _put_row("electrical_power", "electrical_power", "W", signed_mean=False, with_abs=False, with_rms=False),
    _put_row("eq11_power", "eq11_power", "W"),
    _put_row("eq13_power_gap", "eq13_power_gap", "W", with_abs=False),
    _put_row("eq13_power_deviation", "eq13_power_deviation", "W", with_abs=False),
    _put_row("velocity", "relative_velocity", "m_s", signed_mean=False),
)


def build_result(system, psys: PackedSystem, pexc: PackedExcitation, raw: RawRun, method: str, duration: float,
                 settle: float, dt_out: float, solver_info: dict, *,
                 near_contact: float, constants: _Constants | None = None) -> SimulationResult:
    """Turn raw kernel output into a SimulationResult (summary metrics, ledger, provenance).

    ``near_contact`` [m] is the caller's near-contact threshold (``simulate``'s, default
    :data:`magspring.solve.api.NEAR_CONTACT_GAP`); ``constants`` are :func:`_constants` of ``psys``, when the caller
    keeps them (``simulate``'s plans: the shared packing is read only).

    Summary keys that do not apply to a run (no contact: no ``contact_time_s``; no Wk filter: no ``a_w_m_s2``;
    a non-finite ledger residual...) are omitted, never None, so JSON output has no null values.
    """
    info = raw.info
    code = int(info[K.I_STATUS])
    if code == K.ST_CONTACT and not abs(float(info[K.I_EVENT_V])) < 1e4:
        code = K.ST_NONFINITE  # a "contact" at an absurd speed is a numerical blow-up, not a contact
        info[K.I_STATUS] = code
    status = _STATUS.get(code, "non-finite")
    il = info.tolist()
    t_end = il[K.I_T]
    c = _constants(psys) if constants is None else constants
    window = _window(raw, il[K.I_SETTLE_T], t_end)  # read by both the summary and the ledger
    summary = summarize(system, psys, raw, settle, t_end, stochastic=stochastic_input(pexc.kind, pexc.meta),
                        constants=c, window=window)
    ledger = ledger_from(psys, pexc, raw, t_end, constants=c, window=window)
    res_rel = ledger.residual_rel
    summary["status"] = status
    summary["duration_s"] = t_end
    summary["ledger_residual_rel"] = res_rel if math.isfinite(res_rel) else None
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
    if res_rel > LEDGER_OPEN_REL:  # (False for NaN: no finite ledger to judge)
        flags.append("ledger-open")
        msg += (f"; the energy ledger closes only to {res_rel:.2g} of its largest term (above {LEDGER_OPEN_REL:g}): "
                f"the integration is too coarse for these powers and energies - lower rtol or the RK4 step")
    extra, device_flags = device_summary(system, summary)  # demagnetisation margin reached, coil current and heat
    if extra:
        summary.update(extra)
    for flag, text in device_flags:
        flags.append(flag)
        msg += f"; {text}"
    # drop what does not apply: None, and non-finite floats (``v - v`` is 0 for a finite float, NaN otherwise); in
    # place, so that only the few keys dropped are touched twice (the others keep their order)
    for k in [k for k, v in summary.items()
              if not (v - v == 0.0 if type(v) is float else v is not None and (type(v) in _PLAIN or not _missing(v)))]:
        del summary[k]
    if raw.time.size:  # rows of the stored block: no copy
        skip = c.irrelevant
        obs = raw.obs
        signals = {_NAMES[j]: obs[c] for c, j in enumerate(raw.sel.tolist()) if _NAMES[j] not in skip}
    else:
        signals = {}
    stats = {"steps": int(il[K.I_NSTEP]), "rejected_steps": int(il[K.I_NREJ]),
             "function_evaluations": int(il[K.I_NFEV]), "wall_time_s": raw.wall_s,
             "output_interval_s": dt_out, **solver_info}
    meta = {"magspring_version": _version(), "method": method}
    _copy_packed_meta(psys.meta, meta)
    meta.update(pexc.meta)
    meta["settle_s"] = settle
    meta["requested_duration_s"] = duration
    return _frozen(SimulationResult, status=status, message=msg, time=raw.time, signals=signals, summary=summary,
                   ledger=ledger, system=system, method=method, stats=stats, meta=meta, flags=tuple(flags))


def _copy_packed_meta(meta: dict[str, Any], into: dict[str, Any]) -> None:
    """``into.update(fresh_meta(meta))`` (:func:`~magspring.solve.packing.fresh_meta`) for a packing's metadata,
    which is read only (``shared_pack``'s, a batch's packings): where its nested dicts, lists and tuples are
    (:func:`_meta_plan`) is found once per dict, and each result gets a C-level ``copy`` of every dict and list on
    the way to them (the same keys, order and values: tests/test_overhead_identity.py)."""
    hit = _META_PLANS.get(id(meta))
    if hit is None or hit[0] is not meta or hit[1] != len(meta):
        hit = (meta, len(meta), _meta_plan(meta))
        _META_PLANS.put(id(meta), hit)
    into.update(meta)
    _copy_nested(into, hit[2])


def _fresh_packed_meta(meta: dict[str, Any]) -> dict[str, Any]:
    """:func:`~magspring.solve.packing.fresh_meta` of a packing's metadata (:func:`_copy_packed_meta`)."""
    out: dict[str, Any] = {}
    _copy_packed_meta(meta, out)
    return out


_META_PLANS = BoundedMemo(256)  # id -> (the dict, held so the id stays its own; its len; its plan)


def _meta_plan(v: Any) -> tuple:
    """The nested containers of a JSON-like dict or list: ((key or index, kind, plan of the value), ...), kind
    being its type (dict, list or tuple)."""
    items = v.items() if type(v) is dict else enumerate(v)
    return tuple((k, type(x), _meta_plan(x)) for k, x in items if type(x) in _NESTED_TYPES)


_NESTED_TYPES = frozenset({dict, list, tuple})


def _copy_nested(out: Any, plan: tuple) -> Any:
    """Replace the nested containers (``plan``) of the dict or list ``out`` by copies (tuples are rebuilt)."""
    for k, kind, sub in plan:
        x = out[k]
        out[k] = tuple(_copy_nested(list(x), sub)) if kind is tuple else _copy_nested(x.copy(), sub)
    return out


_VERSION: list[str] = []


def _version() -> str:
    """``magspring.__version__`` (imported on first use: the package imports this module)."""
    if not _VERSION:
        from magspring import __version__

        _VERSION.append(__version__)
    return _VERSION[0]


def _missing(v: Any) -> bool:
    """A summary value that does not apply: None or a non-finite float."""
    if v is None:
        return True
    return isinstance(v, (float, np.floating)) and not math.isfinite(float(v))


_PLAIN = frozenset({int, bool, str, list})  # summary value types that always apply (when not None)


def _fmt_force(f: float) -> str:
    return f"{f / 1e3:.3g} kN" if abs(f) >= 1e3 else f"{f:.3g} N"


def _irrelevant(psys: PackedSystem) -> frozenset[str]:
    """Signals a run computes but that do not apply to the system (not stored in the result)."""
    key = (psys.model == K.MODEL_2DOF, int(psys.p[K.P_DLAW]) == K.DAMP_EQ9, bool(psys.p[K.P_RTOT] > 0))
    return _IRRELEVANT[key]


_IRRELEVANT = {(two, eq9, coil): frozenset(
    (() if two else ("tyre_force", "tyre_contact", "unsprung_displacement")) + (() if eq9 else ("eq9_radicand",))
    + (() if coil else ("coil_current", "load_voltage")))
    for two in (False, True) for eq9 in (False, True) for coil in (False, True)}


def _message(status: str, info: np.ndarray, t_end: float, duration: float) -> str:
    if status == "ok":
        return _ok_message(duration)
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


@lru_cache(maxsize=256)
def _ok_message(duration: float) -> str:
    return f"completed {duration:g} s"


def _window(raw: RawRun, ts: float, t_end: float) -> tuple[list[float], float]:
    """Changes of the state over the averaging window (Python floats, ``s_final - s_settle``) and its length [s];
    zeros and 0 when the run never reached the window (its start ``ts`` [s] is -1)."""
    if ts < 0:
        return [0.0] * raw.s_final.size, 0.0
    return (raw.s_final - raw.s_settle).tolist(), max(t_end - ts, 0.0)


def _window_means(raw: RawRun, psys: PackedSystem, t_end: float) -> tuple[np.ndarray, float]:
    ts = float(raw.info[K.I_SETTLE_T])
    if ts < 0:
        return np.zeros(psys.n), 0.0
    return raw.s_final - raw.s_settle, max(t_end - ts, 0.0)


def summarize(system, psys: PackedSystem, raw: RawRun, settle: float, t_end: float, *,
              stochastic: bool = False, constants: _Constants | None = None,
              window: tuple[list[float], float] | None = None) -> dict[str, Any]:
    """Summary metrics (units in the keys) from the accumulators and the energy integrals.

    With ``stochastic`` (random input) every time average that has one gets its batch-means standard error
    beside it, ``<key>_se`` in the key's unit (:mod:`magspring.solve.uncertainty`: NB = 20 contiguous batches
    of the averaging window, SE = sample std of the batch means / sqrt(NB); an RMS by the delta method on its mean
    square). Deterministic input, or a run whose batches are not all filled (it stopped early), gets none.

    The arithmetic is on Python floats (``tolist`` of the kernel's arrays): the same IEEE operations as numpy's on
    its scalars, without their per-operation cost; the two values that are numpy scalars (the load and
    recoverable powers of a system with a coil, scaled by ``p[P_RLOAD] / p[P_RTOT]``) stay numpy scalars.
    ``constants`` (:func:`_constants` of ``psys``) and ``window`` (:func:`_window` of the run) are those the caller
    already has (:func:`build_result` computes them once for the summary and the ledger).
    """
    info = raw.info.tolist()
    bm = batch_means(raw, t_end) if stochastic else None
    n = info[K.I_NACC]
    out: dict[str, Any] = {"samples_averaged": int(n)}
    c = _constants(psys) if constants is None else constants
    two = c.two
    ds, tw = _window(raw, info[K.I_SETTLE_T], t_end) if window is None else window
    if two:
        iw, im, ie, it = K.S2_WIN, K.S2_EM, K.S2_EE, K.S2_ET
    else:
        iw, im, ie, it = K.S1_WIN, K.S1_EM, K.S1_EE, None
    ied, ifr = c.ied, c.ifr
    idiss = c.idiss  # the dissipation states (mechanical, electrical, stops, tyre, eddy, friction)
    if tw > 0:
        pe = ds[ie] / tw
        out["mean_input_power_W"] = ds[iw] / tw
        out["mean_electrical_power_W"] = pe
        out["mean_mechanical_power_W"] = ds[im] / tw
        if ied is not None:
            out["mean_eddy_power_W"] = ds[ied] / tw
            out["mean_friction_power_W"] = ds[ifr] / tw
        # the same total under the name the road bound is stated for: suspension (mechanical + electrical + end
        # stops, and with device tables eddy and friction losses) and tyre damping; on an ISO 8608 road its mean
        # cannot exceed metrics.bound.road_bound
        # sum(ds[i] / tw for i in idiss), without a comprehension: x / tw is tw.__rtruediv__(x)
        out["mean_dissipated_power_W"] = out["mean_total_dissipation_W"] = float(sum(map(tw.__rtruediv__,
                                                                                         c.take_diss(ds))))
        if it is not None:
            out["mean_tyre_dissipation_W"] = ds[it] / tw
        out["mean_load_power_W"] = pe * c.load_frac
    else:
        pe = None
        out["mean_input_power_W"] = out["mean_electrical_power_W"] = out["mean_mechanical_power_W"] = None
        if ied is not None:
            out["mean_eddy_power_W"] = out["mean_friction_power_W"] = None
        out["mean_dissipated_power_W"] = out["mean_total_dissipation_W"] = None
        if it is not None:
            out["mean_tyre_dissipation_W"] = None
        out["mean_load_power_W"] = None
    eff = getattr(system, "efficiency", None)
    if eff is not None:
        tot = eff.total  # a property: once
        if c.coil:
            out["mean_recoverable_power_W"] = (out["mean_load_power_W"] * eff.mppt * eff.system
                                               if pe is not None else None)
            out["recoverable_power_definition"] = "load power x MPPT x system efficiency (coil sets the split)"
        else:
            out["mean_recoverable_power_W"] = pe * tot if pe is not None else None
            out["recoverable_power_definition"] = (
                "electrical dissipation x matching x MPPT x system (the paper's chain, 0.5 x 0.9 x 0.25)"
            )
    se: dict[str, float] = {}  # standard errors, added as <key>_se where the key's value is kept
    if bm is not None:
        _rate_errors(se, bm, iw, im, ie, it, ied, ifr, idiss, c, eff)
    acc = raw.acc
    if n > 0:
        # the per-observable statistics: mean, RMS, mean |.|, peak |.|
        a_sum, a_sq, a_abs, a_max, a_min = acc[:5].tolist()
        for i, batched, k_mean, k_abs, k_rms, k_peak in _put_rows(raw.omit):  # the per-signal statistics (_PUT)
            if k_mean is not None:
                out[k_mean] = a_sum[i] / n
            if k_abs is not None:
                out[k_abs] = a_abs[i] / n
            if k_rms is not None:  # _sqrt0 and _peak, inlined in this loop
                msq = a_sq[i] / n
                out[k_rms] = math.sqrt(msq) if msq > 0.0 else (msq if msq != msq else 0.0)
            if k_peak is not None:
                hi, lo = abs(a_max[i]), abs(a_min[i])
                out[k_peak] = math.nan if hi != hi or lo != lo else (hi if hi >= lo else lo)
            if batched and bm is not None:
                if k_mean is not None:
                    se[k_mean] = standard_error(bm.mean[:, i])
                if k_abs is not None:
                    se[k_abs] = standard_error(bm.mean_abs[:, i])
                if k_rms is not None:
                    se[k_rms] = rms_standard_error(bm.mean_square[:, i], out[k_rms])
        gi = _GAP
        g_min, g_max = a_min[gi], a_max[gi]
        out["min_gap_m"] = g_min
        out["max_gap_m"] = g_max
        y0 = psys.y0
        out["max_travel_m"] = float(max(g_max - y0, y0 - g_min))
        L = c.L
        out["gap_margin_m"] = float(min(g_min, L - g_max))
        # the net spring force is monotonic in the gap, so its largest magnitude is at one of the extreme gaps
        # (those inside the travel; reported when each of them gives a finite force)
        p, tab = psys.p, psys.tab
        f_lo = abs(float(K.spring_force(g_min, p, tab)[0])) if 0.0 < g_min < L else None
        f_hi = abs(float(K.spring_force(g_max, p, tab)[0])) if 0.0 < g_max < L else None
        if f_lo is None:
            f_lo = f_hi  # only the other one (or neither) is inside
        elif f_hi is None:
            f_hi = f_lo
        if f_lo is not None and math.isfinite(f_lo) and math.isfinite(f_hi):
            out["peak_magnetic_force_N"] = max(f_lo, f_hi)
        if two:
            ti = _TYRE
            r_t = _sqrt0(a_sq[ti] / n)
            out["rms_dynamic_tyre_force_N"] = r_t
            out["static_tyre_load_N"] = c.static_tyre
            out["tyre_load_ratio_rms"] = r_t / c.static_tyre
            if bm is not None:
                se["rms_dynamic_tyre_force_N"] = rms_standard_error(bm.mean_square[:, ti], r_t)
                se["tyre_load_ratio_rms"] = se["rms_dynamic_tyre_force_N"] / c.static_tyre
            out["tyre_liftoff_samples"] = int(info[K.I_LIFTOFF_N])
            out["tyre_liftoff_first_s"] = info[K.I_LIFTOFF_T] if info[K.I_LIFTOFF_T] >= 0 else None
            out["tyre_liftoff_events"] = int(info[K.I_LIFTOFF_EV])
        wi = _WEIGHTED
        if raw.filt_ok:
            rw = _sqrt0(a_sq[wi] / n)
            out["a_w_m_s2"] = rw
            if bm is not None:
                se["a_w_m_s2"] = rms_standard_error(bm.mean_square[:, wi], rw)
            out["vdv_m_s175"] = float((acc[5, wi] * float(raw.dt_out)) ** 0.25)
            out["crest_factor_weighted"] = _peak(a_max[wi], a_min[wi]) / rw if rw > 0 else None
        else:
            out["a_w_m_s2"] = None
        if eff is not None:
            out["mean_eq11_recoverable_W"] = a_sum[_EQ11] / n * tot
            out["mean_eq13_gap_recoverable_W"] = a_sum[_EQ13G] / n * tot
            out["mean_eq13_deviation_recoverable_W"] = a_sum[_EQ13D] / n * tot
            if bm is not None:
                for key, j in (("mean_eq11_recoverable_W", _EQ11), ("mean_eq13_gap_recoverable_W", _EQ13G),
                               ("mean_eq13_deviation_recoverable_W", _EQ13D)):
                    se[key] = standard_error(bm.mean[:, j]) * eff.total
    ev_t = info[K.I_EVENT_T]
    code = int(info[K.I_STATUS])
    if code == K.ST_CONTACT:
        out["contact_time_s"] = ev_t
        out["contact_speed_m_per_s"] = abs(info[K.I_EVENT_V])
        out["contact_side"] = "bottom" if info[K.I_EVENT_SIDE] < 0 else "top"
    else:
        out["contact_time_s"] = out["contact_speed_m_per_s"] = out["contact_side"] = None
    out["radicand_negative_time_s"] = ev_t if code == K.ST_RADICAND else None
    out["bump_stop_first_s"] = info[K.I_BUMP_T] if info[K.I_BUMP_T] >= 0 else None
    # contact events in the averaging window, counted on the output samples (an engagement shorter than one output
    # interval can be missed; bump_stop_first_s is from every integration step)
    out["bump_stop_samples"] = int(info[K.I_BUMP_N])
    out["bump_stop_events"] = int(info[K.I_BUMP_EV])
    out["equilibrium_gap_m"] = psys.y0
    if c.eq9 and n > 0:
        out["eq9_radicand_negative_fraction"] = info[K.I_RADNEG_N] / n
    if "mean_abs_relative_acceleration_m_s2" in out:
        primary, labels = _band("paper", out["mean_abs_relative_acceleration_m_s2"])
        out["paper_comfort_band"] = primary
        out["paper_comfort_bands"] = list(labels)
    if out.get("a_w_m_s2") is not None:
        primary, labels = _band("iso", out["a_w_m_s2"])
        out["iso_comfort_band"] = primary
        out["iso_comfort_bands"] = list(labels)
    if se:  # each error right after its value; omitted where the value is (None) or the error is not finite
        out = {k2: v2 for k, v in out.items() for k2, v2 in _with_se(k, v, se)}
    return out


_GROUP = K.OBS_GROUP.tolist()  # the OMIT_* bit of each observable, as Python ints


class _Constants(NamedTuple):
    """What the summary and the ledger read from a packed system's ``p``, as Python values (one ``tolist``)."""

    two: bool  # the quarter car
    ied: int | None  # eddy-loss state (device tables), else None
    ifr: int | None  # friction-loss state
    idiss: tuple[int, ...]  # the dissipation states: mechanical, electrical, stops, (tyre), (eddy, friction)
    coil: bool  # p[P_RTOT] > 0
    load_frac: Any  # p[P_RLOAD] / p[P_RTOT] (a numpy scalar, as the summary has always reported it), or 1.0
    L: float  # travel [m]
    static_tyre: float  # static tyre load k_t x_u0 [N] (quarter car)
    eq9: bool  # the paper's Eq. 9 damping law
    law: int  # force law code
    irrelevant: frozenset[str]  # the signals that do not apply (:func:`_irrelevant`)
    take_diss: Callable[[list[float]], tuple[float, ...]]  # itemgetter(*idiss): the dissipation states' values


def _constants(psys: PackedSystem) -> _Constants:
    """The :class:`_Constants` of ``psys``, memoised by the content of ``p`` and the model code (exact whatever
    the caller did to its own packing; a miss costs the computation, ~3 us)."""
    key = (psys.model, psys.p.tobytes())
    c = _CONSTANTS.get(key)
    if c is None:
        c = _compute_constants(psys)
        _CONSTANTS.put(key, c)
    return c


_CONSTANTS = BoundedMemo(256)  # (model code, bytes of p) -> _Constants


def _compute_constants(psys: PackedSystem) -> _Constants:
    p = psys.p
    pl = p.tolist()
    two = psys.model == K.MODEL_2DOF
    if pl[K.P_DEV] > 0:
        ied, ifr = int(pl[K.P_SED]), int(pl[K.P_SFR])
    else:
        ied = ifr = None
    if two:
        idiss = (K.S2_EM, K.S2_EE, K.S2_EB, K.S2_ET)
    else:
        idiss = (K.S1_EM, K.S1_EE, K.S1_EB)
    if ied is not None:
        idiss = (*idiss, ied, ifr)
    coil = pl[K.P_RTOT] > 0
    return _Constants(two, ied, ifr, idiss, coil, p[K.P_RLOAD] / p[K.P_RTOT] if coil else 1.0, pl[K.P_L],
                      float(p[K.P_KTYRE] * p[K.P_XU0]), int(pl[K.P_DLAW]) == K.DAMP_EQ9, int(pl[K.P_LAW]),
                      _irrelevant(psys), itemgetter(*idiss))


def _rate_errors(se: dict, bm, iw: int, im: int, ie: int, it: int | None, ied: int | None, ifr: int | None,
                 idiss: tuple[int, ...], c: _Constants, eff) -> None:
    """The standard errors of the mean powers (random input): each rate's batch means, scaled."""
    def rate_se(key, idx, scale=1.0):
        se[key] = abs(scale) * standard_error(bm.rates[:, list(idx)].sum(axis=1))

    rate_se("mean_input_power_W", [iw])
    rate_se("mean_electrical_power_W", [ie])
    rate_se("mean_mechanical_power_W", [im])
    if ied is not None:
        rate_se("mean_eddy_power_W", [ied])
        rate_se("mean_friction_power_W", [ifr])
    rate_se("mean_dissipated_power_W", idiss)
    rate_se("mean_total_dissipation_W", idiss)
    if it is not None:
        rate_se("mean_tyre_dissipation_W", [it])
    load_frac = c.load_frac
    rate_se("mean_load_power_W", [ie], load_frac)
    if eff is not None:
        if c.coil:
            rate_se("mean_recoverable_power_W", [ie], load_frac * eff.mppt * eff.system)
        else:
            rate_se("mean_recoverable_power_W", [ie], eff.total)


@cache
def _put_rows(omit: int) -> tuple[tuple, ...]:
    """The rows of :data:`_PUT` whose observable group the kernel computed (``omit``: its ``OMIT_*`` bits)."""
    return tuple(row for row in _PUT if not _GROUP[row[0]] & omit)


def _band(scale: str, value: float) -> tuple[str, tuple[str, ...]]:
    """``(primary, labels)`` of :func:`magspring.metrics.comfort.paper_comfort_band` (``scale="paper"``) or
    :func:`~magspring.metrics.comfort.comfort_band` (``"iso"``) for an acceleration ``value`` [m/s^2].

    The bands are intervals between a few limits, so a verdict is the same at each limit and on each open interval
    between two limits: the table (:func:`_band_table`) holds the function's own verdict at every limit and at one
    point inside every interval; a value outside ``[first limit, inf)`` or NaN goes to the function itself."""
    tab = _BAND_TABLES.get(scale)
    if tab is None:
        tab = _BAND_TABLES[scale] = _band_table(scale)
    limits, at, between, fn = tab
    if value >= limits[0] and value < math.inf:
        i = bisect_left(limits, value)
        return at[i] if i < len(limits) and limits[i] == value else between[i]
    v = fn(value)
    return v.primary, v.labels


_BAND_TABLES: dict[str, tuple] = {}


def _band_table(scale: str) -> tuple:
    """The verdicts of :func:`_band`: (limits, verdict at each limit, verdict inside each interval, function)."""
    from magspring.metrics import comfort
    from magspring.metrics.exposure import ISO_COMFORT_BANDS, PAPER_COMFORT_BANDS

    fn, bands = ((comfort.paper_comfort_band, PAPER_COMFORT_BANDS) if scale == "paper"
                 else (comfort.comfort_band, ISO_COMFORT_BANDS))
    limits = sorted({x for b in bands for x in (b.lower, b.upper) if math.isfinite(x)})

    def verdict(v):
        r = fn(v)
        return r.primary, r.labels

    at = [verdict(x) for x in limits]
    # between[i]: the open interval below limits[i] (i >= 1), between[len]: above the last limit
    between = [None] + [verdict(0.5 * (a + b)) for a, b in pairwise(limits)]
    between.append(verdict(2.0 * limits[-1] + 1.0))
    return limits, at, between, fn


def _sqrt0(v: float) -> float:
    """``np.sqrt(np.maximum(v, 0.0))`` of one float (NaN stays NaN)."""
    return math.sqrt(v) if v > 0.0 else (v if v != v else 0.0)


def _peak(hi: float, lo: float) -> float:
    """``np.maximum(np.abs(hi), np.abs(lo))`` of two floats (NaN if either is)."""
    a, b = abs(hi), abs(lo)
    if a != a or b != b:
        return math.nan
    return a if a >= b else b


def _with_se(key: str, value: Any, se: dict[str, float]) -> list[tuple[str, Any]]:
    err = se.get(key)
    if err is None or value is None or not math.isfinite(err):
        return [(key, value)]
    return [(key, value), (f"{key}_se", float(err))]


def ledger_from(psys: PackedSystem, pexc: PackedExcitation, raw: RawRun, t_end: float, *,
                constants: _Constants | None = None, window: tuple[list[float], float] | None = None) -> EnergyLedger:
    """Energy ledger over the averaging window from the energy states and the stored energy at both ends
    (``constants``: :func:`_constants` of ``psys``, ``window``: :func:`_window` of the run, when the caller has
    them)."""
    ts = float(raw.info[K.I_SETTLE_T])
    ds, tw = _window(raw, ts, t_end) if window is None else window
    if tw <= 0:
        return EnergyLedger(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    c = _constants(psys) if constants is None else constants
    one = not c.two
    change = _stored_energy(psys, pexc, c, raw.s_final, t_end) - _stored_energy(psys, pexc, c, raw.s_settle, ts)
    ied, ifr = c.ied, c.ifr
    if one:
        iw, im, ie, ib, tyre = ds[K.S1_WIN], ds[K.S1_EM], ds[K.S1_EE], ds[K.S1_EB], 0.0
    else:
        iw, im, ie, ib, tyre = ds[K.S2_WIN], ds[K.S2_EM], ds[K.S2_EE], ds[K.S2_EB], ds[K.S2_ET]
    return _frozen(EnergyLedger, input_work=iw, mechanical=im, electrical=ie, bump_stops=ib, tyre=tyre,
                   stored_change=change, duration=tw, eddy=ds[ied] if ied is not None else None,
                   friction=ds[ifr] if ifr is not None else None)


def _stored_energy(psys: PackedSystem, pexc: PackedExcitation, c: _Constants, s: np.ndarray, t: float) -> float:
    """Stored energy [J] of state ``s`` at time ``t`` [s] (infinite at contact under the dipole laws)."""
    one = not c.two
    if c.law in _SINGULAR:
        y = float(psys.y0 + (s[0] if one else s[0] - s[2]))
        if not 0.0 < y < c.L:
            return math.inf  # the dipole laws' potential is infinite at contact
    p = psys.p
    e = float(K.stored_energy(psys.model, s, p, psys.tab))
    if not one:
        e += float(K.tyre_elastic_energy(s, p, t, pexc.ex, pexc.exa, pexc.exv, pexc.exd))
    return e


_SINGULAR = (K.LAW_PAPER, K.LAW_DIPOLE)
