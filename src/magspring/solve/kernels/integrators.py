"""Compiled point integrators: the adaptive Dormand-Prince 5(4), a clone of scipy's RK45, and fixed-step RK4.

The adaptive integrator reproduces ``scipy.integrate.solve_ivp(method="RK45")`` (scipy/integrate/_ivp/rk.py):
same Dormand-Prince tableau, same initial-step selection (Hairer, Norsett & Wanner, Solving ODEs I, II.4), same
RMS error norm with ``scale = atol + max(|y|, |y_new|) rtol``, same controller (safety 0.9, factors 0.2..10, no
growth after a rejection) and the same 4th-order dense output. Terminal events (contact) are located on the dense
output by bisection to round-off.

The fixed-step RK4 adds substeps where the local natural frequency needs them (local step control) and locates
events on the cubic Hermite interpolant between its steps. Both integrate one point; :mod:`.drivers` loops over a
batch.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from magspring.solve.kernels.dp54_tableau import (
    E0,
    E1,
    E2,
    E3,
    E4,
    E5,
    E6,
    MAX_FACTOR,
    MIN_FACTOR,
    MIN_STEP_BOUND,
    SAFETY,
    _dense,
    _dense_part,
    _dp54_dense_coefficients,
    _dp54_stage_input,
    _ulp,
)
from magspring.solve.kernels.excitation import sine_at_sample, sine_rotation
from magspring.solve.kernels.forces import coil_step_omega, device_terms, friction_slope, spring_stiffness
from magspring.solve.kernels.layout import (
    DAMP_EQ9,
    I_EVENT_SIDE,
    I_EVENT_T,
    I_EVENT_V,
    I_NFEV,
    I_NREJ,
    I_NSTEP,
    I_PROGRESS,
    I_SETTLE_T,
    I_STATUS,
    I_SUBSTEPS,
    I_T,
    MODEL_1DOF,
    NOBS,
    OMIT_AUX,
    P_DEV,
    P_DLAW,
    P_FRT,
    P_IND,
    P_KT,
    P_KTT,
    P_KTYRE,
    P_MASS,
    P_MU,
    P_RTOT,
    P_RULE,
    P_Y0,
    RULE_STOP,
    S1_V,
    S1_X,
    S2_VS,
    S2_VU,
    S2_XS,
    S2_XU,
    ST_CONTACT,
    ST_MAXSTEPS,
    ST_NONFINITE,
    ST_OK,
    ST_RADICAND,
    ST_STEP,
)
from magspring.solve.kernels.output import (
    _bump_check,
    _check_finite,
    _event_value,
    _record,
    _relvel,
    init_accumulators,
    init_batches,
    record_lean,
    sample_omit,
    sample_rhs_reusable,
    sample_state_size,
)
from magspring.solve.kernels.rhs import rhs, rhs_hot


@njit(cache=True, nogil=True, _nrt=False, forceinline=False, no_cpython_wrapper=True, no_cfunc_wrapper=True,
      inline="always")
def _dp54_point(model, p, tab, ex, exa, exv, exd, s0, t_end, rtol, atol, max_step, dt_out, settle,
                store, out_t, out_obs, acc, info, s_final, s_settle, bat, filt, sel, max_steps, ws):
    """Adaptive Dormand-Prince 5(4), a step-for-step clone of scipy's RK45 (module docstring).

    Outputs are the observables on the grid ``k * dt_out`` (dense output), accumulated (and stored if
    ``store``). Terminal events: contact (gap 0 or L), and the Eq. 9 radicand turning negative when the
    paper model's rule is "stop". Returns the status code (also in ``info[I_STATUS]``).
    """
    n = s0.size
    init_accumulators(acc, info)
    init_batches(bat, settle, t_end)
    y = ws[0, :n]
    f = ws[1, :n]
    work = ws[2, :n]
    ynew = ws[3, :n]
    ystage = ws[4, :n]
    scale = ws[6, :n]
    ytmp = ws[7, :n]
    obs = ws[8, :NOBS]
    # stages and dense-output coefficients (transposed: Q[c, i]); whole rows (the first n columns used) so that
    # numba types them C-contiguous (a [:, :n] slice is 'A' layout: strided access, no vectorised loops)
    K = ws[9:16]
    Q = ws[16:20]
    omit = sample_omit(p, store, sel, obs)
    nd = sample_state_size(model, n, omit, p)  # state components an output sample reads
    lean = (omit & OMIT_AUX) != 0  # the samples compute only the power summary's observables (record_lean)
    for i in range(n):
        y[i] = s0[i]
    t = 0.0
    rhs(model, t, y, f, p, tab, ex, exa, exv, exd)
    nfev = 1
    # --- initial step (scipy.integrate._ivp.common.select_initial_step, order 4)
    interval = abs(t_end)
    for i in range(n):
        scale[i] = atol[i] + abs(y[i]) * rtol
    d0 = 0.0
    d1 = 0.0
    for i in range(n):
        d0 += (y[i] / scale[i]) ** 2
        d1 += (f[i] / scale[i]) ** 2
    d0 = math.sqrt(d0 / n)
    d1 = math.sqrt(d1 / n)
    if d0 < 1e-5 or d1 < 1e-5:
        h0 = 1e-6
    else:
        h0 = 0.01 * d0 / d1
    h0 = min(h0, interval)
    for i in range(n):
        ytmp[i] = y[i] + h0 * f[i]
    rhs(model, t + h0, ytmp, work, p, tab, ex, exa, exv, exd)
    nfev += 1
    d2 = 0.0
    for i in range(n):
        d2 += ((work[i] - f[i]) / scale[i]) ** 2
    d2 = math.sqrt(d2 / n) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 5.0)
    h_abs = min(100 * h0, h1, interval, max_step)
    for i in range(n):
        K[0, i] = f[i]
    # --- first output at t = 0
    kout = np.int64(0)  # typed int64, not the literal 0: one compiled _record serves every call
    n_out_max = out_t.size if store else 0
    _record(model, 0.0, y, p, tab, ex, exa, exv, exd, work, obs, acc, settle, store, out_t, out_obs, info, kout,
            s_settle, bat, filt, sel, omit)
    kout += 1
    # the sinusoid's cos and sin at the lean samples: rotated from the previous sample's (sine_at_sample)
    cd, sd = sine_rotation(ex, dt_out)
    rc, rs = 1.0, 0.0
    krot = kout - 2  # the sample (rc, rs) belong to: none yet
    status = ST_OK
    rule_stop = int(p[P_DLAW]) == DAMP_EQ9 and int(p[P_RULE]) == RULE_STOP
    nstep = 0
    nrej = 0
    err_exp = -1.0 / 5.0
    while t < t_end:
        if nstep >= max_steps:
            status = ST_MAXSTEPS
            break
        # scipy's min_step = 10 ulp(t), computed only when a step comes near it: MIN_STEP_BOUND t >= 10 ulp(t)
        min_step = MIN_STEP_BOUND * t if t > 0.0 else 10.0 * _ulp(t)
        if h_abs > max_step:
            h_abs = max_step
        elif h_abs < min_step:
            min_step = 10.0 * _ulp(t)
            if h_abs < min_step:
                h_abs = min_step
        accepted = False
        rejected = False
        failed = False
        h = 0.0
        t_new = t
        while not accepted:
            if h_abs < min_step:
                min_step = 10.0 * _ulp(t)
                if h_abs < min_step:
                    failed = True
                    break
            h = h_abs
            t_new = t + h
            if t_new - t_end > 0:
                t_new = t_end
            h = t_new - t
            h_abs = abs(h)
            # rk_step (K[0] holds f(t, y): set before the loop and, at each accepted step, from its FSAL stage)
            for st in range(1, 7):
                # stages 1..5 at t + c h; stage 6 is the FSAL evaluation at (t + h, y_new)
                tst = _dp54_stage_input(st, t, y, K, h, ystage, ynew)
                rhs_hot(model, tst, ystage, K[st], p, tab, ex, exa, exv, exd)  # (straight into its stage row)
            nfev += 6
            # the error norm, and a finiteness check without a branch per component: x * 0.0 is 0 for finite x,
            # NaN for inf and NaN, so chk is 0 exactly when every y_new and error component is finite
            chk = 0.0
            en = 0.0
            for i in range(n):
                e = (K[0, i] * E0 + K[1, i] * E1 + K[2, i] * E2 + K[3, i] * E3 + K[4, i] * E4 + K[5, i] * E5
                     + K[6, i] * E6)
                ei = e * h
                yn = ynew[i]
                chk += yn * 0.0 + ei * 0.0
                en += (ei / (atol[i] + max(abs(y[i]), abs(yn)) * rtol)) ** 2
            error_norm = math.sqrt(en / n) if chk == 0.0 else np.inf
            if error_norm < 1.0:
                if error_norm == 0.0:
                    factor = MAX_FACTOR
                else:
                    factor = min(MAX_FACTOR, SAFETY * error_norm ** err_exp)
                if rejected:
                    factor = min(1.0, factor)
                h_abs *= factor
                accepted = True
            else:
                if math.isfinite(error_norm):
                    h_abs *= max(MIN_FACTOR, SAFETY * error_norm ** err_exp)
                else:
                    h_abs *= MIN_FACTOR
                rejected = True
                nrej += 1
        if failed:
            status = ST_STEP
            break
        nstep += 1
        if (nstep & 1023) == 0:
            info[I_PROGRESS] = t_new
        # the dense-output coefficients (Q = K^T P) only for a step with an output sample or an event in it, and
        # only of the components the samples read (nq of them so far; all n for an event)
        nq = 0
        # --- events on [t, t_new]
        ev_theta = 2.0
        ev_kind = -1
        for which in range(3):
            if which == 2 and not rule_stop:
                continue
            g_new = _event_value(model, ynew, p, tab, which)
            if g_new <= 0.0:
                if nq < n:
                    _dp54_dense_coefficients(K, Q, n, nq)
                    nq = n
                lo = 0.0
                hi = 1.0
                for _it in range(80):
                    mid = 0.5 * (lo + hi)
                    _dense(y, Q, h, mid, ytmp)
                    if _event_value(model, ytmp, p, tab, which) <= 0.0:
                        hi = mid
                    else:
                        lo = mid
                    if hi - lo < 1e-16:
                        break
                if hi < ev_theta:
                    ev_theta = hi
                    ev_kind = which
        t_stop = t_new
        if ev_kind >= 0:
            t_stop = t + ev_theta * h
        # --- outputs in (t, t_stop]
        while True:
            tk = kout * dt_out
            if tk > t_stop + 1e-9 * dt_out or tk > t_end + 1e-9 * dt_out:
                break
            if store and kout >= n_out_max:
                break
            theta = (tk - t) / h if h > 0 else 1.0
            if theta > 1.0:
                theta = 1.0
            nk = n if info[I_SETTLE_T] < 0.0 and tk >= settle else nd  # the window's first sample: all of it
            if nq < nk:
                _dp54_dense_coefficients(K, Q, nk, nq)
                nq = nk
            _dense_part(y, Q, h, theta, ytmp, nk)
            if lean and nk < n:  # a lean sample that does not open the window (sample_state_size)
                rc, rs = sine_at_sample(kout, krot, rc, rs, cd, sd, tk, ex)
                krot = kout
                record_lean(model, tk, ytmp, p, tab, ex, exa, exv, exd, obs, acc, settle, store, out_t, out_obs,
                            info, kout, sel, omit, rc, rs)
            else:
                _record(model, tk, ytmp, p, tab, ex, exa, exv, exd, work, obs, acc, settle, store, out_t, out_obs,
                        info, kout, s_settle, bat, filt, sel, omit)
            kout += 1
        if ev_kind >= 0:
            _dense(y, Q, h, ev_theta, ytmp)
            for i in range(n):
                y[i] = ytmp[i]
            t = t_stop
            info[I_EVENT_T] = t
            info[I_EVENT_V] = _relvel(model, y)
            if ev_kind == 2:
                status = ST_RADICAND
            else:
                status = ST_CONTACT
                info[I_EVENT_SIDE] = -1.0 if ev_kind == 0 else 1.0
            break
        y, ynew = ynew, y  # the accepted solution becomes the state (the buffers swap: no copy)
        for i in range(n):
            K[0, i] = K[6, i]
        t = t_new
        _bump_check(model, y, p, t, info)
        if not _check_finite(y, n):
            status = ST_NONFINITE
            break
    info[I_STATUS] = status
    info[I_T] = t
    info[I_NSTEP] = nstep
    info[I_NREJ] = nrej
    info[I_NFEV] = nfev
    for i in range(n):
        s_final[i] = y[i]
    return status


@njit(cache=True, nogil=True, _nrt=False, forceinline=False, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def local_omega(model, s, p, tab):
    """Fastest local angular frequency of the linearised system at state s [rad/s] (RK4 step control).

    With device friction the friction's viscous rate ``lambda = |dF_f/dv| / m`` (huge while the contact sticks,
    ``s F_c / (v_reg m)``) counts as ``lambda / 8``: the step control's ``omega h <= 0.25`` then keeps
    ``lambda h <= 2`` while it sticks, inside RK4's real-axis stability interval (-2.78, 0) on which its
    amplification factor stays in (0, 1): the stiff creep transient (duration ~1/lambda) decays monotonically, a
    little slower than exactly (0.33 against exp(-2) = 0.14 per step at the bound), and the quasi-static creep
    speed itself is exact; a sliding contact (|v| >> v_reg) adds nothing. A coil with inductance adds its
    circuit's rate (:func:`~magspring.solve.kernels.forces.coil_step_omega`: the current's decay R/L counts as
    ``(R/L) / 8`` by the same rule; an underdamped coil-mass pair as its frequency).
    """
    if model == MODEL_1DOF:
        return local_omega_1dof(model, s, p, tab)
    return local_omega_2dof(model, s, p, tab)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def local_omega_1dof(model, s, p, tab):
    """:func:`local_omega` of the 1-DOF models [rad/s] (``model`` is not read; the specialised entries bind it)."""
    y = p[P_Y0] + s[S1_X]
    w = math.sqrt(spring_stiffness(y, p, tab) / p[P_MASS])
    if p[P_FRT] > 0.0:
        w = max(w, 0.125 * friction_slope(y, s[S1_V], p, tab) / p[P_MASS])
    if p[P_IND] > 0.0:
        w = max(w, coil_step_omega(_coupling(y, p, tab), p[P_RTOT], p[P_IND], 1.0 / p[P_MASS]))
    return w


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def local_omega_2dof(model, s, p, tab):
    """:func:`local_omega` of the 2-DOF quarter car [rad/s] (``model`` is not read)."""
    y = p[P_Y0] + s[S2_XS] - s[S2_XU]
    k = spring_stiffness(y, p, tab)
    w = max(math.sqrt((k + p[P_KTYRE]) / p[P_MU]), math.sqrt(k / p[P_MASS]))
    if p[P_FRT] > 0.0:
        lam = friction_slope(y, s[S2_VS] - s[S2_VU], p, tab) * (1.0 / p[P_MASS] + 1.0 / p[P_MU])
        w = max(w, 0.125 * lam)
    if p[P_IND] > 0.0:
        w = max(w, coil_step_omega(_coupling(y, p, tab), p[P_RTOT], p[P_IND], 1.0 / p[P_MASS] + 1.0 / p[P_MU]))
    return w


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _coupling(y, p, tab):
    """Coil coupling K_t at gap y [m]: the device table's K_t(y) when present, else the constant [N/A]."""
    if p[P_DEV] > 0.0 and p[P_KTT] > 0.0:
        return device_terms(y, 0.0, p, tab)[0]
    return p[P_KT]


