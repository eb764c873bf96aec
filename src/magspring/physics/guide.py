"""Lateral and tilt stability of the levitated magnet, and the friction of the guide that holds it on the axis.

Frame (DESIGN.md section 3): ``y`` [m] is the gap between the top face of the bottom fixed magnet and the bottom
face of the moving magnet; the bottom fixed magnet fills ``z in [-h2, 0]`` (magnetised +z), the moving magnet
``[y, y + h1]`` (magnetised -z), the top fixed magnet ``[L + h1, L + h1 + h2]`` (magnetised +z). Every magnet is a
pair of uniformly charged disks (surface-charge model, rigid magnetisation: recoil permeability 1), as in
:mod:`magspring.physics.magnets`: the face whose outward normal is along M carries ``+M``, the other ``-M`` [A/m].

Lateral stiffness (Earnshaw)
----------------------------
Two coaxial disks of radii ``a``, ``b`` [m] and charge densities ``s1``, ``s2`` [A/m], an axial distance ``z`` and a
lateral offset ``d`` apart, have the interaction energy ``U = mu0 s1 s2 / (4 pi) Int Int dA1 dA2 / |r1 - r2|``.
With ``1 / sqrt(rho^2 + z^2) = Int_0^inf J0(k rho) exp(-k z) dk`` and the 2-D Fourier transform of a disk,
``2 pi a J1(q a) / q``, the double area integral becomes one Hankel integral (Parseval, then the angular integral
``Int exp(i q d cos t) dt = 2 pi J0(q d)``):

``U(z, d) = mu0 s1 s2 pi a b Int_0^inf J1(ka) J1(kb) J0(kd) exp(-kz) dk / k^2``.

Its derivatives are the axial force ``-dU/dz = mu0 s1 s2 pi a b Int J1 J1 J0(kd) e^(-kz) dk / k`` (at ``d = 0`` the
``G_ab(z)`` of :mod:`magspring.physics.magnets`) and the lateral force on disk 2 along the offset,
``F_d = -dU/dd = mu0 s1 s2 pi a b Int J1(ka) J1(kb) J1(kd) exp(-kz) dk / k`` (``dJ0(x)/dx = -J1(x)``). With
``J1(kd) ~ kd/2`` the lateral stiffness of one face pair is

``k_d = -dF_d/dd |_(d=0) = -(mu0 s1 s2 pi a b / 2) I_ab(z)``, ``I_ab(z) = Int_0^inf J1(ka) J1(kb) exp(-kz) dk``,

and by Gradshteyn & Ryzhik 6.612.3 ``I_ab(z) = Q_{1/2}(chi) / (pi sqrt(ab))``, ``chi = (a^2 + b^2 + z^2)/(2ab)``,
with the Legendre function of the second kind ``Q_{1/2}(chi) = chi k K(k) - (2/k) E(k)``, ``k^2 = 2/(chi + 1)``
(complete elliptic integrals of modulus k), or for ``chi > 3`` its hypergeometric series
``Q_{1/2}(chi) = (pi/2) (2 chi)^(-3/2) 2F1(5/4, 3/4; 2; 1/chi^2)`` (DLMF 14.3.7), which has no cancellation.
Summing the four face pairs of the moving magnet with each fixed magnet (charges ``+M1`` at ``y``, ``-M1`` at
``y + h1``; ``+M2`` / ``-M2`` on the facing / far face of a fixed magnet):

``k_lat(y) = -(mu0 M1 M2 pi a b / 2) [S(y) + S(L - y)]``, ``S(g) = I(g) - I(g + h1) - I(g + h2) + I(g + h1 + h2)``.

Nothing here uses the axial stiffness. But since ``d/dz G_ab = -pi a b I_ab`` the axial tangent stiffness of the
spring is ``k_ax = +mu0 M1 M2 pi a b [S(y) + S(L - y)]``, so ``k_lat = -k_ax / 2`` identically: Earnshaw's theorem
(the trace of the Hessian of a magnetostatic energy in free space vanishes, ``k_xx + k_yy + k_zz = 0``, and
``k_xx = k_yy`` by symmetry) for a rigid magnetisation. The tests check this against
:meth:`~magspring.physics.spring.MagneticSpring.stiffness` (different formula: the derivative of the elliptic form
of ``G``) and against magpylib-force.

Tilt stiffness
--------------
The moving magnet tilted by a small angle ``theta`` about a diameter through its centre carries its face charges
``-+M1`` on the tilted faces; the torque about the centre is ``tau = mu0 Sum_faces s Int (r - c) x H_ext dA`` with
``H_ext`` the field of the two fixed magnets (:func:`magspring.physics.cylinder_field.cylinder_field`, closed form),
integrated by Gauss-Legendre quadrature over the face radius (panels graded towards the rim, where the field of a
facing rim peaks at small gaps) and the trapezoidal rule in the azimuth (spectral for a periodic integrand). The
tilt stiffness is ``k_tilt = -d tau / d theta`` [N m/rad] from one small angle (``tau`` is odd in ``theta`` on a
mirror-symmetric azimuth grid, so ``tau(theta)/theta`` has an ``O(theta^2)`` error). In repulsion the moving
magnet's moment points *against* the field of the fixed magnets (its M is -z; on the axis of a +z-magnetised
cylinder the field points +z both above and below it, so both fixed magnets' fields at the moving magnet point +z):
like a compass needle held against the field, the dipole part of the torque, ``m x B``, turns it over. Against that
acts the face pressure: tilted near a fixed magnet, the rim that comes closer is repelled harder, which rights the
magnet. The first wins with the magnet away from the fixed faces and the second close to them, so ``k_tilt < 0``
(unstable: it tends to flip) over the middle of the travel and ``k_tilt > 0`` near the ends; e.g. for the
``paper-n52`` stack (R = h = 0.12 m, L = 0.5 m, 1.45 T) ``k_tilt = +2.3 kN m/rad`` at y = 5 mm, ``+0.24`` at
50 mm, ``-0.066`` at the 400 kg static gap 0.106 m and ``-0.14 kN m/rad`` at mid-travel. Both signs are checked
against magpylib-force in the tests.

Guide
-----
:class:`Guide` holds the magnet on the axis with two bearings a ``span`` apart and radial clearance ``e``; its side
load (:meth:`Guide.side_load`) sets the Coulomb friction amplitude ``mu_k N(y)`` used by the dynamics.

References
----------
* S. Earnshaw, "On the nature of the molecular forces which regulate the constitution of the luminiferous
  ether", Trans. Camb. Phil. Soc. 7 (1842) 97-112.
* I. S. Gradshteyn, I. M. Ryzhik, *Table of Integrals, Series, and Products*, 7th ed. (2007), 6.612.3.
* NIST DLMF, sections 14.3 (Legendre functions, hypergeometric form) and 19.2 (complete elliptic integrals).
* R. Ravaud, G. Lemarquand et al., IEEE Trans. Magn. 46 (2010) 3585-3590 (charge model of coaxial cylinders).
* GGB Bearing Technology, "DU metal-polymer plain bearings" datasheet (dry coefficient of friction 0.02-0.25).
* ISO 286-2:2010, tables of standard tolerances and fundamental deviations (the H7/f7 clearance of the default).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from scipy import special

from magspring._validate import as_finite_array, check_nonnegative, check_positive
from magspring.errors import InputError
from magspring.physics.cylinder_field import cylinder_field

__all__ = [
    "DEFAULT_GUIDE",
    "Guide",
    "disk_lateral_integral",
    "lateral_stiffness",
    "tilt_stiffness",
    "tilt_torque",
]

_HYPERGEOMETRIC_FROM = 3.0  # chi above which Q_{1/2} uses its hypergeometric series (no cancellation)


def disk_lateral_integral(z, a: float, b: float | None = None) -> np.ndarray:
    """``I_ab(z) = Int_0^inf J1(ka) J1(kb) exp(-kz) dk`` [1/m], the lateral-stiffness integral of two disks.

    Closed form ``Q_{1/2}(chi) / (pi sqrt(ab))``, ``chi = (a^2 + b^2 + z^2) / (2ab)`` (Gradshteyn & Ryzhik
    6.612.3), with ``Q_{1/2}(chi) = chi k K(k) - (2/k) E(k)``, ``k^2 = 2/(chi + 1)``, for ``chi <= 3`` and the
    hypergeometric series ``(pi/2)(2 chi)^(-3/2) 2F1(5/4, 3/4; 2; chi^-2)`` beyond (module docstring).

    Parameters
    ----------
    z : array_like
        Axial distance between the disks [m], ``>= 0`` (``+inf`` at ``z = 0`` for equal radii).
    a : float
        Radius of the first disk [m].
    b : float, optional
        Radius of the second disk [m] (default ``a``).

    Returns
    -------
    numpy.ndarray
        ``I_ab(z)`` [1/m], positive; ``~ a b / (2 z^3)`` far away (``Q_{1/2}(chi) ~ (pi/2)(2 chi)^(-3/2)``),
        ``+inf`` at contact of equal disks.
    """
    z = np.asarray(z, dtype=float)
    b = a if b is None else b
    chi = (a * a + b * b + z * z) / (2.0 * a * b)
    out = np.empty_like(chi)
    near = chi <= _HYPERGEOMETRIC_FROM
    c = chi[near]
    m = 2.0 / (c + 1.0)  # parameter k^2 of the elliptic integrals
    k = np.sqrt(m)
    with np.errstate(divide="ignore", invalid="ignore"):
        # ellipkm1(1 - m) keeps K accurate as m -> 1 (contact of equal disks); 1 - m = (c - 1)/(c + 1)
        q = c * k * special.ellipkm1((c - 1.0) / (c + 1.0)) - (2.0 / k) * special.ellipe(m)
    out[near] = np.where(c > 1.0, q, np.inf)
    cf = chi[~near]
    out[~near] = 0.5 * np.pi * (2.0 * cf) ** -1.5 * special.hyp2f1(1.25, 0.75, 2.0, 1.0 / (cf * cf))
    return out / (np.pi * np.sqrt(a * b))


@dataclass(frozen=True)
class _Stack:
    """Geometry and magnetisation of a spring's three magnets, as the force law sees them."""

    travel: float  # L [m]
    a: float  # moving magnet radius [m]
    b: float  # fixed magnets' radius [m]
    h1: float  # moving magnet thickness [m]
    h2: float  # fixed magnets' thickness [m]
    mu0: float  # [H/m]
    m1: float  # moving magnet magnetisation [A/m]
    m2: float  # fixed magnets' magnetisation [A/m]


