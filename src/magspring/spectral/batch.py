"""Many road points of one quarter car at once: the equivalent (or tangent) linearisation in closed form, batched.

For a w = 2 ISO 8608 road over an unbounded band the road velocity under the tyre is white, of one-sided PSD
``G_v = 4 pi^2 G_d(n0) n0^2 V``; every variance of the linear quarter car is then the Lyapunov solution of
:func:`magspring.spectral.response.lyapunov_variances`, and the whole (speed, level) grid depends on the one scalar
``G_v`` per point. This module solves all points together: the Lyapunov equations as one batched Kronecker solve,
the equivalent linearisation's fixed point (:mod:`magspring.spectral.equivalent`, same laws and quadrature) in
lockstep, and ISO 2631-1 ``a_w`` exactly from the cascade of the car with the analog W_k weighting
(:func:`magspring.metrics.weighting.weighting_sections`): with the weighting's states ``x_w`` driven by the body
acceleration ``C_a x``, the joint covariance has blocks ``A P11 + P11 A' + q b b' = 0``,
``A_w P21 + P21 A' + B_w C_a P11 = 0`` and ``A_w P22 + P22 A_w' + B_w C_a P12 + P21 C_a' B_w' = 0``, and
``a_w^2 = C_w P22 C_w'`` (W_k is strictly proper). (Lyapunov and Sylvester equations by the Kronecker form,
``vec(A X + X B') = (I (x) A + B (x) I) vec(X)``; Laub, *Matrix Analysis for Scientists and Engineers*, 2005,
ch. 13.)

It gives the same numbers as :func:`~magspring.spectral.equivalent.equivalent_linearisation` point by point
(``tests/test_spectral_batch.py``), a hundred times faster per point on a grid.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.special import ndtr

from magspring.errors import InputError, PhysicsWarning
from magspring.spectral.equivalent import _GL_W, _GL_X, _SPAN, EXCEEDANCE_LIMIT, _Laws

__all__ = ["quarter_car_grid"]


def _gauss_batch(mu: np.ndarray, sigma: np.ndarray, kinks: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Batched :func:`magspring.spectral.equivalent._gauss`: kinks outside a point's range become zero-width
    panels, so every point has the same node count."""
    k = np.arange(-_SPAN, _SPAN + 0.5)
    edges = mu[:, None] + sigma[:, None] * k[None]
    if kinks:
        kk = np.clip(np.asarray(kinks, dtype=float)[None, :], edges[:, :1], edges[:, -1:])
        edges = np.sort(np.concatenate([edges, kk], axis=1), axis=1)
    a, b = edges[:, :-1, None], edges[:, 1:, None]
    y = (0.5 * (a + b) + 0.5 * (b - a) * _GL_X[None, None]).reshape(mu.size, -1)
    z = (y - mu[:, None]) / sigma[:, None]
    w = (0.5 * (b - a) * _GL_W[None, None]).reshape(mu.size, -1) * np.exp(-0.5 * z * z)
    return y, w / w.sum(axis=1, keepdims=True)


