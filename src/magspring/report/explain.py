"""Why this run's numbers differ from the paper's: one paragraph per study (:func:`explanation`).

Each paragraph states facts measured by the magspring team, each with where it comes from, and this run's own
numbers where the datasets have them.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from magspring.report.lookup import _attr, _fig3_spread, _hit_range, _scalar, _series, _share_below, _stat, _trend
from magspring.report.numbers import NOT_COMPUTED, fmt_num

__all__ = ["explanation"]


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
            "surface-charge model of two cylinders is finite at contact and far weaker at close range "
            "(magspring.physics.magnets, checked against magpylib in tests/test_magnets_magpylib.py). The "
            "\"exceptionally high restoring force at larger displacements\" is therefore a property of the point-"
            "dipole approximation near contact, not of real magnets." + extra)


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
    extra = (f" Over this run's speeds the hit frequency spans {fmt_num(r[0], 3)}–{fmt_num(r[1], 3)} Hz."
             if r is not None else "")
    return ("The paper does not define a \"roughness feature\"; each definition here is a stated choice (see the "
            "choices). For any definition the hit frequency is proportional to speed (features per metre x "
            "speed), which is what the paper's 0.1 Hz–10 Hz over 1-130 km/h implies." + extra)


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
            "simulation in tests/test_quarter_car.py): about 140 W at 100 km/h on a class C road with a 200 kN/m tyre, "
            "half of that at 50 km/h. What a harvester recovers is a part of that dissipation. The paper's "
            "\"response acceleration\" is the relative ÿ of Eq. (10); ride comfort after ISO 2631-1 is the "
            "weighted RMS of the absolute body acceleration (the physical a_w)." + extra)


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
            "dissipated power on an ISO 8608 road rises as v. The physical bound: a quarter car on a class C "
            "road with a 200 kN/m tyre dissipates about 140 W at 100 km/h in total, whatever its suspension "
            "(Zuo & Zhang, 2013), against the paper's 83.64 kW; the propulsion power of a 1600 kg car at "
            f"100 km/h is about {fmt_num(propulsion_power(100 / 3.6) / 1e3, 2)} kW "
            "(magspring.metrics.bound.propulsion_power), so 83 kW from ONE wheel would exceed the whole car's "
            "propulsion. The v^3 power is reproduced by the first, reactive term of Eq. (11), |m a ∫a dt|, times "
            "the 0.1125 chain, for a sinusoidal feature model of the road (studies.forensics): reactive "
            "kinematic power, not dissipated power. No single reading reproduces both columns (see the "
            "forensics section)." + tail)


def _fig13_text(ds) -> str:
    t = _trend(ds, "road_bound")
    extra = f" This run's road bound against mass: {t}." if t else ""
    return ("The road bound π^2 k_t G_d(n0) n0^2 V does not depend on the mass on the suspension: it is set by the "
            "tyre stiffness, the road and the speed (Zuo & Zhang, 2013). More power with more mass is therefore "
            "not more energy available from the road. (Under an imposed base acceleration, as in Fig. 7, the "
            "input m G/4 does grow with mass, because the acceleration is imposed whatever the mass.)" + extra)


def _forensics_text(ds) -> str:
    from magspring.studies.forensics import best_match, paper_exponents

    pe = paper_exponents()
    head = (f"The printed Table 3 scales as power ~ v^{pe['power']:.2f} and acceleration ~ v^{pe['accel']:.2f}. "
            "Each interpretation is one reading of each unstated step (road model, power, efficiency, "
            "\"average\"), simulated with the paper's model; none is fitted. ")
    try:
        parts = []
        for q, label in (("both", "both columns"), ("power", "power alone"), ("accel", "acceleration alone")):
            b = best_match(ds, quantity=q)
            # the shape beside the magnitude: a reading can win on decades while being flat in speed
            shape = [f"{w} ~ v^{n:.2f}" for w, n in (("power", _scalar(ds, "power_exponent", interpretation=b.name)),
                                                     ("accel", _scalar(ds, "accel_exponent", interpretation=b.name)))
                     if n is not None and math.isfinite(n)]
            parts.append(f"best for {label}: {b.name} (RMS error {fmt_num(b.score, 3)} decades"
                         + (f", {b.n_invalid} invalid rows" if b.n_invalid else "")
                         + (f"; {', '.join(shape)}" if shape else "") + ")")
        body = "; ".join(parts) + ". "
        base = "feature-sine/eq11-base-abs/chain/mean-abs"
        if "interpretation" in ds.coords and base in [str(x) for x in ds["interpretation"].values]:
            n = _scalar(ds, "power_exponent", interpretation=base)
            if n is not None:
                body += (f"The reactive reading {base} gives power ~ v^{n:.2f}. ")
    except Exception as exc:  # partial dataset
        body = f"Best matches {NOT_COMPUTED} ({type(exc).__name__}: {exc}). "
    return (head + body + "The v^3 power is reproduced by the first, reactive term of Eq. (11), |m a ∫a dt|, times "
            "the 0.1125 chain, for a sinusoidal feature model - reactive kinematic power, not dissipated power; "
            "no single reading reproduces both columns.")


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
        "fig13": lambda: _fig13_text(ds), "forensics": lambda: _forensics_text(ds),
    }
    if name not in fn:
        return "No explanation is written for this study."
    try:
        return fn[name]()
    except Exception as exc:  # never let a paragraph break the report
        return f"Explanation {NOT_COMPUTED} ({type(exc).__name__}: {exc})."
