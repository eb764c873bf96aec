"""Eddy-current damping of the moving magnet by a declared conductive tube (guide tube, coil former).

Quasi-static ring model: cut the tube wall into thin coaxial rings (radius ``rho`` [m], cross-section ``dA`` [m^2]).
When the magnet moves at ``v`` the EMF round a ring is ``v dPhi/dy`` (:func:`magspring.physics.winding.
loop_flux_gradient`, the same flux function the coil uses), the ring's resistance is ``2 pi rho / (sigma dA)``, so it
dissipates ``v^2 sigma dA (dPhi/dy)^2 / (2 pi rho)`` and the tube acts as a viscous damper

``c_eddy(y) = sigma Int_wall (dPhi/dy)^2 / (2 pi rho) dA`` [N s/m]  (= ``sigma Int 2 pi rho B_r^2 dA``),

with ``B_r`` the radial field of the moving magnet at the ring (``dPhi/dy = 2 pi rho B_r``, Gauss's law on the
ring's disc). The fixed magnets do not move relative to the tube (both sit on the housing), so they induce nothing.

What "quasi-static" leaves out: (i) the tube's own field (its self- and mutual inductance): the induced currents
are taken as ``EMF / R``, valid while the magnetic Reynolds number ``mu0 sigma t v << 1``
(:meth:`ConductiveTube.reynolds_velocity` gives the speed where it is 1, ~16 m/s for 2 mm of aluminium, far above a
suspension's 1-2 m/s); (ii) the skin effect: valid while the skin depth ``sqrt(2 / (omega mu0 sigma))`` exceeds the
wall thickness, i.e. below ``f = 1 / (pi mu0 sigma t^2)`` (:attr:`ConductiveTube.skin_frequency`, ~2.5 kHz for 2 mm
of aluminium; the field a ring sees changes at ~``v / h1``, tens of Hz). Both make the true damping smaller.

References
----------
* W. R. Smythe, *Static and Dynamic Electricity*, 3rd ed. (1968) sec. 11.04 (induced currents in thin conductors).
* B. Ebrahimi, M. B. Khamesee, M. F. Golnaraghi, "Eddy current damper feasibility in automobile suspension",
  Smart Mater. Struct. 18 (2009) 015017 (the ring model for a magnet in a conductive tube).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from magspring._validate import as_finite_array, check_positive, check_real
from magspring.constants import MU_0
from magspring.errors import InputError
from magspring.physics.winding import COPPER_RESISTIVITY, _axial_nodes, _moving_magnet, _pieces, loop_flux_gradient

__all__ = ["ALUMINIUM_6061_T6_RESISTIVITY", "COPPER_RESISTIVITY", "ConductiveTube"]

ALUMINIUM_6061_T6_RESISTIVITY: float = 3.99e-8
"""Electrical resistivity of aluminium alloy 6061-T6 at 20 C [ohm m] (43 % IACS; ASM Handbook vol. 2,
*Properties and Selection: Nonferrous Alloys* (1990), 6061 data sheet: 3.99 micro-ohm cm)."""


@dataclass(frozen=True, kw_only=True)
class ConductiveTube:
    """A thin-walled conductive tube coaxial with the moving magnet, fixed to the housing.

    Parameters
    ----------
    inner_radius : float
        Inner radius of the wall [m] (must clear the moving magnet).
    thickness : float
        Wall thickness [m].
    bottom, top : float
        Axial extent of the tube in the spring's frame [m] (DESIGN.md sec. 3; the moving magnet occupies
        ``[y, y + h1]``).
    resistivity : float, optional
        Electrical resistivity [ohm m] (default :data:`ALUMINIUM_6061_T6_RESISTIVITY`; copper
        :data:`COPPER_RESISTIVITY`, IEC 60028).
    """

    inner_radius: float
    thickness: float
    bottom: float
    top: float
    resistivity: float = ALUMINIUM_6061_T6_RESISTIVITY

    def __post_init__(self) -> None:
        check_positive("inner_radius", self.inner_radius, "[m]")
        check_positive("thickness", self.thickness, "[m]")
        lo = check_real("bottom", self.bottom, "[m]")
        hi = check_real("top", self.top, "[m]")
        if hi <= lo:
            raise InputError(f"the tube's top {hi!r} m must be above its bottom {lo!r} m; give top > bottom")
        check_positive("resistivity", self.resistivity, "[ohm m]")

    @property
    def conductivity(self) -> float:
        """Electrical conductivity ``1 / resistivity`` [S/m]."""
        return 1.0 / float(self.resistivity)

    @property
    def skin_frequency(self) -> float:
        """Frequency at which the skin depth equals the wall thickness, ``1 / (pi mu0 sigma t^2)`` [Hz]."""
        return float(self.resistivity / (np.pi * MU_0 * self.thickness**2))

    def reynolds_velocity(self) -> float:
        """Speed at which the wall's magnetic Reynolds number ``mu0 sigma t v`` is 1 [m/s].

        Well below it the tube's own field is negligible (the quasi-static model holds).
        """
        return float(self.resistivity / (MU_0 * self.thickness))

    def damping(self, spring, y, *, nodes: int = 24) -> np.ndarray:
        """Eddy damping coefficient ``c_eddy(y)`` [N s/m] (module docstring), quasi-static.

        Gauss-Legendre over the wall: radially clustered at both surfaces, axially split at the magnet's two face
        planes (where ``B_r`` peaks), ``nodes`` per piece.

        Parameters
        ----------
        spring : MagneticSpring
            The spring whose moving magnet (radius, thickness, remanence) moves in the tube [-].
        y : array_like
            Gap to the bottom magnet [m].
        nodes : int, optional
            Quadrature nodes per piece [-].

        Returns
        -------
        numpy.ndarray
            ``c_eddy`` [N s/m] (shape of ``y``), >= 0; the force on the magnet is ``-c_eddy v``.
        """
        yy = as_finite_array("y", y, "[m]")
        flat = yy.ravel()
        ri = float(self.inner_radius)
        a, h, m = _moving_magnet(spring, "tube", ri)
        rho, wr = _pieces(np.array([ri, ri + float(self.thickness)]), nodes)
        lo, hi = float(self.bottom), float(self.top)
        z, wz = _axial_nodes(lo, hi, flat, h, nodes)
        g = loop_flux_gradient(rho[None, :, None], z[:, None, :], radius=a, bottom=flat[:, None, None],
                               top=flat[:, None, None] + h, magnetisation=m, mu0=float(spring.mu0))
        dens = g * g / (2.0 * np.pi * rho[None, :, None])
        return (self.conductivity * np.einsum("j,ik,ijk->i", wr, wz, dens)).reshape(yy.shape)
