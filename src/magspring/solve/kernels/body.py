"""Compiled half-car / full-car equations and their fixed-step RK4 integrator.

A rigid body (heave ``z``, pitch ``theta`` nose up, roll ``phi`` left up; :mod:`magspring.dynamics.full_car`) rides
on ``nc`` corners, each a packed quarter car (``p`` in the ``P_*`` layout of :mod:`.layout`, its ``tab``). Each
corner's forces, wheel and coil equations and energy rates are the quarter car's own compiled right-hand side
(:func:`~.rhs.rhs_2dof`, so :func:`~.forces.spring_force`, :func:`~.forces.bump`,
:func:`~.forces.tyre_force`, :func:`~.forces.device_terms` and :func:`~.excitation.excite`), evaluated with the body
point above the corner ``x_s,i = z + s_x,i theta + s_y,i phi`` as its sprung mass (Wong, *Theory of Ground
Vehicles*, 4th ed., ch. 7; Gillespie, *Fundamentals of Vehicle Dynamics*, ch. 5):

    M z''       = sum F_i - M g
    I_y theta'' = sum s_x,i F_i
    I_x phi''   = sum s_y,i F_i            (no roll when I_x = 0: the half car)
    m_u,i x_u,i'' = F_tyre,i - F_i - m_u,i g
    L_i di_i/dt = K_t(y_i) v_i - R_i i_i    (corners with inductance)

with ``F_i`` the suspension force up on the body (static part included: each corner's spring carries its
``sprung_mass`` at the static gap and the static moments cancel by the static moment balance), gap
``y_i = y0_i + x_s,i - x_u,i`` and relative velocity ``v_i = x_s,i' - x_u,i'``. Each corner also integrates the
quarter car's energy rates (road input ``F_tyre v_road``, ``c_m v^2``, electrical, end-stop, tyre, eddy and
friction losses), so the energy ledger closes to the integrator's truncation error.

State layout: ``s[0:6] = z, theta, phi, z', theta', phi'`` [m, rad, rad, m/s, rad/s, rad/s], then one block of
:data:`CS` components per corner at ``6 + CS c`` (offsets ``C_*``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from magspring.solve.kernels.layout import (
    MODEL_2DOF,
    P_DEV,
    P_GY,
    P_IND,
    P_KTYRE,
    P_L,
    P_MASS,
    P_MU,
    P_RLOAD,
    P_RTOT,
    P_SED,
    P_SFR,
    P_XU0,
    P_Y0,
    S2_EB,
    S2_EE,
    S2_EM,
    S2_ET,
    S2_I,
    S2_VS,
    S2_VU,
    S2_WIN,
    S2_XS,
    S2_XU,
    ST_CONTACT,
    ST_NONFINITE,
    ST_OK,
)
from magspring.solve.kernels.observe import stored_energy, tyre_elastic_energy
from magspring.solve.kernels.rhs import rhs_2dof

NBODY = 6
"""Body states: z, theta, phi, and their rates [-]."""
CS = 10
"""State components per corner [-]."""
C_XU, C_VU, C_I, C_WIN, C_EM, C_EE, C_EB, C_ET, C_ED, C_EF = range(CS)
"""Corner block offsets: wheel displacement [m] and velocity [m/s], coil current [A], then the energy integrals
[J]: road input, mechanical, electrical, end stop, tyre, eddy, friction."""
B_M, B_IY, B_IX = 0, 1, 2
"""Indices of ``body``: mass [kg], pitch inertia [kg m^2], roll inertia [kg m^2] (0: no roll DOF)."""
QS = 12
"""Length of a corner's quarter-car scratch state (the 2-DOF state with current and device states) [-]."""
NCOBS = 6
"""Observables per corner: gap [m], wheel displacement [m], dynamic tyre force [N], electrical power [W], load
power [W]."""

INFO_SIZE = 8
"""``info``: status, final time [s], corner of the event, event time [s], stored samples, side (-1 bottom, +1 top),
steps taken."""


