"""The coil derived from the field (physics/winding.py): flux, K_t(y), copper figures, inductance, thermal limits.

Truth used here, written independently of ``physics/winding.py``:
* magpylib (a test dependency; its Cylinder field is the Caciagli et al. 2018 closed form): the flux through a loop
  is the integral of its B_z over the loop's disc (Gauss-Legendre split at the magnet's radius), a coil's flux
  linkage the sum over loops of its cross-section, K_t the central difference of that linkage in the magnet's
  position, and ``sum 2 pi rho B_r`` (the radial field cut by the turns);
* Neumann's double line integral for two coaxial circles (scipy quad), the on-axis field of a cylinder magnet;
* arithmetic by hand for turns, resistance and mass;
* Nagaoka's closed form (current sheet), the tabulated Brooks coil (Grover 1946: L = 0.025491 c N^2 uH, c in cm)
  and Wheeler's 1928 multilayer formula for the inductance.
"""

import itertools
import math

import numpy as np
import pytest
from scipy import integrate
from scipy.special import ellipe, ellipk

from magspring.constants import MU_0
from magspring.errors import InputError
from magspring.physics.spring import MagneticSpring
from magspring.physics.transducer import Coil
from magspring.physics.winding import (
    Winding,
    coaxial_mutual_inductance,
    design_winding_for,
    loop_flux,
    loop_flux_gradient,
)

BR = 1.45
A, H = 0.01, 0.01  # small test magnet: radius, thickness [m]


def magpy_magnet(y, a=A, h=H, br=BR):
    magpy = pytest.importorskip("magpylib")
    # the moving magnet of the frame: occupies [y, y + h], magnetised along -z
    return magpy.magnet.Cylinder(polarization=(0, 0, -br), dimension=(2 * a, h), position=(0, 0, y + h / 2))


def magpy_flux(magnet, rho, z, a=A, n=32):
    """Flux [Wb] through coaxial loops (rho, z) (1-d arrays): Int_0^rho B_z 2 pi r dr, split at r = a."""
    rho, z = np.atleast_1d(rho).astype(float), np.atleast_1d(z).astype(float)
    x, w = np.polynomial.legendre.leggauss(n)
    edges = [np.zeros_like(rho), np.minimum(rho, a), rho]
    total = np.zeros_like(rho)
    for lo, hi in itertools.pairwise(edges):
        r = 0.5 * (hi - lo)[:, None] * (x + 1) + lo[:, None]
        wr = 0.5 * (hi - lo)[:, None] * w
        pts = np.stack([r.ravel(), np.zeros(r.size), np.repeat(z, n)], axis=-1)
        bz = magnet.getB(pts)[:, 2].reshape(r.shape)
        total += np.sum(bz * 2 * np.pi * r * wr, axis=1)
    return total


def spring_of(a=A, h=H):
    return MagneticSpring(radius=a, thickness=h, travel=5 * h, remanence=BR)


# -- the loop-flux function ------------------------------------------------------------------------------------


@pytest.mark.parametrize("r1, r2, d", [(0.01, 0.012, 0.0), (0.01, 0.02, 0.005), (0.03, 0.01, -0.04), (0.01, 0.01, 0.2)])
def test_mutual_inductance_against_neumann(r1, r2, d):
    # Neumann: M = mu0 r1 r2 / 2 Int_0^{2 pi} cos p / sqrt(r1^2 + r2^2 + d^2 - 2 r1 r2 cos p) dp
    ref = integrate.quad(lambda p: math.cos(p) / math.sqrt(r1 * r1 + r2 * r2 + d * d - 2 * r1 * r2 * math.cos(p)),
                         0, math.pi, epsabs=0, epsrel=1e-11, limit=200)[0] * MU_0 * r1 * r2
    assert float(coaxial_mutual_inductance(r1, r2, d)) == pytest.approx(ref, rel=1e-9)


def test_loop_flux_on_axis_matches_closed_form():
    # a small loop: Phi = pi rho^2 B_z(0, z) (1 + O(rho^2/a^2)); B_z on the axis of a magnet in [0, h] (mu0 M = BR),
    # the finite-solenoid formula, which gives B (= mu0 (H + M)) inside as well
    m, rho = BR / MU_0, 1e-5
    for z in (-0.02, 0.0, 0.004, 0.01, 0.013, 0.05):
        bz = 0.5 * BR * (z / math.hypot(z, A) - (z - H) / math.hypot(z - H, A))
        phi = float(loop_flux(rho, z, radius=A, bottom=0.0, top=H, magnetisation=m))
        assert phi == pytest.approx(np.pi * rho * rho * bz, rel=1e-6)


