"""The coil derived from the field: a declared winding around the moving magnet and its coupling ``K_t(y)``.

Field model (Amperian): a uniformly magnetised cylinder (radius ``a`` [m], magnetisation ``M`` [A/m] along +z)
has the B-field of a current sheet ``K = M`` [A/m] on its side wall. A slice ``dz'`` of the sheet is a circular
filament carrying ``M dz'``, so the flux through a coaxial loop of radius ``rho`` at height ``z`` is

``Phi(rho, z) = M Int_bottom^top M12(a, rho, z - z') dz'`` [Wb],

with Maxwell's mutual inductance of two coaxial circles (radii ``a``, ``b``, axial distance ``d``)

``M12 = mu0 sqrt(a b) [(2/k - k) K(k) - (2/k) E(k)]``, ``k^2 = 4 a b / ((a + b)^2 + d^2)``,

``K``, ``E`` the complete elliptic integrals of the first and second kind (J. C. Maxwell, *A Treatise on
Electricity and Magnetism* (1873) art. 701; W. R. Smythe, *Static and Dynamic Electricity*, 3rd ed. (1968)
sec. 7.13; F. W. Grover, *Inductance Calculations* (1946) ch. 13). The magnet moves with the gap ``y`` (it occupies
``[y, y + h1]`` in the frame of DESIGN.md sec. 3), so the derivative of the flux with respect to ``y`` is closed form,
``dPhi/dy = M [M12(a, rho, z - y - h1) - M12(a, rho, z - y)]`` (no finite difference). The fixed magnets do not
move relative to the coil (both sit on the housing), so they induce nothing. The magnet is rigid (recoil
permeability 1, as in the charge-model force law), magnetised along -z with ``|M| = B_r(T) / mu0``.

A winding (:class:`Winding`) is a rectangular cross-section of uniformly distributed turns; ``lambda(y)`` and
``K_t(y) = d lambda / dy`` [N/A] = [V s/m] are the integrals of ``Phi`` and ``dPhi/dy`` over it, by Gauss-Legendre
quadrature whose nodes cluster (``t -> t^2 (3 - 2 t)``) at the magnet's face planes and at the winding's edges,
where the integrand has its logarithmic peaks (relative error < 1e-8 for 32 nodes per piece, measured against
adaptive quadrature). :mod:`magspring.physics.eddy` reuses :func:`loop_flux_gradient` for the eddy damping.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np
from scipy import optimize
from scipy.special import ellipe, ellipk

from magspring._validate import as_finite_array, check_nonnegative, check_positive, check_real
from magspring.constants import MU_0
from magspring.errors import InputError
from magspring.physics.transducer import Coil

__all__ = [
    "COPPER_DENSITY",
    "COPPER_RESISTIVITY",
    "COPPER_TEMPERATURE_COEFFICIENT",
    "CURRENT_DENSITY_LIMIT",
    "INSULATION_CLASS_F",
    "NATURAL_CONVECTION",
    "Winding",
    "coaxial_mutual_inductance",
    "design_winding_for",
    "loop_flux",
    "loop_flux_gradient",
]

COPPER_RESISTIVITY: float = 1.7241e-8
"""Resistivity of annealed copper at 20 C [ohm m]: IEC 60028 (1925), the International Annealed Copper Standard
(1/58 ohm mm^2/m)."""

COPPER_TEMPERATURE_COEFFICIENT: float = 0.00393
"""Temperature coefficient of the resistance of annealed copper at 20 C [1/K] (IEC 60028)."""

COPPER_DENSITY: float = 8960.0
"""Density of pure copper at 20 C [kg/m^3] (CRC Handbook of Chemistry and Physics; IEC 60028 takes 8890 for its
resistance standard, 0.8 % less)."""

CURRENT_DENSITY_LIMIT: float = 5.0e6
"""Continuous current density limit of an uncooled coil [A/m^2] (5 A/mm^2; machine-design guidance gives 2-6 A/mm^2
for naturally cooled windings, e.g. J. R. Hendershot, T. J. E. Miller, *Design of Brushless Permanent-Magnet
Machines* (2010) ch. 5; a guideline, not a standard)."""

INSULATION_CLASS_F: float = 155.0
"""Hot-spot temperature limit of class F (155) winding insulation [C] (IEC 60085)."""

NATURAL_CONVECTION: float = 10.0
"""Surface heat-transfer coefficient for natural convection from a coil in still air [W/(m^2 K)] (free
convection in gases is 2-25 W/(m^2 K): F. P. Incropera et al., *Fundamentals of Heat and Mass Transfer*, 6th ed.
(2007) table 1.1; radiation adds ~5 for a dark surface and is left out: conservative)."""

_SERIES = (1.0, 0.75, 75.0 / 128.0, 245.0 / 512.0, 0.403747)  # small-k series of the bracket over pi k^3 / 16
_GL_CACHE: dict[int, tuple[np.ndarray, np.ndarray]] = {}


def coaxial_mutual_inductance(r1, r2, d, *, mu0: float = MU_0) -> np.ndarray:
    """Mutual inductance of two coaxial circular filaments, Maxwell's formula [H].

    ``M12 = mu0 sqrt(r1 r2) [(2/k - k) K(k) - (2/k) E(k)]`` with ``k^2 = 4 r1 r2 / ((r1 + r2)^2 + d^2)``
    (Maxwell 1873, art. 701; Smythe 1968 sec. 7.13; Grover 1946 ch. 13). For ``k^2 < 0.01`` the bracket is
    evaluated from its series ``(pi k^3 / 16)(1 + 3k^2/4 + 75k^4/128 + 245k^6/512 + 0.40375 k^8)`` (the closed
    form loses digits by cancellation there; the series error is < 1e-10).

    Parameters
    ----------
    r1, r2 : array_like
        Radii of the two circles [m], > 0.
    d : array_like
        Axial distance between their planes [m].
    mu0 : float, optional
        Permeability of free space [H/m].

    Returns
    -------
    numpy.ndarray
        Mutual inductance [H] (broadcast shape); ``inf`` for coincident circles.
    """
    a, b, dd = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (r1, r2, d)))
    m = 4.0 * a * b / ((a + b) ** 2 + dd * dd)
    k = np.sqrt(m)
    small = m < 1e-2
    with np.errstate(divide="ignore", invalid="ignore"):
        big = (2.0 / k - k) * ellipk(m) - (2.0 / k) * ellipe(m)
    series = np.polynomial.polynomial.polyval(m, _SERIES) * np.pi * k**3 / 16.0
    return mu0 * np.sqrt(a * b) * np.where(small, series, big)


def _gauss(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes on [0, 1] mapped by ``u = t^2 (3 - 2t)`` (clusters at both ends) and their weights."""
    if n not in _GL_CACHE:
        x, w = np.polynomial.legendre.leggauss(n)
        t = 0.5 * (x + 1.0)
        _GL_CACHE[n] = (t * t * (3.0 - 2.0 * t), 0.5 * w * 6.0 * t * (1.0 - t))
    return _GL_CACHE[n]


