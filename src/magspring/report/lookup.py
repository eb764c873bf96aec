"""Reading numbers out of a study's dataset: a variable at given coordinates, a statistic, a range, an attribute.

Every reader tolerates a missing dataset, a missing or non-numeric variable and a coordinate value that is not
there: it returns None, which the report shows as "not computed".
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from typing import Any

import numpy as np

from magspring.report.numbers import Value, fmt_num, fmt_power


def _num(ds, name: str):
    if ds is None or name not in ds.variables:
        return None
    da = ds[name]
    return da if da.dtype.kind in "iuf" else None


def _finite(x: Any) -> float | None:
    try:
        v = float(x)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def _attr(ds, *names: str) -> float | None:
    if ds is None:
        return None
    for n in names:
        if n in ds.attrs:
            v = _finite(np.asarray(ds.attrs[n]).ravel()[0]) if np.size(ds.attrs[n]) else None
            if v is not None:
                return v
    return None


def _choice(ds, key: str) -> Any:
    """A top-level entry of the dataset's ``choices`` JSON, or None."""
    raw = ds.attrs.get("choices") if ds is not None else None
    try:
        obj = json.loads(raw) if isinstance(raw, str) else raw
    except (TypeError, ValueError):
        return None
    return obj.get(key) if isinstance(obj, dict) else None


def _pick(da, **sel):
    """``da`` at the given coordinate values (numeric: to 1e-6), or None."""
    if da is None:
        return None
    for dim, val in sel.items():
        if dim not in da.dims:
            continue
        coord = da[dim].values
        if coord.dtype.kind in "iuf" and isinstance(val, (int, float)):
            idx = np.flatnonzero(np.abs(coord.astype(float) - float(val)) < 1e-6)
        else:
            idx = np.flatnonzero(coord.astype(str) == str(val))
        if not idx.size:
            return None
        da = da.isel({dim: int(idx[0])})
    return da


def _scalar(ds, name: str, **sel) -> float | None:
    da = _pick(_num(ds, name), **sel)
    if da is None or da.ndim != 0:
        return None
    return _finite(da.values)


def _series(ds, name: str, **sel) -> np.ndarray | None:
    da = _pick(_num(ds, name), **sel)
    if da is None:
        return None
    v = np.asarray(da.values, dtype=float).ravel()
    return v if np.isfinite(v).any() else None


def _stat(ds, name: str, fn: Callable[[np.ndarray], float], **sel) -> float | None:
    v = _series(ds, name, **sel)
    if v is None:
        return None
    v = v[np.isfinite(v)]
    return _finite(fn(v)) if v.size else None


def _range(ds, name: str, **sel) -> tuple[float, float] | None:
    v = _series(ds, name, **sel)
    if v is None:
        return None
    v = v[np.isfinite(v)]
    return (float(v.min()), float(v.max())) if v.size else None


def _coord_range(ds, name: str) -> tuple[float, float] | None:
    if ds is None or name not in ds.coords or ds[name].dtype.kind not in "iuf" or ds[name].size == 0:
        return None
    v = np.asarray(ds[name].values, dtype=float)
    return float(np.nanmin(v)), float(np.nanmax(v))


CONSTANT_WITHIN = 0.01
"""A series whose spread (max - min) is below this fraction of its largest magnitude is called constant [-]."""


def _trend_word(y: np.ndarray) -> str:
    """``"increases"``, ``"decreases"``, ``"not monotone"`` or ``"constant within x %"`` for the series ``y``."""
    top = float(np.max(np.abs(y)))
    spread = float(np.max(y) - np.min(y)) / top if top > 0 else 0.0
    if spread < CONSTANT_WITHIN:
        return f"constant within {fmt_num(max(100 * spread, 1e-3), 1)} %" if spread > 0 else "constant"
    d = np.diff(y)
    return "increases" if np.all(d >= 0) else "decreases" if np.all(d <= 0) else "not monotone"


