"""The IRI of a profile (ASTM E1926): the golden car, the whole-profile IRI and per-segment IRI tables.

Golden car (ASTM E1926-08; Sayers, "On the calculation of International Roughness Index from longitudinal road
profile", TRR 1501, 1995): a quarter car with parameters normalised by the sprung mass,
``k1 = kt/ms = 653 s^-2``, ``k2 = ks/ms = 63.3 s^-2``, ``c = cs/ms = 6.0 s^-1``, ``mu = mu/ms = 0.15``, driven at
80 km/h over the profile smoothed by a 250 mm moving average. The IRI is the average rectified suspension
velocity divided by the speed, i.e. the mean ``|z_s' - z_u'|`` of the suspension **slope** [m/m], reported in
m/km (x 1000).

Implementation (exactly Sayers' scheme): the profile slope over the moving-average base,
``u_j = (p[j+b] - p[j]) / (b dx)`` with ``b = max(1, nint(0.25 m / dx))``, is held constant over each sample
interval and the linear golden-car state (driven by slope, so its states are slopes) is advanced with the exact
transition ``Phi = expm(A dt)``, ``Gamma = Int_0^dt expm(A s) ds B`` for ``dt = dx / V``. The state starts at
the steady state of the 11 m initial slope, ``z = [s0, 0, s0, 0]``, ``s0 = (p(11 m) - p(0)) / 11 m``. Because
that is the steady state of a constant input, the recursion equals the zero-state response to ``u - s0``; it is
evaluated with ``scipy.signal.sosfilt`` (tested against the plain state recursion). IRI = 1000 mean ``|z1 - z3|``
over the ``N - b`` steps.

Per-segment conventions (:func:`iri_segments`):

* ``'continuous'`` (default): one golden-car run over the whole profile; each segment's IRI is the mean
  rectified slope over the steps inside it (interval midpoints in ``[start, end)``). Segment IRIs then average
  (length-weighted) to the whole-profile IRI, as a profiler that reports every 100 m while driving does.
* ``'restarted'``: each segment is an independent profile with its own 11 m initialisation (ASTM E1926 applied
  to each piece), as when sections are measured separately. Segments must be >= 11 m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np

from magspring._validate import check_choice, check_positive
from magspring.errors import InputError
from magspring.excitation.profile import RoadProfile, _finite_1d

__all__ = ["GOLDEN_CAR", "GoldenCar", "IriTable", "golden_car_gain", "iri", "iri_segments"]


@dataclass(frozen=True, kw_only=True)
class GoldenCar:
    """The IRI reference quarter car (ASTM E1926-08 section 8; Sayers 1995), parameters per unit sprung mass.

    Parameters
    ----------
    k1 : float
        Tyre stiffness / sprung mass [1/s^2] (653).
    k2 : float
        Suspension stiffness / sprung mass [1/s^2] (63.3).
    c : float
        Suspension damping / sprung mass [1/s] (6.0).
    mu : float
        Unsprung / sprung mass [-] (0.15).
    speed : float
        Simulated speed [m/s] (80 km/h).
    base_length : float
        Moving-average base [m] (0.25).
    init_length : float
        Initialisation base for the starting slope [m] (11).
    """

    k1: float = 653.0
    k2: float = 63.3
    c: float = 6.0
    mu: float = 0.15
    speed: float = 80.0 / 3.6
    base_length: float = 0.25
    init_length: float = 11.0

    def __post_init__(self) -> None:
        for name, unit in (("k1", "[1/s^2]"), ("k2", "[1/s^2]"), ("c", "[1/s]"), ("mu", "[-]"),
                           ("speed", "[m/s]"), ("base_length", "[m]"), ("init_length", "[m]")):
            check_positive(name, getattr(self, name), unit)

    @property
    def a_matrix(self) -> np.ndarray:
        """State matrix A for x = [z_s, z_s_dot, z_u, z_u_dot] [-, 1/s, -, 1/s] (slope-driven form)."""
        k1, k2, c, mu = self.k1, self.k2, self.c, self.mu
        return np.array([[0.0, 1.0, 0.0, 0.0],
                         [-k2, -c, k2, c],
                         [0.0, 0.0, 0.0, 1.0],
                         [k2 / mu, c / mu, -(k1 + k2) / mu, -c / mu]])

    @property
    def b_vector(self) -> np.ndarray:
        """Input vector B (input: profile slope) [1/s^2]."""
        return np.array([0.0, 0.0, 0.0, self.k1 / self.mu])

    def discrete(self, dx: float) -> tuple[np.ndarray, np.ndarray]:
        """Exact zero-order-hold transition (Phi, Gamma) for a sample interval ``dx`` [m] (``dt = dx / speed``).

        Parameters
        ----------
        dx : float
            Profile sample interval [m].

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            State transition matrix Phi (4 x 4) and input vector Gamma (4,) over one sample.
        """

        return _discrete(self, float(dx))


GOLDEN_CAR = GoldenCar()
"""The ASTM E1926 golden car at 80 km/h."""


@lru_cache(maxsize=64)
def _discrete(car: GoldenCar, dx: float) -> tuple[np.ndarray, np.ndarray]:
    from scipy.linalg import expm

    dt = dx / car.speed
    m = np.zeros((5, 5))
    m[:4, :4] = car.a_matrix
    m[:4, 4] = car.b_vector
    e = expm(m * dt)
    return e[:4, :4], e[:4, 4]


@lru_cache(maxsize=64)
def _sos(car: GoldenCar, dx: float) -> np.ndarray:
    """Second-order sections of u_j -> y_j = C x_{j+1}, x_{j+1} = Phi x_j + Gamma u_j, C = [1, 0, -1, 0]."""
    from scipy.signal import ss2zpk, zpk2sos

    phi, gam = _discrete(car, dx)
    cc = np.array([[1.0, 0.0, -1.0, 0.0]])
    # w_j = x_{j+1} obeys w_j = Phi w_{j-1} + Gamma u_j, y_j = C w_j = C Phi w_{j-1} + C Gamma u_j
    z, p, k = ss2zpk(phi, gam[:, None], cc @ phi, cc @ gam[:, None])
    return zpk2sos(z, p, k)


def golden_car_gain(wavelength: Any, *, car: GoldenCar = GOLDEN_CAR, moving_average: bool = True,
                    base_length: float | None = None) -> np.ndarray:
    """Closed-form steady-state response of the golden car: elevation -> suspension deflection (slope -> IRI slope).

    ``H(s) = -k1 s^2 / (mu s^4 + (1+mu) c s^3 + (k1 + k2 (1+mu)) s^2 + c k1 s + k1 k2)`` at ``s = j 2 pi V / lambda``
    (from the quarter-car equations ``zs'' = -k2 (zs-zu) - c (zs'-zu')``,
    ``mu zu'' = k2 (zs-zu) + c (zs'-zu') - k1 (zu - y)``), times the moving average
    ``sin(pi B/lambda) / (pi B/lambda)``. A sinusoidal profile with slope amplitude S then has
    ``IRI = 1000 (2/pi) |H| S`` [m/km] (mean of a rectified sine).

    Parameters
    ----------
    wavelength : float or array_like
        Profile wavelength lambda [m], > 0.
    car : GoldenCar, optional
        Reference car [-].
    moving_average : bool, optional
        Include the moving-average factor [-].
    base_length : float, optional
        Moving-average base B [m] (default ``car.base_length``; Sayers' discrete base is ``nint(0.25/dx) dx``).

    Returns
    -------
    numpy.ndarray
        Complex gain [-].
    """
    lam = np.asarray(wavelength, dtype=float)
    if np.any(~np.isfinite(lam)) or np.any(lam <= 0):
        raise InputError("wavelength must be finite and > 0 [m]")
    return _gain_n(1.0 / lam, car, moving_average, car.base_length if base_length is None else base_length)


def _gain_n(n: np.ndarray, car: GoldenCar, moving_average: bool, base: float) -> np.ndarray:
    s = 2j * np.pi * np.asarray(n, dtype=float) * car.speed
    k1, k2, c, mu = car.k1, car.k2, car.c, car.mu
    h = -k1 * s**2 / (mu * s**4 + (1 + mu) * c * s**3 + (k1 + k2 * (1 + mu)) * s**2 + c * k1 * s + k1 * k2)
    if moving_average:
        h = h * np.sinc(base * np.asarray(n, dtype=float))
    return h


def _base_samples(dx: float, car: GoldenCar) -> int:
    return max(1, math.floor(car.base_length / dx + 0.5))


def _check_for_iri(profile: RoadProfile, car: GoldenCar, max_dx: float, what: str = "IRI") -> float:
    if not isinstance(profile, RoadProfile):
        raise InputError(f"{what} needs a RoadProfile, got {type(profile).__name__}; build one with "
                         f"RoadProfile(distance=..., elevation=...) or read_profile(path)")
    profile.require_uniform(what)
    dx = profile.dx
    md = check_positive("max_dx", max_dx, "[m]")
    if dx > md:
        raise InputError(
            f"road {profile.name!r} is sampled every {dx:g} m, coarser than max_dx = {md:g} m (the ASTM E950 "
            f"class-3 limit 0.3 m): the golden car's 1.3-30 m wavelength band is not resolved; use a finer "
            f"profile, or pass max_dx explicitly to accept it (Python API; the CLI keeps the ASTM limit)"
        )
    if profile.length < car.init_length * (1 - 1e-9):
        raise InputError(
            f"road {profile.name!r} is {profile.length:g} m long; an IRI needs at least {car.init_length:g} m "
            f"(the ASTM E1926 11 m initialisation base); use a longer profile"
        )
    return dx


def _rectified_slope(profile: RoadProfile, car: GoldenCar) -> tuple[np.ndarray, np.ndarray]:
    """Sayers recursion: (interval midpoints [m], z1 - z3 after each step [m/m])."""
    from scipy.signal import sosfilt

    p = profile.elevation
    dx = profile.dx
    b = _base_samples(dx, car)
    npts = p.size
    if npts - b < 1:
        raise InputError(f"road {profile.name!r} has too few samples ({npts}) for the {b}-sample moving average")
    u = (p[b:] - p[:-b]) / (b * dx)
    i11 = min(math.floor(car.init_length / dx + 0.5), npts - 1)
    s0 = (p[i11] - p[0]) / (i11 * dx)
    y = sosfilt(_sos(car, dx), u - s0)
    mid = profile.distance[: u.size] + 0.5 * dx
    return mid, y


def iri(profile: RoadProfile, *, method: str = "time", car: GoldenCar = GOLDEN_CAR, max_dx: float = 0.3) -> float:
    """International Roughness Index of a profile [m/km] (ASTM E1926-08, Sayers 1995).

    Parameters
    ----------
    profile : RoadProfile
        Uniformly sampled profile, length >= 11 m, dx <= ``max_dx`` [-].
    method : {'time', 'frequency'}, optional
        'time' (default): the standard's recursion (see the module docstring) [-]. 'frequency': a cross-check that
        applies the closed-form gain :func:`golden_car_gain` to the FFT of the moving-average slope (periodic
        record, no initialisation transient); it agrees with 'time' to about 1 % on long profiles.
    car : GoldenCar, optional
        Reference car (default: ASTM golden car at 80 km/h) [-].
    max_dx : float, optional
        Coarsest accepted sample interval [m] (default 0.3 m).

    Returns
    -------
    float
        IRI [m/km] (= mm/m).
    """
    check_choice("method", method, ("time", "frequency"))
    dx = _check_for_iri(profile, car, max_dx)
    if method == "time":
        _, y = _rectified_slope(profile, car)
        return 1000.0 * float(np.mean(np.abs(y)))
    p = profile.elevation
    b = _base_samples(dx, car)
    u = (p[b:] - p[:-b]) / (b * dx)
    u = u - u.mean()
    f = np.fft.rfftfreq(u.size, dx)
    y = np.fft.irfft(np.fft.rfft(u) * _gain_n(f, car, False, 0.0), u.size)
    return 1000.0 * float(np.mean(np.abs(y)))


# --------------------------------------------------------------------------------------------------------------
# IRI tables
# --------------------------------------------------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True)
class IriTable:
    """Per-segment IRI: segment limits [m] and IRI [m/km], as survey data report it.

    Parameters
    ----------
    start : array_like
        Segment starts [m], increasing.
    end : array_like
        Segment ends [m], each > its start and <= the next start (gaps allowed, overlaps not).
    iri : array_like
        IRI per segment [m/km], >= 0.
    name : str, optional
        Label [-].
    source : str, optional
        Provenance [-].
    meta : dict, optional
        Interpretation choices (column mapping, units, convention) [-].
    """

    start: np.ndarray
    end: np.ndarray
    iri: np.ndarray
    name: str = "iri table"
    source: str = ""
    meta: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        a = _finite_1d("start", self.start, "[m]")
        b = _finite_1d("end", self.end, "[m]")
        r = _finite_1d("iri", self.iri, "[m/km]")
        if not (a.size == b.size == r.size):
            raise InputError(f"start, end and iri need the same length, got {a.size}, {b.size}, {r.size}")
        if a.size == 0:
            raise InputError("an IRI table needs at least one segment")
        bad = np.flatnonzero(b <= a)
        if bad.size:
            i = int(bad[0])
            raise InputError(f"segment {i} ends ({b[i]:g} m) at or before its start ({a[i]:g} m); fix the limits")
        bad = np.flatnonzero(a[1:] < b[:-1] - 1e-9 * np.maximum(1.0, np.abs(b[:-1])))
        if bad.size:
            i = int(bad[0])
            raise InputError(
                f"segment {i + 1} starts at {a[i + 1]:g} m, before segment {i} ends ({b[i]:g} m): segments overlap "
                f"or are not sorted; sort by start and remove overlaps"
            )
        bad = np.flatnonzero(r < 0)
        if bad.size:
            i = int(bad[0])
            raise InputError(f"IRI must be >= 0 m/km, got {r[i]:g} in segment {i}")
        for v in (a, b, r):
            v.setflags(write=False)
        object.__setattr__(self, "start", a)
        object.__setattr__(self, "end", b)
        object.__setattr__(self, "iri", r)
        object.__setattr__(self, "meta", dict(self.meta))

    @property
    def n(self) -> int:
        """Number of segments [-]."""
        return int(self.iri.size)

    @property
    def lengths(self) -> np.ndarray:
        """Segment lengths [m]."""
        return self.end - self.start

    @property
    def mean_iri(self) -> float:
        """Length-weighted mean IRI [m/km]."""
        return float(np.sum(self.iri * self.lengths) / np.sum(self.lengths))

    @property
    def is_contiguous(self) -> bool:
        """True if every segment starts where the previous one ends (to 1e-6 m)."""
        return bool(np.all(np.abs(self.start[1:] - self.end[:-1]) <= 1e-6))

    def rows(self) -> list[dict[str, float]]:
        """Segments as ``[{start_m, end_m, iri_m_per_km}, ...]`` (the CLI's JSON layout)."""
        return [{"start_m": float(a), "end_m": float(b), "iri_m_per_km": float(r)}
                for a, b, r in zip(self.start, self.end, self.iri, strict=False)]

    def to_dataframe(self):
        """A pandas DataFrame with columns start_m, end_m, iri_m_per_km."""
        import pandas as pd

        return pd.DataFrame(self.rows())


def iri_segments(
    profile: RoadProfile,
    segment_length: float,
    *,
    convention: str = "continuous",
    last: str = "keep",
    car: GoldenCar = GOLDEN_CAR,
    max_dx: float = 0.3,
) -> IriTable:
    """IRI per fixed-length segment [m/km] (ASTM E1926; conventions in the module docstring).

    Parameters
    ----------
    profile : RoadProfile
        Uniformly sampled profile (>= 11 m) [-].
    segment_length : float
        Segment length [m] (e.g. 100), >= max(2 dx, 0.25 m); >= 11 m for ``convention='restarted'``.
    convention : {'continuous', 'restarted'}, optional
        One golden-car run over the whole profile, or one run per segment [-].
    last : {'keep', 'drop'}, optional
        The final piece shorter than ``segment_length``: kept as a shorter segment (default) or dropped
        (explicitly, and recorded in ``meta['dropped_m']``) [-]. A remainder shorter than the moving-average base is
        merged into the previous segment (recorded in ``meta['merged_tail_m']``).
    car : GoldenCar, optional
        Reference car [-].
    max_dx : float, optional
        Coarsest accepted sample interval [m].

    Returns
    -------
    IriTable
    """
    check_choice("convention", convention, ("continuous", "restarted"))
    check_choice("last", last, ("keep", "drop"))
    dx = _check_for_iri(profile, car, max_dx)
    seg = check_positive("segment_length", segment_length, "[m]")
    if seg < max(2 * dx, car.base_length):
        raise InputError(f"segment_length {seg:g} m is below max(2 dx, 0.25 m) = {max(2 * dx, 0.25):g} m")
    if convention == "restarted" and seg < car.init_length:
        raise InputError(
            f"segment_length {seg:g} m is shorter than the 11 m IRI initialisation base, which the 'restarted' "
            f"convention needs in every segment; use convention='continuous' or segments >= 11 m"
        )
    x0, L = profile.start, profile.length
    nfull = math.floor(L / seg + 1e-9)
    edges = [x0 + i * seg for i in range(nfull + 1)]
    meta: dict[str, Any] = {"convention": convention, "segment_length_m": seg}
    tail = profile.end - edges[-1]
    if tail > 1e-9 * max(1.0, L):
        if last == "drop":
            meta["dropped_m"] = (edges[-1], profile.end)
        elif tail < car.base_length and nfull >= 1:
            edges[-1] = profile.end
            meta["merged_tail_m"] = tail
        else:
            edges.append(profile.end)
    if len(edges) < 2:
        raise InputError(f"no complete segment of {seg:g} m in a {L:g} m profile; use last='keep' or shorter ones")
    a = np.array(edges[:-1])
    b = np.array(edges[1:])
    vals = np.empty(a.size)
    if convention == "continuous":
        mid, y = _rectified_slope(profile, car)
        ay = np.abs(y)
        for i in range(a.size):
            m = (mid >= a[i]) & (mid < b[i] if i < a.size - 1 else mid <= b[i])
            if not np.any(m):
                raise InputError(f"segment [{a[i]:g}, {b[i]:g}] m has no golden-car step; use longer segments")
            vals[i] = 1000.0 * float(np.mean(ay[m]))
    else:
        for i in range(a.size):
            sub = profile.segment(a[i], b[i])
            if sub.length < car.init_length * (1 - 1e-9):
                raise InputError(
                    f"the last segment [{a[i]:g}, {b[i]:g}] m is shorter than 11 m and cannot be restarted; pass "
                    f"last='drop' or use convention='continuous'"
                )
            vals[i] = iri(sub, car=car, max_dx=max_dx)
    return IriTable(start=a, end=b, iri=vals, name=f"IRI of {profile.name}", source=profile.source, meta=meta)