def test_loop_flux_matches_magpylib_loops():
    mag = magpy_magnet(0.0)
    rho = np.array([0.005, 0.0105, 0.012, 0.02, 0.011, 0.03])
    z = np.array([0.005, 0.0, 0.002, -0.01, 0.01, 0.03])
    ours = loop_flux(rho, z, radius=A, bottom=0.0, top=H, magnetisation=-BR / MU_0)
    ref = magpy_flux(mag, rho, z)
    np.testing.assert_allclose(ours, ref, rtol=2e-6)


def test_loop_flux_gradient_is_the_derivative_and_the_cut_radial_field():
    mag = magpy_magnet(0.0)
    rho, z, dy, m = np.array([0.011, 0.015, 0.02]), np.array([0.001, 0.012, -0.004]), 1e-6, -BR / MU_0
    g = loop_flux_gradient(rho, z, radius=A, bottom=0.0, top=H, magnetisation=m)
    fd = (loop_flux(rho, z, radius=A, bottom=dy, top=H + dy, magnetisation=m)
          - loop_flux(rho, z, radius=A, bottom=-dy, top=H - dy, magnetisation=m)) / (2 * dy)
    np.testing.assert_allclose(g, fd, rtol=1e-6)
    br = mag.getB(np.stack([rho, 0 * rho, z], axis=-1))[:, 0]
    np.testing.assert_allclose(g, 2 * np.pi * rho * br, rtol=1e-8)  # Gauss on the disc


# -- the winding: flux linkage and K_t against magpylib ---------------------------------------------------------


def magpy_linkage(w, y, nr=10, nz=14):
    """Flux linkage of Winding ``w`` from magpylib loops on a Gauss grid split at the magnet's faces."""
    x, wt = np.polynomial.legendre.leggauss(nr)
    rho = 0.5 * (w.outer_radius - w.inner_radius) * (x + 1) + w.inner_radius
    wr = 0.5 * (w.outer_radius - w.inner_radius) * wt
    xz, wz = np.polynomial.legendre.leggauss(nz)
    n = w.turns_per_section / w.section_area
    c, half, total = w.centre, w.length / 2, 0.0
    sections = [(c - half, c + half, 1)] if w.sections == 1 else [(c - half, c, 1), (c, c + half, -1)]
    mag = magpy_magnet(y)
    for lo, hi, sense in sections:
        cuts = np.unique(np.clip([lo, y, y + H, hi], lo, hi))
        for a, b in itertools.pairwise(cuts):
            z = 0.5 * (b - a) * (xz + 1) + a
            rr, zz = np.meshgrid(rho, z, indexing="ij")
            phi = magpy_flux(mag, rr.ravel(), zz.ravel()).reshape(rr.shape)
            total += sense * n * np.sum(phi * wr[:, None] * (0.5 * (b - a) * wz)[None, :])
    return total


@pytest.mark.parametrize("sections, centre, y", [(2, 0.025, 0.018), (2, 0.025, 0.027), (1, 0.02, 0.022)])
def test_flux_linkage_and_kt_against_magpylib(sections, centre, y):
    s = spring_of()
    w = Winding(inner_radius=0.012, outer_radius=0.02, length=0.02, centre=centre, sections=sections,
                wire_diameter=3e-4, fill_factor=0.6)
    dy = 2e-5
    lam_ref = magpy_linkage(w, y)
    kt_ref = (magpy_linkage(w, y + dy) - magpy_linkage(w, y - dy)) / (2 * dy)
    assert float(w.flux_linkage(s, y)) == pytest.approx(lam_ref, rel=1e-4)
    assert float(w.coupling(s, y)) == pytest.approx(kt_ref, rel=0.01)  # the 1 %
    assert float(w.coupling(s, y)) == pytest.approx(kt_ref, rel=1e-3)  # measured: 2e-6 to 4e-6


def test_kt_equals_the_radial_field_cut_by_the_turns():
    # independent of the flux: K_t = sum sense n Int 2 pi rho B_r dA (magpylib B_r on a fine midpoint grid)
    s, y = spring_of(), 0.021
    w = Winding(inner_radius=0.012, outer_radius=0.02, length=0.02, centre=0.026, wire_diameter=3e-4)
    mag, n = magpy_magnet(y), w.turns_per_section / w.section_area
    nr, nz = 40, 400
    dr, dz = (w.outer_radius - w.inner_radius) / nr, w.length / nz
    rho = w.inner_radius + dr * (np.arange(nr) + 0.5)
    z = w.centre - w.length / 2 + dz * (np.arange(nz) + 0.5)
    rr, zz = np.meshgrid(rho, z, indexing="ij")
    br = mag.getB(np.stack([rr.ravel(), 0 * rr.ravel(), zz.ravel()], axis=-1))[:, 0].reshape(rr.shape)
    sense = np.where(zz < w.centre, 1.0, -1.0)
    ref = n * np.sum(sense * 2 * np.pi * rr * br) * dr * dz
    assert float(w.coupling(s, y)) == pytest.approx(ref, rel=2e-3)


