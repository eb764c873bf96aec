"""``magspring spring`` and ``magspring force``: statics of the three-magnet spring and the pair force laws."""

from __future__ import annotations

import math
from dataclasses import fields, replace
from typing import Annotated, Optional

import numpy as np
import typer

from magspring.cli.app import app
from magspring.cli.common import console, fmt, print_json, print_table, q
from magspring.cli.spring_device import apply_material, device_report, device_rows, print_device
from magspring.constants import PAPER_MU_0, G
from magspring.errors import InputError, PhysicsError
from magspring.physics.magnets import FORCE_MODELS, magnet_force
from magspring.physics.spring import MagneticSpring
from magspring.presets import get_preset, preset_names

_MODEL_HELP = f"force law: {', '.join(FORCE_MODELS)}"


class _PresetLoad:
    """What ``spring --preset NAME`` takes from a preset of any kind: its magnetic spring, load and damping."""

    def __init__(self, name: str) -> None:
        from magspring.dynamics.quarter_car import QuarterCar
        from magspring.presets import preset_kind

        obj = get_preset(name)
        self.name, self.kind = name, preset_kind(name)
        if isinstance(obj, QuarterCar):
            sp, self.mass, self.role = obj.suspension_spring, float(obj.sprung_mass), "suspension spring"
            self._zeta = lambda: float(obj.damping_ratio)  # (c_m + c_e) / (2 sqrt(k m_s)), tangent stiffness
        else:
            sp, self.role = getattr(obj, "spring", None), "spring"
            self.mass = getattr(obj, "mass", None)
            damping = getattr(obj, "damping", None)
            self._zeta = (lambda: float(damping.total)) if damping is not None else (lambda: 0.3)
        if not isinstance(sp, MagneticSpring):
            with_magnets = [n for n in preset_names() if _magnetic_spring_of(n) is not None]
            raise InputError(
                f"preset {name!r} ({self.kind}) has no magnetic spring (its {self.role} is "
                f"{type(sp).__name__}); presets with one: {', '.join(with_magnets) or '-'}"
            )
        self.spring: MagneticSpring = sp

    @property
    def zeta(self) -> float:
        """The preset's total damping ratio [-]."""
        return self._zeta()


def _magnetic_spring_of(name: str) -> MagneticSpring | None:
    from magspring.dynamics.quarter_car import QuarterCar

    obj = get_preset(name)
    sp = obj.suspension_spring if isinstance(obj, QuarterCar) else getattr(obj, "spring", None)
    return sp if isinstance(sp, MagneticSpring) else None


def _same_magnets(a: MagneticSpring, b: MagneticSpring) -> bool:
    """Same magnets and travel (the force law may differ)."""
    return all(getattr(a, f.name) == getattr(b, f.name) for f in fields(MagneticSpring) if f.name != "model")


def _magnets_preset(spring: MagneticSpring, own: str | None) -> str | None:
    """The 1-DOF preset whose magnets ``spring`` has (``own`` first), or None [-]."""
    from magspring.presets import presets_of_kind

    one_dof = presets_of_kind("1-dof")
    for n in sorted(one_dof, key=lambda n: n != own):  # the preset itself first
        sp = _magnetic_spring_of(n)
        if sp is not None and _same_magnets(sp, spring):
            return n
    return None


def _spring_from_options(preset, radius, thickness, travel, remanence, model, grade=None,
                         temperature=None) -> tuple[MagneticSpring, object, str]:
    sp, p = _geometry_from_options(preset, radius, thickness, travel, remanence, model)
    default = "preset value" if p is not None else "default 1.45 T"
    sp, origin = apply_material(sp, grade=grade, temperature=q(temperature, "temperature"),
                                remanence_given=remanence is not None, default_origin=default)
    return sp, p, origin


