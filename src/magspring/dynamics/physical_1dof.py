"""The physical 1-DOF model: the three-magnet spring on a moving base, consistent signs, real damping.

Coordinates (DESIGN.md section 3): the state is the gap ``y`` to the bottom magnet (as a deviation from the static
equilibrium), the input is the base (wheel) acceleration ``u''(t)``. The equation of motion of the mass relative
to the base is

``m y'' = F(y) - m g - (c_m + c_e) y' - m u''(t)``            (magnetic force F from the exact charge model)

and the absolute body acceleration is ``y'' + u''``. With a coil the electrical force is ``K_t i`` and, with
inductance, ``L_c i' = K_t y' - (R_c + R_L) i``. Energy (relative frame):
``d/dt(m y'^2/2 + U(y) + m g y [+ L_c i^2/2]) = -c_m y'^2 - P_elec - m u'' y'``: the input work is
``-Int m u'' y' dt`` (the second term of the paper's Eq. 11).

With ``device=`` (:class:`~magspring.physics.device.DeviceTables`) the coupling is ``K_t(y)``, the eddy force
``-c_eddy(y) y'`` and the guide friction ``F_f(y, y')`` join the equation, and their losses join the ledger.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

from magspring._validate import check_keywords, check_nonnegative, check_positive, warn_if_implausible
from magspring.constants import G
from magspring.dynamics.common import BumpStop, check_bump_stop, check_device, check_transducer
from magspring.errors import InputError
from magspring.physics.device import DeviceTables
from magspring.physics.spring import MagneticSpring
from magspring.physics.springs import PolynomialSpring
from magspring.physics.transducer import Coil, Efficiency

__all__ = ["PhysicalModel"]


@dataclass(frozen=True, kw_only=True)
class PhysicalModel:
    """Physically consistent 1-DOF magnetic suspension on a moving base.

    Parameters
    ----------
    spring : MagneticSpring or PolynomialSpring
        Magnet geometry and force law (``"exact"`` uses the tabulated charge model in the compiled solvers), or a
        conventional polynomial spring about its static point (then give ``travel`` and ``static_gap``) [-].
    mass : float
        Supported mass m [kg] (moving magnet included).
    c_mech : float, optional
        Mechanical (non-electrical) damping c_m [N s/m], >= 0.
    c_elec : float, optional
        Electrical damping c_e [N s/m] when no coil model is given.
    coil : Coil, optional
        Coil/load model (K_t [N/A], R_coil [ohm], R_load [ohm], inductance [H]); overrides ``c_elec``.
    bump_stop : BumpStop, optional
        End stops (stiffness [N/m], clearance [m], damping [N s/m]).
    efficiency : Efficiency, optional
        Electronics chain [-] (applied to the load power for "recoverable" power).
    travel : float, optional
        Travel L [m] between the end stops, for a PolynomialSpring.
    static_gap : float, optional
        Static gap y0 [m] within the travel, for a PolynomialSpring.
    g : float, optional
        Gravity [m/s^2].
    device : DeviceTables, optional
        Position-dependent coil coupling K_t(y) [N/A], eddy damping c_eddy(y) [N s/m] and guide friction F_c(y)
        [N] on a gap grid covering the travel (default None: the constant coil, no eddy damping, no friction;
        results as without the field) [-].
    """

    spring: MagneticSpring | PolynomialSpring
    mass: float
    c_mech: float = 0.0
    c_elec: float | None = None
    coil: Coil | None = None
    bump_stop: BumpStop | None = None
    efficiency: Efficiency = Efficiency()
    travel: float | None = None
    static_gap: float | None = None
    g: float = G
    device: DeviceTables | None = None

    def __post_init__(self) -> None:
        if isinstance(self.spring, PolynomialSpring):
            if self.travel is None or self.static_gap is None:
                raise InputError("a PolynomialSpring needs travel [m] and static_gap [m]")
            L = check_positive("travel", self.travel, "[m]")
            warn_if_implausible("travel", L, "length")
            if not 0.0 < check_positive("static_gap", self.static_gap, "[m]") < L:
                raise InputError(f"static_gap ({self.static_gap} m) must lie inside the travel (0, {L}) m")
        elif not isinstance(self.spring, MagneticSpring):
            raise InputError(
                f"spring must be a MagneticSpring or PolynomialSpring, got {type(self.spring).__name__}"
            )
        elif self.travel is not None or self.static_gap is not None:
            raise InputError("travel and static_gap are set by the MagneticSpring; do not pass them")
        check_positive("mass", self.mass, "[kg]")
        warn_if_implausible("mass", self.mass, "mass")
        check_nonnegative("c_mech", self.c_mech, "[N s/m]")
        check_positive("g", self.g, "[m/s^2]")
        check_transducer(self.coil, self.c_elec)
        check_bump_stop(self.bump_stop, self.suspension_travel)
        object.__setattr__(self, "device", check_device(self.device, self.coil, self.suspension_travel, self.spring))

    @property
    def electrical_damping(self) -> float:
        """c_e [N s/m] (from the coil when given; inductance neglected)."""
        if self.coil is not None:
            return self.coil.damping
        return float(self.c_elec or 0.0)

    @property
    def total_damping(self) -> float:
        """c_m + c_e [N s/m]."""
        return float(self.c_mech) + self.electrical_damping

    @property
    def suspension_travel(self) -> float:
        """Travel L [m]."""
        return float(self.travel) if isinstance(self.spring, PolynomialSpring) else float(self.spring.travel)

    @property
    def equilibrium_gap(self) -> float:
        """Static gap [m]."""
        if isinstance(self.spring, PolynomialSpring):
            return float(self.static_gap)
        return self.spring.equilibrium(self.mass, g=self.g)

    @property
    def stiffness(self) -> float:
        """Tangent stiffness at the static gap [N/m]."""
        if isinstance(self.spring, PolynomialSpring):
            return float(self.spring.k1)
        return float(self.spring.stiffness(self.equilibrium_gap))

    @property
    def natural_frequency(self) -> float:
        """Small-amplitude natural frequency [Hz] (tangent stiffness)."""
        return math.sqrt(self.stiffness / self.mass) / (2 * math.pi)

    @property
    def damping_ratio(self) -> float:
        """Total damping ratio ``(c_m + c_e) / (2 sqrt(k m))`` at the static gap [-]."""
        return self.total_damping / (2.0 * math.sqrt(self.stiffness * self.mass))

    @classmethod
    def from_damping_ratio(cls, spring: MagneticSpring, mass: float, *, zeta_m: float, zeta_e: float,
                           **kw) -> PhysicalModel:
        """Build with damping ratios [-] referred to the tangent stiffness at equilibrium: ``c = 2 zeta sqrt(k m)``.

        Parameters
        ----------
        spring : MagneticSpring
            Spring [-].
        mass : float
            Mass [kg].
        zeta_m : float
            Mechanical damping ratio [-].
        zeta_e : float
            Electrical damping ratio [-].
        **kw
            Other fields of :class:`PhysicalModel` (``bump_stop``, ``efficiency``, ``g``...), each in the field's
            own unit [-]; not ``c_mech`` or ``c_elec``, which the ratios set.

        Returns
        -------
        PhysicalModel

        Raises
        ------
        InputError
            If a keyword of ``kw`` is not a field of :class:`PhysicalModel` (with the closest field), or is
            ``c_mech`` / ``c_elec``.
        """
        valid = [f.name for f in fields(cls) if f.name not in ("spring", "mass", "c_mech", "c_elec")]
        set_by_ratio = [k for k in ("c_mech", "c_elec") if k in kw]
        if set_by_ratio:
            raise InputError(
                f"PhysicalModel.from_damping_ratio: {', '.join(set_by_ratio)} is set by zeta_m / zeta_e; give the "
                f"damping ratio instead, or build PhysicalModel(spring=..., mass=..., c_mech=..., c_elec=...)"
            )
        check_keywords("PhysicalModel.from_damping_ratio", kw, valid)
        check_nonnegative("zeta_m", zeta_m, "[-]")
        check_nonnegative("zeta_e", zeta_e, "[-]")
        if isinstance(spring, PolynomialSpring):
            k = float(spring.k1)
        else:
            k = float(spring.stiffness(spring.equilibrium(mass, g=kw.get("g", G))))
        cc = 2.0 * math.sqrt(k * mass)
        return cls(spring=spring, mass=mass, c_mech=zeta_m * cc, c_elec=zeta_e * cc, **kw)

    @classmethod
    def from_preset(cls, name: str = "paper-n52", *, transducer: str | None = None, **changes) -> PhysicalModel:
        """The physical model of a named preset: its spring, mass, damping ratios and declared coil and guide.

        ``c_mech`` comes from ``zeta_m + zeta_p`` (``c = 2 zeta sqrt(k m)`` at the tangent stiffness). The electrical
        side depends on ``transducer``:

        - ``"winding"`` (the default when the preset declares a winding, :attr:`magspring.presets.Preset.winding`):
          the coil derived from the field, ``coil = winding.to_coil(spring, y0, r_load)`` (K_t at the static gap,
          the winding's resistance and inductance, the preset's load: matched, ``R_L = R_coil``), and the device
          tables ``DeviceTables.from_parts(spring, winding=..., guide=...)`` (K_t(y) over the travel, the guide's
          friction); :func:`magspring.presets.preset_device` builds them once per process. The presets' windings
          are sized so that ``c_e = K_t(y0)^2 / (R_c + R_L)`` equals ``2 zeta_e sqrt(k m)``.
        - ``"ratio"`` (the default for a preset without a winding): a constant ``c_elec = 2 zeta_e sqrt(k m)``, no
          coil, no tables: the physical model before issue 17 (``from_preset("paper-n52", transducer="ratio")``).

        Passing ``damping``, ``c_elec`` or ``coil`` selects ``"ratio"`` unless ``transducer`` is given (their values
        then replace the ratios' damping, as they always did); ``device`` replaces the winding's tables
        (``device=None``: the winding's constant coil, no K_t(y) table and no friction).

        Parameters
        ----------
        name : str, optional
            Name of a 1-DOF preset (:func:`magspring.presets.presets_of_kind`) [-]; default ``"paper-n52"``.
        transducer : {"winding", "ratio"}, optional
            Where the electrical damping comes from (above) [-]; default: ``"winding"`` when the preset declares one
            and none of ``damping``, ``c_elec``, ``coil`` is given, else ``"ratio"``.
        **changes
            ``spring``, ``mass`` [kg], ``efficiency`` and ``damping`` (a :class:`~magspring.DampingSplit` whose
            ratios set ``c_mech`` and ``c_elec``) replace the preset's; ``c_mech`` [N s/m], ``c_elec`` [N s/m] or
            ``coil`` replace the damping the ratios give (``device`` tables are applied with them); the rest are
            passed on to :meth:`from_damping_ratio` (other fields of :class:`PhysicalModel`, each in its own unit)
            [-]. With ``"winding"`` and another ``spring`` or ``mass`` the coil is taken at the new static gap and the
            tables are recomputed around the new magnets (the winding must still clear them).

        Returns
        -------
        PhysicalModel

        Raises
        ------
        InputError
            If ``name`` is unknown or not a 1-DOF preset (the message says which class takes it), a keyword of
            ``changes`` is not a field (the message gives the closest field), ``transducer`` is not one of the two,
            or ``transducer="winding"`` is asked of a preset without a winding, of a non-magnetic spring, or together
            with ``c_elec`` / ``coil``.
        """

        from magspring.physics.transducer import DampingSplit
        from magspring.presets import get_preset_for, preset_device

        pr = get_preset_for("PhysicalModel", name)
        check_keywords(f"PhysicalModel.from_preset({name!r})", changes, [*(f.name for f in fields(cls)), "damping"])
        if transducer not in (None, "winding", "ratio"):
            raise InputError(f"transducer must be 'winding' (the preset's declared coil and guide) or 'ratio' (a "
                             f"constant c_elec from zeta_e), got {transducer!r}")
        spring = changes.pop("spring", pr.spring)
        mass = changes.pop("mass", pr.mass)
        given = {k for k in ("damping", "c_elec", "coil") if k in changes}
        damping = changes.pop("damping", pr.damping)
        if not isinstance(damping, DampingSplit):
            raise InputError(f"damping must be a DampingSplit(zeta_m=..., zeta_e=..., zeta_p=...), got "
                             f"{type(damping).__name__}")
        if transducer is None:
            transducer = "winding" if pr.winding is not None and not given else "ratio"
        elif transducer == "winding":
            if pr.winding is None:
                raise InputError(f"preset {name!r} declares no winding; use transducer='ratio' or give coil=Coil(...)")
            if given & {"c_elec", "coil"}:
                raise InputError(f"transducer='winding' derives the coil from preset {name!r}'s winding; do not pass "
                                 f"{' / '.join(sorted(given & {'c_elec', 'coil'}))} with it (or use transducer="
                                 f"'ratio')")
            if not isinstance(spring, MagneticSpring):
                raise InputError(f"transducer='winding' needs a MagneticSpring (the coil is derived from its field), "
                                 f"got {type(spring).__name__}; use transducer='ratio'")
        # the coil (and the device tables, which may need it) replace the ratios' damping after it is built
        explicit = {k: changes.pop(k) for k in ("c_mech", "c_elec", "coil", "device") if k in changes}
        if transducer == "winding":
            coil, device = preset_device(name)
            if spring != pr.spring or float(mass) != float(pr.mass) or "g" in changes:
                y0 = spring.equilibrium(mass, g=changes.get("g", G))
                coil = pr.winding.to_coil(spring, y0, r_load=coil.r_load)
            explicit = {"device": device, **explicit, "coil": coil, "c_elec": None}
        if "coil" in explicit and "c_elec" not in explicit:
            explicit["c_elec"] = None  # the coil defines the electrical damping
        model = cls.from_damping_ratio(
            spring, mass, zeta_m=damping.zeta_m + damping.zeta_p, zeta_e=damping.zeta_e,
            efficiency=changes.pop("efficiency", pr.efficiency), **changes
        )
        return replace(model, **explicit) if explicit else model

    def describe(self) -> dict:
        """Model choices for result metadata."""
        return {
            "model": "physical 1-DOF (consistent signs, base excitation)",
            "force_law": getattr(self.spring, "model", getattr(self.spring, "name", "polynomial")),
            "c_mech_N_s_per_m": self.c_mech,
            "c_elec_N_s_per_m": self.electrical_damping,
            "coil": None if self.coil is None else vars(self.coil).copy(),
            "device": None if self.device is None else self.device.describe(),
            "bump_stop": None if self.bump_stop is None else vars(self.bump_stop).copy(),
        }
