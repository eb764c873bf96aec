"""Compiled bookkeeping shared by both integrators: output samples and their statistics, the weighting filter, the
event functions and the finiteness and end-stop checks."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from magspring.solve.kernels.excitation import sine_phase
from magspring.solve.kernels.forces import spring_force
from magspring.solve.kernels.layout import (
    ACC_IDX,
    B_N,
    B_S,
    B_SMAX,
    B_SUM,
    B_T,
    BATCH_IDX,
    I_BUMP_EV,
    I_BUMP_N,
    I_BUMP_T,
    I_EVENT_T,
    I_FLAGS,
    I_LIFTOFF_EV,
    I_LIFTOFF_N,
    I_LIFTOFF_T,
    I_NACC,
    I_NOUT,
    I_RADNEG_N,
    I_SETTLE_T,
    I_SIZE,
    LEAN_STATE_1DOF,
    LEAN_STATE_2DOF,
    MODEL_1DOF,
    MODEL_2DOF,
    NOBS,
    O_ABODY,
    O_AW,
    O_CONTACT,
    O_GAP,
    O_RADIC,
    OBS_AUX,
    OBS_GROUP,
    OMIT_AUX,
    OMIT_AW,
    OMIT_BATCH,
    OMIT_FORCE,
    P_CLR,
    P_IND,
    P_KB,
    P_L,
    P_OMIT,
    P_Y0,
    POWER_ACC,
    S1_I,
    S1_V,
    S1_X,
    S2_I,
    S2_VS,
    S2_VU,
    S2_XS,
    S2_XU,
    X_DT,
    X_KIND,
    X_N,
    X_T0,
)
from magspring.solve.kernels.observe import observe, observe_power, observe_state


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _gap(model, s, p):
    if model == MODEL_1DOF:
        return p[P_Y0] + s[S1_X]
    return p[P_Y0] + s[S2_XS] - s[S2_XU]


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _relvel(model, s):
    if model == MODEL_1DOF:
        return s[S1_V]
    return s[S2_VS] - s[S2_VU]


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _event_value(model, s, p, tab, which):
    """Event functions: which=0 gap (bottom contact at 0), 1 L - gap (top), 2 Eq. 9 radicand."""
    y = _gap(model, s, p)
    if which == 0:
        return y
    if which == 1:
        return p[P_L] - y
    _f, rad = spring_force(y, p, tab)
    return rad


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _add_sample(acc, k, o):
    """Add the value o of observable k to its sum, sum of squares, sum of magnitudes, maximum and minimum in acc."""
    acc[0, k] += o
    acc[1, k] += o * o
    acc[2, k] += abs(o)
    if o > acc[3, k]:
        acc[3, k] = o
    if o < acc[4, k]:
        acc[4, k] = o


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _accumulate(obs, acc, t, settle, omit):
    """Add the sample obs (t >= settle) to the statistics acc of the ``ACC_IDX`` observables not in the groups
    ``omit`` (``OMIT_*`` bits; the sum of 4th powers for O_AW only); returns 1 when it counted the sample."""
    if t < settle:
        return 0
    if omit & OMIT_AUX:  # a lean sample: the fixed list POWER_ACC, no group tests
        for kk in range(POWER_ACC.size):
            _add_sample(acc, POWER_ACC[kk], obs[POWER_ACC[kk]])
        return 1
    for kk in range(ACC_IDX.size):
        k = ACC_IDX[kk]
        if OBS_GROUP[k] & omit:
            continue
        o = obs[k]
        _add_sample(acc, k, o)
        if k == O_AW:  # the VDV's 4th powers
            o2 = o * o
            acc[5, k] += o2 * o2
    return 1


@njit(cache=True, nogil=True, _nrt=False, forceinline=False)
def batch_sample(obs, s, bat, t, omit=0):
    """Add one averaged output sample (t >= settle) to its batch (layout ``B_*``): O(1), the batch from t.

    The first sample of a batch stores the time and the state (whose energy integrals, differenced between batch
    starts, give the batch's mean powers); every sample adds to the sums of the observables in ``BATCH_IDX`` but
    those of the groups ``omit`` (``OMIT_*`` bits [-]; default 0, all).
    """
    nb = bat.shape[0] - 1
    b = int((t - bat[nb, 0]) * bat[nb, 1])
    if b >= nb:
        b = nb - 1
    if b < 0:
        b = 0
    if b != int(bat[nb, 2]):
        bat[nb, 2] = b
        bat[b, B_T] = t
        for j in range(min(s.size, B_SMAX)):
            bat[b, B_S + j] = s[j]
    bat[b, B_N] += 1.0
    for jj in range(BATCH_IDX.size):
        if OBS_GROUP[BATCH_IDX[jj]] & omit:
            continue
        o = obs[BATCH_IDX[jj]]
        c = B_SUM + 3 * jj
        bat[b, c] += o
        bat[b, c + 1] += o * o
        bat[b, c + 2] += abs(o)


@njit(cache=True, nogil=True, _nrt=False, forceinline=False)
def init_batches(bat, settle, t_end):
    """Clear the batch array ``bat`` (shape (NB + 1, NBCOL)) for the window [settle [s], t_end [s]]."""
    nb = bat.shape[0] - 1
    for b in range(bat.shape[0]):
        for c in range(bat.shape[1]):
            bat[b, c] = 0.0
    for b in range(nb):
        bat[b, B_T] = -1.0
    w = t_end - settle
    bat[nb, 0] = settle
    bat[nb, 1] = nb / w if w > 0.0 else 0.0
    bat[nb, 2] = -1.0


@njit(cache=True, nogil=True, _nrt=False, forceinline=False, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _weight(x, filt):
    """One sample through the weighting filter: rows [b0, b1, b2, a0, a1, a2, z0, z1] (DF-II transposed)."""
    for j in range(filt.shape[0]):
        y = filt[j, 0] * x + filt[j, 6]
        filt[j, 6] = filt[j, 1] * x - filt[j, 4] * y + filt[j, 7]
        filt[j, 7] = filt[j, 2] * x - filt[j, 5] * y
        x = y
    return x


@njit(cache=True, nogil=True, _nrt=False, forceinline=False, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _record(model, t, s, p, tab, ex, exa, exv, exd, work, obs, acc, settle, store, out_t, out_obs, info, k,
            s_settle, bat, filt, sel, omit):
    """One output sample at (t [s], s): the observables of the groups ``omit`` (:func:`sample_omit`) does not leave
    out, the event counters, the statistics, the batch sums, and the stored columns sel."""
    if omit & OMIT_AUX:
        c, sn = sine_phase(t, ex)
        observe_power(model, t, s, p, tab, ex, exa, exv, exd, obs, c, sn)
    elif omit & OMIT_FORCE:
        observe_state(model, t, s, p, tab, ex, exa, exv, exd, work, obs)
    else:
        observe(model, t, s, p, tab, ex, exa, exv, exd, work, obs)
    obs[O_AW] = _weight(obs[O_ABODY], filt) if filt.shape[0] > 0 and (omit & OMIT_AW) == 0 else 0.0
    if info[I_SETTLE_T] < 0.0 and t >= settle:
        info[I_SETTLE_T] = t
        for j in range(s.size):
            s_settle[j] = s[j]
    _tally(model, t, p, obs, acc, settle, info, omit)
    if t >= settle and (omit & OMIT_BATCH) == 0:
        batch_sample(obs, s, bat, t, omit)
    if store:
        _store(t, obs, out_t, out_obs, info, k, sel)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def record_lean(model, t, s, p, tab, ex, exa, exv, exd, obs, acc, settle, store, out_t, out_obs, info, k, sel,
                omit, c, sn):
    """:func:`_record` of a lean sample (``omit`` has OMIT_AUX and OMIT_BATCH) that does not open the averaging
    window (``info[I_SETTLE_T] >= 0`` or ``t < settle``): :func:`observe_power` with the sinusoid's cos and sin at
    t given (c, sn [-]: :func:`~.excitation.sine_at_sample`), the event counters, the statistics and the stored
    columns, the same as :func:`_record`'s but for the sinusoid's pair (fresh there, rotated here: within ~1e-14);
    inlined at the integrators' sample loops (fewer arguments, no call)."""
    observe_power(model, t, s, p, tab, ex, exa, exv, exd, obs, c, sn)
    _tally(model, t, p, obs, acc, settle, info, omit)
    if store:
        _store(t, obs, out_t, out_obs, info, k, sel)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _tally(model, t, p, obs, acc, settle, info, omit):
    """A sample's event counters (negative Eq. 9 radicand, tyre lift-offs, end-stop engagements) and statistics."""
    if obs[O_RADIC] < 0.0 and t >= settle:
        info[I_RADNEG_N] += 1
    if t >= settle:
        prev = int(info[I_FLAGS])
        flags = 0
        if model == MODEL_2DOF and obs[O_CONTACT] < 0.5:
            flags |= 1
            info[I_LIFTOFF_N] += 1
            if info[I_LIFTOFF_T] < 0.0:
                info[I_LIFTOFF_T] = t
            if (prev & 1) == 0:
                info[I_LIFTOFF_EV] += 1
        if p[P_KB] > 0.0 and (obs[O_GAP] < p[P_CLR] or obs[O_GAP] > p[P_L] - p[P_CLR]):
            flags |= 2
            info[I_BUMP_N] += 1
            if (prev & 2) == 0:
                info[I_BUMP_EV] += 1
        info[I_FLAGS] = flags
    info[I_NACC] += _accumulate(obs, acc, t, settle, omit)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _store(t, obs, out_t, out_obs, info, k, sel):
    """Store sample k: its time and the observables sel."""
    out_t[k] = t
    for j in range(sel.size):
        out_obs[j, k] = obs[sel[j]]
    info[I_NOUT] = k + 1


@njit(cache=True, nogil=True, _nrt=False, forceinline=False, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def sample_omit(p, store, sel, obs):
    """The observable groups the output samples of a run leave out (``OMIT_*`` bits [-]): p[P_OMIT], plus OMIT_AUX
    when the force group is left out and no stored column (``sel``, when ``store``) is an auxiliary observable
    (``OBS_AUX``); also clears the observable vector ``obs`` (a lean sample writes only its own entries)."""
    for k in range(NOBS):
        obs[k] = 0.0
    omit = int(p[P_OMIT])
    if omit & OMIT_FORCE:
        aux = False
        if store:
            for j in range(sel.size):
                if OBS_AUX[sel[j]]:
                    aux = True
        if not aux:
            omit |= OMIT_AUX
    return omit


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def sample_state_size(model, n, omit, p):
    """State components an output sample reads [-], the first ones of the state: without batch sums (``OMIT_BATCH``,
    whose batch starts keep the state) the positions and velocities alone (``LEAN_STATE_1DOF`` /
    ``LEAN_STATE_2DOF``: the energy integrals are not observables), or up to the coil current (``S1_I`` / ``S2_I``)
    where a full sample (no ``OMIT_AUX``) reads that state (an inductance, ``p[P_IND] > 0``); else all n. The
    sample that opens the averaging window reads all n in any case (its state is the window's start)."""
    if omit & OMIT_BATCH:
        if omit & OMIT_AUX or p[P_IND] <= 0.0:
            return LEAN_STATE_1DOF if model == MODEL_1DOF else LEAN_STATE_2DOF
        return (S1_I if model == MODEL_1DOF else S2_I) + 1
    return n


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def sample_rhs_reusable(t, ex, omit):
    """Whether the output sample just recorded at time t [s] (:func:`_record`) left in ``work`` the right-hand side
    the integrator's stage would compute at (t, the same state), bit for bit: the sample evaluated it (the force
    group is not omitted, ``omit`` [-]) with the acceleration of :func:`~.excitation.excite`, which equals
    :func:`~.excitation.excite_acc`'s inside the sampled record (both interpolate the same way) but not beyond its
    ends, where the two clamp differently."""
    if omit & OMIT_FORCE:
        return False
    kind = int(ex[X_KIND])
    if kind == 2 or kind == 3:
        x = (t - ex[X_T0]) / ex[X_DT]
        i = math.floor(x)
        return 0 <= i < int(ex[X_N]) - 1
    return True


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _check_finite(s, n):
    for i in range(n):
        if not math.isfinite(s[i]):
            return False
    return True


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _bump_check(model, s, p, t, info):
    if p[P_KB] > 0.0 and info[I_BUMP_T] < 0.0:
        y = _gap(model, s, p)
        if y < p[P_CLR] or y > p[P_L] - p[P_CLR]:
            info[I_BUMP_T] = t


@njit(cache=True, nogil=True, _nrt=False, forceinline=False, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def init_accumulators(acc, info):
    for k in range(NOBS):
        acc[0, k] = 0.0
        acc[1, k] = 0.0
        acc[2, k] = 0.0
        acc[3, k] = -np.inf
        acc[4, k] = np.inf
        acc[5, k] = 0.0
    for i in range(I_SIZE):
        info[i] = 0.0
    info[I_LIFTOFF_T] = -1.0
    info[I_BUMP_T] = -1.0
    info[I_EVENT_T] = -1.0
    info[I_SETTLE_T] = -1.0
