"""Compiled observables: the output quantities at a state (gap, powers, accelerations, tyre force, the paper's
Eq. 11/13 powers) and the stored energies of the ledger."""

from __future__ import annotations

import math

from numba import njit

from magspring.solve.kernels.excitation import excite, excite_cs
from magspring.solve.kernels.forces import bump, device_terms, spring_force, spring_potential, tyre_force
from magspring.solve.kernels.layout import (
    DAMP_EQ9,
    MODEL_1DOF,
    NOBS,
    O_ABASE,
    O_ABODY,
    O_AREL,
    O_CONTACT,
    O_CURRENT,
    O_DAMP,
    O_EXC,
    O_FMAG,
    O_GAP,
    O_PELEC,
    O_PEQ11,
    O_PEQ13D,
    O_PEQ13G,
    O_PIN,
    O_PLOAD,
    O_PMECH,
    O_RADIC,
    O_ROAD,
    O_TYRE,
    O_VBASE,
    O_VLOAD,
    O_VREL,
    O_XU,
    P_CE,
    P_CM,
    P_DEV,
    P_DLAW,
    P_FSIGN,
    P_GTOT,
    P_GY,
    P_IND,
    P_KB,
    P_KT,
    P_KTT,
    P_KTYRE,
    P_LIFTOFF,
    P_MASS,
    P_MU,
    P_RLOAD,
    P_RTOT,
    P_RULE,
    P_WN,
    P_XU0,
    P_Y0,
    P_ZE,
    P_ZM,
    RULE_ABS,
    S1_EE,
    S1_EM,
    S1_I,
    S1_V,
    S1_WIN,
    S1_X,
    S2_EE,
    S2_EM,
    S2_I,
    S2_VS,
    S2_VU,
    S2_WIN,
    S2_XS,
    S2_XU,
)
from magspring.solve.kernels.rhs import _rhs_1dof_aux, _rhs_2dof_parts


@njit(cache=True, nogil=True, _nrt=False, forceinline=False)
def observe(model, t, s, p, tab, ex, exa, exv, exd, work, obs):
    """Fill the observable vector obs (O_* indices) at (t, s); work is a scratch array of the state size."""
    if model == MODEL_1DOF:
        observe_1dof(model, t, s, p, tab, ex, exa, exv, exd, work, obs)
    else:
        observe_2dof(model, t, s, p, tab, ex, exa, exv, exd, work, obs)


