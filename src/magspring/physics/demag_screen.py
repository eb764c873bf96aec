"""Fast demagnetisation screen for whole populations of three-magnet springs: the reverse field on the axis.

The design search (:mod:`magspring.studies.design`) needs the demagnetisation margin of every candidate of a
generation at a few gaps. The full check (:func:`magspring.physics.demag.demagnetisation`) samples the whole
cross-section of each magnet (~2,000 field points per magnet and gap, ~0.02 s per gap); this screen evaluates the
same field (the same charge model: :func:`magspring.physics.cylinder_field.cylinder_b_field`, Derby & Olbert 2010,
whose on-axis limit is elementary, :func:`_axis_bz`) only on the axis, for every spring and gap at once, at both
faces of each magnet, where the reverse field of these stacks peaks (the face centre: the magnet's own
demagnetising field is largest at the face centre of a disc-like cylinder, and the facing magnet's field along the
axis adds to it there). Per magnet ``k`` at its face centres

``H_rev = -sign(M_k) [sum_j B_z,j(0, z) / mu0 - M_k]``  [A/m],  ``margin = 1 - H_rev,max / H_cj(T)``  [-],

exactly the expression of :mod:`magspring.physics.demag` restricted to ``r = 0`` (the test checks the two agree
there to 1e-9). The design search confirms its chosen design with the full-face check and reports any point of the
face that is worse than the axis.

Geometry (DESIGN.md section 3; fixed magnets equal to the moving one, as in the design search): bottom magnet
``-h <= z <= 0`` (+z), moving magnet ``y <= z <= y + h`` (-z), top magnet ``L + h <= z <= L + 2h`` (+z).
"""

from __future__ import annotations

import numpy as np

from magspring.constants import MU_0
from magspring.errors import InputError

__all__ = ["axis_reverse_field"]


def axis_reverse_field(radius, thickness, travel, gaps, *, remanence, mu0: float = MU_0) -> np.ndarray:
    """Largest reverse field [A/m] on the axis (at the face centres) of each magnet, for many springs and gaps.

    Parameters
    ----------
    radius, thickness, travel : array_like
        Magnet radius R [m], thickness h [m] and travel L [m] of ``N`` springs (1-D, equal length; the three
        magnets equal).
    gaps : array_like
        Gaps y [m] to the bottom magnet, shape ``(N, G)`` (``nan`` entries are skipped and give ``nan``); each
        finite one in ``[0, L]``.
    remanence : float or array_like
        Remanence of the three magnets at the temperature of the check [T], scalar or shape ``(N,)``
        (``M = B_r / mu0``).
    mu0 : float, optional
        Permeability of free space [H/m].

    Returns
    -------
    numpy.ndarray
        ``H_rev`` [A/m], shape ``(N, G, 3)`` (bottom, moving, top magnet, as
        :data:`magspring.physics.demag.MAGNET_NAMES`): the larger of the two face centres of each magnet.
    """
    R = np.atleast_1d(np.asarray(radius, dtype=float)).ravel()
    h = np.atleast_1d(np.asarray(thickness, dtype=float)).ravel()
    L = np.atleast_1d(np.asarray(travel, dtype=float)).ravel()
    n = R.size
    if h.size != n or L.size != n:
        raise InputError(f"radius, thickness and travel must have the same length, got {R.size}, {h.size}, {L.size}")
    if not (np.all(R > 0) and np.all(h > 0) and np.all(L > 0)):
        raise InputError("radius, thickness and travel must be > 0 [m]")
    Y = np.asarray(gaps, dtype=float)
    Y = Y.reshape(n, -1)
    br = np.broadcast_to(np.asarray(remanence, dtype=float), (n,))
    if not np.all(np.isfinite(br)) or np.any(br <= 0):
        raise InputError("remanence must be finite and > 0 [T]")
    ok = np.isfinite(Y)
    if np.any(ok & ((Y < 0) | (Y > L[:, None] * (1 + 1e-12)))):
        raise InputError("every gap must lie in [0, L] [m]")
    m = (br / mu0)[:, None, None, None]
    hi, Li = h[:, None, None, None], L[:, None, None, None]
    y = np.where(ok, Y, 0.5 * L[:, None])[:, :, None, None]  # a skipped gap is computed at mid-travel, then masked
    # face centres: (spring, gap, magnet, face) -> z in the frame
    z = np.empty((n, Y.shape[1], 3, 2))
    z[:, :, 0, 0], z[:, :, 0, 1] = -h[:, None], 0.0
    z[:, :, 1, :] = y[:, :, 0, :] + np.array([0.0, 1.0]) * h[:, None, None]
    z[:, :, 2, 0], z[:, :, 2, 1] = (L + h)[:, None], (L + 2.0 * h)[:, None]
    Rr = R[:, None, None, None]
    bz = _axis_bz(z, Rr, hi, m, -hi, mu0) + _axis_bz(z, Rr, hi, m, Li + hi, mu0) + _axis_bz(z, Rr, hi, -m, y, mu0)
    mk = m * np.array([1.0, -1.0, 1.0])[None, None, :, None]
    h_rev = (-(bz / mu0 - mk) * np.sign(mk)).max(axis=3)
    return np.where(ok[:, :, None], h_rev, np.nan)


def _axis_bz(z, radius, thickness, magnetisation, z0, mu0):
    """Axial flux density [T] on the axis of a uniformly axially magnetised cylinder, in closed form.

    ``B_z(0, z) = (mu0 M / 2) [(z - z0) / sqrt((z - z0)^2 + R^2) - (z - z0 - h) / sqrt((z - z0 - h)^2 + R^2)]``:
    the field of the two charged faces (surface charge ``+-M``) on their axis (Furlani, *Permanent Magnet and
    Electromechanical Devices*, 2001, section 4.3; the ``r -> 0`` limit of Derby & Olbert 2010, Eq. 4, which
    :func:`magspring.physics.cylinder_field.cylinder_b_field` evaluates: the tests hold the two equal to 1e-9).
    Inside and outside alike (B is continuous along the axis).

    Parameters
    ----------
    z : ndarray
        Axial positions [m].
    radius, thickness : ndarray
        R [m] and h [m], broadcasting with ``z``.
    magnetisation : ndarray
        M [A/m] along +z.
    z0 : ndarray
        Bottom face position [m].
    mu0 : float
        Permeability of free space [H/m].
    """
    a = z - z0
    b = a - thickness
    r2 = radius * radius
    return 0.5 * mu0 * magnetisation * (a / np.sqrt(a * a + r2) - b / np.sqrt(b * b + r2))