@njit(cache=True, nogil=True, _nrt=False, forceinline=False, no_cpython_wrapper=True, no_cfunc_wrapper=True,
      inline="always")
def _rk4_point(model, p, tab, ex, exa, exv, exd, s0, t_end, h, decim, settle, store, out_t, out_obs, acc,
               info, s_final, s_settle, bat, filt, sel, ws):
    """Classic fixed-step RK4 with step ``h`` [s]; observables every ``decim`` steps.

    Contact and the Eq. 9 stop rule are checked at every step; the crossing time is located on the cubic Hermite
    interpolant of the gap between the step's end points (from gap and relative velocity at both ends). When
    ``t_end`` is not a multiple of ``h`` the last step is shortened so that the run ends exactly at ``t_end``.

    An output sample that evaluates the right-hand side (the force group of observables) does so at the state and
    time where the next step begins: that step's first stage takes the sample's value (the same bits,
    :func:`~.output.sample_rhs_reusable`) instead of evaluating it again. ``info[I_NFEV]`` counts the stages, 4 per
    substep, the reused ones included.
    """
    n = s0.size
    init_accumulators(acc, info)
    init_batches(bat, settle, t_end)
    y = ws[0, :n]
    k1 = ws[1, :n]
    k2 = ws[2, :n]
    k3 = ws[3, :n]
    k4 = ws[4, :n]
    tmp = ws[5, :n]
    work = ws[6, :n]
    y_start = ws[7, :n]
    obs = ws[8, :NOBS]
    omit = sample_omit(p, store, sel, obs)
    for i in range(n):
        y[i] = s0[i]
    nfull = int(math.floor(t_end / h * (1.0 + 1e-12)))
    rem = t_end - nfull * h
    nsteps = nfull + 1 if rem > 1e-9 * h else nfull
    kout = np.int64(0)  # typed int64, not the literal 0: one compiled _record serves every call
    n_out_max = out_t.size if store else 0
    _record(model, 0.0, y, p, tab, ex, exa, exv, exd, work, obs, acc, settle, store, out_t, out_obs, info, kout,
            s_settle, bat, filt, sel, omit)
    kout += 1
    k1_ready = sample_rhs_reusable(0.0, ex, omit)  # work holds f(0, y): the first stage's value
    status = ST_OK
    rule_stop = int(p[P_DLAW]) == DAMP_EQ9 and int(p[P_RULE]) == RULE_STOP
    t = 0.0
    h_full = h
    nsub_total = 0
    wl_next = -1.0  # local omega at the current state, when already known [rad/s]
    t_fail = 0.0
    ngrid = 0  # grid steps begun
    for step in range(nsteps):
        ngrid += 1
        t = step * h_full
        h_grid = h_full if step < nfull else rem
        if (step & 4095) == 0:
            info[I_PROGRESS] = t
        # local step control: subdivide this grid step where the spring is much stiffer than at equilibrium
        # (near the magnets, on the end stops) so that omega_local * h <= 0.25 on every substep. omega is taken
        # at both ends of the grid step: the start (known) and the end of a first attempt; when the end is stiffer
        # than the substep allows (the step ran onto an end stop), the grid step is redone from its start with
        # finer substeps, until both ends satisfy the bound
        for i in range(n):
            y_start[i] = y[i]
        if wl_next < 0.0:
            wl_next = local_omega(model, y, p, tab)
        wl = wl_next
        nsub = 1
        if wl * h_grid > 0.25:
            nsub = int(math.ceil(wl * h_grid / 0.25))
        while True:
            if nsub > 100000:
                nsub = 100000
            h = h_grid / nsub
            nsub_total += nsub
            ev = -1
            for sub in range(nsub):
                ts = t + sub * h
                for stage in range(4):
                    if stage == 0:
                        for i in range(n):
                            tmp[i] = y[i]
                        tt = ts
                    elif stage == 3:
                        for i in range(n):
                            tmp[i] = y[i] + h * k3[i]
                        tt = ts + h
                    elif stage == 1:
                        for i in range(n):
                            tmp[i] = y[i] + 0.5 * h * k1[i]
                        tt = ts + 0.5 * h
                    else:
                        for i in range(n):
                            tmp[i] = y[i] + 0.5 * h * k2[i]
                        tt = ts + 0.5 * h
                    if k1_ready:  # stage 1 at the sample just recorded (sub 0 of a first attempt): its value
                        k1_ready = False
                    else:
                        rhs_hot(model, tt, tmp, work, p, tab, ex, exa, exv, exd)
                    kk = k1 if stage == 0 else (k2 if stage == 1 else (k3 if stage == 2 else k4))
                    for i in range(n):
                        kk[i] = work[i]
                for i in range(n):
                    tmp[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
                if not _check_finite(tmp, n):
                    status = ST_NONFINITE
                    t_fail = ts + h
                    break
                # events at the substep end
                for which in range(3):
                    if which == 2 and not rule_stop:
                        continue
                    if _event_value(model, tmp, p, tab, which) <= 0.0:
                        ev = which
                        break
                if ev >= 0:
                    # locate the crossing on the cubic Hermite interpolant of the state over the substep
                    rhs(model, ts + h, tmp, k4, p, tab, ex, exa, exv, exd)
                    lo = 0.0
                    hi = 1.0
                    for _it in range(80):
                        mid = 0.5 * (lo + hi)
                        _hermite_state(y, k1, tmp, k4, h, mid, work)
                        if _event_value(model, work, p, tab, ev) <= 0.0:
                            hi = mid
                        else:
                            lo = mid
                        if hi - lo < 1e-16:
                            break
                    _hermite_state(y, k1, tmp, k4, h, hi, work)
                    for i in range(n):
                        y[i] = work[i]
                    t_fail = ts + hi * h
                    status = ST_RADICAND if ev == 2 else ST_CONTACT
                    break
                for i in range(n):
                    y[i] = tmp[i]
            if status == ST_OK:
                wl_next = local_omega(model, y, p, tab)
                w_chk = wl_next
            elif status == ST_NONFINITE:
                w_chk = local_omega(model, y, p, tab)  # at the last finite state: was the substep too coarse?
            else:
                break  # contact / radicand event, located on the substep's interpolant
            if nsub >= 100000 or not math.isfinite(w_chk) or w_chk * h <= 0.25 * (1.0 + 1e-12):
                break
            # the end of this attempt is stiffer than its substeps allow (it ran onto an end stop or towards a
            # magnet): redo the grid step from its start, at least twice as finely
            nsub = max(2 * nsub, int(math.ceil(w_chk * h_grid / 0.25)))
            status = ST_OK
            wl_next = -1.0
            for i in range(n):
                y[i] = y_start[i]
        if status != ST_OK:
            t = t_fail
            if status == ST_CONTACT or status == ST_RADICAND:
                info[I_EVENT_T] = t
                info[I_EVENT_V] = _relvel(model, y)
                if status == ST_CONTACT:
                    info[I_EVENT_SIDE] = -1.0 if ev == 0 else 1.0
        if status != ST_OK:
            break
        t = (step + 1) * h_full if step < nfull else t_end
        _bump_check(model, y, p, t, info)
        if step < nfull and (step + 1) % decim == 0:
            if not store or kout < n_out_max:
                _record(model, t, y, p, tab, ex, exa, exv, exd, work, obs, acc, settle, store, out_t, out_obs,
                        info, kout, s_settle, bat, filt, sel, omit)
                kout += 1
                k1_ready = sample_rhs_reusable(t, ex, omit)
    info[I_STATUS] = status
    info[I_T] = t
    info[I_NSTEP] = nsub_total
    info[I_SUBSTEPS] = nsub_total - ngrid
    info[I_NFEV] = 4 * nsub_total
    for i in range(n):
        s_final[i] = y[i]
    return status


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _hermite_state(y0, f0, y1, f1, h, theta, out):
    t = theta
    t2 = t * t
    t3 = t2 * t
    h00 = 2 * t3 - 3 * t2 + 1
    h10 = t3 - 2 * t2 + t
    h01 = -2 * t3 + 3 * t2
    h11 = t3 - t2
    for i in range(y0.size):
        out[i] = h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i]
