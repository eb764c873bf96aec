"""IRI and ISO 8608 roads: the IRI of a w = 2 level and its inverse, and profiles that reproduce an IRI table.

IRI <-> ISO 8608 for waviness 2: the slope PSD is white, ``Gs = (2 pi n0)^2 Gd(n0)``, so the rectified slope r
has ``sigma_r^2 = (2 pi n0)^2 Gd(n0) Int |H(n)|^2 dn`` where ``H(n)`` is the golden car's elevation -> suspension
deflection response at ``omega = 2 pi n V`` times the moving-average ``sinc(b dx n)``. With a Gaussian response
``E|r| = sqrt(2/pi) sigma_r``, so ``IRI = C sqrt(Gd(n0))`` with
``C = 1000 sqrt(2/pi) 2 pi n0 sqrt(Int |H|^2 dn)`` (:func:`iri_gd_constant`). Over all n, **C = 543.1
(m/km) / m^1.5** (the ISO band 0.011-2.83 cycle/m changes it by < 0.01 %). So ISO class A (geometric mean
16e-6 m^3) <-> 2.17 m/km, B 4.35, C 8.69, D 17.4 m/km; class limits 32e-6 <-> 3.07, 128e-6 <-> 6.14,
512e-6 <-> 12.3 m/km. Simulation (24 seeded 1 km random-phase profiles) reproduces C to -0.4 % at dx = 0.125 m
and +0.07 % at dx = 0.025 m (per-profile scatter 0.6 %; white-noise synthesis: -0.9 %, scatter 2 %): the small
deficit at coarse dx is the zero-order hold of the sampled slope in Sayers' scheme, not the Gaussian assumption.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from functools import lru_cache

import numpy as np

from magspring._validate import check_choice, check_positive, check_real, rng_from_seed
from magspring.errors import InputError, PhysicsWarning
from magspring.excitation.golden_car import (
    GOLDEN_CAR,
    GoldenCar,
    IriTable,
    _base_samples,
    _gain_n,
    _rectified_slope,
    iri,
)
from magspring.excitation.iso8608 import N0, iso8608_profile
from magspring.excitation.profile import RoadProfile

__all__ = ["gd_from_iri", "iri_from_gd", "iri_gd_constant", "profile_from_iri"]


# --------------------------------------------------------------------------------------------------------------
# IRI <-> ISO 8608
# --------------------------------------------------------------------------------------------------------------


@lru_cache(maxsize=128)
def _gain_integral(n1: float, n2: float, car: GoldenCar, base: float) -> float:
    from scipy.integrate import quad

    def f(n: float) -> float:
        return float(abs(_gain_n(np.array(n), car, True, base)) ** 2)

    pts = [p for p in (0.03, 0.06, 0.3, 0.6, 1.0, 2.0, 4.0) if n1 < p < n2]
    if math.isinf(n2):
        hi = max(n1, 4.0) if n1 < 4.0 else n1
        head = quad(f, n1, hi, points=[p for p in pts if p < hi] or None, limit=400)[0] if hi > n1 else 0.0
        tail = quad(f, hi, math.inf, limit=400)[0]
        return head + tail
    return quad(f, n1, n2, points=pts or None, limit=400)[0]


def iri_gd_constant(*, band: Sequence[float] | None = None, dx: float | None = None,
                    car: GoldenCar = GOLDEN_CAR) -> float:
    """The constant C of ``IRI = C sqrt(Gd(n0))`` for ISO 8608 profiles with waviness w = 2 [m/km per m^1.5].

    ``C = 1000 sqrt(2/pi) 2 pi n0 sqrt(Int_band |H(n)|^2 dn)`` (derivation in the module docstring), H the golden
    car's deflection response with the moving average. Assumes a Gaussian rectified-slope response
    (``E|r| = sqrt(2/pi) sigma``); checked against simulated profiles in the tests.

    Parameters
    ----------
    band : (float, float), optional
        Band of the profile [cycle/m]; default all frequencies (0, inf). Synthetic ISO profiles are band
        limited (0.011-2.83 cycle/m by default), which lowers C by about 1 %.
    dx : float, optional
        Profile sample interval [m]: the moving-average base becomes Sayers' ``nint(0.25/dx) dx`` (default
        exactly 0.25 m).
    car : GoldenCar, optional
        Reference car [-].

    Returns
    -------
    float
        C [m/km / m^1.5].
    """
    if band is None:
        n1, n2 = 0.0, math.inf
    else:
        if len(band) != 2:
            raise InputError(f"band must be (n_low, n_high) in cycle/m, got {band!r}")
        n1 = float(check_real("band[0]", band[0], "[cycle/m]"))
        n2 = float(check_positive("band[1]", band[1], "[cycle/m]"))
        if n1 < 0 or not n2 > n1:
            raise InputError(f"band must satisfy 0 <= n_low < n_high, got {band!r}")
    base = car.base_length if dx is None else _base_samples(check_positive("dx", dx, "[m]"), car) * float(dx)
    integral = _gain_integral(n1, n2, car, base)
    return 1000.0 * math.sqrt(2.0 / math.pi) * 2.0 * math.pi * N0 * math.sqrt(integral)


def iri_from_gd(gd0: float, *, band: Sequence[float] | None = None, dx: float | None = None) -> float:
    """Expected IRI [m/km] of an ISO 8608 profile with level ``gd0`` [m^3] and w = 2: ``C sqrt(gd0)``.

    Parameters
    ----------
    gd0 : float
        Gd(n0) [m^3].
    band : (float, float), optional
        Profile band [cycle/m] (see :func:`iri_gd_constant`).
    dx : float, optional
        Profile sample interval [m].

    Returns
    -------
    float
        IRI [m/km].
    """
    g = check_positive("gd0", gd0, "[m^3]")
    return iri_gd_constant(band=band, dx=dx) * math.sqrt(g)


def gd_from_iri(iri_value: float, *, band: Sequence[float] | None = None, dx: float | None = None) -> float:
    """ISO 8608 level Gd(n0) [m^3] (w = 2) whose expected IRI is ``iri_value`` [m/km]: ``(IRI / C)^2``.

    Parameters
    ----------
    iri_value : float
        IRI [m/km], >= 0.
    band : (float, float), optional
        Profile band [cycle/m].
    dx : float, optional
        Profile sample interval [m].

    Returns
    -------
    float
        Gd(n0) [m^3].
    """
    from magspring._validate import check_nonnegative

    r = check_nonnegative("iri", iri_value, "[m/km]")
    return (r / iri_gd_constant(band=band, dx=dx)) ** 2


# --------------------------------------------------------------------------------------------------------------
# IRI-conditioned profiles
# --------------------------------------------------------------------------------------------------------------


def profile_from_iri(
    table: IriTable,
    *,
    seed: int | np.random.Generator = 1,
    dx: float = 0.125,
    band: Sequence[float] | None = None,
    blend: float | None = None,
    convention: str = "continuous",
    rtol: float = 0.005,
    iterations: int = 10,
    name: str | None = None,
) -> RoadProfile:
    """A profile whose per-segment IRI reproduces an IRI table (ISO 8608 w = 2 model scaled per segment).

    Profile model (an interpretation: an IRI table does not determine a profile): one unit-level ISO 8608 profile
    with w = 2 (white slope in ``band``) is synthesised over the whole table; its slope is multiplied by a gain
    g(x) that is constant in each segment, ``g_i = IRI_i / C`` (:func:`iri_gd_constant`), with raised-cosine
    transitions of width ``blend`` centred on each boundary, and integrated back to elevation. The profile is
    therefore continuous (no steps) and locally an ISO 8608 profile of level ``Gd(n0) = g_i^2``. The gains are
    then corrected, ``g_i <- g_i IRI_i / IRI_i(profile)``, until every segment's IRI (``convention``) is within
    ``rtol`` of the table or ``iterations`` is reached (then a :class:`PhysicsWarning` names the worst segment).

    Parameters
    ----------
    table : IriTable
        Contiguous segments (gaps are refused), covering >= 11 m [-].
    seed : int or numpy.random.Generator, optional
        Random seed or generator [-] (default 1: reproducible; the seed used is in ``meta['seed']``).
    dx : float, optional
        Sample interval [m] (default 0.125 m: the 0.25 m moving average is exactly 2 samples); adjusted slightly
        so that the grid ends exactly at the table's last end (``meta['dx_m']``).
    band : (float, float), optional
        Band [cycle/m]; default ISO 8608 0.011-2.83 clipped to the record.
    blend : float, optional
        Width of the gain transition at each boundary [m]; default ``min(5 m, shortest segment / 4)``.
    convention : {'continuous', 'restarted'}, optional
        IRI convention the table is matched in (see :func:`iri_segments`) [-].
    rtol : float, optional
        Relative tolerance per segment [-] (default 0.005; the bundled Brisbane-like table reaches 0.07 % in two
        corrections).
    iterations : int, optional
        Maximum number of gain corrections [-] (0: the uncorrected model).
    name : str, optional
        Label [-].

    Returns
    -------
    RoadProfile
        Stations from the table's first start; ``meta`` records the model, seed, C, band, blend, convention,
        iterations used and the achieved maximum relative error.
    """
    if not isinstance(table, IriTable):
        raise InputError(f"table must be an IriTable (see read_iri_table), got {type(table).__name__}")
    check_choice("convention", convention, ("continuous", "restarted"))
    h = check_positive("dx", dx, "[m]")
    tol = check_positive("rtol", rtol, "[-]")
    if isinstance(iterations, bool) or not isinstance(iterations, (int, np.integer)) or iterations < 0:
        raise InputError(f"iterations must be an integer >= 0, got {iterations!r}")
    if not table.is_contiguous:
        gaps = np.flatnonzero(np.abs(table.start[1:] - table.end[:-1]) > 1e-6)
        i = int(gaps[0])
        raise InputError(
            f"IRI table {table.name!r} has a gap between {table.end[i]:g} m and {table.start[i + 1]:g} m "
            f"({gaps.size} gap(s)); a profile needs contiguous segments: fill the gaps (e.g. with a segment of the "
            f"mean IRI) or build one profile per contiguous run"
        )
    x0, x1 = float(table.start[0]), float(table.end[-1])
    L = x1 - x0
    if L < 11.0:
        raise InputError(f"the table covers {L:g} m; an IRI needs >= 11 m")
    if convention == "restarted" and np.any(table.lengths < 11.0):
        raise InputError("convention='restarted' needs every segment >= 11 m; use convention='continuous'")
    lmin = float(table.lengths.min())
    if lmin < 2 * h:
        raise InputError(f"the shortest segment ({lmin:g} m) is below 2 dx = {2 * h:g} m; use a smaller dx")
    bl = min(5.0, lmin / 4.0) if blend is None else float(check_real("blend", blend, "[m]"))
    if bl < 0 or bl > lmin:
        raise InputError(f"blend must be in [0, shortest segment = {lmin:g} m], got {bl:g}")
    rng = rng_from_seed(seed)
    h = L / max(1, round(L / h))  # a grid that ends exactly at the table's last end
    base = iso8608_profile(gd0=1.0, length=L, dx=h, seed=rng, band=band)
    n1, n2 = base.meta["band_cycle_per_m"]
    c_const = iri_gd_constant(band=(n1, n2), dx=h)
    slope = np.diff(base.elevation) / h  # slope on each interval [m/m] at unit level
    x = x0 + base.distance
    xm = 0.5 * (x[:-1] + x[1:])
    gains = table.iri / c_const

    def gain_profile(g: np.ndarray) -> np.ndarray:
        out = np.full(xm.size, g[0])
        for i in range(1, g.size):
            xb = table.start[i]
            if bl > 0:
                s = np.clip((xm - (xb - bl / 2)) / bl, 0.0, 1.0)
                w = 0.5 - 0.5 * np.cos(np.pi * s)
            else:
                w = (xm >= xb).astype(float)
            out = out + (g[i] - g[i - 1]) * w
        return out

    def build(g: np.ndarray) -> RoadProfile:
        z = np.concatenate([[0.0], np.cumsum(gain_profile(g) * slope) * h])
        return RoadProfile(distance=x, elevation=z, name=name or f"profile from {table.name}",
                           source=f"synthetic from IRI table {table.name!r} ({table.source})")

    def seg_iri(p: RoadProfile) -> np.ndarray:
        if convention == "continuous":
            mid, y = _rectified_slope(p, GOLDEN_CAR)
            ay = np.abs(y)
            idx = np.searchsorted(table.end, mid, side="right")
            idx = np.minimum(idx, table.n - 1)
            s = np.bincount(idx, weights=ay, minlength=table.n)
            c = np.bincount(idx, minlength=table.n)
            if np.any(c == 0):
                raise InputError("a segment has no golden-car step; use a smaller dx")
            return 1000.0 * s / c
        return np.array([iri(p.segment(a, b)) for a, b in zip(table.start, table.end, strict=False)])

    prof = build(gains)
    got = seg_iri(prof)
    used = 0
    for _ in range(iterations):
        err = _relerr(got, table.iri)
        if np.max(err) <= tol:
            break
        with np.errstate(divide="ignore", invalid="ignore"):
            fac = np.where(got > 0, table.iri / got, 1.0)
        gains = gains * fac
        prof = build(gains)
        got = seg_iri(prof)
        used += 1
    err = _relerr(got, table.iri)
    worst = int(np.argmax(err))
    if err[worst] > tol:
        warnings.warn(
            f"profile_from_iri: segment {worst} [{table.start[worst]:g}, {table.end[worst]:g}] m has IRI "
            f"{got[worst]:.4g} m/km vs table {table.iri[worst]:.4g} (relative error {err[worst]:.3g} > rtol {tol:g}) "
            f"after {used} corrections; raise iterations, use longer segments or a wider blend",
            PhysicsWarning,
            stacklevel=2,
        )
    meta = {
        "model": "ISO 8608 w=2 (white slope) profile, slope scaled per segment by g_i = IRI_i / C, raised-cosine "
                 "blends, integrated to elevation (continuous, no steps); gains corrected iteratively",
        "seed": seed if not isinstance(seed, np.random.Generator) else "Generator",
        "iri_gd_constant": c_const,
        "band_cycle_per_m": (n1, n2),
        "blend_m": bl,
        "dx_m": h,
        "convention": convention,
        "iterations_used": used,
        "max_relative_error": float(err[worst]),
        "rtol": tol,
        "segment_iri_m_per_km": got.tolist(),
        "gd0_per_segment_m3": (gains**2).tolist(),
        "psd_convention": "ISO 8608 one-sided displacement PSD Gd(n) [m^3] per cycle/m, n0 = 0.1 cycle/m",
    }
    return RoadProfile(distance=prof.distance, elevation=prof.elevation, name=prof.name, source=prof.source,
                       meta=meta)


def _relerr(got: np.ndarray, want: np.ndarray) -> np.ndarray:
    scale = np.maximum(want, 1e-3)
    return np.abs(got - want) / scale
