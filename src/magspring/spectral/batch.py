"""Many road points of one quarter car at once: the equivalent (or tangent) linearisation in closed form, batched.

For a w = 2 ISO 8608 road over an unbounded band the road velocity under the tyre is white, of one-sided PSD ``G_v =
4 pi^2 G_d(n0) n0^2 V``; every variance of the linear quarter car is then the Lyapunov solution of
:func:`magspring.spectral.response.lyapunov_variances`, and the whole (speed, level) grid depends on the one scalar
``G_v`` per point. This module solves all points together: the Lyapunov equations as one batched Kronecker solve,
the equivalent linearisation's fixed point (:mod:`magspring.spectral.equivalent`, same laws and quadrature) in a
compiled loop over the points (:mod:`magspring.spectral._numba`), and ISO 2631-1 ``a_w`` exactly from the cascade of
the car with the analog W_k weighting (:func:`magspring.metrics.weighting.weighting_sections`): with the weighting's
states ``x_w`` driven by the body acceleration ``C_a x``, the joint covariance has blocks ``A P11 + P11 A' + q b b'
= 0``, ``A_w P21 + P21 A' + B_w C_a P11 = 0`` and ``A_w P22 + P22 A_w' + B_w C_a P12 + P21 C_a' B_w' = 0``, and
``a_w^2 = C_w P22 C_w'`` (W_k is strictly proper). (Lyapunov and Sylvester equations by the Kronecker form, ``vec(A
X + X B') = (I (x) A + B (x) I) vec(X)``; Laub, *Matrix Analysis for Scientists and Engineers*, 2005, ch. 13.) The
``P22`` solve is replaced by its adjoint (``C_w P22 C_w' = trace(W_o (T + T'))`` with the weighting's observability
Gramian ``W_o``, computed once) and ``P21`` by the weighting's poles, one small complex solve per pole pair and point
(:func:`magspring.spectral._numba.weighted_variance_batch`); the Kronecker form stays as the fallback for a weighting
with nearly repeated poles and as the test's reference (equal to 1e-12).

It gives the same numbers as :func:`~magspring.spectral.equivalent.equivalent_linearisation` point by point
(``tests/test_spectral_batch.py``), a few hundred times faster per point on a grid (``benchmarks/bench_spectral.py``).
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

import numpy as np

from magspring.errors import InputError, PhysicsWarning
from magspring.spectral.equivalent import EXCEEDANCE_LIMIT, _Laws

__all__ = ["quarter_car_grid"]


@lru_cache(maxsize=8)
def _weighting_ss(name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """State space of the analog weighting: the cascade of its second-order sections (controllable form each; built
    once per weighting, read-only)."""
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
    for arr in (A, B, C):
        arr.setflags(write=False)
    return A, B, C, float(D)


@lru_cache(maxsize=32)
def _device_pchip(dev) -> tuple[Any, dict[str, int]]:
    """One shape-preserving interpolant of every table of ``dev`` (K_t, c_eddy, friction: the columns in ``tab``)
    and the column of each, built once per device tables [-]."""
    from scipy.interpolate import PchipInterpolator

    names = [name for name in ("k_t", "c_eddy", "friction") if getattr(dev, name) is not None]
    if not names:
        return None, {}
    return PchipInterpolator(dev.gap, np.stack([getattr(dev, nm) for nm in names], axis=-1)), \
        {nm: i for i, nm in enumerate(names)}


def _lyap(A: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """Batched ``A P + P A' + Q = 0`` for symmetric ``Q`` [-] (compiled, on the upper triangle)."""
    from magspring.spectral._numba import lyapunov_batch

    return lyapunov_batch(np.ascontiguousarray(A), np.ascontiguousarray(Q))


def _sylvester_w(Aw: np.ndarray, A: np.ndarray, R: np.ndarray) -> np.ndarray:
    """Batched ``Aw X + X A' + R = 0`` for a fixed ``Aw`` (m x m) and per-point ``A`` (n x n); ``X`` is m x n."""
    from magspring.spectral._numba import sylvester_batch

    N = A.shape[0]
    A1 = np.ascontiguousarray(np.broadcast_to(Aw, (N, *Aw.shape)))
    return sylvester_batch(A1, np.ascontiguousarray(A), np.ascontiguousarray(R))