def _pieces(breaks: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes and weights for ``Int f`` over ``[breaks[..., 0], breaks[..., -1]]``, ``n`` clustered nodes per piece.

    ``breaks`` [..., p + 1] must be sorted along the last axis; empty pieces get zero weight. Returns arrays of
    shape ``breaks.shape[:-1] + (p n,)``.
    """
    u, w = _gauss(n)
    lo, hi = breaks[..., :-1, None], breaks[..., 1:, None]
    nodes = lo + (hi - lo) * u
    weights = (hi - lo) * w
    shape = (*breaks.shape[:-1], -1)
    return nodes.reshape(shape), weights.reshape(shape)


def _axial_nodes(lo: float, hi: float, y: np.ndarray, h: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes [len(y), 3 n] over ``[lo, hi]`` split at the magnet's face planes ``y``, ``y + h`` (:func:`_pieces`)."""
    full = np.full(y.shape, float(lo)), np.full(y.shape, float(hi))
    return _pieces(np.stack([full[0], np.clip(y, lo, hi), np.clip(y + h, lo, hi), full[1]], axis=-1), n)


def loop_flux(rho, z, *, radius: float, bottom, top, magnetisation: float, mu0: float = MU_0,
              nodes: int = 32) -> np.ndarray:
    """Magnetic flux through a coaxial circular loop from a uniformly axially magnetised cylinder [Wb].

    ``Phi = M Int_bottom^top M12(radius, rho, z - z') dz'``: the magnet as its equivalent side-wall current sheet
    ``K = M`` (module docstring), each slice a filament, :func:`coaxial_mutual_inductance` for each; Gauss-Legendre
    in ``z'`` split at the loop's plane, nodes clustered at the ends of each piece.

    Parameters
    ----------
    rho : array_like
        Loop radius [m], > 0 (inside or outside the magnet's radius; not on its side wall at a face).
    z : array_like
        Axial position of the loop's plane [m].
    radius : float
        Magnet radius [m].
    bottom, top : array_like
        Axial positions of the magnet's bottom and top faces [m] (``top > bottom``; broadcast with ``rho``, ``z``).
    magnetisation : float
        Magnetisation M [A/m] along +z (negative: along -z); ``mu0 M = B_r`` for a rigid magnet.
    mu0 : float, optional
        Permeability of free space [H/m].
    nodes : int, optional
        Quadrature nodes per piece [-] (32: relative error < 1e-8 down to a clearance of 1e-3 of the radius).

    Returns
    -------
    numpy.ndarray
        Flux [Wb] through the loop, positive along +z (broadcast shape of the inputs).
    """
    r, zz, lo, hi = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (rho, z, bottom, top)))
    split = np.clip(zz, lo, hi)
    zp, w = _pieces(np.stack([lo, split, hi], axis=-1), int(nodes))
    kern = coaxial_mutual_inductance(float(radius), r[..., None], zz[..., None] - zp, mu0=mu0)
    return float(magnetisation) * np.sum(kern * w, axis=-1)


