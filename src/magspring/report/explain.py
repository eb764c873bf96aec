"""Why this run's numbers differ from the paper's: one paragraph per study (:func:`explanation`), and the findings.

Each paragraph states facts measured by the magspring team, each with where it comes from, and this run's own
numbers where the datasets have them. :func:`findings` gives the sentences the report opens with: each one a number
measured in this run beside what the paper prints, what the paper's equations give in magspring and what physics
allows, all read from the datasets; a finding whose study did not run is left out.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from magspring.report.lookup import (
    _attr,
    _choice,
    _fig3_at_full,
    _fig3_spread,
    _hit_range,
    _paper_spacing,
    _scalar,
    _series,
    _share_below,
    _spacing,
    _stat,
    _trend,
)
from magspring.report.numbers import NOT_COMPUTED, _span, fmt_num, fmt_power, road_class_label

__all__ = ["Finding", "explanation", "findings"]


def _fig3_text(ds) -> str:
    extra = ""
    s_exact, s_eq1 = _fig3_spread(ds, "magnetic"), _fig3_spread(ds, "magnetic_eq1")
    if s_exact is not None:
        extra = (f" In this run the second-order, Duffing and exact magnetic curves differ by {100 * s_exact:.0f} % "
                 f"of the largest of them at x = 0.25" + (f" ({100 * s_eq1:.0f} % with the magnetic curve of Eq. (1) "
                                                           f"as printed)" if s_eq1 is not None else "")
                 + " (the paper: \"roughly equivalent\" within 25 % of normalised displacement).")
    return ("Fig. 3 compares normalised force shapes, so its curves carry no physical scale. The magnetic curve "
            "rests on the paper's Eq. (1), which prints +2/(y+h)^2 where the dipole law between coaxial cylinders "
            "(Vokoun et al., 2009) has -2/(y+h)^2; both dipole forms diverge at contact, whereas the exact "
            "surface-charge model of two cylinders is finite at contact (magspring.physics.magnets, checked "
            "against magpylib in tests/test_magnets_magpylib.py)." + _fig3_full_text(ds) + extra)


def _fig3_full_text(ds) -> str:
    """What the data say about the \"exceptionally high restoring force\": exact magnets vs polynomial springs."""
    full = _fig3_at_full(ds)
    if not full or "magnetic" not in full:
        return f" The force at full compression is {NOT_COMPUTED} (no exact magnetic curve in this run)."
    xm, fm = full["magnetic"]
    poly = {k: full[k] for k in ("second_order", "duffing") if k in full}
    if not poly:
        return f" In this run the exact magnets reach {fmt_num(fm, 3)} at x = {fmt_num(xm, 3)}."
    top = max(f for _, f in poly.values())
    label = {"second_order": "second-order", "duffing": "Duffing"}
    ptxt = " and ".join(f"{fmt_num(f, 3)} ({label[k]}, x = {x:g})" for k, (x, f) in poly.items())
    head = (f" In this run the exact magnets reach {fmt_num(fm, 3)} at the largest compression x = {xm:g}, "
            f"against {ptxt} for the polynomial springs")
    if fm > top:
        head += (f": real magnets stiffen more than the polynomial springs ({fmt_num(fm / top, 3)} times at full "
                 "compression), so the \"exceptionally high restoring force at larger displacements\" holds for "
                 "real magnets too; what belongs to the point-dipole approximation is only its divergence at "
                 "contact")
    else:
        head += (": the exact magnets stay at or below the polynomial springs there, so the \"exceptionally high "
                 "restoring force\" belongs to the point-dipole approximation near contact")
    e1 = full.get("magnetic_eq1")
    if e1 is not None:
        head += f" (Eq. (1) as printed reaches {fmt_num(e1[1], 3)} at x = {e1[0]:g} and diverges beyond)"
    return head + "."


