"""Field of a uniformly axially magnetised cylinder, inside and outside, in closed form.

A cylinder of radius ``R`` [m] and thickness ``h`` [m] (bottom face at ``z0``, axis along z) carries a uniform
magnetisation ``M`` [A/m] along +z (negative ``M``: along -z). Its B-field equals that of the equivalent finite
solenoid with surface current density ``K = M`` on the side wall (Amperian model), which Derby & Olbert give in
closed form with Bulirsch's generalised complete elliptic integral

``C(k_c, p, c, s) = Int_0^{pi/2} (c cos^2 t + s sin^2 t) / ((cos^2 t + p sin^2 t) sqrt(cos^2 t + k_c^2 sin^2 t)) dt``:

``B_r = B0 [alpha_+ C(k_+, 1, 1, -1) - alpha_- C(k_-, 1, 1, -1)]``,
``B_z = B0 R / (R + r) [beta_+ C(k_+, g^2, 1, g) - beta_- C(k_-, g^2, 1, g)]``,

with ``B0 = mu0 M / pi``, the half-thickness ``b = h/2``, ``zeta = z - z0 - b`` (axial distance from the centre),
``z_+- = zeta +- b`` (the axial distances from the bottom and the top face), ``alpha = R / sqrt(z^2 + (r + R)^2)``,
``beta = z / sqrt(z^2 + (r + R)^2)`` (``z = z_+`` or ``z_-``), ``g = (R - r)/(R + r)`` and
``k_c^2 = (z^2 + (R - r)^2) / (z^2 + (R + r)^2)``. ``H = B / mu0 - M`` inside the cylinder and ``B / mu0``
outside (the Coulombian and Amperian models agree on B everywhere and on H outside).

Singular points: on the axis (``r = 0``) ``k_c = 1`` and the formulas reduce to the on-axis closed form
``H_z = (M / 2)[(z - z0) / sqrt((z - z0)^2 + R^2) - (z - z0 - h) / sqrt((z - z0 - h)^2 + R^2)] - M [inside]``
with ``H_r = 0`` exactly. On the faces (``z = z0`` or ``z0 + h``, ``r < R``) B is continuous and H_z jumps by M:
points on a face count as inside (closed cylinder), so H is the inside limit. On the side wall (``r = R``) B_z jumps
by ``mu0 M`` and the formula returns the mean of the two sides; H_z, tangential there, is continuous and is
returned exactly. On the two rim circles (``r = R`` on a face) ``H_r`` diverges logarithmically (the edge of a
charged disk) and is returned as ``nan``; ``H_z`` there is finite and is returned as the limit along the face plane
(the mean of the inside and outside values on that plane). Far from the magnet the two face terms cancel: the
relative rounding error grows like ``1e-16 (d / R)^3`` at distance ``d`` (1e-7 at a thousand radii).

References
----------
* N. Derby, S. Olbert, "Cylindrical magnets and ideal solenoids", Am. J. Phys. 78 (2010) 229-235, Eqs. (3)-(4)
  and Appendix (the ``C`` function and its algorithm).
* R. Bulirsch, "Numerical calculation of elliptic integrals and elliptic functions. III", Numer. Math. 13 (1969)
  305-315 (algorithm ``cel``); as transcribed in W. H. Press et al., *Numerical Recipes in Fortran*, 2nd ed.
  (1992), section 6.11, routine ``cel``.
* A. Caciagli, R. J. Baars, A. P. Philipse, B. W. M. Kuipers, "Exact expression for the magnetic field of a
  finite cylinder with arbitrary uniform magnetization", J. Magn. Magn. Mater. 456 (2018) 423-432 (the same axial
  result, used by magpylib, against which the tests check this module).
"""

from __future__ import annotations

import numpy as np

from magspring._validate import check_positive, check_real
from magspring.constants import MU_0
from magspring.errors import InputError

__all__ = ["bulirsch_cel", "cylinder_b_field", "cylinder_field"]

_CEL_TOL = 1e-8  # quadratic convergence: the error after the last step is ~ tol^2 ~ 1e-16
_CEL_MAX_ITER = 60


