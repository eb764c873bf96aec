"""Demagnetisation check, stray field and ride height of the three-magnet spring (charge model, rigid magnets).

Frame (DESIGN.md section 3): the bottom fixed magnet occupies ``-h2 <= z <= 0`` (magnetised +z), the moving magnet
``y <= z <= y + h1`` (-z, repelling), the top fixed magnet ``L + h1 <= z <= L + h1 + h2`` (+z); ``y`` [m] is the gap
to the bottom magnet and ``L`` the travel.

Demagnetisation
    Each magnet is a uniformly magnetised cylinder (magnetisation ``M = B_r(T) / mu0``, the force laws' model,
    recoil permeability 1), so the field inside magnet ``k`` is

    ``H(r, z) = sum_j B_j(r, z) / mu0 - M_k``

    with ``B_j`` the closed-form field of cylinder ``j`` (:mod:`magspring.physics.cylinder_field`, Derby & Olbert
    2010): the magnet's own demagnetising field plus the two others'. The reverse field is its component along
    ``-M_k``, ``H_rev = -H . M_k / |M_k|`` [A/m]; where it exceeds the intrinsic coercivity the magnetisation
    reverses locally (irreversible loss). It is sampled over the whole cross-section: 41 radii in ``[0, R]``
    (clustered towards the rim; the rim itself is sampled at ``(1 - 1e-6) R``, the limit along the face, because
    the ideal cylinder's field is direction-dependent at its sharp edge) at both faces and at 8 depths through the
    thickness, clustered at the faces, where the reverse field peaks. The margin is

    ``margin = 1 - H_rev,max / H_cj(T)``  (negative: irreversible loss expected),

    with ``H_cj(T)`` the grade's datasheet minimum (:mod:`magspring.physics.materials`). Left out: the recoil
    permeability (``mu_rec = 1.05`` lowers the internal field by a few per cent), the knee field ``H_k`` (~0.9-0.95
    ``H_cj`` for sintered NdFeB: a margin below ~0.1 is already marginal), chamfers and eddy/AC fields.

Stray field
    ``|B|`` [T] of the whole stack (sum of the three cylinders) on the axis at ``d`` above the top end face (the
    outer face of the top fixed magnet) and in the stack's mid-plane at ``d`` from the magnets' outer side surface,
    beside the 0.5 mT guidance for wearers of implanted cardiac devices: ICNIRP, "Guidelines on limits of exposure
    to static magnetic fields", Health Phys. 96 (2009) 504-514 ("in general, the operation of these devices is not
    adversely affected by static magnetic fields below 0.5 mT"), and the ACGIH threshold limit value for static
    fields (pacemaker wearers: 0.5 mT at any time).

Ride height
    The static gap ``y0(m, T)`` [m] solving ``F(y0; B_r(T)) = m g`` (:meth:`MagneticSpring.equilibrium`) over a table
    of payloads and temperatures: B_r falls ~0.12 %/K, so the force at a given gap falls as ``B_r^2`` and the body
    sinks as it warms.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from magspring._validate import as_finite_array
from magspring.errors import InputError, PhysicsError
from magspring.physics.cylinder_field import cylinder_b_field

__all__ = [
    "MAGNET_NAMES",
    "PACEMAKER_LIMIT",
    "RIDE_HEIGHT_TEMPERATURES",
    "DemagReport",
    "StrayField",
    "demagnetisation",
    "magnet_stack",
    "ride_height",
    "stray_field",
]

MAGNET_NAMES: tuple[str, str, str] = ("bottom", "moving", "top")
"""The three magnets, in the order of every per-magnet array [-]."""

PACEMAKER_LIMIT: float = 0.5e-3
"""Static-field guidance for wearers of implanted cardiac devices [T] (ICNIRP 2009; ACGIH TLV): 0.5 mT."""

RIDE_HEIGHT_TEMPERATURES: tuple[float, ...] = (-30.0, -10.0, 20.0, 50.0, 80.0)
"""Default temperatures [C] of :func:`ride_height` (a vehicle's ambient range, -30 to 80 C)."""

_N_R = 41
_DEPTHS = (0.0, 0.002, 0.01, 0.03, 0.08, 0.18, 0.32, 0.5)  # fraction of the thickness from each face


def magnet_stack(spring, y: float) -> list[tuple[float, float, float, float]]:
    """The three cylinders at gap ``y``: ``(radius [m], thickness [m], bottom face z0 [m], M_z [A/m])`` each.

    Parameters
    ----------
    spring : MagneticSpring
        The spring [-] (its effective remanence at its temperature sets ``M = B_r(T) / mu0``).
    y : float
        Gap to the bottom magnet [m], ``0 <= y <= L``.

    Returns
    -------
    list of tuple
        Bottom, moving and top magnet, in the frame of the module docstring (magnetisations +z, -z, +z).
    """
    a, h1, L = float(spring.radius), float(spring.thickness), float(spring.travel)
    b = float(spring.fixed_radius) if spring.fixed_radius is not None else a
    h2 = float(spring.fixed_thickness) if spring.fixed_thickness is not None else h1
    mu0 = float(spring.mu0)
    m1 = spring.effective_remanence / mu0
    m2 = spring.effective_fixed_remanence / mu0
    return [(b, h2, -h2, m2), (a, h1, float(y), -m1), (b, h2, L + h1, m2)]


def _check_gaps(spring, y) -> np.ndarray:
    arr = np.atleast_1d(as_finite_array("y (gap to the bottom magnet)", y, "[m]")).ravel()
    L = float(spring.travel)
    bad = (arr < 0.0) | (arr > L)
    if np.any(bad):
        raise InputError(f"y must lie in [0, {L}] [m] (0 and L = travel are the stops), got {float(arr[bad][0])!r}")
    return arr


def _sample_points(radius: float, thickness: float, z0: float) -> tuple[np.ndarray, np.ndarray]:
    """Grid over one magnet's cross-section: radii clustered at the rim x depths clustered at both faces."""
    t = np.linspace(0.0, 1.0, _N_R)
    r = radius * np.sin(0.5 * np.pi * t)  # dense towards the rim
    r[-1] = radius * (1.0 - 1e-6)
    d = np.asarray(_DEPTHS) * thickness
    z = np.unique(np.concatenate((z0 + d, z0 + thickness - d)))
    rr, zz = np.meshgrid(r, z, indexing="ij")
    return rr, zz


def _reverse_field(stack, k: int, mu0: float) -> tuple[float, float, float]:
    """Largest reverse field [A/m] in magnet ``k`` of ``stack`` and where it is (r [m], z [m])."""
    radius, thick, z0, mk = stack[k]
    rr, zz = _sample_points(radius, thick, z0)
    bz = np.zeros_like(rr)
    for rad_j, th_j, z0_j, m_j in stack:
        bz += cylinder_b_field(rr, zz, radius=rad_j, thickness=th_j, magnetisation=m_j, z0=z0_j, mu0=mu0)[1]
    hz = bz / mu0 - mk
    h_rev = -hz * np.sign(mk)
    i = np.unravel_index(int(np.argmax(h_rev)), h_rev.shape)
    return float(h_rev[i]), float(rr[i]), float(zz[i])


@dataclass(frozen=True)
class DemagReport:
    """Worst reverse field and demagnetisation margin of the three magnets at a few gaps.

    Attributes
    ----------
    y : numpy.ndarray
        Gaps [m], shape ``(n,)``.
    grade : str
        Magnet grade [-].
    temperature : float
        Magnet temperature [C].
    hcj : float
        Intrinsic coercivity ``H_cj(T)`` of the grade [A/m].
    h_rev : numpy.ndarray
        Largest reverse field in each magnet [A/m], shape ``(n, 3)`` (bottom, moving, top; :data:`MAGNET_NAMES`).
    r_peak, z_peak : numpy.ndarray
        Where it is: radius [m] and axial position in the frame [m], shape ``(n, 3)``.
    margin : numpy.ndarray
        ``1 - h_rev / hcj`` [-], shape ``(n, 3)``; negative: irreversible loss expected.
    """

    y: np.ndarray
    grade: str
    temperature: float
    hcj: float
    h_rev: np.ndarray
    r_peak: np.ndarray
    z_peak: np.ndarray
    margin: np.ndarray

    @property
    def worst_reverse_field(self) -> float:
        """Largest reverse field over all gaps and magnets [A/m]."""
        return float(np.max(self.h_rev))

    @property
    def worst_margin(self) -> float:
        """Smallest margin over all gaps and magnets [-]."""
        return float(np.min(self.margin))

    @property
    def irreversible_loss(self) -> bool:
        """True if the reverse field exceeds H_cj(T) somewhere (a negative margin) [-]."""
        return self.worst_margin < 0.0

    @property
    def worst(self) -> dict:
        """Where the worst reverse field is: gap ``y`` [m], ``magnet`` name, ``r`` [m], ``z`` [m] (frame),
        ``h_rev`` [A/m] and ``margin`` [-]."""
        i, k = np.unravel_index(int(np.argmax(self.h_rev)), self.h_rev.shape)
        return {"y": float(self.y[i]), "magnet": MAGNET_NAMES[k], "r": float(self.r_peak[i, k]),
                "z": float(self.z_peak[i, k]), "h_rev": float(self.h_rev[i, k]), "margin": float(self.margin[i, k])}

    def as_dict(self) -> dict:
        """Plain-Python summary (for ``--json``) with units in the key names [-]."""
        w = self.worst
        return {"grade": self.grade, "temperature_C": self.temperature, "hcj_A_per_m": self.hcj,
                "y_m": self.y.tolist(), "h_rev_A_per_m": self.h_rev.tolist(), "margin": self.margin.tolist(),
                "worst_h_rev_A_per_m": w["h_rev"], "worst_margin": w["margin"], "worst_magnet": w["magnet"],
                "worst_y_m": w["y"], "worst_r_m": w["r"], "worst_z_m": w["z"],
                "irreversible_loss": self.irreversible_loss}


def demagnetisation(spring, y, *, temperature: float | None = None) -> DemagReport:
    """Reverse field and margin against ``H_cj(T)`` in each magnet of the spring at gap(s) ``y`` (module docstring).

    Parameters
    ----------
    spring : MagneticSpring
        The spring [-] (geometry, remanence, grade, temperature).
    y : float or array_like
        Gap(s) to the bottom magnet [m], each in ``[0, L]``; a few values (each costs ~3 x 41 x 16 x 3 field
        evaluations).
    temperature : float, optional
        Magnet temperature [C]; default the spring's. Sets both ``B_r(T)`` (the fields) and ``H_cj(T)``.

    Returns
    -------
    DemagReport
    """
    if temperature is not None:
        spring = replace(spring, temperature=temperature)
    ys = _check_gaps(spring, y)
    hcj = spring.material.coercivity(spring.temperature)
    out = np.empty((3, ys.size, 3))
    for i, yi in enumerate(ys):
        stack = magnet_stack(spring, float(yi))
        for k in range(3):
            out[:, i, k] = _reverse_field(stack, k, float(spring.mu0))
    return DemagReport(y=ys, grade=spring.material.name, temperature=float(spring.temperature), hcj=float(hcj),
                       h_rev=out[0], r_peak=out[1], z_peak=out[2], margin=1.0 - out[0] / hcj)


@dataclass(frozen=True)
class StrayField:
    """Stray flux density of the stack at a few distances, beside the implanted-device guidance.

    Attributes
    ----------
    distances : numpy.ndarray
        Distances [m]: on the axis from the top end face, and radially from the magnets' side surface.
    axial : numpy.ndarray
        ``|B|`` on the axis [T].
    radial : numpy.ndarray
        ``|B|`` in the stack's mid-plane [T].
    limit : float
        The 0.5 mT guidance [T] (:data:`PACEMAKER_LIMIT`).
    """

    distances: np.ndarray
    axial: np.ndarray
    radial: np.ndarray
    limit: float = PACEMAKER_LIMIT

    @property
    def exceeds(self) -> bool:
        """True if any sampled field is above :attr:`limit` [-]."""
        return bool(np.any(self.axial > self.limit) or np.any(self.radial > self.limit))


def _stack_b(stack, r, z, mu0) -> tuple[np.ndarray, np.ndarray]:
    br = np.zeros(np.broadcast(r, z).shape)
    bz = np.zeros_like(br)
    for rad, th, z0, m in stack:
        a, b = cylinder_b_field(r, z, radius=rad, thickness=th, magnetisation=m, z0=z0, mu0=mu0)
        br, bz = br + a, bz + b
    return br, bz


def stray_field(spring, y: float, distances=(0.5, 1.0)) -> StrayField:
    """``|B|`` [T] of the three-magnet stack at gap ``y`` on its axis and in its mid-plane (module docstring).

    Parameters
    ----------
    spring : MagneticSpring
        The spring [-].
    y : float
        Gap to the bottom magnet [m] (e.g. the static gap).
    distances : sequence of float, optional
        Distances [m], > 0: on the axis above the top end face (the outer face of the top fixed magnet) and,
        in the horizontal plane through the middle of the stack, from the magnets' side surface (radius of the
        widest magnet). Default 0.5 m and 1 m.

    Returns
    -------
    StrayField
    """
    d = np.atleast_1d(as_finite_array("distances", distances, "[m]")).ravel()
    if np.any(d <= 0.0):
        raise InputError(f"distances must be > 0 [m] (from the stack's surface), got {float(d[d <= 0][0])!r}")
    yv = float(_check_gaps(spring, y)[0])
    stack = magnet_stack(spring, yv)
    z_bot, z_top = stack[0][2], stack[2][2] + stack[2][1]
    r_max = max(s[0] for s in stack)
    mu0 = float(spring.mu0)
    ar, az = _stack_b(stack, np.zeros_like(d), z_top + d, mu0)
    rr, rz = _stack_b(stack, r_max + d, np.full_like(d, 0.5 * (z_bot + z_top)), mu0)
    return StrayField(distances=d, axial=np.hypot(ar, az), radial=np.hypot(rr, rz))


def ride_height(spring, masses, temperatures=RIDE_HEIGHT_TEMPERATURES) -> np.ndarray:
    """Static gap ``y0`` [m] for each payload and magnet temperature (module docstring).

    Parameters
    ----------
    spring : MagneticSpring
        The spring [-] (its ``remanence`` is the 20 C value; each temperature scales it with the grade's coefficient).
    masses : sequence of float
        Supported masses [kg].
    temperatures : sequence of float, optional
        Magnet temperatures [C] (default -30, -10, 20, 50, 80 C).

    Returns
    -------
    numpy.ndarray
        Static gaps [m], shape ``(len(masses), len(temperatures))``; ``nan`` where the spring cannot carry the
        mass at that temperature (it bottoms out).
    """
    ms = np.atleast_1d(as_finite_array("masses", masses, "[kg]")).ravel()
    ts = np.atleast_1d(as_finite_array("temperatures", temperatures, "[C]")).ravel()
    out = np.full((ms.size, ts.size), np.nan)
    for j, t in enumerate(ts):
        s = replace(spring, temperature=float(t))
        for i, m in enumerate(ms):
            try:
                out[i, j] = s.equilibrium(float(m))
            except PhysicsError:
                pass
    return out
