"""The paper's 1-DOF model, Eq. (10) exactly as printed, with each "as printed" choice selectable.

Eq. (10): ``y'' + 2 zeta sqrt((F_mag + F_magTop)/(m y)) y' - g - (K/m)[bottom] + (K/m)[top] = a cos(wt) + W(t)``
with ``K = pi mu0 M^2 r^4 / 4``. Read literally:

* gravity enters as ``+g`` on ``y''``: it pushes the moving magnet *towards the top magnet* (``gravity_sign=+1``);
  the static equilibrium therefore sits above mid-travel, mirrored from the physical one;
* the bottom magnet pushes ``+y`` and the top one ``-y`` (consistent with the coordinates of Eq. 7);
* the force law is Eq. (1) with the misprinted ``+2/(y+h)^2`` (``force_law="paper"``);
* the damping coefficient follows Eq. (9) along the trajectory (``damping_law="eq9"``); its radicand
  ``(F_mag + F_magTop)/(m y)`` = (top - bottom repulsion)/(m y) is negative below mid-travel, where the square
  root is imaginary. ``radicand_rule`` names what happens there: ``"stop"`` ends the run with status
  ``"radicand-negative"`` (default), ``"abs"`` uses its magnitude, ``"zero"`` drops the damping;
* the excitation ``a(t)`` is added to ``y''`` (a forcing per unit mass). In the relative-motion picture this is a
  base acceleration ``-a(t)``; Eq. (11) is written for ``+a`` as the base acceleration, so its mean comes out
  negative for this model (reported, not hidden).

The state is the deviation of the gap from the static equilibrium of this model.

``magnets=2`` gives the paper's first system, Eq. (2) with the damping of Eq. (6): one moving magnet above one
fixed magnet, ``m y'' + c y' + F_mag - m g = F(t)``. As printed (F_mag of Eq. 1 negative, ``-m g``) both the magnet
and gravity push the moving magnet away from the fixed one, so this system has no static equilibrium: building it
with ``gravity_sign=+1`` raises :class:`~magspring.errors.PhysicsError` saying so; ``gravity_sign=-1`` gives the
levitating magnet the paper intended. (The gap ``L - y`` to the missing top magnet then only bounds the travel.)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

import numpy as np

from magspring._validate import check_choice, check_keywords, check_positive, warn_if_implausible
from magspring.constants import PAPER_MU_0, G
from magspring.errors import InputError
from magspring.physics.spring import MagneticSpring
from magspring.physics.transducer import DampingSplit, Efficiency

__all__ = ["DAMPING_LAWS", "RADICAND_RULES", "PaperModel"]

DAMPING_LAWS: tuple[str, ...] = ("eq9", "eq9-equilibrium", "tangent")
"""``eq9``: Eq. (9) along the trajectory (as printed); ``eq9-equilibrium``: Eq. (9) frozen at the static gap;
``tangent``: constant ``2 zeta sqrt(k m)`` with the tangent stiffness at equilibrium."""

RADICAND_RULES: tuple[str, ...] = ("stop", "abs", "zero")
"""Rule where Eq. (9)'s radicand is negative: stop the run, use the magnitude, or drop the damping."""