@njit(cache=True, nogil=True, _nrt=False, forceinline=False, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def observe_state(model, t, s, p, tab, ex, exa, exv, exd, work, obs):
    """:func:`observe` without the right-hand side: only the state group of observables (``OBS_GROUP`` 0: gap,
    velocities, excitation, Eq. 11/13 powers, magnet force, radicand, tyre force and contact, coil current and
    voltage), each the value :func:`observe` gives; the others are 0 (``work`` is not used)."""
    if model == MODEL_1DOF:
        observe_state_1dof(model, t, s, p, tab, ex, exa, exv, exd, work, obs)
    else:
        observe_state_2dof(model, t, s, p, tab, ex, exa, exv, exd, work, obs)


@njit(cache=True, nogil=True, _nrt=False, forceinline=False, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def observe_power(model, t, s, p, tab, ex, exa, exv, exd, obs, c, sn):
    """:func:`observe_state` less the auxiliary observables (``OBS_AUX``): only those a lean sample accumulates
    (``POWER_ACC``: gap, relative velocity, base acceleration, Eq. 11/13 powers, tyre force) and the event counters
    read (Eq. 9 radicand, tyre contact), each the value :func:`observe_state` gives when (c, sn) are the cos and
    sin of the sinusoid's phase at t (:func:`~.excitation.sine_phase`; the integrators' lean samples pass
    :func:`~.excitation.sine_at_sample`'s, within ~1e-14 of them); it reads only the first ``LEAN_STATE_1DOF`` /
    ``LEAN_STATE_2DOF`` state components and writes no other entry of ``obs``."""
    if model == MODEL_1DOF:
        observe_power_1dof(model, t, s, p, tab, ex, exa, exv, exd, obs, c, sn)
    else:
        observe_power_2dof(model, t, s, p, tab, ex, exa, exv, exd, obs, c, sn)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def observe_power_1dof(model, t, s, p, tab, ex, exa, exv, exd, obs, c, sn):
    """:func:`observe_power` for the 1-DOF models: the force law only for the Eq. 9 damping law (its radicand)."""
    acc, vel, _dis = excite_cs(t, ex, exa, exv, exd, c, sn)
    m = p[P_MASS]
    x = s[S1_X]
    y = p[P_Y0] + x
    v = s[S1_V]
    obs[O_GAP] = y
    obs[O_VREL] = v
    obs[O_ABASE] = -p[P_FSIGN] * acc
    obs[O_PEQ11] = -m * acc * vel - m * acc * v
    if int(p[P_DLAW]) == DAMP_EQ9:
        _f, rad = spring_force(y, p, tab)
        obs[O_RADIC] = rad
        r = rad
        if r < 0.0:
            r = -r if int(p[P_RULE]) == RULE_ABS else 0.0
        wn = math.sqrt(r)
    else:
        obs[O_RADIC] = 0.0
        wn = p[P_WN]
    z = p[P_ZM] + p[P_ZE]
    e13 = m * p[P_ZE] * wn * wn * wn / (4.0 * z) if z > 0.0 else 0.0
    obs[O_PEQ13G] = e13 * y * y
    obs[O_PEQ13D] = e13 * x * x


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def observe_power_2dof(model, t, s, p, tab, ex, exa, exv, exd, obs, c, sn):
    """:func:`observe_power` for the quarter car: the tyre, no force law."""
    acc, vel, dis = excite_cs(t, ex, exa, exv, exd, c, sn)
    ms = p[P_MASS]
    xs = s[S2_XS]
    xu = s[S2_XU]
    y = p[P_Y0] + xs - xu
    v = s[S2_VS] - s[S2_VU]
    ft, _defl, contact = tyre_force(dis, vel, xu, s[S2_VU], p)
    obs[O_GAP] = y
    obs[O_VREL] = v
    obs[O_ABASE] = acc
    obs[O_PEQ11] = -ms * acc * vel - ms * acc * v
    obs[O_TYRE] = ft - p[P_KTYRE] * p[P_XU0]
    obs[O_CONTACT] = contact
    z = p[P_ZM] + p[P_ZE]
    e13 = ms * p[P_ZE] * p[P_WN] ** 3 / (4.0 * z) if z > 0.0 else 0.0
    obs[O_PEQ13G] = e13 * y * y
    obs[O_PEQ13D] = e13 * (xs - xu) * (xs - xu)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _coil_outputs(s, ii, kt, v, p, obs):
    """Coil current [A], load power [W] and load voltage [V] into obs: the current state s[ii] with inductance,
    else K_t v / R_tot (kt: the coupling K_t(y) [N/A] at the gap, :func:`_coil_coupling`); without a coil circuit
    (R_tot = 0) the load power is the electrical power obs[O_PELEC]."""
    if p[P_IND] > 0.0:
        i = s[ii]
    elif p[P_RTOT] > 0.0:
        i = kt * v / p[P_RTOT]
    else:
        i = 0.0
    obs[O_CURRENT] = i
    if p[P_RTOT] > 0.0:
        obs[O_PLOAD] = i * i * p[P_RLOAD]
        obs[O_VLOAD] = i * p[P_RLOAD]
    else:
        obs[O_PLOAD] = obs[O_PELEC]


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _coil_coupling(y, p, tab):
    """K_t(y) [N/A] at gap y [m] where :func:`_coil_outputs` reads it (no inductance, a coil circuit), else 0."""
    if p[P_IND] <= 0.0 and p[P_RTOT] > 0.0:
        return _coupling(y, p, tab)
    return 0.0


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _state_1dof(acc, vel, dis, fmag, rad, kt, s, p, obs):
    """The 1-DOF state group into obs, from the excitation (acc [m/s^2], vel [m/s], dis [m]), the magnet force
    fmag [N], the Eq. 9 radicand rad [1/s^2] and the coil coupling kt [N/A] at the gap (the right-hand side's, or
    :func:`_coil_coupling`); reads obs[O_PELEC] (set before, or 0)."""
    m = p[P_MASS]
    x = s[S1_X]
    y = p[P_Y0] + x
    v = s[S1_V]
    obs[O_GAP] = y
    obs[O_VREL] = v
    obs[O_ABASE] = -p[P_FSIGN] * acc  # the frame acceleration implied by the forcing
    obs[O_EXC] = acc
    obs[O_VBASE] = vel
    obs[O_PEQ11] = -m * acc * vel - m * acc * v
    obs[O_RADIC] = rad if int(p[P_DLAW]) == DAMP_EQ9 else 0.0
    obs[O_FMAG] = fmag
    obs[O_ROAD] = -p[P_FSIGN] * dis
    if int(p[P_DLAW]) == DAMP_EQ9:
        r = rad
        if r < 0.0:
            r = -r if int(p[P_RULE]) == RULE_ABS else 0.0
        wn = math.sqrt(r)
    else:
        wn = p[P_WN]
    z = p[P_ZM] + p[P_ZE]
    e13 = m * p[P_ZE] * wn * wn * wn / (4.0 * z) if z > 0.0 else 0.0
    obs[O_PEQ13G] = e13 * y * y
    obs[O_PEQ13D] = e13 * x * x
    _coil_outputs(s, S1_I, kt, v, p, obs)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def observe_1dof(model, t, s, p, tab, ex, exa, exv, exd, work, obs):
    """:func:`observe` for the 1-DOF models (``model`` is not read; the specialised entries bind it)."""
    for k in range(NOBS):
        obs[k] = 0.0
    acc, vel, dis = excite(t, ex, exa, exv, exd)
    fmag, rad, c, kt = _rhs_1dof_aux(s, work, p, tab, acc)
    arel = work[S1_V]
    obs[O_AREL] = arel
    obs[O_ABODY] = arel + -p[P_FSIGN] * acc
    obs[O_PELEC] = work[S1_EE]
    obs[O_PMECH] = work[S1_EM]
    obs[O_PIN] = work[S1_WIN]
    obs[O_DAMP] = c
    _state_1dof(acc, vel, dis, fmag, rad, kt, s, p, obs)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def observe_state_1dof(model, t, s, p, tab, ex, exa, exv, exd, work, obs):
    """:func:`observe_state` for the 1-DOF models: one force-law evaluation, no right-hand side."""
    for k in range(NOBS):
        obs[k] = 0.0
    acc, vel, dis = excite(t, ex, exa, exv, exd)
    y = p[P_Y0] + s[S1_X]
    fmag, rad = spring_force(y, p, tab)
    _state_1dof(acc, vel, dis, fmag, rad, _coil_coupling(y, p, tab), s, p, obs)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _state_2dof(acc, vel, dis, fmag, ft, contact, kt, s, p, obs):
    """The quarter car's state group into obs, from the road (acc [m/s^2], vel [m/s], dis [m]), the net magnetic
    force fmag [N], the tyre force ft [N] and contact [-] and the coil coupling kt [N/A] (the right-hand side's, or
    :func:`observe_state_2dof`'s); reads obs[O_PELEC] (set before, or 0)."""
    ms = p[P_MASS]
    xs = s[S2_XS]
    xu = s[S2_XU]
    y = p[P_Y0] + xs - xu
    v = s[S2_VS] - s[S2_VU]
    obs[O_GAP] = y
    obs[O_VREL] = v
    obs[O_ABASE] = acc
    obs[O_EXC] = acc
    obs[O_VBASE] = vel
    obs[O_PEQ11] = -ms * acc * vel - ms * acc * v
    obs[O_FMAG] = fmag
    obs[O_TYRE] = ft - p[P_KTYRE] * p[P_XU0]
    obs[O_CONTACT] = contact
    obs[O_XU] = xu
    obs[O_ROAD] = dis
    _coil_outputs(s, S2_I, kt, v, p, obs)
    z = p[P_ZM] + p[P_ZE]
    e13 = ms * p[P_ZE] * p[P_WN] ** 3 / (4.0 * z) if z > 0.0 else 0.0
    obs[O_PEQ13G] = e13 * y * y
    obs[O_PEQ13D] = e13 * (xs - xu) * (xs - xu)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def observe_2dof(model, t, s, p, tab, ex, exa, exv, exd, work, obs):
    """:func:`observe` for the 2-DOF quarter car (``model`` is not read; the specialised entries bind it)."""
    for k in range(NOBS):
        obs[k] = 0.0
    acc, vel, dis, fmag, ft, contact, kt, ceddy = _rhs_2dof_parts(t, s, work, p, tab, ex, exa, exv, exd)
    obs[O_AREL] = work[S2_VS] - work[S2_VU]
    obs[O_ABODY] = work[S2_VS]
    obs[O_PELEC] = work[S2_EE]
    obs[O_PMECH] = work[S2_EM]
    obs[O_PIN] = work[S2_WIN]
    obs[O_DAMP] = p[P_CM] + p[P_CE]
    if p[P_DEV] > 0.0:
        ce = 0.0 if p[P_IND] > 0.0 else (kt * kt * p[P_GTOT] if p[P_KTT] > 0.0 else p[P_CE])
        obs[O_DAMP] = p[P_CM] + ce + ceddy
    _state_2dof(acc, vel, dis, fmag, ft, contact, kt, s, p, obs)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def observe_state_2dof(model, t, s, p, tab, ex, exa, exv, exd, work, obs):
    """:func:`observe_state` for the quarter car: the force law and the tyre, no right-hand side."""
    for k in range(NOBS):
        obs[k] = 0.0
    acc, vel, dis = excite(t, ex, exa, exv, exd)
    xu = s[S2_XU]
    y = p[P_Y0] + s[S2_XS] - xu
    fmag, _rad = spring_force(y, p, tab)
    ft, _defl, contact = tyre_force(dis, vel, xu, s[S2_VU], p)
    _state_2dof(acc, vel, dis, fmag, ft, contact, _coil_coupling(y, p, tab), s, p, obs)


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _coupling(y, p, tab):
    """Coil coupling at gap y [m]: K_t(y) from the device table, else the constant P_KT [N/A]."""
    if p[P_DEV] > 0.0 and p[P_KTT] > 0.0:
        kt, _ce, _ff = device_terms(y, 0.0, p, tab)
        return kt
    return p[P_KT]


@njit(cache=True, nogil=True, _nrt=False, forceinline=False)
def stored_energy(model, s, p, tab):
    """Stored (kinetic + spring + gravitational + inductive + bump + tyre) energy [J] at state s."""
    if model == MODEL_1DOF:
        m = p[P_MASS]
        y = p[P_Y0] + s[S1_X]
        v = s[S1_V]
        e = 0.5 * m * v * v + spring_potential(y, p, tab) - m * p[P_GY] * y
        _fb, pen, _prate = bump(y, 0.0, p)
        e += 0.5 * p[P_KB] * pen * pen
        if p[P_IND] > 0.0:
            e += 0.5 * p[P_IND] * s[S1_I] * s[S1_I]
        return e
    ms = p[P_MASS]
    mu = p[P_MU]
    xs = s[S2_XS]
    xu = s[S2_XU]
    y = p[P_Y0] + xs - xu
    e = 0.5 * ms * s[S2_VS] ** 2 + 0.5 * mu * s[S2_VU] ** 2
    e += spring_potential(y, p, tab) - ms * p[P_GY] * xs - mu * p[P_GY] * xu
    _fb, pen, _prate = bump(y, 0.0, p)
    e += 0.5 * p[P_KB] * pen * pen
    if p[P_IND] > 0.0:
        e += 0.5 * p[P_IND] * s[S2_I] * s[S2_I]
    return e


@njit(cache=True, nogil=True, _nrt=False, forceinline=False)
def tyre_elastic_energy(s, p, t, ex, exa, exv, exd):
    """Elastic energy stored in the tyre [J] (0 when lifted off): 0.5 k_t d^2 for deflection d > 0."""
    _acc, _vel, dis = excite(t, ex, exa, exv, exd)
    defl = p[P_XU0] + dis - s[S2_XU]
    if p[P_LIFTOFF] > 0.5 and defl < 0.0:
        return 0.0
    return 0.5 * p[P_KTYRE] * defl * defl