def _fig5_text(ds) -> str:
    thr = _attr(ds, "comfort_threshold_m_s2") or 0.315
    sp, sa = _share_below(ds, "mean_abs_relative_acceleration", thr), _share_below(ds, "a_w", thr)
    extra = ""
    if sp is not None or sa is not None:
        extra = (f" In this run {fmt_num(100 * sp, 3) + ' %' if sp is not None else NOT_COMPUTED} of the grid "
                 f"is below {thr:g} m/s^2 on the paper's reading (mean |ÿ|) and "
                 f"{fmt_num(100 * sa, 3) + ' %' if sa is not None else NOT_COMPUTED} on the ISO 2631-1 a_w of the "
                 f"physical model.")
    return ("The paper model is Eq. (10) as printed. Eq. (10) adds +g and +a(t): gravity pushes the moving magnet "
            "towards the top magnet, and a(t) enters as a forcing; with it, the printed Eq. (11) averages to "
            "minus the input power (its mean is negative for the paper's own model). Eq. (9)'s radicand "
            "(F_mag + F_magTop)/(m y) is negative below mid-travel, so the damping's square root is imaginary "
            "there and the paper model needs a stated rule (see the choices below). The power of Eq. (13) lacks "
            "the square on (ζ_m + ζ_e) of Williams & Yates (1996); with y read as the gap it gives about 800 W "
            "regardless of the excitation (magspring measurement, studies.forensics). The physical model "
            "harvests c_e v^2 in the coil and judges comfort by the ISO 2631-1 weighted RMS a_w of the absolute "
            "body acceleration, not by the unweighted mean |ÿ| of the relative motion that the paper reads "
            "against Table 1." + extra)


def _fig6_text(ds) -> str:
    parts = []
    for m in ("paper", "physical"):
        r = _stat(ds, "recoverable_power", np.mean, model=m)
        e = _stat(ds, "electrical_power", np.mean, model=m)
        if r is not None or e is not None:
            parts.append(f"{m} model: mean recoverable {fmt_num(r, 3)} W, mean electrical {fmt_num(e, 3)} W")
    extra = (" In this run: " + "; ".join(parts) + ".") if parts else ""
    return ("A harmonic input gives a harmonic response, as the paper says. Eq. (11)'s first term, "
            "-m a(t) ∫a dt, is the reactive power of the base motion: it swings with large instantaneous peaks at "
            "twice the excitation frequency and averages to about zero over whole periods, so it is not "
            "harvestable. With a(t) as a forcing (Eq. (10)), the printed Eq. (11) averages to minus the input "
            "power. Eq. (13) with y = the gap gives about 800 W regardless of the excitation (magspring "
            "measurement). The physical electrical power c_e v^2 is non-negative at every instant and its mean "
            "is what a load can receive." + extra)


def _fig7_text(ds) -> str:
    b = _attr(ds, "white_noise_bound_W")
    pm = _scalar(ds, "mean_recoverable_power", model="paper")
    extra = ""
    if b is not None:
        extra = (f" This run's input gives m G/4 = {fmt_num(b, 3)} W; the paper's 3.7 kW is "
                 f"{fmt_num(3.7e3 / b, 3)} times the power the input delivers.")
        if pm is not None:
            extra += f" The paper model here gives {fmt_num(pm, 3)} W."
    return ("A mass driven by a white base acceleration of one-sided PSD G receives m G/4 on average, for any "
            "spring and damper (Crandall & Mark, 1963; magspring.metrics.bound.white_noise_bound): "
            "0.0943 (m/s^2)^2/Hz x 400 kg / 4 = 9.4 W for Fig. 7's input (9.8 × 10^-4 g^2/Hz), against the "
            "paper's 3.7 kW average. No suspension can dissipate, let alone recover, more than it receives. "
            "Eq. (11)'s ∫a dt of white noise is a random walk whose mean magnitude grows as the square root of "
            "the record length, so readings of Eq. (11) depend on the 500 s record and the seed; the electrical "
            "power does not." + extra)


