"""Reference path: scipy ``solve_ivp(method="RK45")`` (the ode45 equivalent) with a plain-Python right-hand side.

The equations are written out again here in NumPy/Python, independently of the numba kernels, from the same
packed parameters; it is slow (tens of microseconds per evaluation) and exists to check the compiled engine.
"""

from __future__ import annotations

import math
import time as _time

import numpy as np
from scipy import signal
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicHermiteSpline

from magspring.errors import SolverError
from magspring.physics.magnets import ForceTable
from magspring.solve import kernels as K
from magspring.solve.compiled import RawRun
from magspring.solve.packing import PackedExcitation, PackedSystem

__all__ = ["run_reference"]


class _Model:
    """Independent Python implementation of the kernels' equations (1-DOF and 2-DOF)."""

    def __init__(self, sys: PackedSystem, exc: PackedExcitation):
        self.s = sys
        self.p = sys.p
        self.tab = sys.tab
        self.e = exc
        p = self.p
        self.law = int(p[K.P_LAW])
        self.m = float(p[K.P_MASS])
        self.L = float(p[K.P_L])
        self.y0 = float(p[K.P_Y0])
        self.n = sys.n
        ex = exc.ex
        if int(ex[K.X_KIND]) in (2, 3):
            self._tt = ex[K.X_T0] + ex[K.X_DT] * np.arange(exc.exa.size)
            # independent realisation of the kernels' displacement interpolant: a cubic Hermite spline
            self._dspline = CubicHermiteSpline(self._tt, exc.exd, exc.exv)
            self._vspline = self._dspline.derivative()
        self.dev = p[K.P_DEV] > 0
        if self.dev:
            # device tables: an independent realisation of the kernels' Hermite panels (scipy's spline through
            # the packed node values and slopes), clamped to the grid as the kernels clamp
            n = int(p[K.P_DN])
            dy = float(p[K.P_DDY])
            self._grid = float(p[K.P_DG0]) + dy * np.arange(n)
            self._dspl = {}
            for row, flag in ((K.TAB_KT, K.P_KTT), (K.TAB_CE, K.P_CET), (K.TAB_FR, K.P_FRT)):
                if p[flag] > 0:
                    self._dspl[row] = CubicHermiteSpline(self._grid, self.tab[row, :n], self.tab[row + 1, :n] / dy)
            self.i_ed, self.i_fr = int(p[K.P_SED]), int(p[K.P_SFR])

    # -- forces
    def pair(self, g: float) -> float:
        p = self.p
        if self.law == K.LAW_TABLE:
            return float(ForceTable.interpolate(np.array([math.sqrt(max(g, 0.0))]), p[K.P_DU], self.tab[0],
                                                 self.tab[1])[0])
        k, h1, h2 = p[K.P_K], p[K.P_H1], p[K.P_H2]
        if self.law == K.LAW_PAPER:
            return k * (g**-2 + (g + 2 * h1) ** -2 + 2 * (g + h1) ** -2)
        return k * (g**-2 - (g + h1) ** -2 - (g + h2) ** -2 + (g + h1 + h2) ** -2)

    def spring(self, y: float) -> tuple[float, float]:
        p = self.p
        if self.law == K.LAW_POLY:
            x = self.y0 - y
            return -self.m * p[K.P_GY] + p[K.P_K1] * x + p[K.P_K2] * x**2 + p[K.P_K3] * x**3, 0.0
        fb = self.pair(y)
        ft = self.pair(self.L - y) if p[K.P_NOTOP] < 0.5 else 0.0
        return fb - ft, (ft - fb) / (self.m * y) if y > 0 else -1e300

    def base(self, t: float) -> tuple[float, float, float]:
        ex = self.e.ex
        kind = int(ex[K.X_KIND])
        a = v = d = 0.0
        if kind in (1, 3):
            w = ex[K.X_OMEGA]
            ph = w * t + ex[K.X_PHASE]
            a += ex[K.X_AMP] * math.cos(ph)
            v += ex[K.X_AMP] / w * math.sin(ph)
            d += -ex[K.X_AMP] / w**2 * math.cos(ph)
        if kind in (2, 3):
            # linear interpolation of the acceleration on the uniform grid (O(1): np.interp is O(n) per call)
            x = (t - ex[K.X_T0]) / ex[K.X_DT]
            i = min(max(int(math.floor(x)), 0), self.e.exa.size - 2)
            fr = min(max(x - i, 0.0), 1.0)
            a += float(self.e.exa[i] + fr * (self.e.exa[i + 1] - self.e.exa[i]))
            tc = min(max(t, self._tt[0]), self._tt[-1])
            d += float(self._dspline(tc))
            v += float(self._vspline(tc))
        return a, v, d

    def damping(self, rad: float) -> tuple[float, float]:
        p = self.p
        if int(p[K.P_DLAW]) == K.DAMP_EQ9:
            r = rad
            if r < 0:
                r = abs(r) if int(p[K.P_RULE]) == K.RULE_ABS else 0.0
            return 2 * p[K.P_ZETA] * self.m * math.sqrt(r), p[K.P_EFRAC]
        c = p[K.P_CM] + p[K.P_CE]
        return c, (p[K.P_CE] / c if c > 0 else 0.0)

    def bump(self, y: float, v: float) -> tuple[float, float, float]:
        p = self.p
        if p[K.P_KB] <= 0:
            return 0.0, 0.0, 0.0
        clr = p[K.P_CLR]
        if y < clr:
            pen, rate, sign = clr - y, -v, 1.0
        elif y > self.L - clr:
            pen, rate, sign = y - (self.L - clr), v, -1.0
        else:
            return 0.0, 0.0, 0.0
        return sign * max(0.0, p[K.P_KB] * pen + p[K.P_CB] * rate), pen, rate

    def device(self, y: float, v: float) -> tuple[float, float, float]:
        """K_t(y) [N/A], c_eddy(y) [N s/m] and the smoothed friction force F_f(y, v) [N] (device tables)."""
        p = self.p
        yc = min(max(y, self._grid[0]), self._grid[-1])

        def at(row, default):
            spl = self._dspl.get(row)
            return float(spl(yc)) if spl is not None else default

        kt = at(K.TAB_KT, float(p[K.P_KT]))
        ce = at(K.TAB_CE, 0.0)
        fc = at(K.TAB_FR, 0.0)
        strib = 1.0 + (p[K.P_STICK] - 1.0) * math.exp(-((v / p[K.P_VSTR]) ** 2))
        return kt, ce, -fc * strib * math.tanh(v / p[K.P_VREG])

    def _electrical(self, s, y, v, d, i_state) -> tuple[float, float, float, float]:
        """Electrical force on the moving part [N], its power [W], eddy force [N] and friction force [N]; sets the
        current's derivative in d."""
        p = self.p
        kt, ce, ff = self.device(y, v) if self.dev else (float(p[K.P_KT]), 0.0, 0.0)
        if p[K.P_IND] > 0:
            i = s[i_state]
            d[i_state] = (kt * v - p[K.P_RTOT] * i) / p[K.P_IND]
            return kt * i, i * i * p[K.P_RTOT], ce * v, ff
        c = kt * kt / p[K.P_RTOT] if self.dev and p[K.P_KTT] > 0 else p[K.P_CE]
        return c * v, c * v * v, ce * v, ff

    def _device_rates(self, d, v, fe, ff) -> None:
        if self.dev:
            d[self.i_ed] = fe * v
            d[self.i_fr] = -ff * v

    # -- right-hand side
    def rhs(self, t: float, s: np.ndarray) -> np.ndarray:
        return self._rhs1(t, s) if self.s.model == K.MODEL_1DOF else self._rhs2(t, s)

    def _rhs1(self, t, s):
        p = self.p
        m = self.m
        y, v = self.y0 + s[0], s[1]
        fmag, rad = self.spring(y)
        a, _, _ = self.base(t)
        forcing = p[K.P_FSIGN] * a
        c, share = self.damping(rad)
        fbump, pen, prate = self.bump(y, v)
        d = np.zeros_like(s)
        const = int(p[K.P_DLAW]) == K.DAMP_CONSTANT
        f = fmag + m * p[K.P_GY] + fbump - (p[K.P_CM] if const else c) * v
        if const or p[K.P_IND] > 0:
            fel, pe, fe, ff = self._electrical(s, y, v, d, K.S1_I)
            f += ff - fel - fe
            self._device_rates(d, v, fe, ff)
        else:
            pe = share * c * v * v
        d[0] = v
        d[1] = f / m + forcing
        d[2] = m * forcing * v
        d[3] = p[K.P_CM] * v * v if const else (1 - share) * c * v * v
        d[4] = pe
        d[5] = ((abs(fbump) - p[K.P_KB] * pen) * prate) if pen > 0 else 0.0
        return d

    def tyre(self, zr, vr, xu, vu):
        p = self.p
        dfl = p[K.P_XU0] + zr - xu
        rate = vr - vu
        if p[K.P_LIFTOFF] > 0.5:
            if dfl <= 0:
                return 0.0, dfl, 0.0
            return max(0.0, p[K.P_KTYRE] * dfl + p[K.P_CTYRE] * rate), dfl, 1.0
        return p[K.P_KTYRE] * dfl + p[K.P_CTYRE] * rate, dfl, 1.0

    def _rhs2(self, t, s):
        p = self.p
        ms, mu, gy = self.m, p[K.P_MU], p[K.P_GY]
        xs, vs, xu, vu = s[0], s[1], s[2], s[3]
        y, v = self.y0 + xs - xu, vs - vu
        fmag, _ = self.spring(y)
        fbump, pen, prate = self.bump(y, v)
        _, vr, zr = self.base(t)
        ft, dfl, _ = self.tyre(zr, vr, xu, vu)
        fs = fmag + fbump - p[K.P_CM] * v
        d = np.zeros_like(s)
        fel, pe, fe, ff = self._electrical(s, y, v, d, K.S2_I)
        fs += ff - fel - fe
        self._device_rates(d, v, fe, ff)
        d[0] = vs
        d[1] = (fs + ms * gy) / ms
        d[2] = vu
        d[3] = (ft - fs + mu * gy) / mu
        d[4] = ft * vr
        d[5] = p[K.P_CM] * v * v
        d[6] = pe
        d[7] = ((abs(fbump) - p[K.P_KB] * pen) * prate) if pen > 0 else 0.0
        rate = vr - vu
        elastic = dfl > 0 or p[K.P_LIFTOFF] < 0.5
        d[8] = ft * rate - (p[K.P_KTYRE] * dfl * rate if elastic else 0.0)
        return d

    def gap(self, s) -> float:
        return self.y0 + s[0] if self.s.model == K.MODEL_1DOF else self.y0 + s[0] - s[2]