def test_kt_sign_convention_and_to_coil():
    s = spring_of()
    y = 0.02
    two = Winding(inner_radius=0.012, outer_radius=0.02, length=0.02, centre=y + H / 2, wire_diameter=3e-4)
    assert float(two.coupling(s, y)) > 0  # joint at the magnet's centre
    below = Winding(inner_radius=0.012, outer_radius=0.02, length=0.01, centre=y, sections=1, wire_diameter=3e-4)
    assert float(below.coupling(s, y)) > 0  # one section round the bottom face
    swapped = Winding(inner_radius=0.012, outer_radius=0.02, length=0.01, centre=y + H, sections=1,
                      wire_diameter=3e-4, polarity=-1)
    assert float(swapped.coupling(s, y)) == pytest.approx(float(below.coupling(s, y)), rel=1e-9)  # symmetry
    coil = two.to_coil(s, y, r_load=5.0)
    assert isinstance(coil, Coil)
    assert coil.k_t == pytest.approx(float(two.coupling(s, y)), rel=1e-15)
    assert (coil.r_coil, coil.r_load, coil.inductance) == (two.resistance, 5.0, two.inductance)
    with pytest.raises(InputError, match="polarity"):
        Winding(inner_radius=0.012, outer_radius=0.02, length=0.02, centre=y + H / 2, wire_diameter=3e-4,
                polarity=-1).to_coil(s, y, r_load=5.0)
    with pytest.raises(InputError, match="exceed the moving magnet"):
        Winding(inner_radius=0.009, outer_radius=0.02, length=0.02, centre=0.0, wire_diameter=3e-4).coupling(s, y)


def test_coupling_converges_with_nodes():
    s = spring_of()
    w = Winding(inner_radius=0.0101, outer_radius=0.02, length=0.03, centre=0.025, wire_diameter=3e-4)
    y = np.array([0.005, 0.02, 0.03])
    np.testing.assert_allclose(w.coupling(s, y, nodes=12), w.coupling(s, y, nodes=48), rtol=1e-6)


# -- copper, inductance, thermal -------------------------------------------------------------------------------


def test_turns_resistance_mass_by_hand():
    w = Winding(inner_radius=0.01, outer_radius=0.02, length=0.02, centre=0.0, sections=1, wire_diameter=1e-3,
                fill_factor=0.5)
    # area 2e-4 m^2 x 0.5 / (pi 0.25e-6 m^2) = 127.32 -> 127 turns; mean turn pi 0.03 = 0.0942478 m
    assert w.turns == 127
    wire = 127 * math.pi * 0.03
    assert w.wire_length == pytest.approx(11.96947, rel=1e-6)
    assert w.resistance == pytest.approx(1.7241e-8 * wire / (math.pi * 0.25e-6), rel=1e-12)
    assert w.resistance == pytest.approx(0.262755, rel=1e-5)
    assert w.copper_mass == pytest.approx(8960 * wire * math.pi * 0.25e-6, rel=1e-12)
    hot = Winding(inner_radius=0.01, outer_radius=0.02, length=0.02, centre=0.0, sections=1, wire_diameter=1e-3,
                  fill_factor=0.5, temperature=120.0)
    assert hot.resistance / w.resistance == pytest.approx(1.393, rel=1e-12)
    two = Winding(inner_radius=0.01, outer_radius=0.02, length=0.02, centre=0.0, wire_diameter=1e-3,
                  fill_factor=0.5)
    assert two.turns == 2 * 63  # floor(63.66) per half


def exact_turns(ri, ro, length, turns, sections=1, d=1e-4):
    fill = turns / sections * (math.pi * d * d / 4) / ((ro - ri) * length / sections)
    return Winding(inner_radius=ri, outer_radius=ro, length=length, centre=0.0, sections=sections, wire_diameter=d,
                   fill_factor=fill)


def nagaoka(r, length, n):
    m = 4 * r * r / (4 * r * r + length * length)
    kp2 = 1 - m
    kn = 4 / (3 * math.pi * math.sqrt(kp2)) * (kp2 / m * (ellipk(m) - ellipe(m)) + ellipe(m) - math.sqrt(m))
    return MU_0 * math.pi * r * r * n * n / length * kn


