"""Lateral and tilt stiffness of the levitated magnet and the guide's side load (physics/guide.py).

Independent references: the Hankel integral by oscillatory quadrature (mpmath), the axial stiffness of the spring
(Earnshaw: a different formula, the derivative of the elliptic form of G), magpylib-force on a displaced and on a
tilted magnet, and a volume integral of the dipole-picture torque ``M x B + r x (M.grad) B`` with magpylib's field.
"""

import numpy as np
import pytest

from magspring.constants import MU_0
from magspring.errors import InputError
from magspring.physics.guide import (
    DEFAULT_GUIDE,
    Guide,
    disk_lateral_integral,
    lateral_stiffness,
    tilt_stiffness,
    tilt_torque,
)
from magspring.physics.spring import MagneticSpring

# a small bench stack for the magpylib comparisons
A, H, L, BR = 0.01, 0.01, 0.04, 1.3
SMALL = MagneticSpring(radius=A, thickness=H, travel=L, remanence=BR)


@pytest.mark.parametrize(("a", "b", "z"), [(1.0, 1.0, 0.05), (1.0, 0.7, 0.3), (1.0, 1.0, 2.0), (1.0, 1.0, 2.9),
                                           (1.0, 0.5, 5.0), (0.3, 1.0, 0.05)])
def test_hankel_integral_against_quadrature(a, b, z):
    mp = pytest.importorskip("mpmath")
    ref = mp.quadosc(lambda t: mp.besselj(1, a * t) * mp.besselj(1, b * t) * mp.exp(-z * t), [0, mp.inf],
                     omega=0.5 * (a + b))
    assert float(disk_lateral_integral(z, a, b)) == pytest.approx(float(ref), rel=1e-11)


def test_hankel_integral_far_field_and_branch_join():
    a = 0.05
    z = np.array([40.0, 200.0]) * a
    assert disk_lateral_integral(z, a) == pytest.approx(a * a / (2.0 * z**3), rel=3 * (a / z[0]) ** 2)
    # the elliptic form (chi <= 3) and the hypergeometric series (chi > 3) meet smoothly at chi = 3 (z = 2a)
    zz = 2.0 * a * np.array([1.0 - 1e-9, 1.0 + 1e-9])
    v = disk_lateral_integral(zz, a)
    assert v[0] == pytest.approx(v[1], rel=1e-8)


@pytest.mark.parametrize("kw", [
    dict(radius=0.12, thickness=0.12, travel=0.5, remanence=1.45),
    dict(radius=0.01, thickness=0.006, travel=0.03, remanence=1.2),
    dict(radius=0.02, thickness=0.01, travel=0.05, fixed_radius=0.03, fixed_thickness=0.02, fixed_remanence=1.1),
    dict(radius=0.03, thickness=0.02, travel=0.06, fixed_radius=0.015),
])
def test_earnshaw_lateral_is_minus_half_axial(kw):
    """Rigid magnetisation: k_lat = -k_axial / 2 at every gap (end stops excluded), to 1 %."""
    s = MagneticSpring(**kw)
    y = s.travel * np.concatenate(([1e-4, 1e-3], np.linspace(0.01, 0.99, 41), [0.999, 0.9999]))
    k_lat = lateral_stiffness(s, y)
    k_ax = s.stiffness(y)
    np.testing.assert_allclose(k_lat, -0.5 * k_ax, rtol=1e-2)
    # in fact far better: the two routes are different closed forms of one integral
    np.testing.assert_allclose(k_lat, -0.5 * k_ax, rtol=1e-9, atol=1e-9 * np.max(np.abs(k_ax)))


def test_lateral_stiffness_negative_and_vectorised():
    y = np.array([[0.01, 0.02], [0.03, 0.035]])
    k = lateral_stiffness(SMALL, y)
    assert k.shape == y.shape
    assert np.all(k < 0.0)
    assert float(lateral_stiffness(SMALL, 0.02)) == pytest.approx(k[0, 1], rel=1e-14)