def _fig8_text(ds) -> str:
    v = _attr(ds, "mean_iri_m_per_km")
    extra = f" This road's mean IRI is {fmt_num(v, 3)} m/km." if v is not None else ""
    return ("The paper used Queensland Government IRI records of a road near Brisbane [31]. That record is not "
            "available, so magspring uses a SYNTHETIC stand-in with the paper's stated statistics (mean "
            "2.79 m/km, isolated spikes of 19.95 and 13.45 m/km; data/roads/brisbane-like/PROVENANCE.md). The "
            "IRI is a per-segment statistic [m/km], not a profile: every road result depends on how the IRI is "
            "turned into an excitation, which the paper does not state (magspring's choice is recorded in each "
            "road study's choices)." + extra)


def _fig9_text(ds) -> str:
    r = _hit_range(ds)
    lo, hi = _paper_spacing()
    extra = (f" Over this run's speeds the hit frequency spans {fmt_num(r[0], 3)}–{fmt_num(r[1], 3)} Hz."
             if r is not None else "")
    sp = _spacing(ds)
    if sp:
        extra += (" The feature spacing each definition implies (speed / hit frequency): "
                  + "; ".join(f"{k or 'features'} every {_span(a, b)} m" for k, (a, b) in sp.items()) + ".")
    return ("The paper does not define a \"roughness feature\"; each definition here is a stated choice (see the "
            "choices). For any definition the hit frequency is speed / feature spacing. The paper's 0.1 Hz at "
            f"1 km/h and 10 Hz at 130 km/h imply a spacing of {fmt_num(lo, 3)} m and {fmt_num(hi, 3)} m: one "
            "roughly constant spacing, the paper's own definition unstated." + extra)


def _class_c_bound(speed_kmh: float) -> str:
    """The road bound of a quarter car (200 kN/m tyre) on an ISO 8608 class C road and on the paper's road."""
    from magspring.excitation.iri_iso8608 import gd_from_iri
    from magspring.excitation.iso8608 import iso8608_gd0
    from magspring.metrics.bound import road_bound
    from magspring.report import paper_values as PV

    v = speed_kmh / 3.6
    c = road_bound(gd0=iso8608_gd0("C"), speed=v, tyre_stiffness=200e3)
    paper_iri = PV.get("fig8.mean_iri").si
    p = road_bound(gd0=gd_from_iri(paper_iri), speed=v, tyre_stiffness=200e3)
    return (f"{fmt_power(c)} at {speed_kmh:g} km/h on an ISO 8608 {road_class_label('C')} road with a "
            f"200 kN/m tyre, and {fmt_power(p)} on a w = 2 road of the paper's mean IRI {fmt_num(paper_iri, 3)} m/km")



def _road_input_note(ds, d) -> str:
    """The sentence that the paper-model road columns are the paper's equations with magspring's road input."""
    from magspring.report.sensitivity import COLUMNS_ARE

    band = _choice(ds, "profile_band_cycles_per_m")
    band_txt = f"a road profile band of {band} cycles/m" if band else "magspring's road profile band"
    sens = d.get("sensitivity")
    moved = ""
    if sens is not None and sens.attrs.get("speed_law_explanation"):
        moved = " The section on the road-input sensitivity shows how much these columns move with that choice."
    return (f" The paper-model numbers on the road are {COLUMNS_ARE} ({band_txt}, which the paper does not state), "
            "not a check of the paper's arithmetic." + moved)