@dataclass(frozen=True, kw_only=True)
class PaperModel:
    """The paper's quarter-vehicle magnetic suspension, Eq. (10) as printed.

    Parameters
    ----------
    spring : MagneticSpring
        Magnet geometry (radius [m], thickness [m], travel [m], remanence [T]); its own ``model`` is ignored in
        favour of ``force_law``.
    mass : float, optional
        Effective mass m [kg] (the paper: 400 kg, moving magnet included).
    damping : DampingSplit, optional
        Damping ratios [-] (Eq. 12); ``zeta = zeta_m + zeta_e + zeta_p`` enters Eq. (9), ``zeta_e`` Eq. (13).
    efficiency : Efficiency, optional
        The paper's efficiency chain [-].
    force_law : {"paper", "dipole", "exact"}, optional
        Magnet force law; ``"paper"`` is Eq. (1) as printed [-].
    gravity_sign : {+1, -1}, optional
        +1: gravity as printed in Eq. (10) (towards the top magnet); -1: physical. [-]
    damping_law : {"eq9", "eq9-equilibrium", "tangent"}, optional
        See :data:`DAMPING_LAWS` [-].
    radicand_rule : {"stop", "abs", "zero"}, optional
        See :data:`RADICAND_RULES` [-].
    mu0 : float, optional
        Permeability [H/m] (the paper's printed 1.26e-6 by default).
    g : float, optional
        Gravity [m/s^2].
    magnets : {3, 2}, optional
        Number of magnets [-]: 3, the three-magnet spring of Eqs. (7)-(10) (default); 2, the two-magnet system of
        Eqs. (2)-(6).
    """

    spring: MagneticSpring
    mass: float = 400.0
    damping: DampingSplit = DampingSplit(zeta_m=0.15, zeta_e=0.15)
    efficiency: Efficiency = Efficiency()
    force_law: str = "paper"
    gravity_sign: int = 1
    damping_law: str = "eq9"
    radicand_rule: str = "stop"
    mu0: float = PAPER_MU_0
    g: float = G
    magnets: int = 3

    def __post_init__(self) -> None:
        if self.magnets not in (2, 3) or isinstance(self.magnets, bool):
            raise InputError(f"magnets must be 3 (Eqs. 7-10) or 2 (Eqs. 2-6), got {self.magnets!r}")
        if not isinstance(self.spring, MagneticSpring):
            raise InputError(f"spring must be a MagneticSpring, got {type(self.spring).__name__}")
        check_positive("mass", self.mass, "[kg]")
        warn_if_implausible("mass", self.mass, "mass")
        check_positive("g", self.g, "[m/s^2]")
        check_positive("mu0", self.mu0, "[H/m]")
        if not isinstance(self.damping, DampingSplit):
            raise InputError("damping must be a DampingSplit(zeta_m=..., zeta_e=..., zeta_p=...)")
        if not isinstance(self.efficiency, Efficiency):
            raise InputError("efficiency must be an Efficiency(matching=..., mppt=..., system=...)")
        check_choice("force_law", self.force_law, ("paper", "dipole", "exact"))
        check_choice("damping_law", self.damping_law, DAMPING_LAWS)
        check_choice("radicand_rule", self.radicand_rule, RADICAND_RULES)
        if self.gravity_sign not in (1, -1) or isinstance(self.gravity_sign, bool):
            raise InputError(f"gravity_sign must be +1 (as printed) or -1 (physical), got {self.gravity_sign!r}")

    @property
    def effective_spring(self) -> MagneticSpring:
        """The spring with this model's force law and permeability.

        Built once per model (kept outside the dataclass fields, so equality, hashing and ``replace`` are
        unaffected), so that the spring's own memo of its equilibrium serves every run of this model."""
        sp = self.__dict__.get("_effective_spring")
        if sp is None:
            sp = replace(self.spring, model=self.force_law, mu0=self.mu0)
            self.__dict__["_effective_spring"] = sp
        return sp

    @property
    def equilibrium_gap(self) -> float:
        """Static gap [m] under this model's gravity sign and force law."""
        if self.magnets == 3:
            return self.effective_spring.equilibrium(self.mass, gravity_sign=self.gravity_sign, g=self.g)
        from scipy import optimize

        from magspring.errors import PhysicsError
        from magspring.physics.magnets import magnet_force

        sp = self.effective_spring
        w = self.mass * self.g
        if self.gravity_sign > 0:
            raise PhysicsError(
                "the paper's Eq. (2) as printed has no static equilibrium: F_mag (Eq. 1, negative) and -m g both "
                "push the moving magnet away from the fixed one; use gravity_sign=-1 for the levitating magnet"
            )
        kw = dict(sp._kw)

        def resid(y):
            return float(magnet_force(y, **kw)) - w

        L = float(sp.travel)
        lo = 0.0 if sp.model == "exact" else 1e-12 * L
        if resid(lo) <= 0:
            raise PhysicsError(
                f"one magnet pair carries at most {resid(lo) + w:.6g} N < {w:.6g} N (mass {self.mass} kg)"
            )
        if resid(L) > 0:
            raise PhysicsError(f"the magnet still pushes {resid(L) + w:.6g} N > m g at the end of the travel {L} m")
        return float(optimize.brentq(resid, lo, L, xtol=1e-15, rtol=4 * np.finfo(float).eps))

    def eq9_damping(self, y: float) -> float:
        """Eq. (9)'s damping coefficient ``2 zeta m sqrt((F_top - F_bottom) / (m y))`` at the gap ``y`` [N s/m], with
        :attr:`radicand_rule` where the radicand is negative (the paper's square root of a negative number).

        Parameters
        ----------
        y : float
            Gap [m], > 0 (the static gap for the ``"eq9-equilibrium"`` law and the linear model).

        Raises
        ------
        InputError
            If the radicand is negative at ``y`` and the rule is ``"stop"``.
        """
        spring = self.effective_spring
        m = float(self.mass)
        fb = float(spring.bottom_force(y))
        ft = float(spring.top_force(y)) if self.magnets == 3 else 0.0
        rad = (ft - fb) / (m * y)
        if rad < 0.0:
            if self.radicand_rule == "abs":
                rad = -rad
            elif self.radicand_rule == "zero":
                rad = 0.0
            else:
                raise InputError(
                    f"Eq. (9) radicand at the gap {y:.6g} m is negative ({rad:.6g} 1/s^2) for this model "
                    f"(gravity_sign={self.gravity_sign}); choose radicand_rule='abs' or 'zero', or "
                    f"damping_law='tangent'"
                )
        return 2.0 * self.damping.total * m * math.sqrt(rad)

    @classmethod
    def from_preset(cls, name: str = "paper-n52", **changes) -> PaperModel:
        """The paper model for a named preset (see :func:`magspring.presets.get_preset`), with ``changes``.

        Parameters
        ----------
        name : str, optional
            Preset name (:func:`magspring.presets.preset_names`) [-]; default ``"paper-n52"``. Its spring, mass,
            damping ratios and efficiency chain are used.
        **changes
            Field overrides of :class:`PaperModel` (``force_law=...``, ``radicand_rule=...``, ``mass=...``), each in
            the field's own unit [-].

        Returns
        -------
        PaperModel

        Raises
        ------
        InputError
            If ``name`` is unknown or not a 1-DOF preset (the message says which class takes it), or a keyword of
            ``changes`` is not a field (the message gives the closest field).
        """

        from magspring.presets import get_preset_for

        pr = get_preset_for("PaperModel", name)
        check_keywords(f"PaperModel.from_preset({name!r})", changes, [f.name for f in fields(cls)])
        kw = dict(spring=pr.spring, mass=pr.mass, damping=pr.damping, efficiency=pr.efficiency)
        kw.update(changes)
        return cls(**kw)

    def describe(self) -> dict:
        """The interpretation choices of this run, for result metadata."""
        return {
            "model": "paper Eq. (10) as printed",
            "force_law": self.force_law,
            "gravity_sign": self.gravity_sign,
            "damping_law": self.damping_law,
            "radicand_rule": self.radicand_rule,
            "mu0_H_per_m": self.mu0,
            "zeta": self.damping.total,
            "zeta_e": self.damping.zeta_e,
            "magnets": self.magnets,
        }
