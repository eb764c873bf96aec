"""Gaussian (statistical) equivalent linearisation of the magnetic spring and the nonlinear dampers.

The nonlinear spring force ``F_s(y)`` (upward, at gap ``y``) and the dampers are replaced by the linear ones that
minimise the mean-square error under the response's own Gaussian statistics (Roberts & Spanos, *Random Vibration
and Statistical Linearization*, Wiley 1990, ch. 4 and 5; Caughey 1963). With the gap ``y ~ N(mu, sigma^2)`` and the
relative velocity ``v ~ N(0, sigma_v^2)`` (independent: ``E[y v] = 0`` in a stationary response):

* **mean gap**: ``E[F_s(y)] = W`` (the static load: ``m_s g`` on a quarter car, ``m g`` on a 1-DOF model), the mean
  of the sprung mass's equation. The magnetic force is not odd about the static gap, so ``mu`` moves away from
  ``y0`` as the motion grows;
* **stiffness**: ``k_eq = -E[dF_s/dy] = -E[F_s(y) (y - mu)] / sigma^2`` (Gaussian integration by parts);
* **velocity-proportional dampers** ``c(y) v`` (eddy currents): ``c_eq = E[c(y)]``;
* **guide friction** ``-F_c(y) s(v) tanh(v / v_reg)`` (``s`` the Stribeck factor): ``c_eq = E[F_c(y)]
  E[s(v) tanh(v / v_reg) v] / sigma_v^2`` (``-> E[F_c] sqrt(2/pi) / sigma_v`` for a sharp Coulomb law);
* **coil coupling** ``K_t(y)``: ``K_eq = sqrt(E[K_t(y)^2])``, which gives the exact equivalent electrical damping
  ``E[K_t^2] / R`` in the resistive limit (the coil's time constant ``L_c / R`` is shorter than the body and wheel
  periods); the coil's inductance stays a state;
* the exact magnet force is read from the spring's force table (:attr:`~magspring.physics.spring.MagneticSpring.table`,
  as the compiled engine reads it);
* end stops, when the model has them, join ``F_s`` (the stop's spring beyond its clearance); the magnetic force is
  read at the nearest gap inside the travel beyond it.

The expectations are Gauss-Legendre quadratures of the Gaussian density over ``mu +- 8 sigma``, on panels split at
the laws' kinks (end stops, the ends of the travel); the linear model's response (:mod:`magspring.spectral.response`)
gives the next ``sigma`` and ``sigma_v``, iterated to a fixed point. The method is exact for a linear system and
underestimates the variance of a hardening (Duffing) spring by up to about 15 % (``tests``: against the exact
Fokker-Planck stationary density). Its own validity: under the Gaussian assumption it reports the probability of
reaching the end stops (or contact with a magnet) and, on a quarter car, of the tyre leaving the road, and warns
(:class:`~magspring.errors.PhysicsWarning`) when either is above :data:`EXCEEDANCE_LIMIT`.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from scipy import optimize
from scipy.special import ndtr

from magspring.errors import InputError, PhysicsWarning
from magspring.spectral.linear import LinearModel, linearise
from magspring.spectral.response import SpectralResponse, lyapunov_variances, road_response, white_noise_response

__all__ = ["EXCEEDANCE_LIMIT", "EquivalentResult", "equivalent_linearisation", "equivalent_white_noise"]

_ITERATION_RESOLUTION = 0.02

EXCEEDANCE_LIMIT: float = 1e-3
"""Gaussian probability of reaching a stop, a magnet or lift-off above which the linearisation warns [-]."""

_GL_X, _GL_W = np.polynomial.legendre.leggauss(6)
_SPAN = 8.0  # standard deviations each side (the tails beyond hold 1.2e-15)
_PANEL = 1.0  # panel width in standard deviations


def _gauss(mu: float, sigma: float, kinks: tuple[float, ...] = ()) -> tuple[np.ndarray, np.ndarray]:
    """Nodes ``y`` and weights of ``E[f(y)]`` for ``y ~ N(mu, sigma^2)`` [m, -]: 6-point Gauss-Legendre on panels
    of one standard deviation over ``mu +- 8 sigma``, split at the laws' kinks (end stops, travel ends) so each
    panel integrates a smooth function."""
    edges = mu + sigma * np.arange(-_SPAN, _SPAN + 0.5, _PANEL)
    inside = [k for k in kinks if edges[0] < k < edges[-1]]
    edges = np.unique(np.concatenate([edges, inside]))
    a, b = edges[:-1, None], edges[1:, None]
    y = (0.5 * (a + b) + 0.5 * (b - a) * _GL_X[None]).ravel()
    z = (y - mu) / sigma
    w = (0.5 * (b - a) * _GL_W[None]).ravel() * np.exp(-0.5 * z * z) / (sigma * math.sqrt(2.0 * math.pi))
    return y, w / w.sum()


@dataclass(frozen=True, kw_only=True, eq=False)
class EquivalentResult:
    """The equivalent linear model of a nonlinear system at its fixed point (module docstring).

    Parameters
    ----------
    model : LinearModel
        The equivalent linear model [-].
    response : SpectralResponse
        Its response to the excitation [-].
    mean_gap : float
        Mean gap ``mu`` [m].
    static_gap : float
        Static gap ``y0`` [m].
    gap_std : float
        Standard deviation of the gap [m].
    stiffness : float
        Equivalent stiffness [N/m].
    tangent_stiffness : float
        Tangent stiffness at the static gap [N/m].
    damping : float
        Equivalent damping of friction and eddy currents added to ``c_m`` [N s/m].
    coupling : float or None
        Equivalent coil coupling [N/A] (None without a coil).
    iterations : int
        Fixed-point iterations [-].
    converged : bool
        Whether the iteration met its tolerance [-].
    exceedance : dict of str to float
        Gaussian probabilities of reaching the end stops (``"stops"``), a magnet (``"contact"``) and of tyre
        lift-off (``"liftoff"``, quarter car) [-].
    warnings : tuple of str
        Validity warnings [-].
    """

    model: LinearModel
    response: SpectralResponse
    mean_gap: float
    static_gap: float
    gap_std: float
    stiffness: float
    tangent_stiffness: float
    damping: float
    coupling: float | None
    iterations: int
    converged: bool
    exceedance: dict[str, float]
    warnings: tuple[str, ...]

    @property
    def valid(self) -> bool:
        """True when the fixed point converged and every exceedance probability is at most
        :data:`EXCEEDANCE_LIMIT` [-]."""
        return self.converged and all(p <= EXCEEDANCE_LIMIT for p in self.exceedance.values())

    def summary(self) -> dict[str, Any]:
        """The response's summary (:meth:`SpectralResponse.summary`) with the mean gap [m], its shift from the
        static gap [m], the equivalent stiffness [N/m], the exceedance probabilities [-] and ``valid``."""
        out = self.response.summary()
        out.update({
            "mean_gap_m": self.mean_gap,
            "mean_gap_shift_m": self.mean_gap - self.static_gap,
            "gap_std_m": self.gap_std,
            "equivalent_stiffness_N_per_m": self.stiffness,
            "tangent_stiffness_N_per_m": self.tangent_stiffness,
            "equivalent_damping_N_s_per_m": self.damping,
            "exceedance_probability": max(self.exceedance.values()) if self.exceedance else 0.0,
            **{f"p_{k}": v for k, v in self.exceedance.items()},
            "valid": self.valid,
            "iterations": self.iterations,
        })
        return out


class _Laws:
    """The nonlinear laws of a PhysicalModel or a QuarterCar as vectorised functions of the gap [SI]."""

    def __init__(self, system) -> None:
        from magspring.dynamics.paper_1dof import PaperModel
        from magspring.dynamics.physical_1dof import PhysicalModel
        from magspring.dynamics.quarter_car import QuarterCar
        from magspring.physics.spring import MagneticSpring

        if isinstance(system, PaperModel):
            raise InputError("equivalent linearisation takes the physical models (PhysicalModel, QuarterCar); the "
                             "paper's Eq. (10) is linearised at its equilibrium by magspring.spectral.linearise")
        if not isinstance(system, (PhysicalModel, QuarterCar)):
            raise InputError(f"equivalent linearisation takes a PhysicalModel or a QuarterCar, got "
                             f"{type(system).__name__}")
        self.system = system
        self.quarter = isinstance(system, QuarterCar)
        spring = system.suspension_spring if self.quarter else system.spring
        self.magnetic = isinstance(spring, MagneticSpring)
        self.spring = spring
        self.table = spring.table if (self.magnetic and spring.model == "exact") else None
        self.travel = float(system.suspension_travel)
        self.y0 = float(system.equilibrium_gap)
        mass = float(system.sprung_mass if self.quarter else system.mass)
        self.load = mass * float(system.g)
        self.stop = system.bump_stop
        self.device = system.device
        self.coil = system.coil
        kinks = [0.0, self.travel] if self.magnetic else []
        if self.stop is not None:
            kinks += [float(self.stop.clearance), self.travel - float(self.stop.clearance)]
        self.kinks = tuple(kinks)

    def force(self, y: np.ndarray) -> np.ndarray:
        """Upward spring force at gap ``y`` [N], end stops included."""
        if self.magnetic:
            eps = 1e-9 * self.travel
            yc = np.clip(y, eps, self.travel - eps)
            if self.table is not None:  # the exact force as the compiled engine reads it (table error < 1e-7)
                f = self.table.force(yc) - self.table.force(self.travel - yc)
            else:
                f = np.asarray(self.spring.force(yc), dtype=float)
        else:
            f = self.load + np.asarray(self.spring.force(self.y0 - y), dtype=float)
        if self.stop is not None:
            clr, kb = float(self.stop.clearance), float(self.stop.stiffness)
            f = f + kb * np.maximum(clr - y, 0.0) - kb * np.maximum(y - (self.travel - clr), 0.0)
        return f

    def exceedance(self, mu, sigma, tyre_force_std) -> dict[str, Any]:
        """Gaussian probabilities of reaching a magnet (``"contact"``), the end stops (``"stops"``) and, on a
        quarter car, of the tyre leaving the road (``"liftoff"``: the dynamic tyre load below minus the static load)
        for a gap ``N(mu, sigma^2)`` [m] and a dynamic tyre load of standard deviation ``tyre_force_std`` [N];
        scalars or arrays alike [-]."""
        out: dict[str, Any] = {}
        L = self.travel
        if self.magnetic or self.stop is not None:
            out["contact"] = ndtr(-mu / sigma) + ndtr(-(L - mu) / sigma)
        if self.stop is not None:
            clr = float(self.stop.clearance)
            out["stops"] = ndtr(-(mu - clr) / sigma) + ndtr(-(L - clr - mu) / sigma)
        if self.quarter:
            with np.errstate(divide="ignore"):
                out["liftoff"] = ndtr(-float(self.system.static_tyre_load) / np.asarray(tyre_force_std, float))
        return out

    def tabulated(self, name: str, y: np.ndarray) -> np.ndarray | None:
        dev = self.device
        if dev is None or getattr(dev, name) is None:
            return None
        return dev.evaluate(name, y)


def _expect(laws: _Laws, fun, mu: float, sigma: float) -> float:
    y, w = _gauss(mu, sigma, laws.kinks)
    return float(np.dot(w, fun(y)))


def _mean_gap(laws: _Laws, sigma: float, guess: float) -> float:
    """The gap ``mu`` with ``E[F_s(mu + sigma xi)] = W`` [m]: Newton steps from ``guess`` on the Gaussian's own
    slope ``dE[F_s]/dmu = E[F_s (y - mu)] / sigma^2``, bracketed by Brent's method when they fail."""
    L = laws.travel
    mu = guess
    for _ in range(12):
        y, w = _gauss(mu, sigma, laws.kinks)
        f = laws.force(y)
        r = float(np.dot(w, f)) - laws.load
        slope = float(np.dot(w, f * (y - mu))) / sigma**2
        if not (math.isfinite(r) and math.isfinite(slope) and slope < 0.0):
            break
        step = -r / slope
        mu += step
        if laws.magnetic and not (0.0 < mu < L):
            break
        if abs(step) <= 1e-13 * L:
            return mu

    def resid(m: float) -> float:
        return _expect(laws, laws.force, m, sigma) - laws.load

    lo, hi = 1e-6 * L, (1 - 1e-6) * L  # the mean gap lies inside the travel (a polynomial spring's force need not
    rl, rh = resid(lo), resid(hi)       # be monotone beyond it: an air spring's quadratic turns over)
    if not (rl > 0.0 > rh):
        raise InputError(f"no mean gap balances the static load {laws.load:.6g} N at gap standard deviation "
                         f"{sigma:.4g} m (the mean spring force runs from {rl + laws.load:.6g} to "
                         f"{rh + laws.load:.6g} N over the travel): the motion is too large for this spring")
    return float(optimize.brentq(resid, lo, hi, xtol=1e-14 * L, rtol=1e-14))


