"""The road profile: elevation against distance along one wheel track, its checks and transformations.

A road is a longitudinal **profile**: elevation z [m] against distance x [m] along one wheel track
(:class:`RoadProfile`). It is the vocabulary every road reader translates its format into
(:mod:`magspring.io.roads`) and the input of the IRI (:mod:`magspring.excitation.iri`), the ISO 8608 estimate
(:mod:`magspring.excitation.iso8608`) and the feature counts (:mod:`magspring.excitation.features`). It becomes a
simulation input through :meth:`RoadProfile.at_speed` (implemented in :mod:`magspring.excitation.at_speed`), which
returns a :class:`magspring.excitation.signals.SampledSignal` of the base (tyre contact) displacement [m], velocity
[m/s] and acceleration [m/s^2] on one uniform time grid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from magspring._validate import check_choice, check_positive, check_real
from magspring.errors import InputError

if TYPE_CHECKING:
    from magspring.excitation.at_speed import SpeedProfile
    from magspring.excitation.signals import SampledSignal

__all__ = ["RoadProfile"]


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


    # ---- road at speed (magspring.excitation.at_speed) ----------------------------------------------------------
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
        from magspring.excitation.at_speed import _at_speed  # it imports this module: imported on use, no cycle

        return _at_speed(self, speed, unit=unit, shortest_wavelength=shortest_wavelength,
                         points_per_wavelength=points_per_wavelength, envelope=envelope,
                         contact_length=contact_length, detrend=detrend, duration=duration, repeat=repeat, name=name)
