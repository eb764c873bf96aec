"""Every number the paper publishes, transcribed exactly as printed, with where it is printed.

The paper (an analytical and numerical study of a magnetic-spring suspension with energy recovery) prints its
results in the abstract, sections 2.2-4, Tables 1-3 and the figure captions. Each entry here is one printed number
(or printed range / claim) as a :class:`PaperValue`: the text exactly as it appears on the page (``printed``, e.g.
``"7.77 × 10^-6"`` for the paper's ``7.77 × 10⁻⁶``, ``"111.20"`` with its trailing zero), the printed unit, the
value in SI units for the ratios, the section / figure / table and the equation it rests on, and the study whose
dataset gives magspring's value beside it.

Notation: the paper's superscript powers of ten are written ``× 10^-6`` (a plain-text form that survives HTML,
Markdown and a terminal); its en dashes in ranges (``0.1 Hz–10 Hz``) are kept. Table 3's numbers reuse
:data:`magspring.studies.forensics.PAPER_TABLE3` for the values; the printed strings are typed here from the page
(the float ``111.2`` has lost the printed ``111.20``), and :func:`check_table3` verifies that both agree.

Kinds:

* ``result``: a number the paper's simulation produced (Table 3, sections 3.2 and 3.3, section 4);
* ``claim``: a statement with a number (a bound, a range, "majority of the parameter space") that a run can test;
* ``input``: a parameter the paper states it used (400 kg, the efficiency chain, the excitation levels);
* ``table``: the contents of Tables 1 and 2 (classification limits, not results);
* ``cited``: numbers the paper quotes from other works (literature powers, vehicle data), not reproduced.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from magspring.errors import InputError
from magspring.studies.forensics import PAPER_SECTION32, PAPER_TABLE3

__all__ = [
    "KINDS",
    "PAPER_VALUES",
    "RELATIONS",
    "TABLE1_ROWS",
    "TABLE2_ROWS",
    "TABLE3_PRINTED",
    "PaperValue",
    "check_table3",
    "get",
    "parse_printed",
    "values_for",
]

KINDS: tuple[str, ...] = ("result", "claim", "input", "table", "cited")
"""The kinds of printed number (module docstring)."""

RELATIONS: tuple[str, ...] = ("=", "<", ">", "range", "text")
"""How the printed number states the quantity: equal to it, an upper bound, a lower bound, a range, or prose."""


@dataclass(frozen=True)
class PaperValue:
    """One number as the paper prints it.

    Parameters
    ----------
    key : str
        Stable identifier, ``"<group>.<name>"`` (e.g. ``"table3.power.130"``) [-].
    quantity : str
        What the number is, in words [-].
    printed : str
        The number exactly as printed (plain-text notation, see the module docstring) [-].
    unit : str
        The unit as printed (``"kW"``, ``"m/s^2"``; empty for a pure number) [-].
    ref : str
        Where it is printed: section, figure, table [-].
    equation : str
        The equation(s) or definition the number rests on, as far as the paper says [-].
    kind : str
        One of :data:`KINDS` [-].
    relation : str, optional
        One of :data:`RELATIONS` [-] (default ``"="``).
    si : float, optional
        The value in SI units [``si_unit``] (for a range: its lower end); None for prose [-].
    si_high : float, optional
        Upper end of a range [``si_unit``].
    si_unit : str, optional
        SI unit of ``si`` (``"W"``, ``"m/s^2"``, ...; ``"share"``: a fraction shown in percent) [-].
    scale : float, optional
        SI units per printed unit (1e3 for kW) [-]: magspring's values are shown in the printed unit.
    study : str, optional
        The study whose dataset holds magspring's value (``""``: none) [-].
    note : str, optional
        Anything needed to read the number correctly [-].
    """

    key: str
    quantity: str
    printed: str
    unit: str
    ref: str
    equation: str
    kind: str
    relation: str = "="
    si: float | None = None
    si_high: float | None = None
    si_unit: str = ""
    scale: float = 1.0
    study: str = ""
    note: str = ""

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise InputError(f"PaperValue {self.key!r}: kind {self.kind!r} is not one of {KINDS}")
        if self.relation not in RELATIONS:
            raise InputError(f"PaperValue {self.key!r}: relation {self.relation!r} is not one of {RELATIONS}")

    @property
    def display(self) -> str:
        """The printed number with its printed unit (``"183.32 kW"``) [-]."""
        return f"{self.printed} {self.unit}".strip() if self.unit and self.relation != "text" else self.printed


# ------------------------------------------------------------------------------------------------------------------
# parsing the printed notation
# ------------------------------------------------------------------------------------------------------------------
_SCI = re.compile(r"^\s*([<>]?)\s*([0-9]*\.?[0-9]+)\s*×\s*10\^(-?[0-9]+)\s*$")
_DEC = re.compile(r"^\s*([<>]?)\s*([0-9]*\.?[0-9]+)\s*$")


def parse_printed(text: str) -> float:
    """The number in a printed string: ``"7.77 × 10^-6"`` -> 7.77e-6, ``"111.20"`` -> 111.2, ``">100"`` -> 100.

    Parameters
    ----------
    text : str
        A single printed number (decimal or ``m × 10^e``, optionally after ``<`` or ``>``) [-].

    Returns
    -------
    float
        Its value in the printed unit [-].

    Raises
    ------
    InputError
        If ``text`` is not a single number in one of these forms.
    """
    if not isinstance(text, str):
        raise InputError(f"printed value must be a str, got {type(text).__name__}")
    m = _SCI.match(text)
    if m:
        return float(m.group(2)) * 10.0 ** int(m.group(3))
    m = _DEC.match(text)
    if m:
        return float(m.group(2))
    raise InputError(f"cannot read {text!r} as one printed number (forms: '0.0052', '7.77 × 10^-6', '>100')")


# ------------------------------------------------------------------------------------------------------------------
# Table 3 (section 3.3), printed strings
# ------------------------------------------------------------------------------------------------------------------
TABLE3_PRINTED: dict[int, tuple[str, str]] = {
    10: ("7.77 × 10^-6", "0.08"),
    20: ("1.37 × 10^-4", "0.67"),
    30: ("6.93 × 10^-4", "2.26"),
    40: ("0.0022", "5.36"),
    50: ("0.0052", "10.48"),
    60: ("0.0109", "18.13"),
    70: ("0.0201", "28.74"),
    80: ("0.0349", "43.08"),
    90: ("0.0561", "61.15"),
    100: ("0.0853", "83.64"),
    110: ("0.1245", "111.20"),
    120: ("0.1792", "144.29"),
    130: ("0.2467", "183.32"),
}
"""Table 3 exactly as printed: speed [km/h] -> (average response acceleration [m/s^2], average recoverable power
[kW]) as text."""


def check_table3() -> None:
    """Check that :data:`TABLE3_PRINTED` and :data:`~magspring.studies.forensics.PAPER_TABLE3` agree.

    Raises
    ------
    InputError
        If a speed or a value differs.
    """
    if list(TABLE3_PRINTED) != list(PAPER_TABLE3):
        raise InputError(f"Table 3 speeds differ: {list(TABLE3_PRINTED)} vs {list(PAPER_TABLE3)}")
    for s, (a, p) in TABLE3_PRINTED.items():
        fa, fp = PAPER_TABLE3[s]
        if not (math.isclose(parse_printed(a), fa, rel_tol=1e-12) and math.isclose(parse_printed(p), fp,
                                                                                    rel_tol=1e-12)):
            raise InputError(f"Table 3 row {s} km/h: printed ({a}, {p}) vs PAPER_TABLE3 {PAPER_TABLE3[s]}")


# ------------------------------------------------------------------------------------------------------------------
# Tables 1 and 2
# ------------------------------------------------------------------------------------------------------------------
TABLE1_ROWS: tuple[tuple[str, str, float, float], ...] = (
    ("ÿ(t) < 0.315", "Comfortable", 0.0, 0.315),
    ("0.315 < ÿ(t) < 0.63", "A little uncomfortable", 0.315, 0.63),
    ("0.50 < ÿ(t) < 1.00", "Fairly uncomfortable", 0.50, 1.00),
    ("0.80 < ÿ(t) < 1.60", "Uncomfortable", 0.80, 1.60),
    ("1.25 < ÿ(t) < 2.50", "Very uncomfortable", 1.25, 2.50),
    ("ÿ(t) > 2.00", "Extremely uncomfortable", 2.00, math.inf),
)
"""Table 1 (section 3.1, "as per ISO 2631-1 [30]"): (acceleration as printed [m/s^2], comfort level, lower,
upper [m/s^2])."""

TABLE2_ROWS: tuple[tuple[str, str, str], ...] = (
    ("<2.0", "Airport runway and highway", ""),
    ("1.5–3.5", "New pavements", "Surface imperfections"),
    ("2.5–6.0", "Old pavements", "Minor depressions"),
    ("3.5–10.0", "Maintained unpaved roads", "Frequent depressions"),
    ("4.0–11.0", "Damaged pavements", ""),
    ("8.0–20.0", "Rough unpaved roads", "Deep depressions"),
)
"""Table 2 (section 3.3, [32,34]): (IRI as printed [m/km], example road type, comment)."""

# ------------------------------------------------------------------------------------------------------------------
# the values
# ------------------------------------------------------------------------------------------------------------------
_EQ_POWER = ("recoverable power: Eq. (13) (or Eq. (11); the paper does not say which) x the section 3.1 "
             "efficiency chain 50 % x 90 % x 25 %")
_EQ_ACCEL = "response acceleration ÿ of Eq. (10) (relative to the excited frame); \"average\" undefined"
_G = 9.80665


def _v(key: str, quantity: str, printed: str, unit: str, ref: str, equation: str, kind: str, **kw) -> PaperValue:
    return PaperValue(key=key, quantity=quantity, printed=printed, unit=unit, ref=ref, equation=equation, kind=kind,
                      **kw)


def _table3_values() -> list[PaperValue]:
    out = []
    for s, (a, _p) in TABLE3_PRINTED.items():
        out.append(_v(f"table3.accel.{s}", f"average response acceleration at {s} km/h", a, "m/s^2",
                      "Table 3 (and Fig. 12), section 3.3", _EQ_ACCEL, "result", si=parse_printed(a),
                      si_unit="m/s^2", study="table3"))
    for s, (_a, p) in TABLE3_PRINTED.items():
        out.append(_v(f"table3.power.{s}", f"average recoverable power at {s} km/h (one suspension)", p, "kW",
                      "Table 3 (and Fig. 12), section 3.3", _EQ_POWER, "result", si=parse_printed(p) * 1e3,
                      si_unit="W", scale=1e3, study="table3"))
    return out


def _table12_values() -> list[PaperValue]:
    out = []
    for i, (printed, label, lo, hi) in enumerate(TABLE1_ROWS, start=1):
        out.append(_v(f"table1.{i}", f"comfort level \"{label}\"", printed, "m/s^2",
                      "Table 1, section 3.1 (ISO 2631-1 [30])", "Table 1", "table", relation="range", si=lo,
                      si_high=hi, si_unit="m/s^2",
                      note="magspring: metrics.comfort.PAPER_COMFORT_BANDS (limits closed as in ISO 2631-1)"))
    for i, (printed, road, comment) in enumerate(TABLE2_ROWS, start=1):
        lo, _, hi = printed.lstrip("<").partition("–")
        out.append(_v(f"table2.{i}", f"IRI of {road.lower()}" + (f" ({comment.lower()})" if comment else ""),
                      printed, "m/km", "Table 2, section 3.3 [32,34]", "IRI", "table", relation="range",
                      si=0.0 if printed.startswith("<") else float(lo), si_high=float(hi or lo), si_unit="m/km"))
    return out


PAPER_VALUES: tuple[PaperValue, ...] = (
    # --- abstract --------------------------------------------------------------------------------------------
    _v("abstract.power", "power generated by a medium-sized car on a typical paved road", "10's of kW to >100 kW",
       "", "Abstract; section 5", _EQ_POWER, "claim", relation="range", si=10e3, si_high=100e3, si_unit="W",
       scale=1e3, study="table3",
       note="compared with the range of Table 3's speeds, 10-130 km/h, one suspension (section 5: \"from the "
            "quarter vehicle suspension\")"),
    _v("abstract.comfort", "average response acceleration (comfort)", "<0.315", "m/s^2", "Abstract; section 5",
       _EQ_ACCEL + "; Table 1", "claim", relation="<", si=0.315, si_unit="m/s^2", study="table3",
       note="compared with the largest average over Table 3's speeds"),
    _v("abstract.orders", "above parasitic regenerative suspensions in the literature", "about 2–3 orders of "
       "magnitude higher", "", "Abstract; sections 4, 5", "-", "claim", relation="text",
       note="against the literature values of section 4 (tens of W to 7.5 kW)"),
    # --- section 2.2 -----------------------------------------------------------------------------------------
    _v("eq1.mu0", "permeability of free space", "1.26 × 10^-6", "H/m", "section 2.2, below Eq. (1)", "Eq. (1)",
       "input", si=1.26e-6, si_unit="H/m", note="CODATA: 1.25663706212 × 10^-6 H/m"),
    # --- section 2.1 -----------------------------------------------------------------------------------------
    _v("fig3.equivalent", "normalised displacement within which all higher-order nonlinear springs are roughly "
       "equivalent", "25%", "", "section 2.1; Fig. 3", "Fig. 3 (the paper gives no equations for the nonlinear "
       "springs)", "claim", relation="text", si=0.25, si_unit="share", study="fig3",
       note="ours: the spread (max - min) / max of the second-order, Duffing and magnetic curves at x = 0.25; "
            "paper model: the magnetic curve from Eq. (1) as printed; physical: the exact charge model"),
    # --- section 3.1 -----------------------------------------------------------------------------------------
    _v("sec31.mass", "mass on one suspension", "400", "kg", "section 3.1; Fig. 12 caption", "Eq. (2), m",
       "input", si=400.0, si_unit="kg", study="table3",
       note="the paper calls it the unsprung mass; it is the sprung (body) mass"),
    _v("sec31.matching", "transducer conversion loss (optimal impedance matching)", "50%", "", "section 3.1",
       "Eq. (13)", "input", si=0.5, si_unit="-"),
    _v("sec31.mppt", "maximum power point tracking efficiency", "90%", "", "section 3.1", "-", "input", si=0.9,
       si_unit="-"),
    _v("sec31.system", "overall system efficiency (electronics, parasitics)", "25%", "", "section 3.1", "-",
       "input", si=0.25, si_unit="-"),
    _v("sec31.freq", "excitation frequency on a typical paved road", "0.1 Hz–10 Hz", "", "section 3.1; Fig. 9",
       "Fig. 9 hit frequency", "claim", relation="range", si=0.1, si_high=10.0, si_unit="Hz", study="fig9",
       note="\"a good approximation for excitation frequency at varying vehicle speeds\""),
    _v("sec31.majority", "share of the sinusoidal parameter space below 0.315 m/s^2", "the majority", "",
       "section 3.1; Fig. 5a", _EQ_ACCEL + "; Table 1", "claim", relation=">", si=0.5, si_unit="share",
       study="fig5", note="\"the majority of the parameter space for the sinusoidal simulation fits within this "
                          "threshold\"; read as: more than half of the Fig. 5 grid"),
    # --- section 3.2 -----------------------------------------------------------------------------------------
    _v("fig5.freq", "sinusoidal excitation frequency range", "0.1 Hz and 10 Hz", "", "Fig. 5 caption",
       "Eq. (10), a cos(ωt)", "input", relation="range", si=0.1, si_high=10.0, si_unit="Hz", study="fig5"),
    _v("fig5.amp", "sinusoidal excitation amplitude range", "0.1 m/s^2 and 100 m/s^2", "", "Fig. 5 caption",
       "Eq. (10), a", "input", relation="range", si=0.1, si_high=100.0, si_unit="m/s^2", study="fig5"),
    _v("fig6.amp", "sinusoidal excitation amplitude (time-domain example)", "10", "m/s^2", "Fig. 6 caption",
       "Eq. (10), a", "input", si=10.0, si_unit="m/s^2", study="fig6"),
    _v("fig6.freq", "sinusoidal excitation frequency (time-domain example)", "10", "Hz", "Fig. 6 caption",
       "Eq. (10), ω/2π", "input", si=10.0, si_unit="Hz", study="fig6"),
    _v("sec32.psd", "white-noise intensity", "9.8 × 10^-4", "g^2/Hz", "section 3.2; Fig. 7 caption",
       "Eq. (10), W(t)", "input", si=PAPER_SECTION32["psd_g2_per_Hz"] * _G**2, si_unit="(m/s^2)^2/Hz",
       scale=_G**2, study="fig7", note="= 0.0943 (m/s^2)^2/Hz, read as one-sided"),
    _v("sec32.band", "white-noise band", "0 Hz–2 kHz", "", "section 3.2; Fig. 7 caption", "Eq. (10), W(t)",
       "input", relation="range", si=0.0, si_high=PAPER_SECTION32["band_Hz"], si_unit="Hz", study="fig7"),
    _v("sec32.record", "white-noise record shown", "500", "s", "Fig. 7a caption", "-", "input",
       si=PAPER_SECTION32["record_s"], si_unit="s", study="fig7"),
    _v("sec32.zoom", "zoomed view", "0.5", "s", "Fig. 7b caption", "-", "input", si=0.5, si_unit="s",
       study="fig7"),
    _v("sec32.mean_power", "average recoverable power under white noise", "3.7", "kW", "section 3.2; Fig. 7",
       _EQ_POWER, "result", si=PAPER_SECTION32["mean_power_kW"] * 1e3, si_unit="W", scale=1e3, study="fig7"),
    _v("sec32.peak_power", "instantaneous peak power under white noise", "15", "kW", "section 3.2; Fig. 7",
       _EQ_POWER, "result", si=PAPER_SECTION32["peak_power_kW"] * 1e3, si_unit="W", scale=1e3, study="fig7",
       note="\"instantaneous peaks attaining 15 kW\""),
    # --- section 3.3 -----------------------------------------------------------------------------------------
    _v("sec33.paved", "average IRI of most paved roads", "1.5 and 6.0", "m/km", "section 3.3 [33]", "IRI",
       "cited", relation="range", si=1.5, si_high=6.0, si_unit="m/km"),
    _v("sec33.unpaved", "IRI of unpaved or damaged pavements", "3.5 and 20.0", "m/km", "section 3.3 [33]", "IRI",
       "cited", relation="range", si=3.5, si_high=20.0, si_unit="m/km"),
    _v("fig8.mean_iri", "average IRI of the Australian road", "2.79", "m/km", "section 3.3; Fig. 8 and caption",
       "IRI (ASTM E1926) per segment", "input", si=2.79, si_unit="m/km", study="fig8",
       note="the Queensland record is not available: magspring uses a synthetic stand-in with these statistics"),
    _v("fig8.spike1", "largest isolated road depression", "19.95", "m/km", "section 3.3; Fig. 8", "IRI",
       "input", si=19.95, si_unit="m/km", study="fig8"),
    _v("fig8.spike2", "second isolated road depression", "13.45", "m/km", "section 3.3; Fig. 8", "IRI",
       "input", si=13.45, si_unit="m/km", study="fig8"),
    _v("fig9.speeds", "vehicle speeds of the hit-frequency estimate", "1 km/h and 130 km/h", "",
       "section 3.3; Fig. 9", "-", "input", relation="range", si=1.0, si_high=130.0, si_unit="km/h",
       study="fig9"),
    _v("sec33.urban", "typical urban speeds", "30 km/h–60 km/h", "", "section 3.3 [35]", "-", "cited",
       relation="range", si=30.0, si_high=60.0, si_unit="km/h"),
    _v("sec33.extra_urban", "typical extra-urban speeds", "100 km/h–130 km/h", "", "section 3.3 [35]", "-",
       "cited", relation="range", si=100.0, si_high=130.0, si_unit="km/h"),
    _v("fig10.speed", "vehicle speed of the time-domain road example", "50", "km/h", "section 3.3; Figs. 10, 11",
       "-", "input", si=50.0, si_unit="km/h", study="fig10"),
    _v("fig10.mean_accel", "average response acceleration at 50 km/h", "0.0052", "m/s^2",
       "section 3.3; Figs. 10, 11", _EQ_ACCEL, "result", si=0.0052, si_unit="m/s^2", study="fig10"),
    _v("fig10.peaks", "frequent instantaneous acceleration peaks at 50 km/h", "between 0.1 m/s^2 and 0.2 m/s^2",
       "", "section 3.3; Figs. 10, 11", _EQ_ACCEL, "claim", relation="range", si=0.1, si_high=0.2,
       si_unit="m/s^2", study="fig10"),
    _v("fig10.max_accel", "instantaneous acceleration at the isolated depression", "in excess of 2", "m/s^2",
       "section 3.3; Figs. 10, 11", _EQ_ACCEL, "claim", relation=">", si=2.0, si_unit="m/s^2", study="fig10"),
    _v("fig10.mean_power", "average recoverable power at 50 km/h (one suspension)", "10.48", "kW",
       "section 3.3; Figs. 10, 11", _EQ_POWER, "result", si=10.48e3, si_unit="W", scale=1e3, study="fig10"),
    _v("fig10.car_power", "average recoverable power at 50 km/h, whole vehicle", "over 40", "kW", "section 3.3",
       _EQ_POWER + "; x 4 suspensions", "claim", relation=">", si=40e3, si_unit="W", scale=1e3, study="fig10"),
    _v("fig10.power_peaks", "range of the instantaneous power peaks", "between a few watts to a few hundreds of "
       "kilo-watts", "", "section 3.3; Figs. 10, 11", _EQ_POWER, "claim", relation="text", study="fig10"),
    _v("table3.comfort", "average response acceleration up to 130 km/h", "below the 0.315", "m/s^2",
       "section 3.3; Table 3", _EQ_ACCEL + "; Table 1", "claim", relation="<", si=0.315, si_unit="m/s^2",
       study="table3"),
    *_table3_values(),
    _v("fig13.mass", "total mass of the medium-sized car (4 x 400 kg)", "1600", "kg", "section 3.3; section 4",
       "-", "input", si=1600.0, si_unit="kg", study="fig13"),
    _v("fig13.speeds", "speeds of the mass sweep", "50 km/h and 100 km/h", "", "section 3.3; Fig. 13", "-",
       "input", relation="text", study="fig13"),
    _v("fig13.trend", "power against mass", "as mass increases, the total power available also increases", "",
       "section 3.3; Fig. 13", _EQ_POWER, "claim", relation="text", study="fig13"),
    # --- section 4 -------------------------------------------------------------------------------------------
    *_table12_values(),
    _v("sec4.efficiency", "effective efficiency of recoverable electrical power", "11%", "", "section 4",
       "section 3.1 chain 0.5 x 0.9 x 0.25", "input", si=0.11, si_unit="-", note="the chain's product is 0.1125"),
    _v("sec4.speed_100kW", "speed above which the average power exceeds 100 kW", "in excess of 105", "km/h",
       "section 4", _EQ_POWER, "claim", relation=">", si=105.0, si_unit="km/h", study="table3",
       note="\">100 kW while travelling in excess of 105 km/h\" (medium car, 1600 kg); Table 3's one-suspension "
            "values cross 100 kW between 100 and 110 km/h; magspring: the interpolated crossing speed"),
    _v("sec4.comfort", "first comfort threshold", "0.315", "m/s^2", "section 4; Table 1", "Table 1", "table",
       si=0.315, si_unit="m/s^2"),
    _v("sec4.zuo_exp", "measured power, conventional suspension at 48 km/h (Zuo et al.) [26]", "19", "W",
       "section 4", "-", "cited", si=19.0, si_unit="W"),
    _v("sec4.zuo_theory", "theoretical maximum harvestable power [19]", "7.5", "kW", "section 4", "-", "cited",
       si=7.5e3, si_unit="W", scale=1e3),
    _v("sec4.khoshnoud", "raw power of a quarter vehicle at 108 km/h (Khoshnoud et al.) [24]", "40", "W",
       "section 4", "-", "cited", si=40.0, si_unit="W"),
    _v("sec4.xie", "piezoelectric harvestable power (Xie and Wang) [22]", "738", "W", "section 4", "-", "cited",
       si=738.0, si_unit="W"),
    _v("sec4.sultoni_exp", "measured power, electromagnetic transducer (Sultoni et al.) [23]", "11.6", "W",
       "section 4", "-", "cited", si=11.6, si_unit="W"),
    _v("sec4.sultoni_sim", "simulated power (Sultoni et al.) [23]", "45", "W", "section 4", "-", "cited",
       si=45.0, si_unit="W"),
    _v("sec4.leaf_motor", "Nissan Leaf MY 2016 electric motor [7]", "80", "kW", "section 4", "-", "cited",
       si=80e3, si_unit="W", scale=1e3),
    _v("sec4.tesla_motor", "Tesla Model S combined electric motor [7]", "581", "kW", "section 4", "-", "cited",
       si=581e3, si_unit="W", scale=1e3),
    # --- section 1 -------------------------------------------------------------------------------------------
    _v("sec1.leaf_range", "Nissan Leaf MY 2016 range with a 24-kWh battery (7.2 km/kWh) [7]", "172", "km",
       "section 1", "-", "cited", si=172e3, si_unit="m", scale=1e3),
    _v("sec1.tesla_range", "Tesla Model S 100-kWh range (5.5 km/kWh) [7]", "550", "km", "section 1", "-",
       "cited", si=550e3, si_unit="m", scale=1e3),
    _v("sec1.lit_exp", "experimental average power of parasitic schemes [23,26]", "10's of W", "", "section 1",
       "-", "cited", relation="text"),
    _v("sec1.lit_theory", "theoretical predictions of parasitic schemes", "10's of W [23,24] to 1's of kW [19,22]",
       "", "section 1", "-", "cited", relation="text"),
    _v("sec1.motor", "power consumption of EV electric motors [7]", "100's of kW", "", "section 1", "-", "cited",
       relation="text"),
)
"""Every printed number, in the order of the report's summary table."""