def _weighted_variance_kron(name: str, A: np.ndarray, P: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Weighted variance of ``y = c x`` for every point, from the joint covariance's blocks (module docstring):
    ``P21`` by its Sylvester equation, ``P22`` by its Lyapunov equation (both in Kronecker form) [unit of y^2]."""
    Aw, Bw, Cw, Dw = _weighting_ss(name)
    N, m = A.shape[0], Aw.shape[0]
    R21 = np.einsum("i,bn,bnm->bim", Bw[:, 0], c, P)  # B_w C_a P11
    P21 = _sylvester_w(Aw, A, R21)
    T = np.einsum("bin,bn,j->bij", P21, c, Bw[:, 0])  # P21 C_a' B_w'
    K22 = np.kron(Aw, np.eye(m)) + np.kron(np.eye(m), Aw)  # one matrix for every point: one LU, N right sides
    P22 = np.linalg.solve(K22, -(T + np.swapaxes(T, 1, 2)).reshape(N, m * m).T).T.reshape(N, m, m)
    return np.einsum("i,bij,j->b", Cw[0], P22, Cw[0]) + 2 * Dw * np.einsum("i,bin,bn->b", Cw[0], P21, c) + \
        Dw**2 * _var(P, c)


MODAL_CONDITION_LIMIT = 1e8
"""Largest condition number of the weighting's eigenvector matrix for the modal a_w (:func:`_weighting_modes`);
above it (nearly repeated poles) the Kronecker form is used."""


@lru_cache(maxsize=8)
def _weighting_modes(name: str) -> tuple[np.ndarray, np.ndarray, float] | None:
    """Poles ``lam`` and residue weights ``gam`` of the weighting for
    :func:`magspring.spectral._numba.weighted_variance_batch`, and its direct term; None when its eigenvector matrix
    is ill-conditioned (> :data:`MODAL_CONDITION_LIMIT`).

    ``A_w = V diag(lam) V^-1``; ``W_o`` solves ``A_w' W_o + W_o A_w + C_w' C_w = 0``; ``u = 2 (B_w' W_o + D_w C_w)``;
    ``gam = (u V) * (V^-1 B_w)`` elementwise (the derivation is in that function's docstring).
    """
    from scipy.linalg import matrix_balance, solve_continuous_lyapunov

    Aw, Bw, Cw, Dw = _weighting_ss(name)
    Aw, (_scale, _perm) = matrix_balance(Aw, permute=False, separate=True)  # A_w D = D A_b, D = diag(scale)
    Bw, Cw = Bw / _scale[:, None], Cw * _scale[None, :]  # the same transfer function in balanced coordinates
    lam, V = np.linalg.eig(Aw)
    if not np.all(np.isfinite(lam)) or np.linalg.cond(V) > MODAL_CONDITION_LIMIT:
        return None
    Wo = solve_continuous_lyapunov(Aw.T, -Cw.T @ Cw)
    u = 2.0 * (Bw.T @ Wo + Dw * Cw)
    gam = (u @ V)[0] * np.linalg.solve(V, Bw.astype(complex))[:, 0]
    return np.ascontiguousarray(lam), np.ascontiguousarray(gam), float(Dw)


def _weighted_variance(name: str, A: np.ndarray, P: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Variance of the weighted output ``W(s) c x`` at every point [unit of y^2]: by the weighting's poles (compiled)
    when they are well separated, else by the Kronecker form."""
    modes = _weighting_modes(name)
    if modes is None:
        return _weighted_variance_kron(name, A, P, c)
    from magspring.spectral._numba import weighted_variance_batch

    lam, gam, d = modes
    return weighted_variance_batch(lam, gam, np.ascontiguousarray(A), np.ascontiguousarray(P), c, d)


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
    both, tab = None, {}
    if dev is not None:
        both, tab = _device_pchip(dev)
        at0 = both(np.full(1, laws.y0))[0] if both is not None else None
        if "k_t" in tab and parts.coil:
            kc[:] = float(at0[tab["k_t"]])
        if "c_eddy" in tab:
            c[:] += float(at0[tab["c_eddy"]])
    mu = np.full(N, laws.y0)

    def solve(k, c, kc):
        A, b = parts.matrices(k, c, kc)
        P = _lyap(A, q[:, None, None] * np.einsum("bi,bj->bij", b[:, :, 0], b[:, :, 0]))
        return A, P

    if equivalent:
        mu, sig, k, c, kc, it, status, A, P = _fixed_points(laws, parts, q, both, tab, k[0], c[0], kc[0], tol,
                                                            int(max_iter))
        if np.any(status >= 2):
            bad = np.flatnonzero(status >= 2)
            raise InputError(f"no stable equivalent linear system at {bad.size} point(s) (first: gd0 "
                             f"{g[bad[0]]:.4g} m^3, speed {v[bad[0]]:.4g} m/s): the motion is too large for this "
                             f"spring; run those points in the time domain")
        done = status == 0
    else:  # the tangent: one Lyapunov solve a point
        A, P = solve(k, c, kc)
        sig = np.sqrt(_var(P, c_travel))
        it, done = np.zeros(N, int), np.ones(N, bool)
    # a_w: the car cascaded with the analog weighting
    c_acc = np.ascontiguousarray(A[:, 2, :])  # body acceleration row (per point)
    aw2 = _weighted_variance(weighting, A, P, c_acc)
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
    exc = np.max(np.stack(list(laws.exceedance(mu, sig, ft).values())), axis=0)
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
        "bound_W": math.pi**2 * parts.kt * g * n0**2 * v,  # road_bound (Zuo & Zhang 2013), every point at once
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


def _fixed_points(laws: _Laws, parts: _Car, q: np.ndarray, both, tab: dict, k0: float, c0: float, kc0: float,
                  tol: float, max_iter: int):
    """Pack the laws for the compiled fixed-point loop (:func:`magspring.spectral._numba.equivalent_fixed_points`)."""
    from magspring.spectral._numba import equivalent_fixed_points

    stop = laws.stop
    cp = np.array([parts.ms, parts.mu, parts.kt, parts.ct, parts.cm, parts.r, parts.l, parts.c_elec,
                   float(parts.coil), float(parts.ind)])
    spring = laws.spring
    sp = np.array([float(laws.magnetic), laws.travel, laws.load, laws.y0,
                   laws.table.u_step if laws.table is not None else 1.0,
                   float(stop is not None), float(stop.clearance) if stop else 0.0,
                   float(stop.stiffness) if stop else 0.0,
                   0.0 if laws.magnetic else float(spring.k1), 0.0 if laws.magnetic else float(spring.k2),
                   0.0 if laws.magnetic else float(spring.k3)])
    if laws.magnetic and laws.table is None:
        raise InputError(f"quarter_car_grid needs the exact force law (a force table); this spring uses "
                         f"{spring.model!r}: use magspring.spectral.equivalent_linearisation point by point")
    f = laws.table.f if laws.table is not None else np.zeros(2)
    dfdu = laws.table.dfdu if laws.table is not None else np.zeros(2)
    dev = laws.device
    if both is not None:
        dp = np.array([1.0, tab.get("k_t", -1), tab.get("c_eddy", -1), tab.get("friction", -1), dev.v_reg,
                       dev.v_stribeck, dev.stiction_ratio], dtype=float)
        brk, coef = np.asarray(both.x, dtype=float), np.ascontiguousarray(both.c, dtype=float)
    else:
        dp = np.array([0.0, -1, -1, -1, 1e-3, 1e-2, 1.0])
        brk, coef = np.array([0.0, 1.0]), np.zeros((4, 1, 1))
    return equivalent_fixed_points(np.ascontiguousarray(q), cp, sp, np.ascontiguousarray(f),
                                   np.ascontiguousarray(dfdu), np.asarray(laws.kinks, dtype=float), dp, brk, coef,
                                   float(k0), float(c0), float(kc0), float(tol), int(max_iter))
