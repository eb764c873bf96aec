"""Axial force between coaxial cylindrical permanent magnets, three ways.

All forces are **repulsive-positive** [N]: the force on the second magnet along the axis pointing away from the
first, for two magnets magnetised in opposite directions (like poles facing), as a function of the face-to-face gap
``g`` [m]. Magnetisation ``M = B_r / mu_0`` [A/m].

Models
------
``"paper"``
    The paper's Eq. (1) magnitude exactly as printed (``+2/(y+h)^2``):
    ``F = pi mu0 M^2 R^4 / 4 * [1/g^2 + 1/(g+2h)^2 + 2/(g+h)^2]``. The paper's leading minus sign is its sign
    convention inside Eq. (8); the magnitude is returned here. The ``+2`` term is a misprint: this form does not
    decay as the dipole-dipole law ``1/g^4`` and overstates the force at every gap.
``"dipole"``
    The corrected dipole (two point charges per magnet) approximation of Vokoun et al. (2009),
    ``F = pi mu0 M^2 R^4 / 4 * [1/g^2 + 1/(g+2h)^2 - 2/(g+h)^2]``; for unequal magnets the same charge-point form
    ``pi mu0 M_1 M_2 a^2 b^2 / 4 * [1/g^2 - 1/(g+h_1)^2 - 1/(g+h_2)^2 + 1/(g+h_1+h_2)^2]``. Exact as g -> inf,
    diverges at contact.
``"exact"``
    Uniform axial magnetisation, surface-charge (Coulombian) model: each magnet is a pair of uniformly charged
    disks with charge density +-M. The force between two coaxial disks of radii a, b with charge densities s1, s2
    at axial distance z is ``mu0 s1 s2 G_ab(z)`` with (derivation in the project docs, "The physics")

    ``G_ab(z) = pi a b Int_0^inf J1(ka) J1(kb) exp(-kz) dk / k = a^2 b^2 Int_0^pi sin^2(phi) / (s (z + s)) dphi``,
    ``s = sqrt(z^2 + a^2 + b^2 - 2 a b cos(phi))``.

    For equal radii it has the closed form (complete elliptic integrals, parameter ``m = 4a^2 / (z^2 + 4a^2)``)

    ``G(z) = pi a^2 / 2 - (z D / 2) (K(m) - E(m))``, ``D = sqrt(z^2 + 4 a^2)``,
    ``dG/dz = -[(z^2 + 2 a^2) K(m) - D^2 E(m)] / D``.

    The magnet-magnet force sums the four face pairs:
    ``F(g) = mu0 M_1 M_2 [G(g) - G(g + h_1) - G(g + h_2) + G(g + h_1 + h_2)]``, finite at contact:
    ``F(0) = mu0 M^2 [pi R^2 / 2 - 2 G(h) + G(2h)]`` for identical magnets. Unequal radii use Gauss-Legendre
    quadrature of the smooth phi-integral.

References
----------
* J. Vokoun, M. Beleggia, L. Heller, P. Sittner, "Magnetostatic interactions and forces between cylindrical
  permanent magnets", J. Magn. Magn. Mater. 321 (2009) 3758-3763 (dipole form, Eq. 1 corrected).
* R. Ravaud, G. Lemarquand, S. Babic, V. Lemarquand, C. Akyel, "Cylindrical magnets and coils: fields, forces,
  and inductances", IEEE Trans. Magn. 46 (2010) 3585-3590 (charge model between coaxial cylinders).
* G. N. Watson, *A Treatise on the Theory of Bessel Functions*, 2nd ed. (1944), 13.2 (Lipschitz-Hankel
  integrals), used for the phi-integral form above.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy import special

from magspring._validate import as_finite_array, check_choice, check_positive
from magspring.constants import MU_0
from magspring.errors import InputError

__all__ = [
    "FORCE_MODELS",
    "ForceTable",
    "charge_model_force",
    "contact_force",
    "magnet_force",
    "magnet_force_gradient",
    "pair_charge_integral",
    "pair_charge_integral_derivative",
]

FORCE_MODELS: tuple[str, ...] = ("exact", "dipole", "paper")
"""Valid force-law names (``"exact"`` is the physical default)."""

# Gauss-Legendre nodes on [0, pi] for the unequal-radius phi-integral, graded towards phi = 0 where the integrand
# varies fastest (s is smallest there).
_GL_X, _GL_W = np.polynomial.legendre.leggauss(96)


def _gl_panels() -> tuple[np.ndarray, np.ndarray]:
    edges = np.concatenate(([0.0], np.pi * np.geomspace(1e-6, 1.0, 13)))
    xs, ws = [], []
    for lo, hi in itertools.pairwise(edges):
        xs.append(0.5 * (hi - lo) * _GL_X + 0.5 * (hi + lo))
        ws.append(0.5 * (hi - lo) * _GL_W)
    return np.concatenate(xs), np.concatenate(ws)


_PHI, _PHI_W = _gl_panels()
# Beyond z = 4a the elliptic closed form loses digits to cancellation (~1e-13 (z/a)^2); quadrature takes over.
_CLOSED_FORM_LIMIT = 4.0


def pair_charge_integral(z, a, b=None):
    """Geometric interaction integral ``G_ab(z)`` of two coaxial uniformly charged disks [m^2].

    The axial force between disks of charge densities ``s1``, ``s2`` [A/m] is ``mu0 s1 s2 G_ab(z)``.

    Parameters
    ----------
    z : array_like
        Axial distance between the disks [m], ``z >= 0``.
    a : float
        Radius of the first disk [m].
    b : float, optional
        Radius of the second disk [m] (default ``a``).

    Returns
    -------
    numpy.ndarray
        ``G_ab(z)`` [m^2]; ``G(0) = pi a^2 / 2`` for equal radii, ``~ pi a^2 b^2 / (4 z^2)`` far away.

    Notes
    -----
    Equal radii and ``z <= 4a``: closed form with complete elliptic integrals (module docstring); equal radii
    beyond: a degree-20 Chebyshev fit in ``1/z`` of the quadrature below (~2e-15 relative). Unequal radii:
    1248-node graded Gauss-Legendre quadrature of ``a^2 b^2 Int_0^pi sin^2(phi) / (s (z + s)) dphi`` (relative
    error ~1e-15 against 30-digit quadrature).
    """
    z = np.asarray(z, dtype=float)
    if b is None or b == a:
        return _equal_radii(z, a, derivative=False)
    return _gl_integral(z, a, b, derivative=False)


def pair_charge_integral_derivative(z, a, b=None):
    """Derivative ``dG_ab/dz`` of :func:`pair_charge_integral` [m].

    Parameters
    ----------
    z : array_like
        Axial distance between the disks [m], ``z > 0`` (``-inf`` at ``z = 0`` for equal radii: the field of a
        charged disk's rim diverges logarithmically).
    a : float
        Radius of the first disk [m].
    b : float, optional
        Radius of the second disk [m] (default ``a``).

    Returns
    -------
    numpy.ndarray
        ``dG/dz`` [m] (negative). Equal radii: ``-[(z^2 + 2a^2) K(m) - D^2 E(m)] / D``; unequal radii:
        ``-a^2 b^2 Int_0^pi sin^2(phi) / s^3 dphi`` (the z-derivative of ``1/(s(z+s))`` is ``-1/s^3``).
    """
    z = np.asarray(z, dtype=float)
    if b is None or b == a:
        return _equal_radii(z, a, derivative=True)
    return _gl_integral(z, a, b, derivative=True)


def _equal_radii(z: np.ndarray, a: float, *, derivative: bool) -> np.ndarray:
    """Equal radii: elliptic closed form (value or z-derivative) within four radii, the far-field fit beyond."""
    near = z <= _CLOSED_FORM_LIMIT * a
    out = np.empty_like(z)
    zn = z[near]
    d2 = zn * zn + 4.0 * a * a
    m = 4.0 * a * a / d2
    p = zn * zn / d2  # 1 - m, computed without cancellation
    with np.errstate(invalid="ignore", divide="ignore"):
        if derivative:
            out[near] = -((zn * zn + 2.0 * a * a) * special.ellipkm1(p) - d2 * special.ellipe(m)) / np.sqrt(d2)
        else:
            val = 0.5 * np.pi * a * a - 0.5 * zn * np.sqrt(d2) * (special.ellipkm1(p) - special.ellipe(m))
            # z K(m) -> 0 as z -> 0 (K diverges only like log(1/z)): G(0) = pi a^2 / 2 exactly; this also covers
            # gaps so small that 1 - m underflows
            out[near] = np.where(p > 0.0, val, 0.5 * np.pi * a * a)
    out[~near] = _far_field(z[~near], a, derivative=derivative)
    return out


@lru_cache(maxsize=1)
def _far_field_fit() -> tuple[np.ndarray, np.ndarray]:
    """Chebyshev fits (degree 20 in ``x = 8/z - 1``, z in (4, inf) radii) of ``z^2 G_1`` and ``z^3 G_1'``.

    For equal unit disks beyond four radii the scaled integrals are smooth functions of ``1/z`` (a multipole series
    in ``(a/z)^2``); the fit to the quadrature at 21 Chebyshev nodes reproduces both to ~2e-15 relative (tested).
    Built once, from :func:`_gl_integral`.
    """
    from numpy.polynomial import chebyshev as cheb

    k = np.arange(21)
    x = np.cos(np.pi * (k + 0.5) / 21)
    z = 8.0 / (x + 1.0)
    cp = cheb.chebfit(x, _gl_integral(z, 1.0, 1.0, derivative=False) * z**2, 20)
    cq = cheb.chebfit(x, _gl_integral(z, 1.0, 1.0, derivative=True) * z**3, 20)
    return cp, cq


def _far_field(z: np.ndarray, a: float, *, derivative: bool) -> np.ndarray:
    """Equal radii beyond four radii: ``G_a(z) = a^2 G_1(z/a)`` from the Chebyshev fit (value or z-derivative)."""
    from numpy.polynomial import chebyshev as cheb

    cp, cq = _far_field_fit()
    zn = z / a
    x = 8.0 / zn - 1.0
    if derivative:
        return a * cheb.chebval(x, cq) / zn**3
    return a * a * cheb.chebval(x, cp) / zn**2


def _gl_integral(z: np.ndarray, a: float, b: float, *, derivative: bool) -> np.ndarray:
    """Graded Gauss-Legendre quadrature of the phi-integral (value or z-derivative), chunked over z."""
    flat = z.ravel()
    out = np.empty_like(flat)
    w = np.sin(_PHI) ** 2 * _PHI_W
    for start in range(0, flat.size, 2048):
        zz = flat[start : start + 2048, None]
        # a^2 + b^2 - 2ab cos(phi) = (a - b)^2 + 4ab sin^2(phi/2), written without cancellation
        s = np.sqrt(zz * zz + (a - b) ** 2 + 4.0 * a * b * np.sin(0.5 * _PHI) ** 2)
        kern = -1.0 / s**3 if derivative else 1.0 / (s * (zz + s))
        out[start : start + 2048] = a * a * b * b * (kern @ w)
    return out.reshape(z.shape)


@dataclass(frozen=True)
class _Geometry:
    a: float
    h1: float
    b: float
    h2: float
    m1: float
    m2: float
    mu0: float


def _geometry(radius, thickness, remanence, fixed_radius, fixed_thickness, fixed_remanence, mu0) -> _Geometry:
    a = check_positive("radius", radius, "[m]")
    h1 = check_positive("thickness", thickness, "[m]")
    br1 = check_positive("remanence", remanence, "[T]")
    b = a if fixed_radius is None else check_positive("fixed_radius", fixed_radius, "[m]")
    h2 = h1 if fixed_thickness is None else check_positive("fixed_thickness", fixed_thickness, "[m]")
    br2 = br1 if fixed_remanence is None else check_positive("fixed_remanence", fixed_remanence, "[T]")
    mu0 = check_positive("mu0", mu0, "[H/m]")
    return _Geometry(a, h1, b, h2, br1 / mu0, br2 / mu0, mu0)


def _check_gap(gap, model: str) -> np.ndarray:
    g = as_finite_array("gap", gap, "[m]")
    if np.any(g < 0.0):
        raise InputError(
            f"gap must be >= 0 [m] (face-to-face distance), got {g[g < 0].ravel()[0]!r}; magnets cannot overlap"
        )
    if model != "exact" and np.any(g == 0.0):
        raise InputError(
            f"the {model!r} force law diverges at contact (gap = 0); use model='exact', which is finite at contact"
        )
    return g


def charge_model_force(gap, radius, thickness, pref, *, fixed_radius=None, fixed_thickness=None,
                       derivative: bool = False) -> np.ndarray:
    """Exact (surface-charge) pair force [N], or its gap derivative [N/m]: the one implementation of the exact law.

    Used by :func:`magnet_force` and :func:`magnet_force_gradient` (so by the spring and its force table) and,
    over whole arrays of geometries, by :func:`magspring.physics.statics.spring_statics` (the design search). The
    four face pairs ``pref [G(g) - G(g + h1) - G(g + h2) + G(g + h1 + h2)]`` with ``G`` of
    :func:`pair_charge_integral` (the charge model of the module docstring; Ravaud et al. 2010).

    Parameters
    ----------
    gap : array_like
        Face-to-face gap g [m] (not validated: callers check it).
    radius, thickness : float or array_like
        Radius a [m] and thickness h1 [m] of the moving magnet; arrays broadcast with ``gap`` when the magnets are
        equal (both ``fixed_*`` None), floats otherwise.
    pref : float
        ``mu0 M1 M2`` = ``B_r1 B_r2 / mu0`` [N/m^2].
    fixed_radius, fixed_thickness : float, optional
        The other magnet's radius b [m] and thickness h2 [m]; None where equal to the moving magnet's.
    derivative : bool, optional
        Return dF/dg [N/m] instead of F [-].

    Returns
    -------
    numpy.ndarray
        The force [N] (repulsive positive), or its derivative [N/m], of the broadcast shape.

    Notes
    -----
    Equal magnets use the scaling ``G_a(z) = a^2 G_1(z / a)`` (one universal function serves every radius, so a
    grid of geometries is one vectorised call) and ``G(g + h)`` once for the two middle pairs.
    """
    g = np.asarray(gap, dtype=float)
    fn = pair_charge_integral_derivative if derivative else pair_charge_integral
    if fixed_radius is None and fixed_thickness is None:
        if np.ndim(radius) == 0 and np.ndim(thickness) == 0:  # one geometry (a spring, its table): no broadcasting
            a, h = float(radius), float(thickness)
            z = np.concatenate((g.ravel(), (g + h).ravel(), (g + 2.0 * h).ravel())).reshape(3, *g.shape) / a
        else:
            a, h = np.asarray(radius, dtype=float), np.asarray(thickness, dtype=float)
            z = np.stack(np.broadcast_arrays(g, g + h, g + 2.0 * h)) / a
        v = fn(z.ravel(), 1.0).reshape(z.shape)
        return np.asarray(pref * (a if derivative else a * a) * (v[0] - 2.0 * v[1] + v[2]))  # 0-d for one gap
    h1 = thickness
    h2 = h1 if fixed_thickness is None else fixed_thickness
    shifts = [g, g + h1, g + h2, g + h1 + h2]
    vals = fn(np.concatenate([x.ravel() for x in shifts]), radius, fixed_radius).reshape(len(shifts), -1)
    return (pref * (vals[0] - vals[1] - vals[2] + vals[3])).reshape(g.shape)


def _fixed(geo: _Geometry) -> dict[str, float | None]:
    """The fixed magnet's radius and thickness for :func:`charge_model_force` (None where equal to the moving one)."""
    return {"fixed_radius": None if geo.b == geo.a else geo.b,
            "fixed_thickness": None if geo.h2 == geo.h1 else geo.h2}


def _force(g: np.ndarray, geo: _Geometry, model: str) -> np.ndarray:
    a, b, h1, h2 = geo.a, geo.b, geo.h1, geo.h2
    pref = geo.mu0 * geo.m1 * geo.m2
    if model == "exact":
        return charge_model_force(g, a, h1, pref, **_fixed(geo))
    if model == "dipole":
        c = 0.25 * np.pi * pref * a * a * b * b
        return c * (1.0 / g**2 - 1.0 / (g + h1) ** 2 - 1.0 / (g + h2) ** 2 + 1.0 / (g + h1 + h2) ** 2)
    # paper, Eq. (1) as printed (magnitude)
    c = 0.25 * np.pi * pref * a**4
    return c * (1.0 / g**2 + 1.0 / (g + 2.0 * h1) ** 2 + 2.0 / (g + h1) ** 2)


def _force_gradient(g: np.ndarray, geo: _Geometry, model: str) -> np.ndarray:
    a, b, h1, h2 = geo.a, geo.b, geo.h1, geo.h2
    pref = geo.mu0 * geo.m1 * geo.m2
    if model == "exact":
        return charge_model_force(g, a, h1, pref, **_fixed(geo), derivative=True)
    if model == "dipole":
        c = -0.5 * np.pi * pref * a * a * b * b
        return c * (1.0 / g**3 - 1.0 / (g + h1) ** 3 - 1.0 / (g + h2) ** 3 + 1.0 / (g + h1 + h2) ** 3)
    c = -0.5 * np.pi * pref * a**4
    return c * (1.0 / g**3 + 1.0 / (g + 2.0 * h1) ** 3 + 2.0 / (g + h1) ** 3)


def _resolve(model, fixed_radius, fixed_thickness, fixed_remanence, radius, thickness):
    check_choice("force model", model, FORCE_MODELS)
    if model == "paper" and any(
        x is not None and x != y
        for x, y in ((fixed_radius, radius), (fixed_thickness, thickness))
    ):
        raise InputError(
            "the paper's Eq. (1) is printed for two identical magnets; use model='dipole' or 'exact' "
            "for different moving and fixed magnet sizes"
        )


def magnet_force(
    gap,
    *,
    radius: float,
    thickness: float,
    remanence: float = 1.45,
    model: str = "exact",
    fixed_radius: float | None = None,
    fixed_thickness: float | None = None,
    fixed_remanence: float | None = None,
    mu0: float = MU_0,
) -> np.ndarray:
    """Repulsive axial force between two coaxial cylindrical magnets [N] (paper Eq. 1 and its corrections).

    Parameters
    ----------
    gap : array_like
        Face-to-face gap [m], ``>= 0`` (``> 0`` for the ``"paper"`` and ``"dipole"`` laws, which diverge at 0).
    radius : float
        Radius R of the (moving) magnet [m].
    thickness : float
        Axial thickness h of the (moving) magnet [m].
    remanence : float, optional
        Remanence B_r [T] (default 1.45 T, nominal N52); magnetisation ``M = B_r / mu0``.
    model : {"exact", "dipole", "paper"}, optional
        Force law (module docstring) [-]. Default ``"exact"``.
    fixed_radius, fixed_thickness, fixed_remanence : float, optional
        Radius [m], thickness [m] and remanence [T] of the other (fixed) magnet, default equal to the moving one.
        Not allowed with ``model="paper"`` (Eq. 1 is printed for identical magnets).
    mu0 : float, optional
        Permeability of free space [H/m] (default CODATA; the paper prints 1.26e-6).

    Returns
    -------
    numpy.ndarray
        Force [N], positive = repulsion, same shape as ``gap``.

    Examples
    --------
    >>> round(float(magnet_force(0.0, radius=0.01, thickness=0.01)), 2)  # exact model, finite at contact
    165.33
    """
    _resolve(model, fixed_radius, fixed_thickness, fixed_remanence, radius, thickness)
    geo = _geometry(radius, thickness, remanence, fixed_radius, fixed_thickness, fixed_remanence, mu0)
    g = _check_gap(gap, model)
    return _force(g, geo, model)


def magnet_force_gradient(
    gap,
    *,
    radius: float,
    thickness: float,
    remanence: float = 1.45,
    model: str = "exact",
    fixed_radius: float | None = None,
    fixed_thickness: float | None = None,
    fixed_remanence: float | None = None,
    mu0: float = MU_0,
) -> np.ndarray:
    """Analytic derivative dF/dgap of :func:`magnet_force` [N/m] (negative: repulsion weakens with gap).

    Parameters
    ----------
    gap : array_like
        Face-to-face gap [m], ``> 0`` (for equal radii the exact gradient is ``-inf`` at contact).
    radius : float
        Radius R of the (moving) magnet [m].
    thickness : float
        Thickness h of the (moving) magnet [m].
    remanence : float, optional
        Remanence B_r [T].
    model : {"exact", "dipole", "paper"}, optional
        Force law [-].
    fixed_radius, fixed_thickness, fixed_remanence : float, optional
        Other magnet's radius [m], thickness [m], remanence [T].
    mu0 : float, optional
        Permeability [H/m].

    Returns
    -------
    numpy.ndarray
        dF/dg [N/m].
    """
    _resolve(model, fixed_radius, fixed_thickness, fixed_remanence, radius, thickness)
    geo = _geometry(radius, thickness, remanence, fixed_radius, fixed_thickness, fixed_remanence, mu0)
    g = _check_gap(gap, model)
    if model == "exact" and geo.a == geo.b and np.any(g == 0.0):
        raise InputError("the exact force gradient is infinite at contact (gap = 0) for equal radii; use gap > 0")
    return _force_gradient(g, geo, model)


def contact_force(*, radius: float, thickness: float, remanence: float = 1.45, mu0: float = MU_0) -> float:
    """Closed-form repulsive force at contact of two identical coaxial magnets, exact charge model [N].

    ``F(0) = (B_r^2 / mu0) [pi R^2 / 2 - 2 G(h) + G(2h)]`` with ``G`` the elliptic closed form of
    :func:`pair_charge_integral`.

    Parameters
    ----------
    radius : float
        Magnet radius R [m].
    thickness : float
        Magnet thickness h [m].
    remanence : float, optional
        Remanence B_r [T].
    mu0 : float, optional
        Permeability [H/m].

    Returns
    -------
    float
        Contact force [N]. For ``h >> R`` it tends to the magnetic pressure ``B_r^2 / (2 mu0)`` times ``pi R^2``.
    """
    a = check_positive("radius", radius, "[m]")
    h = check_positive("thickness", thickness, "[m]")
    br = check_positive("remanence", remanence, "[T]")
    mu0 = check_positive("mu0", mu0, "[H/m]")
    g_h, g_2h = pair_charge_integral(np.array([h, 2.0 * h]), a)
    return float(br * br / mu0 * (0.5 * np.pi * a * a - 2.0 * g_h + g_2h))


@dataclass(frozen=True)
class ForceTable:
    """Tabulated exact magnet-pair force for the compiled solvers (cubic Hermite in ``u = sqrt(gap)``).

    Build it with :meth:`build`; evaluate with :meth:`force` / :meth:`gradient` (NumPy) or pass
    ``(u_step, f, dfdu)`` to the numba kernels. Nodes are uniform in ``u = sqrt(g)`` so that they cluster near
    contact, where the exact gradient diverges logarithmically; in ``u`` the force is C^1 with a bounded
    derivative, and cubic Hermite interpolation with exact nodal derivatives converges as ``O(du^4)`` away from
    contact.

    Attributes
    ----------
    u_step : float
        Node spacing in ``u = sqrt(gap)`` [m^0.5].
    gap_max : float
        Largest tabulated gap [m].
    f : numpy.ndarray
        Force at the nodes [N].
    dfdu : numpy.ndarray
        ``dF/du = 2 u dF/dg`` at the nodes [N/m^0.5].
    max_rel_error : float
        Measured max relative error of the table against the exact model at the panel midpoints, relative to
        the contact force [-].
    """

    u_step: float
    gap_max: float
    f: np.ndarray
    dfdu: np.ndarray
    max_rel_error: float

    @classmethod
    def build(
        cls,
        gap_max: float,
        *,
        radius: float,
        thickness: float,
        remanence: float = 1.45,
        fixed_radius: float | None = None,
        fixed_thickness: float | None = None,
        fixed_remanence: float | None = None,
        mu0: float = MU_0,
        nodes: int = 2049,
    ) -> ForceTable:
        """Tabulate the exact pair force on ``[0, gap_max]``.

        Parameters
        ----------
        gap_max : float
            Largest gap needed [m] (the spring's travel L).
        radius, thickness, remanence, fixed_radius, fixed_thickness, fixed_remanence, mu0 : float
            As :func:`magnet_force` ([m], [m], [T], [m], [m], [T], [H/m]).
        nodes : int, optional
            Number of nodes [-]. With the default 2049 nodes the error is below 1e-9 of the contact force except
            in the first few panels (gaps of a few micrometres), where the ``g log g`` behaviour of the exact
            force limits it to ~1e-7 (measured and stored in ``max_rel_error``).

        Returns
        -------
        ForceTable
        """
        gmax = check_positive("gap_max", gap_max, "[m]")
        if isinstance(nodes, bool) or not isinstance(nodes, (int, np.integer)) or nodes < 16:
            raise InputError(f"nodes must be an integer >= 16, got {nodes!r}")
        geo = _geometry(radius, thickness, remanence, fixed_radius, fixed_thickness, fixed_remanence, mu0)
        u = np.linspace(0.0, np.sqrt(gmax), int(nodes))
        g = u * u
        f = _force(g, geo, "exact")
        dfdu = np.zeros_like(u)
        dfdu[1:] = 2.0 * u[1:] * _force_gradient(g[1:], geo, "exact")
        # at u = 0: dF/du = lim 2u dF/dg = 0 (dF/dg diverges only like log g for equal radii)
        du = float(u[1] - u[0])
        um = 0.5 * (u[:-1] + u[1:])
        exact_mid = _force(um * um, geo, "exact")
        approx_mid = cls.interpolate(um, du, f, dfdu)
        scale = max(abs(float(f[0])), 1e-300)
        err = float(np.max(np.abs(approx_mid - exact_mid)) / scale)
        return cls(u_step=du, gap_max=gmax, f=f, dfdu=dfdu, max_rel_error=err)

    @staticmethod
    def interpolate(u, u_step: float, f: np.ndarray, dfdu: np.ndarray) -> np.ndarray:
        """Cubic Hermite interpolant of tabulated nodes at ``u = sqrt(gap)``, from the table's raw arrays [N].

        What :meth:`force` evaluates, for a caller that holds the arrays as the kernels take them (the packed
        ``(u_step, f, dfdu)`` of a system) rather than the table object; no validation.

        Parameters
        ----------
        u : array_like
            ``sqrt(gap)`` [m^0.5], within ``[0, sqrt(gap_max)]``.
        u_step : float
            Node spacing in ``u`` [m^0.5] (:attr:`u_step`).
        f : numpy.ndarray
            Force at the nodes [N] (:attr:`f`).
        dfdu : numpy.ndarray
            ``dF/du`` at the nodes [N/m^0.5] (:attr:`dfdu`).

        Returns
        -------
        numpy.ndarray
            Interpolated force [N].
        """
        i, t = _hermite_locate(np.asarray(u, float), u_step, f.size)
        t2, t3 = t * t, t * t * t
        h00 = 2 * t3 - 3 * t2 + 1
        h10 = t3 - 2 * t2 + t
        h01 = -2 * t3 + 3 * t2
        h11 = t3 - t2
        return h00 * f[i] + h10 * u_step * dfdu[i] + h01 * f[i + 1] + h11 * u_step * dfdu[i + 1]

    def force(self, gap) -> np.ndarray:
        """Interpolated force [N] at ``gap`` [m] (``0 <= gap <= gap_max``).

        Parameters
        ----------
        gap : array_like
            Face-to-face gap [m], within ``[0, gap_max]``.
        """
        g = as_finite_array("gap", gap, "[m]")
        if np.any((g < 0.0) | (g > self.gap_max * (1 + 1e-12))):
            raise InputError(f"gap must be in [0, {self.gap_max}] [m] for this table")
        return self.interpolate(np.sqrt(g), self.u_step, self.f, self.dfdu)

    def gradient(self, gap) -> np.ndarray:
        """Interpolated dF/dgap [N/m] at ``gap`` [m] (``0 < gap <= gap_max``).

        Parameters
        ----------
        gap : array_like
            Face-to-face gap [m], ``0 < gap <= gap_max``.
        """

        g = as_finite_array("gap", gap, "[m]")
        if np.any((g <= 0.0) | (g > self.gap_max * (1 + 1e-12))):
            raise InputError(f"gap must be in (0, {self.gap_max}] [m] for this table's gradient")
        u = np.sqrt(g)
        return _hermite_deriv(u, self.u_step, self.f, self.dfdu) / (2.0 * u)


def _hermite_locate(u, du, n):
    x = u / du
    i = np.minimum(np.floor(x).astype(np.int64), n - 2)
    t = x - i
    return i, t


def _hermite_deriv(u, du, f, dfdu):
    i, t = _hermite_locate(np.asarray(u, float), du, f.size)
    t2 = t * t
    d00 = (6 * t2 - 6 * t) / du
    d10 = 3 * t2 - 4 * t + 1
    d01 = (-6 * t2 + 6 * t) / du
    d11 = 3 * t2 - 2 * t
    return d00 * f[i] + d10 * dfdu[i] + d01 * f[i + 1] + d11 * dfdu[i + 1]