def bulirsch_cel(kc, p, c, s) -> np.ndarray:
    """Bulirsch's generalised complete elliptic integral ``C(k_c, p, c, s)`` [-], vectorised.

    ``C = Int_0^{pi/2} (c cos^2 t + s sin^2 t) / ((cos^2 t + p sin^2 t) sqrt(cos^2 t + k_c^2 sin^2 t)) dt``
    (Bulirsch 1969, algorithm ``cel``; Numerical Recipes 2nd ed. section 6.11). Special cases: ``C(k_c, 1, 1, 1)
    = K(k)`` with ``k^2 = 1 - k_c^2``; ``C(1, p, c, s)`` is elementary.

    Parameters
    ----------
    kc : array_like
        Complementary modulus ``k_c`` [-], ``!= 0`` (``k_c = 0`` is the logarithmic singularity of ``K``).
    p : array_like
        Characteristic ``p`` [-], ``>= 0`` here (the ``p <= 0`` branch of the algorithm is implemented as well).
    c, s : array_like
        Coefficients of ``cos^2`` and ``sin^2`` in the numerator [-].

    Returns
    -------
    numpy.ndarray
        ``C`` [-], of the broadcast shape (``inf``/``nan`` where ``kc == 0``).
    """
    kc, p, c, s = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (kc, p, c, s)))
    qc = np.abs(kc).astype(float)
    a = c.astype(float).copy()
    b = s.astype(float).copy()
    pp = p.astype(float).copy()
    e = qc.copy()
    em = np.ones_like(qc)
    pos = pp > 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        # p > 0
        root = np.sqrt(np.where(pos, pp, 1.0))
        b_pos = b / root
        # p <= 0 (transformation of Bulirsch's algorithm)
        f = qc * qc
        q = (1.0 - f) * (b - a * pp)
        g = 1.0 - pp
        f2 = f - pp
        p_neg = np.sqrt(np.where(pos, 1.0, f2 / g))
        a_neg = (a - b) / g
        b_neg = -q / (g * g * p_neg) + a_neg * p_neg
        pp = np.where(pos, root, p_neg)
        a = np.where(pos, a, a_neg)
        b = np.where(pos, b_pos, b_neg)
        active = np.ones(qc.shape, dtype=bool)
        for _ in range(_CEL_MAX_ITER):
            f = a
            a = np.where(active, a + b / pp, a)
            g = e / pp
            b = np.where(active, 2.0 * (b + f * g), b)
            pp = np.where(active, g + pp, pp)
            g = em
            em = np.where(active, qc + em, em)
            done = np.abs(g - qc) <= g * _CEL_TOL
            still = active & ~done
            if not np.any(still):
                break
            qc = np.where(still, 2.0 * np.sqrt(e), qc)
            e = np.where(still, qc * em, e)
            active = still
        return 0.5 * np.pi * (b + a * em) / (em * (em + pp))


def _b_over_b0(r: np.ndarray, zeta: np.ndarray, radius: float, half: float) -> tuple[np.ndarray, np.ndarray]:
    """``(B_r, B_z) / B0`` of Derby & Olbert's Eqs. (3)-(4) at radius ``r`` and axial offset ``zeta`` from the centre.

    The two face terms where the point lies in a face's plane are taken as zero (``beta = 0`` there and ``C`` is
    finite except on the rim circle, where ``beta C -> 0`` like ``z log z``).
    """
    big = r + radius
    gam = (radius - r) / big
    out_r = np.zeros(np.broadcast(r, zeta).shape)
    out_z = np.zeros_like(out_r)
    for sign, zz in ((1.0, zeta + half), (-1.0, zeta - half)):  # z_+ (from the bottom face), z_- (from the top)
        den = np.sqrt(zz * zz + big * big)
        alpha = radius / den
        beta = zz / den
        kc = np.sqrt(zz * zz + (radius - r) ** 2) / den
        on_plane = zz == 0.0
        rim = on_plane & (r == radius)
        kc_safe = np.where(rim, 1.0, kc)
        c_r = bulirsch_cel(kc_safe, 1.0, 1.0, -1.0)
        c_z = bulirsch_cel(kc_safe, gam * gam, 1.0, gam)
        out_r = out_r + sign * np.where(rim, np.nan, alpha * c_r)
        out_z = out_z + sign * np.where(on_plane, 0.0, beta * c_z)
    out_z = out_z * radius / big
    return out_r, out_z