def _fig10_text(ds, d) -> str:
    rb = _attr(ds, "road_bound_W")
    if rb is None:
        rb = _scalar(d.get("table3"), "road_bound", speed=50.0)
    p = _attr(ds, "paper_mean_recoverable_power_W")
    extra = ""
    if rb is not None:
        extra = (f" This run's road bound at 50 km/h is {fmt_num(rb, 3)} W; the paper's 10.48 kW is "
                 f"{fmt_num(10.48e3 / rb, 3)} times it.")
    if p is not None:
        extra += f" The paper model here gives {fmt_num(p, 3)} W."
    return ("On an ISO 8608 road (waviness w = 2) a quarter car dissipates π^2 k_t G_d(n0) n0^2 V in total, "
            "independent of its suspension (Zuo & Zhang, 2013; magspring.metrics.bound.road_bound, checked by "
            "simulation in tests/test_quarter_car.py): " + _class_c_bound(100.0) + "; half of that at 50 km/h. "
            "What a harvester recovers is a part of that dissipation. The paper's "
            "\"response acceleration\" is the relative ÿ of Eq. (10); ride comfort after ISO 2631-1 is the "
            "weighted RMS of the absolute body acceleration (the physical a_w)." + extra
            + _road_input_note(ds, d))


def _table3_text(ds, d) -> str:
    from magspring.metrics.bound import propulsion_power
    from magspring.studies.forensics import fit_exponent, paper_exponents

    pe = paper_exponents()
    extra = []
    if ds is not None and "speed" in ds.coords:
        sp = np.asarray(ds["speed"].values, dtype=float)
        for name, label in (("paper_model_power", "paper-model power"), ("paper_model_accel",
                                                                         "paper-model acceleration"),
                            ("physical_power", "physical load power"), ("road_bound", "road bound")):
            v = _series(ds, name)
            if v is not None and v.size == sp.size:
                n = fit_exponent(sp, v)
                if math.isfinite(n):
                    extra.append(f"{label} ~ v^{n:.2f}")
    rb = _scalar(ds, "road_bound", speed=100.0)
    tail = (" In this run: " + ", ".join(extra) + ".") if extra else ""
    if rb is not None:
        tail += f" Road bound at 100 km/h here: {fmt_num(rb, 3)} W."
    return ("Table 3's power rises as v^" + f"{pe['power']:.2f}" + " and its acceleration as v^"
            + f"{pe['accel']:.2f}" + " (log-log fit of the printed rows, studies.forensics.paper_exponents); a "
            "dissipated power on an ISO 8608 road rises as v. The physical bound: a quarter car dissipates, "
            "whatever its suspension (Zuo & Zhang, 2013), " + _class_c_bound(100.0) + ", against the paper's "
            "83.64 kW; the propulsion power of a 1600 kg car at "
            f"100 km/h is about {fmt_num(propulsion_power(100 / 3.6) / 1e3, 2)} kW "
            "(magspring.metrics.bound.propulsion_power), so 83 kW from ONE wheel would exceed the whole car's "
            "propulsion. The v^3 power is reproduced by the first, reactive term of Eq. (11), |m a ∫a dt|, times "
            "the 0.1125 chain, for a sinusoidal feature model of the road (studies.forensics): reactive "
            "kinematic power, not dissipated power." + _forensics_pointer(d) + _speed_law_pointer(d) + tail
            + _road_input_note(ds, d))


def _fig13_text(ds, d) -> str:
    t = _trend(ds, "road_bound")
    extra = f" This run's road bound against mass: {t}." if t else ""
    return ("The road bound π^2 k_t G_d(n0) n0^2 V does not depend on the mass on the suspension: it is set by the "
            "tyre stiffness, the road and the speed (Zuo & Zhang, 2013). More power with more mass is therefore "
            "not more energy available from the road. (Under an imposed base acceleration, as in Fig. 7, the "
            "input m G/4 does grow with mass, because the acceleration is imposed whatever the mass.)" + extra
            + _road_input_note(ds, d))



def _forensics_pointer(d) -> str:
    """Table 3's pointer to the forensics search, with the best score it found over both columns."""
    f = d.get("forensics")
    if f is None:
        return " The forensics section searches readings of the unstated steps (not computed in this run)."
    try:
        from magspring.studies.forensics import best_match

        b = best_match(f, quantity="both")
    except (KeyError, ValueError) as exc:
        return f" The forensics section's best match is {NOT_COMPUTED} ({type(exc).__name__})."
    return (f" No reading the forensics section searched reproduces both columns: the closest, {b.name}, is "
            f"{fmt_num(b.score, 3)} decades RMS from them.")


