"""Pieces shared by the equations of motion: end stops and the checks of transducer, stops and device tables."""

from __future__ import annotations

from dataclasses import dataclass

from magspring._validate import check_nonnegative, check_positive, warn_if_implausible
from magspring.errors import InputError

__all__ = ["BumpStop", "check_bump_stop", "check_device", "check_transducer"]


@dataclass(frozen=True, kw_only=True)
class BumpStop:
    """Elastomer end stops at both ends of the magnet travel (unilateral spring-damper).

    When the gap to either fixed magnet falls below ``clearance``, a force ``k_b p + c_b p'`` (``p`` the
    penetration into the stop [m]) pushes back, never pulling (it is clipped at zero). Energy dissipated by the
    stops is accounted for in the ledger. The run still stops with status ``"contact"`` if a magnet face is
    reached (gap 0 or L).

    Parameters
    ----------
    stiffness : float
        Stop stiffness k_b [N/m], > 0 (a rubber bump stop of a car: ~1e5-1e6 N/m).
    clearance : float
        Distance from each magnet face at which the stop engages [m], > 0.
    damping : float, optional
        Stop damping c_b [N s/m], >= 0.
    """

    stiffness: float
    clearance: float
    damping: float = 0.0

    def __post_init__(self) -> None:
        check_positive("stiffness", self.stiffness, "[N/m]")
        check_positive("clearance", self.clearance, "[m]")
        warn_if_implausible("clearance", self.clearance, "length")
        check_nonnegative("damping", self.damping, "[N s/m]")


def check_transducer(coil, c_elec) -> None:
    """Validate a system's transducer fields: a :class:`~magspring.Coil` or an electrical damping, not both.

    Parameters
    ----------
    coil : Coil or None
        Coil/load model [-].
    c_elec : float or None
        Electrical damping [N s/m].
    """
    from magspring.physics.transducer import Coil

    if coil is not None and not isinstance(coil, Coil):
        raise InputError("coil must be a magspring.Coil(k_t=..., r_coil=..., r_load=...)")
    if coil is not None and c_elec is not None:
        raise InputError("give either c_elec or coil, not both (the coil defines c_e = K_t^2/(R_c + R_L))")
    if c_elec is not None:
        check_nonnegative("c_elec", c_elec, "[N s/m]")


def check_bump_stop(stop, travel: float) -> None:
    """Validate end stops against the travel: a :class:`BumpStop` whose clearance is under half the travel.

    Parameters
    ----------
    stop : BumpStop or None
        End stops [-].
    travel : float
        Suspension travel L [m].
    """
    if stop is None:
        return
    if not isinstance(stop, BumpStop):
        raise InputError("bump_stop must be a magspring.BumpStop(stiffness=..., clearance=...)")
    if 2 * stop.clearance >= travel:
        raise InputError(
            f"bump_stop clearance {stop.clearance} m must be less than half the travel ({travel / 2} m)"
        )


def check_device(device, coil, travel: float, spring=None):
    """Validate a system's device tables: a :class:`~magspring.physics.device.DeviceTables` whose gap grid covers
    the travel, with a coil when it tabulates K_t; tables computed around other magnets are recomputed from the same
    parts around ``spring`` (:meth:`~magspring.physics.device.DeviceTables.for_spring`), and returned.

    Parameters
    ----------
    device : DeviceTables or None
        Device tables [-].
    coil : Coil or None
        The system's coil [-].
    travel : float
        Suspension travel L [m].
    spring : MagneticSpring or PolynomialSpring, optional
        The system's spring [-].

    Returns
    -------
    DeviceTables or None
        The tables the system uses.
    """
    if device is None:
        return None
    from magspring.physics.device import DeviceTables

    if not isinstance(device, DeviceTables):
        raise InputError(f"device must be a magspring.physics.device.DeviceTables(gap=..., k_t=..., friction=...), "
                         f"got {type(device).__name__}")
    if spring is not None:
        device = device.for_spring(spring)
    device.check_travel(travel)
    device.check_coil(coil)
    return device