def _stack(spring) -> _Stack:
    # the same keyword set the spring hands to its force law (remanences included), so a spring whose remanence
    # depends on grade or temperature gives the lateral and tilt stiffness of the same magnets as its axial force
    kw = spring._kw
    a = float(kw["radius"])
    h1 = float(kw["thickness"])
    b = a if kw["fixed_radius"] is None else float(kw["fixed_radius"])
    h2 = h1 if kw["fixed_thickness"] is None else float(kw["fixed_thickness"])
    mu0 = float(kw["mu0"])
    br1 = float(kw["remanence"])
    br2 = br1 if kw["fixed_remanence"] is None else float(kw["fixed_remanence"])
    return _Stack(travel=float(spring.travel), a=a, b=b, h1=h1, h2=h2, mu0=mu0, m1=br1 / mu0, m2=br2 / mu0)


def _gaps(spring, y, what: str) -> np.ndarray:
    arr = as_finite_array("y (gap to the bottom magnet)", y, "[m]")
    L = float(spring.travel)
    bad = (arr <= 0.0) | (arr >= L)
    if np.any(bad):
        raise InputError(
            f"the {what} needs y strictly inside (0, {L}) [m] (it is infinite at contact with a fixed magnet for "
            f"equal radii: the end stops are excluded), got y = {float(arr[bad].ravel()[0])!r}"
        )
    return arr


