"""Roads at speed: a profile as base motion under a tyre at a constant speed or along a speed profile.

:meth:`magspring.excitation.profile.RoadProfile.at_speed` (documented there) is implemented here: the profile is
detrended, looped if the drive needs more road, enveloped and low-passed in distance, and one cubic spline in
distance gives the base displacement [m], velocity [m/s] and acceleration [m/s^2] on a uniform time grid. A
:class:`SpeedProfile` gives a speed that varies along the road (distance basis) or in time (time basis).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from magspring._validate import check_choice, check_positive, check_real
from magspring.errors import InputError
from magspring.excitation.profile import RoadProfile, _finite_1d
from magspring.excitation.signals import SampledSignal
from magspring.units import UNITS

__all__ = ["SpeedProfile"]

_SPEED_UNITS = UNITS["speed"]


def _distance_spline(profile: RoadProfile, detrend: str, copies: int, envelope: str | None,
                     contact_length: float, lam: float) -> dict[str, Any]:
    """The detrended, looped (``copies``), enveloped and low-passed profile and its cubic spline in distance.

    Memoised per profile (outside the dataclass fields; the arrays are read-only) so that a sweep over
    speeds builds it once. Returns a dict with ``xs`` [m], ``spline``, ``d1``, ``d2`` (the spline and its
    derivatives in distance) and ``meta`` (the repeat, envelope and low-pass records)."""
    from scipy.interpolate import CubicSpline

    dx = profile.dx
    k_env = max(1, math.floor(contact_length / dx + 0.5)) if envelope == "moving_average" else 0
    key = (detrend, copies, envelope, contact_length if envelope else None, lam)
    memo: dict = profile.__dict__.setdefault("_distance_memo", {})
    if key in memo:
        return memo[key]
    prof = profile.detrend(detrend)
    x0 = prof.start
    z = np.array(prof.elevation, dtype=float)
    meta: dict[str, Any] = {}
    if copies > 1:
        chord = z[0] + (z[-1] - z[0]) * (prof.distance - x0) / profile.length
        zc = z - chord
        z = np.concatenate([zc] + [zc[1:]] * (copies - 1))
        meta["repeat"] = {"copies": copies, "joint": "end-to-start chord removed; elevation continuous"}
    else:
        meta["repeat"] = None
    xs = x0 + dx * np.arange(z.size)
    # ---- filters in distance -----------------------------------------------------------------------------
    if envelope == "moving_average":
        from scipy.ndimage import uniform_filter1d

        if k_env > 1:
            z = uniform_filter1d(z, size=k_env, mode="nearest")
        meta["envelope"] = {"filter": "moving_average", "contact_length_m": contact_length, "samples": k_env,
                            "effective_length_m": k_env * dx}
    else:
        meta["envelope"] = None
    nyq = 0.5 / dx
    nc = 1.0 / lam
    if nc < nyq * (1 - 1e-9):
        from scipy.signal import butter, sosfiltfilt

        if z.size <= 30:
            raise InputError(f"road {profile.name!r} has too few points ({z.size}) for the low-pass filter")
        sos = butter(4, nc / nyq, btype="low", output="sos")
        z = sosfiltfilt(sos, z)
        meta["lowpass"] = {"type": "butterworth order 4, zero-phase (sosfiltfilt)", "cutoff_cycle_per_m": nc}
    else:
        meta["lowpass"] = None
    spl = CubicSpline(xs, z)
    xs.setflags(write=False)
    out = {"xs": xs, "spline": spl, "d1": spl.derivative(1), "d2": spl.derivative(2), "meta": meta,
           "samples": {}}
    if len(memo) >= 4:  # a few recipes per profile at most (each holds the looped profile and its spline)
        memo.pop(next(iter(memo)))
    memo[key] = out
    return out


def _uniform_samples(dist: dict[str, Any], h: float, nt: int) -> tuple[np.ndarray, ...]:
    """Positions ``x0 + k h`` (k < nt, clamped to the profile's end) and the spline's z, z', z'' there.

    The evaluation is kept per step ``h`` in the memo entry ``dist`` of :meth:`_distance_spline` and extended
    when a longer drive asks for more samples; callers get copies (the memo stays intact)."""
    got = dist["samples"].get(h)
    if got is None or got[0].size < nt:
        xs = dist["xs"]
        x = np.minimum(xs[0] + h * np.arange(nt), xs[-1])
        got = (x, dist["spline"](x), dist["d1"](x), dist["d2"](x))
        dist["samples"][h] = got
    return tuple(a[:nt].copy() for a in got)


def _at_speed(profile: RoadProfile, speed: float | SpeedProfile, *, unit: str, shortest_wavelength: float | None,
              points_per_wavelength: int, envelope: str | None, contact_length: float, detrend: str,
              duration: float | None, repeat: bool, name: str | None) -> SampledSignal:
    """The drive of :meth:`RoadProfile.at_speed` (parameters, units and result documented there)."""
    profile.require_uniform("at_speed")
    dx = profile.dx
    ppw = points_per_wavelength
    if isinstance(ppw, bool) or not isinstance(ppw, (int, np.integer)) or ppw < 4:
        raise InputError(f"points_per_wavelength must be an integer >= 4, got {ppw!r}; e.g. 8")
    lam = max(2.0 * dx, 0.25) if shortest_wavelength is None else check_positive(
        "shortest_wavelength", shortest_wavelength, "[m]")
    if lam < 2.0 * dx * (1 - 1e-9):
        raise InputError(
            f"shortest_wavelength {lam:g} m is below what the profile resolves (2 dx = {2 * dx:g} m); "
            f"give shortest_wavelength >= {2 * dx:g} m or a finer profile"
        )
    if envelope is not None:
        check_choice("envelope", envelope, ("moving_average",))
    cl = check_positive("contact_length", contact_length, "[m]")
    if duration is not None:
        duration = check_positive("duration", duration, "[s]")
    sp = speed if isinstance(speed, SpeedProfile) else None
    if sp is None:
        if isinstance(unit, str) and unit.strip().lower() in _SPEED_UNITS:
            factor = _SPEED_UNITS[unit.strip().lower()]
        else:
            raise InputError(f"unknown speed unit {unit!r}; valid units: {', '.join(_SPEED_UNITS)}")
        v_in = check_real("speed", speed, f"[{unit}]")
        if v_in <= 0:
            raise InputError(
                f"speed must be > 0 {unit} (forward driving), got {v_in:g}; a road is driven forwards only — "
                f"for a stop use a time-based SpeedProfile"
            )
        v_const = v_in * factor
    h = lam / ppw

    x0 = profile.start
    meta: dict[str, Any] = {
        "road": profile.name,
        "road_source": profile.source,
        "road_length_m": profile.length,
        "road_dx_m": dx,
        **({"road_seed": profile.meta["seed"]} if isinstance(profile.meta.get("seed"), int) else {}),
        "shortest_wavelength_m": lam,
        "points_per_wavelength": int(ppw),
        "spatial_step_m": h,
        "detrend": detrend,
    }
    # ---- how far we drive --------------------------------------------------------------------------------
    if sp is None:
        v_max = v_const
        dist_needed = v_const * duration if duration is not None else profile.length
    else:
        v_max = sp.max_speed
        if sp.basis == "distance":
            dist_needed = sp.distance_for(duration) if duration is not None else profile.length
        else:
            t_end = duration if duration is not None else sp.span
            dist_needed = sp.distance_at_time(t_end)
    if dist_needed > profile.length * (1 + 1e-9):
        if not repeat:
            what = f"{duration:g} s" if duration is not None else "the speed profile's time span"
            raise InputError(
                f"road {profile.name!r} is {profile.length:g} m long but {what} at the given speed needs "
                f"{dist_needed:.6g} m; shorten duration, or pass repeat=True to loop the profile"
            )
        copies = math.ceil(dist_needed / profile.length - 1e-12)
    else:
        copies = 1
    dist = _distance_spline(profile, detrend, copies, envelope, cl, lam)
    meta.update(copy.deepcopy(dist["meta"]))  # the signal's own records (the memo's stay intact)
    xs, spl, d1, d2 = dist["xs"], dist["spline"], dist["d1"], dist["d2"]
    # ---- time grid -------------------------------------------------------------------------------------------
    dt = h / v_max

    def n_samples(t_total: float) -> int:
        # a requested duration is covered (rounded up: the end point is included even when duration/dt is not
        # a whole number); without one, the drive stops at the last sample on the road
        if duration is not None:
            return math.ceil(t_total / dt - 1e-9) + 1
        return math.floor(t_total / dt + 1e-9) + 1

    if sp is None:
        t_total = dist_needed / v_const
        nt = n_samples(t_total)
        if nt < 2:
            raise InputError(f"the drive is shorter than one sample ({t_total:g} s); lengthen duration")
        t = dt * np.arange(nt)
        v = np.full(nt, v_const)
        dvdt = np.zeros(nt)
        meta["speed_m_per_s"] = v_const
        meta["speed_profile"] = None
    else:
        t_total = (sp.time_for_distance(dist_needed) if sp.basis == "distance"
                   else (duration if duration is not None else sp.span))
        nt = n_samples(t_total)
        if nt < 2:
            raise InputError(f"the drive is shorter than one sample ({t_total:g} s); lengthen duration")
        t = dt * np.arange(nt)
        s, v, dvdt = sp.kinematics(t)
        x = x0 + s
        meta["speed_m_per_s"] = {"min": float(v.min()), "max": float(v.max()), "mean": float(v.mean())}
        meta["speed_profile"] = {"basis": sp.basis, "interpolation": "piecewise linear, end value held"}
    if sp is None:
        # at constant speed the samples sit at x0 + k h whatever the speed: the profile and its distance
        # derivatives there are evaluated once per profile and step and shared by every speed
        x, zt, z1, z2 = _uniform_samples(dist, h, nt)
    else:
        x = np.minimum(x, xs[-1])
        zt = spl(x)
        z1 = d1(x)
        z2 = d2(x)
    vel = v * z1
    acc = v * v * z2 + dvdt * z1
    meta["sample_rate_Hz"] = 1.0 / dt
    meta["sample_rate_rule"] = (
        f"fs = points_per_wavelength * V_max / shortest_wavelength = {ppw} * {v_max:.6g} / {lam:.6g}"
    )
    meta["derivatives"] = ("cubic spline of the filtered profile in distance; dz/dt = V z', "
                           "d2z/dt2 = V^2 z'' + V' z'")
    meta["distance_driven_m"] = float(x[-1] - x0)
    label = name or (f"{profile.name} at {v_const * 3.6:.4g} km/h" if sp is None else f"{profile.name} (speed profile)")
    return SampledSignal(dt=dt, displacement=zt, velocity=vel, acceleration=acc, name=label, meta=meta)


@dataclass(frozen=True, kw_only=True)
class SpeedProfile:
    """Vehicle speed as a piecewise-linear function of distance along the road or of time.

    Parameters
    ----------
    at : array_like
        Breakpoints, strictly increasing: distances from the profile start [m] (``basis='distance'``) or times
        [s] (``basis='time'``), starting at 0.
    speed : array_like
        Speed at each breakpoint, in ``unit``; >= 0 and not all zero for ``basis='time'``, > 0 everywhere for
        ``basis='distance'`` (a distance-based profile cannot stop) [``unit``]. Beyond the last breakpoint the
        last speed is held.
    basis : {'distance', 'time'}
        What ``at`` measures [-].
    unit : str, optional
        Speed unit [-] ('m/s', 'km/h', 'mph').
    """

    at: np.ndarray
    speed: np.ndarray
    basis: str = "distance"
    unit: str = "m/s"

    def __post_init__(self) -> None:
        check_choice("basis", self.basis, ("distance", "time"))
        if not isinstance(self.unit, str) or self.unit.strip().lower() not in _SPEED_UNITS:
            raise InputError(f"unknown speed unit {self.unit!r}; valid units: {', '.join(_SPEED_UNITS)}")
        a = _finite_1d("at", self.at, "[m or s]")
        s = _finite_1d("speed", self.speed, f"[{self.unit}]") * _SPEED_UNITS[self.unit.strip().lower()]
        if a.size != s.size or a.size < 1:
            raise InputError(f"at and speed need the same number (>= 1) of entries, got {a.size} and {s.size}")
        if a[0] != 0.0:
            raise InputError(f"the speed profile must start at 0, got at[0] = {a[0]!r}")
        if np.any(np.diff(a) <= 0):
            raise InputError("speed-profile breakpoints 'at' must be strictly increasing (no duplicates)")
        if np.any(s < 0):
            i = int(np.flatnonzero(s < 0)[0])
            raise InputError(
                f"speed must be >= 0, got {self.speed[i]!r} {self.unit} at breakpoint {i}; reversing is not "
                f"supported"
            )
        if self.basis == "distance" and np.any(s <= 0):
            raise InputError(
                "a distance-based speed profile must have speed > 0 everywhere (the car would never reach the "
                "next point); use basis='time' for stops"
            )
        if not np.any(s > 0):
            raise InputError("the speed profile is zero everywhere; the car never moves")
        a.setflags(write=False)
        s.setflags(write=False)
        object.__setattr__(self, "at", a)
        object.__setattr__(self, "speed", s)  # stored in m/s

    @property
    def max_speed(self) -> float:
        """Largest speed [m/s]."""
        return float(self.speed.max())

    @property
    def span(self) -> float:
        """Last breakpoint [m or s] (for a time basis with one breakpoint: refuse)."""
        if self.at.size < 2:
            raise InputError("a time-based speed profile with one breakpoint has no span; give duration")
        return float(self.at[-1])

    # distance basis: t(x) = Int dx / v(x), exact for v linear in x between breakpoints
    def _t_of_x_nodes(self, x_end: float) -> tuple[np.ndarray, np.ndarray]:
        xb = self.at[self.at < x_end]
        xn = np.append(xb, x_end)
        vn = np.interp(xn, self.at, self.speed)
        dxn = np.diff(xn)
        v0, v1 = vn[:-1], vn[1:]
        with np.errstate(divide="ignore", invalid="ignore"):
            dtn = np.where(np.abs(v1 - v0) > 1e-12 * v0, dxn * np.log(v1 / v0) / (v1 - v0), dxn / v0)
        return xn, np.concatenate([[0.0], np.cumsum(dtn)])

    def time_for_distance(self, x: float) -> float:
        """Time [s] to drive distance ``x`` [m] (distance basis).

        Parameters
        ----------
        x : float
            Distance from the start [m].
        """
        _, tn = self._t_of_x_nodes(x)
        return float(tn[-1])

    def distance_for(self, duration: float) -> float:
        """Distance [m] driven in ``duration`` [s] (distance basis).

        Parameters
        ----------
        duration : float
            Driving time from the start [s].
        """
        # invert by bisection on the monotonic t(x)
        lo, hi = 0.0, max(1.0, self.max_speed * duration * 2)
        while self.time_for_distance(hi) < duration:
            hi *= 2
        for _ in range(100):
            mid = 0.5 * (lo + hi)
            if self.time_for_distance(mid) < duration:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)

    def distance_at_time(self, t: float) -> float:
        """Distance [m] driven by time ``t`` [s] (time basis).

        Parameters
        ----------
        t : float
            Time from the start [s].
        """
        s, _, _ = self.kinematics(np.array([0.0, float(t)]))
        return float(s[-1])

    def kinematics(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Distance s(t) [m], speed v(t) [m/s] and dv/dt [m/s^2] at times ``t`` [s] (from 0).

        Parameters
        ----------
        t : array_like
            Times from the start [s].

        Returns
        -------
        (numpy.ndarray, numpy.ndarray, numpy.ndarray)
            Distance [m], speed [m/s] and acceleration [m/s^2] at ``t``.
        """

        t = np.asarray(t, dtype=float)
        if self.basis == "time":
            tb, vb = self.at, self.speed
            if tb.size == 1:
                return vb[0] * t, np.full_like(t, vb[0]), np.zeros_like(t)
            slope = np.diff(vb) / np.diff(tb)
            sb = np.concatenate([[0.0], np.cumsum(0.5 * (vb[1:] + vb[:-1]) * np.diff(tb))])
            i = np.clip(np.searchsorted(tb, t, side="right") - 1, 0, tb.size - 1)
            tau = t - tb[i]
            acc = np.where(i < tb.size - 1, np.append(slope, 0.0)[i], 0.0)
            v = vb[i] + acc * tau
            s = sb[i] + vb[i] * tau + 0.5 * acc * tau * tau
            return s, v, acc
        # distance basis: tabulate t(x) finely and invert
        x_end = self.distance_for(float(t[-1])) if t.size else 0.0
        nx = max(1000, int(4 * t.size))
        xg = np.linspace(0.0, x_end, nx)
        xn_all = np.union1d(xg, self.at[self.at < x_end])
        _xn, _tn = self._t_of_x_nodes(x_end)
        # cumulative time on the fine grid: piecewise integral, exact within each linear-speed piece
        vg = np.interp(xn_all, self.at, self.speed)
        dxg = np.diff(xn_all)
        v0, v1 = vg[:-1], vg[1:]
        with np.errstate(divide="ignore", invalid="ignore"):
            dtg = np.where(np.abs(v1 - v0) > 1e-12 * v0, dxg * np.log(v1 / v0) / (v1 - v0), dxg / v0)
        tg = np.concatenate([[0.0], np.cumsum(dtg)])
        s = np.interp(t, tg, xn_all)
        v = np.interp(s, self.at, self.speed)
        dvdx = np.zeros_like(s)
        if self.at.size > 1:
            slope = np.diff(self.speed) / np.diff(self.at)
            i = np.searchsorted(self.at, s, side="right") - 1
            inside = (i >= 0) & (i < self.at.size - 1)
            dvdx[inside] = slope[i[inside]]
        return s, v, v * dvdx
