"""The device section: what the physical model's device is as built and what its margins are.

Every number comes from the dataset of :func:`magspring.studies.device.device_study`: the demagnetisation margins
of the paper's N52 stack and of a high-H_cj grade at the static gap, the bump-stop engagement and contact, cold
and hot; the ride height against temperature; the stray field beside the 0.5 mT guidance; the guide's side load and
friction; the medium-car winding and its ``K_t(y)``; and one short road run. :func:`device_finding` gives the
sentence the report's findings carry. Text is plain: the writers escape it.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from magspring.report.blocks import _P, _Table
from magspring.report.numbers import NOT_COMPUTED, fmt_num

__all__ = ["device_blocks", "device_explanation", "device_finding", "device_text"]

_NEEDS = ("grade", "temperature", "point")
_WHERE = (("static", ("static",), "static gap"), ("stop", ("stop_bottom", "stop_top"), "bump-stop engagement"),
          ("contact", ("contact_bottom", "contact_top"), "contact"))


def _has(ds) -> bool:
    return ds is not None and all(d in ds.dims for d in _NEEDS) and "worst_margin" in ds


def _f(ds, name: str, scale: float = 1.0, sig: int = 3, **sel) -> str:
    if ds is None or name not in ds:
        return NOT_COMPUTED
    v = float(ds[name].sel(**sel).values) if sel else float(ds[name].values)
    return fmt_num(v * scale, sig) if math.isfinite(v) else NOT_COMPUTED


def _int(ds, name: str) -> str:
    return str(int(round(float(ds[name].values)))) if name in ds else NOT_COMPUTED


def _verdict(m: float) -> str:
    return "irreversible loss" if m < 0 else "marginal (knee)" if m < 0.1 else "holds"


def _worst(ds, grade: str, temperature: float, points: tuple[str, ...]) -> str:
    """The point of ``points`` with the smallest margin (the worse end of a mirrored pair)."""
    m = [float(ds["worst_margin"].sel(grade=grade, temperature=temperature, point=p).values) for p in points]
    return points[int(np.argmin(m))]


def _margin(ds, grade: str, temperature: float, where: str) -> float:
    pts = dict((k, p) for k, p, _ in _WHERE)[where]
    return float(ds["worst_margin"].sel(grade=grade, temperature=temperature,
                                        point=_worst(ds, grade, temperature, pts)).values)


def _grades(ds) -> tuple[str, str | None]:
    g = [str(x) for x in ds["grade"].values]
    return g[0], (g[1] if len(g) > 1 else None)


def _temps(ds) -> tuple[float, float]:
    t = [float(x) for x in ds["temperature"].values]
    return min(t), max(t)


def _state(margin: float) -> str:
    """What a margin means: above 0.1 the magnets hold, within 0.1 of 0 they sit at the knee (H_k ~ 0.9 H_cj)."""
    return "loses magnetisation" if margin < -0.1 else "sits at the demagnetisation knee" if margin < 0.1 else "holds"


def device_text(ds) -> str:
    """What the physical model's device is as built, as one paragraph [-].

    Parameters
    ----------
    ds : xarray.Dataset
        Output of :func:`magspring.studies.device.device_study` [-].

    Returns
    -------
    str
        Plain text.
    """
    if not _has(ds):
        return f"The device as built: {NOT_COMPUTED} (no device dataset in this run)."
    g0, _ = _grades(ds)
    cold, _ = _temps(ds)
    return (f"The physical model's device as built: the paper-n52 magnets in {g0} at {fmt_num(cold, 2)} C carrying "
            f"{fmt_num(ds.attrs.get('mass_kg'), 3)} kg; the medium-car transducer derived from its declared winding "
            f"(two counter-wound sections, {_int(ds, 'coil_turns')} turns, {_f(ds, 'coil_resistance')} ohm, "
            f"{_f(ds, 'coil_inductance', 1e3)} mH, {_f(ds, 'coil_copper_mass')} kg of copper), its coupling K_t(y) "
            f"tabulated over the travel ({_f(ds, 'k_t_static')} N/A at the static gap) and its inductance in the "
            f"dynamics; the guide's Coulomb friction (mu {fmt_num(ds.attrs.get('guide_mu_kinetic'), 2)}, radial "
            f"clearance {fmt_num(1e6 * float(ds.attrs.get('guide_clearance_m', math.nan)), 3)} um) on the side load "
            f"set by the magnet's lateral and tilt stiffness. The quarter-car rows of Table 3 and Figs. 10-13 use "
            f"this device.")


def device_explanation(ds) -> str:
    """Why the device's numbers are not in the paper: what the paper's model leaves out, and what is left out here.

    Parameters
    ----------
    ds : xarray.Dataset or None
        Output of :func:`magspring.studies.device.device_study` [-].

    Returns
    -------
    str
        Plain text.
    """
    return ("The paper's model has no magnet material, coil or guide: rigid ideal N52 magnets at one temperature, "
            "a damping coefficient in place of a winding and no friction, so it prints no demagnetisation margin, "
            "K_t or friction loss. magspring derives them from the same charge model as the force "
            "(magspring.physics.demag, .winding, .guide; checked against magpylib in the tests). The margin uses "
            "the datasheet minimum H_cj (N52: the lower of the published 876 and 955 kA/m) and recoil "
            "permeability 1; the knee field H_k (about 0.9-0.95 H_cj) makes a margin below 0.1 already marginal, "
            "and the vendors' maximum operating temperature (rated at a stated L/D) is information only: the "
            "margin at the gaps reached, not the rating, decides.")


def device_finding(ds) -> str | None:
    """The findings sentence: the paper's stack at the demagnetisation knee, hot and at the stops, and the survivor.

    Parameters
    ----------
    ds : xarray.Dataset
        Output of :func:`magspring.studies.device.device_study` [-].

    Returns
    -------
    str or None
        Plain text with numbers read from ``ds``; None without the dataset's axes.
    """
    if not _has(ds):
        return None
    g0, g1 = _grades(ds)
    cold, hot = _temps(ds)
    m_static, m_stop = _margin(ds, g0, cold, "static"), _margin(ds, g0, cold, "stop")
    m_hot, m_contact_hot = _margin(ds, g0, hot, "static"), _margin(ds, g0, hot, "contact")
    text = (f"The paper's {g0} stack {_state(m_static)} at its static gap at {fmt_num(cold, 2)} C (demagnetisation "
            f"margin {fmt_num(m_static, 2)}; negative means irreversible loss) and {_state(m_stop)} at the bump "
            f"stops (margin {fmt_num(m_stop, 2)}); at {fmt_num(hot, 2)} C the margin is {fmt_num(m_hot, 2)} at the "
            f"static gap and {fmt_num(m_contact_hot, 2)} at contact")
    if g1 is not None:
        m1 = min(_margin(ds, g1, t, w) for t in (cold, hot) for w in ("static", "stop", "contact"))
        verdict = "survives everywhere" if m1 >= 0 else "does not survive"
        text += (f". {g1} {verdict} (worst margin {fmt_num(m1, 2)} at {fmt_num(hot, 2)} C) at a cost: static gap "
                 f"{_f(ds, 'survivor_static_gap')} m instead of {_f(ds, 'static_gap')} m and K_t "
                 f"{_f(ds, 'survivor_k_t_static')} N/A instead of {_f(ds, 'k_t_static')} N/A")
    return text + "."


def _rows_demag(ds) -> tuple[tuple[str, ...], ...]:
    rows = []
    for g in (str(x) for x in ds["grade"].values):
        for t in (float(x) for x in ds["temperature"].values):
            for _, pts, label in _WHERE:
                p = _worst(ds, g, t, pts)
                sel = {"grade": g, "temperature": t, "point": p}
                m = float(ds["worst_margin"].sel(**sel).values)
                rows.append((g, fmt_num(t, 2), label, _f(ds, "gap", 1e3, **sel),
                             str(ds["worst_magnet"].sel(**sel).values), _f(ds, "worst_r", 1e3, **sel),
                             _f(ds, "worst_h_rev", 1e-3, 4, **sel), _f(ds, "hcj", 1e-3, 4, grade=g, temperature=t),
                             fmt_num(m, 3), _verdict(m)))
    return tuple(rows)


def _rows_device(ds) -> tuple[tuple[str, str], ...]:
    g0, g1 = _grades(ds)
    rows = [("Static gap, " + g0 + " at 20 C [mm]", _f(ds, "static_gap", 1e3))]
    if "ride_height" in ds and "ride_temperature" in ds.coords:
        for g in (str(x) for x in ds["grade"].values):
            cells = ", ".join(f"{fmt_num(float(t), 2)} C: {_f(ds, 'ride_height', 1e3, grade=g, ride_temperature=t)}"
                              for t in ds["ride_temperature"].values)
            rows.append((f"Ride height, {g} [mm]", cells))
    if "stray_field" in ds:
        lim = _f(ds, "pacemaker_limit", 1e3)
        for d in ds["direction"].values:
            cells = ", ".join(f"{fmt_num(float(x), 3)} m: {_f(ds, 'stray_field', 1e3, direction=d, distance=x)}"
                              + (" (above)" if float(ds["stray_field"].sel(direction=d, distance=x))
                                 > float(ds["pacemaker_limit"]) else "")
                              for x in ds["distance"].values)
            rows.append((f"Stray field, {d} [mT] (guidance {lim} mT)", cells))
    rows += [("Lateral stiffness at the static gap [N/m]", _f(ds, "lateral_stiffness", sig=4)),
             ("Tilt stiffness at the static gap [N m/rad]", _f(ds, "tilt_stiffness", sig=4)),
             ("Guide side load / kinetic friction at the static gap [N]",
              f"{_f(ds, 'guide_side_load')} / {_f(ds, 'guide_friction')}"),
             ("Winding: turns, R [ohm], L [mH], copper [kg]",
              f"{_int(ds, 'coil_turns')}, {_f(ds, 'coil_resistance', sig=4)}, "
              f"{_f(ds, 'coil_inductance', 1e3)}, {_f(ds, 'coil_copper_mass')}"),
             ("K_t at the static gap [N/A]", _f(ds, "k_t_static", sig=4)),
             ("Electrical damping c_e at the static gap / eddy damping of a continuous 2 mm aluminium former [N s/m]",
              f"{_f(ds, 'c_e_static', sig=4)} / {_f(ds, 'c_eddy_tube', sig=4)}")]
    if "k_t" in ds and ds["k_t"].size:
        kt, gap = np.asarray(ds["k_t"].values, float), np.asarray(ds["kt_gap"].values, float)
        span = 1e3 * float(np.max(np.abs(gap - float(ds["static_gap"].values))))
        rows.append((f"K_t over the static gap +-{fmt_num(span, 3)} mm [N/A]",
                     f"{fmt_num(float(kt.min()), 4)} to {fmt_num(float(kt.max()), 4)}"))
    if g1 is not None:
        rows.append((f"{g1}: static gap [mm], K_t with the coil re-centred [N/A]",
                     f"{_f(ds, 'survivor_static_gap', 1e3)}, {_f(ds, 'survivor_k_t_static', sig=4)}"))
    try:
        flags = ", ".join(json.loads(str(ds.attrs.get("road_flags", "[]")))) or "none"
    except ValueError:
        flags = str(ds.attrs.get("road_flags"))
    road = (f"ISO 8608 class {ds.attrs.get('road_class', '?')} at {fmt_num(ds.attrs.get('speed_kmh'), 3)} km/h, "
            f"{fmt_num(ds.attrs.get('road_duration_s'), 3)} s")
    rows += [(f"Road run ({road}): status, flags", f"{ds.attrs.get('road_status', NOT_COMPUTED)}, {flags}"),
             ("Road run: worst demagnetisation margin (gap [mm])",
              f"{_f(ds, 'road_demag_margin_min')} ({_f(ds, 'road_demag_worst_gap', 1e3)})"),
             ("Road run: coil current density [A/mm^2], temperature rise [K]",
              f"{_f(ds, 'road_coil_current_density')}, {_f(ds, 'road_coil_temperature_rise')}"),
             ("Road run: friction / eddy / load power [W]",
              f"{_f(ds, 'road_friction_power')} / {_f(ds, 'road_eddy_power')} / {_f(ds, 'road_load_power')}")]
    return tuple(rows)


def device_blocks(ds) -> list[Any]:
    """The device section's paragraphs and tables, as report blocks.

    Parameters
    ----------
    ds : xarray.Dataset
        Output of :func:`magspring.studies.device.device_study` [-].

    Returns
    -------
    list
        Blocks of :mod:`magspring.report.blocks` [-].
    """
    if not _has(ds):
        return [_P(f"Device table {NOT_COMPUTED}: the dataset lacks its grade, temperature or point axis.", "nc")]
    out: list[Any] = [_P(device_text(ds))]
    finding = device_finding(ds)
    if finding:
        out.append(_P(finding))
    out.append(_Table(("Grade", "T [C]", "Where", "Gap [mm]", "Worst magnet", "r of peak [mm]", "H_rev [kA/m]",
                       "H_cj(T) [kA/m]", "Margin", "Verdict"), _rows_demag(ds),
                      caption="Demagnetisation: the largest reverse field along -M over each magnet's face and "
                              "depth (the worse end where two are mirrored), margin 1 - H_rev / H_cj(T)"))
    out.append(_Table(("Quantity", "This run"), _rows_device(ds), caption="The device's figures"))
    return out