def test_inductance_thin_layer_against_nagaoka():
    # L is linear in the layer depth delta for small delta (Richardson-extrapolate it to the sheet)
    l1 = exact_turns(0.05, 0.05 + 5e-5, 0.1, 100).inductance
    l2 = exact_turns(0.05, 0.05 + 1e-4, 0.1, 100).inductance
    assert 2 * l1 - l2 == pytest.approx(nagaoka(0.05, 0.1, 100), rel=2e-5)


def test_inductance_brooks_coil_and_wheeler():
    c = 0.02  # Brooks coil: inner radius c, outer 2c, length c
    w = exact_turns(c, 2 * c, c, 100)
    assert w.turns == 100
    assert w.inductance == pytest.approx(0.025491e-6 * (c * 100) * 100**2, rel=2e-4)
    r, length, depth, n = 0.03, 0.03, 0.02, 200
    wheeler = 1e-6 * 0.8 * (r / 0.0254) ** 2 * n * n / ((6 * r + 9 * length + 10 * depth) / 0.0254)
    assert exact_turns(r - depth / 2, r + depth / 2, length, n).inductance == pytest.approx(wheeler, rel=0.01)


def test_counter_wound_sections_subtract_their_mutual_inductance():
    # L_same = 2 L_half + 2 M, L_counter = 2 L_half - 2 M  =>  L_same + L_counter = 4 L_half
    same = exact_turns(0.02, 0.03, 0.04, 200, sections=1)
    counter = exact_turns(0.02, 0.03, 0.04, 200, sections=2)
    half = exact_turns(0.02, 0.03, 0.02, 100, sections=1)
    assert same.inductance + counter.inductance == pytest.approx(4 * half.inductance, rel=1e-7)
    assert 0 < counter.inductance < 2 * half.inductance < same.inductance


def test_current_density_loss_temperature_and_warnings():
    w = Winding(inner_radius=0.01, outer_radius=0.02, length=0.02, centre=0.0, sections=1, wire_diameter=1e-3,
                fill_factor=0.5)
    area = math.pi * 0.25e-6
    assert float(w.current_density(2.0)) == pytest.approx(2.0 / area, rel=1e-12)
    assert float(w.copper_loss(2.0)) == pytest.approx(4.0 * w.resistance, rel=1e-12)
    assert float(w.temperature_rise(3.0)) == pytest.approx(3.0 / (10.0 * 2 * math.pi * 0.02 * 0.02), rel=1e-12)
    assert w.limit_warnings(1.0) == []  # 1.27 A/mm^2, 0.26 W -> 10.5 K
    said = w.limit_warnings(4.5)  # 5.7 A/mm^2, 5.3 W -> 211 K
    assert len(said) == 2 and "A/mm^2" in said[0] and "155" in said[1]


@pytest.mark.parametrize("bad", [dict(outer_radius=0.005), dict(sections=3), dict(fill_factor=0.95),
                                 dict(wire_diameter=0.05), dict(polarity=0), dict(temperature=-300.0)])
def test_bad_winding_input(bad):
    kw = dict(inner_radius=0.01, outer_radius=0.02, length=0.02, centre=0.0, wire_diameter=1e-3)
    with pytest.raises(InputError):
        Winding(**{**kw, **bad})


# -- the medium-car winding ------------------------------------------------------------------------------------


def test_design_for_the_medium_car_gives_its_kt_and_resistance(paper_spring):
    y0 = paper_spring.equilibrium(400.0)
    w = design_winding_for(paper_spring, y0, 75.0, r_coil_target=2.0)
    kt = float(w.coupling(paper_spring, y0))
    assert 75.0 <= kt <= 75.0 * (1 + 1.0 / w.turns_per_section)  # at most one turn per section over
    assert w.resistance == pytest.approx(2.0, rel=0.02)
    assert w.inner_radius > paper_spring.radius
    assert w.centre == pytest.approx(y0 + paper_spring.thickness / 2)


def test_kt_follows_the_magnet_temperature():
    hot = MagneticSpring(radius=A, thickness=H, travel=5 * H, remanence=BR, temperature=80.0)
    w = Winding(inner_radius=0.012, outer_radius=0.02, length=0.02, centre=0.025, wire_diameter=3e-4)
    ratio = float(w.coupling(hot, 0.02)) / float(w.coupling(spring_of(), 0.02))
    assert ratio == pytest.approx(hot.effective_remanence / BR, rel=1e-12)
    assert ratio < 0.95  # N52 loses ~0.1 %/K of B_r
