"""Road profiles: ISO 8608 classes and synthesis, profile -> base motion at a vehicle speed, feature-hit frequency.

A road is a longitudinal **profile**: elevation z [m] against distance x [m] along one wheel track
(:class:`RoadProfile`). It becomes a simulation input through :meth:`RoadProfile.at_speed`, which returns a
:class:`magspring.excitation.signals.SampledSignal` of the base (tyre contact) displacement [m], velocity [m/s] and
acceleration [m/s^2] on one uniform time grid.

PSD conventions
---------------
* Spatial: ISO 8608:2016 one-sided displacement PSD ``Gd(n)`` [m^3] per cycle/m of spatial frequency n
  [cycle/m], with mean square ``Int_0^inf Gd(n) dn`` [m^2]. ISO 8608 fits
  ``Gd(n) = Gd(n0) (n / n0)^-w`` with ``n0 = 0.1 cycle/m`` and waviness ``w`` (2 for the classification).
* Temporal (everything else in magspring): one-sided per Hz. At a constant speed V [m/s], ``f = V n`` and
  ``G(f) = Gd(n) / V``.

ISO 8608 classes
----------------
ISO 8608's classification table gives, for classes A-H, the lower and upper limits of
``Gd(n0)`` and their geometric mean. :data:`ISO8608_CLASSES` holds all three. **Synthesis uses the geometric
mean** (the class's representative value, as the standard lists it); **classification uses the limits**
(a road is in class C if ``128e-6 <= Gd(n0) < 512e-6 m^3``). Each class spans a factor of 4 in Gd(n0), i.e. a
factor of 2 in RMS elevation.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magspring._validate import check_choice, check_nonnegative, check_positive, check_real, rng_from_seed
from magspring.errors import InputError
from magspring.excitation.signals import SampledSignal
from magspring.units import UNITS

__all__ = [
    "ISO8608_BAND",
    "ISO8608_CLASSES",
    "N0",
    "Iso8608Class",
    "Iso8608Estimate",
    "RoadProfile",
    "SpeedProfile",
    "estimate_iso8608",
    "feature_density",
    "feature_hit_frequency",
    "iso8608_class",
    "iso8608_gd",
    "iso8608_gd0",
    "iso8608_profile",
    "profile_psd",
]

N0: float = 0.1
"""ISO 8608 reference spatial frequency n0 [cycle/m]."""

ISO8608_BAND: tuple[float, float] = (0.011, 2.83)
"""ISO 8608 spatial-frequency range used for classification [cycle/m] (wavelengths 91 m to 0.35 m)."""

_SPEED_UNITS = UNITS["speed"]


@dataclass(frozen=True)
class Iso8608Class:
    """One ISO 8608 roughness class.

    Parameters
    ----------
    letter : str
        Class letter A-H [-].
    gd0_lower : float
        Lower limit of Gd(n0) [m^3] (0 for class A).
    gd0_mean : float
        Geometric mean of the limits [m^3] (the value used for synthesis).
    gd0_upper : float
        Upper limit of Gd(n0) [m^3] (inf for class H).
    """

    letter: str
    gd0_lower: float
    gd0_mean: float
    gd0_upper: float


def _build_classes() -> dict[str, Iso8608Class]:
    out = {}
    for i, letter in enumerate("ABCDEFGH"):
        mean = 16e-6 * 4.0**i
        lower = 0.0 if i == 0 else mean / 2.0
        upper = math.inf if letter == "H" else mean * 2.0
        out[letter] = Iso8608Class(letter, lower, mean, upper)
    return out


ISO8608_CLASSES: dict[str, Iso8608Class] = _build_classes()
"""ISO 8608 classes A-H: Gd(n0) limits and geometric means [m^3] (A: <32e-6, mean 16e-6; each next class x4)."""


def iso8608_gd0(road_class: str) -> float:
    """Geometric-mean level Gd(n0) [m^3] of an ISO 8608 class (the standard's classification table).

    Parameters
    ----------
    road_class : str
        Class letter 'A'..'H' [-] (case-insensitive).

    Returns
    -------
    float
        Gd(n0) [m^3], e.g. 256e-6 for class C.
    """
    if not isinstance(road_class, str) or road_class.strip().upper() not in ISO8608_CLASSES:
        raise InputError(
            f"road_class must be one of the ISO 8608 letters A-H, got {road_class!r}; e.g. road_class='C'"
        )
    return ISO8608_CLASSES[road_class.strip().upper()].gd0_mean


def iso8608_class(gd0: float) -> str:
    """ISO 8608 class letter whose limits contain ``gd0`` (lower limit inclusive, upper exclusive).

    Parameters
    ----------
    gd0 : float
        Displacement PSD level Gd(n0) at n0 = 0.1 cycle/m [m^3], > 0.

    Returns
    -------
    str
        'A'..'H'.
    """
    g = check_positive("gd0", gd0, "[m^3]")
    for c in ISO8608_CLASSES.values():
        if c.gd0_lower <= g < c.gd0_upper:
            return c.letter
    raise AssertionError("unreachable")  # pragma: no cover


def iso8608_gd(n: Any, gd0: float, waviness: float = 2.0) -> np.ndarray:
    """ISO 8608 displacement PSD ``Gd(n) = Gd(n0) (n/n0)^-w`` (one-sided, per cycle/m).

    Parameters
    ----------
    n : array_like
        Spatial frequency [cycle/m], > 0.
    gd0 : float
        Level Gd(n0) [m^3].
    waviness : float, optional
        Waviness w [-] (ISO 8608 classification: 2).

    Returns
    -------
    numpy.ndarray
        Gd(n) [m^3].
    """
    g = check_positive("gd0", gd0, "[m^3]")
    w = check_positive("waviness", waviness, "[-]")
    n = np.asarray(n, dtype=float)
    if np.any(~np.isfinite(n)) or np.any(n <= 0):
        raise InputError("n must be finite spatial frequencies > 0 [cycle/m]")
    return g * (n / N0) ** (-w)


# --------------------------------------------------------------------------------------------------------------
# profile container
# --------------------------------------------------------------------------------------------------------------


def _finite_1d(name: str, value: Any, unit: str) -> np.ndarray:
    if isinstance(value, (str, bytes)) or value is None:
        raise InputError(f"{name} must be an array of numbers {unit}, got {value!r}")
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be an array of numbers {unit}, got {type(value).__name__}") from None
    if arr.ndim != 1:
        raise InputError(f"{name} must be a 1-D array {unit}, got shape {arr.shape}")
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        i = int(bad[0])
        raise InputError(
            f"{name} has {bad.size} non-finite value(s) (first: {arr[i]} at index {i}); remove or fill them "
            f"explicitly (magspring never drops samples silently)"
        )
    return arr


@dataclass(frozen=True, kw_only=True)
class RoadProfile:
    """A longitudinal road profile: elevation against distance along one wheel track.

    Parameters
    ----------
    distance : array_like
        Stations x [m], strictly increasing (no duplicates), at least 2 points. Sampling may be irregular;
        functions that need a uniform grid (IRI, PSD, :meth:`at_speed`) refuse irregular profiles and name
        :meth:`resample` as the fix.
    elevation : array_like
        Elevation z [m] at each station, finite.
    name : str, optional
        Label [-].
    source : str, optional
        Where the data come from (file, synthesis recipe, licence) [-].
    meta : dict, optional
        Interpretation choices (seed, class, units read, offsets removed...), carried into signals [-].
    """

    distance: np.ndarray
    elevation: np.ndarray
    name: str = "road"
    source: str = ""
    meta: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        x = _finite_1d("distance", self.distance, "[m]")
        z = _finite_1d("elevation", self.elevation, "[m]")
        if x.size != z.size:
            raise InputError(
                f"distance and elevation have different lengths ({x.size} and {z.size}); give one elevation "
                f"per station"
            )
        if x.size < 2:
            raise InputError(f"a road profile needs at least 2 points, got {x.size}")
        d = np.diff(x)
        bad = np.flatnonzero(d <= 0)
        if bad.size:
            i = int(bad[0])
            what = "duplicated" if d[i] == 0 else "decreasing (non-monotonic)"
            raise InputError(
                f"distance must be strictly increasing, but station {x[i + 1]:g} m at index {i + 1} is {what} "
                f"after {x[i]:g} m ({bad.size} such place(s)); sort the data and remove duplicate stations"
            )
        x.setflags(write=False)
        z.setflags(write=False)
        object.__setattr__(self, "distance", x)
        object.__setattr__(self, "elevation", z)
        object.__setattr__(self, "meta", dict(self.meta))

    def __getstate__(self) -> dict[str, Any]:
        """Pickle the fields only, not the memo of :meth:`at_speed` (it is rebuilt on demand)."""
        return {k: v for k, v in self.__dict__.items() if not k.startswith("_")}

    # ---- basic properties -----------------------------------------------------------------------------------
    @property
    def n(self) -> int:
        """Number of points [-]."""
        return int(self.distance.size)

    @property
    def start(self) -> float:
        """First station [m]."""
        return float(self.distance[0])

    @property
    def end(self) -> float:
        """Last station [m]."""
        return float(self.distance[-1])

    @property
    def length(self) -> float:
        """Profile length, last minus first station [m]."""
        return self.end - self.start

    def is_uniform(self, rtol: float = 1e-3) -> bool:
        """True if every station interval is within ``rtol`` [-] of the mean interval.

        Parameters
        ----------
        rtol : float, optional
            Relative tolerance on each interval [-] (default 1e-3).
        """
        d = np.diff(self.distance)
        m = self.length / (self.n - 1)
        return bool(np.max(np.abs(d - m)) <= rtol * m)

    @property
    def dx(self) -> float:
        """Uniform sample interval [m]; raises :class:`InputError` for irregular sampling."""
        self.require_uniform()
        return self.length / (self.n - 1)

    def require_uniform(self, what: str = "this operation") -> None:
        """Raise an :class:`InputError` naming the fix if the sampling is irregular (see :meth:`is_uniform`).

        Parameters
        ----------
        what : str, optional
            What needs the uniform sampling, for the message [-].
        """
        if not self.is_uniform():
            d = np.diff(self.distance)
            raise InputError(
                f"{what} needs uniformly sampled stations, but road {self.name!r} has intervals from "
                f"{d.min():.6g} to {d.max():.6g} m; call profile.resample(dx) first (e.g. dx=0.25 m), or read it "
                f"with read_profile(..., resample=dx) (CLI: --resample 0.25m)"
            )

    # ---- transformations ------------------------------------------------------------------------------------
    def _replace(self, x: np.ndarray, z: np.ndarray, **meta: Any) -> RoadProfile:
        m = dict(self.meta)
        m.update(meta)
        return RoadProfile(distance=x, elevation=z, name=self.name, source=self.source, meta=m)

    def resample(self, dx: float, *, method: str = "linear") -> RoadProfile:
        """Resample onto a uniform grid from the first station with interval ``dx``.

        Parameters
        ----------
        dx : float
            New sample interval [m], > 0.
        method : {'linear', 'cubic'}, optional
            Linear interpolation (``numpy.interp``) or a not-a-knot cubic spline (scipy ``CubicSpline``) [-].
            Downsampling applies no anti-alias filter: low-pass first (e.g. ``at_speed``'s filter) if the data
            hold wavelengths shorter than ``2 dx``.

        Returns
        -------
        RoadProfile
            The last station is the largest ``start + k dx`` not beyond the old end.
        """
        h = check_positive("dx", dx, "[m]")
        check_choice("method", method, ("linear", "cubic"))
        k = math.floor(self.length / h + 1e-9)
        if k < 1:
            raise InputError(f"dx = {h:g} m is longer than the profile ({self.length:g} m); choose a smaller dx")
        xn = self.start + h * np.arange(k + 1)
        if method == "linear":
            zn = np.interp(xn, self.distance, self.elevation)
        else:
            from scipy.interpolate import CubicSpline

            if self.n < 4:
                raise InputError("cubic resampling needs at least 4 points; use method='linear'")
            zn = CubicSpline(self.distance, self.elevation)(xn)
        return self._replace(xn, zn, resampled={"dx_m": h, "method": method, "from_n": self.n})

    def detrend(self, kind: str = "linear") -> RoadProfile:
        """Remove the mean (``'mean'``) or the least-squares line (``'linear'``, i.e. the grade) [m].

        Parameters
        ----------
        kind : {'linear', 'mean', 'none'}
            What to remove [-].

        Returns
        -------
        RoadProfile
        """
        check_choice("kind", kind, ("linear", "mean", "none"))
        z = self.elevation
        if kind == "mean":
            z = z - z.mean()
        elif kind == "linear":
            x = self.distance - self.distance.mean()
            slope = float(np.dot(x, z - z.mean()) / np.dot(x, x))
            z = z - z.mean() - slope * x
        return self._replace(self.distance.copy(), np.array(z, dtype=float), detrended=kind)

    def rebase(self) -> RoadProfile:
        """Shift stations so the profile starts at 0 m (the original start is kept in ``meta['station_offset_m']``)."""
        return self._replace(self.distance - self.start, self.elevation.copy(), station_offset_m=self.start)

    def segment(self, start: float, end: float) -> RoadProfile:
        """The part of the profile with ``start <= x <= end`` [m] (both ends inclusive, no interpolation).

        Parameters
        ----------
        start, end : float
            Segment limits [m] in the profile's stations.

        Returns
        -------
        RoadProfile
        """
        a = check_real("start", start, "[m]")
        b = check_real("end", end, "[m]")
        if not b > a:
            raise InputError(f"segment end ({b:g} m) must be greater than start ({a:g} m)")
        tol = 1e-9 * max(1.0, abs(self.end))
        m = (self.distance >= a - tol) & (self.distance <= b + tol)
        if np.count_nonzero(m) < 2:
            raise InputError(
                f"segment [{a:g}, {b:g}] m holds fewer than 2 stations of road {self.name!r} "
                f"({self.start:g}-{self.end:g} m); choose limits inside the profile"
            )
        return self._replace(self.distance[m].copy(), self.elevation[m].copy(), segment_m=(a, b))

    # ---- road at speed ----------------------------------------------------------------------------------------
    def _distance_spline(self, detrend: str, copies: int, envelope: str | None, contact_length: float,
                         lam: float) -> dict[str, Any]:
        """The detrended, looped (``copies``), enveloped and low-passed profile and its cubic spline in distance.

        Memoised per profile (outside the dataclass fields; the arrays are read-only) so that a sweep over
        speeds builds it once. Returns a dict with ``xs`` [m], ``spline``, ``d1``, ``d2`` (the spline and its
        derivatives in distance) and ``meta`` (the repeat, envelope and low-pass records)."""
        from scipy.interpolate import CubicSpline

        dx = self.dx
        k_env = max(1, math.floor(contact_length / dx + 0.5)) if envelope == "moving_average" else 0
        key = (detrend, copies, envelope, contact_length if envelope else None, lam)
        memo: dict = self.__dict__.setdefault("_distance_memo", {})
        if key in memo:
            return memo[key]
        prof = self.detrend(detrend)
        x0 = prof.start
        z = np.array(prof.elevation, dtype=float)
        meta: dict[str, Any] = {}
        if copies > 1:
            chord = z[0] + (z[-1] - z[0]) * (prof.distance - x0) / self.length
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
                raise InputError(f"road {self.name!r} has too few points ({z.size}) for the low-pass filter")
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

    @staticmethod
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

    def at_speed(
        self,
        speed: float | SpeedProfile,
        *,
        unit: str = "m/s",
        shortest_wavelength: float | None = None,
        points_per_wavelength: int = 8,
        envelope: str | None = None,
        contact_length: float = 0.25,
        detrend: str = "linear",
        duration: float | None = None,
        repeat: bool = False,
        name: str | None = None,
    ) -> SampledSignal:
        """The profile as base motion under a tyre travelling at ``speed``: displacement, velocity, acceleration.

        Parameters
        ----------
        speed : float or SpeedProfile
            Constant forward speed V (> 0) in ``unit``, or a :class:`SpeedProfile` (speed against distance along
            the road or against time, piecewise linear) [``unit``].
        unit : str, optional
            Unit of a constant ``speed`` [-]: 'm/s', 'km/h', 'mph' (see :data:`magspring.units.UNITS`).
        shortest_wavelength : float, optional
            Shortest wavelength kept, lambda_min [m]. Default ``max(2 dx, 0.25 m)``: the profile cannot resolve
            less than ``2 dx``, and a tyre envelops features shorter than its ~0.25 m contact patch.
            Wavelengths below lambda_min are removed by a zero-phase 4th-order Butterworth low-pass in distance
            (cut-off ``1/lambda_min`` cycle/m, -6 dB after the forward-backward pass) when lambda_min > 2 dx.
        points_per_wavelength : int, optional
            Samples per lambda_min [-] (>= 4, default 8): spatial step ``h = lambda_min / points_per_wavelength``,
            time step ``dt = h / V_max``, i.e. sample rate ``fs = points_per_wavelength V_max / lambda_min`` [Hz].
        envelope : {None, 'moving_average'}, optional
            Tyre envelope filter: a centred moving average over ``contact_length``, the same simple
            enveloping model as the IRI's 250 mm moving average (Sayers 1995) [-]. Default None (point contact).
        contact_length : float, optional
            Tyre contact length for the envelope [m] (default 0.25 m, a passenger-car patch).
        detrend : {'linear', 'mean', 'none'}, optional
            Removed before use (default 'linear': the grade is not roughness, and the base displacement then
            starts near 0) [-].
        duration : float, optional
            Record length [s]. The record covers **at least** ``duration`` (the sample count is rounded up, so the
            last sample is at or up to one time step after ``duration``), so ``simulate(model, signal, duration)``
            is served. Default: the time to drive the whole profile (constant speed or distance-based speed
            profile; the last sample at or before the profile's end) or the speed profile's time span
            (time-based).
        repeat : bool, optional
            If the duration needs more road than the profile has: False (default) refuses with the road length
            and the distance needed; True loops the profile (after removing the chord between its end points, so
            the elevation is continuous at each joint; the slope may jump there) [-].
        name : str, optional
            Signal name [-].

        Returns
        -------
        SampledSignal
            ``displacement`` z(x(t)) [m], ``velocity`` dz/dt = V z'(x) [m/s] and ``acceleration``
            d2z/dt2 = V^2 z''(x) + (dV/dt) z'(x) [m/s^2], all from one cubic spline of the (filtered) profile in
            distance, so they are mutually consistent (integrating the acceleration gives the velocity and the
            velocity gives the displacement, to interpolation accuracy). ``meta`` records the road, speed, sample
            rate choice, filters, detrend, looping and the speed-profile basis.
        """
        self.require_uniform("at_speed")
        dx = self.dx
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

        x0 = self.start
        meta: dict[str, Any] = {
            "road": self.name,
            "road_source": self.source,
            "road_length_m": self.length,
            "road_dx_m": dx,
            **({"road_seed": self.meta["seed"]} if isinstance(self.meta.get("seed"), int) else {}),
            "shortest_wavelength_m": lam,
            "points_per_wavelength": int(ppw),
            "spatial_step_m": h,
            "detrend": detrend,
        }
        # ---- how far we drive --------------------------------------------------------------------------------
        if sp is None:
            v_max = v_const
            dist_needed = v_const * duration if duration is not None else self.length
        else:
            v_max = sp.max_speed
            if sp.basis == "distance":
                dist_needed = sp.distance_for(duration) if duration is not None else self.length
            else:
                t_end = duration if duration is not None else sp.span
                dist_needed = sp.distance_at_time(t_end)
        if dist_needed > self.length * (1 + 1e-9):
            if not repeat:
                what = f"{duration:g} s" if duration is not None else "the speed profile's time span"
                raise InputError(
                    f"road {self.name!r} is {self.length:g} m long but {what} at the given speed needs "
                    f"{dist_needed:.6g} m; shorten duration, or pass repeat=True to loop the profile"
                )
            copies = math.ceil(dist_needed / self.length - 1e-12)
        else:
            copies = 1
        dist = self._distance_spline(detrend, copies, envelope, cl, lam)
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
            x, zt, z1, z2 = self._uniform_samples(dist, h, nt)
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
        label = name or (f"{self.name} at {v_const * 3.6:.4g} km/h" if sp is None else f"{self.name} (speed profile)")
        return SampledSignal(dt=dt, displacement=zt, velocity=vel, acceleration=acc, name=label, meta=meta)


# --------------------------------------------------------------------------------------------------------------
# speed profiles
# --------------------------------------------------------------------------------------------------------------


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


# --------------------------------------------------------------------------------------------------------------
# ISO 8608 synthesis and estimation
# --------------------------------------------------------------------------------------------------------------


def _band(band: Sequence[float] | None, lo_limit: float, hi_limit: float, what: str) -> tuple[float, float]:
    """Band [n1, n2] in cycle/m: the ISO band clipped to what the record resolves, or a user band checked."""
    if band is None:
        n1, n2 = max(ISO8608_BAND[0], lo_limit), min(ISO8608_BAND[1], hi_limit)
    else:
        if len(band) != 2:
            raise InputError(f"band must be (n_low, n_high) in cycle/m, got {band!r}")
        n1 = check_positive("band[0]", band[0], "[cycle/m]")
        n2 = check_positive("band[1]", band[1], "[cycle/m]")
        if n2 > hi_limit * (1 + 1e-9):
            raise InputError(
                f"band upper edge {n2:g} cycle/m is above the Nyquist frequency {hi_limit:g} cycle/m of the "
                f"sampling; use a smaller dx (dx <= {0.5 / n2:g} m) or a lower band edge"
            )
        if n1 < lo_limit * (1 - 1e-9):
            raise InputError(
                f"band lower edge {n1:g} cycle/m is below what the {what} resolves ({lo_limit:g} cycle/m); "
                f"lengthen the profile or raise the lower edge"
            )
    if not n2 > n1:
        raise InputError(
            f"empty spatial-frequency band [{n1:g}, {n2:g}] cycle/m for this {what}; lengthen it or refine dx"
        )
    return n1, n2


def iso8608_profile(
    road_class: str | None = None,
    *,
    gd0: float | None = None,
    waviness: float = 2.0,
    length: float,
    dx: float,
    seed: int | np.random.Generator = 1,
    band: Sequence[float] | None = None,
    method: str = "random_phase",
    name: str | None = None,
) -> RoadProfile:
    """Synthesise a random road profile with the ISO 8608 PSD ``Gd(n) = Gd(n0) (n/n0)^-w`` in a band.

    Parameters
    ----------
    road_class : str, optional
        ISO 8608 class 'A'..'H'; its geometric-mean Gd(n0) is used (give this or ``gd0``) [-].
    gd0 : float, optional
        Level Gd(n0) at n0 = 0.1 cycle/m [m^3] (one-sided, per cycle/m).
    waviness : float, optional
        Waviness w [-] (default 2: white slope).
    length : float
        Profile length [m]; the profile has ``round(length/dx) + 1`` points.
    dx : float
        Sample interval [m].
    seed : int or numpy.random.Generator, optional
        Random seed or generator [-] (default 1: every synthetic road is reproducible; the seed used is in
        ``meta['seed']``).
    band : (float, float), optional
        Spatial-frequency band [cycle/m]. Default: the ISO 8608 band 0.011-2.83 cycle/m clipped to
        ``[1/(N dx), 0.5/dx)`` (what an N-point record resolves). Outside the band Gd = 0.
    method : {'random_phase', 'white_noise'}, optional
        'random_phase' (default): harmonic superposition on the FFT grid ``n_k = k/(N dx)`` with deterministic
        amplitudes ``A_k = sqrt(2 Gd(n_k) dn)`` and independent uniform phases (the usual harmonic-superposition
        method for ISO 8608 roads) [-]. 'white_noise': the same spectrum with complex Gaussian coefficients
        (filtered white noise; Rayleigh amplitudes), a Gaussian process sample.
    name : str, optional
        Label [-].

    Returns
    -------
    RoadProfile
        Stations 0..(N-1) dx, zero-mean elevation [m]; periodic over ``N dx``. ``meta`` has the level, band,
        method, seed and the PSD convention.
    """
    if (road_class is None) == (gd0 is None):
        raise InputError("give exactly one of road_class (ISO 8608 letter A-H) or gd0 (Gd(n0) [m^3])")
    g0 = iso8608_gd0(road_class) if road_class is not None else check_positive("gd0", gd0, "[m^3]")
    w = check_positive("waviness", waviness, "[-]")
    L = check_positive("length", length, "[m]")
    h = check_positive("dx", dx, "[m]")
    check_choice("method", method, ("random_phase", "white_noise"))
    n = round(L / h) + 1
    if n < 16:
        raise InputError(f"length/dx gives only {n} points; need at least 16 (length {L:g} m, dx {h:g} m)")
    if n > 50_000_000:
        raise InputError(f"length/dx gives {n} points (> 5e7); use a coarser dx or a shorter profile")
    rng = rng_from_seed(seed)
    dn = 1.0 / (n * h)
    n1, n2 = _band(band, dn, 0.5 / h, "profile")
    k = np.arange(n // 2 + 1)
    nk = k * dn
    sel = (nk >= n1) & (nk <= n2) & (k > 0) & ~((n % 2 == 0) & (k == n // 2))
    if not np.any(sel):
        raise InputError(f"no FFT frequency falls in the band [{n1:g}, {n2:g}] cycle/m; lengthen the profile")
    amp = np.zeros(k.size)
    amp[sel] = np.sqrt(2.0 * g0 * (nk[sel] / N0) ** (-w) * dn)
    if method == "random_phase":
        coef = np.exp(1j * rng.uniform(0.0, 2.0 * np.pi, k.size))
    else:
        coef = (rng.standard_normal(k.size) + 1j * rng.standard_normal(k.size)) / math.sqrt(2.0)
    z = np.fft.irfft(0.5 * n * amp * coef, n)
    x = h * np.arange(n)
    label = name or (f"ISO 8608 class {road_class.strip().upper()}" if road_class is not None
                     else f"ISO 8608 Gd(n0)={g0:.4g} m^3")
    return RoadProfile(
        distance=x,
        elevation=z,
        name=label,
        source="synthetic (magspring.excitation.roads.iso8608_profile)",
        meta={
            "iso8608_class": road_class.strip().upper() if road_class is not None else iso8608_class(g0),
            "gd0_m3": g0,
            "gd0_choice": "class geometric mean" if road_class is not None else "given",
            "waviness": w,
            "band_cycle_per_m": (n1, n2),
            "method": method,
            "seed": seed if not isinstance(seed, np.random.Generator) else "Generator",
            "psd_convention": "ISO 8608 one-sided displacement PSD Gd(n) [m^3] per cycle/m, n0 = 0.1 cycle/m",
        },
    )


def profile_psd(profile: RoadProfile, *, segment_length: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Welch estimate of the one-sided displacement PSD Gd(n) [m^3] of a uniformly sampled profile.

    Parameters
    ----------
    profile : RoadProfile
        Uniformly sampled profile [-].
    segment_length : float, optional
        Welch segment length [m] (Hann window, 50 % overlap, linear detrend per segment). Default: a quarter of
        the profile (about 7 averaged segments).

    Returns
    -------
    n : numpy.ndarray
        Spatial frequency [cycle/m].
    gd : numpy.ndarray
        One-sided PSD per cycle/m [m^3] (scipy.signal.welch, ``scaling='density'``).
    """
    from scipy.signal import welch

    profile.require_uniform("a PSD estimate")
    dx = profile.dx
    seg = profile.length / 4.0 if segment_length is None else check_positive("segment_length", segment_length, "[m]")
    nper = round(seg / dx)
    if nper < 16:
        raise InputError(f"segment_length {seg:g} m holds fewer than 16 samples at dx = {dx:g} m; lengthen it")
    if nper > profile.n:
        raise InputError(f"segment_length {seg:g} m is longer than the profile ({profile.length:g} m)")
    n, gd = welch(profile.elevation, fs=1.0 / dx, window="hann", nperseg=nper, noverlap=nper // 2,
                  detrend="linear", scaling="density")
    return n, gd


@dataclass(frozen=True)
class Iso8608Estimate:
    """ISO 8608 level of a measured profile.

    Parameters
    ----------
    gd0 : float
        Gd(n0) fitted with w = 2 [m^3].
    road_class : str
        ISO 8608 class letter from the limits [-].
    band : (float, float)
        Band used for the fit [cycle/m].
    waviness_fit : float
        Free log-log least-squares slope -w [-] (informational; the class uses w = 2).
    """

    gd0: float
    road_class: str
    band: tuple[float, float]
    waviness_fit: float


def estimate_iso8608(profile: RoadProfile, *, band: Sequence[float] | None = None,
                     segment_length: float | None = None) -> Iso8608Estimate:
    """Fit the ISO 8608 level Gd(n0) (w = 2, as the classification uses) to a profile's Welch PSD; name its class.

    The fit is the weighted mean of ``Gd_est(n) (n/n0)^2`` with weights ``dn/n`` (equal weight per octave; a
    linear mean, so unbiased for chi-square PSD scatter) over the band.

    Parameters
    ----------
    profile : RoadProfile
        Uniformly sampled profile [-].
    band : (float, float), optional
        Fit band [cycle/m]. Default: the ISO 8608 band 0.011-2.83 cycle/m clipped to
        ``[4 / segment_length, 0.8 x Nyquist]`` (the lowest Welch bins are biased by the window and detrend).
    segment_length : float, optional
        Welch segment length [m] (see :func:`profile_psd`).

    Returns
    -------
    Iso8608Estimate
    """
    n, gd = profile_psd(profile, segment_length=segment_length)
    seg = (n[1] - n[0]) ** -1
    lo, hi = 4.0 / seg, 0.8 * (0.5 / profile.dx)
    if band is None:
        n1, n2 = max(ISO8608_BAND[0], lo), min(ISO8608_BAND[1], hi)
    else:
        n1, n2 = _band(band, lo, 0.5 / profile.dx, "PSD estimate")
    m = (n >= n1) & (n <= n2) & (n > 0)
    if np.count_nonzero(m) < 3:
        raise InputError(
            f"fewer than 3 PSD bins in the fit band [{n1:g}, {n2:g}] cycle/m for road {profile.name!r} "
            f"({profile.length:g} m at dx {profile.dx:g} m); use a longer profile"
        )
    nn, gg = n[m], gd[m]
    wts = 1.0 / nn
    g0 = float(np.sum(wts * gg * (nn / N0) ** 2) / np.sum(wts))
    if not g0 > 0:
        raise InputError(f"road {profile.name!r} is flat in the band [{n1:g}, {n2:g}] cycle/m (Gd = 0)")
    pos = gg > 0
    slope = float(np.polyfit(np.log(nn[pos]), np.log(gg[pos]), 1)[0]) if np.count_nonzero(pos) > 2 else math.nan
    return Iso8608Estimate(gd0=g0, road_class=iso8608_class(g0), band=(float(n1), float(n2)), waviness_fit=-slope)


# --------------------------------------------------------------------------------------------------------------
# roughness features
# --------------------------------------------------------------------------------------------------------------


def _bandpassed(profile: RoadProfile, band: Sequence[float] | None) -> tuple[np.ndarray, tuple[float, float]]:
    profile.require_uniform("feature counting")
    dx = profile.dx
    if band is None:
        n1, n2 = ISO8608_BAND[0], min(ISO8608_BAND[1], 0.5 / dx)
    else:
        n1, n2 = _band(band, 0.0, 0.5 / dx, "profile")
    z = profile.detrend("linear").elevation
    nn = z.size
    f = np.fft.rfftfreq(nn, dx)
    spec = np.fft.rfft(z)
    spec[(f < n1) | (f > n2)] = 0.0
    return np.fft.irfft(spec, nn), (float(n1), float(n2))


def feature_density(
    profile: RoadProfile,
    *,
    band: Sequence[float] | None = None,
    min_prominence: float = 0.0,
    definition: str = "peaks",
) -> float:
    """Roughness features per metre of road [1/m].

    Definition (magspring; the paper's Fig. 9 does not define its "roughness feature"): the profile is linearly
    detrended and band-passed to ``band`` (default the ISO 8608 band 0.011-2.83 cycle/m, upper edge clipped to the
    Nyquist frequency ``0.5/dx``; brick-wall FFT filter, zero phase), so wavelengths between 0.35 m and 91 m
    remain. Then

    * ``definition='peaks'`` (default): **a feature is a local maximum** of the band-passed profile (a bump crest;
      each crest is followed by a trough) whose topographic prominence is at least ``min_prominence`` (default 0:
      every crest, "regardless of amplitude"), found with ``scipy.signal.find_peaks``;
    * ``definition='upcrossings'``: a feature is an upward crossing of the mean level (one per dominant wave).

    For a Gaussian profile with PSD G(n) the Rice formulas give ``sqrt(m4/m2)`` peaks and ``sqrt(m2/m0)``
    up-crossings per metre, ``m_k = Int n^k G(n) dn``: for w = 2 on [n1, n2], ``sqrt((n2^3-n1^3)/(3 (n2-n1)))``
    (about n2/sqrt(3) = 1.63 /m for the ISO band) and ``sqrt(n1 n2)``.

    Parameters
    ----------
    profile : RoadProfile
        Uniformly sampled profile [-].
    band : (float, float), optional
        Band-pass [cycle/m].
    min_prominence : float, optional
        Minimum crest prominence [m], >= 0 (peaks only).
    definition : {'peaks', 'upcrossings'}, optional
        Which feature to count [-].

    Returns
    -------
    float
        Features per metre [1/m]; the mean hit frequency at speed V [m/s] is ``V * feature_density`` [Hz].
    """
    from scipy.signal import find_peaks

    check_choice("definition", definition, ("peaks", "upcrossings"))
    prom = check_nonnegative("min_prominence", min_prominence, "[m]")
    zf, _ = _bandpassed(profile, band)
    if definition == "peaks":
        idx, _ = find_peaks(zf, prominence=prom if prom > 0 else None)
        count = idx.size
    else:
        count = int(np.count_nonzero((zf[:-1] < 0) & (zf[1:] >= 0)))
    return count / profile.length


def feature_hit_frequency(
    profile: RoadProfile,
    speed: Any,
    *,
    unit: str = "km/h",
    band: Sequence[float] | None = None,
    min_prominence: float = 0.0,
    definition: str = "peaks",
) -> np.ndarray:
    """Mean frequency of hitting a roughness feature at each speed: ``f = V x feature_density`` [Hz] (paper Fig. 9).

    Parameters
    ----------
    profile : RoadProfile
        Uniformly sampled profile [-].
    speed : float or array_like
        Vehicle speed(s) in ``unit``, > 0 [``unit``].
    unit : str, optional
        Speed unit [-] (default 'km/h', as Fig. 9).
    band, min_prominence, definition
        Feature definition, see :func:`feature_density` ([cycle/m], [m], [-]).

    Returns
    -------
    numpy.ndarray
        Mean hit frequency [Hz], same shape as ``speed``.
    """
    if not isinstance(unit, str) or unit.strip().lower() not in _SPEED_UNITS:
        raise InputError(f"unknown speed unit {unit!r}; valid units: {', '.join(_SPEED_UNITS)}")
    from magspring._validate import as_finite_array

    v = as_finite_array("speed", speed, f"[{unit}]")
    if np.any(v <= 0):
        raise InputError(f"speed must be > 0 {unit}, got {v[v <= 0].ravel()[0]:g}; give forward speeds")
    dens = feature_density(profile, band=band, min_prominence=min_prominence, definition=definition)
    return v * _SPEED_UNITS[unit.strip().lower()] * dens