def _geometry_from_options(preset, radius, thickness, travel, remanence, model) -> tuple[MagneticSpring, object]:
    if preset is not None:
        p = _PresetLoad(preset)
        sp = p.spring
        kw = {}
        for name, val in (("radius", radius), ("thickness", thickness), ("travel", travel)):
            if val is not None:
                kw[name] = q(val, "length")
        if remanence is not None:
            kw["remanence"] = q(remanence, "flux_density")
        return replace(sp, model=model or sp.model, **kw), p
    missing = [n for n, v in (("--radius", radius), ("--thickness", thickness), ("--travel", travel)) if v is None]
    if missing:
        raise InputError(f"give --preset NAME or all of --radius, --thickness, --travel (missing {', '.join(missing)})")
    return (
        MagneticSpring(
            radius=q(radius, "length"),
            thickness=q(thickness, "length"),
            travel=q(travel, "length"),
            remanence=q(remanence, "flux_density") if remanence is not None else 1.45,
            model=model or "exact",
        ),
        None,
    )


def spring_report(spring: MagneticSpring, mass: float, zeta: float) -> dict:
    """Statics of ``spring`` carrying ``mass`` [kg], with the paper's Eq. (9) quantity beside the tangent one."""
    y0 = spring.equilibrium(mass)
    k = float(spring.stiffness(y0))
    wn = math.sqrt(k / mass)
    fb, ft = float(spring.bottom_force(y0)), float(spring.top_force(y0))
    # Eq. (9) radicand with the printed signs: (F_mag + F_magTop) / (m y) = (top - bottom) / (m y)
    radicand = (ft - fb) / (mass * y0)
    out = {
        "force_model": spring.model,
        "radius_m": spring.radius,
        "thickness_m": spring.thickness,
        "travel_m": spring.travel,
        "remanence_T": spring.remanence,
        "mass_kg": mass,
        "equilibrium_gap_m": y0,
        "gap_to_top_m": spring.travel - y0,
        "bottom_force_at_equilibrium_N": fb,
        "top_force_at_equilibrium_N": ft,
        "tangent_stiffness_N_per_m": k,
        "natural_frequency_Hz": wn / (2 * math.pi),
        "max_load_N": spring.max_load,
        "max_load_kg": spring.max_load / G,
        "zeta": zeta,
        "tangent_damping_N_s_per_m": 2.0 * zeta * mass * wn,
        "paper_eq9_radicand_1_per_s2": radicand,
        "paper_eq9_imaginary": bool(radicand < 0),  # then the two Eq. (9) quantities below are omitted
        "paper_eq9_natural_frequency_Hz": (math.sqrt(radicand) / (2 * math.pi)) if radicand >= 0 else None,
        "paper_eq9_damping_N_s_per_m": (2.0 * zeta * mass * math.sqrt(radicand)) if radicand >= 0 else None,
        "magnet_mass_kg": spring.magnet_mass,
        "moving_magnet_mass_kg": spring.moving_magnet_mass,
    }
    if spring.model == "exact":
        c0, cl = spring.contact_forces()
        out["contact_force_bottom_N"] = c0
        out["contact_force_top_N"] = cl
    else:
        out["contact_force_bottom_N"] = None
        out["contact_force_top_N"] = None
    return out


