"""Roughness features of a profile: crests (or up-crossings) per metre and their hit frequency at a speed.

The paper's Fig. 9 plots the frequency at which a wheel meets a "roughness feature" against speed without defining
the feature; :func:`feature_density` states magspring's definition (crests of the profile band-passed to the ISO 8608
band) and :func:`feature_hit_frequency` multiplies it by the speed.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from magspring._validate import check_choice, check_nonnegative
from magspring.errors import InputError
from magspring.excitation.iso8608 import ISO8608_BAND, _band
from magspring.excitation.profile import RoadProfile
from magspring.units import UNITS

__all__ = ["feature_density", "feature_hit_frequency"]

_SPEED_UNITS = UNITS["speed"]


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