def lateral_stiffness(spring, y) -> np.ndarray:
    """Lateral stiffness ``k_lat(y)`` [N/m] of the levitated moving magnet (negative: Earnshaw-unstable).

    ``k_lat = -dF_x/dx`` for a small lateral displacement ``x`` of the moving magnet off the common axis, from the
    Hankel form of the face-pair interaction (module docstring):
    ``k_lat(y) = -(mu0 M1 M2 pi a b / 2) [S(y) + S(L - y)]``, ``S(g) = I(g) - I(g+h1) - I(g+h2) + I(g+h1+h2)``
    with ``I`` of :func:`disk_lateral_integral`. Always the surface-charge (exact) model, whatever ``spring.model``;
    for rigid magnetisation it equals ``-spring.stiffness(y) / 2`` (Earnshaw), which the tests check.

    Parameters
    ----------
    spring : MagneticSpring
        The three-magnet spring (radii [m], thicknesses [m], remanences [T], travel L [m]).
    y : array_like
        Gap to the bottom fixed magnet [m], strictly inside ``(0, L)``.

    Returns
    -------
    numpy.ndarray
        Lateral stiffness [N/m] (negative: a displaced magnet is pushed further off the axis), shape of ``y``.
    """
    g = _gaps(spring, y, "lateral stiffness")
    s = _stack(spring)

    def pairs(gap: np.ndarray) -> np.ndarray:
        v = disk_lateral_integral(np.stack([gap, gap + s.h1, gap + s.h2, gap + s.h1 + s.h2]), s.a, s.b)
        return v[0] - v[1] - v[2] + v[3]

    pref = 0.5 * s.mu0 * s.m1 * s.m2 * np.pi * s.a * s.b
    return -pref * (pairs(g) + pairs(s.travel - g))


