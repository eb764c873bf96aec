"""The full-face demagnetisation check of the design search's chosen design (the search screens on the axis).

:func:`magspring.studies.design.optimise_design` screens every generation on the magnets' axis
(:func:`magspring.physics.demag_screen.axis_reverse_field`); the chosen design is confirmed here with the full-face
:func:`magspring.physics.demag.demagnetisation` at the maximum temperature, and if that finds a point worse than the
axis and a negative margin, the next-best feasible design is taken.
"""

from __future__ import annotations

import math
from typing import Any

from magspring.physics.demag import MAGNET_NAMES, demagnetisation

_FULL_CHECKS = 20
"""Most feasible designs given the full-face demagnetisation check before the search gives up [-]."""


def _full_demag(ev, e):
    """Full-face :func:`demagnetisation` of design ``e`` at the maximum temperature, at the hot static gap and the
    bump-stop engagement gaps."""
    sp = ev.spring(e.key)
    y0 = e.statics.get("static_gap_hot_m", e.statics["static_gap_m"])
    lo, hi = ev.stop_gaps(e.travel)
    gaps = [y for y in (y0, lo, hi) if math.isfinite(y)]
    return demagnetisation(sp, gaps, temperature=ev.max_temperature)


def _demag_info(ev, e, rep, rejected: list, checked: int) -> dict[str, Any]:
    w = rep.worst
    y0 = e.statics.get("static_gap_hot_m", e.statics["static_gap_m"])
    lo, hi = ev.stop_gaps(e.travel)
    label = min(((abs(w["y"] - y0), "static gap"), (abs(w["y"] - lo), "bottom stop"), (abs(w["y"] - hi), "top stop")))
    axis = e.statics["demag_margin"]
    where = (f"{w['magnet']} magnet at the {label[1]} (y = {w['y'] * 1e3:.1f} mm), r = {w['r'] * 1e3:.1f} mm, "
             f"z = {w['z'] * 1e3:.1f} mm")
    return {"grade": e.grade, "temperature_C": ev.temperature, "max_temperature_C": ev.max_temperature,
            "hcj_A_per_m": rep.hcj, "gaps_m": rep.y.tolist(), "axis_margin": axis, "margin": w["margin"],
            "worst_h_rev_A_per_m": w["h_rev"], "worst_magnet": w["magnet"], "worst_gap": label[1],
            "worst_y_m": w["y"], "worst_r_m": w["r"], "worst_z_m": w["z"], "where": where,
            "face_worse_than_axis": bool(w["margin"] < axis - 1e-9),
            "margin_per_magnet": dict(zip(MAGNET_NAMES, rep.margin.min(axis=0).tolist(), strict=True)),
            "constraint": bool(ev.lim.get("demag", True)), "checked": checked, "rejected": rejected}


def _confirm_demag(ev, feasible: list, order=None):
    """The best feasible design that also passes the full-face demagnetisation check, and its check.

    Designs are taken in order of power (or of ``order``, a sort key); one whose full-face margin is negative (the
    face holds a point worse than the axis screen saw) is rejected and listed, up to :data:`_FULL_CHECKS` designs."""
    ranked = sorted(feasible, key=order or (lambda e: (e.power, -e.aw)), reverse=True)
    rejected: list[dict[str, Any]] = []
    for i, e in enumerate(ranked[:_FULL_CHECKS]):
        rep = _full_demag(ev, e)
        if not ev.lim.get("demag", True) or rep.worst_margin >= 0.0:
            return e, _demag_info(ev, e, rep, rejected, i + 1)
        rejected.append({"radius_m": e.radius, "thickness_m": e.thickness, "travel_m": e.travel, "grade": e.grade,
                         "axis_margin": e.statics["demag_margin"], "margin": rep.worst_margin,
                         "where": rep.worst})
    return None, {"checked": min(len(ranked), _FULL_CHECKS), "rejected": rejected}