@njit(cache=True, nogil=True, _nrt=False, forceinline=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _corner_state(s, c, p, sx, sy, q):
    """Load corner ``c``'s quarter-car state ``q`` from the car's state ``s``: the body point above the corner
    (``z + s_x theta + s_y phi`` and its rate) as the sprung mass, the corner's wheel and coil current."""
    b = NBODY + CS * c
    q[S2_XS] = s[0] + sx[c] * s[1] + sy[c] * s[2]
    q[S2_VS] = s[3] + sx[c] * s[4] + sy[c] * s[5]
    q[S2_XU] = s[b + C_XU]
    q[S2_VU] = s[b + C_VU]
    if p[P_IND] > 0.0:
        q[S2_I] = s[b + C_I]


@njit(cache=True, nogil=True, _nrt=False, forceinline=False)
def rhs_body(t, s, ds, P, TAB, EX, EXA, EXV, EXD, body, sx, sy, qs, qd, cobs):
    """Right-hand side ds/dt of the body + corners (module docstring).

    Each corner's forces and energy rates come from the quarter car's own right-hand side
    (:func:`~.rhs.rhs_2dof`) evaluated on the corner's quarter-car state ``qs[c]`` with the body point
    above the corner as its sprung mass: the suspension force on the body is ``F_i = m_s,i (a_s - g_y)`` of its
    sprung acceleration ``a_s``, the wheel's acceleration, the coil's di/dt and the energy rates are the quarter
    car's as they are.

    Parameters
    ----------
    t : float
        Time [s].
    s, ds : numpy.ndarray
        State and its rate (layout in the module docstring).
    P, TAB : numpy.ndarray
        Packed corners, shapes (nc, P_SIZE) and (nc, rows, width).
    EX, EXA, EXV, EXD : numpy.ndarray
        Packed excitations, shapes (nc, X_SIZE) and (nc, n_samples).
    body : numpy.ndarray
        [M [kg], I_y [kg m^2], I_x [kg m^2]] (I_x = 0: no roll).
    sx, sy : numpy.ndarray
        Corner positions ahead of / left of the centre of mass [m].
    qs, qd : numpy.ndarray
        Scratch, shape (nc, QS): each corner's quarter-car state and rate.
    cobs : numpy.ndarray
        Output, shape (nc, NCOBS): gap [m], wheel displacement [m], dynamic tyre force [N], electrical power [W],
        load power [W], road input power [W].
    """
    nc = P.shape[0]
    fz = 0.0
    mth = 0.0
    mph = 0.0
    for c in range(nc):
        b = NBODY + CS * c
        p = P[c]
        q = qs[c]
        d = qd[c]
        _corner_state(s, c, p, sx, sy, q)
        ind = p[P_IND] > 0.0
        rhs_2dof(MODEL_2DOF, t, q, d, p, TAB[c], EX[c], EXA[c], EXV[c], EXD[c])
        ms = p[P_MASS]
        mu = p[P_MU]
        gy = p[P_GY]
        fs = ms * (d[S2_VS] - gy)  # suspension force up on the body [N]
        fz += fs
        mth += sx[c] * fs
        mph += sy[c] * fs
        ds[b + C_XU] = d[S2_XU]
        ds[b + C_VU] = d[S2_VU]
        ds[b + C_I] = d[S2_I] if ind else 0.0
        ds[b + C_WIN] = d[S2_WIN]
        ds[b + C_EM] = d[S2_EM]
        ds[b + C_EE] = d[S2_EE]
        ds[b + C_EB] = d[S2_EB]
        ds[b + C_ET] = d[S2_ET]
        if p[P_DEV] > 0.0:
            ds[b + C_ED] = d[int(p[P_SED])]
            ds[b + C_EF] = d[int(p[P_SFR])]
        else:
            ds[b + C_ED] = 0.0
            ds[b + C_EF] = 0.0
        cobs[c, 0] = p[P_Y0] + q[S2_XS] - q[S2_XU]
        cobs[c, 1] = q[S2_XU]
        cobs[c, 2] = mu * (d[S2_VU] - gy) + fs - p[P_KTYRE] * p[P_XU0]  # tyre force less its static load
        cobs[c, 3] = d[S2_EE]
        cobs[c, 4] = d[S2_EE] * p[P_RLOAD] / p[P_RTOT] if p[P_RTOT] > 0.0 else d[S2_EE]
        cobs[c, 5] = d[S2_WIN]  # the road's input power at this contact (tyre force x road velocity)
    ds[0] = s[3]
    ds[1] = s[4]
    ds[2] = s[5]
    ds[3] = fz / body[B_M] + P[0, P_GY]
    ds[4] = mth / body[B_IY]
    ds[5] = mph / body[B_IX] if body[B_IX] > 0.0 else 0.0


@njit(cache=True, nogil=True, _nrt=False, forceinline=False)
def stored_energy_body(t, s, P, TAB, EX, EXA, EXV, EXD, body, sx, sy, qs):
    """Stored energy of the whole car [J]: each corner's quarter-car stored energy
    (:func:`~.observe.stored_energy`: wheel kinetic and gravitational, spring, end stop, coil;
    :func:`~.observe.tyre_elastic_energy`) on its quarter-car state, less the kinetic and gravitational energy it
    gives its sprung mass at the body point, plus the body's ``M z'^2/2 + I_y theta'^2/2 + I_x phi'^2/2 + M g z``
    (``sum m_s,i x_s,i = M z`` by the static moment balance)."""
    nc = P.shape[0]
    gy = P[0, P_GY]
    e = 0.5 * body[B_M] * s[3] * s[3] + 0.5 * body[B_IY] * s[4] * s[4] - body[B_M] * gy * s[0]
    if body[B_IX] > 0.0:
        e += 0.5 * body[B_IX] * s[5] * s[5]
    for c in range(nc):
        p = P[c]
        q = qs[c]
        _corner_state(s, c, p, sx, sy, q)
        ms = p[P_MASS]
        e += stored_energy(MODEL_2DOF, q, p, TAB[c]) + tyre_elastic_energy(q, p, t, EX[c], EXA[c], EXV[c], EXD[c])
        e -= 0.5 * ms * q[S2_VS] * q[S2_VS] - ms * gy * q[S2_XS]
    return e


@njit(cache=True, nogil=True, _nrt=False, forceinline=False, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _gaps(s, P, sx, sy, out):
    for c in range(P.shape[0]):
        out[c] = P[c, P_Y0] + s[0] + sx[c] * s[1] + sy[c] * s[2] - s[NBODY + CS * c + C_XU]


@njit(cache=True, nogil=True, _nrt=False, forceinline=False)
def integrate_body(P, TAB, EX, EXA, EXV, EXD, body, sx, sy, s0, h, nsteps, t_end, decim, out_t, out_b, out_a,
                   out_c, s_final, info, work, cwork, qwork, gwork):
    """Classic fixed-step RK4 (step ``h`` [s], ``nsteps`` steps, the last one shortened to end at ``t_end`` [s]) of
    :func:`rhs_body`, storing every ``decim``-th state and the last: time ``out_t`` [s], ``out_b`` (n_out, 3)
    heave [m], pitch, roll [rad], ``out_a`` (n_out, 3) their accelerations [m/s^2, rad/s^2] and ``out_c``
    (n_out, nc, NCOBS) the corner observables.

    After each step every gap is checked against (0, L) of its corner; on leaving it the run stops with status
    ST_CONTACT, the corner and the crossing time (linear in the gap over the step). End stops are resolved only by
    the global step (no local subdivision). ``info``: see :data:`INFO_SIZE`. Scratch from the caller (the kernels
    run without numba's reference counting, so they allocate nothing): ``work`` (6, n), ``cwork`` (2, nc, NCOBS),
    ``qwork`` (2, nc, QS) zeros, ``gwork`` (2, nc) (:func:`body_workspace`).
    """
    n = s0.size
    nc = P.shape[0]
    s = work[0]
    k1 = work[1]
    k2 = work[2]
    k3 = work[3]
    k4 = work[4]
    st = work[5]
    for j in range(n):
        s[j] = s0[j]
    cobs = cwork[0]
    dummy = cwork[1]
    qs = qwork[0]
    qd = qwork[1]
    g_old = gwork[0]
    g_new = gwork[1]
    _gaps(s, P, sx, sy, g_old)
    nout = 0
    status = ST_OK
    t = 0.0
    k = 0
    while True:
        t = k * h if k < nsteps else t_end
        rhs_body(t, s, k1, P, TAB, EX, EXA, EXV, EXD, body, sx, sy, qs, qd, cobs)
        if k % decim == 0 or k == nsteps or status != ST_OK:
            if nout < out_t.size:
                out_t[nout] = t
                out_b[nout, 0] = s[0]
                out_b[nout, 1] = s[1]
                out_b[nout, 2] = s[2]
                out_a[nout, 0] = k1[3]
                out_a[nout, 1] = k1[4]
                out_a[nout, 2] = k1[5]
                for c in range(nc):
                    for j in range(NCOBS):
                        out_c[nout, c, j] = cobs[c, j]
                nout += 1
        if k == nsteps or status != ST_OK:
            break
        hs = h if k < nsteps - 1 else t_end - t
        hh = 0.5 * hs
        for j in range(n):
            st[j] = s[j] + hh * k1[j]
        rhs_body(t + hh, st, k2, P, TAB, EX, EXA, EXV, EXD, body, sx, sy, qs, qd, dummy)
        for j in range(n):
            st[j] = s[j] + hh * k2[j]
        rhs_body(t + hh, st, k3, P, TAB, EX, EXA, EXV, EXD, body, sx, sy, qs, qd, dummy)
        for j in range(n):
            st[j] = s[j] + hs * k3[j]
        rhs_body(t + hs, st, k4, P, TAB, EX, EXA, EXV, EXD, body, sx, sy, qs, qd, dummy)
        finite = True
        for j in range(n):
            s[j] += hs / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
            if not math.isfinite(s[j]):
                finite = False
        k += 1
        if not finite:
            status = ST_NONFINITE
            info[3] = t + hs
            break
        _gaps(s, P, sx, sy, g_new)
        for c in range(nc):
            L = P[c, P_L]
            gn = g_new[c]
            if not (0.0 < gn < L) and status == ST_OK:
                status = ST_CONTACT
                info[2] = c
                go = g_old[c]
                edge = 0.0 if gn <= 0.0 else L
                info[5] = -1.0 if gn <= 0.0 else 1.0
                fr = (go - edge) / (go - gn) if go != gn else 1.0
                info[3] = t + min(max(fr, 0.0), 1.0) * hs
            g_old[c] = gn
    for j in range(n):
        s_final[j] = s[j]
    info[0] = status
    info[1] = k * h if k < nsteps else t_end
    info[4] = nout
    info[6] = k


def body_workspace(n_state: int, n_corners: int):
    """The scratch arrays of :func:`integrate_body` (``work``, ``cwork``, ``qwork``, ``gwork``) [-]."""
    return (np.zeros((6, n_state)), np.zeros((2, n_corners, NCOBS)), np.zeros((2, n_corners, QS)),
            np.zeros((2, n_corners)))
