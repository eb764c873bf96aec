"""What a run did to the device as built: the worst demagnetisation margin reached, the coil's current and heat.

Called by :func:`magspring.solve.assemble.build_result` after the summary metrics exist, for the physical models
(:class:`~magspring.PhysicalModel`, :class:`~magspring.QuarterCar`) with a :class:`~magspring.MagneticSpring`.
Everything here is computed from the summary (the gap range reached, the mean electrical power) and the
system's parts; nothing reruns the dynamics.

Demagnetisation
    The reverse field in each magnet grows as the moving magnet closes on a fixed one, so the worst point of a run
    is at its nearest approach to either magnet: the smallest gap reached ``min_gap_m`` and the largest
    ``max_gap_m`` (nearest the top magnet). Both are checked at the face centres, where the reverse field of these
    stacks peaks (:func:`magspring.physics.demag_screen.axis_reverse_field`, closed form, ~3 ms; the whole-face
    :func:`magspring.physics.demag.demagnetisation` agrees there and is used when the fixed magnets differ from
    the moving one), cached per spring and gap (to 0.1 mm, rounded towards the nearer magnet so the check is never
    optimistic). ``margin = 1 - H_rev / H_cj(T)`` at the spring's temperature;
    a negative margin is flagged ``"demagnetisation"``: irreversible loss is expected.

Coil
    The coil's RMS current follows from the ledger exactly: the electrical dissipation is ``<i^2> (R_c + R_L)``,
    so ``I_rms = sqrt(P_e / (R_c + R_L))`` [A] and the copper loss ``I_rms^2 R_c`` [W]. With a declared
    :class:`~magspring.physics.winding.Winding` (``device.winding``) the current density ``I_rms / A_wire`` and
    the steady temperature rise of the winding (:meth:`~magspring.physics.winding.Winding.temperature_rise`) are
    added, and a limit exceeded is flagged ``"coil-thermal"``.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

from magspring.physics.winding import NATURAL_CONVECTION
from magspring.solve._memo import MISSING, BoundedMemo, ObjectMemo

__all__ = ["device_summary"]

_GAP_ROUND = 1e-4  # [m] gaps are rounded to this (towards the nearer magnet) for the cached check


def _spring_of(system: Any):
    sp = getattr(system, "suspension_spring", None)
    if sp is None and type(system).__name__ == "PhysicalModel":
        sp = getattr(system, "spring", None)
    return sp if isinstance(sp, _spring_class()) else None


_CLASSES: list[type] = []


def _spring_class() -> type:
    """:class:`~magspring.physics.spring.MagneticSpring` (imported on first use)."""
    if not _CLASSES:
        from magspring.physics.spring import MagneticSpring

        _CLASSES.append(MagneticSpring)
    return _CLASSES[0]


def _identical(spring) -> bool:
    """The three magnets are equal (the axis screen applies) [-]."""
    return all(v is None or float(v) == float(ref) for v, ref in (
        (spring.fixed_radius, spring.radius), (spring.fixed_thickness, spring.thickness),
        (spring.fixed_remanence, spring.remanence)))


@lru_cache(maxsize=512)
def _margin(spring, gap: float) -> tuple[float, float, str]:
    """(margin [-], reverse field [A/m], magnet name) at one gap [m]: the face centres (on the axis, closed form)
    for three equal magnets, else the whole-face check."""
    import numpy as np

    from magspring.physics.demag import MAGNET_NAMES, demagnetisation
    from magspring.physics.demag_screen import axis_reverse_field

    if _identical(spring):
        h = axis_reverse_field(spring.radius, spring.thickness, spring.travel, [[gap]],
                               remanence=spring.effective_remanence, mu0=float(spring.mu0))[0, 0]
    else:
        h = demagnetisation(spring, gap).h_rev[0]
    k = int(np.argmax(h))
    hcj = float(spring.material.coercivity(spring.temperature))
    return 1.0 - float(h[k]) / hcj, float(h[k]), str(MAGNET_NAMES[k])


_SPRINGS = BoundedMemo(64)  # id -> (a spring or winding, its memo: the verdicts of the gaps its runs reached)
_VERDICTS_SIZE = 4096  # margins and verdicts remembered per spring (~1 kB each)


def _memo_of(obj) -> dict:
    """A memo for one frozen object (a spring or a winding), found by ``id`` (a dataclass's hash walks all its
    fields, a dictionary by ``id`` does not; the entry holds the object, so the id stays its own)."""
    hit = _SPRINGS.get(id(obj))
    if hit is not None and hit[0] is obj:
        return hit[1]
    memo: dict = {}
    _SPRINGS.put(id(obj), (obj, memo))
    return memo


def _demag(spring, gaps: tuple[float, ...]) -> tuple[tuple[tuple[str, Any], ...], tuple[str, str] | None]:
    """The summary entries and the flag (or None) of the demagnetisation check at the rounded ``gaps`` [m] (the
    run's extremes, smallest first), memoised per spring: every value is a function of the spring and the gaps."""
    memo = _memo_of(spring)
    hit = memo.get(gaps)
    if hit is not None:
        return hit
    checked = []
    for g in gaps:
        m = memo.get(g)
        if m is None:
            m = memo[g] = _margin(spring, g)
        checked.append((g, *m))
    gap, margin, h_rev, magnet = min(checked, key=lambda c: c[1])
    entries = (("demag_margin_min", margin), ("demag_reverse_field_A_per_m", h_rev), ("demag_worst_gap_m", gap),
               ("demag_worst_magnet", magnet), ("demag_grade", spring.grade),
               ("demag_temperature_C", float(spring.temperature)))
    flag = None
    if margin < 0.0:
        flag = ("demagnetisation",
                f"irreversible demagnetisation expected: the {magnet} magnet's reverse field reaches "
                f"{h_rev / 1e3:.0f} kA/m at gap {gap * 1e3:.1f} mm, above H_cj of {spring.grade} at "
                f"{spring.temperature:g} C (margin {margin:+.3f}); a higher-H_cj grade or more travel "
                f"margin avoids it")
    if len(memo) >= _VERDICTS_SIZE:  # a long sweep over many gap pairs: start afresh rather than grow
        memo.clear()
    memo[gaps] = (entries, flag)
    return entries, flag


def _rounded(gap: float, travel: float) -> float:
    """The gap rounded to 0.1 mm towards the nearer magnet (a pessimistic check), clipped to [0, L] [m]."""
    if gap <= 0.5 * travel:
        g = math.floor(gap / _GAP_ROUND) * _GAP_ROUND
    else:
        g = math.ceil(gap / _GAP_ROUND) * _GAP_ROUND
    return min(max(g, 0.0), travel)


def device_summary(system: Any, summary: dict[str, Any]) -> tuple[dict[str, Any], list[tuple[str, str]]]:
    """Device figures of a finished run and the flags they raise (module docstring).

    Parameters
    ----------
    system : PhysicalModel or QuarterCar
        The simulated system [-] (others give nothing).
    summary : dict
        The run's summary metrics (``min_gap_m`` [m], ``max_gap_m`` [m], ``mean_electrical_power_W`` [W]).

    Returns
    -------
    (dict, list of (str, str))
        New summary keys (``demag_margin_min`` [-], ``demag_reverse_field_A_per_m`` [A/m], ``demag_worst_gap_m``
        [m], ``demag_worst_magnet``, ``coil_current_rms_A`` [A], ``coil_loss_W`` [W], and with a declared
        winding ``coil_current_density_A_per_mm2`` [A/mm^2], ``coil_temperature_rise_K`` [K]) and
        ``(flag, message)`` pairs for the result's flags and message.
    """
    out: dict[str, Any] = {}
    flags: list[tuple[str, str]] = []
    parts = _parts_of(system)
    if parts is None:
        return out, flags
    spring, L, coil, r_tot, r_coil, winding = parts
    g_lo, g_hi = summary.get("min_gap_m"), summary.get("max_gap_m")
    lo = g_lo is not None and math.isfinite(g_lo)
    hi = g_hi is not None and math.isfinite(g_hi)
    if lo and hi:
        gaps: tuple[float, ...] = (_rounded(float(g_lo), L), _rounded(float(g_hi), L))
    else:
        gaps = (_rounded(float(g_lo), L),) if lo else (_rounded(float(g_hi), L),) if hi else ()
    if gaps:
        entries, flag = _demag(spring, gaps)
        out.update(entries)
        if flag is not None:
            flags.append(flag)
    pe = summary.get("mean_electrical_power_W")
    if coil is not None and pe is not None and math.isfinite(pe) and pe >= 0.0:
        i_rms = math.sqrt(pe / r_tot)
        out["coil_current_rms_A"] = i_rms
        out["coil_loss_W"] = i_rms * i_rms * r_coil
        if winding is not None:
            j, rise, warn = _winding_figures(winding, i_rms, out["coil_loss_W"])
            out["coil_current_density_A_per_mm2"] = j / 1e6
            out["coil_temperature_rise_K"] = rise
            if warn:
                flags.append(("coil-thermal", "; ".join(warn)))
    return out, flags


def _parts_of(system: Any) -> tuple | None:
    """(spring, travel [m], coil, R_coil + R_L [ohm], R_coil [ohm], winding) of a system (None without a
    :class:`~magspring.physics.spring.MagneticSpring`), memoised per frozen system object (its parts are frozen
    too), which the memo holds weakly (like ``magspring.solve.packing.shared_pack``)."""
    parts = _SYSTEMS.lookup(system)
    if parts is not MISSING:
        return parts
    parts = _parts(system)
    if getattr(getattr(type(system), "__dataclass_params__", None), "frozen", False):
        _SYSTEMS.store(system, parts)  # (a mutable object: look again every time)
    return parts


_SYSTEMS = ObjectMemo(256)


def _parts(system: Any) -> tuple | None:
    spring = _spring_of(system)
    if spring is None:
        return None
    coil = getattr(system, "coil", None)
    r_tot = r_coil = winding = None
    if coil is not None:
        r_tot = float(coil.r_coil) + float(coil.r_load)
        r_coil = float(coil.r_coil)
        device = getattr(system, "device", None)
        winding = getattr(device, "winding", None) if device is not None else None
    return spring, float(spring.travel), coil, r_tot, r_coil, winding


def _winding_figures(winding, i_rms: float, loss: float) -> tuple[float, float, list[str]]:
    """``Winding.current_density(i_rms)`` [A/m^2], ``Winding.temperature_rise(loss)`` [K] and
    ``Winding.limit_warnings(i_rms)`` [-] of an RMS current ``i_rms`` [A] and a copper loss ``loss`` [W].

    The same IEEE operations as those methods, on Python floats (they take arrays and check them: ~10 us for the
    three); the warnings' text comes from :meth:`~magspring.physics.winding.Winding.limit_warnings` itself, called
    when a figure is within 1e-9 of its limit or beyond it (tests/test_overhead_identity.py compares all three with
    the methods)."""
    memo = _memo_of(winding)
    c = memo.get("figures")
    if c is None:  # its properties, computed once (the winding is frozen)
        c = memo["figures"] = (winding.wire_area, NATURAL_CONVECTION * winding.outer_surface, winding.resistance,
                               winding.current_density_limit, winding.max_temperature)
    area, cooling, resistance, j_lim, t_max = c
    j = abs(i_rms) / area
    rise = loss / cooling
    # limit_warnings: the density, and ambient (20 C) + the rise of the winding's own copper loss I^2 R(T)
    t = 20.0 + (i_rms * i_rms * resistance) / cooling
    near = j > j_lim * (1.0 - 1e-9) or t > t_max - 1e-9 * max(abs(t_max), 1.0)
    return j, rise, (winding.limit_warnings(i_rms) if near else [])
