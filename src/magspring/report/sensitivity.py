"""The road-input sensitivity section: the table of :func:`magspring.studies.paper_sensitivity.band_sensitivity`.

Every number comes from the study's dataset: for each case (band edge, spacing, at-speed recipe) and speed the
paper model's Eq. (11) power and mean ``|y''|``, the quarter car's load power and a_w, each with its ratio to the
base case (Table 3's road), then what the spread means and the speed law of the paper model's acceleration.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from magspring.report.blocks import _H, _P, _Table
from magspring.report.numbers import NOT_COMPUTED, fmt_num

__all__ = ["COLUMNS_ARE", "sensitivity_blocks"]

COLUMNS_ARE = "the paper's equations with magspring's road input"
"""What the paper-model road columns (Table 3, Figs. 10-11, Fig. 13) are."""

_HEADER = ("Case", "Band [cycle/m]", "dx [m]", "At speed", "Speed [km/h]", "Paper model power [W]", "Ratio",
           "Paper model mean |y''| [m/s^2]", "Ratio", "Physical load power [W]", "Ratio", "Physical a_w [m/s^2]",
           "Ratio")


def _at_speed_text(raw: Any) -> str:
    try:
        kw = json.loads(str(raw))
    except ValueError:
        return str(raw)
    return ", ".join(f"{k} = {v}" for k, v in kw.items()) if kw else "defaults"


def _cell(ds, name: str, case: str, model: str, speed: float, sig: int = 4) -> str:
    if name not in ds:
        return NOT_COMPUTED
    return fmt_num(float(ds[name].sel(case=case, model=model, speed=speed).values), sig)


def _g(x: Any) -> str:
    """A short number (``0.011``, ``2.83``, ``0.0625``), or ``not computed``."""
    try:
        v = float(x)
    except (TypeError, ValueError):
        return NOT_COMPUTED
    return f"{v:.4g}" if math.isfinite(v) else NOT_COMPUTED


def _band(ds, case: str) -> str:
    lo, hi = (float(ds[c].sel(case=case).values) for c in ("band_low", "band_high"))
    return f"{_g(lo)}-{_g(hi)}"


def _spread(ds, model: str, speed: float, rows) -> float:
    v = np.asarray(ds["power"].sel(model=model, speed=speed).values, float)[rows]
    v = v[np.isfinite(v) & (v > 0)]
    return float(v.max() / v.min()) if v.size >= 2 else math.nan


def sensitivity_blocks(ds) -> list[Any]:
    """The sensitivity table and what it says, as report blocks.

    Parameters
    ----------
    ds : xarray.Dataset
        Output of :func:`magspring.studies.paper_sensitivity.band_sensitivity` [-].

    Returns
    -------
    list
        Blocks of :mod:`magspring.report.blocks` [-].
    """
    need = ("case", "model", "speed")
    if ds is None or any(d not in ds.dims for d in need) or "power" not in ds:
        return [_P(f"Sensitivity table {NOT_COMPUTED}: the dataset lacks its case, model or speed axis.", "nc")]
    base = str(ds.attrs.get("base_case", str(ds["case"].values[0])))
    band0 = str(ds.attrs.get("base_band_cycles_per_m", _band(ds, base)))
    out: list[Any] = [_H(3, "Road-input sensitivity"), _P(
        f"The paper-model columns of Table 3, Figs. 10-11 and Fig. 13 are {COLUMNS_ARE}, not a check of the "
        f"paper's arithmetic: the paper states no profile band, sample spacing or interpolation, and the soft "
        f"paper-n52 magnets pass the road's acceleration straight into y'' and Eq. (11). Every such row uses the "
        f"ISO 8608 band {band0} cycle/m, dx {_g(ds.attrs.get('base_dx_m'))} m and RoadProfile.at_speed's "
        f"defaults (the base case below); the table shows what each unstated choice does.")]
    rows = []
    speeds = [float(s) for s in ds["speed"].values]
    for case in (str(c) for c in ds["case"].values):
        for s in speeds:
            rows.append((case, _band(ds, case), _g(ds["dx"].sel(case=case).values),
                         _at_speed_text(ds["at_speed"].sel(case=case).values) if "at_speed" in ds.coords else "",
                         fmt_num(s, 3),
                         _cell(ds, "power", case, "paper", s), _cell(ds, "power_ratio", case, "paper", s, 3),
                         _cell(ds, "accel", case, "paper", s), _cell(ds, "accel_ratio", case, "paper", s, 3),
                         _cell(ds, "power", case, "physical", s), _cell(ds, "power_ratio", case, "physical", s, 3),
                         _cell(ds, "a_w", case, "physical", s), _cell(ds, "a_w_ratio", case, "physical", s, 3)))
    out.append(_Table(_HEADER, tuple(rows), caption=f"Road-input sensitivity (ratios to the base case: {base})"))
    if "choice" in ds.coords:
        band_rows = np.asarray(ds["choice"].values).astype(str) == "band x spacing"
        hi = np.asarray(ds["band_high"].values, float)
        fhop = ds.attrs.get("physical_wheel_hop_frequency_Hz")
        for s in speeds:
            text = (f"At {_g(s)} km/h the band's upper edge alone ({_g(hi[band_rows].min())} to "
                    f"{_g(hi[band_rows].max())} cycle/m) moves the paper-model power by a factor "
                    f"{fmt_num(_spread(ds, 'paper', s, band_rows), 3)} and the quarter car's load power by "
                    f"{fmt_num(_spread(ds, 'physical', s, band_rows), 3)}")
            if fhop is not None:
                n_hop = float(fhop) / (s / 3.6)
                past = band_rows & (hi >= 2 * n_hop)
                if past.sum() >= 2:
                    text += (f"; with the band past twice the wheel-hop wavenumber ({fmt_num(float(fhop), 3)} Hz / v "
                             f"= {fmt_num(n_hop, 3)} cycle/m) the quarter car's moves by "
                             f"{fmt_num(100 * (_spread(ds, 'physical', s, past) - 1), 2)} % and the paper "
                             f"model's by a factor {fmt_num(_spread(ds, 'paper', s, past), 3)}")
            out.append(_P(text + "."))
    law = [("road acceleration, derived (ISO 8608, band fixed in distance)", "derived_road_accel_exponent"),
           ("road acceleration, simulated (mean |z''|)", "fitted_road_accel_exponent"),
           ("paper model, linear response with tangent damping, derived (RMS)", "derived_linear_response_exponent"),
           ("paper model, tangent damping, simulated (RMS)", "fitted_tangent_rms_exponent"),
           ("paper model, linear response with Eq. 9's damping at the static gap, derived (RMS)",
            "derived_linear_response_exponent_eq9"),
           ("paper model as in Table 3 (Eq. 9 damping), simulated (mean |y''|)", "fitted_paper_accel_exponent"),
           ("paper model as in Table 3 (Eq. 9 damping), simulated (RMS)", "fitted_paper_rms_exponent")]
    lrows = tuple((what, fmt_num(ds.attrs.get(key), 3)) for what, key in law if key in ds.attrs)
    if lrows:
        sp = ", ".join(fmt_num(float(v), 3) for v in ds["law_speed"].values) if "law_speed" in ds.coords else ""
        out.append(_Table(("Acceleration law a ~ v^p", "p [-]"), lrows,
                          caption=f"Speed law of the acceleration on the base road (speeds {sp} km/h)"))
    if ds.attrs.get("speed_law_explanation"):
        out.append(_P(str(ds.attrs["speed_law_explanation"])))
    return out
