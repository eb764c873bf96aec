"""How the report writes a number: in the paper's style, in the unit a reader would say, and as a ratio and a verdict.

:func:`fmt_num` writes one number (``0.005213``, ``10480``, ``7.812 × 10^-6``); :func:`fmt_power` a power in the unit
a person would say (``745 W``, ``5.60 mW``, ``24.3 kW``: kW only from 1000 W, mW below 1 W). The private
``_fmt_value`` writes this run's value of a published number (powers and frequencies in the reader's unit, other
quantities in the printed unit), ``_ratio`` its ratio to the printed value (a number, or the dash) and ``_verdict``
whether the printed statement holds (one of :data:`VERDICTS`). A value that a dataset lacks is "not computed"; an
input it does not record, "not recorded". :func:`road_class_label` names an ISO 8608 class with its IRI.
"""

from __future__ import annotations

import math
from typing import Any

from magspring.report import paper_values as PV

__all__ = ["EQUAL_TOLERANCE", "NOT_COMPUTED", "NOT_RECORDED", "VERDICTS", "fmt_num", "fmt_pm", "fmt_power",
           "road_class_label", "with_class_iri"]

NOT_COMPUTED = "not computed"
"""What the report shows for a value that was not computed (the study did not run, or its dataset lacks it)."""
NOT_RECORDED = "not recorded"
"""What the report shows for an input that a dataset does not record."""
_DASH = "—"
VERDICTS: tuple[str, ...] = ("holds", "fails", "within", "not comparable", _DASH)
"""The verdict column's values: a bound holds or fails; a value lies within a range (or within
:data:`EQUAL_TOLERANCE` of a printed equality) or fails it; "not comparable" for prose or a value that is text; the dash
when this run has no value."""
EQUAL_TOLERANCE = 0.10
"""Relative tolerance of the verdict "within" for a printed equality [-]: the printed numbers carry 2-4 digits and
the paper's inputs are partly unstated, so agreement to 10 % counts as agreement, anything else fails."""

Value = float | tuple[float, float] | str | None


def fmt_num(x: Any, sig: int = 4) -> str:
    """A number in the paper's style: ``0.005213``, ``10480``, ``7.812 × 10^-6`` [-].

    Parameters
    ----------
    x : float
        The number [-]; None or non-finite gives ``"not computed"``.
    sig : int, optional
        Significant digits [-].

    Returns
    -------
    str
    """
    try:
        v = float(x)
    except (TypeError, ValueError):
        return NOT_COMPUTED
    if not math.isfinite(v):
        return NOT_COMPUTED if math.isnan(v) else ("∞" if v > 0 else "-∞")
    if v == 0.0:
        return "0"
    e = math.floor(math.log10(abs(v)))
    if e < -3 or e >= 7:
        m = v / 10.0**e
        if round(abs(m), sig - 1) >= 10.0:
            m, e = m / 10.0, e + 1
        return f"{m:.{sig - 1}f} × 10^{e}"
    return f"{v:.{max(0, sig - 1 - e)}f}"


_POWER_UNITS = ((1e6, "MW"), (1e3, "kW"), (1.0, "W"), (1e-3, "mW"), (1e-6, "µW"))
_FREQ_UNITS = ((1e3, "kHz"), (1.0, "Hz"))


def _reader_unit(x: float, units: tuple[tuple[float, str], ...]) -> tuple[float, str]:
    """The unit of ``units`` (largest first) a person would say for the magnitude ``x``: (scale, name)."""
    ax = abs(x)
    for scale, name in units:
        if ax >= scale:
            return scale, name
    return units[-1]


def fmt_power(watts: Any, sig: int = 3, *, se: float | None = None) -> str:
    """A power in the unit a person would say: ``745 W``, ``16.6 W``, ``5.60 mW``, ``24.3 kW`` [-].

    kW from 1000 W, MW from 10^6 W, mW below 1 W, µW below 1 mW. With ``se``: ``"7.71 ± 0.38 W"``.

    Parameters
    ----------
    watts : float
        The power [W]; None or NaN gives ``"not computed"``.
    sig : int, optional
        Significant digits [-].
    se : float, optional
        Its standard error [W], printed in the same unit (two significant digits) when finite and positive.

    Returns
    -------
    str
    """
    try:
        w = float(watts)
    except (TypeError, ValueError):
        return NOT_COMPUTED
    if not math.isfinite(w):
        return fmt_num(w)
    if w == 0.0:
        return "0 W"
    scale, unit = _reader_unit(w, _POWER_UNITS)
    if se is not None and math.isfinite(float(se)) and se > 0:
        return fmt_pm(w / scale, float(se) / scale, unit)
    return f"{fmt_num(w / scale, sig)} {unit}"



def fmt_pm(value: float, se: float, unit: str = "") -> str:
    """``value ± se unit`` with the standard error to two significant digits and the value to the same decimal place
    (``46.6 ± 3.8 W``; the usual rounding of a measured value with its uncertainty, e.g. JCGM 100:2008 (GUM) 7.2.6)
    [-].

    Parameters
    ----------
    value : float
        The value, in the unit shown [any].
    se : float
        Its standard error, same unit; not finite or not positive prints the value alone [any].
    unit : str, optional
        Unit text appended [-].

    Returns
    -------
    str
    """
    v, e = float(value), float(se)
    if not (math.isfinite(e) and e > 0) or not math.isfinite(v):
        return f"{fmt_num(v)} {unit}".strip()
    decimals = 1 - math.floor(math.log10(e))
    if decimals < 0 or abs(v) >= 1e7 or decimals > 8:  # outside fixed-point reading: significant digits
        return f"{fmt_num(v)} ± {fmt_num(e, 2)} {unit}".strip()
    return f"{v:.{decimals}f} ± {e:.{decimals}f} {unit}".strip()