def _speed_law_pointer(d) -> str:
    """Table 3's account of the paper-model acceleration's speed law, from the sensitivity study."""
    s = d.get("sensitivity")
    fitted = _attr(s, "fitted_paper_accel_exponent") if s is not None else None
    if s is None or fitted is None:
        return ""
    return (f" The paper-model acceleration grows about as v^{float(fitted):.2f}: through the soft magnets the "
            "relative acceleration is nearly the road's own acceleration (v^2 for a band fixed in cycles/m), "
            "lowered by the lightly damped body resonance (road-input sensitivity section).")


def _sensitivity_text(ds) -> str:
    from magspring.report.sensitivity import COLUMNS_ARE

    law = str(ds.attrs.get("speed_law_explanation", "")) if ds is not None else ""
    return (f"The paper-model road columns are {COLUMNS_ARE}: the paper gives an IRI table and speeds but not the "
            "profile's band, sample spacing or interpolation. With its soft magnets the paper model's response is "
            "the road acceleration itself, which the band's short-wavelength edge sets; the physical quarter car "
            "filters the road through its tyre and wheel hop, so it moves little once the band covers wheel hop. "
            + law)


def _forensics_text(ds) -> str:
    from magspring.studies.forensics import best_match, paper_exponents

    pe = paper_exponents()
    head = (f"The printed Table 3 scales as power ~ v^{pe['power']:.2f} and acceleration ~ v^{pe['accel']:.2f}. "
            "Each combination is one reading of each unstated step (road model, power, efficiency, \"average\") "
            "and, where the dataset holds a search grid, one value of each unstated input searched (the magnet "
            "stack's natural frequency, the damping rule, the feature spacing of the feature readings), simulated "
            "with the paper's model and scored by the RMS over the printed speeds of log10(model / printed); each "
            "grid axis searched counts as one fitted parameter. ")
    if ds is not None and "n_combinations" in ds.attrs:
        head += f"{ds.attrs['n_combinations']} combinations were simulated. "
    try:
        parts = []
        for q, label in (("both", "both columns"), ("power", "power alone"), ("accel", "acceleration alone")):
            b = best_match(ds, quantity=q)
            # the shape beside the magnitude: a reading can win on decades while being flat in speed
            shape = [f"{w} ~ v^{n:.2f}" for w, n in (("power", _scalar(ds, "power_exponent", interpretation=b.name)),
                                                     ("accel", _scalar(ds, "accel_exponent", interpretation=b.name)))
                     if n is not None and math.isfinite(n)]
            parts.append(f"best for {label}: {b.name} (RMS error {fmt_num(b.score, 3)} decades, "
                         f"{b.n_fitted} grid parameter{'' if b.n_fitted == 1 else 's'} fitted"
                         + (f", {b.n_invalid} invalid rows" if b.n_invalid else "")
                         + (f", the same score as {b.n_tied - 1} other combinations" if b.n_tied > 1 else "")
                         + (f"; {', '.join(shape)}" if shape else "") + ")")
        body = "; ".join(parts) + ". "
        base = "feature-sine/eq11-base-abs/chain/mean-abs"
        if "interpretation" in ds.coords and base in [str(x) for x in ds["interpretation"].values]:
            n = _scalar(ds, "power_exponent", interpretation=base)
            if n is not None:
                body += f"The reading {base} (Eq. 11's first term, |m a ∫a dt|) gives power ~ v^{n:.2f}. "
        both = best_match(ds, quantity="both")
        body += (f"No combination searched comes closer than {fmt_num(both.score, 3)} decades RMS over both "
                 "columns together. ")
    except Exception as exc:  # partial dataset
        body = f"Best matches {NOT_COMPUTED} ({type(exc).__name__}: {exc}). "
    return (head + body + "Eq. (11)'s first term is the power of the base motion (reactive, kinematic), not power "
            "that a suspension dissipates.")

