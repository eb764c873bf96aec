"""Field of a uniformly axially magnetised cylinder (physics/cylinder_field.py) against independent references.

On the axis: the elementary closed form of the field of two charged disks. Off the axis: magpylib (Caciagli et al.
2018, an independent implementation) to 1e-6 relative. magpylib uses mu0 = 1.25663706127e-6 (CODATA 2022), we use
CODATA 2018 (6.8e-10 apart): the comparison passes the polarisation with magpylib's own mu0 so that both describe the
same magnetisation M.
"""

import numpy as np
import pytest
from scipy import special

from magspring.constants import MU_0
from magspring.errors import InputError
from magspring.physics.cylinder_field import bulirsch_cel, cylinder_b_field, cylinder_field

R, H, M, Z0 = 0.02, 0.015, 1.1e6, -0.004


def axis_hz(z, radius, thickness, m, z0):
    """On-axis H_z of the two charged faces, + the -M inside (H = B/mu0 - M)."""
    u, w = z - z0, z - z0 - thickness
    hz = 0.5 * m * (u / np.hypot(u, radius) - w / np.hypot(w, radius))
    inside = (z >= z0) & (z <= z0 + thickness)
    return hz - np.where(inside, m, 0.0)


def test_cel_special_cases():
    kc = np.array([0.05, 0.3, 0.7, 1.0, 2.5])
    assert bulirsch_cel(kc, 1.0, 1.0, 1.0) == pytest.approx(special.ellipk(1.0 - kc**2), rel=1e-14)
    # C(kc, 1, 1, kc^2) = E(k)
    assert bulirsch_cel(kc, 1.0, 1.0, kc**2) == pytest.approx(special.ellipe(1.0 - kc**2), rel=1e-14)
    # C(kc, p, 1, 1) = Pi(n = 1 - p, k): complete third kind, against numerical quadrature
    t = np.linspace(0.0, 0.5 * np.pi, 200001)
    for kcv, p in ((0.3, 0.2), (0.8, 3.0), (0.5, 1e-3)):
        f = 1.0 / ((np.cos(t) ** 2 + p * np.sin(t) ** 2) * np.sqrt(np.cos(t) ** 2 + kcv**2 * np.sin(t) ** 2))
        ref = np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(t))
        assert float(bulirsch_cel(kcv, p, 1.0, 1.0)) == pytest.approx(ref, rel=1e-8)
    # p <= 0 branch (Cauchy principal value): C(kc, 0, 1, 0) = K(k) too
    assert float(bulirsch_cel(0.4, 0.0, 1.0, 0.0)) == pytest.approx(special.ellipk(1 - 0.16), rel=1e-13)


def test_on_axis_closed_form_inside_and_outside():
    z = np.linspace(Z0 - 3 * H, Z0 + 4 * H, 701)
    hr, hz = cylinder_field(0.0, z, radius=R, thickness=H, magnetisation=M, z0=Z0)
    ref = axis_hz(z, R, H, M, Z0)
    assert np.all(hr == 0.0)
    assert np.max(np.abs(hz - ref)) <= 1e-9 * M
    assert hz[(z > Z0) & (z < Z0 + H)].max() < 0.0  # inside: demagnetising, against M
    # B = mu0 (H + M) inside, mu0 H outside
    _, bz = cylinder_b_field(0.0, z, radius=R, thickness=H, magnetisation=M, z0=Z0)
    inside = (z >= Z0) & (z <= Z0 + H)
    assert bz == pytest.approx(MU_0 * (hz + np.where(inside, M, 0.0)), rel=1e-12, abs=1e-12)
    # centre of the magnet: H = -M h / sqrt(h^2 + 4 R^2) ... written from the two faces at +-h/2
    _, hc = cylinder_field(0.0, Z0 + H / 2, radius=R, thickness=H, magnetisation=M, z0=Z0)
    assert float(hc) == pytest.approx(M * (H / np.hypot(H, 2 * R) - 1.0), rel=1e-12)


def test_negative_magnetisation_flips_the_field():
    r, z = np.array([0.005, 0.03]), np.array([0.01, -0.02])
    a = cylinder_field(r, z, radius=R, thickness=H, magnetisation=M, z0=Z0)
    b = cylinder_field(r, z, radius=R, thickness=H, magnetisation=-M, z0=Z0)
    assert np.allclose(a[0], -b[0], rtol=0, atol=1e-12 * M) and np.allclose(a[1], -b[1], rtol=0, atol=1e-12 * M)