def loop_flux_gradient(rho, z, *, radius: float, bottom, top, magnetisation: float,
                       mu0: float = MU_0) -> np.ndarray:
    """Derivative of :func:`loop_flux` with respect to the magnet's axial displacement [Wb/m], closed form.

    Moving the magnet up by ``dy`` moves both faces: ``dPhi/dy = M [M12(radius, rho, z - top) - M12(radius, rho,
    z - bottom)]`` (the fundamental theorem of calculus on the integral of :func:`loop_flux`). It equals
    ``2 pi rho B_r(rho, z)``, the radial field cut by the loop (the EMF per unit velocity of a ring).

    Parameters
    ----------
    rho : array_like
        Loop radius [m], > 0.
    z : array_like
        Axial position of the loop's plane [m].
    radius : float
        Magnet radius [m].
    bottom, top : array_like
        Axial positions of the magnet's bottom and top faces [m].
    magnetisation : float
        Magnetisation M [A/m] along +z (negative: along -z).
    mu0 : float, optional
        Permeability of free space [H/m].
    """
    a = float(radius)
    return float(magnetisation) * (coaxial_mutual_inductance(a, rho, np.asarray(z) - top, mu0=mu0)
                                   - coaxial_mutual_inductance(a, rho, np.asarray(z) - bottom, mu0=mu0))


def _moving_magnet(spring, what: str, inner_radius: float) -> tuple[float, float, float]:
    """(radius [m], thickness [m], magnetisation [A/m]) of the moving magnet, after checking ``what`` clears it.

    ``M = -B_r(T) / mu0`` (along -z), the spring's ``effective_remanence`` at its temperature (rigid, mu_rec = 1).
    """
    if inner_radius <= float(spring.radius):
        raise InputError(
            f"the {what}'s inner radius {inner_radius!r} m must exceed the moving magnet's radius "
            f"{float(spring.radius)!r} m (the magnet slides inside it); enlarge it by the clearance and former"
        )
    return float(spring.radius), float(spring.thickness), -float(spring.effective_remanence) / float(spring.mu0)