def _friction_damping(laws: _Laws, y: np.ndarray, w: np.ndarray, sigma_v: float) -> float:
    """Equivalent viscous damping of the guide friction at the gap nodes ``y`` (weights ``w``) [N s/m]."""
    dev = laws.device
    if dev is None or dev.friction is None or sigma_v <= 0.0:
        return 0.0
    fc = float(np.dot(w, dev.evaluate("friction", np.clip(y, dev.gap[0], dev.gap[-1]))))
    v, wv = _gauss(0.0, sigma_v, (-dev.v_reg, 0.0, dev.v_reg))  # the regularised sign turns within +- v_reg
    strib = 1.0 + (dev.stiction_ratio - 1.0) * np.exp(-((v / dev.v_stribeck) ** 2))
    return fc * float(np.dot(wv, strib * np.tanh(v / dev.v_reg) * v)) / sigma_v**2


def _solve(system, respond, variances, *, tol: float, max_iter: int) -> EquivalentResult:
    """The fixed point: ``variances(model)`` gives the outputs' variances during the iteration (closed form where
    :func:`~magspring.spectral.response.lyapunov_variances` applies), ``respond(model)`` the final response."""
    laws = _Laws(system)
    base = linearise(system)
    k_tan = float(base.meta["stiffness_N_per_m"])
    gap_out = "suspension_travel" if laws.quarter else "gap"
    var = variances(base)
    sigma = math.sqrt(var[gap_out])
    sigma_v = math.sqrt(var["relative_velocity"])
    mu = laws.y0
    converged = False
    it = 0
    k_eq, c_eq, kt_eq, eddy = k_tan, 0.0, None, None
    model = base
    alpha, last = 1.0, 0.0
    change = math.inf
    for it in range(1, max_iter + 1):  # noqa: B007 - the count is reported
        if not (math.isfinite(sigma) and math.isfinite(sigma_v)):
            raise InputError("the equivalent linear response diverges (infinite gap or velocity variance); give a "
                             "finite band")
        mu = _mean_gap(laws, sigma, mu)
        nodes, wts = _gauss(mu, sigma, laws.kinks)
        k_eq = -float(np.dot(wts, laws.force(nodes) * (nodes - mu))) / sigma**2
        if not (math.isfinite(k_eq) and k_eq > 0.0):
            raise InputError(f"the equivalent stiffness is {k_eq:.6g} N/m at mean gap {mu:.6g} m and standard "
                             f"deviation {sigma:.4g} m: no stable equivalent linear system (the motion is too large "
                             f"for this spring)")
        c_eq = _friction_damping(laws, nodes, wts, sigma_v)
        if laws.device is not None:
            yy = np.clip(nodes, laws.device.gap[0], laws.device.gap[-1])
            kt = laws.tabulated("k_t", yy)
            ce = laws.tabulated("c_eddy", yy)
            kt_eq = math.sqrt(float(np.dot(wts, kt * kt))) if (kt is not None and laws.coil is not None) else None
            eddy = float(np.dot(wts, ce)) if ce is not None else None
        model = linearise(system, stiffness=k_eq, damping=c_eq, gap=mu, coupling=kt_eq, eddy=eddy)
        var = variances(model)
        s_new = math.sqrt(var[gap_out])
        sv_new = math.sqrt(var["relative_velocity"])
        if not (math.isfinite(s_new) and math.isfinite(sv_new)):
            raise InputError("the equivalent linear response diverges (infinite gap or velocity variance); give a "
                             "finite band")
        change = max(abs(s_new - sigma) / max(sigma, 1e-300), abs(sv_new - sigma_v) / max(sigma_v, 1e-300))
        if change < tol:
            converged = True
            sigma, sigma_v = s_new, sv_new
            break
        # a hardening spring's map has a slope in (-1, 0]: it oscillates and, strongly nonlinear, does not settle;
        # once it oscillates, half steps in the variances contract by at most 1/2
        step = s_new - sigma
        if step * last < 0.0:
            alpha = 0.5
        last = step
        sigma = math.sqrt(sigma * sigma + alpha * (s_new * s_new - sigma * sigma))
        sigma_v = math.sqrt(sigma_v * sigma_v + alpha * (sv_new * sv_new - sigma_v * sigma_v))
    model = replace(model, name=model.name.replace("linearised", "equivalent-linearised"))
    resp = respond(model)
    ft = math.sqrt(resp.variance["tyre_force"]) if laws.quarter else math.nan
    exc = {key: float(p) for key, p in laws.exceedance(mu, sigma, ft).items()}
    notes = []
    if not converged:
        notes.append(f"the fixed point did not converge in {max_iter} iterations (last relative change "
                     f"{change:.2g})")
    for key, p in exc.items():
        if p > EXCEEDANCE_LIMIT:
            what = {"contact": "reaching a magnet (contact)", "stops": "reaching the end stops",
                    "liftoff": "the tyre leaving the road"}[key]
            notes.append(f"under the Gaussian assumption the probability of {what} is {p:.3g} (> "
                         f"{EXCEEDANCE_LIMIT:g}): the equivalent linearisation is not valid here; run the time "
                         f"domain (magspring.simulate)")
    for n in notes:
        warnings.warn(n, PhysicsWarning, stacklevel=3)
    return EquivalentResult(model=model, response=resp, mean_gap=mu, static_gap=laws.y0, gap_std=sigma,
                            stiffness=k_eq, tangent_stiffness=k_tan, damping=c_eq, coupling=kt_eq, iterations=it,
                            converged=converged, exceedance=exc, warnings=tuple(notes))