# quadrature over a face of the moving magnet: Gauss-Legendre panels in the radius graded towards the rim, and a
# uniform azimuth grid symmetric under psi -> -psi (so the torque is exactly odd in the tilt angle)
_RHO_NODES_PER_PANEL = 12
_N_PSI = 48


def _face_rule(a: float, grading: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Nodes ``(rho, psi)`` and weights [m^2] of the face integral, rim panels down to ``grading`` [m]."""
    x, w = np.polynomial.legendre.leggauss(_RHO_NODES_PER_PANEL)
    depth = np.geomspace(a, min(grading, 0.5 * a), 10)  # distances from the rim: a ... grading
    edges = np.concatenate(([0.0], a - depth[1:], [a]))
    rho, wr = [], []
    for lo, hi in itertools.pairwise(edges):
        rho.append(0.5 * (hi - lo) * x + 0.5 * (hi + lo))
        wr.append(0.5 * (hi - lo) * w)
    rho, wr = np.concatenate(rho), np.concatenate(wr) * np.concatenate(rho)  # rho drho
    psi = 2.0 * np.pi * (np.arange(_N_PSI) + 0.5) / _N_PSI - np.pi  # symmetric about 0
    wpsi = np.full(_N_PSI, 2.0 * np.pi / _N_PSI)
    return rho[:, None], psi[None, :], wr[:, None], wpsi[None, :]


def tilt_torque(spring, y: float, theta: float) -> float:
    """Torque about its centre [N m] on the moving magnet tilted by ``theta`` [rad] about a diameter (charge model).

    The moving magnet's centre stays at ``z = y + h1/2`` on the axis; it is rotated by ``theta`` about the x-axis.
    Its faces carry ``s = +M1`` (bottom) and ``-M1`` (top) [A/m]; the torque ``tau_x = mu0 Sum s Int ((r - c) x
    H_ext)_x dA`` with ``H_ext`` the field of both fixed magnets (:func:`~magspring.physics.cylinder_field.
    cylinder_field`). Positive ``tau_x`` turns the magnet further in the sense of positive ``theta``.

    Parameters
    ----------
    spring : MagneticSpring
        The three-magnet spring (lengths [m], remanences [T]).
    y : float
        Gap to the bottom magnet [m], inside ``(0, L)``; the tilted faces must stay clear of the fixed magnets
        (``a |sin theta| < min(y, L - y)``).
    theta : float
        Tilt angle [rad].

    Returns
    -------
    float
        ``tau_x`` [N m].
    """
    s = _stack(spring)
    yv = float(_gaps(spring, y, "tilt torque"))
    th = float(theta)
    gap_min = min(yv, s.travel - yv)
    if s.a * abs(np.sin(th)) >= gap_min:
        raise InputError(f"tilt {th!r} rad brings the moving magnet's rim into a fixed magnet at y = {yv!r} m; "
                         f"use |theta| < asin(min(y, L - y) / radius)")
    rho, psi, wr, wpsi = _face_rule(s.a, 0.05 * gap_min)
    zc = yv + 0.5 * s.h1
    ct, st = np.cos(th), np.sin(th)
    total = 0.0
    for w_off, sigma in ((-0.5 * s.h1, s.m1), (0.5 * s.h1, -s.m1)):
        # body-frame point (rho cos psi, rho sin psi, w_off) rotated about x by theta
        px = rho * np.cos(psi) + 0.0 * psi
        py = rho * np.sin(psi) * ct - w_off * st
        pz = rho * np.sin(psi) * st + w_off * ct  # relative to the centre
        r = np.hypot(px, py)
        hr = np.zeros_like(r)
        hz = np.zeros_like(r)
        for z0 in (-s.h2, s.travel + s.h1):
            fr, fz = cylinder_field(r, zc + pz, radius=s.b, thickness=s.h2, magnetisation=s.m2, z0=z0)
            hr += fr
            hz += fz
        hy = np.divide(hr * py, r, out=np.zeros_like(r), where=r > 0.0)
        integrand = py * hz - pz * hy  # ((p - c) x H)_x
        total += s.mu0 * sigma * float(np.sum(integrand * wr * wpsi))
    return total


def tilt_stiffness(spring, y, *, theta: float | None = None) -> np.ndarray:
    """Tilt stiffness ``k_tilt(y) = -d tau / d theta`` [N m/rad] of the moving magnet about its centre (negative).

    From :func:`tilt_torque` at one small angle: ``k_tilt = -tau(theta) / theta`` (``tau`` is odd in ``theta``,
    so the error is ``O(theta^2)``). In repulsion the moving magnet's moment (-z) points against the field of the
    fixed magnets at its position, so away from the fixed faces the upright position is an unstable equilibrium,
    like a compass needle held against the field: ``k_tilt < 0``, the magnet tends to flip over and the guide must
    carry the moment. Close to a fixed magnet the face pressure on the nearer rim rights it and ``k_tilt > 0``
    (module docstring); the guide's side load uses ``|k_tilt|``.

    Parameters
    ----------
    spring : MagneticSpring
        The three-magnet spring (lengths [m], remanences [T]).
    y : array_like
        Gap to the bottom magnet [m], strictly inside ``(0, L)``.
    theta : float, optional
        Tilt angle used [rad]; default ``min(1e-4, 0.01 min(y, L - y) / radius)``.

    Returns
    -------
    numpy.ndarray
        Tilt stiffness [N m/rad], shape of ``y``.
    """
    g = _gaps(spring, y, "tilt stiffness")
    s = _stack(spring)
    out = np.empty(g.size)
    for i, yy in enumerate(g.ravel()):
        th = min(1e-4, 0.01 * min(yy, s.travel - yy) / s.a) if theta is None else float(theta)
        if th == 0.0:
            raise InputError("theta must be non-zero [rad]")
        out[i] = -tilt_torque(spring, float(yy), th) / th
    return out.reshape(g.shape)


@dataclass(frozen=True)
class Guide:
    """A linear guide holding the moving magnet on the axis: two bearings ``span`` apart, radial clearance ``e``.

    Parameters
    ----------
    clearance : float
        Radial clearance e of each bearing [m] (half the diametral clearance), ``> 0``.
    span : float
        Axial distance between the two bearings [m], ``> 0``.
    mu_kinetic : float
        Kinetic (sliding) coefficient of friction [-], ``>= 0`` (0: no friction, today's model).
    mu_static : float
        Static coefficient of friction [-], ``>= mu_kinetic``.
    cornering_load : float, optional
        Extra side load from the vehicle (cornering, braking, a tilted mounting) [N], default 0.
    v_reg : float, optional
        Regularisation velocity of the smoothed Coulomb law ``F tanh(v / v_reg)`` used by the kernels [m/s],
        ``0 < v_reg <= 1e-3`` (default 1e-3).
    source : str, optional
        Where the values come from [-].
    """

    clearance: float
    span: float
    mu_kinetic: float
    mu_static: float
    cornering_load: float = 0.0
    v_reg: float = 1e-3
    source: str = "not documented"

    def __post_init__(self) -> None:
        check_positive("clearance", self.clearance, "[m]")
        check_positive("span", self.span, "[m]")
        mk = check_nonnegative("mu_kinetic", self.mu_kinetic, "[-]")
        ms = check_nonnegative("mu_static", self.mu_static, "[-]")
        if ms < mk:
            raise InputError(f"mu_static ({ms!r}) must be >= mu_kinetic ({mk!r}) [-]; static friction is the "
                             f"larger of the two")
        check_nonnegative("cornering_load", self.cornering_load, "[N]")
        v = check_positive("v_reg", self.v_reg, "[m/s]")
        if v > 1e-3:
            raise InputError(f"v_reg must be <= 1e-3 [m/s] (a larger regularisation velocity blurs stick-slip), "
                             f"got {v!r}; use 1e-3 or less")
        if not isinstance(self.source, str):
            raise InputError(f"source must be a string, got {type(self.source).__name__}")
        if 2.0 * self.clearance >= self.span:
            raise InputError(f"clearance ({self.clearance!r} m) must be much smaller than the span "
                             f"({self.span!r} m): the small-tilt formulas need 2 e / span << 1")

    @property
    def max_tilt(self) -> float:
        """Largest tilt the clearance allows, ``2 e / span`` [rad] (one bearing at +e, the other at -e)."""
        return 2.0 * float(self.clearance) / float(self.span)

    def side_load(self, spring, y) -> np.ndarray:
        """Normal load on the guide's bearings [N]: ``|k_lat| e + 2 max(-k_tilt, 0) (2 e / span) / span + F_corner``.

        Derivation. The magnet is Earnshaw-unstable laterally and in tilt, so it settles against the clearance.
        Displaced by the full clearance ``e`` it pulls sideways with ``|k_lat| e`` (:func:`lateral_stiffness`), shared
        by the two bearings on one side. Tilted by the largest angle the clearance allows, ``theta = 2e/span``
        (one bearing at +e, the other at -e), it exerts the moment ``M = -k_tilt theta`` when ``k_tilt < 0``
        (:func:`tilt_stiffness`; where ``k_tilt > 0``, near the fixed magnets, the magnet rights itself and
        ``M = 0``), reacted by a couple: ``M / span`` at each bearing, in opposite directions, so
        ``2 M / span`` of normal load in all (friction acts on the magnitude of each reaction). The offset and the
        tilt cannot both reach their limits at once (``|u| + |theta| span / 2 <= e``), so the true worst-case total
        ``max(|k_lat| e, 2 M / span)`` is at least half of, and never more than, the sum taken here: the sum is a
        conservative (high) friction estimate. Cross-coupling between offset and tilt, and the weight of a
        horizontal mounting, are left out (add them as ``cornering_load``).

        Parameters
        ----------
        spring : MagneticSpring
            The three-magnet spring (lengths [m], remanences [T]).
        y : array_like
            Gap to the bottom magnet [m], strictly inside ``(0, L)``.

        Returns
        -------
        numpy.ndarray
            Side load N(y) [N], shape of ``y``.
        """
        lateral = np.abs(lateral_stiffness(spring, y)) * float(self.clearance)
        moment = np.maximum(-tilt_stiffness(spring, y), 0.0) * self.max_tilt
        return lateral + 2.0 * moment / float(self.span) + float(self.cornering_load)

    def friction_force(self, spring, y) -> np.ndarray:
        """Kinetic Coulomb friction amplitude ``mu_k N(y)`` [N] (the position-dependent amplitude the kernels use).

        Parameters
        ----------
        spring : MagneticSpring
            The three-magnet spring (lengths [m], remanences [T]).
        y : array_like
            Gap to the bottom magnet [m], strictly inside ``(0, L)``.

        Returns
        -------
        numpy.ndarray
            Friction force amplitude [N], shape of ``y``.
        """
        return float(self.mu_kinetic) * self.side_load(spring, y)

    @property
    def stiction_ratio(self) -> float:
        """``mu_static / mu_kinetic`` [-] (1 when the kinetic coefficient is 0)."""
        return float(self.mu_static) / float(self.mu_kinetic) if self.mu_kinetic > 0 else 1.0


DEFAULT_GUIDE = Guide(
    clearance=48e-6,
    span=0.12,
    mu_kinetic=0.15,
    mu_static=0.15,
    source=(
        "chosen: two GGB DU (steel/bronze/PTFE) plain bushes guiding a 240 mm carrier, one at each end of the "
        "moving magnet (span = 0.12 m, the medium-car magnet thickness); fit H7/f7 at 240 mm (ISO 286-2: H7 "
        "0/+46 um, f7 -50/-96 um, diametral clearance 50-142 um; mean 96 um, radial e = 48 um); kinetic friction "
        "0.15 within GGB's dry range 0.02-0.25 (upper half: PTFE friction rises at the low specific loads here); "
        "static = kinetic (PTFE runs without stick-slip; no separate static value is published)"
    ),
)
"""Default guide: DU-type PTFE-lined bushes (values and sources in ``DEFAULT_GUIDE.source``)."""
