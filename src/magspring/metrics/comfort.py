"""Ride comfort of one acceleration record after ISO 2631-1:1997 (:func:`comfort_summary`), and the comfort namespace.

What the standard evaluates
---------------------------
ISO 2631-1 judges the **frequency-weighted** acceleration ``a_w(t)`` [m/s^2] measured where the body is supported
(seat surface, floor). For a vehicle model that is the **absolute** acceleration of the sprung body (the frame
acceleration plus the relative acceleration, ``u'' + y''``), weighted with ``Wk`` for the vertical axis and ``Wd``
for the horizontal axes. The comfort reactions of Annex C (clause C.2.3) are read against the weighted RMS value
``a_w`` (or the total value of several axes, clause 6.5, which this module does not combine). The paper reproduced
by magspring labels the same numbers "Table 1" but applies them to the unweighted *average response acceleration*
of the relative motion; :func:`paper_comfort_band` applies that reading, :func:`comfort_band` the standard's
(see DESIGN.md section 4). The two are different quantities and are reported separately.

Contents
--------
* :mod:`magspring.metrics.weighting`: the weightings of Annex A (:func:`weighting_response`, :func:`weighting`,
  :func:`wk_weighting`, :func:`wd_weighting`, :data:`WEIGHTINGS`), their digital filters (:func:`weighting_filter`)
  and the weighting of a record (:func:`weight_signal`, in the time or the frequency domain).
* :mod:`magspring.metrics.exposure`: the metrics of clause 6 (:func:`weighted_rms`, :func:`running_rms`,
  :func:`mtvv`, :func:`vdv`, :func:`crest_factor`) and the comfort scales (:data:`ISO_COMFORT_BANDS`,
  :func:`comfort_band`; the paper's Table 1: :data:`PAPER_COMFORT_BANDS`, :func:`paper_comfort_band`,
  :func:`paper_average_acceleration`).
* Here: :func:`comfort_summary`, all of the above for one acceleration record. Every name of both modules is
  importable from this one too (``from magspring.metrics.comfort import weighted_rms``).

References
----------
* ISO 2631-1:1997, Mechanical vibration and shock - Evaluation of human exposure to whole-body vibration - Part 1:
  General requirements (Annex A: weighting definitions; Table 3; 6.1-6.3; Annex C, C.2.3).
* The weighting references (ISO 8041:2005, ISO 2631-4:2001, Rimell & Mansfield 2007) are listed in
  :mod:`magspring.metrics.weighting`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from magspring._validate import check_positive
from magspring.errors import InputError
from magspring.metrics.exposure import INTEGRATIONS as INTEGRATIONS
from magspring.metrics.exposure import (
    ISO_COMFORT_BANDS,
    PAPER_COMFORT_BANDS,
    ComfortBand,
    ComfortVerdict,
    _rms,
    _skip,
    comfort_band,
    crest_factor,
    mtvv,
    paper_average_acceleration,
    paper_comfort_band,
    running_rms,
    vdv,
    weighted_rms,
)
from magspring.metrics.weighting import DESIGNS as DESIGNS
from magspring.metrics.weighting import METHODS as METHODS
from magspring.metrics.weighting import (
    WEIGHTINGS,
    WeightingFilter,
    WeightingParameters,
    _params,
    _signal,
    wd_weighting,
    weight_signal,
    weighting,
    weighting_filter,
    weighting_response,
    wk_weighting,
)

__all__ = [
    "ISO_COMFORT_BANDS",
    "PAPER_COMFORT_BANDS",
    "WEIGHTINGS",
    "ComfortBand",
    "ComfortSummary",
    "ComfortVerdict",
    "WeightingFilter",
    "WeightingParameters",
    "comfort_band",
    "comfort_summary",
    "crest_factor",
    "mtvv",
    "paper_average_acceleration",
    "paper_comfort_band",
    "running_rms",
    "vdv",
    "wd_weighting",
    "weight_signal",
    "weighted_rms",
    "weighting",
    "weighting_filter",
    "weighting_response",
    "wk_weighting",
]


# ----------------------------------------------------------------------------------------------------------------
# Summary
# ----------------------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ComfortSummary:
    """ISO 2631-1 evaluation of one acceleration record (see :func:`comfort_summary`).

    Attributes
    ----------
    weighting : str
        Weighting used [-].
    method : str
        ``"time"`` or ``"frequency"`` (see :func:`weight_signal`) [-].
    duration : float
        Evaluated duration ``T`` (after ``skip``) [s].
    a_w : float
        Weighted RMS acceleration (6.1, eq. 1) [m/s^2].
    rms : float
        Unweighted RMS acceleration over the same interval (includes any mean) [m/s^2].
    peak : float
        Unweighted peak ``max |a|`` [m/s^2].
    peak_weighted : float
        Weighted peak ``max |a_w|`` [m/s^2].
    crest_factor : float
        ``peak_weighted / a_w`` (6.2.1) [-].
    mtvv : float
        Maximum transient vibration value (6.3.1, linear integration over ``tau``) [m/s^2].
    vdv : float
        Vibration dose value (6.3.2, eq. 5) [m/s^1.75].
    tau : float
        Running-RMS integration time [s].
    band : ComfortVerdict
        ISO 2631-1 C.2.3 reaction to ``a_w`` [-].
    notes : tuple of str
        ISO 2631-1 applicability checks that fired: crest factor above 9 (6.2.1), MTVV/a_w above 1.5 or
        VDV/(a_w T^(1/4)) above 1.75 (6.3.3), where the basic RMS method may underestimate the effect [-].
    """

    weighting: str
    method: str
    duration: float
    a_w: float
    rms: float
    peak: float
    peak_weighted: float
    crest_factor: float
    mtvv: float
    vdv: float
    tau: float
    band: ComfortVerdict
    notes: tuple[str, ...]

    @property
    def mtvv_ratio(self) -> float:
        """``MTVV / a_w`` [-] (6.3.3: additional evaluation advised above 1.5)."""
        return self.mtvv / self.a_w if self.a_w > 0.0 else math.inf

    @property
    def vdv_ratio(self) -> float:
        """``VDV / (a_w T^(1/4))`` [-] (6.3.3: additional evaluation advised above 1.75)."""
        return self.vdv / (self.a_w * self.duration**0.25) if self.a_w > 0.0 else math.inf


def comfort_summary(
    a,
    fs: float,
    weighting: str = "Wk",
    *,
    method: str = "time",
    tau: float = 1.0,
    skip: float = 0.0,
    design: str = "auto",
    tolerance: float = 0.01,
) -> ComfortSummary:
    """Weighted RMS, peak, crest factor, MTVV, VDV and the comfort reaction of one record (ISO 2631-1:1997).

    Parameters
    ----------
    a : array_like
        Unweighted acceleration [m/s^2]: the **absolute** acceleration of the body where the person is supported
        (DESIGN.md section 4), one axis.
    fs : float
        Sampling rate [Hz], > 0.
    weighting : str, optional
        Weighting name (default ``"Wk"``, vertical) [-].
    method : {"time", "frequency"}, optional
        How to weight (see :func:`weight_signal`) [-]. Default ``"time"``.
    tau : float, optional
        Running-RMS integration time for the MTVV [s] (default 1.0).
    skip : float, optional
        Start of the record left out of every value [s] (default 0), e.g. the filter's start-up transient.
    design : str, optional
        Filter design for ``method="time"`` (see :func:`weighting_filter`) [-].
    tolerance : float, optional
        Largest accepted deviation of the time-domain filter [-] (see :func:`weight_signal`).

    Returns
    -------
    ComfortSummary
        All values with units, the C.2.3 reaction and the applicability notes.
    """
    x = _signal("a", a)
    fs = check_positive("fs", fs, "[Hz]")
    aw = _skip(weight_signal(x, fs, weighting, method, design=design, tolerance=tolerance), fs, skip)
    raw = x[x.size - aw.size:]
    a_w = _rms(aw)
    if a_w == 0.0:
        raise InputError("the weighted acceleration is zero everywhere (a_w = 0 m/s^2); pass a non-zero record")
    cf = crest_factor(aw)
    m = mtvv(aw, fs, tau)
    v = vdv(aw, fs)
    duration = aw.size / fs
    notes = []
    if cf > 9.0:
        notes.append(f"crest factor {cf:.3g} > 9: the basic RMS method may underestimate (ISO 2631-1 6.2.1)")
    if m / a_w > 1.5:
        notes.append(f"MTVV/a_w = {m / a_w:.3g} > 1.5: report the MTVV (ISO 2631-1 6.3.3)")
    if v / (a_w * duration**0.25) > 1.75:
        notes.append(f"VDV/(a_w T^1/4) = {v / (a_w * duration**0.25):.3g} > 1.75: report the VDV (ISO 2631-1 6.3.3)")
    return ComfortSummary(
        weighting=_params(weighting).name,
        method=method,
        duration=duration,
        a_w=a_w,
        rms=_rms(raw),
        peak=float(np.max(np.abs(raw))),
        peak_weighted=float(np.max(np.abs(aw))),
        crest_factor=cf,
        mtvv=m,
        vdv=v,
        tau=float(tau),
        band=comfort_band(a_w),
        notes=tuple(notes),
    )
