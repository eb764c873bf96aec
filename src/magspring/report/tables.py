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
from magspring.report.numbers import _DASH, NOT_COMPUTED, _fmt_value, _ratio, _verdict, fmt_num, fmt_pm, fmt_power
from magspring.report.ours import Ours

_SUMMARY_HEADER = ("Where", "Quantity", "Published (as printed)", "Paper model (this run)", "Ratio", "Verdict",
                   "Physical model (this run)", "Ratio", "Verdict", "Physical bound / scale", "Notes")
_SECTION_HEADER = ("Quantity", "Published (as printed)", "Where", "Equation", "Paper model", "Ratio", "Verdict",
                   "Physical model", "Ratio", "Verdict", "Physical bound / scale")
RATIO_COLUMNS = (4, 7)
"""Columns of :data:`_SUMMARY_HEADER` that hold a ratio (a number or the dash) [-]."""
VERDICT_COLUMNS = (5, 8)
"""Columns of :data:`_SUMMARY_HEADER` that hold a verdict (:data:`magspring.report.numbers.VERDICTS`) [-]."""


def _row(pv: PV.PaperValue, o: Ours, *, section: bool = False) -> tuple[str, ...]:
    note = "; ".join(x for x in (o.note, pv.note) if x)
    ours = (_fmt_value(o.paper, pv, o.paper_se), _ratio(o.paper, pv), _verdict(o.paper, pv),
            _fmt_value(o.physical, pv, o.physical_se), _ratio(o.physical, pv), _verdict(o.physical, pv))
    if section:
        return (pv.quantity, pv.display, pv.ref, pv.equation, *ours, o.bound or _DASH)
    return (pv.ref, pv.quantity, pv.display, *ours, o.bound or _DASH, note or _DASH)


def _attr_text(v: Any, limit: int = 400) -> str:
    if isinstance(v, np.ndarray):
        v = v.tolist()
    s = v if isinstance(v, str) else json.dumps(v, default=str) if isinstance(v, (list, dict)) else str(v)
    return s if len(s) <= limit else s[:limit] + f" ... ({len(s)} characters)"


def _plain(v: Any) -> str:
    """A choice's value as a reader writes it: numbers in the report's style, lists joined, booleans as yes/no."""
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.6g}" if v == 0 or 1e-3 <= abs(v) < 1e7 else fmt_num(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, (list, tuple)):
        return ", ".join(_plain(x) for x in v) if v else "none"
    if v is None:
        return "none"
    return _attr_text(v, 1000)


_KEY_UNITS = (("_N_s_per_m", "N s/m"), ("_N_per_m", "N/m"), ("_H_per_m", "H/m"), ("_m_per_km", "m/km"),
              ("_m2_s4_per_Hz", "(m/s^2)^2/Hz"), ("_g2_per_Hz", "g^2/Hz"), ("_m_s2", "m/s^2"), ("_km_h", "km/h"),
              ("_kmh", "km/h"), ("_per_m", "1/m"), ("_m3", "m^3"), ("_Hz", "Hz"), ("_kg", "kg"), ("_m", "m"),
              ("_s", "s"), ("_T", "T"), ("_W", "W"), ("_N", "N"))


def _key_text(k: str) -> str:
    """A choice's key as words with its unit: ``radius_m`` -> ``radius [m]``."""
    for suffix, unit in _KEY_UNITS:
        if k.endswith(suffix) and len(k) > len(suffix):
            return f"{k[:-len(suffix)].replace('_', ' ')} [{unit}]"
    return k.replace("_", " ")


def _choice_rows(obj: dict, prefix: str = "") -> list[tuple[str, str]]:
    """Key-value rows of a choices mapping; nested mappings become ``outer: inner`` keys."""
    rows: list[tuple[str, str]] = []
    for k, v in obj.items():
        key = f"{prefix}{_key_text(str(k))}"
        if isinstance(v, dict) and v:
            rows.extend(_choice_rows(v, key + ": "))
        else:
            rows.append((key, _plain(v)))
    return rows


def _choices_blocks(ds) -> list[Any]:
    raw = ds.attrs.get("choices") if ds is not None else None
    if raw is None:
        return [_P("Interpretation choices: not recorded in the dataset.")]
    try:
        obj = json.loads(raw) if isinstance(raw, str) else raw
    except (TypeError, ValueError):
        return [_P("Interpretation choices (text):"), _Pre(str(raw))]
    if isinstance(obj, dict):
        return [_Table(("Choice", "Value"), tuple(_choice_rows(obj)), caption="Interpretation choices")]
    if isinstance(obj, list):
        return [_Table(("Choice", "Value"), tuple((str(i + 1), _plain(x)) for i, x in enumerate(obj)),
                       caption="Interpretation choices")]
    return [_Table(("Choice", "Value"), (("choice", _plain(obj)),), caption="Interpretation choices")]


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

        def g(name: str, _sp: float = sp) -> str:
            v, se = _scalar(ds, name, speed=_sp), _scalar(ds, f"{name}_se", speed=_sp)
            if v is None:
                return NOT_COMPUTED
            return fmt_pm(v, se) if se is not None else fmt_num(v)

        def w(name: str, _sp: float = sp) -> str:
            v, se = _scalar(ds, name, speed=_sp), _scalar(ds, f"{name}_se", speed=_sp)
            if v is None:
                return NOT_COMPUTED
            return fmt_power(v, se=se)

        prop = _scalar(ds, "propulsion_power", speed=sp)
        prop = propulsion_power(sp / 3.6) if prop is None else prop
        rows.append((f"{s}", pa, g("paper_model_accel"), g("physical_a_w"), pp, w("paper_model_power"),
                     w("physical_power"), w("physical_dissipated"), w("road_bound"), w("road_bound_realised"),
                     fmt_power(prop)))
    return [_Table(("Speed [km/h]", "Published accel. [m/s^2]", "Paper model accel. [m/s^2]",
                    "Physical a_w [m/s^2]", "Published power [kW]", "Paper model power", "Physical load power",
                    "Physical dissipated", "Road bound (nominal level)", "Road bound (realised spectrum)",
                    "Propulsion, 1600 kg car"), tuple(rows),
                   caption="Table 3 row by row (one suspension, 400 kg; the published columns as printed; ± the "
                           "batch-means standard error of a time average, conservative on this road). The nominal "
                           "road bound takes the length-weighted mean level of the IRI table's segments; on this "
                           "IRI-conditioned road it is approximate, and the bound of the realised spectrum is "
                           "given beside it")]


