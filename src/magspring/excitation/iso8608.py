"""ISO 8608 road roughness: the classes A-H, the displacement PSD, profile synthesis and the level of a profile.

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

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from magspring._validate import check_choice, check_positive, rng_from_seed
from magspring.errors import InputError
from magspring.excitation.profile import RoadProfile

__all__ = [
    "ISO8608_BAND",
    "ISO8608_CLASSES",
    "N0",
    "Iso8608Class",
    "Iso8608Estimate",
    "estimate_iso8608",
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