@app.command("spring")
def spring_cmd(
    preset: Annotated[Optional[str], typer.Option(  # noqa: UP045
        help="preset name, e.g. paper-n52 or medium-car (a quarter car: its suspension spring)")] = None,
    radius: Annotated[Optional[str], typer.Option(help="magnet radius, e.g. 0.12 or 120mm")] = None,  # noqa: UP045
    thickness: Annotated[Optional[str], typer.Option(help="magnet thickness, e.g. 120mm")] = None,  # noqa: UP045
    travel: Annotated[Optional[str], typer.Option(help="free travel L, e.g. 0.5m")] = None,  # noqa: UP045
    remanence: Annotated[Optional[str], typer.Option(help="remanence B_r, e.g. 1.45T")] = None,  # noqa: UP045
    mass: Annotated[Optional[str], typer.Option(help="supported mass, e.g. 400kg (default: preset)")] = None,  # noqa: UP045
    force_model: Annotated[Optional[str], typer.Option("--force-model", help=_MODEL_HELP)] = None,  # noqa: UP045
    zeta: Annotated[Optional[float], typer.Option(help="damping ratio for the damping columns [-]")] = None,  # noqa: UP045
    grade: Annotated[Optional[str], typer.Option(  # noqa: UP045
        help="magnet grade, e.g. N52, N42SH, N38UH (B_r becomes its minimum unless --remanence is given)")] = None,
    temperature: Annotated[Optional[str], typer.Option(  # noqa: UP045
        help="magnet temperature, e.g. 80C, 80degC, 353.15K (a bare number is C; default 20C)")] = None,
    json_out: Annotated[bool, typer.Option("--json", help="print one JSON object (SI units in the keys)")] = False,
) -> None:
    """Static equilibrium, tangent stiffness, natural frequency and contact forces of a three-magnet spring.

    ``--preset`` takes any preset with a magnetic spring: a quarter-car preset gives its suspension spring at its
    sprung mass (and its suspension damping ratio), and the output says whose magnets those are. Beside the statics:
    grade, magnet temperature and effective B_r, the demagnetisation margin at the static gap and at the stops, the
    lateral and tilt stiffness, ride height against temperature and payload, the stray field and the declared coil.
    """
    sp, p, origin = _spring_from_options(preset, radius, thickness, travel, remanence, force_model, grade,
                                         temperature)
    if mass is not None:
        m = q(mass, "mass")
    elif p is not None and p.mass is not None:
        m = p.mass
    else:
        raise InputError("give --mass (e.g. --mass 400kg) or a --preset that defines one")
    if m is None or not m > 0:
        raise InputError(f"--mass must be > 0 kg, got {mass!r}")
    z = zeta if zeta is not None else (p.zeta if p is not None else 0.3)
    if not (math.isfinite(z) and z >= 0):
        raise InputError(f"--zeta must be >= 0, got {zeta!r}")
    rep = spring_report(sp, m, z)
    magnets = _magnets_preset(sp, p.name if p is not None else None)
    rep["preset"] = p.name if p is not None else None
    rep["preset_kind"] = p.kind if p is not None else None
    rep["magnets_preset"] = magnets
    from magspring.presets import preset_winding

    winding = preset_winding(p.name) if p is not None else None
    rep.update(device_report(sp, m, rep["equilibrium_gap_m"], remanence_origin=origin, winding=winding,
                             winding_owner=p.name if p is not None else None,
                             remanence_from_grade=grade is not None and remanence is None))
    if json_out:
        # a quantity that does not exist (Eq. 9 with a negative radicand) is omitted, never null
        print_json({k: v for k, v in rep.items() if v is not None})  # an infinite max_load stays (as null)
        return
    if p is not None and (p.kind != "1-dof" or magnets != p.name):
        # a quarter car (or a preset borrowing another's magnets): say whose magnets, at which load and damping
        base = _magnets_preset(p.spring, p.name)
        if magnets is not None:
            whose = f"the {magnets} magnets"
        elif base is not None:
            whose = f"the {base} magnets as changed by the options"
        else:
            whose = f"{p.name}'s own magnets" + (" as changed by the options" if sp != p.spring else "")
        load = (f"--mass {fmt(m, 'kg')}" if mass is not None else
                f"its {'sprung ' if p.kind == 'quarter-car' else ''}mass {fmt(m, 'kg')}")
        damp = f"--zeta {z:g}" if zeta is not None else f"its damping ratio {z:.3g}"
        console.print(f"{p.name} is a {p.kind} preset: its {p.role} uses {whose}; analysed at {load}, {damp}")
    rows = [
        ("force model", rep["force_model"]),
        ("magnets R x h, travel L", f"{sp.radius:g} m x {sp.thickness:g} m, L = {sp.travel:g} m"),
        ("mass", fmt(m, "kg")),
        ("equilibrium gap y0", fmt(rep["equilibrium_gap_m"], "m")),
        ("tangent stiffness -dF/dy", fmt(rep["tangent_stiffness_N_per_m"], "N/m")),
        ("natural frequency (tangent)", fmt(rep["natural_frequency_Hz"], "Hz")),
        ("paper Eq. (9) radicand (F_mag+F_magTop)/(m y)", fmt(rep["paper_eq9_radicand_1_per_s2"], "1/s^2")),
        (
            "paper Eq. (9) natural frequency",
            fmt(rep["paper_eq9_natural_frequency_Hz"], "Hz")
            if rep["paper_eq9_natural_frequency_Hz"] is not None
            else "imaginary (negative radicand)",
        ),
        (
            "contact force bottom / top",
            f"{fmt(rep['contact_force_bottom_N'], 'N')} / {fmt(rep['contact_force_top_N'], 'N')}",
        ),
        ("max static load", f"{fmt(rep['max_load_N'], 'N')} ({fmt(rep['max_load_kg'], 'kg')})"),
        ("magnet mass (3 magnets)", fmt(rep["magnet_mass_kg"], "kg")),
        *device_rows(rep),
    ]
    print_table("magspring spring", rows)
    print_device(rep)


