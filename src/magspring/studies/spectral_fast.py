"""The spectral fast path of the studies: the equivalent linearisation of whole populations of quarter cars at once.

:func:`magspring.spectral.equivalent.equivalent_linearisation` answers one car on one road in tens of milliseconds;
a design pre-screen asks the same of thousands of candidate geometries at several speeds. :func:`screen_quarter_cars`
does it for arrays of three-magnet quarter cars in one vectorised fixed point, under the assumptions that make the
answer a small linear-algebra problem:

* ISO 8608 road of waviness w = 2 over an unbounded band: the road *velocity* under the tyre is white with the
  one-sided PSD ``G_v = 4 pi^2 G_d(n0) n0^2 V`` [(m/s)^2/Hz], so the stationary covariance ``P`` of the quarter car in
  relative coordinates (travel, tyre deflection, body and wheel velocity) solves the Lyapunov equation
  ``A P + P A^T + B B^T G_v / 2 = 0`` (e.g. Newland, *An Introduction to Random Vibrations*, 3rd ed., ch. 5 and
  Roberts & Spanos 1990, ch. 5); the total dissipated power is then exactly the road bound ``pi^2 k_t G_d(n0) n0^2 V``
  (Zuo & Zhang 2013);
* the magnetic spring ``F(y) = F_pair(y) - F_pair(L - y)`` (three equal magnets, exact charge-model pair force
  :func:`magspring.physics.magnets.charge_model_force`) and the end stops are replaced by their Gaussian equivalent
  stiffness ``k_eq = -E[F(y) xi] / sigma`` at the mean gap ``mu`` with ``E[F(y)] = m_s g`` (Roberts & Spanos 1990,
  ch. 4-5; the same fixed point as :mod:`magspring.spectral.equivalent`, here one Newton step of ``mu`` per
  iteration);
* a resistive coil (no inductance state, constant K_t), no tyre damping, no friction, no eddy damping;
* ISO 2631-1 a_w: the body acceleration through the rational W_k filter of Annex A
  (:func:`magspring.metrics.weighting.weighting_sections`) in its modal (partial-fraction) form as extra states,
  their covariance with the car's in closed form in the eigenbases (batched over the points);
* travel: the expected largest excursion of a stationary Gaussian process over ``T`` seconds, ``sigma (sqrt(2 ln
  nu0 T) + 0.5772 / sqrt(2 ln nu0 T))`` with ``nu0 = sigma_v / (2 pi sigma)`` the up-crossing rate (Davenport 1964,
  "Note on the distribution of the largest value of a random function", Proc. ICE 28), each side of the mean gap.

These are screening figures: the chosen designs are confirmed in the time domain
(:func:`magspring.studies.design.optimise_design` with ``prescreen="spectral"``).
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

import numpy as np
from scipy.special import ndtr

from magspring.constants import MU_0
from magspring.errors import InputError
from magspring.physics.magnets import charge_model_force

__all__ = ["N0", "peak_factor", "screen_quarter_cars"]

N0: float = 0.1
"""ISO 8608 reference spatial frequency n0 [cycle/m]."""

_NODES, _WEIGHTS = np.polynomial.hermite_e.hermegauss(16)
_WEIGHTS = _WEIGHTS / math.sqrt(2.0 * math.pi)
_EULER = 0.5772156649015329


def _wk_tf() -> tuple[np.ndarray, np.ndarray]:
    """Numerator and denominator polynomials (in s, highest power first) of the analog W_k weighting: the product of
    its second-order sections (:func:`magspring.metrics.weighting.weighting_sections`, ISO 2631-1 Annex A)."""
    from magspring.metrics.weighting import weighting_sections

    num, den = np.array([1.0]), np.array([1.0])
    for b0, b1, b2, a0, a1, a2 in weighting_sections("Wk"):
        num = np.polymul(num, np.trim_zeros([b0, b1, b2], "f"))
        den = np.polymul(den, np.trim_zeros([a0, a1, a2], "f"))
    return num, den


def peak_factor(nu0_t) -> np.ndarray:
    """Expected largest value of a stationary Gaussian process over its standard deviation (Davenport 1964).

    Parameters
    ----------
    nu0_t : array_like
        Expected number of up-crossings of the mean in the record, ``nu0 T`` [-].

    Returns
    -------
    ndarray
        ``sqrt(2 ln nu0 T) + 0.5772 / sqrt(2 ln nu0 T)`` (at least 1) [-].
    """
    r = np.sqrt(2.0 * np.log(np.maximum(np.asarray(nu0_t, dtype=float), math.e)))
    return r + _EULER / r


def _lyap4(k, c, ms, mu, kt, q):
    """Stationary covariance of the 4-state quarter car under white road velocity, batched (Kronecker form).

    States: travel ``x_s - x_u``, tyre deflection ``x_u - z_r``, ``v_s``, ``v_u``; input ``z_r'`` of intensity ``q``
    (``E[w(t) w(t+tau)] = q delta(tau)``)."""
    n = k.size
    A = np.zeros((n, 4, 4))
    A[:, 0, 2], A[:, 0, 3] = 1.0, -1.0
    A[:, 1, 3] = 1.0
    A[:, 2, 0], A[:, 2, 2], A[:, 2, 3] = -k / ms, -c / ms, c / ms
    A[:, 3, 0], A[:, 3, 1], A[:, 3, 2], A[:, 3, 3] = k / mu, -kt / mu, c / mu, -c / mu
    Q = np.zeros((n, 4, 4))
    Q[:, 1, 1] = q  # B = (0, -1, 0, 0)
    eye = np.eye(4)
    M = np.einsum("nij,kl->nikjl", A, eye).reshape(n, 16, 16) + np.einsum("ij,nkl->nikjl", eye, A).reshape(n, 16, 16)
    P = np.linalg.solve(M, -Q.reshape(n, 16, 1)).reshape(n, 4, 4)
    return A, 0.5 * (P + np.transpose(P, (0, 2, 1)))


def _force(y, R, h, L, pref, clr, kb):
    """Upward force of the three-magnet spring and the end stops at gaps ``y`` (n, nodes) [N]."""
    eps = 1e-9 * L
    yc = np.clip(y, eps, L - eps)
    m = yc.shape[-1]
    both = charge_model_force(np.concatenate([yc, L - yc], axis=-1), R, h, pref)  # one call: both pairs
    return both[..., :m] - both[..., m:] + kb * np.maximum(clr - y, 0.0) - kb * np.maximum(y - (L - clr), 0.0)


def screen_quarter_cars(*, radius, thickness, travel, remanence, sprung_mass, unsprung_mass, tyre_stiffness,
                        damping, k_t, resistance, r_load, static_gap, gd0, speed, duration: float,
                        stop_clearance: float = 0.0, stop_stiffness: float = 0.0, g: float = 9.80665,
                        tol: float = 1e-8, max_iter: int = 60) -> dict[str, Any]:
    """Equivalent linearisation of many three-magnet quarter cars on an ISO 8608 road, vectorised (module docstring).

    Every array argument broadcasts to one shape (one point per car and speed).

    Parameters
    ----------
    radius, thickness, travel : array_like
        Magnet radius R, thickness h and travel L [m].
    remanence : array_like
        Remanence of the three magnets at the operating temperature [T].
    sprung_mass, unsprung_mass : array_like
        Sprung mass (moving magnet included) and unsprung mass [kg].
    tyre_stiffness : array_like
        Tyre stiffness k_t [N/m] (no tyre damping).
    damping : array_like
        Mechanical damping c_m [N s/m] (the electrical damping is added from the coil).
    k_t : array_like
        Coil constant K_t [N/A].
    resistance : array_like
        Coil plus load resistance R_c + R_L [ohm].
    r_load : array_like
        Load resistance R_L [ohm].
    static_gap : array_like
        Static gap y0 [m] (the start of the mean-gap iteration).
    gd0 : array_like
        ISO 8608 level G_d(n0) [m^3] (waviness 2).
    speed : array_like
        Speed V [m/s].
    duration : float
        Averaging time T of the travel estimate [s].
    stop_clearance, stop_stiffness : float, optional
        End stops: clearance [m] and stiffness [N/m] (0: none).
    g : float, optional
        Gravitational acceleration [m/s^2].
    tol : float, optional
        Relative change of the gap and velocity standard deviations that ends the iteration [-].
    max_iter : int, optional
        Iteration limit [-].

    Returns
    -------
    dict of ndarray
        ``mean_gap_m``, ``gap_std_m``, ``rms_relative_velocity_m_s``, ``equivalent_stiffness_N_per_m``,
        ``mean_load_power_W``, ``mean_electrical_power_W``, ``mean_total_dissipation_W``, ``a_w_m_s2``,
        ``rms_dynamic_tyre_force_N``, ``tyre_load_ratio_rms``, ``gap_margin_m`` (expected smallest distance to
        either magnet over ``duration``), ``exceedance_probability`` (Gaussian probability of contact or lift-off),
        ``converged`` and ``ok`` (a stable fixed point was found) - all of the broadcast shape.
    """
    arrs = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (
        radius, thickness, travel, remanence, sprung_mass, unsprung_mass, tyre_stiffness, damping, k_t, resistance,
        r_load, static_gap, speed, gd0)))
    shape = arrs[0].shape
    R, h, L, br, ms, mu, kt, cm, K, Rt, RL, y0, V, gd = (a.ravel().astype(float) for a in arrs)
    if not (np.all(gd > 0) and np.all(np.isfinite(gd))):
        raise InputError(f"gd0 must be finite levels > 0 [m^3], got {gd0!r}")
    if not (np.all(V > 0) and np.all(np.isfinite(V))):
        raise InputError(f"speed must be finite and > 0 [m/s], got {speed!r}")
    if not (duration > 0 and math.isfinite(duration)):
        raise InputError(f"duration must be > 0 [s], got {duration!r}")
    n = R.size
    pref = br * br / MU_0
    c = cm + K * K / Rt
    q = 2.0 * math.pi**2 * gd * N0**2 * V  # white road velocity: one-sided PSD 4 pi^2 Gd0 n0^2 V = 2 q
    W = ms * g
    Rn, hn, Ln, pn = R[:, None], h[:, None], L[:, None], pref[:, None]
    with np.errstate(invalid="ignore"):  # tangent stiffness at the static gap (the iteration's start)
        yy = np.clip(np.where(np.isfinite(y0), y0, 0.5 * L), 1e-9 * L, (1 - 1e-9) * L)
        k = -(charge_model_force(yy, R, h, pref, derivative=True)
              + charge_model_force(L - yy, R, h, pref, derivative=True))
        k = k + stop_stiffness * ((yy < stop_clearance) | (yy > L - stop_clearance))
    mean = y0.copy()
    ok = np.isfinite(k) & (k > 0) & np.isfinite(y0)
    k = np.where(ok, k, 1.0)
    mean = np.where(ok, mean, 0.5 * L)
    _A, P = _lyap4(k, c, ms, mu, kt, q)
    sig = np.sqrt(P[:, 0, 0])
    sv = np.sqrt(np.maximum(P[:, 2, 2] + P[:, 3, 3] - 2 * P[:, 2, 3], 0.0))
    conv = np.zeros(n, dtype=bool)
    act = np.flatnonzero(ok)
    for _ in range(int(max_iter)):
        if act.size == 0:
            break
        nodes = mean[act, None] + sig[act, None] * _NODES
        F = _force(nodes, Rn[act], hn[act], Ln[act], pn[act], stop_clearance, stop_stiffness)
        ef = F @ _WEIGHTS
        keq = -(F * _NODES) @ _WEIGHTS / sig[act]
        good = np.isfinite(keq) & (keq > 0)
        keq = np.where(good, keq, k[act])
        mean[act] = np.clip(mean[act] + (ef - W[act]) / keq, 1e-6 * L[act], (1 - 1e-6) * L[act])
        k[act] = keq
        _A, P = _lyap4(k[act], c[act], ms[act], mu[act], kt[act], q[act])
        s_new = np.sqrt(np.maximum(P[:, 0, 0], 0.0))
        v_new = np.sqrt(np.maximum(P[:, 2, 2] + P[:, 3, 3] - 2 * P[:, 2, 3], 0.0))
        change = np.maximum(np.abs(s_new - sig[act]) / sig[act], np.abs(v_new - sv[act]) / sv[act])
        resid = np.abs(ef - W[act]) / W[act]
        sig[act], sv[act] = s_new, v_new
        ok[act[~good]] = False
        done = ((change < tol) & (resid < 1e-6)) | ~good
        conv[act[done & good]] = True
        act = act[~done]
    # final figures: one Lyapunov solve per point with the W_k filter on the body acceleration
    A, P = _lyap4(k, c, ms, mu, kt, q)
    var_tr = P[:, 0, 0]
    var_rv = np.maximum(P[:, 2, 2] + P[:, 3, 3] - 2 * P[:, 2, 3], 0.0)
    var_ft = kt * kt * P[:, 1, 1]
    aw = _weighted_body(A, P, ok)
    p_elec = K * K / Rt * var_rv
    p_load = K * K * RL / (Rt * Rt) * var_rv
    sig = np.sqrt(var_tr)
    sv = np.sqrt(var_rv)
    pk = sig * peak_factor(sv / (2 * math.pi * np.maximum(sig, 1e-300)) * duration)
    margin = np.minimum(mean - pk, L - mean - pk)
    static_tyre = (ms + mu) * g
    ft = np.sqrt(var_ft)
    with np.errstate(divide="ignore"):
        p_exc = np.maximum(ndtr(-mean / sig) + ndtr(-(L - mean) / sig), ndtr(-static_tyre / ft))
    out = {"mean_gap_m": mean, "gap_std_m": sig, "rms_relative_velocity_m_s": sv, "equivalent_stiffness_N_per_m": k,
           "mean_load_power_W": p_load, "mean_electrical_power_W": p_elec,
           "mean_total_dissipation_W": c * var_rv, "a_w_m_s2": aw, "rms_dynamic_tyre_force_N": ft,
           "tyre_load_ratio_rms": ft / static_tyre, "gap_margin_m": margin, "exceedance_probability": p_exc,
           "converged": conv, "ok": ok}
    for key in out:
        if key not in ("converged", "ok"):
            out[key] = np.where(ok, out[key], np.nan)
    return {key: v.reshape(shape) for key, v in out.items()}


@lru_cache(maxsize=1)
def _wk_modal() -> tuple[np.ndarray, np.ndarray]:
    """Residues and poles of W_k (``scipy.signal.residue``; it is strictly proper, no direct term)."""
    from scipy.signal import residue

    r, lam, direct = residue(*_wk_tf())
    if np.size(direct) and np.any(np.abs(direct) > 0):  # pragma: no cover - W_k is strictly proper
        raise InputError("the W_k weighting is expected strictly proper")
    return r, lam


def _weighted_body(A: np.ndarray, P: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """W_k-weighted RMS body acceleration [m/s^2], batched over the points, from the car's state matrices ``A`` and
    covariances ``P`` (:func:`_lyap4`).

    The filter in modal form ``z_i' = lambda_i z_i + a_b`` with ``a_w = sum r_i z_i`` (its partial fractions: W_k is
    strictly proper with distinct poles); with the car's covariance ``P`` (4 states) the cross-covariance
    ``M = E[z x^T]`` solves ``Lambda M + M A^T = -1 c P`` (``c`` the body-acceleration row), i.e. elementwise in
    the eigenbasis of ``A^T``, and ``E[z_i z_j] = -(m_i + m_j) / (lambda_i + lambda_j)`` with ``m = M c^T``."""
    r, lam = _wk_modal()
    ca = A[:, 2, :]  # body acceleration row (no direct term: the road enters through the tyre)
    R = np.repeat(-np.einsum("ni,nij->nj", ca, P)[:, None, :], lam.size, axis=1)  # -1 (c P), (n, 8, 4)
    mu_, W = np.linalg.eig(np.transpose(A, (0, 2, 1)))  # A^T = W diag(mu) W^-1
    Y = np.einsum("nij,njk->nik", R.astype(complex), W) / (lam[None, :, None] + mu_[:, None, :])
    M = np.einsum("nij,njk->nik", Y, np.linalg.inv(W))
    m = np.einsum("nij,nj->ni", M, ca)
    N = -(m[:, :, None] + m[:, None, :]) / (lam[None, :, None] + lam[None, None, :])
    var = np.einsum("i,nij,j->n", r, N, r).real
    return np.where(ok, np.sqrt(np.maximum(var, 0.0)), np.nan)