def explanation(name: str, datasets: Mapping[str, Any]) -> str:
    """The paragraph on why this run's numbers differ from the paper's, for study ``name`` [-].

    Parameters
    ----------
    name : str
        Study name [-].
    datasets : mapping of str to xarray.Dataset
        All datasets (some explanations use another study's numbers) [-].

    Returns
    -------
    str
        Plain text (escaped by the renderers).
    """
    ds = datasets.get(name)
    fn: dict[str, Callable[[], str]] = {
        "fig3": lambda: _fig3_text(ds), "fig5": lambda: _fig5_text(ds), "fig6": lambda: _fig6_text(ds),
        "fig7": lambda: _fig7_text(ds), "fig8": lambda: _fig8_text(ds), "fig9": lambda: _fig9_text(ds),
        "fig10": lambda: _fig10_text(ds, datasets), "table3": lambda: _table3_text(ds, datasets),
        "fig13": lambda: _fig13_text(ds, datasets), "forensics": lambda: _forensics_text(ds),
        "sensitivity": lambda: _sensitivity_text(ds),
        "device": lambda: _device_text(ds),
        "pays": lambda: _pays_text(ds),
        "spectral": lambda: _spectral_text(ds),
    }
    if name not in fn:
        return "No explanation is written for this study."
    try:
        return fn[name]()
    except Exception as exc:  # never let a paragraph break the report
        return f"Explanation {NOT_COMPUTED} ({type(exc).__name__}: {exc})."


# ------------------------------------------------------------------------------------------------------------------
# findings
# ------------------------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Finding:
    """One sentence of the report's Findings.

    Parameters
    ----------
    text : str
        The sentence (plain text; its numbers are read from the datasets) [-].
    study : str
        The study whose section it links to (``"table3"``) [-].
    cites : tuple of str
        Where its numbers come from: dataset names, ``"paper"`` (the printed numbers,
        :data:`magspring.report.paper_values.PAPER_VALUES`) and ``"iso8608"`` (the IRI of the ISO 8608 classes,
        :func:`magspring.report.numbers.road_class_label`) [-].
    """

    text: str
    study: str
    cites: tuple[str, ...]


def _v(key: str, d: Mapping[str, Any]):
    from magspring.report import paper_values as PV
    from magspring.report.ours import ours_for

    pv = PV.get(key)
    return pv, ours_for(pv, d)


def _num(x: Any) -> float | None:
    return x if isinstance(x, float) and math.isfinite(x) else None


def _finding_road_power(d) -> Finding | None:
    t3 = d.get("table3")
    if t3 is None or "speed" not in t3.coords:
        return None
    from magspring.report import paper_values as PV

    speeds = [float(x) for x in t3["speed"].values if int(x) in PV.TABLE3_PRINTED]
    full = [s for s in speeds if _scalar(t3, "physical_power", speed=s) is not None
            and _scalar(t3, "road_bound", speed=s) is not None]
    if not full:
        return None
    sp = 100.0 if 100.0 in full else max(full)
    pv, o = _v(f"table3.power.{int(sp)}", d)
    ph, pm, rb = _num(o.physical), _num(o.paper), _scalar(t3, "road_bound", speed=sp)
    rel = "below" if ph is not None and rb is not None and ph <= rb else "above"
    iri = _attr(d.get("fig8"), "mean_iri_m_per_km")
    road = (f"on the paper's road (this run's synthetic stand-in, mean IRI {fmt_num(iri, 3)} m/km)" if iri is not None
            else "on the paper's road (this run's synthetic stand-in)")
    paper_eq = f"the paper's equations in magspring give {fmt_power(pm)}" if pm is not None else \
        f"the paper's equations in magspring: {NOT_COMPUTED}"
    return Finding(f"At {sp:g} km/h {road}, Table 3 prints {pv.display} recovered by one suspension; "
                   f"{paper_eq}, and the physical quarter car recovers {fmt_power(ph)}, {rel} the road bound of "
                   f"{fmt_power(rb)} that no suspension can exceed on that road.", "table3",
                   ("table3", "fig8", "paper"))