@pytest.mark.parametrize("y", [0.0, L, -0.01, 0.05])
def test_stiffness_refuses_the_end_stops(y):
    with pytest.raises(InputError, match="strictly inside"):
        lateral_stiffness(SMALL, y)
    with pytest.raises(InputError, match="strictly inside"):
        tilt_stiffness(SMALL, y)


def _magpylib_ft(y, *, d=0.0, theta=0.0, mesh=16000):
    magpy = pytest.importorskip("magpylib")
    mpf = pytest.importorskip("magpylib_force")
    from scipy.spatial.transform import Rotation

    j = magpy.mu_0 * BR / MU_0  # the same magnetisation M = B_r / MU_0 in magpylib's mu0
    src = [magpy.magnet.Cylinder(polarization=(0, 0, j), dimension=(2 * A, H), position=(0, 0, -H / 2)),
           magpy.magnet.Cylinder(polarization=(0, 0, j), dimension=(2 * A, H), position=(0, 0, L + H + H / 2))]
    c = np.array([d, 0.0, y + H / 2])
    moving = magpy.magnet.Cylinder(polarization=(0, 0, -j), dimension=(2 * A, H), position=c,
                                   orientation=Rotation.from_rotvec((theta, 0.0, 0.0)))
    moving.meshing = mesh
    return mpf.getFT(src, moving, anchor=c, eps=1e-5 * A)


@pytest.mark.parametrize("y", [0.01, 0.02])
def test_lateral_stiffness_against_magpylib_force(y):
    d = 1e-4
    fp, fm = _magpylib_ft(y, d=d), _magpylib_ft(y, d=-d)
    k_mp = -(fp[0, 0] - fm[0, 0]) / (2 * d)
    assert k_mp < 0.0
    assert float(lateral_stiffness(SMALL, y)) == pytest.approx(k_mp, rel=1e-2)


def test_tilt_stiffness_against_magpylib_force_mid_travel():
    """At mid-travel the magnet is tilt-unstable (moment against the field): k_tilt < 0, to a few %."""
    y, th = 0.02, 1e-3
    tp, tm = _magpylib_ft(y, theta=th), _magpylib_ft(y, theta=-th)
    k_mp = -(tp[1, 0] - tm[1, 0]) / (2 * th)
    k = float(tilt_stiffness(SMALL, y))
    assert k < 0.0 and k_mp < 0.0
    assert k == pytest.approx(k_mp, rel=0.04)


def test_tilt_sign_near_a_fixed_magnet_against_magpylib_force():
    """Close to a fixed magnet the face pressure rights the magnet: k_tilt > 0, as magpylib-force also finds."""
    y, th = 0.004, 1e-3
    tp, tm = _magpylib_ft(y, theta=th), _magpylib_ft(y, theta=-th)
    k_mp = -(tp[1, 0] - tm[1, 0]) / (2 * th)
    k = float(tilt_stiffness(SMALL, y))
    assert k > 0.0 and k_mp > 0.0
    # magpylib-force's point-dipole mesh converges slowly here (its torque still moves by ~1 % per 4x cells); the
    # volume-integral test below is the accurate check of this value
    assert k == pytest.approx(k_mp, rel=0.15)