@dataclass(frozen=True, kw_only=True)
class Winding:
    """A declared coil around the moving magnet: rectangular cross-section of uniformly distributed round wire.

    Parameters
    ----------
    inner_radius, outer_radius : float
        Inner and outer radius of the winding [m] (the inner one must clear the moving magnet).
    length : float
        Axial length of the whole winding [m].
    centre : float
        Axial position of the winding's centre in the spring's frame [m] (DESIGN.md sec. 3: the moving magnet
        occupies ``[y, y + h1]``); for two sections the joint between them. Required: the winding does not know the
        static gap (:func:`design_winding_for` puts it at the magnet's centre at the static gap).
    sections : {1, 2}, optional
        1: one section over the whole length; 2 (default): two counter-wound halves of ``length / 2`` joined at
        ``centre``, the standard arrangement for a moving magnet (each half sees one face) [-].
    wire_diameter : float
        Bare copper diameter of the round wire [m].
    fill_factor : float, optional
        Copper area / winding area [-] (default 0.6, a layer-wound round wire; at most pi / (2 sqrt 3) = 0.907,
        hexagonal packing of bare wire).
    resistivity : float, optional
        Copper resistivity at 20 C [ohm m] (default :data:`COPPER_RESISTIVITY`, IEC 60028).
    alpha_cu : float, optional
        Temperature coefficient of the resistivity at 20 C [1/K] (default 0.00393, IEC 60028).
    temperature : float, optional
        Winding temperature [C] (default 20) at which :attr:`resistance` is given.
    density : float, optional
        Copper density [kg/m^3] (default :data:`COPPER_DENSITY`).
    polarity : {1, -1}, optional
        Terminal convention [-]. With +1 the lower section's turns are right-handed about +z (flux counted along
        +z) and the upper section's left-handed; the moving magnet is magnetised along -z, so ``K_t > 0`` when its
        centre is at the joint of a two-section winding, or when a one-section winding sits below its centre.
        -1 swaps the terminals (a one-section winding around the top face).
    current_density_limit : float, optional
        Continuous current density limit [A/m^2] (default :data:`CURRENT_DENSITY_LIMIT`, 5 A/mm^2 uncooled).
    max_temperature : float, optional
        Insulation temperature limit [C] (default 155, class F, IEC 60085).

    Notes
    -----
    The coupling follows from the field (module docstring); the copper figures from the geometry: turns per
    section ``floor(f A_section / (pi d^2 / 4))``, mean turn ``pi (r_i + r_o)``, ``R = rho(T) N l_turn / A_wire``
    with ``rho(T) = rho_20 (1 + alpha (T - 20))``, copper mass ``density N l_turn A_wire`` (insulation and leads
    excluded).
    """

    inner_radius: float
    outer_radius: float
    length: float
    centre: float
    wire_diameter: float
    sections: int = 2
    fill_factor: float = 0.6
    resistivity: float = COPPER_RESISTIVITY
    alpha_cu: float = COPPER_TEMPERATURE_COEFFICIENT
    temperature: float = 20.0
    density: float = COPPER_DENSITY
    polarity: int = 1
    current_density_limit: float = CURRENT_DENSITY_LIMIT
    max_temperature: float = INSULATION_CLASS_F

    def __post_init__(self) -> None:
        ri = check_positive("inner_radius", self.inner_radius, "[m]")
        ro = check_positive("outer_radius", self.outer_radius, "[m]")
        if ro <= ri:
            raise InputError(f"outer_radius {ro!r} m must exceed inner_radius {ri!r} m; give a radial build > 0")
        check_positive("length", self.length, "[m]")
        check_real("centre", self.centre, "[m]")
        if self.sections not in (1, 2) or isinstance(self.sections, bool):
            raise InputError(f"sections must be 1 or 2 [-], got {self.sections!r}")
        if self.polarity not in (1, -1) or isinstance(self.polarity, bool):
            raise InputError(f"polarity must be +1 or -1 [-], got {self.polarity!r}")
        d = check_positive("wire_diameter", self.wire_diameter, "[m]")
        f = check_positive("fill_factor", self.fill_factor, "[-]")
        if f > np.pi / (2.0 * math.sqrt(3.0)):
            raise InputError(f"fill_factor {f!r} exceeds 0.907, the hexagonal packing of round wire; give <= 0.9")
        check_positive("resistivity", self.resistivity, "[ohm m]")
        check_nonnegative("alpha_cu", self.alpha_cu, "[1/K]")
        if check_real("temperature", self.temperature, "[C]") <= -273.15:
            raise InputError(f"temperature must be above -273.15 C, got {self.temperature!r}; give degrees Celsius")
        check_positive("density", self.density, "[kg/m^3]")
        check_positive("current_density_limit", self.current_density_limit, "[A/m^2]")
        check_real("max_temperature", self.max_temperature, "[C]")
        if self.turns_per_section < 1:
            raise InputError(
                f"a {d!r} m wire does not fit one turn in a {ro - ri:g} m x {self.length / self.sections:g} m "
                f"section at fill factor {f:g}; use a thinner wire or a larger winding"
            )

    # -- copper --------------------------------------------------------------------------------------------
    @property
    def wire_area(self) -> float:
        """Bare copper cross-section of the wire, ``pi d^2 / 4`` [m^2]."""
        return float(np.pi * self.wire_diameter**2 / 4.0)

    @property
    def section_area(self) -> float:
        """Winding cross-section of one section, ``(r_o - r_i) length / sections`` [m^2]."""
        return float((self.outer_radius - self.inner_radius) * self.length / self.sections)

    @property
    def turns_per_section(self) -> int:
        """Turns in each section, ``floor(f A_section / A_wire)`` [-]."""
        return int(math.floor(self.fill_factor * self.section_area / self.wire_area * (1.0 + 1e-12)))

    @property
    def turns(self) -> int:
        """Total number of turns [-]."""
        return self.turns_per_section * self.sections

    @property
    def mean_turn_length(self) -> float:
        """Length of the mean turn, ``pi (r_i + r_o)`` [m]."""
        return float(np.pi * (self.inner_radius + self.outer_radius))

    @property
    def wire_length(self) -> float:
        """Total wire length, ``N pi (r_i + r_o)`` [m]."""
        return self.turns * self.mean_turn_length

    def resistivity_at(self, temperature: float) -> float:
        """Copper resistivity ``rho_20 (1 + alpha (T - 20))`` [ohm m] (IEC 60028 linear law).

        Parameters
        ----------
        temperature : float
            Copper temperature [C].
        """
        t = check_real("temperature", temperature, "[C]")
        return float(self.resistivity * (1.0 + self.alpha_cu * (t - 20.0)))

    @property
    def resistance(self) -> float:
        """DC resistance of the whole winding at :attr:`temperature` [ohm] (computed once: the winding is frozen)."""
        if "_r_memo" not in self.__dict__:
            self.__dict__["_r_memo"] = self.resistivity_at(self.temperature) * self.wire_length / self.wire_area
        return self.__dict__["_r_memo"]

    @property
    def copper_mass(self) -> float:
        """Copper mass [kg] (insulation and leads excluded)."""
        return float(self.density * self.wire_length * self.wire_area)

    @property
    def outer_surface(self) -> float:
        """Outer cylindrical surface ``2 pi r_o length`` [m^2] through which :meth:`temperature_rise` cools."""
        return float(2.0 * np.pi * self.outer_radius * self.length)

    def _intervals(self) -> list[tuple[float, float, int]]:
        """(bottom [m], top [m], sense [-]) of each section."""
        c, half = float(self.centre), 0.5 * float(self.length)
        if self.sections == 1:
            return [(c - half, c + half, self.polarity)]
        return [(c - half, c, self.polarity), (c, c + half, -self.polarity)]

    # -- inductance ----------------------------------------------------------------------------------------
    @cached_property
    def inductance(self) -> float:
        """Self-inductance of the winding [H], Maxwell's formula integrated over the cross-section.

        ``L = sum_ij s_i s_j (N_i N_j / (A_i A_j)) Int_Ai Int_Aj M12(rho1, rho2, z1 - z2)`` for uniform current
        density in each section (the method of Maxwell and Lyle; Grover 1946 ch. 16-17): the axial double integral
        reduces to ``Int M12(d) w(d) dd`` (``w`` the overlap length), the radial one is split at ``rho1 = rho2``
        (the logarithmic singularity), 24-32 clustered Gauss-Legendre nodes per piece. Counter-wound sections
        (``s = +-1``) subtract their mutual inductance. Exact for a uniformly filled cross-section to ~1e-5
        (checked in the tests against Nagaoka's closed form for a thin layer and Wheeler's formula); Rosa's
        round-wire corrections (a few 0.1 % for many turns) are left out.
        """
        parts = self._intervals()
        n = self.turns_per_section / self.section_area
        total = 0.0
        for i, (a1, b1, s1) in enumerate(parts):
            for j, (a2, b2, s2) in enumerate(parts):
                if j < i:
                    continue
                term = n * n * self._area_mutual((a1, b1), (a2, b2))
                total += s1 * s2 * term * (1.0 if i == j else 2.0)
        return float(total)

    def _area_mutual(self, i1: tuple[float, float], i2: tuple[float, float], nr: int = 24, nd: int = 32) -> float:
        """``Int_A1 Int_A2 M12`` [H m^4] for two sections of this winding's radial extent."""
        ri, ro = float(self.inner_radius), float(self.outer_radius)
        r1, w1 = _pieces(np.array([ri, ro]), nr)
        brk = np.stack([np.full(nr, ri), r1, np.full(nr, ro)], axis=-1)
        r2, w2 = _pieces(brk, nr)  # (nr, 2 nr), split at rho2 = rho1
        (a1, b1), (a2, b2) = i1, i2
        ends = sorted({a1 - b2, a1 - a2, b1 - b2, b1 - a2})
        lo, hi = ends[0], ends[-1]
        dbrk = np.array(sorted(set(ends) | ({0.0} if lo < 0.0 < hi else set())))
        d, wd = _pieces(dbrk, nd)
        overlap = np.clip(np.minimum(b1, b2 + d) - np.maximum(a1, a2 + d), 0.0, None)
        kern = coaxial_mutual_inductance(r1[:, None, None], r2[:, :, None], d[None, None, :])
        return float(np.einsum("i,ij,k,ijk->", w1, w2, wd * overlap, kern))

    # -- coupling ------------------------------------------------------------------------------------------
    def _nodes(self, spring, y: np.ndarray, nr: int, nz: int):
        """Yield (sense, rho [nr], z [ny, 3 nz], weight [ny, nr, 3 nz] incl. turn density) per section."""
        h = float(spring.thickness)
        rho, wr = _pieces(np.array([float(self.inner_radius), float(self.outer_radius)]), nr)
        n = self.turns_per_section / self.section_area
        for lo, hi, sense in self._intervals():
            z, wz = _axial_nodes(lo, hi, y, h, nz)
            yield sense, rho, z, n * wr[None, :, None] * wz[:, None, :]

    def flux_linkage(self, spring, y, *, nodes: int = 24) -> np.ndarray:
        """Flux linkage ``lambda(y)`` of the moving magnet's field with the winding [Wb].

        Parameters
        ----------
        spring : MagneticSpring
            The spring whose moving magnet (radius, thickness, remanence) the winding surrounds [-].
        y : array_like
            Gap to the bottom magnet [m] (the magnet occupies ``[y, y + h1]``).
        nodes : int, optional
            Quadrature nodes per piece in each direction [-].

        Returns
        -------
        numpy.ndarray
            ``lambda`` [Wb] (shape of ``y``), sign as :attr:`polarity` describes.
        """
        yy = as_finite_array("y", y, "[m]")
        flat = yy.ravel()
        a, h, m = _moving_magnet(spring, "winding", float(self.inner_radius))
        out = np.zeros(flat.size)
        for start in range(0, flat.size, 8):
            ys = flat[start:start + 8]
            for sense, rho, z, w in self._nodes(spring, ys, nodes, nodes):
                phi = loop_flux(rho[None, :, None], z[:, None, :], radius=a, bottom=ys[:, None, None],
                                top=ys[:, None, None] + h, magnetisation=m, mu0=float(spring.mu0))
                out[start:start + 8] += sense * np.sum(w * phi, axis=(1, 2))
        return out.reshape(yy.shape)

    def coupling(self, spring, y, *, nodes: int = 24) -> np.ndarray:
        """Transduction coefficient ``K_t(y) = d lambda / dy`` [N/A] = [V s/m], analytic derivative.

        Parameters
        ----------
        spring : MagneticSpring
            The spring whose moving magnet the winding surrounds [-].
        y : array_like
            Gap to the bottom magnet [m].
        nodes : int, optional
            Quadrature nodes per piece in each direction [-].

        Returns
        -------
        numpy.ndarray
            ``K_t`` [N/A] (shape of ``y``); the EMF is ``K_t v`` and the force on the magnet ``-K_t i``.
        """
        yy = as_finite_array("y", y, "[m]")
        flat = yy.ravel()
        a, h, m = _moving_magnet(spring, "winding", float(self.inner_radius))
        out = np.zeros(flat.size)
        for sense, rho, z, w in self._nodes(spring, flat, nodes, nodes):
            g = loop_flux_gradient(rho[None, :, None], z[:, None, :], radius=a, bottom=flat[:, None, None],
                                   top=flat[:, None, None] + h, magnetisation=m, mu0=float(spring.mu0))
            out += sense * np.sum(w * g, axis=(1, 2))
        return out.reshape(yy.shape)

    def to_coil(self, spring, y0: float, r_load: float) -> Coil:
        """The constant-coupling :class:`~magspring.physics.transducer.Coil` at the gap ``y0``.

        Parameters
        ----------
        spring : MagneticSpring
            The spring [-].
        y0 : float
            Gap at which ``K_t`` is taken [m] (the static gap).
        r_load : float
            Load resistance [ohm].

        Returns
        -------
        Coil
            ``Coil(k_t=K_t(y0), r_coil=resistance, r_load, inductance)``.
        """
        k = float(self.coupling(spring, check_real("y0", y0, "[m]")))
        if k <= 0.0:
            raise InputError(
                f"the winding's K_t at y0 = {y0!r} m is {k:.4g} N/A (<= 0): swap its terminals (polarity="
                f"{-self.polarity}) or move its centre ({self.centre!r} m) to where the magnet's field changes"
            )
        return Coil(k_t=k, r_coil=self.resistance, r_load=r_load, inductance=self.inductance)

    # -- thermal -------------------------------------------------------------------------------------------
    def current_density(self, i_rms) -> np.ndarray:
        """RMS current density in the copper, ``I / A_wire`` [A/m^2].

        Parameters
        ----------
        i_rms : array_like
            RMS current [A].
        """
        return np.abs(as_finite_array("i_rms", i_rms, "[A]")) / self.wire_area

    def copper_loss(self, i_rms) -> np.ndarray:
        """Mean Joule loss ``I_rms^2 R(T)`` [W] at :attr:`temperature`.

        Parameters
        ----------
        i_rms : array_like
            RMS current [A].
        """
        return as_finite_array("i_rms", i_rms, "[A]") ** 2 * self.resistance

    def temperature_rise(self, loss, h: float = NATURAL_CONVECTION) -> np.ndarray:
        """Steady temperature rise of the winding over ambient, ``P / (h 2 pi r_o length)`` [K].

        Newton's law of cooling from the outer cylindrical surface only (the ends, the bore and conduction into
        the housing are left out: an upper estimate), a uniform winding temperature.

        Parameters
        ----------
        loss : array_like
            Mean heat dissipated in the winding [W].
        h : float, optional
            Surface heat-transfer coefficient [W/(m^2 K)] (default 10, natural convection in still air).

        Returns
        -------
        numpy.ndarray
            Temperature rise [K].
        """
        p = as_finite_array("loss", loss, "[W]")
        return p / (check_positive("h", h, "[W/(m^2 K)]") * self.outer_surface)

    def limit_warnings(self, i_rms: float, *, ambient: float = 20.0, h: float = NATURAL_CONVECTION) -> list[str]:
        """Warnings (text) when the current density or the steady winding temperature exceeds its limit [-].

        Parameters
        ----------
        i_rms : float
            RMS current [A].
        ambient : float, optional
            Ambient temperature [C].
        h : float, optional
            Surface heat-transfer coefficient [W/(m^2 K)].

        Returns
        -------
        list of str
            One sentence per exceeded limit (empty when within both).
        """
        out = []
        j = float(self.current_density(i_rms))
        if j > self.current_density_limit:
            out.append(f"coil current density {j / 1e6:.3g} A/mm^2 exceeds the continuous limit "
                       f"{self.current_density_limit / 1e6:.3g} A/mm^2 for an uncooled winding")
        t = check_real("ambient", ambient, "[C]") + float(self.temperature_rise(self.copper_loss(i_rms), h))
        if t > self.max_temperature:
            out.append(f"coil temperature {t:.4g} C (ambient {ambient:g} C + steady rise at h = {h:g} W/(m^2 K)) "
                       f"exceeds the insulation limit {self.max_temperature:g} C")
        return out