def test_off_axis_against_magpylib():
    magpy = pytest.importorskip("magpylib")
    rng = np.random.default_rng(17)
    r = rng.uniform(0.0, 4.0 * R, 3000)
    z = rng.uniform(Z0 - 3 * H, Z0 + 4 * H, 3000)
    # keep clear of the surfaces, where the two codes' conventions for points exactly on a face/wall differ
    on_surface = (np.abs(r - R) < 1e-9) | (np.abs(z - Z0) < 1e-9) | (np.abs(z - Z0 - H) < 1e-9)
    r, z = r[~on_surface], z[~on_surface]
    r = np.concatenate([r, [1e-7, 0.5 * R, 0.999 * R, 1.001 * R, 40 * R]])  # near axis, near the wall, far away
    z = np.concatenate([z, [Z0 + 0.3 * H, Z0 + 0.999 * H, Z0 + 0.5 * H, Z0 + 1.001 * H, 0.0]])
    hr, hz = cylinder_field(r, z, radius=R, thickness=H, magnetisation=M, z0=Z0)
    src = magpy.magnet.Cylinder(polarization=(0, 0, magpy.mu_0 * M), dimension=(2 * R, H),
                                position=(0, 0, Z0 + H / 2))
    ref = src.getH(np.c_[r, np.zeros_like(r), z])
    err = np.hypot(hr - ref[:, 0], hz - ref[:, 2]) / np.hypot(ref[:, 0], ref[:, 2])
    assert err.max() < 1e-6


def test_surfaces_and_rim():
    eps = 1e-10
    zm = Z0 + 0.4 * H
    # side wall: H_z (tangential) continuous; B_z jumps by mu0 M
    _, h_in = cylinder_field(R * (1 - eps), zm, radius=R, thickness=H, magnetisation=M, z0=Z0)
    _, h_on = cylinder_field(R, zm, radius=R, thickness=H, magnetisation=M, z0=Z0)
    _, h_out = cylinder_field(R * (1 + eps), zm, radius=R, thickness=H, magnetisation=M, z0=Z0)
    assert float(h_on) == pytest.approx(float(h_in), rel=1e-7) and float(h_on) == pytest.approx(float(h_out), rel=1e-7)
    _, b_in = cylinder_b_field(R * (1 - eps), zm, radius=R, thickness=H, magnetisation=M, z0=Z0)
    _, b_out = cylinder_b_field(R * (1 + eps), zm, radius=R, thickness=H, magnetisation=M, z0=Z0)
    assert float(b_in - b_out) == pytest.approx(MU_0 * M, rel=1e-6)
    # face: a point on the face is the inside limit of H
    ztop = Z0 + H
    _, hf = cylinder_field(0.5 * R, ztop, radius=R, thickness=H, magnetisation=M, z0=Z0)
    _, hb = cylinder_field(0.5 * R, ztop - eps, radius=R, thickness=H, magnetisation=M, z0=Z0)
    _, ha = cylinder_field(0.5 * R, ztop + eps, radius=R, thickness=H, magnetisation=M, z0=Z0)
    assert float(hf) == pytest.approx(float(hb), rel=1e-6)
    assert float(ha - hb) == pytest.approx(M, rel=1e-6)
    # rim: H_r diverges (nan), H_z finite
    hr_rim, hz_rim = cylinder_field(R, ztop, radius=R, thickness=H, magnetisation=M, z0=Z0)
    assert np.isnan(hr_rim) and np.isfinite(hz_rim)
    hr_near, _ = cylinder_field(R * (1 - 1e-8), ztop, radius=R, thickness=H, magnetisation=M, z0=Z0)
    assert abs(float(hr_near)) > 2.0 * M  # log growth towards the rim


def test_far_field_is_the_dipole():
    # at 50 R on the axis and in the mid-plane: B = mu0 m / (2 pi d^3) and -mu0 m / (4 pi d^3), m = M V
    mom = M * np.pi * R * R * H
    d = 50.0 * R
    _, bz_ax = cylinder_b_field(0.0, Z0 + H / 2 + d, radius=R, thickness=H, magnetisation=M, z0=Z0)
    _, bz_eq = cylinder_b_field(d, Z0 + H / 2, radius=R, thickness=H, magnetisation=M, z0=Z0)
    assert float(bz_ax) == pytest.approx(MU_0 * mom / (2 * np.pi * d**3), rel=2e-3)
    assert float(bz_eq) == pytest.approx(-MU_0 * mom / (4 * np.pi * d**3), rel=2e-3)


def test_bad_input():
    with pytest.raises(InputError, match="r must be >= 0"):
        cylinder_field(-0.001, 0.0, radius=R, thickness=H, magnetisation=M)
    with pytest.raises(InputError, match="radius"):
        cylinder_field(0.0, 0.0, radius=0.0, thickness=H, magnetisation=M)
    with pytest.raises(InputError, match="finite"):
        cylinder_field(np.nan, 0.0, radius=R, thickness=H, magnetisation=M)
