"""ISO 2631-1 exposure metrics of a weighted record (RMS, running RMS, MTVV, VDV, crest factor) and comfort bands.

* Metrics (ISO 2631-1:1997 clause 6): :func:`weighted_rms` (6.1, eq. 1), :func:`running_rms` (6.3.1, eq. 2 and its
  exponential form), :func:`mtvv` (6.3.1), :func:`vdv` (6.3.2, eq. 5), :func:`crest_factor` (6.2.1).
* Comfort scale: :data:`ISO_COMFORT_BANDS`, :func:`comfort_band` (Annex C, C.2.3); the paper's Table 1:
  :data:`PAPER_COMFORT_BANDS`, :func:`paper_comfort_band`, :func:`paper_average_acceleration`.

The weightings and the weighting of a record are in :mod:`magspring.metrics.weighting`; :mod:`magspring.metrics.comfort`
combines both for one record (:func:`~magspring.metrics.comfort.comfort_summary`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from magspring._validate import check_choice, check_nonnegative, check_positive, check_real
from magspring.errors import InputError
from magspring.metrics.weighting import _signal, weight_signal

__all__ = [
    "ISO_COMFORT_BANDS",
    "PAPER_COMFORT_BANDS",
    "ComfortBand",
    "ComfortVerdict",
    "comfort_band",
    "crest_factor",
    "mtvv",
    "paper_average_acceleration",
    "paper_comfort_band",
    "running_rms",
    "vdv",
    "weighted_rms",
]

_INF = math.inf


# ----------------------------------------------------------------------------------------------------------------
# Metrics (ISO 2631-1:1997 clause 6)
# ----------------------------------------------------------------------------------------------------------------
def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x))))


def _skip(x: np.ndarray, fs: float, skip: float) -> np.ndarray:
    skip = check_nonnegative("skip", skip, "[s]")
    n0 = round(skip * fs)
    if x.size - n0 < 2:
        raise InputError(
            f"skip = {skip!r} s leaves {max(x.size - n0, 0)} of {x.size} samples; give a skip shorter than the "
            f"record ({x.size / fs:g} s)"
        )
    return x[n0:]


def weighted_rms(
    a,
    fs: float,
    weighting: str = "Wk",
    *,
    method: str = "time",
    skip: float = 0.0,
    design: str = "auto",
    tolerance: float = 0.01,
) -> float:
    """Frequency-weighted RMS acceleration ``a_w`` (ISO 2631-1:1997 6.1, eq. 1).

    ``a_w = [ (1/T) integral_0^T a_w(t)^2 dt ]^(1/2)``, evaluated as the mean of the squared samples.

    Parameters
    ----------
    a : array_like
        Unweighted acceleration [m/s^2] (for comfort: the absolute body acceleration).
    fs : float
        Sampling rate [Hz], > 0.
    weighting : str, optional
        Weighting name (see :data:`WEIGHTINGS`) [-]. Default ``"Wk"``.
    method : {"time", "frequency"}, optional
        How to weight (see :func:`weight_signal`) [-]. Default ``"time"``.
    skip : float, optional
        Duration at the start of the weighted record left out of the average [s] (default 0), e.g. to drop the
        start-up transient of the time-domain filter.
    design : str, optional
        Filter design for ``method="time"`` (see :func:`weighting_filter`) [-].
    tolerance : float, optional
        Largest accepted deviation of the time-domain filter [-] (see :func:`weight_signal`).

    Returns
    -------
    float
        ``a_w`` [m/s^2].

    Examples
    --------
    A 1 m/s^2 amplitude sinusoid at 5 Hz gives ``|Wk(5 Hz)| / sqrt(2)``:

    >>> t = np.arange(0, 20, 1e-3)
    >>> round(weighted_rms(np.cos(2 * np.pi * 5 * t), 1000.0, method="frequency"), 4)
    0.7346
    """
    aw = weight_signal(a, fs, weighting, method, design=design, tolerance=tolerance)
    return _rms(_skip(aw, float(fs), skip))


INTEGRATIONS = ("linear", "exponential")


def running_rms(a_w, fs: float, tau: float = 1.0, *, integration: str = "linear") -> np.ndarray:
    """Running RMS of a weighted acceleration (ISO 2631-1:1997 6.3.1).

    Linear integration (eq. 2): ``a_w(t0) = [ (1/tau) integral_{t0 - tau}^{t0} a_w(t)^2 dt ]^(1/2)``, evaluated as
    the mean of the ``N = round(tau fs)`` squared samples ending at sample ``t0``; only complete windows are
    returned. Exponential integration (the alternative form in 6.3.1, as in ISO 8041 instruments):
    ``a_w(t0) = [ (1/tau) integral_{-inf}^{t0} a_w(t)^2 exp((t - t0)/tau) dt ]^(1/2)``, evaluated by the recursion
    ``m_k = alpha m_{k-1} + (1 - alpha) a_k^2``, ``alpha = exp(-1/(tau fs))`` (unit gain for a steady mean
    square), starting from ``m = 0`` before the first sample, so its first few ``tau`` read low.

    Parameters
    ----------
    a_w : array_like
        Frequency-weighted acceleration [m/s^2] (from :func:`weight_signal`).
    fs : float
        Sampling rate [Hz], > 0.
    tau : float, optional
        Integration time [s], > 0 (ISO recommends 1 s; default 1.0).
    integration : {"linear", "exponential"}, optional
        Default ``"linear"`` [-].

    Returns
    -------
    numpy.ndarray
        Running RMS [m/s^2]. Linear: ``len(a_w) - N + 1`` values, value ``i`` belonging to the window that ends
        at sample ``i + N - 1`` (time ``(i + N - 1) / fs``). Exponential: one value per sample.
    """
    fs = check_positive("fs", fs, "[Hz]")
    tau = check_positive("tau", tau, "[s]")
    check_choice("integration", integration, INTEGRATIONS)
    x = _signal("a_w", a_w, min_samples=1)
    sq = np.square(x)
    if integration == "exponential":
        alpha = math.exp(-1.0 / (tau * fs))
        from scipy import signal  # lazily: importing scipy.signal costs ~0.5 s
        ms = signal.lfilter([1.0 - alpha], [1.0, -alpha], sq)
        return np.sqrt(np.maximum(ms, 0.0))
    n = round(tau * fs)
    if n < 1:
        raise InputError(
            f"tau = {tau!r} s is shorter than one sample at fs = {fs!r} Hz; give tau >= 1/fs = {1.0 / fs:g} s"
        )
    if n > x.size:
        raise InputError(
            f"a_w is too short for a running RMS with tau = {tau!r} s: {x.size} samples ({x.size / fs:g} s), "
            f"a window needs {n}; pass a record at least tau long or a shorter tau"
        )
    c = np.concatenate([[0.0], np.cumsum(sq)])
    return np.sqrt(np.maximum((c[n:] - c[:-n]) / n, 0.0))


def mtvv(a_w, fs: float, tau: float = 1.0, *, integration: str = "linear") -> float:
    """Maximum transient vibration value, the largest running RMS (ISO 2631-1:1997 6.3.1).

    ``MTVV = max_t0 a_w(t0)`` with ``a_w(t0)`` from :func:`running_rms`.

    Parameters
    ----------
    a_w : array_like
        Frequency-weighted acceleration [m/s^2].
    fs : float
        Sampling rate [Hz], > 0.
    tau : float, optional
        Integration time [s] (default 1.0, as ISO recommends).
    integration : {"linear", "exponential"}, optional
        Running-RMS integration (default ``"linear"``) [-].

    Returns
    -------
    float
        MTVV [m/s^2]. For a steady sinusoid of frequency ``f`` and linear integration,
        ``MTVV / a_w = sqrt(1 + |sin(2 pi N)| / (2 pi N))`` with ``N = f tau`` cycles per window: exactly 1 for a
        whole number of cycles.
    """
    return float(np.max(running_rms(a_w, fs, tau, integration=integration)))


def vdv(a_w, fs: float) -> float:
    """Fourth-power vibration dose value (ISO 2631-1:1997 6.3.2, eq. 5).

    ``VDV = [ integral_0^T a_w(t)^4 dt ]^(1/4)``, evaluated as ``(sum a_k^4 / fs)^(1/4)``.

    Parameters
    ----------
    a_w : array_like
        Frequency-weighted acceleration [m/s^2].
    fs : float
        Sampling rate [Hz], > 0.

    Returns
    -------
    float
        VDV [m/s^1.75]. For ``A cos(2 pi f t)`` over a whole number of periods, ``T``: ``A (3 T / 8)^(1/4)``.
    """
    fs = check_positive("fs", fs, "[Hz]")
    x = _signal("a_w", a_w, min_samples=1)
    return float((np.sum(np.square(np.square(x))) / fs) ** 0.25)


def crest_factor(a_w) -> float:
    """Crest factor: peak over RMS of the weighted acceleration (ISO 2631-1:1997 6.2.1).

    Parameters
    ----------
    a_w : array_like
        Frequency-weighted acceleration [m/s^2].

    Returns
    -------
    float
        ``max |a_w(t)| / a_w`` [-] (``sqrt(2)`` for a sinusoid). ISO 2631-1 considers the basic RMS method normally
        sufficient for crest factors up to 9.
    """
    x = _signal("a_w", a_w, min_samples=1)
    r = _rms(x)
    if r == 0.0:
        raise InputError("crest factor is undefined for an all-zero signal (RMS = 0 m/s^2); pass a non-zero record")
    return float(np.max(np.abs(x)) / r)


# ----------------------------------------------------------------------------------------------------------------
# Comfort scale (ISO 2631-1:1997 Annex C, C.2.3) and the paper's Table 1
# ----------------------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ComfortBand:
    """One reaction band of a comfort scale.

    Attributes
    ----------
    label : str
        The reaction, e.g. ``"a little uncomfortable"`` [-].
    lower : float
        Lower limit [m/s^2].
    upper : float
        Upper limit [m/s^2] (``inf`` for the last band).
    lower_inclusive : bool
        Whether ``lower`` itself belongs to the band [-].
    upper_inclusive : bool
        Whether ``upper`` itself belongs to the band [-].
    """

    label: str
    lower: float
    upper: float
    lower_inclusive: bool = True
    upper_inclusive: bool = True

    def contains(self, value: float) -> bool:
        """Whether ``value`` [m/s^2] lies in the band.

        Parameters
        ----------
        value : float
            Acceleration [m/s^2] (weighted RMS, or the paper's mean response acceleration).
        """

        above = value >= self.lower if self.lower_inclusive else value > self.lower
        below = value <= self.upper if self.upper_inclusive else value < self.upper
        return bool(above and below)


ISO_COMFORT_BANDS: tuple[ComfortBand, ...] = (
    ComfortBand("not uncomfortable", 0.0, 0.315, True, False),
    ComfortBand("a little uncomfortable", 0.315, 0.63),
    ComfortBand("fairly uncomfortable", 0.5, 1.0),
    ComfortBand("uncomfortable", 0.8, 1.6),
    ComfortBand("very uncomfortable", 1.25, 2.5),
    ComfortBand("extremely uncomfortable", 2.0, _INF, False, False),
)
"""ISO 2631-1:1997 C.2.3 reactions to the weighted RMS acceleration (the bands overlap, as the standard prints them:
"less than 0.315 m/s^2: not uncomfortable; 0.315 to 0.63: a little uncomfortable; 0.5 to 1: fairly uncomfortable;
0.8 to 1.6: uncomfortable; 1.25 to 2.5: very uncomfortable; greater than 2: extremely uncomfortable"). "Less than"
and "greater than" are strict; the "x to y" ranges are closed."""

PAPER_COMFORT_BANDS: tuple[ComfortBand, ...] = (
    ComfortBand("Comfortable", 0.0, 0.315, True, False),
    ComfortBand("A little uncomfortable", 0.315, 0.63),
    ComfortBand("Fairly uncomfortable", 0.5, 1.0),
    ComfortBand("Uncomfortable", 0.8, 1.6),
    ComfortBand("Very uncomfortable", 1.25, 2.5),
    ComfortBand("Extremely uncomfortable", 2.0, _INF, False, False),
)
"""The paper's Table 1 ("as per ISO 2631-1"): the same limits, the first band called "Comfortable", applied to the
average response acceleration of the relative motion. The paper prints every limit as a strict inequality, which
would leave 0.315, 0.5, 0.63, ... unclassified; magspring closes them exactly as in :data:`ISO_COMFORT_BANDS`."""


@dataclass(frozen=True)
class ComfortVerdict:
    """The result of reading a value against a comfort scale.

    Attributes
    ----------
    value : float
        The value read [m/s^2].
    labels : tuple of str
        Every band containing the value, least severe first (two where the bands overlap) [-].
    primary : str
        The most severe matching band: the band with the largest lower limit not above the value (so the
        overlaps resolve upwards, e.g. 0.55 m/s^2 is primarily "fairly uncomfortable") [-].
    scale : str
        Which scale was used [-].
    quantity : str
        What the value must be for the scale to apply [-].
    """

    value: float
    labels: tuple[str, ...]
    primary: str
    scale: str
    quantity: str


def _classify(value, bands: tuple[ComfortBand, ...], scale: str, quantity: str, name: str) -> ComfortVerdict:
    v = check_real(name, value, "[m/s^2]")
    if v < 0.0:
        raise InputError(f"{name} must be >= 0 [m/s^2], got {v!r}; pass an RMS or mean absolute value")
    labels = tuple(b.label for b in bands if b.contains(v))
    return ComfortVerdict(v, labels, labels[-1], scale, quantity)


def comfort_band(a_w) -> ComfortVerdict:
    """Likely reaction to a weighted RMS acceleration, after ISO 2631-1:1997 Annex C, C.2.3.

    Parameters
    ----------
    a_w : float
        Frequency-weighted RMS acceleration [m/s^2] (or the total value of several axes, clause 6.5) of the
        absolute acceleration where the body is supported, >= 0.

    Returns
    -------
    ComfortVerdict
        ``labels``: every matching reaction (the standard's ranges overlap: 0.5-0.63, 0.8-1.0, 1.25-1.6 and
        2.0-2.5 m/s^2 each belong to two bands); ``primary``: the most severe of them.

    Notes
    -----
    The standard stresses that reactions depend on expectations (duration, activity, vehicle); the bands are an
    indication, not limits.

    Examples
    --------
    >>> v = comfort_band(0.55)
    >>> v.labels, v.primary
    (('a little uncomfortable', 'fairly uncomfortable'), 'fairly uncomfortable')
    """
    return _classify(
        a_w, ISO_COMFORT_BANDS, "ISO 2631-1:1997 Annex C, C.2.3",
        "frequency-weighted RMS of the absolute acceleration a_w [m/s^2]", "a_w",
    )


def paper_comfort_band(mean_abs_accel) -> ComfortVerdict:
    """Comfort level the paper's way: its Table 1 read against the average response acceleration.

    Parameters
    ----------
    mean_abs_accel : float
        The paper's "average response acceleration" [m/s^2], >= 0: the unweighted average magnitude of the
        relative acceleration ``y''`` of the mass (see :func:`paper_average_acceleration`).

    Returns
    -------
    ComfortVerdict
        Labels from :data:`PAPER_COMFORT_BANDS`; overlaps handled as in :func:`comfort_band`.

    Notes
    -----
    This is not the ISO 2631-1 assessment: the standard applies the same numbers to the frequency-weighted RMS of
    the absolute body acceleration (:func:`comfort_band`). For a sinusoid the mean magnitude is ``2/pi`` of the
    amplitude while the RMS is ``1/sqrt(2)``, and the weighting changes the value further (x0.48 at 1 Hz for Wk),
    so the two verdicts can differ by a band or more.
    """
    return _classify(
        mean_abs_accel, PAPER_COMFORT_BANDS, "paper Table 1 (average response acceleration)",
        "mean |y''| of the relative acceleration, unweighted [m/s^2]", "mean_abs_accel",
    )


def paper_average_acceleration(y_ddot) -> float:
    """The paper's "average response acceleration", read as the mean magnitude ``mean |y''|`` [m/s^2].

    Parameters
    ----------
    y_ddot : array_like
        Relative acceleration of the mass (paper's ``y''``) [m/s^2], one-dimensional.

    Returns
    -------
    float
        ``mean(|y''|)`` [m/s^2].

    Notes
    -----
    Chosen interpretation: the paper does not define "average"; the signed mean of an oscillation is about zero,
    so the mean magnitude is the reading that gives its reported values a meaning.
    """
    x = _signal("y_ddot", y_ddot, min_samples=1)
    return float(np.mean(np.abs(x)))