_BY_KEY = {v.key: v for v in PAPER_VALUES}
if len(_BY_KEY) != len(PAPER_VALUES):  # pragma: no cover - a typo in the table above
    raise RuntimeError("duplicate PaperValue keys")


def get(key: str) -> PaperValue:
    """The printed value with this key.

    Parameters
    ----------
    key : str
        A :attr:`PaperValue.key` [-].

    Returns
    -------
    PaperValue

    Raises
    ------
    InputError
        For an unknown key (the message lists the groups).
    """
    try:
        return _BY_KEY[key]
    except KeyError:
        groups = sorted({k.split(".")[0] for k in _BY_KEY})
        raise InputError(f"unknown paper value {key!r}; keys start with one of {', '.join(groups)}") from None


def values_for(study: str | None = None, *, kinds: tuple[str, ...] | None = None) -> tuple[PaperValue, ...]:
    """The printed values one study is compared with (or all), optionally of some kinds only.

    Parameters
    ----------
    study : str, optional
        Study name (``"table3"``); None for every value [-].
    kinds : tuple of str, optional
        Kinds to keep (:data:`KINDS`) [-].

    Returns
    -------
    tuple of PaperValue
    """
    if kinds is not None:
        bad = [k for k in kinds if k not in KINDS]
        if bad:
            raise InputError(f"unknown kind(s) {bad}; valid: {', '.join(KINDS)}")
    return tuple(v for v in PAPER_VALUES if (study is None or v.study == study)
                 and (kinds is None or v.kind in kinds))
