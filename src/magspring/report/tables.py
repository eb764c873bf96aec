"""The report's tables, built from the data as blocks of :mod:`magspring.report.blocks`.

Each published number beside this run's (one row), a study's interpretation choices and dataset, Table 3 row by
row, and the forensics ranking.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np

from magspring.report import paper_values as PV
from magspring.report.blocks import _P, _Details, _Pre, _Table
from magspring.report.lookup import _scalar
from magspring.report.numbers import _DASH, NOT_COMPUTED, _fmt_value, _ratio, fmt_num
from magspring.report.ours import Ours

_SUMMARY_HEADER = ("Where", "Quantity", "Published (as printed)", "Paper model (this run)", "Ratio",
                   "Physical model (this run)", "Ratio", "Physical bound / scale", "Notes")
_SECTION_HEADER = ("Quantity", "Published (as printed)", "Where", "Equation", "Paper model", "Ratio",
                   "Physical model", "Ratio", "Physical bound / scale")


def _row(pv: PV.PaperValue, o: Ours, *, section: bool = False) -> tuple[str, ...]:
    note = "; ".join(x for x in (o.note, pv.note) if x)
    if section:
        return (pv.quantity, pv.display, pv.ref, pv.equation, _fmt_value(o.paper, pv), _ratio(o.paper, pv),
                _fmt_value(o.physical, pv), _ratio(o.physical, pv), o.bound or _DASH)
    return (pv.ref, pv.quantity, pv.display, _fmt_value(o.paper, pv), _ratio(o.paper, pv),
            _fmt_value(o.physical, pv), _ratio(o.physical, pv), o.bound or _DASH, note or _DASH)


def _attr_text(v: Any, limit: int = 400) -> str:
    if isinstance(v, np.ndarray):
        v = v.tolist()
    s = v if isinstance(v, str) else json.dumps(v, default=str) if isinstance(v, (list, dict)) else str(v)
    return s if len(s) <= limit else s[:limit] + f" ... ({len(s)} characters)"


def _choices_blocks(ds) -> list[Any]:
    raw = ds.attrs.get("choices") if ds is not None else None
    if raw is None:
        return [_P("Interpretation choices: not recorded in the dataset.")]
    try:
        obj = json.loads(raw) if isinstance(raw, str) else raw
    except (TypeError, ValueError):
        return [_P("Interpretation choices (text):"), _Pre(str(raw))]
    if isinstance(obj, dict):
        rows = tuple((str(k), _attr_text(v, 1000)) for k, v in obj.items())
        return [_Table(("Choice", "Value"), rows, caption="Interpretation choices")]
    return [_P("Interpretation choices:"), _Pre(json.dumps(obj, indent=1, default=str))]


def _dataset_blocks(ds) -> list[Any]:
    rows = []
    for name in list(ds.coords) + list(ds.data_vars):
        da = ds[name]
        rows.append((str(name), "coordinate" if name in ds.coords else "variable", ", ".join(map(str, da.dims)),
                     str(da.attrs.get("units", "")), _attr_text(da.attrs.get("long_name", ""), 200)))
    attrs = tuple((str(k), _attr_text(v)) for k, v in ds.attrs.items() if k != "choices")
    return [_Details("Dataset: variables and attributes", (
        _Table(("Name", "Kind", "Dimensions", "Units", "Long name"), tuple(rows)),
        _Table(("Attribute", "Value"), attrs),
    ))]


def _table3_blocks(ds, d) -> list[Any]:
    from magspring.metrics.bound import propulsion_power

    rows = []
    for s, (pa, pp) in PV.TABLE3_PRINTED.items():
        sp = float(s)

        def g(name: str, scale: float = 1.0, _sp: float = sp) -> str:
            v = _scalar(ds, name, speed=_sp)
            return NOT_COMPUTED if v is None else fmt_num(v / scale)

        prop = _scalar(ds, "propulsion_power", speed=sp)
        prop = propulsion_power(sp / 3.6) if prop is None else prop
        rows.append((f"{s}", pa, g("paper_model_accel"), g("physical_a_w"), pp, g("paper_model_power", 1e3),
                     g("physical_power", 1e3), g("physical_dissipated", 1e3), g("road_bound", 1e3),
                     fmt_num(prop / 1e3)))
    return [_Table(("Speed [km/h]", "Published accel. [m/s^2]", "Paper model accel. [m/s^2]",
                    "Physical a_w [m/s^2]", "Published power [kW]", "Paper model power [kW]",
                    "Physical load power [kW]", "Physical dissipated [kW]", "Road bound [kW]",
                    "Propulsion, 1600 kg car [kW]"), tuple(rows),
                   caption="Table 3 row by row (one suspension, 400 kg)")]


def _forensics_blocks(ds) -> list[Any]:
    try:
        from magspring.studies.forensics import best_match

        b = best_match(ds)
    except Exception as exc:
        return [_P(f"Ranking {NOT_COMPUTED} ({type(exc).__name__}: {exc}).", "nc")]
    rows = tuple((str(i + 1), n, str(bad), fmt_num(score, 3)) for i, (n, bad, score) in enumerate(b.ranking[:10]))
    out = [_Table(("Rank", "Interpretation (road/power/efficiency/average)", "Invalid rows", "RMS log10 error"),
                  rows, caption="The ten best interpretations (both columns)")]
    # row by row: the best reading for both columns, and the best for each column alone (a reading can win on
    # both columns with the right magnitude and the wrong speed dependence)
    seen = set()
    for q, label in (("both", "both columns"), ("power", "power alone"), ("accel", "acceleration alone")):
        try:
            bq = b if q == "both" else best_match(ds, quantity=q)
        except Exception:  # a partial dataset: the table is left out, the ranking above stands
            continue
        if bq.name in seen:
            continue
        seen.add(bq.name)
        per = bq.per_row
        prow = []
        for j, s in enumerate(per["speed"].values):
            prow.append((fmt_num(float(s), 3), fmt_num(per["paper_accel"].values[j]),
                         fmt_num(per["accel"].values[j]), fmt_num(per["ratio_accel"].values[j], 3),
                         fmt_num(per["paper_power"].values[j] / 1e3), fmt_num(per["power"].values[j] / 1e3),
                         fmt_num(per["ratio_power"].values[j], 3)))
        out.append(_Table(("Speed [km/h]", "Published accel. [m/s^2]", "Best reading [m/s^2]", "Ratio",
                           "Published power [kW]", "Best reading [kW]", "Ratio"), tuple(prow),
                          caption=f"Best interpretation for {label}, row by row: {bq.name}"))
    return out
