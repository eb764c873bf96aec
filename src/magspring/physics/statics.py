"""Statics of whole grids of three-magnet springs at once: largest load, static gap, tangent stiffness, f_n.

The vectorised counterpart of :class:`magspring.physics.spring.MagneticSpring` for equal magnets under the exact
force law, for design searches over thousands of geometries (:mod:`magspring.studies.design`).
"""

from __future__ import annotations

import numpy as np

from magspring._validate import check_positive
from magspring.constants import MU_0, NDFEB_DENSITY, G
from magspring.errors import InputError
from magspring.physics.magnets import charge_model_force

__all__ = ["spring_statics"]


def _pair(g: np.ndarray, a: np.ndarray, h: np.ndarray, br, derivative: bool = False) -> np.ndarray:
    """Exact pair force [N] (or dF/dg [N/m]) of two equal coaxial magnets of radius a [m], thickness h [m] at gap
    g [m], remanence br [T] (a float, or an array like g)."""
    return charge_model_force(g, a, h, 1.0, derivative=derivative) * (br * br / MU_0)


def _both(y: np.ndarray, L: np.ndarray, a: np.ndarray, h: np.ndarray, br, derivative: bool = False):
    """``(F(y), F(L - y))`` [N] (or their derivatives [N/m]) in one call of the force law [-]."""
    n = y.size
    two = lambda v: np.concatenate((v, v)) if np.ndim(v) else v  # noqa: E731
    f = _pair(np.concatenate((y, L - y)), two(a), two(h), two(br), derivative)
    return f[:n], f[n:]


def spring_statics(mass: float, radius, thickness, travel, *, remanence: float = 1.45,
                   g: float = G) -> dict[str, np.ndarray]:
    """Statics of three-magnet springs (fixed magnets equal to the moving one, exact force law), vectorised.

    The same numbers as :class:`magspring.physics.spring.MagneticSpring` (``max_load``, ``equilibrium``,
    ``stiffness``, ``natural_frequency``; tested to 1e-9), for a whole grid of geometries at once: safeguarded
    Newton on ``F_pair(y) - F_pair(L - y) = m g`` with the exact pair force.

    Parameters
    ----------
    mass : float
        Supported (sprung) mass, moving magnet included [kg].
    radius, thickness, travel : array_like
        Magnet radius R [m], magnet thickness h [m] and travel L [m] (broadcast together).
    remanence : float or array_like, optional
        Remanence B_r of the three magnets [T] (an array broadcasts with the geometry: several grades at once).
    g : float, optional
        Gravitational acceleration [m/s^2].

    Returns
    -------
    dict of numpy.ndarray
        ``max_load_N`` (the net force at bottom contact), ``static_gap_m`` (y0; NaN where the spring cannot carry
        the mass), ``stiffness_N_per_m`` (tangent, at y0), ``natural_frequency_Hz``, ``magnet_volume_m3`` and
        ``magnet_mass_kg`` (three magnets, 7500 kg/m^3), ``moving_magnet_mass_kg``; all of the broadcast shape.
    """
    m = check_positive("mass", mass, "[kg]")
    if np.ndim(remanence) == 0:
        br = check_positive("remanence", remanence, "[T]")
    else:  # one remanence per geometry (several grades in one call)
        br = np.asarray(remanence, dtype=float)
        if not np.all(np.isfinite(br)) or np.any(br <= 0):
            raise InputError("remanence must be finite and > 0 [T] everywhere")
    gv = check_positive("g", g, "[m/s^2]")
    arrs = []
    for name, v in (("radius", radius), ("thickness", thickness), ("travel", travel)):
        a = np.asarray(v, dtype=float)
        if not np.all(np.isfinite(a)) or np.any(a <= 0):
            raise InputError(f"{name} must be finite and > 0 [m] everywhere")
        arrs.append(a)
    if np.ndim(br):
        arrs.append(br)
        R, h, L, br = np.broadcast_arrays(*arrs)
        br = br.ravel().copy()
    else:
        R, h, L = np.broadcast_arrays(*arrs)
    shape = R.shape
    R, h, L = R.ravel().copy(), h.ravel().copy(), L.ravel().copy()
    w = m * gv
    f0, fl = _both(np.zeros_like(R), L, R, h, br)
    fmax = f0 - fl
    y0 = np.full(R.size, np.nan)
    k = np.full(R.size, np.nan)
    idx = np.flatnonzero(fmax > w)
    if idx.size:
        a, hh, LL = R[idx], h[idx], L[idx]
        bb = br[idx] if np.ndim(br) else br
        lo, hi = np.zeros(idx.size), LL.copy()
        yy = 0.5 * LL
        act = np.arange(idx.size)
        for _ in range(200):
            ya, aa, ha, La = yy[act], a[act], hh[act], LL[act]
            ba = bb[act] if np.ndim(bb) else bb
            f1, f2 = _both(ya, La, aa, ha, ba)
            d1, d2 = _both(ya, La, aa, ha, ba, True)
            r = f1 - f2 - w
            dr = d1 + d2
            pos = r > 0.0  # the net force falls with y (equal radii): the root is above ya
            lo[act] = np.where(pos, ya, lo[act])
            hi[act] = np.where(pos, hi[act], ya)
            with np.errstate(divide="ignore", invalid="ignore"):
                yn = ya - r / dr
            bad = ~np.isfinite(yn) | (yn <= lo[act]) | (yn >= hi[act])
            yn = np.where(bad, 0.5 * (lo[act] + hi[act]), yn)
            yn = np.where(r == 0.0, ya, yn)  # an exact root: keep it (the bracket test above rejects yn == ya)
            done = (np.abs(yn - ya) <= 1e-13 * La) | (r == 0.0)
            yy[act] = yn
            act = act[~done]
            if act.size == 0:
                break
        y0[idx] = yy
        d1, d2 = _both(yy, LL, a, hh, bb, True)
        k[idx] = -(d1 + d2)
    vol = 3.0 * np.pi * R * R * h
    out = {
        "max_load_N": fmax,
        "static_gap_m": y0,
        "stiffness_N_per_m": k,
        "natural_frequency_Hz": np.sqrt(k / m) / (2.0 * np.pi),
        "magnet_volume_m3": vol,
        "magnet_mass_kg": vol * NDFEB_DENSITY,
        "moving_magnet_mass_kg": vol / 3.0 * NDFEB_DENSITY,
    }
    return {key: v.reshape(shape) for key, v in out.items()}