def equivalent_linearisation(system, road: str | None = None, *, speed: float, gd0: float | None = None,
                             waviness: float = 2.0, band: tuple[float, float] | None = None, tol: float = 1e-10,
                             max_iter: int = 200, resolution: float | None = None) -> EquivalentResult:
    """Equivalent linearisation of a quarter car (or a 1-DOF model on a rigid base) on an ISO 8608 road at constant
    speed (module docstring).

    Parameters
    ----------
    system : QuarterCar or PhysicalModel
        [-].
    road : str, optional
        ISO 8608 class 'A'..'H' [-]; or give ``gd0``.
    speed : float
        Constant speed [m/s].
    gd0 : float, optional
        Level ``G_d(n0)`` [m^3].
    waviness : float, optional
        Waviness w [-].
    band : (float, float), optional
        Road band [cycle/m] (default unbounded; a 1-DOF model on a rigid base needs one).
    tol : float, optional
        Relative change of the gap's and velocity's standard deviations that ends the iteration [-].
    max_iter : int, optional
        Iteration limit [-].
    resolution : float, optional
        Step in ``ln f`` of the response's frequency grid [-] (:func:`~magspring.spectral.response.frequency_grid`;
        a coarser one, e.g. 0.02, for screening many designs).

    Returns
    -------
    EquivalentResult

    Raises
    ------
    InputError
        If the system has no equivalent linearisation here (not a physical model; a motion too large for the spring).
    """
    def respond(model: LinearModel) -> SpectralResponse:
        return road_response(model, road, speed=speed, gd0=gd0, waviness=waviness, band=band,
                             resolution=resolution)

    closed = None
    if band is None and abs(float(waviness) - 2.0) < 1e-12:
        from magspring.spectral.response import _road_level

        v = float(speed)
        closed = 4.0 * math.pi**2 * _road_level(road, gd0)[0] * 0.1**2 * v  # white road velocity, one-sided

    def variances(model: LinearModel) -> dict[str, float]:
        out = lyapunov_variances(model, velocity_psd=closed) if closed is not None else None
        if out is not None:
            return out
        # over a band: the iteration's quadrature on a grid of step 0.02 in ln f (Simpson's error there is below
        # 1e-6 for the damping of a car); the final response on the fine grid
        return road_response(model, road, speed=speed, gd0=gd0, waviness=waviness, band=band,
                             resolution=_ITERATION_RESOLUTION if resolution is None else resolution).variance

    return _solve(system, respond, variances, tol=tol, max_iter=int(max_iter))


def equivalent_white_noise(system, *, psd: float, band: tuple[float, float] | None = None, tol: float = 1e-10,
                           max_iter: int = 200) -> EquivalentResult:
    """Equivalent linearisation of a 1-DOF model under a white base acceleration of one-sided PSD ``G_a`` (module
    docstring; the classic case of Roberts & Spanos ch. 5).

    Parameters
    ----------
    system : PhysicalModel
        [-].
    psd : float
        One-sided PSD of the base acceleration [(m/s^2)^2/Hz].
    band : (float, float), optional
        Band of the noise [Hz] (default unbounded).
    tol : float, optional
        Relative tolerance of the fixed point [-].
    max_iter : int, optional
        Iteration limit [-].

    Returns
    -------
    EquivalentResult
    """
    def respond(model: LinearModel) -> SpectralResponse:
        return white_noise_response(model, psd=psd, band=band)

    def variances(model: LinearModel) -> dict[str, float]:
        out = lyapunov_variances(model, acceleration_psd=psd) if band is None else None
        return out if out is not None else respond(model).variance

    return _solve(system, respond, variances, tol=tol, max_iter=int(max_iter))