def _weighting_ss(name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """State space of the analog weighting: the cascade of its second-order sections (controllable form each)."""
    from magspring.metrics.weighting import weighting_sections

    A = np.zeros((0, 0))
    B = np.zeros((0, 1))
    C = np.zeros((1, 0))
    D = 1.0
    for b0, b1, b2, a0, a1, a2 in weighting_sections(name):
        if a0 == 0.0:  # first-order section (b1 s + b2) / (a1 s + a2)
            b1, b2, a1, a2 = b1 / a1, b2 / a1, 1.0, a2 / a1
            As, Bs, Cs, Ds = np.array([[-a2]]), np.array([[1.0]]), np.array([[b2 - b1 * a2]]), b1
        else:
            b0, b1, b2, a1, a2 = b0 / a0, b1 / a0, b2 / a0, a1 / a0, a2 / a0
            As = np.array([[0.0, 1.0], [-a2, -a1]])
            Bs = np.array([[0.0], [1.0]])
            Cs = np.array([[b2 - b0 * a2, b1 - b0 * a1]])
            Ds = b0
        n1, n2 = A.shape[0], As.shape[0]
        An = np.zeros((n1 + n2, n1 + n2))
        An[:n1, :n1] = A
        An[n1:, :n1] = Bs @ C
        An[n1:, n1:] = As
        A = An
        B = np.vstack([B, Bs * D])
        C = np.hstack([Ds * C, Cs])
        D = Ds * D
    return A, B, C, float(D)


def _lyap(A: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """Batched ``A P + P A' + Q = 0`` [-] (compiled Kronecker solves)."""
    from magspring.spectral._numba import sylvester_batch

    return sylvester_batch(np.ascontiguousarray(A), np.ascontiguousarray(A), np.ascontiguousarray(Q))


def _sylvester_w(Aw: np.ndarray, A: np.ndarray, R: np.ndarray) -> np.ndarray:
    """Batched ``Aw X + X A' + R = 0`` for a fixed ``Aw`` (m x m) and per-point ``A`` (n x n); ``X`` is m x n."""
    from magspring.spectral._numba import sylvester_batch

    N = A.shape[0]
    A1 = np.ascontiguousarray(np.broadcast_to(Aw, (N, *Aw.shape)))
    return sylvester_batch(A1, np.ascontiguousarray(A), np.ascontiguousarray(R))


class _Car:
    """The quarter car's constant parts and the batched state matrices for given k, c, K_t [SI]."""

    def __init__(self, car) -> None:
        self.ms, self.mu = float(car.sprung_mass), float(car.unsprung_mass)
        self.kt, self.ct = float(car.tyre_stiffness), float(car.tyre_damping)
        self.cm = float(car.c_mech)
        coil = car.coil
        self.coil = coil is not None
        self.ind = self.coil and float(coil.inductance) > 0.0
        self.r = float(coil.r_coil + coil.r_load) if self.coil else 0.0
        self.r_load = float(coil.r_load) if self.coil else 0.0
        self.l = float(coil.inductance) if self.coil else 0.0
        self.k_t0 = float(coil.k_t) if self.coil else 0.0
        self.c_elec = 0.0 if self.coil else float(car.c_elec or 0.0)
        self.n = 5 if self.ind else 4

    def matrices(self, k: np.ndarray, c: np.ndarray, kc: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """A (N, n, n) and b = B1 + A^-1 B0 (N, n, 1) for stiffness k, viscous damping c (without the coil) and
        coupling kc."""
        N, n = k.size, self.n
        ms, mu = self.ms, self.mu
        cv = c + (kc * kc / self.r if (self.coil and not self.ind) else 0.0) + self.c_elec
        A = np.zeros((N, n, n))
        A[:, 0, 2] = A[:, 1, 3] = 1.0
        A[:, 2, 0], A[:, 2, 1], A[:, 2, 2], A[:, 2, 3] = -k / ms, k / ms, -cv / ms, cv / ms
        A[:, 3, 0], A[:, 3, 1] = k / mu, (-k - self.kt) / mu
        A[:, 3, 2], A[:, 3, 3] = cv / mu, (-cv - self.ct) / mu
        if self.ind:
            A[:, 2, 4], A[:, 3, 4] = -kc / ms, kc / mu
            A[:, 4, 2], A[:, 4, 3], A[:, 4, 4] = kc / self.l, -kc / self.l, -self.r / self.l
        B0 = np.zeros((N, n, 1))
        B0[:, 3, 0] = self.kt / mu
        b = np.linalg.solve(A, B0)
        b[:, 3, 0] += self.ct / mu
        return A, b


def _var(P: np.ndarray, c: np.ndarray) -> np.ndarray:
    return np.einsum("bn,bnm,bm->b", c, P, c) if c.ndim == 2 else np.einsum("n,bnm,m->b", c, P, c)


def quarter_car_grid(car, *, gd0: Any, speed: Any, equivalent: bool = True, weighting: str = "Wk",
                     n0: float = 0.1, tol: float = 1e-10, max_iter: int = 200):
    """Spectral summary of a quarter car at every (level, speed) point of a w = 2 road, unbounded band (module
    docstring).

    Parameters
    ----------
    car : QuarterCar
        [-]. Tyre damping makes the tyre's dissipation infinite on a white road velocity (reported as inf).
    gd0 : array_like
        ISO 8608 levels ``G_d(n0)`` [m^3], broadcast against ``speed``.
    speed : array_like
        Speeds [m/s], > 0.
    equivalent : bool, optional
        True (default): the equivalent linearisation's fixed point; False: the tangent at the static gap [-].
    weighting : str, optional
        ISO 2631-1 weighting of the body acceleration [-].
    n0 : float, optional
        Reference spatial frequency [cycle/m].
    tol : float, optional
        Relative tolerance of the fixed point [-].
    max_iter : int, optional
        Iteration limit [-].

    Returns
    -------
    pandas.DataFrame
        One row per point: ``gd0_m3``, ``speed_m_per_s``, ``mean_load_power_W``, ``mean_electrical_power_W``,
        ``mean_total_dissipation_W``, ``bound_W`` (the road bound), ``a_w_m_s2``, ``rms_body_acceleration_m_s2``,
        ``rms_travel_m``, ``rms_dynamic_tyre_force_N``, ``mean_gap_m``, ``equivalent_stiffness_N_per_m``,
        ``exceedance_probability``, ``valid``, ``iterations``. ``attrs`` say the method and what it leaves out.
    """
    import warnings

    import pandas as pd

    from magspring.dynamics.quarter_car import QuarterCar
    from magspring.metrics.bound import road_bound

    if not isinstance(car, QuarterCar):
        raise InputError(f"quarter_car_grid takes a QuarterCar, got {type(car).__name__}")
    g, v = np.broadcast_arrays(np.asarray(gd0, dtype=float), np.asarray(speed, dtype=float))
    g, v = g.ravel().copy(), v.ravel().copy()
    if g.size == 0 or not (np.all(np.isfinite(g)) and np.all(g > 0) and np.all(np.isfinite(v)) and np.all(v > 0)):
        raise InputError("gd0 [m^3] and speed [m/s] must be non-empty, finite and > 0")
    laws = _Laws(car)
    parts = _Car(car)
    q = 0.5 * 4.0 * math.pi**2 * g * n0**2 * v  # two-sided intensity of the white road velocity [m^2/s]
    N, n = g.size, parts.n
    e = np.eye(n)
    c_travel, c_rel = e[0] - e[1], e[2] - e[3]
    c_tyre = -parts.kt * e[1] - parts.ct * e[3]
    k_tan = float(car.suspension_stiffness)
    k = np.full(N, k_tan)
    c = np.full(N, parts.cm)
    kc = np.full(N, parts.k_t0)
    dev = laws.device
    if dev is not None:
        from scipy.interpolate import PchipInterpolator

        tab = {name: PchipInterpolator(dev.gap, getattr(dev, name)) for name in ("k_t", "c_eddy", "friction")
               if getattr(dev, name) is not None}
        y0 = np.full(1, laws.y0)
        if "k_t" in tab and parts.coil:
            kc[:] = float(tab["k_t"](y0)[0])
        if "c_eddy" in tab:
            c[:] += float(tab["c_eddy"](y0)[0])
    mu = np.full(N, laws.y0)

    def solve(k, c, kc):
        A, b = parts.matrices(k, c, kc)
        P = _lyap(A, q[:, None, None] * np.einsum("bi,bj->bij", b[:, :, 0], b[:, :, 0]))
        return A, P

    A, P = solve(k, c, kc)
    sig, sv = np.sqrt(_var(P, c_travel)), np.sqrt(_var(P, c_rel))
    it = np.zeros(N, int)
    done = np.zeros(N, bool)
    alpha = np.ones(N)
    last = np.zeros(N)
    if equivalent:
        L = laws.travel
        for step in range(1, max_iter + 1):
            act = ~done
            # one force evaluation per step: a Newton step of the mean gap and the equivalent stiffness from the
            # same nodes (the joint fixed point is that of the scalar path, which solves the mean gap exactly)
            y, w = _gauss_batch(mu[act], sig[act], laws.kinks)
            f = laws.force(y)
            r = np.sum(w * f, axis=1) - laws.load
            slope = np.sum(w * f * (y - mu[act, None]), axis=1) / sig[act] ** 2
            k[act] = -slope
            if np.any(~np.isfinite(slope) | (slope >= 0)):
                raise InputError("no stable equivalent linear system at some points (the motion is too large for "
                                 "this spring); use magspring.spectral.equivalent_linearisation point by point to "
                                 "see which")
            dmu = -r / slope
            mu_new = mu[act] + dmu
            if laws.magnetic and np.any((mu_new <= 0) | (mu_new >= L)):
                mu_new = _mean_gap_batch(laws, mu[act], sig[act])
            c[act] = parts.cm
            if dev is not None:
                yy = np.clip(y, dev.gap[0], dev.gap[-1])
                if "k_t" in tab and parts.coil:
                    kc[act] = np.sqrt(np.sum(w * tab["k_t"](yy) ** 2, axis=1))
                if "c_eddy" in tab:
                    c[act] += np.sum(w * tab["c_eddy"](yy), axis=1)
                if "friction" in tab:
                    fc = np.sum(w * tab["friction"](yy), axis=1)
                    vv, wv = _gauss_batch(np.zeros(act.sum()), sv[act], (-dev.v_reg, 0.0, dev.v_reg))
                    strib = 1.0 + (dev.stiction_ratio - 1.0) * np.exp(-((vv / dev.v_stribeck) ** 2))
                    c[act] += fc * np.sum(wv * strib * np.tanh(vv / dev.v_reg) * vv, axis=1) / sv[act] ** 2
            A, P = solve(k, c, kc)
            s_new, sv_new = np.sqrt(_var(P, c_travel)), np.sqrt(_var(P, c_rel))
            change = np.maximum(np.abs(s_new - sig) / sig, np.abs(sv_new - sv) / sv)
            change[act] = np.maximum(change[act], np.abs(dmu) / (tol * L) * tol)  # the mean gap's step, in L
            mu[act] = mu_new
            it[act] = step
            conv = act & (change < tol)
            sig[conv], sv[conv] = s_new[conv], sv_new[conv]
            done |= conv
            if done.all():
                break
            upd = ~done
            stepv = s_new - sig
            alpha[upd & (stepv * last < 0)] = 0.5
            last = stepv
            sig[upd] = np.sqrt(sig[upd] ** 2 + alpha[upd] * (s_new[upd] ** 2 - sig[upd] ** 2))
            sv[upd] = np.sqrt(sv[upd] ** 2 + alpha[upd] * (sv_new[upd] ** 2 - sv[upd] ** 2))
    else:
        done[:] = True
    # a_w: the car cascaded with the analog weighting
    Aw, Bw, Cw, Dw = _weighting_ss(weighting)
    c_acc = A[:, 2, :]  # body acceleration row (per point)
    R21 = np.einsum("i,bn,bnm->bim", Bw[:, 0], c_acc, P)  # B_w C_a P11
    P21 = _sylvester_w(Aw, A, R21)
    m = Aw.shape[0]
    T = np.einsum("bin,bn,j->bij", P21, c_acc, Bw[:, 0])  # P21 C_a' B_w'
    K22 = np.kron(Aw, np.eye(m)) + np.kron(np.eye(m), Aw)  # one matrix for every point: one LU, N right sides
    P22 = np.linalg.solve(K22, -(T + np.swapaxes(T, 1, 2)).reshape(N, m * m).T).T.reshape(N, m, m)
    aw2 = np.einsum("i,bij,j->b", Cw[0], P22, Cw[0]) + 2 * Dw * np.einsum("i,bin,bn->b", Cw[0], P21, c_acc) + \
        Dw**2 * _var(P, c_acc)
    var_rel = _var(P, c_rel)
    if parts.ind:
        var_i = _var(P, e[4])
    elif parts.coil:
        var_i = (kc / parts.r) ** 2 * var_rel
    else:
        var_i = np.zeros(N)
    c_mech = c  # c_m, eddy and friction's equivalent
    elec = parts.r * var_i if parts.coil else parts.c_elec * var_rel
    load = parts.r_load * var_i if parts.coil else parts.c_elec * var_rel
    tyre = np.full(N, math.inf) if parts.ct > 0 else np.zeros(N)
    ft = np.sqrt(_var(P, c_tyre)) if parts.ct == 0 else np.full(N, math.inf)
    L = laws.travel
    exc = np.zeros(N)
    if laws.magnetic or laws.stop is not None:
        exc = np.maximum(exc, ndtr(-mu / sig) + ndtr(-(L - mu) / sig))
    if laws.stop is not None:
        clr = float(laws.stop.clearance)
        exc = np.maximum(exc, ndtr(-(mu - clr) / sig) + ndtr(-(L - clr - mu) / sig))
    exc = np.maximum(exc, ndtr(-float(car.static_tyre_load) / ft))
    valid = done & (exc <= EXCEEDANCE_LIMIT)
    if equivalent and not valid.all():
        warnings.warn(f"{int((~valid).sum())} of {N} points are outside the equivalent linearisation's validity "
                      f"(Gaussian probability of a stop, contact or lift-off > {EXCEEDANCE_LIMIT:g}, or no "
                      f"convergence): see the 'valid' column; run those in the time domain", PhysicsWarning,
                      stacklevel=2)
    df = pd.DataFrame({
        "gd0_m3": g, "speed_m_per_s": v,
        "mean_load_power_W": load, "mean_electrical_power_W": elec,
        "mean_total_dissipation_W": elec + c_mech * var_rel + tyre,
        "bound_W": [road_bound(gd0=gi, speed=vi, tyre_stiffness=parts.kt, n0=n0) for gi, vi in zip(g, v, strict=True)],
        "a_w_m_s2": np.sqrt(np.maximum(aw2, 0.0)),
        "rms_body_acceleration_m_s2": np.sqrt(_var(P, c_acc)),
        "rms_travel_m": sig, "rms_dynamic_tyre_force_N": ft,
        "mean_gap_m": mu, "equivalent_stiffness_N_per_m": k,
        "exceedance_probability": exc, "valid": valid, "iterations": it,
    })
    df.attrs.update({
        "method": "equivalent linearisation (Gaussian)" if equivalent else "tangent linearisation",
        "road": "ISO 8608, w = 2, unbounded band (white road velocity)",
        "psd_convention": "one-sided",
        "leaves_out": ("end stops and contact beyond the Gaussian's exceedance probability", "tyre lift-off",
                       "the non-Gaussian shape of the response"),
    })
    return df


def _mean_gap_batch(laws: _Laws, mu: np.ndarray, sigma: np.ndarray) -> np.ndarray:
    """Batched Newton steps of :func:`magspring.spectral.equivalent._mean_gap`; points whose steps fail go to the
    bracketed scalar solve."""
    from magspring.spectral.equivalent import _mean_gap

    mu = mu.copy()
    L = laws.travel
    ok = np.ones(mu.size, bool)
    for _ in range(12):
        y, w = _gauss_batch(mu, sigma, laws.kinks)
        f = laws.force(y)
        r = np.sum(w * f, axis=1) - laws.load
        slope = np.sum(w * f * (y - mu[:, None]), axis=1) / sigma**2
        good = np.isfinite(r) & np.isfinite(slope) & (slope < 0)
        ok &= good
        step = np.where(good, -r / np.where(good, slope, -1.0), 0.0)
        mu += step
        if laws.magnetic:
            ok &= (mu > 0) & (mu < L)
            mu = np.clip(mu, 1e-6 * L, (1 - 1e-6) * L)
        if np.all(np.abs(step) <= 1e-13 * L):
            break
    for i in np.flatnonzero(~ok):
        mu[i] = _mean_gap(laws, float(sigma[i]), laws.y0)
    return mu