def _forensics_blocks(ds) -> list[Any]:
    try:
        from magspring.studies.forensics import best_match, rms_log10_score

        b = best_match(ds)
        bests = {q: (b if q == "both" else best_match(ds, quantity=q)) for q in ("both", "accel", "power")}
    except Exception as exc:
        return [_P(f"Ranking {NOT_COMPUTED} ({type(exc).__name__}: {exc}).", "nc")]

    def val(name: str, var: str) -> Any:
        if var not in ds:
            return None
        v = ds[var].sel(interpretation=name).values
        return v.item() if hasattr(v, "item") else v

    def grid_cells(name: str) -> tuple[str, ...]:
        reading = val(name, "reading")
        fn, rule, spc = val(name, "natural_frequency_Hz"), val(name, "damping_rule"), val(name, "feature_spacing_m")
        return (str(reading if reading is not None else name), _DASH if fn is None else fmt_num(fn, 3),
                _DASH if rule is None else str(rule),
                _DASH if spc is None or not np.isfinite(float(spc)) else fmt_num(spc, 3))

    def scores(name: str) -> tuple[str, ...]:
        ra = np.asarray(ds["ratio_accel"].sel(interpretation=name).values, dtype=float)
        rp = np.asarray(ds["ratio_power"].sel(interpretation=name).values, dtype=float)
        both = rms_log10_score(np.r_[ra, rp], np.ones(ra.size + rp.size))
        return tuple(fmt_num(x, 3) for x in (both, rms_log10_score(ra, np.ones(ra.size)),
                                             rms_log10_score(rp, np.ones(rp.size))))

    def n_fit(name: str) -> str:
        v = val(name, "n_fitted")
        return str(int(v)) if v is not None else "0"

    def axis(key: str) -> str:
        try:
            vals = json.loads(ds.attrs[key])
        except (TypeError, ValueError):
            return str(ds.attrs[key])
        return ", ".join("the model's own" if v == "model" else "Eq. 9" if v == "eq9" else fmt_num(v, 3)
                         for v in vals)

    out: list[Any] = []
    if "grid_natural_frequencies_Hz" in ds.attrs:
        f0 = ds.attrs.get("model_natural_frequency_Hz")
        out.append(_P(
            f"Searched: {ds.sizes.get('interpretation', 0)} combinations = {ds.attrs.get('n_interpretations', '?')} "
            f"interpretations x natural frequency of the magnet stack [Hz]: {axis('grid_natural_frequencies_Hz')}"
            + (f" (the model's own: {fmt_num(f0, 3)} Hz)" if f0 is not None else "")
            + f" x damping rule (Eq. 9 as printed, or a damping ratio as constant damping): "
            f"{axis('grid_damping_rules')} x feature spacing [m] (the feature readings only): "
            f"{axis('grid_feature_spacings_m')}; at {ds.sizes.get('speed', 0)} of the printed speeds. Each grid axis "
            "searched with more than one value counts as one fitted parameter. Score: the RMS over the speeds of "
            "log10(model / printed) [decades], per column and over both columns together."))
    head = ("Interpretation (road/power/efficiency/average)", "Natural frequency [Hz]", "Damping rule",
            "Feature spacing [m]", "Parameters fitted", "Invalid rows", "Score, both [decades]",
            "Score, accel. [decades]", "Score, power [decades]")
    # the parameters fitted for one column are the grid axes that enter it; ties are combinations with the same
    # score (readings that do not enter the column scored)
    rows = tuple((label, *grid_cells(bests[q].name), str(bests[q].n_fitted), str(bests[q].n_invalid),
                  *scores(bests[q].name), str(bests[q].n_tied))
                 for q, label in (("both", "both columns"), ("accel", "acceleration"), ("power", "power")))
    out.append(_Table(("Best for", *head, "Combinations with this score"), rows,
                      caption="The best reading per column and for both, with its fitted parameters"))
    top = tuple((str(i + 1), *grid_cells(n), n_fit(n), str(bad), *scores(n))
                for i, (n, bad, _score) in enumerate(b.ranking[:10]))
    out.append(_Table(("Rank", *head), top, caption="The ten best combinations (both columns)"))
    # row by row: the best reading for both columns, and the best for each column alone (a reading can win on
    # both columns with the right magnitude and the wrong speed dependence)
    seen = set()
    for q, label in (("both", "both columns"), ("power", "power alone"), ("accel", "acceleration alone")):
        bq = bests[q]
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