def _finding_fig10(d) -> Finding | None:
    f10 = d.get("fig10")
    if f10 is None:
        return None
    pv, o = _v("fig10.mean_power", d)
    pa, oa = _v("fig10.mean_accel", d)
    rb = _attr(f10, "road_bound_W")
    pm, ph = _num(o.paper), _num(o.physical)
    if ph is None:
        return None
    sp = _attr(f10, "speed_kmh")
    at = f"At {sp:g} km/h" if sp is not None else "In the time-domain road run"
    bound = f", against a road bound of {fmt_power(rb)}" if rb is not None else ""
    acc = ""
    if _num(oa.paper) is not None and _num(oa.physical) is not None:
        acc = (f"; the average response the paper prints as {pa.display} is {fmt_num(oa.paper, 3)} m/s^2 with its "
               f"equations and {fmt_num(oa.physical, 3)} m/s^2 (ISO 2631-1 a_w) in the physical model")
    return Finding(f"{at} (Figs. 10-11) the paper prints {pv.display} per suspension; its equations give "
                   f"{fmt_power(pm)} here and the physical quarter car {fmt_power(ph)}{bound}{acc}.", "fig10",
                   ("fig10", "paper"))


def _finding_fig7(d) -> Finding | None:
    f7 = d.get("fig7")
    b = _attr(f7, "white_noise_bound_W")
    pv, o = _v("sec32.mean_power", d)
    if f7 is None or b is None or _num(o.physical) is None:
        return None
    pm = _num(o.paper)
    eq = f"its equations give {fmt_power(pm)} here" if pm is not None else f"its equations: {NOT_COMPUTED}"
    return Finding(f"Under the white base acceleration of Fig. 7 the paper prints an average of {pv.display}; "
                   f"{eq} and the physical model {fmt_power(o.physical)}, while the input itself delivers only "
                   f"m G/4 = {fmt_power(b)} to any spring and damper.", "fig7", ("fig7", "paper"))


def _finding_comfort(d) -> Finding | None:
    t3 = d.get("table3")
    aw, pa = _series(t3, "physical_a_w"), _series(t3, "paper_model_accel")
    if t3 is None or aw is None or "speed" not in t3.coords:
        return None
    from magspring.report import paper_values as PV

    pv, _ = _v("table3.comfort", d)
    sp = np.asarray(t3["speed"].values, dtype=float)
    i = int(np.nanargmax(aw))
    word = "above" if aw[i] > pv.si else "below"
    top = max(PV.TABLE3_PRINTED)
    text = (f"The paper finds the average response {pv.display} up to {top} km/h; the physical quarter car's "
            f"ISO 2631-1 a_w reaches {fmt_num(aw[i], 3)} m/s^2 at {sp[i]:g} km/h, {word} that threshold")
    if pa is not None and np.isfinite(pa).any():
        j = int(np.nanargmax(pa))
        text += (f", and the paper's own equations give a mean |ÿ| of up to {fmt_num(pa[j], 3)} m/s^2 "
                 f"(at {sp[j]:g} km/h)")
    return Finding(text + ".", "table3", ("table3", "paper"))