def _dipole_picture_torque(y, theta, n=24, n_psi=48):
    """tau_x = Int [M x B + (r - c) x (M . grad) B] dV over the tilted moving magnet, B from magpylib (closed form)."""
    magpy = pytest.importorskip("magpylib")
    j = magpy.mu_0 * BR / MU_0
    src = [magpy.magnet.Cylinder(polarization=(0, 0, j), dimension=(2 * A, H), position=(0, 0, -H / 2)),
           magpy.magnet.Cylinder(polarization=(0, 0, j), dimension=(2 * A, H), position=(0, 0, L + H + H / 2))]
    x, w = np.polynomial.legendre.leggauss(n)
    rho, wr = 0.5 * A * (x + 1.0), 0.5 * A * w * 0.5 * A * (x + 1.0)
    zeta, wz = 0.5 * H * x, 0.5 * H * w
    psi = 2 * np.pi * (np.arange(n_psi) + 0.5) / n_psi
    P, Z, S = np.meshgrid(rho, zeta, psi, indexing="ij")
    W = (wr[:, None, None] * wz[None, :, None]) * (2 * np.pi / n_psi)
    body = np.stack([P * np.cos(S), P * np.sin(S), Z], axis=-1).reshape(-1, 3)
    ct, st = np.cos(theta), np.sin(theta)
    rot = np.array([[1, 0, 0], [0, ct, -st], [0, st, ct]])
    rel = body @ rot.T
    c = np.array([0.0, 0.0, y + H / 2])
    axis = rot @ np.array([0.0, 0.0, 1.0])
    m_vec = -(BR / MU_0) * axis  # moving magnet magnetised along -its axis
    eps = 1e-7
    b = magpy.getB(src, c + rel, sumup=True)
    grad = (magpy.getB(src, c + rel + eps * axis, sumup=True) - magpy.getB(src, c + rel - eps * axis, sumup=True))
    mgradb = -(BR / MU_0) * grad / (2 * eps)
    dens = np.cross(m_vec, b) + np.cross(rel, mgradb)
    return float(np.sum(dens[:, 0] * np.broadcast_to(W, P.shape).ravel()))


@pytest.mark.parametrize("y", [0.004, 0.01, 0.02])
def test_tilt_torque_against_dipole_volume_integral(y):
    """Charge picture (face integral, our field) against the Amperian/dipole picture (volume, magpylib's field)."""
    th = 0.02
    assert tilt_torque(SMALL, y, th) == pytest.approx(_dipole_picture_torque(y, th), rel=1e-7)


def test_tilt_stiffness_angle_independent():
    k1 = tilt_stiffness(SMALL, 0.02, theta=1e-5)
    k2 = tilt_stiffness(SMALL, 0.02, theta=1e-3)
    assert k1 == pytest.approx(k2, rel=1e-5)


def test_tilt_refuses_a_tilt_into_the_fixed_magnet():
    with pytest.raises(InputError, match="rim"):
        tilt_torque(SMALL, 0.001, 0.2)


def test_guide_side_load_and_friction():
    g = Guide(clearance=50e-6, span=0.1, mu_kinetic=0.1, mu_static=0.12, cornering_load=3.0, source="test")
    y = np.array([0.005, 0.02, 0.03])
    k_lat, k_tilt = lateral_stiffness(SMALL, y), tilt_stiffness(SMALL, y)
    expect = np.abs(k_lat) * 50e-6 + 2.0 * np.maximum(-k_tilt, 0.0) * (2 * 50e-6 / 0.1) / 0.1 + 3.0
    np.testing.assert_allclose(g.side_load(SMALL, y), expect, rtol=1e-12)
    np.testing.assert_allclose(g.friction_force(SMALL, y), 0.1 * expect, rtol=1e-12)
    assert g.max_tilt == pytest.approx(1e-3)
    assert g.stiction_ratio == pytest.approx(1.2)
    # no friction: no force (today's model)
    g0 = Guide(clearance=50e-6, span=0.1, mu_kinetic=0.0, mu_static=0.0)
    assert np.all(g0.friction_force(SMALL, y) == 0.0)


@pytest.mark.parametrize(("kw", "match"), [
    (dict(v_reg=2e-3), "v_reg"),
    (dict(mu_static=0.05), "mu_static"),
    (dict(clearance=-1e-5), "clearance"),
    (dict(span=0.0), "span"),
    (dict(clearance=0.06), "much smaller"),
    (dict(cornering_load=-1.0), "cornering_load"),
])
def test_guide_refuses_bad_input(kw, match):
    base = dict(clearance=50e-6, span=0.1, mu_kinetic=0.1, mu_static=0.1)
    with pytest.raises(InputError, match=match):
        Guide(**{**base, **kw})


def test_default_guide_is_sourced():
    assert DEFAULT_GUIDE.v_reg <= 1e-3
    assert "ISO 286" in DEFAULT_GUIDE.source and "GGB" in DEFAULT_GUIDE.source
    assert 0.02 <= DEFAULT_GUIDE.mu_kinetic <= 0.25