def _prepare(r, z, radius, thickness, magnetisation, z0):
    radius = check_positive("radius", radius, "[m]")
    thickness = check_positive("thickness", thickness, "[m]")
    m = check_real("magnetisation", magnetisation, "[A/m]")
    z0 = check_real("z0", z0, "[m]")
    r = np.asarray(r, dtype=float)
    z = np.asarray(z, dtype=float)
    if not (np.all(np.isfinite(r)) and np.all(np.isfinite(z))):
        raise InputError("r and z must be finite [m]; got nan or inf in the evaluation points")
    if np.any(r < 0.0):
        raise InputError(f"r must be >= 0 [m] (distance from the axis), got {float(r[r < 0].ravel()[0])!r}")
    r, z = np.broadcast_arrays(r, z)
    return r, z, radius, thickness, m, z0


def cylinder_b_field(r, z, *, radius: float, thickness: float, magnetisation: float, z0: float = 0.0,
                     mu0: float = MU_0) -> tuple[np.ndarray, np.ndarray]:
    """Flux density ``(B_r, B_z)`` [T] of a uniformly axially magnetised cylinder (Derby & Olbert 2010).

    Parameters
    ----------
    r : array_like
        Distance from the cylinder's axis [m], ``>= 0``.
    z : array_like
        Axial position [m] (broadcasts with ``r``).
    radius : float
        Cylinder radius R [m].
    thickness : float
        Cylinder thickness (axial length) h [m].
    magnetisation : float
        Magnetisation M [A/m] along +z (negative for -z); ``M = B_r / mu0``.
    z0 : float, optional
        Axial position of the bottom face [m] (the cylinder occupies ``z0 <= z <= z0 + h``).
    mu0 : float, optional
        Permeability of free space [H/m].

    Returns
    -------
    tuple of numpy.ndarray
        ``B_r`` [T] and ``B_z`` [T] of the broadcast shape. On the side wall ``r = R`` B_z is the mean of its two
        one-sided values; on the rim circles ``B_r`` is ``nan`` (logarithmic divergence) (module docstring).
    """
    r, z, radius, thickness, m, z0 = _prepare(r, z, radius, thickness, magnetisation, z0)
    half = 0.5 * thickness
    br, bz = _b_over_b0(r, z - z0 - half, radius, half)
    b0 = mu0 * m / np.pi
    return b0 * br, b0 * bz


def cylinder_field(r, z, *, radius: float, thickness: float, magnetisation: float,
                   z0: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Magnetic field ``(H_r, H_z)`` [A/m] of a uniformly axially magnetised cylinder, inside and outside.

    ``H = B / mu0 - M`` inside the closed cylinder and ``B / mu0`` outside, with B of :func:`cylinder_b_field`
    (Derby & Olbert 2010, Eqs. 3-4; module docstring). Inside, ``H`` is the demagnetising field of the magnet.

    Parameters
    ----------
    r : array_like
        Distance from the cylinder's axis [m], ``>= 0``.
    z : array_like
        Axial position [m] (broadcasts with ``r``).
    radius : float
        Cylinder radius R [m].
    thickness : float
        Cylinder thickness h [m].
    magnetisation : float
        Magnetisation M [A/m] along +z (negative for -z).
    z0 : float, optional
        Axial position of the bottom face [m].

    Returns
    -------
    tuple of numpy.ndarray
        ``H_r`` [A/m] and ``H_z`` [A/m]. Points on a face count as inside (H is the inside limit there); on the side
        wall H_z is continuous and exact; on the rim circles ``H_r`` is ``nan``.

    Examples
    --------
    >>> hr, hz = cylinder_field(0.0, 0.005, radius=0.01, thickness=0.01, magnetisation=1e6)
    >>> round(float(hz) / 1e6, 6)  # centre of a cube-like cylinder: -M (1 - h / sqrt(h^2 + 4 R^2))
    -0.552786
    """
    r, z, radius, thickness, m, z0 = _prepare(r, z, radius, thickness, magnetisation, z0)
    half = 0.5 * thickness
    br, bz = _b_over_b0(r, z - z0 - half, radius, half)
    scale = m / np.pi
    axial = (z >= z0) & (z <= z0 + thickness)
    inside = np.where(axial & (r < radius), 1.0, np.where(axial & (r == radius), 0.5, 0.0))
    return scale * br, scale * bz - inside * m