def _trend(ds, name: str) -> Value:
    da = _num(ds, name)
    if da is None or "mass" not in da.dims:
        return None
    parts = []
    speeds = [s.item() for s in ds["speed"].values] if "speed" in da.dims else [None]
    for s in speeds:
        y = np.asarray((da.sel(speed=s) if s is not None else da).values, dtype=float).ravel()
        y = y[np.isfinite(y)]
        if y.size < 2:
            continue
        parts.append(f"{_trend_word(y)} ({fmt_power(y[0])}→{fmt_power(y[-1])})"
                     + (f" at {s:g} km/h" if s is not None else ""))
    return "; ".join(parts) if parts else None


def _share_below(ds, name: str, thr: float) -> float | None:
    v = _series(ds, name)
    if v is None:
        return None
    v = v[np.isfinite(v)]
    return float(np.mean(v < thr)) if v.size else None


def _hit_range(ds) -> Value:
    da = _num(ds, "hit_frequency")
    if da is None:
        return None
    v = np.asarray(da.values, dtype=float)
    v = v[np.isfinite(v)]
    return (float(v.min()), float(v.max())) if v.size else None


def _fig3_spread(ds, magnetic: str) -> float | None:
    """(max - min) / max of the second-order, Duffing and ``magnetic`` curves at x = 0.25 [-]."""
    f = _num(ds, "force") if ds is not None else None
    if f is None or "x" not in f.dims or "spring" not in f.dims:
        return None
    try:
        at = f.sel(x=0.25, method="nearest")
        vals = np.array([float(at.sel(spring=n)) for n in ("second_order", "duffing", magnetic)])
    except (KeyError, ValueError, TypeError):
        return None
    if not (np.all(np.isfinite(vals)) and np.max(np.abs(vals)) > 0):
        return None
    return float((vals.max() - vals.min()) / np.max(np.abs(vals)))


def _spacing(ds) -> dict[str, tuple[float, float]] | None:
    """Feature spacing implied by each definition of Fig. 9: speed / hit frequency, (min, max) over speeds [m]."""
    da = _num(ds, "hit_frequency")
    if da is None or "speed" not in da.dims:
        return None
    v = np.asarray(ds["speed"].values, dtype=float) / 3.6  # the study's speeds are km/h
    out: dict[str, tuple[float, float]] = {}
    defs = [str(x) for x in ds["definition"].values] if "definition" in da.dims else [""]
    for name in defs:
        f = np.asarray((da.sel(definition=name) if name else da).values, dtype=float).ravel()
        ok = np.isfinite(f) & (f > 0) & np.isfinite(v)
        if ok.any():
            s = v[ok] / f[ok]
            out[name] = (float(s.min()), float(s.max()))
    return out or None


def _paper_spacing() -> tuple[float, float]:
    """Feature spacing the paper's 0.1-10 Hz over its 1-130 km/h implies: (V_min / f_min, V_max / f_max) [m]."""
    from magspring.report import paper_values as PV

    f, v = PV.get("sec31.freq"), PV.get("fig9.speeds")
    return (v.si / 3.6) / f.si, (v.si_high / 3.6) / f.si_high


def _fig3_at_full(ds) -> dict[str, tuple[float, float]] | None:
    """Each spring's normalised force at its largest finite compression: name -> (x, force) [-]."""
    f = _num(ds, "force") if ds is not None else None
    if f is None or "x" not in f.dims or "spring" not in f.dims:
        return None
    x = np.asarray(ds["x"].values, dtype=float)
    out = {}
    for name in (str(s) for s in ds["spring"].values):
        y = np.asarray(f.sel(spring=name).values, dtype=float)
        ok = np.flatnonzero(np.isfinite(y) & np.isfinite(x))
        if ok.size:
            i = ok[np.argmax(x[ok])]
            out[name] = (float(x[i]), float(y[i]))
    return out or None