def design_winding_for(spring, y0: float, k_t_target: float, *, r_coil_target: float | None = None,
                       radial_build: float | None = None, inner_radius: float | None = None,
                       length: float | None = None, fill_factor: float = 0.6, temperature: float = 20.0) -> Winding:
    """A two-section winding centred on the moving magnet at ``y0`` that gives ``K_t(y0) >= k_t_target``.

    ``K_t = N g`` (``g`` the coupling per turn, fixed by the geometry) and ``R = rho l_turn N^2 / (f A)``, so the
    figure ``K_t^2 / R = g^2 f A / (rho l_turn)`` [N s/m] depends on the geometry only. With ``r_coil_target`` the
    radial build is solved (Brent) for ``K_t^2 / R = k_t_target^2 / r_coil_target``; then the wire diameter is
    chosen so each section holds ``ceil(N / 2)`` turns. The diameter is continuous: round it to a catalogue size
    (IEC 60317) and rebuild.

    Parameters
    ----------
    spring : MagneticSpring
        The spring [-].
    y0 : float
        Static gap [m]; the winding's joint goes to the magnet's centre ``y0 + h1 / 2``.
    k_t_target : float
        Wanted transduction coefficient at ``y0`` [N/A].
    r_coil_target : float, optional
        Wanted coil resistance [ohm] at ``temperature``; needed when ``radial_build`` is not given.
    radial_build : float, optional
        Radial depth of the winding [m] (instead of ``r_coil_target``).
    inner_radius : float, optional
        Inner radius [m] (default: magnet radius + 5 mm for the guide tube and clearance).
    length : float, optional
        Axial length [m] (default ``2 h1``: each half is as long as the magnet, so a face stays inside its half
        over ``+-h1/2`` of stroke).
    fill_factor : float, optional
        Copper fill [-].
    temperature : float, optional
        Winding temperature [C] for the resistance.

    Returns
    -------
    Winding
    """
    kt = check_positive("k_t_target", k_t_target, "[N/A]")
    y = check_real("y0", y0, "[m]")
    h = float(spring.thickness)
    ri = float(spring.radius) + 0.005 if inner_radius is None else check_positive("inner_radius", inner_radius, "[m]")
    ln = 2.0 * h if length is None else check_positive("length", length, "[m]")
    trial_d = 2e-4

    def trial(build: float) -> Winding:
        return Winding(inner_radius=ri, outer_radius=ri + build, length=ln, centre=y + 0.5 * h,
                       wire_diameter=trial_d, fill_factor=fill_factor, temperature=temperature)

    if radial_build is None:
        if r_coil_target is None:
            raise InputError("design_winding_for needs radial_build [m] or r_coil_target [ohm]")
        want = kt * kt / check_positive("r_coil_target", r_coil_target, "[ohm]")

        def figure(build: float) -> float:
            w = trial(build)
            return float(w.coupling(spring, y)) ** 2 / w.resistance

        top = 2.0 * float(spring.radius)
        if figure(top) < want:
            raise InputError(
                f"no radial build up to {top:g} m reaches K_t^2/R = {want:.4g} N s/m (largest {figure(top):.4g}); "
                f"lengthen the winding, allow more resistance or less K_t"
            )
        radial_build = float(optimize.brentq(lambda b: figure(b) - want, 1e-3, top, xtol=1e-6))
    w = trial(check_positive("radial_build", radial_build, "[m]"))
    per_turn = float(w.coupling(spring, y)) / w.turns
    per_section = math.ceil(kt / per_turn / 2.0)
    d = math.sqrt(4.0 * fill_factor * w.section_area / (per_section * np.pi)) * (1.0 - 1e-9)
    return replace(w, wire_diameter=d)
