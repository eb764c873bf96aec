"""ISO 2631-1 frequency weightings in both domains: the analog responses, digital filters, weighting a record.

* Weightings (ISO 2631-1:1997 Annex A): :func:`weighting_response` (complex ``H(j 2 pi f)``), :func:`weighting` (its
  modulus), :func:`wk_weighting`, :func:`wd_weighting`; parameters in :data:`WEIGHTINGS`.
* Time-domain filter: :func:`weighting_filter` designs a digital IIR filter (second-order sections) and states its
  deviation from the analog weighting; :func:`weight_signal` applies it (``method="time"``) or multiplies the
  spectrum by the exact weighting (``method="frequency"``).

Tabulated factors
-----------------
The weighting factors of ISO 2631-1 Table 3 (x1000, 3 significant figures) are reproduced by the Annex A formulas
evaluated at the **nominal** one-third-octave frequencies (1, 1.25, 1.6, ... Hz), not at the exact band centres
``10^(n/10)``: at nominal frequencies every entry agrees within its rounding (+0.05 %), at the exact centres the
deviations reach 2.6 % on the steep flanks. One entry does not fit either: Wd at 10 Hz is printed as 212 where the

References
----------
* ISO 2631-1:1997 (Annex A: weighting definitions; Table 3; 6.4).
* ISO 8041:2005, Human response to vibration - Measuring instrumentation (same weighting parameters, exact values;
  reference values at 100 rad/s, e.g. Wd 0.1261, Wc 0.5145, Wb 0.8126).
* ISO 2631-4:2001 (weighting Wb).
* A. N. Rimell, N. J. Mansfield, "Design of digital filters for frequency weightings required for risk assessments
  of workers exposed to vibration", Industrial Health 45 (2007) 512-519 (bilinear-transform implementation).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from types import MappingProxyType

import numpy as np

from magspring._validate import as_finite_array, check_choice, check_positive
from magspring.errors import InputError
from magspring.metrics._sos import bilinear_zpk, sos_response, zpk2sos

__all__ = [
    "WEIGHTINGS",
    "WeightingFilter",
    "WeightingParameters",
    "wd_weighting",
    "weight_signal",
    "weighting",
    "weighting_filter",
    "weighting_response",
    "weighting_sections",
    "wk_weighting",
]

_INF = math.inf
_Q_BUTTERWORTH = 1.0 / math.sqrt(2.0)


# ----------------------------------------------------------------------------------------------------------------
# Weighting definitions (ISO 2631-1 Annex A; exact parameters as in ISO 8041:2005)
# ----------------------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class WeightingParameters:
    """Parameters of one ISO 2631 frequency weighting (ISO 2631-1:1997 Annex A; ISO 8041:2005).

    The weighting is the product of four analog sections, with ``s = j 2 pi f`` and ``w_i = 2 pi f_i``:

    * band-limiting high-pass ``s^2 / (s^2 + w1 s / Q1 + w1^2)`` and low-pass ``w2^2 / (s^2 + w2 s / Q2 + w2^2)``,
      both Butterworth, ``Q1 = Q2 = 1/sqrt(2)``;
    * acceleration-velocity transition ``(1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)``;
    * upward step ``(1 + s/(Q5 w5) + s^2/w5^2) / (1 + s/(Q6 w6) + s^2/w6^2) * (w5/w6)^2``;

    times a gain ``K``. An infinite frequency removes the corresponding term (``f3 = inf``: numerator 1;
    ``f4 = inf``: no transition; ``f5 = f6 = inf``: no upward step).

    Parameters
    ----------
    name : str
        Weighting name, e.g. ``"Wk"`` [-].
    f1 : float
        High-pass (band-limiting) corner frequency [Hz].
    f2 : float
        Low-pass (band-limiting) corner frequency [Hz].
    f3 : float
        Transition zero frequency [Hz] (``inf``: none).
    f4 : float
        Transition pole frequency [Hz] (``inf``: no transition section).
    q4 : float
        Transition quality factor [-].
    f5 : float
        Upward-step zero frequency [Hz] (``inf``: no step).
    q5 : float
        Upward-step zero quality factor [-].
    f6 : float
        Upward-step pole frequency [Hz] (``inf``: no step).
    q6 : float
        Upward-step pole quality factor [-].
    gain : float
        Overall gain ``K`` [-].
    band : tuple of float
        Nominal frequency range of the weighting [Hz] (ISO 2631-1: 0.5-80 Hz; Wf: 0.1-0.5 Hz).
    use : str
        What the weighting is for [-].
    source : str
        Where the parameters come from [-].
    """

    name: str
    f1: float
    f2: float
    f3: float
    f4: float
    q4: float
    f5: float
    q5: float
    f6: float
    q6: float
    gain: float
    band: tuple[float, float]
    use: str
    source: str

    @property
    def critical_frequencies(self) -> tuple[float, ...]:
        """The finite corner frequencies ``f1 ... f6`` [Hz]."""
        return tuple(f for f in (self.f1, self.f2, self.f3, self.f4, self.f5, self.f6) if math.isfinite(f))


_SRC_2631 = "ISO 2631-1:1997 Annex A; exact values as tabulated in ISO 8041:2005"
WEIGHTINGS = MappingProxyType(
    {
        "Wk": WeightingParameters(
            "Wk", 0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0, (0.5, 80.0),
            "vertical (z) whole-body vibration, seated/standing/recumbent: health, comfort, perception", _SRC_2631,
        ),
        "Wd": WeightingParameters(
            "Wd", 0.4, 100.0, 2.0, 2.0, 0.63, _INF, 1.0, _INF, 1.0, 1.0, (0.5, 80.0),
            "horizontal (x, y) whole-body vibration: health, comfort, perception", _SRC_2631,
        ),
        "Wc": WeightingParameters(
            "Wc", 0.4, 100.0, 8.0, 8.0, 0.63, _INF, 1.0, _INF, 1.0, 1.0, (0.5, 80.0),
            "seat-back, x axis", _SRC_2631,
        ),
        "We": WeightingParameters(
            "We", 0.4, 100.0, 1.0, 1.0, 0.63, _INF, 1.0, _INF, 1.0, 1.0, (0.5, 80.0),
            "rotational vibration (input angular acceleration [rad/s^2])", _SRC_2631,
        ),
        "Wj": WeightingParameters(
            "Wj", 0.4, 100.0, _INF, _INF, 1.0, 3.75, 0.91, 5.32, 0.91, 1.0, (0.5, 80.0),
            "vertical vibration under the head of a recumbent person", _SRC_2631,
        ),
        "Wf": WeightingParameters(
            "Wf", 0.08, 0.63, _INF, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80, 1.0, (0.1, 0.5),
            "motion sickness, vertical (clause 9)", _SRC_2631,
        ),
        "Wb": WeightingParameters(
            "Wb", 0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.9, 4.0, 0.95, 1.024, (0.5, 80.0),
            "vertical vibration in rail vehicles (ISO 2631-4; BS 6841)",
            "ISO 2631-4:2001 Annex A; exact values (Q1 = 1/sqrt(2), K = 1.024) as in ISO 8041:2005",
        ),
    }
)
"""The available weightings by name (read-only mapping of :class:`WeightingParameters`)."""


def _params(name: str) -> WeightingParameters:
    """Look a weighting up by name (case-insensitive); unknown names list the valid ones."""
    if isinstance(name, str):
        for key, p in WEIGHTINGS.items():
            if key.lower() == name.lower():
                return p
    check_choice("weighting", name, WEIGHTINGS.keys())
    raise AssertionError("unreachable")  # pragma: no cover


def _frequencies(f) -> tuple[np.ndarray, bool]:
    arr = as_finite_array("f", f, "[Hz]")
    if np.any(arr < 0.0):
        bad = float(arr[arr < 0.0].ravel()[0])
        raise InputError(f"f must be >= 0 [Hz], got {bad!r}; the weightings are defined for non-negative frequencies")
    return arr, arr.ndim == 0


def _response(f_hz: np.ndarray, p: WeightingParameters) -> np.ndarray:
    """Analog ``H(j 2 pi f)`` of Annex A for validated frequencies [Hz] (no checks)."""
    s = 2j * np.pi * np.asarray(f_hz, dtype=np.float64)
    w1, w2 = 2 * np.pi * p.f1, 2 * np.pi * p.f2
    h = s**2 / (s**2 + w1 * s / _Q_BUTTERWORTH + w1**2)
    h = h * w2**2 / (s**2 + w2 * s / _Q_BUTTERWORTH + w2**2)
    if math.isfinite(p.f4):
        w4 = 2 * np.pi * p.f4
        num = 1.0 + s / (2 * np.pi * p.f3) if math.isfinite(p.f3) else 1.0
        h = h * num / (1.0 + s / (p.q4 * w4) + (s / w4) ** 2)
    if math.isfinite(p.f5):
        w5, w6 = 2 * np.pi * p.f5, 2 * np.pi * p.f6
        h = h * (1.0 + s / (p.q5 * w5) + (s / w5) ** 2) / (1.0 + s / (p.q6 * w6) + (s / w6) ** 2) * (w5 / w6) ** 2
    return p.gain * h


def weighting_response(f, name: str = "Wk") -> complex | np.ndarray:
    """Complex frequency response ``H(j 2 pi f)`` of an ISO 2631 weighting (ISO 2631-1:1997 Annex A).

    Parameters
    ----------
    f : array_like
        Frequency [Hz], >= 0.
    name : str, optional
        Weighting name: one of :data:`WEIGHTINGS` (``"Wk"``, ``"Wd"``, ``"Wc"``, ``"We"``, ``"Wj"``, ``"Wf"``,
        ``"Wb"``); case-insensitive [-]. Default ``"Wk"``.

    Returns
    -------
    complex or numpy.ndarray
        ``H`` [-] (acceleration in, weighted acceleration out), same shape as ``f``; a Python complex for a scalar.

    Examples
    --------
    >>> round(abs(weighting_response(1.0, "Wk")), 4)
    0.4825
    """
    p = _params(name)
    arr, scalar = _frequencies(f)
    h = _response(arr, p)
    return complex(h) if scalar else h


def weighting(f, name: str = "Wk") -> float | np.ndarray:
    """Magnitude ``|W(j 2 pi f)|`` of an ISO 2631 frequency weighting (ISO 2631-1:1997 Annex A).

    Parameters
    ----------
    f : array_like
        Frequency [Hz], >= 0.
    name : str, optional
        Weighting name (see :data:`WEIGHTINGS`), case-insensitive [-]. Default ``"Wk"``.

    Returns
    -------
    float or numpy.ndarray
        Weighting factor [-], same shape as ``f``.

    Notes
    -----
    ISO 2631-1 Table 3 lists these factors x1000 at the nominal one-third-octave frequencies, e.g. Wk: 418 at
    0.5 Hz, 482 at 1 Hz, 1039 at 5 Hz, 1054 at 6.3 Hz (maximum), 405 at 31.5 Hz; Wd: 1011 at 1 Hz, 409 at 5 Hz.
    """
    p = _params(name)
    arr, scalar = _frequencies(f)
    m = np.abs(_response(arr, p))
    return float(m) if scalar else m


def wk_weighting(f) -> float | np.ndarray:
    """Magnitude of the ISO 2631-1 weighting Wk (vertical, z axis) [-] at frequency ``f`` [Hz].

    Parameters
    ----------
    f : array_like
        Frequency [Hz], >= 0.

    Returns
    -------
    float or numpy.ndarray
        ``|Wk(j 2 pi f)|`` [-] (ISO 2631-1:1997 Annex A: f1 = 0.4, f2 = 100, f3 = f4 = 12.5 Hz, Q4 = 0.63,
        f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91).

    Examples
    --------
    >>> round(wk_weighting(5.0) * 1000)  # ISO 2631-1 Table 3: 1039
    1039
    """
    return weighting(f, "Wk")


def wd_weighting(f) -> float | np.ndarray:
    """Magnitude of the ISO 2631-1 weighting Wd (horizontal, x and y axes) [-] at frequency ``f`` [Hz].

    Parameters
    ----------
    f : array_like
        Frequency [Hz], >= 0.

    Returns
    -------
    float or numpy.ndarray
        ``|Wd(j 2 pi f)|`` [-] (ISO 2631-1:1997 Annex A: f1 = 0.4, f2 = 100, f3 = f4 = 2 Hz, Q4 = 0.63, no upward
        step).
    """
    return weighting(f, "Wd")


# ----------------------------------------------------------------------------------------------------------------
# Digital filter design
# ----------------------------------------------------------------------------------------------------------------
DESIGNS = ("auto", "matched-ls", "bilinear")
_FIT_EDGE = 0.3  # fraction of fs up to which the least-squares fit is weighted fully
_FIT_OUTSIDE = 0.05  # weight of the fit between _FIT_EDGE * fs and fs/2
_FIT_FLOOR = 0.01  # relative error where |W| >= 1 % of its peak, absolute (scaled) below
_EXTRA_ZEROS = 2  # numerator order above the number of poles (two extra FIR taps)


def _analog_zpk(p: WeightingParameters, warp_fs: float | None = None) -> tuple[np.ndarray, np.ndarray, float]:
    """Zeros, poles [rad/s] and gain of the analog weighting; corners pre-warped for ``warp_fs`` if given."""

    def w(f: float) -> float:
        if warp_fs is not None:
            f = warp_fs / math.pi * math.tan(math.pi * f / warp_fs)
        return 2 * math.pi * f

    zeros: list[complex] = [0.0, 0.0]
    poles = list(np.roots([1.0, w(p.f1) / _Q_BUTTERWORTH, w(p.f1) ** 2]))
    poles += list(np.roots([1.0, w(p.f2) / _Q_BUTTERWORTH, w(p.f2) ** 2]))
    k = p.gain * w(p.f2) ** 2
    if math.isfinite(p.f4):
        w4 = w(p.f4)
        poles += list(np.roots([1.0, w4 / p.q4, w4**2]))
        k *= w4**2
        if math.isfinite(p.f3):
            w3 = w(p.f3)
            zeros.append(-w3)
            k /= w3
    if math.isfinite(p.f5):
        w5, w6 = w(p.f5), w(p.f6)
        zeros += list(np.roots([1.0, w5 / p.q5, w5**2]))
        poles += list(np.roots([1.0, w6 / p.q6, w6**2]))
    return np.asarray(zeros, dtype=complex), np.asarray(poles, dtype=complex), float(k)


def weighting_sections(name: str = "Wk") -> np.ndarray:
    """The analog weighting ``W(s)`` (ISO 2631-1:1997 Annex A) as a cascade of second-order sections in ``s``
    [rad/s]: each row ``[b0, b1, b2, a0, a1, a2]`` is ``(b0 s^2 + b1 s + b2) / (a0 s^2 + a1 s + a2)`` and the product
    of the rows is ``W`` (a well-scaled form for a state-space realisation: no coefficient above the square of the
    highest corner).

    Parameters
    ----------
    name : str, optional
        Weighting name (:data:`WEIGHTINGS`) [-].

    Returns
    -------
    numpy.ndarray, shape (n, 6)
        The sections [SI, s and rad/s].
    """
    p = _params(name)
    z, pl, k = _analog_zpk(p)
    zs = sorted(z, key=lambda c: (abs(c.imag) == 0.0, abs(c)))  # complex pairs first, then the real ones
    ps = sorted(pl, key=lambda c: abs(c))
    poles = [ps[i:i + 2] for i in range(0, len(ps), 2)]
    rows = []
    zi = 0
    for j, pp in enumerate(poles):
        zz = zs[zi:zi + 2]
        zi += len(zz)
        b = np.real(np.poly(zz)) if zz else np.array([1.0])
        a = np.real(np.poly(pp))
        b = np.concatenate([np.zeros(3 - b.size), b])
        a = np.concatenate([np.zeros(3 - a.size), a])
        rows.append(np.concatenate([b * (k if j == 0 else 1.0), a]))
    if zi != len(zs):
        raise RuntimeError(f"weighting {name}: more zeros than poles; please report this")
    return np.array(rows)


def _design_bilinear(p: WeightingParameters, fs: float) -> np.ndarray:
    """Bilinear transform with every corner frequency pre-warped (requires all corners below fs/2)."""
    z, pl, k = _analog_zpk(p, warp_fs=fs)
    zd, pd, kd = bilinear_zpk(z, pl, k, fs)
    return zpk2sos(zd, pd, kd)


def _design_matched_ls(p: WeightingParameters, fs: float) -> np.ndarray:
    """Matched poles ``exp(p/fs)``, exact double zero at z = 1, numerator by weighted linear least squares."""
    _, pa, _ = _analog_zpk(p)
    zp = np.exp(pa / fs)
    f_lo = 1e-3 * min(p.critical_frequencies)
    f = np.unique(np.concatenate([np.geomspace(f_lo, 0.5 * fs, 1500), np.linspace(0.0, 0.5 * fs, 1501)[1:]]))
    x = np.exp(-2j * np.pi * f / fs)  # z^-1 on the unit circle
    h_a = _response(f, p)
    a_x = np.prod(1.0 - zp[None, :] * x[:, None], axis=1)  # denominator A(z^-1)
    m = len(zp) - 2 + _EXTRA_ZEROS
    basis = (1.0 - x)[:, None] ** (2 + np.arange(m + 1))[None, :]  # (1 - z^-1)^(2+k): well separated near DC
    scale = np.maximum(np.abs(h_a), _FIT_FLOOR * np.max(np.abs(h_a)))
    wt = np.where(f <= _FIT_EDGE * fs, 1.0, _FIT_OUTSIDE) / (np.abs(a_x) * scale)
    lhs = basis * wt[:, None]
    rhs = h_a * a_x * wt
    lhs_r = np.concatenate([lhs.real, lhs.imag])
    norms = np.linalg.norm(lhs_r, axis=0)
    coef, *_ = np.linalg.lstsq(lhs_r / norms, np.concatenate([rhs.real, rhs.imag]), rcond=None)
    coef = coef / norms
    # R(x) = sum_k c_k (1 - x)^k as ascending powers of x = z^-1; the numerator is (1 - x)^2 R(x)
    r = np.zeros(m + 1)
    for kk, ck in enumerate(coef):
        r[: kk + 1] += ck * np.polynomial.polynomial.polypow([1.0, -1.0], kk)
    zeros = np.concatenate([[1.0, 1.0], np.roots(r)])
    poles = np.concatenate([zp, np.zeros(len(zeros) - len(zp))])
    return zpk2sos(zeros, poles, r[0])


@dataclass(frozen=True)
class WeightingFilter:
    """A digital realisation of an ISO 2631 weighting at one sampling rate, with its measured accuracy.

    Attributes
    ----------
    weighting : str
        Weighting name [-].
    fs : float
        Sampling rate [Hz].
    design : str
        ``"matched-ls"`` or ``"bilinear"`` (the method actually used) [-].
    sos : numpy.ndarray
        Second-order sections (read-only), for :func:`scipy.signal.sosfilt` [-].
    check_band : tuple of float
        Frequency range over which ``max_error`` is measured [Hz]: the weighting's nominal band cut at fs/4.
    max_error : float
        Largest complex relative deviation ``|H_d / W - 1|`` [-] over ``check_band`` (magnitude and phase:
        0.01 is 1 % in magnitude or 0.57 degrees in phase).
    max_abs_error : float
        Largest ``|H_d - W|`` over ``0 < f <= fs/2`` relative to the peak of ``|W|`` [-] (includes the region near
        the Nyquist frequency where no causal digital filter can follow the analog phase).
    """

    weighting: str
    fs: float
    design: str
    sos: np.ndarray
    check_band: tuple[float, float]
    max_error: float
    max_abs_error: float

    def response(self, f) -> np.ndarray:
        """Complex response ``H_d(exp(j 2 pi f / fs))`` [-] of the digital filter at frequencies ``f`` [Hz].

        Parameters
        ----------
        f : float or array_like
            Frequencies [Hz].
        """
        arr, _ = _frequencies(f)
        return sos_response(self.sos, np.atleast_1d(arr), self.fs).reshape(arr.shape)


def _errors(sos: np.ndarray, p: WeightingParameters, fs: float, band: tuple[float, float]) -> tuple[float, float]:
    fb = np.geomspace(band[0], band[1], 1200)
    hb = sos_response(sos, fb, fs)
    band_err = float(np.max(np.abs(hb / _response(fb, p) - 1.0)))
    fn = np.linspace(0.0, 0.5 * fs, 2049)[1:]
    hn = sos_response(sos, fn, fs)
    peak = float(np.max(np.abs(_response(np.geomspace(1e-3, 1e3, 4001), p))))
    abs_err = float(np.max(np.abs(hn - _response(fn, p)))) / peak
    if not (math.isfinite(band_err) and math.isfinite(abs_err)):
        return math.inf, math.inf
    return band_err, abs_err


@lru_cache(maxsize=128)
def _cached_filter(name: str, fs: float, design: str) -> WeightingFilter:
    p = WEIGHTINGS[name]
    lo, hi = p.band
    band = (lo, min(hi, 0.25 * fs))
    if band[1] <= band[0]:
        raise InputError(
            f"fs = {fs!r} Hz is too low for a time-domain {name} filter: its nominal band starts at {lo:g} Hz, "
            f"above fs/4; sample at fs > {4 * lo:g} Hz (fs >= {4 * hi:g} Hz covers the whole band), or use "
            f"method='frequency'"
        )
    bilinear_ok = max(p.critical_frequencies) < 0.5 * fs
    if design == "bilinear" and not bilinear_ok:
        raise InputError(
            f"design='bilinear' needs every corner frequency of {name} below fs/2, but f = "
            f"{max(p.critical_frequencies):g} Hz >= fs/2 = {0.5 * fs:g} Hz; use design='matched-ls' or 'auto', "
            f"sample faster, or use method='frequency'"
        )
    candidates = []
    if design in ("auto", "matched-ls"):
        candidates.append(("matched-ls", _design_matched_ls(p, fs)))
    if design == "bilinear" or (design == "auto" and bilinear_ok):
        candidates.append(("bilinear", _design_bilinear(p, fs)))
    best = None
    for label, sos in candidates:
        if not np.all(np.isfinite(sos)):
            continue
        err = _errors(sos, p, fs, band)
        if best is None or err[0] < best[2][0]:
            best = (label, sos, err)
    if best is None:  # pragma: no cover - both designs failed numerically
        raise InputError(f"could not design a stable {name} filter at fs = {fs!r} Hz; use method='frequency'")
    label, sos, (band_err, abs_err) = best
    sos = np.array(sos, dtype=np.float64)
    sos.setflags(write=False)
    return WeightingFilter(name, fs, label, sos, band, band_err, abs_err)


def weighting_filter(fs: float, weighting: str = "Wk", *, design: str = "auto") -> WeightingFilter:
    """Design a causal digital IIR filter for an ISO 2631 weighting and measure how closely it follows Annex A.

    Parameters
    ----------
    fs : float
        Sampling rate [Hz], > 0.
    weighting : str, optional
        Weighting name (see :data:`WEIGHTINGS`) [-]. Default ``"Wk"``.
    design : {"auto", "matched-ls", "bilinear"}, optional
        Discretisation method (default ``"auto"``: design both where possible and keep the one with the smaller
        ``max_error``) [-].

        ``"matched-ls"`` (magspring's method): the analog poles are mapped exactly, ``z = exp(p / fs)`` (each mode
        decays and rings as in the analog filter); the double zero at z = 1 of the high-pass is kept exactly (zero
        gain at DC); the remaining numerator (two orders more than the poles, i.e. two extra delay taps) is fitted
        by weighted linear least squares to the complex analog response: relative error wherever ``|W|`` is at
        least 1 % of its peak, for ``0 < f <= 0.3 fs``; beyond, with weight 0.05 up to fs/2.

        ``"bilinear"``: the bilinear transform (as used by Rimell & Mansfield 2007), here with every corner
        frequency pre-warped to its own value; needs every corner below fs/2.

    Returns
    -------
    WeightingFilter
        The second-order sections, the method used and the measured deviation from the analog weighting.

    Notes
    -----
    Measured ``max_error`` (complex relative deviation over the nominal band cut at fs/4) for Wk:

    ======== ============ ====================================
    fs [Hz]  matched-ls   bilinear (pre-warped)
    ======== ============ ====================================
    100      2.0 %        impossible (f2 = 100 Hz >= fs/2)
    200      0.9 %        impossible (f2 = 100 Hz >= fs/2)
    256      0.5 %        43 %
    500      0.2 %        9 %
    1000     0.08 %       2.1 %
    2000     0.02 %       0.5 %
    4096     0.002 %      0.12 %
    ======== ============ ====================================

    Wd, Wc, We and Wb behave like Wk; Wj (flat up to 100 Hz) is about ten times worse with matched-ls (0.7 % at
    1 kHz). At high rates, where the least-squares fit loses conditioning (Wk near 100 kHz, Wf above about 4 kHz),
    the bilinear design is the better one and ``"auto"`` selects it. Near the Nyquist frequency no causal filter
    with real coefficients can match the analog phase; ``max_abs_error`` reports that region. The filter is cached
    per (weighting, fs, design).
    """
    fs = check_positive("fs", fs, "[Hz]")
    p = _params(weighting)
    check_choice("design", design, DESIGNS)
    return _cached_filter(p.name, fs, design)


# ----------------------------------------------------------------------------------------------------------------
# Weighting a signal
# ----------------------------------------------------------------------------------------------------------------
METHODS = ("time", "frequency")


def _signal(name: str, a, *, min_samples: int = 2) -> np.ndarray:
    arr = as_finite_array(name, a, "[m/s^2]")
    if arr.ndim != 1:
        raise InputError(
            f"{name} must be a one-dimensional time series [m/s^2], got an array of shape {arr.shape}; "
            f"pass one axis at a time"
        )
    if arr.size < min_samples:
        raise InputError(
            f"{name} is too short: {arr.size} sample(s), at least {min_samples} needed; pass a longer record"
        )
    return arr


def weight_signal(
    a,
    fs: float,
    weighting: str = "Wk",
    method: str = "time",
    *,
    design: str = "auto",
    tolerance: float = 0.01,
) -> np.ndarray:
    """Frequency-weight an acceleration record (ISO 2631-1:1997 6.4, weightings of Annex A).

    Parameters
    ----------
    a : array_like
        Acceleration time series [m/s^2], uniformly sampled, one-dimensional, finite. For ride comfort use the
        absolute acceleration of the body (DESIGN.md section 4).
    fs : float
        Sampling rate [Hz], > 0.
    weighting : str, optional
        Weighting name (see :data:`WEIGHTINGS`) [-]. Default ``"Wk"``.
    method : {"time", "frequency"}, optional
        ``"time"`` (default): a causal digital filter from :func:`weighting_filter`, as a measuring instrument
        (ISO 8041) would apply it [-]. The filter state at the start is the steady state for a signal that had been
        constant at ``a[0]`` (so a constant offset causes no start-up transient); oscillating content still
        excites a transient that decays with the 0.4 Hz high-pass (about 0.56 s time constant; use ``skip`` in
        :func:`weighted_rms` / :func:`comfort_summary` to exclude the first seconds).

        ``"frequency"``: real FFT of the record, multiplication by the exact complex weighting
        :func:`weighting_response` at every bin, inverse FFT. Exact for a periodic record, and it works at any
        ``fs``; for a non-periodic record the product is a *circular* convolution: the weighting's impulse response
        (a few seconds long for the 0.4 Hz high-pass) wraps around, so the first and last seconds mix. The mean is
        removed (W(0) = 0); at the Nyquist bin of an even-length record only the real part is kept.
    design : {"auto", "matched-ls", "bilinear"}, optional
        Filter design for ``method="time"`` (see :func:`weighting_filter`) [-].
    tolerance : float, optional
        Largest accepted ``max_error`` of the time-domain filter [-] (default 0.01, i.e. 1 %); a filter that
        deviates more raises :class:`~magspring.errors.InputError` instead of returning less accurate numbers.

    Returns
    -------
    numpy.ndarray
        Weighted acceleration ``a_w(t)`` [m/s^2], same length as ``a``.
    """
    x = _signal("a", a)
    fs = check_positive("fs", fs, "[Hz]")
    p = _params(weighting)
    check_choice("method", method, METHODS)
    check_choice("design", design, DESIGNS)
    tolerance = check_positive("tolerance", tolerance, "[-]")
    if method == "frequency":
        spec = np.fft.rfft(x)
        spec *= _response(np.fft.rfftfreq(x.size, 1.0 / fs), p)
        return np.fft.irfft(spec, n=x.size)
    filt = weighting_filter(fs, p.name, design=design)
    if filt.max_error > tolerance:
        raise InputError(
            f"the time-domain {p.name} filter at fs = {fs:g} Hz ({filt.design}) deviates from the ISO 2631-1 "
            f"weighting by up to {100 * filt.max_error:.2g} % over {filt.check_band[0]:g}-{filt.check_band[1]:g} Hz, "
            f"more than tolerance = {tolerance:g}; sample faster (fs >= 500 Hz gives <= 0.2 % for Wk), use "
            f"method='frequency', or pass a larger tolerance"
        )
    sos = np.array(filt.sos)  # writable copy: scipy's sosfilt refuses read-only buffers
    from scipy import signal  # here only: importing scipy.signal costs ~0.5 s (with scipy.stats)

    y, _ = signal.sosfilt(sos, x, zi=signal.sosfilt_zi(sos) * x[0])
    return y