def run_reference(sys: PackedSystem, exc: PackedExcitation, duration: float, *, rtol: float, atol: np.ndarray,
                  max_step: float, dt_out: float, settle: float, store: bool, sos: np.ndarray | None = None,
                  sel: np.ndarray | None = None) -> RawRun:
    """Integrate with scipy RK45; observables are computed by the compiled ``observe`` for a like-for-like
    comparison of the trajectories (the trajectory itself comes only from scipy and the Python RHS).

    Parameters
    ----------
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
    sos : numpy.ndarray, optional
        ISO 2631 Wk weighting filter sections at ``1/dt_out`` [-] (None: not computed).
    sel : numpy.ndarray, optional
        Indices of the observables to store [-] (default: all).

    Returns
    -------
    RawRun
        The same record as the compiled integrators return.
    """

    mdl = _Model(sys, exc)
    n_out = int(np.floor(duration / dt_out + 1e-9)) + 1
    t_eval = np.arange(n_out) * dt_out
    t_eval = t_eval[t_eval <= duration]

    def ev_bottom(t, s):
        return mdl.gap(s)

    def ev_top(t, s):
        return mdl.L - mdl.gap(s)

    def ev_rad(t, s):
        return mdl.spring(mdl.gap(s))[1]

    events = [ev_bottom, ev_top]
    for e in events:
        e.terminal = True
        e.direction = -1
    rule_stop = int(sys.p[K.P_DLAW]) == K.DAMP_EQ9 and int(sys.p[K.P_RULE]) == K.RULE_STOP
    if rule_stop:
        ev_rad.terminal = True
        ev_rad.direction = -1
        events.append(ev_rad)
    t0 = _time.perf_counter()
    sol = solve_ivp(mdl.rhs, (0.0, float(duration)), sys.s0.copy(), method="RK45", t_eval=t_eval, rtol=rtol,
                    atol=atol, max_step=max_step, events=events)
    wall = _time.perf_counter() - t0
    if sol.status == -1:
        raise SolverError(f"scipy RK45 failed: {sol.message}")
    info = np.zeros(K.I_SIZE)
    info[K.I_LIFTOFF_T] = info[K.I_BUMP_T] = info[K.I_EVENT_T] = info[K.I_SETTLE_T] = -1.0
    s_final = sol.y[:, -1].copy()
    t_final = float(sol.t[-1]) if sol.t.size else 0.0
    status = K.ST_OK
    for which, tev in enumerate(sol.t_events):
        if len(tev):
            status = K.ST_RADICAND if which == 2 else K.ST_CONTACT
            s_final = sol.y_events[which][0].copy()
            t_final = float(tev[0])
            info[K.I_EVENT_T] = t_final
            info[K.I_EVENT_V] = s_final[1] if sys.model == K.MODEL_1DOF else s_final[1] - s_final[3]
            if which < 2:
                info[K.I_EVENT_SIDE] = -1.0 if which == 0 else 1.0
    obs = np.zeros((sol.t.size, K.NOBS))
    work = np.zeros(sys.n)
    o = np.zeros(K.NOBS)
    acc = np.zeros((K.NACC, K.NOBS))
    acc[3] = -np.inf
    acc[4] = np.inf
    s_settle = np.zeros(sys.n)
    bat = np.zeros((K.NB + 1, K.NBCOL))  # the compiled kernels' batch sums, by the same compiled bookkeeping
    K.init_batches(bat, float(settle), float(duration))
    for k, tk in enumerate(sol.t):
        K.observe(sys.model, float(tk), np.ascontiguousarray(sol.y[:, k]), sys.p, sys.tab, exc.ex, exc.exa,
                  exc.exv, exc.exd, work, o)
        obs[k] = o
    if sos is not None and sol.t.size:
        obs[:, K.O_AW] = signal.sosfilt(np.array(sos), obs[:, K.O_ABODY])
    for k, tk in enumerate(sol.t):
        o = obs[k]
        if tk >= settle:
            if info[K.I_SETTLE_T] < 0:
                info[K.I_SETTLE_T] = tk
                s_settle = sol.y[:, k].copy()
            acc[0] += o
            acc[1] += o * o
            acc[2] += np.abs(o)
            acc[3] = np.maximum(acc[3], o)
            acc[4] = np.minimum(acc[4], o)
            acc[5] += o**4
            K.batch_sample(o, np.ascontiguousarray(sol.y[:, k]), bat, float(tk))
            info[K.I_NACC] += 1
            if o[K.O_RADIC] < 0:
                info[K.I_RADNEG_N] += 1
            prev = int(info[K.I_FLAGS])
            flags = 0
            if sys.model == K.MODEL_2DOF and o[K.O_CONTACT] < 0.5:
                flags |= 1
                info[K.I_LIFTOFF_N] += 1
                if info[K.I_LIFTOFF_T] < 0:
                    info[K.I_LIFTOFF_T] = tk
                if not prev & 1:
                    info[K.I_LIFTOFF_EV] += 1
            p = sys.p
            if p[K.P_KB] > 0 and (o[K.O_GAP] < p[K.P_CLR] or o[K.O_GAP] > p[K.P_L] - p[K.P_CLR]):
                flags |= 2
                info[K.I_BUMP_N] += 1
                if not prev & 2:
                    info[K.I_BUMP_EV] += 1
            info[K.I_FLAGS] = flags
    info[K.I_STATUS] = status
    info[K.I_T] = t_final
    info[K.I_NSTEP] = sol.t.size
    info[K.I_NFEV] = sol.nfev
    info[K.I_NOUT] = sol.t.size if store else 0
    cols = np.arange(K.NOBS) if sel is None else np.asarray(sel, dtype=np.int64)
    rows = np.ascontiguousarray(obs[:, cols].T) if store else np.zeros((cols.size, 0))  # one row per signal
    return RawRun(sol.t.copy() if store else np.zeros(0), rows, acc, info, s_final, s_settle, wall, dt_out,
                  sos is not None, cols, bat)
