"""How the report writes a number: in the paper's style, in the printed unit, and as a ratio to the printed value.

:func:`fmt_num` writes one number (``0.005213``, ``10480``, ``7.812 × 10^-6``); the private ``_fmt_value`` writes this
run's value of a published number in that number's printed unit, and ``_ratio`` its ratio to the printed value with
the verdict of a bound or a range. A value that a dataset lacks is "not computed"; an input it does not record, "not
recorded".
"""

from __future__ import annotations

import math
from typing import Any

from magspring.report import paper_values as PV

__all__ = ["NOT_COMPUTED", "NOT_RECORDED", "fmt_num"]

NOT_COMPUTED = "not computed"
"""What the report shows for a value that was not computed (the study did not run, or its dataset lacks it)."""
NOT_RECORDED = "not recorded"
"""What the report shows for an input that a dataset does not record."""
_DASH = "—"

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


def _fmt_value(v: Value, pv: PV.PaperValue) -> str:
    unit = pv.unit if pv.unit else ("" if pv.si_unit in ("", "-") else pv.si_unit)
    scale = pv.scale if pv.unit else 1.0
    if v is None:
        return NOT_RECORDED if pv.kind == "input" else NOT_COMPUTED
    if isinstance(v, str):
        return v
    if isinstance(v, tuple):
        lo, hi = v
        return f"{fmt_num(lo / scale, 3)}–{fmt_num(hi / scale, 3)} {unit}".strip()
    if pv.si_unit == "share":
        return f"{fmt_num(100 * v, 3)} %"
    return f"{fmt_num(v / scale)} {unit}".strip()


def _ratio(v: Value, pv: PV.PaperValue) -> str:
    """Ratio ours / printed, with the verdict of a bound or a range."""
    if v is None or isinstance(v, str) or pv.si is None or pv.relation == "text":
        return _DASH
    if pv.relation == "range":
        lo, hi = pv.si, pv.si_high if pv.si_high is not None else pv.si
        a, b = (v if isinstance(v, tuple) else (float(v), float(v)))
        if not (math.isfinite(a) and math.isfinite(b)):
            return _DASH
        if a >= lo and b <= hi:
            return "within"
        if b < lo:
            return "below"
        if a > hi:
            return "above"
        return "overlaps"
    x = float(v[1] if isinstance(v, tuple) else v)
    if not math.isfinite(x) or pv.si == 0:
        return _DASH
    r = fmt_num(x / pv.si, 3)
    if pv.relation == "<":
        return f"{r} ({'holds' if x < pv.si else 'fails'})"
    if pv.relation == ">":
        return f"{r} ({'holds' if x > pv.si else 'fails'})"
    return r