def road_class_label(letter: str, *, sig: int = 3) -> str:
    """An ISO 8608 class named with its IRI: ``"class C (IRI 8.69 m/km)"`` [-].

    The IRI is that of the class's geometric-mean level for waviness w = 2,
    :func:`magspring.excitation.iri_iso8608.iri_from_gd` of :func:`magspring.excitation.iso8608.iso8608_gd0`
    (``IRI = C sqrt(Gd(n0))``, golden car after ASTM E1926).

    Parameters
    ----------
    letter : str
        Class letter A-H [-].
    sig : int, optional
        Significant digits of the IRI [-].

    Returns
    -------
    str
    """
    from magspring.excitation.iri_iso8608 import iri_from_gd
    from magspring.excitation.iso8608 import iso8608_gd0

    c = letter.strip().upper()
    return f"class {c} (IRI {fmt_num(iri_from_gd(iso8608_gd0(c)), sig)} m/km)"


def with_class_iri(text: str) -> str:
    """``text`` with the IRI after every ISO 8608 class it names: ``class C`` -> ``class C (IRI 8.69 m/km)`` [-].

    The IRI is :func:`road_class_label`'s; a class already followed by ``(IRI`` is left as it is.

    Parameters
    ----------
    text : str
        Any text [-].

    Returns
    -------
    str
    """
    import re

    return re.sub(r"\bclass ([A-H])\b(?! \(IRI)", lambda m: road_class_label(m.group(1)), text)


def _reader(x: float, si_unit: str) -> tuple[float, str]:
    """(scale, unit) for showing an SI value ``x`` of unit ``si_unit`` to a reader."""
    if si_unit == "W":
        return _reader_unit(x, _POWER_UNITS)
    if si_unit == "Hz":
        return _reader_unit(x, _FREQ_UNITS)
    return 1.0, si_unit


def _fmt_value(v: Value, pv: PV.PaperValue, se: float | None = None) -> str:
    unit = pv.unit if pv.unit else ("" if pv.si_unit in ("", "-") else pv.si_unit)
    scale = pv.scale if pv.unit else 1.0
    if pv.si_unit in ("W", "Hz") and isinstance(v, (int, float, tuple)):
        finite = [abs(float(x)) for x in (v if isinstance(v, tuple) else (v,)) if math.isfinite(float(x))]
        scale, unit = _reader(max(finite) if finite else 1.0, pv.si_unit)
    if v is None:
        return NOT_RECORDED if pv.kind == "input" else NOT_COMPUTED
    if isinstance(v, str):
        return v
    if isinstance(v, tuple):
        lo, hi = v
        return f"{fmt_num(lo / scale, 3)}–{fmt_num(hi / scale, 3)} {unit}".strip()
    if pv.si_unit == "share":
        return f"{fmt_num(100 * v, 3)} %"
    if se is not None and math.isfinite(float(se)) and se > 0:  # a time average from random input: value ± SE
        return fmt_pm(v / scale, se / scale, unit)
    return f"{fmt_num(v / scale)} {unit}".strip()


def _span(a: float, b: float) -> str:
    """``"0.695"`` or ``"0.695–0.812"`` (one number when both ends print alike)."""
    x, y = fmt_num(a, 3), fmt_num(b, 3)
    return x if x == y else f"{x}–{y}"


def _range_of(pv: PV.PaperValue) -> tuple[float, float]:
    return pv.si, pv.si_high if pv.si_high is not None else pv.si


def _ratio(v: Value, pv: PV.PaperValue) -> str:
    """Ratio ours / printed as a number (for a range: to the nearer end when outside it), or the dash."""
    if v is None or isinstance(v, str) or pv.si is None or pv.relation == "text":
        return _DASH
    if pv.relation == "range":
        lo, hi = _range_of(pv)
        a, b = (v if isinstance(v, tuple) else (float(v), float(v)))
        if not (math.isfinite(a) and math.isfinite(b)):
            return _DASH
        if b < lo and lo > 0:
            return fmt_num(b / lo, 3)
        if a > hi and math.isfinite(hi) and hi > 0:
            return fmt_num(a / hi, 3)
        return _DASH
    x = float(v[1] if isinstance(v, tuple) else v)
    if not math.isfinite(x) or pv.si == 0:
        return _DASH
    return fmt_num(x / pv.si, 3)


def _verdict(v: Value, pv: PV.PaperValue) -> str:
    """Whether this run's value satisfies the printed statement: one of :data:`VERDICTS`."""
    if v is None:
        return _DASH
    if isinstance(v, str) or pv.si is None or pv.relation == "text":
        return "not comparable"
    if pv.relation == "range":
        lo, hi = _range_of(pv)
        a, b = (v if isinstance(v, tuple) else (float(v), float(v)))
        if not (math.isfinite(a) and math.isfinite(b)):
            return _DASH
        return "within" if a >= lo and b <= hi else "fails"
    x = float(v[1] if isinstance(v, tuple) else v)
    if not math.isfinite(x):
        return _DASH
    if pv.relation == "<":
        return "holds" if x < pv.si else "fails"
    if pv.relation == ">":
        return "holds" if x > pv.si else "fails"
    if pv.si == 0:
        return "within" if x == 0 else "fails"
    return "within" if abs(x / pv.si - 1.0) <= EQUAL_TOLERANCE else "fails"
