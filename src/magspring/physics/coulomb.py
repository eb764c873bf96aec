"""Forced oscillator with Coulomb friction: Den Hartog's closed form and an event-driven stick-slip reference.

The system is ``m x'' + k x + F sgn(x') = F0 cos(w t)`` with kinetic friction ``F`` [N] and, while stuck
(``x' = 0``), static friction up to ``F_s >= F`` [N]. Base excitation ``x_b = A cos(w t)`` is the same problem in
the relative coordinate ``x = x_mass - x_b`` with ``F0 = m A w^2`` [N] (the inertial force ``-m x_b''``).

Den Hartog (1931): the non-sticking steady state
-------------------------------------------------
With ``beta = w / w_n``, ``w_n = sqrt(k/m)``, ``r = F / F0``, ``X_st = F0 / k``, ``V = 1 / (1 - beta^2)`` and
``U = sin(pi/beta) / (beta (1 + cos(pi/beta))) = tan(pi / (2 beta)) / beta``, the symmetric periodic motion with two
stops per cycle (the mass comes to rest only at the reversal points ``x = -+X``) has

``X / X_st = sqrt(V^2 - (r U)^2)``,

and the displacement reaches ``+X`` at ``w t = phi`` (mod 2 pi), the phase lag behind the force, with
``cos(phi) = (X / X_st)(1 - beta^2)``, ``sin(phi) = -r U (1 - beta^2)``. Derivation (as Den Hartog's): on the half
period from ``x = -X`` to ``x = +X`` the friction is the constant ``+F``; the linear solution's four end conditions
(position and zero velocity at both ends) fix ``X``, the phase and the two free constants. The motion is of this
kind only if (i) ``X`` is real, (ii) the velocity does not vanish inside the half period (checked here on the
analytic half-period solution) and (iii) the mass does not stick at the reversal points: there the net force
``k X + F0 cos(...)`` simplifies to ``beta^2 k X`` and must exceed the friction, ``r < beta^2 X / X_st``. Condition
(iii) with (i) gives Den Hartog's boundary where stops begin,

``r_b(beta) = beta^2 V / sqrt(1 + beta^4 U^2)`` (``F/F0`` against ``w/w_n``; -> ``1/sqrt(1 + pi^2/4) = 0.537`` as
``beta -> inf``).

At resonance (``beta = 1``) the amplitude is unbounded for ``r < pi/4`` (friction cannot limit it).

Event-driven reference
----------------------
:func:`coulomb_oscillator` integrates the piecewise-smooth system phase by phase with
:func:`scipy.integrate.solve_ivp` (DOP853): while slipping in direction ``s`` the friction is ``-s F`` and a terminal
event finds ``v = 0``; there the mass sticks if ``|F0 cos(wt) - k x| <= F_s`` and otherwise slips on in the
direction of the net force. While stuck the state is exact (``x`` constant, ``v = 0``) and a terminal event on
``|F0 cos(wt) - k x| = F_s`` finds the breakaway. The work of the force is integrated with the state; the friction
dissipation is exact, ``F`` times the distance slid (the velocity has one sign per slip phase).

References
----------
* J. P. Den Hartog, "Forced vibrations with combined Coulomb and viscous friction", Trans. ASME, J. Appl. Mech.
  APM-53-9 (1931) 107-115.
* J. P. Den Hartog, *Mechanical Vibrations*, 4th ed. (McGraw-Hill 1956; Dover 1985), section 8.5.
* H.-K. Hong, C.-S. Liu, "Coulomb friction oscillator: modelling and responses to harmonic loads and base
  excitations", J. Sound Vib. 229 (2000) 1171-1192 (the same closed form and boundary, and stick-slip responses).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from magspring._validate import check_nonnegative, check_positive, check_real
from magspring.errors import InputError, SolverError

__all__ = [
    "CoulombTrajectory",
    "DenHartogSolution",
    "coulomb_oscillator",
    "den_hartog",
    "den_hartog_boundary",
]


def _u(beta):
    return np.tan(0.5 * np.pi / beta) / beta


def den_hartog_boundary(beta):
    """Den Hartog's boundary ``r_b = F/F0`` [-] above which the forced Coulomb oscillator sticks at its reversals.

    ``r_b(beta) = beta^2 |V| / sqrt(1 + beta^4 U^2)`` with ``V = 1/(1 - beta^2)``, ``U = tan(pi/(2 beta))/beta``
    (module docstring). Below it (and where the non-sticking solution exists, :func:`den_hartog`) the motion has two
    stops per cycle of zero duration; above it the mass stays at rest for a while at each reversal.

    Parameters
    ----------
    beta : array_like
        Frequency ratio ``w / w_n`` [-], ``> 0``, ``!= 1``.

    Returns
    -------
    numpy.ndarray
        ``r_b`` [-].
    """
    b = np.asarray(beta, dtype=float)
    if np.any(b <= 0.0) or np.any(b == 1.0):
        raise InputError("beta = w / w_n must be > 0 and != 1 (at resonance the amplitude is unbounded)")
    return b * b / (np.abs(1.0 - b * b) * np.sqrt(1.0 + b**4 * _u(b) ** 2))


@dataclass(frozen=True)
class DenHartogSolution:
    """Den Hartog's non-sticking steady state (:func:`den_hartog`).

    Attributes
    ----------
    amplitude : float
        ``X`` [m] (nan where no non-sticking solution exists).
    phase : float
        Lag ``phi`` [rad] in ``[0, 2 pi)``: the displacement reaches ``+X`` at ``w t = phi`` (mod 2 pi) for the
        force ``F0 cos(w t)`` (nan where no solution).
    beta : float
        ``w / w_n`` [-].
    ratio : float
        ``r = F / F0`` [-].
    boundary : float
        Den Hartog's ``r_b(beta)`` [-] (:func:`den_hartog_boundary`).
    continuous : bool
        True if the non-sticking solution exists and is valid (real amplitude, no velocity zero inside a half
        period, no sticking at the reversals) [-].
    reason : str
        Why not, when ``continuous`` is False [-].
    """

    amplitude: float
    phase: float
    beta: float
    ratio: float
    boundary: float
    continuous: bool
    reason: str = ""


def den_hartog(m: float, k: float, F: float, F0: float, w: float) -> DenHartogSolution:
    """Den Hartog's (1931) non-sticking steady-state amplitude and phase of ``m x'' + k x + F sgn(x') = F0 cos(wt)``.

    Parameters
    ----------
    m : float
        Mass [kg].
    k : float
        Spring stiffness [N/m].
    F : float
        Kinetic Coulomb friction force [N], ``>= 0``.
    F0 : float
        Force amplitude [N] (``m A w^2`` for base excitation of amplitude A [m], relative coordinates).
    w : float
        Forcing angular frequency [rad/s], ``!= sqrt(k/m)``.

    Returns
    -------
    DenHartogSolution
        ``X = X_st sqrt(V^2 - (r U)^2)`` and the lag ``phi`` (module docstring), with the validity checks.
    """
    m = check_positive("m", m, "[kg]")
    k = check_positive("k", k, "[N/m]")
    F = check_nonnegative("F", F, "[N]")
    F0 = check_positive("F0", F0, "[N]")
    w = check_positive("w", w, "[rad/s]")
    wn = np.sqrt(k / m)
    beta = w / wn
    if abs(beta - 1.0) < 1e-9:
        raise InputError(f"w = {w!r} rad/s is the natural frequency sqrt(k/m): at resonance the Coulomb-damped "
                         f"amplitude is unbounded for F/F0 < pi/4; use another frequency")
    r = F / F0
    rb = float(den_hartog_boundary(beta))
    xst = F0 / k
    V = 1.0 / (1.0 - beta * beta)
    U = float(_u(beta))
    rad = V * V - (r * U) ** 2
    if rad <= 0.0:
        return DenHartogSolution(np.nan, np.nan, beta, r, rb, False, "V^2 < (rU)^2: no real amplitude")
    X = xst * np.sqrt(rad)
    phase = float(np.arctan2(-r * U * (1.0 - beta * beta), (X / xst) * (1.0 - beta * beta)) % (2.0 * np.pi))
    reason = ""
    if r >= beta * beta * X / xst:
        reason = "sticks at the reversals (F/F0 above Den Hartog's boundary)"
    elif not _half_period_monotone(X, phase, beta, r, xst):
        reason = "the velocity vanishes inside a half period (more than two stops per cycle)"
    return DenHartogSolution(float(X), phase, float(beta), float(r), rb, reason == "", reason)


def _half_period_monotone(X, phase, beta, r, xst) -> bool:
    """True if the analytic half period from ``-X`` to ``+X`` has ``v > 0`` inside (dimensionless time ``w t``)."""
    # time origin at the reversal x = -X (w t = phase - pi); forcing there: cos(tau + psi), psi = phase - pi... in
    # units of X_st: x'' / w_n^2 + x = cos(tau + psi) - r, with tau = w t measured from the reversal
    psi = phase - np.pi
    xp = 1.0 / (1.0 - beta * beta)
    A = -X / xst + r - xp * np.cos(psi)
    B = xp * beta * np.sin(psi)
    tau = np.linspace(0.0, np.pi, 4001)[1:-1]
    # x = -r + xp cos(tau + psi) + A cos(tau / beta) + B sin(tau / beta); dx/dtau:
    v = -xp * np.sin(tau + psi) + (-A * np.sin(tau / beta) + B * np.cos(tau / beta)) / beta
    return bool(np.all(v > 0.0))


@dataclass(frozen=True)
class CoulombTrajectory:
    """Result of :func:`coulomb_oscillator`.

    Attributes
    ----------
    t, x, v : numpy.ndarray
        Time [s], displacement [m] and velocity [m/s] (the solver's steps plus every event).
    stops : numpy.ndarray
        Sticking intervals ``(t_start, t_end)`` [s], shape ``(n, 2)`` (``t_end`` = the end time if still stuck).
    reversals : numpy.ndarray
        Times [s] and positions [m] where the velocity returned to zero while slipping, shape ``(n, 2)``.
    input_work : float
        Work done by the applied force, ``Int F0 cos(wt) v dt`` [J].
    friction_loss : float
        Energy dissipated by friction, ``F`` times the distance slid [J].
    energy_change : float
        Change of ``m v^2 / 2 + k x^2 / 2`` from start to end [J].
    """

    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    stops: np.ndarray
    reversals: np.ndarray
    input_work: float
    friction_loss: float
    energy_change: float

    def steady_state(self, w: float, periods: int = 10) -> tuple[float, float]:
        """Amplitude [m] and lag [rad] over the last ``periods`` forcing periods, from the reversal points.

        The amplitude is half the mean peak-to-peak of the reversals; the lag is ``w t`` mod 2 pi of the last
        positive reversal (the moment the displacement reaches its maximum), as :attr:`DenHartogSolution.phase`.

        Parameters
        ----------
        w : float
            Forcing angular frequency [rad/s].
        periods : int, optional
            Number of final periods used [-].
        """
        t_end = float(self.t[-1])
        tr, xr = self.reversals[:, 0], self.reversals[:, 1]
        sel = tr >= t_end - periods * 2.0 * np.pi / w
        if np.count_nonzero(xr[sel] > 0) < 1 or np.count_nonzero(xr[sel] < 0) < 1:
            raise InputError("no reversals in the last periods: integrate longer or check the excitation")
        amp = 0.5 * (np.mean(xr[sel][xr[sel] > 0]) - np.mean(xr[sel][xr[sel] < 0]))
        t_max = tr[sel][xr[sel] > 0][-1]
        return float(amp), float((w * t_max) % (2.0 * np.pi))


def coulomb_oscillator(m: float, k: float, F: float, F0: float, w: float, *, t_end: float,
                       F_static: float | None = None, x0: float = 0.0, v0: float = 0.0,
                       rtol: float = 1e-11, atol: float | None = None, max_step: float | None = None,
                       max_phases: int = 200_000) -> CoulombTrajectory:
    """Event-driven reference solution of ``m x'' + k x + F sgn(x') = F0 cos(w t)`` with exact sticking phases.

    Slip phases: DOP853 with a terminal event at ``v = 0``; stick phases: ``x`` held, terminal event at the
    breakaway ``|F0 cos(w t) - k x| = F_static`` (module docstring). Starts at ``t = 0``.

    Parameters
    ----------
    m : float
        Mass [kg].
    k : float
        Stiffness [N/m].
    F : float
        Kinetic friction force [N], ``>= 0``.
    F0 : float
        Force amplitude [N] (``m A w^2`` for base excitation in relative coordinates).
    w : float
        Forcing angular frequency [rad/s].
    t_end : float
        End time [s].
    F_static : float, optional
        Static friction limit [N], ``>= F`` (default ``F``).
    x0, v0 : float, optional
        Initial displacement [m] and velocity [m/s].
    rtol, atol : float, optional
        Tolerances of the slip phases [-], [m] and [m/s] (default atol: ``1e-13 (F0/k + |x0|)`` scaled per state).
    max_step : float, optional
        Largest step [s] (default a 64th of the forcing period, so the stored trajectory resolves it).
    max_phases : int, optional
        Largest number of slip/stick phases before giving up [-].

    Returns
    -------
    CoulombTrajectory

    Raises
    ------
    SolverError
        If a phase fails or ``max_phases`` is exceeded.
    """
    m = check_positive("m", m, "[kg]")
    k = check_positive("k", k, "[N/m]")
    F = check_nonnegative("F", F, "[N]")
    F0 = check_nonnegative("F0", F0, "[N]")
    w = check_positive("w", w, "[rad/s]")
    t_end = check_positive("t_end", t_end, "[s]")
    Fs = F if F_static is None else check_nonnegative("F_static", F_static, "[N]")
    if Fs < F:
        raise InputError(f"F_static ({Fs!r} N) must be >= the kinetic friction F ({F!r} N)")
    x0 = check_real("x0", x0, "[m]")
    v0 = check_real("v0", v0, "[m/s]")
    scale = F0 / k + abs(x0) + abs(v0) * np.sqrt(m / k) + 1e-300
    if atol is None:
        atol_v = np.array([1e-13 * scale, 1e-13 * scale * np.sqrt(k / m), 1e-13 * k * scale * scale])
    else:
        atol_v = float(atol)
    h_max = 2.0 * np.pi / w / 64.0 if max_step is None else check_positive("max_step", max_step, "[s]")

    def force(t):
        return F0 * np.cos(w * t)

    ts, xs, vs, stops, revs = [np.array([0.0])], [np.array([x0])], [np.array([v0])], [], []
    t, x, v, work, slid = 0.0, x0, v0, 0.0, 0.0
    if v != 0.0:
        mode = int(np.sign(v))
    else:
        net = force(0.0) - k * x
        mode = 0 if abs(net) <= Fs else int(np.sign(net))
    for _ in range(max_phases):
        if t >= t_end:
            break
        if mode == 0:  # stuck at x: wait for the breakaway
            def up(tt, _y, x=x):
                return (force(tt) - k * x) - Fs

            def down(tt, _y, x=x):
                return -(force(tt) - k * x) - Fs

            up.terminal = down.terminal = True
            up.direction = down.direction = 1.0
            sol = solve_ivp(lambda tt, y: np.zeros(1), (t, t_end), [0.0], events=(up, down), max_step=h_max,
                            rtol=1e-12, atol=1e-300)
            t_new = float(sol.t[-1])
            hit = [len(e) > 0 for e in sol.t_events]
            if any(hit):
                t_new = float(sol.t_events[0][0] if hit[0] else sol.t_events[1][0])
            grid = np.append(sol.t[sol.t < t_new], t_new)
            ts.append(grid)
            xs.append(np.full(grid.size, x))
            vs.append(np.zeros(grid.size))
            stops.append((t, t_new))
            t = t_new
            mode = (1 if hit[0] else -1) if any(hit) else 0
            continue
        s = float(mode)

        def rhs(tt, y, s=s):
            return [y[1], (force(tt) - k * y[0] - s * F) / m, force(tt) * y[1]]

        y_start, w_pre = [x, v, 0.0], 0.0
        t_skip = t + 1e-6 * 2.0 * np.pi / w
        if v == 0.0 and t_skip < t_end and s * (force(t) - k * x) - F <= 1e-9 * (F0 + F + k * abs(x)):
            # a tangential start (breakaway with F_static = F: zero acceleration, the jerk f'(t) sets the motion
            # going): the v = 0 event would fire at the start point; step a millionth of a period past it first
            pre = solve_ivp(rhs, (t, t_skip), y_start, method="DOP853", rtol=rtol, atol=atol_v)
            if pre.status < 0:
                raise SolverError(f"the slip phase from t = {t!r} s failed: {pre.message}")
            ts.append(pre.t[:-1])
            xs.append(pre.y[0, :-1])
            vs.append(pre.y[1, :-1])
            t, y_start, w_pre = t_skip, [float(pre.y[0, -1]), float(pre.y[1, -1]), 0.0], float(pre.y[2, -1])
        t_ref, a_ref = t, s * (force(t) - k * y_start[0] - s * F) / m
        if y_start[1] == 0.0:
            # starting from rest the event function s v has a root at the start itself, which the event's root
            # search may return instead of the next one: divide by the time since the start (same sign, and the
            # limit s a(t_ref) > 0 at the start)
            def stop(tt, y, s=s, t_ref=t_ref, a_ref=a_ref):
                dt = tt - t_ref
                return s * y[1] / dt if dt > 0.0 else a_ref
        else:
            def stop(tt, y, s=s):
                return s * y[1]

        stop.terminal = True
        stop.direction = -1.0
        sol = solve_ivp(rhs, (t, t_end), y_start, method="DOP853", events=stop, rtol=rtol, atol=atol_v,
                        max_step=h_max)
        if sol.status < 0:
            raise SolverError(f"the slip phase from t = {t!r} s failed: {sol.message}")
        if sol.status == 1:  # v = 0 reached
            t_new = float(sol.t_events[0][0])
            x_new, w_new = float(sol.y_events[0][0][0]), float(sol.y_events[0][0][2])
            v_new = 0.0
        else:
            t_new, x_new, v_new, w_new = float(sol.t[-1]), float(sol.y[0, -1]), float(sol.y[1, -1]), \
                float(sol.y[2, -1])
        keep = sol.t < t_new
        ts.append(np.append(sol.t[keep], t_new))
        xs.append(np.append(sol.y[0, keep], x_new))
        vs.append(np.append(sol.y[1, keep], v_new))
        slid += abs(x_new - x)
        work += w_new + w_pre
        t, x, v = t_new, x_new, v_new
        if sol.status == 1:
            revs.append((t, x))
            net = force(t) - k * x
            mode = 0 if abs(net) <= Fs else int(np.sign(net))
    else:
        raise SolverError(f"more than max_phases = {max_phases} slip/stick phases before t_end = {t_end!r} s; "
                          f"raise max_phases or shorten t_end")
    energy_change = 0.5 * m * v * v + 0.5 * k * x * x - (0.5 * m * v0 * v0 + 0.5 * k * x0 * x0)
    return CoulombTrajectory(
        t=np.concatenate(ts), x=np.concatenate(xs), v=np.concatenate(vs),
        stops=np.array(stops, dtype=float).reshape(-1, 2), reversals=np.array(revs, dtype=float).reshape(-1, 2),
        input_work=float(work), friction_loss=float(F * slid), energy_change=float(energy_change),
    )