@app.command("force")
def force_cmd(
    gap: Annotated[list[str], typer.Option(help="gap(s), repeat or comma-separate: --gap 1mm,5mm")],
    radius: Annotated[str, typer.Option(help="magnet radius, e.g. 10mm")],
    thickness: Annotated[str, typer.Option(help="magnet thickness, e.g. 10mm")],
    remanence: Annotated[str, typer.Option(help="remanence B_r")] = "1.45",
    model: Annotated[Optional[str], typer.Option(help=_MODEL_HELP + " (default: all three)")] = None,  # noqa: UP045
    paper_mu0: Annotated[bool, typer.Option("--paper-mu0", help="use the paper's mu0 = 1.26e-6 H/m")] = False,
    json_out: Annotated[bool, typer.Option("--json", help="print one JSON object")] = False,
) -> None:
    """Repulsive force between two coaxial cylindrical magnets at the given gap(s), for each force law."""
    gaps = [q(g.strip(), "length") for item in gap for g in item.split(",") if g.strip()]
    if not gaps:
        raise InputError("give at least one --gap")
    for g in gaps:
        if g < 0.0:
            raise InputError(f"--gap must be >= 0 [m] (face-to-face distance), got {g!r} m")
    models = [model] if model is not None else list(FORCE_MODELS)
    kw = dict(radius=q(radius, "length"), thickness=q(thickness, "length"), remanence=q(remanence, "flux_density"))
    if paper_mu0:
        kw["mu0"] = PAPER_MU_0
    res: dict[str, list] = {}
    for mname in models:
        vals = []
        for g in gaps:
            try:
                vals.append(float(magnet_force(g, model=mname, **kw)))
            except InputError:
                if g == 0.0 and mname != "exact":
                    vals.append(float("inf"))
                else:
                    raise
        res[mname] = vals
    if json_out:
        print_json({"gap_m": gaps, **{f"force_{k}_N": v for k, v in res.items()}, **{f"{k}_m": v for k, v in
                   (("radius", kw["radius"]), ("thickness", kw["thickness"]))}, "remanence_T": kw["remanence"]})
        return
    from rich.table import Table

    from magspring.cli.common import console

    t = Table(title="magnet pair force (repulsive positive)")
    t.add_column("gap [m]", justify="right")
    for mname in models:
        t.add_column(f"{mname} [N]", justify="right")
    for i, g in enumerate(gaps):
        t.add_row(f"{g:g}", *[fmt(res[mname][i], "", 6) if np.isfinite(res[mname][i]) else "inf" for mname in models])
    console.print(t)


__all__ = ["force_cmd", "spring_cmd", "spring_report"]

_ = PhysicsError  # re-exported for the error handler's isinstance checks