def _finding_fig13(d) -> Finding | None:
    f13 = d.get("fig13")
    if f13 is None or "mass" not in f13.coords or "speed" not in f13.coords:
        return None
    sp = float(np.max(f13["speed"].values))
    m = np.asarray(f13["mass"].values, dtype=float)
    ph, rb, pm = (_series(f13, n, speed=sp) for n in ("physical_power", "road_bound", "paper_model_power"))
    if ph is None or rb is None or ph.size != m.size:
        return None
    from magspring.report.lookup import _trend_word

    def verb(y: np.ndarray) -> str:
        w = _trend_word(y)
        return w if w in ("increases", "decreases") else "is " + w

    text = (f"More mass is not more road energy: from {m[0]:g} to {m[-1]:g} kg on one suspension at {sp:g} km/h "
            f"the road bound {verb(rb)} ({fmt_power(rb[0])} to {fmt_power(rb[-1])}), the physical load power "
            f"{verb(ph)} ({fmt_power(ph[0])} to {fmt_power(ph[-1])})")
    if pm is not None and pm.size == m.size:
        text += f", while the paper's equations give {fmt_power(pm[0])} to {fmt_power(pm[-1])}"
    return Finding(text + ".", "fig13", ("fig13",))


def _finding_road(d) -> Finding | None:
    f8 = d.get("fig8")
    v = _attr(f8, "mean_iri_m_per_km")
    if v is None:
        return None
    from magspring.excitation.iri import road_types
    from magspring.report import paper_values as PV

    printed = PV.get("fig8.mean_iri")
    def kinds(x: float) -> str:
        names = [f"\"{t.name.lower()}\"" for t in road_types(x)]
        return " and ".join(names) if names else "beyond the table"

    return Finding(f"The paper's road is a good one: its mean IRI is {printed.display} (this run's synthetic "
                   f"stand-in: {fmt_num(v, 3)} m/km), within the paper's Table 2 ranges of "
                   f"{kinds(printed.si)}; the usual \"average\" road of vehicle studies, ISO 8608 "
                   f"{road_class_label('C')}, lies within those of {kinds(_class_iri('C'))}.", "fig8",
                   ("fig8", "paper", "iso8608"))


def _class_iri(letter: str) -> float:
    from magspring.excitation.iri_iso8608 import iri_from_gd
    from magspring.excitation.iso8608 import iso8608_gd0

    return iri_from_gd(iso8608_gd0(letter))


def _device_text(ds) -> str:
    from magspring.report.device import device_explanation

    return device_explanation(ds)


def _finding_device(d) -> Finding | None:
    """The device as built (issue 17): the paper's N52 stack against its demagnetisation margin, from ``device``."""
    from magspring.report.device import device_finding

    text = device_finding(d.get("device"))
    return Finding(text, "device", ("device",)) if text else None


def _pays_text(ds) -> str:
    from magspring.report.pays import pays_explanation

    return pays_explanation(ds)


def _spectral_text(ds) -> str:
    from magspring.report.spectral_plots import spectral_check_explanation

    return spectral_check_explanation(ds)


def _finding_pays(d) -> Finding | None:
    """Does the concept pay for itself (issue 18): harvest against the cost of the device's mass, from ``pays``."""
    from magspring.report.pays import pays_finding

    text = pays_finding(d.get("pays"))
    return Finding(text, "pays", ("pays",)) if text else None


_FINDINGS: tuple[Callable[[Mapping[str, Any]], Finding | None], ...] = (
    _finding_road_power, _finding_fig10, _finding_fig7, _finding_comfort, _finding_fig13, _finding_road,
    _finding_device, _finding_pays)


def findings(datasets: Mapping[str, Any]) -> list[Finding]:
    """The report's findings: 5-8 sentences, each a measured number with its comparison, in reading order (Fig. 3's
    stiffening is told in its section only: the findings keep the power, comfort, road, device and verdict).

    Every number is read from ``datasets`` (through :func:`magspring.report.ours.ours_for` and the dataset
    readers), the published numbers from :mod:`magspring.report.paper_values`; a finding whose study did not run
    (or whose variables are missing) is left out, so fewer than five may remain.

    Parameters
    ----------
    datasets : mapping of str to xarray.Dataset
        The studies' datasets by name [-].

    Returns
    -------
    list of Finding
    """
    out = []
    for fn in _FINDINGS:
        try:
            f = fn(datasets)
        except Exception:  # a partial dataset: that finding is left out, never the report
            f = None
        if f is not None:
            out.append(f)
    return out
