"""Pair force laws against closed forms, limits, scaling and an independent Bessel-integral computation."""

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate, special

import magspring as ms
from magspring.constants import MU_0
from magspring.physics.magnets import (
    ForceTable,
    contact_force,
    magnet_force,
    magnet_force_gradient,
    pair_charge_integral,
    pair_charge_integral_derivative,
)

R, H, BR = 0.01, 0.01, 1.45


def bessel_force(g, a, h1, b, h2, br=BR):
    """Independent evaluation: mu0 M^2 pi a b Int J1(ka) J1(kb)/k [e^-kg - e^-k(g+h1) - e^-k(g+h2) + ...] dk."""
    m2 = (br / MU_0) ** 2

    def f(k):
        bracket = math.exp(-k * g) - math.exp(-k * (g + h1)) - math.exp(-k * (g + h2)) + math.exp(-k * (g + h1 + h2))
        return special.j1(k * a) * special.j1(k * b) / k * bracket

    kmax = 60.0 / g
    val, _ = integrate.quad(f, 0.0, kmax, limit=4000, epsabs=0, epsrel=1e-11)
    return MU_0 * m2 * math.pi * a * b * val


@pytest.mark.parametrize("g", [1e-4, 1e-3, 5e-3, 0.02, 0.1])
def test_exact_matches_independent_bessel_integral(g):
    ours = float(magnet_force(g, radius=R, thickness=H))
    ref = bessel_force(g, R, H, R, H)
    assert ours == pytest.approx(ref, rel=1e-6)


@pytest.mark.parametrize("g", [1e-3, 0.01, 0.05])
def test_exact_unequal_magnets_match_bessel_integral(g):
    ours = float(magnet_force(g, radius=0.01, thickness=0.008, fixed_radius=0.015, fixed_thickness=0.02))
    ref = bessel_force(g, 0.01, 0.008, 0.015, 0.02)
    assert ours == pytest.approx(ref, rel=1e-6)


def bessel_contact_force(a, h, br=BR, kmax_a=3000.0):
    """Independent contact force (g = 0) of identical magnets: the Bessel integral of :func:`bessel_force` with
    e^0 = 1, whose integrand J1(ka)^2/k [1 - e^-kh]^2 decays only like 1/k^2: integrated between the zeros'
    spacing pi/a up to k a = kmax_a, plus the tail of its mean 1/(pi a k^2)."""
    m2 = (br / MU_0) ** 2

    def f(k):
        return special.j1(k * a) ** 2 / k * (1.0 - math.exp(-k * h)) ** 2

    edges = np.arange(0.0, kmax_a / a + 1e-9, math.pi / a)
    val = sum(integrate.quad(f, lo, hi, epsabs=0, epsrel=1e-12, limit=200)[0]
              for lo, hi in itertools.pairwise(edges))
    return MU_0 * m2 * math.pi * a * a * (val + 1.0 / (math.pi * a * edges[-1]))


@pytest.mark.parametrize(("a", "h"), [(R, H), (0.12, 0.12), (0.02, 0.005)])
def test_contact_force_closed_form_against_bessel_integral(a, h):
    # the closed form (elliptic integrals) against an independent quadrature at contact
    assert contact_force(radius=a, thickness=h, remanence=BR) == pytest.approx(bessel_contact_force(a, h), rel=1e-6)


def test_contact_force_closed_form_and_finite():
    f0 = float(magnet_force(0.0, radius=R, thickness=H))
    assert math.isfinite(f0)
    assert f0 == pytest.approx(contact_force(radius=R, thickness=H), rel=1e-12)
    # near contact the force is continuous
    assert float(magnet_force(1e-9, radius=R, thickness=H)) == pytest.approx(f0, rel=1e-5)


def test_contact_force_tends_to_magnetic_pressure_for_long_magnets():
    # h >> R: F(0) -> B_r^2/(2 mu0) * pi R^2 (pressure between two touching long poles)
    f0 = contact_force(radius=0.01, thickness=10.0)
    assert f0 == pytest.approx(BR**2 / (2 * MU_0) * math.pi * 0.01**2, rel=1e-5)


def test_charge_integral_limits():
    a = 0.05
    assert float(pair_charge_integral(0.0, a)) == pytest.approx(math.pi * a * a / 2, rel=1e-15)
    z = 100 * a
    assert float(pair_charge_integral(z, a)) == pytest.approx(math.pi * a**4 / (4 * z * z), rel=1e-3)
    # closed form and quadrature agree across the switch at z = 4a
    for zz in (3.99 * a, 4.01 * a):
        q = float(pair_charge_integral(zz, a, a * (1 + 1e-13)))
        assert float(pair_charge_integral(zz, a)) == pytest.approx(q, rel=1e-11)


def test_charge_integral_derivative_matches_complex_free_difference():
    a = 0.05
    z = np.array([1e-3, 0.01, 0.1, 0.3, 2.0])
    hstep = 1e-6 * z
    fd = (pair_charge_integral(z + hstep, a) - pair_charge_integral(z - hstep, a)) / (2 * hstep)
    np.testing.assert_allclose(pair_charge_integral_derivative(z, a), fd, rtol=1e-6)


@settings(max_examples=40, deadline=None)
@given(
    r=st.floats(0.002, 0.2),
    h=st.floats(0.002, 0.2),
    g=st.floats(0.0, 0.3),
)
def test_exact_length_scaling_law(r, h, g):
    # F(2R, 2h, 2g) = 4 F(R, h, g): the charge-model force scales with area at fixed B_r
    f1 = float(magnet_force(g, radius=r, thickness=h))
    f2 = float(magnet_force(2 * g, radius=2 * r, thickness=2 * h))
    assert f2 == pytest.approx(4 * f1, rel=1e-9)


def test_exact_converges_to_dipole_far_away():
    g = np.array([5.0, 20.0, 80.0]) * R
    ex = magnet_force(g, radius=R, thickness=H, model="exact")
    dip = magnet_force(g, radius=R, thickness=H, model="dipole")
    err = np.abs(ex / dip - 1.0)
    assert err[-1] < 1e-3
    assert np.all(np.diff(err) < 0)  # monotone convergence


def test_dipole_far_field_decays_as_inverse_fourth_power_paper_form_does_not():
    g = np.geomspace(50 * R, 5000 * R, 6)
    dip = magnet_force(g, radius=R, thickness=H, model="dipole")
    pap = magnet_force(g, radius=R, thickness=H, model="paper")
    slope_d = np.polyfit(np.log(g), np.log(dip), 1)[0]
    slope_p = np.polyfit(np.log(g), np.log(pap), 1)[0]
    assert slope_d == pytest.approx(-4.0, abs=0.02)
    assert slope_p == pytest.approx(-2.0, abs=0.02)  # the misprinted +2 leaves a 1/g^2 tail (4/g^2 in total)
    # the dipole coefficient is the dipole-dipole law 3 mu0 m^2 / (2 pi g^4), m = M pi R^2 h
    mom = BR / MU_0 * math.pi * R * R * H
    assert dip[-1] == pytest.approx(3 * MU_0 * mom**2 / (2 * math.pi * g[-1] ** 4), rel=1e-3)


def test_dipole_laws_overstate_close_range_force():
    g = 0.1 * R
    ex = float(magnet_force(g, radius=R, thickness=H))
    assert float(magnet_force(g, radius=R, thickness=H, model="dipole")) > 5 * ex
    assert float(magnet_force(g, radius=R, thickness=H, model="paper")) > 5 * ex


@pytest.mark.parametrize("model", ["exact", "dipole", "paper"])
def test_gradient_is_the_derivative(model):
    g = np.array([2e-4, 3e-3, 0.02, 0.2])
    step = 1e-6 * g
    f = lambda x: magnet_force(x, radius=R, thickness=H, model=model)  # noqa: E731
    fd = (f(g + step) - f(g - step)) / (2 * step)
    np.testing.assert_allclose(magnet_force_gradient(g, radius=R, thickness=H, model=model), fd, rtol=1e-5)


def test_force_table_error_bounded_and_tested_against_exact():
    tab = ForceTable.build(0.5, radius=0.12, thickness=0.12)
    assert tab.max_rel_error < 2e-7  # worst panel: the first one, gap < 1 um (g log g behaviour at contact)
    rng = np.random.default_rng(1)
    g = np.sort(np.concatenate([rng.uniform(0, 0.5, 2000), rng.uniform(0, 1e-5, 200)]))
    exact = magnet_force(g, radius=0.12, thickness=0.12)
    f0 = float(magnet_force(0.0, radius=0.12, thickness=0.12))
    err = np.abs(tab.force(g) - exact) / f0
    assert err.max() <= 1.5 * tab.max_rel_error
    assert err[g > 1e-4].max() < 1e-9
    gg = g[g > 1e-3]
    np.testing.assert_allclose(
        tab.gradient(gg), magnet_force_gradient(gg, radius=0.12, thickness=0.12), rtol=1e-4, atol=1e-6 * f0
    )


def test_force_table_error_shrinks_with_nodes():
    e1 = ForceTable.build(0.05, radius=0.01, thickness=0.01, nodes=65).max_rel_error
    e2 = ForceTable.build(0.05, radius=0.01, thickness=0.01, nodes=257).max_rel_error
    assert e2 < e1 / 8  # at least third-order convergence in the node spacing


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(gap=0.01, radius=-1.0, thickness=0.01), "radius must be > 0"),
        (dict(gap=0.01, radius=0.0, thickness=0.01), "radius must be > 0"),
        (dict(gap=0.01, radius=0.01, thickness=-0.01), "thickness must be > 0"),
        (dict(gap=-0.01, radius=0.01, thickness=0.01), "gap must be >= 0"),
        (dict(gap=float("nan"), radius=0.01, thickness=0.01), "non-finite"),
        (dict(gap=0.01, radius=float("nan"), thickness=0.01), "finite"),
        (dict(gap="1cm", radius=0.01, thickness=0.01), "number"),
        (dict(gap=0.01, radius="big", thickness=0.01), "real number"),
        (dict(gap=0.01, radius=0.01, thickness=0.01, model="magic"), "valid values: 'exact', 'dipole', 'paper'"),
        (dict(gap=0.0, radius=0.01, thickness=0.01, model="dipole"), "diverges at contact"),
        (dict(gap=0.01, radius=0.01, thickness=0.01, model="paper", fixed_radius=0.02), "identical magnets"),
        (dict(gap=0.01, radius=0.01, thickness=0.01, remanence=0.0), "remanence must be > 0"),
    ],
)
def test_bad_input_is_a_clear_error(kwargs, match):
    with pytest.raises(ms.InputError, match=match):
        magnet_force(**kwargs)


def test_errors_subclass_builtin_types():
    assert issubclass(ms.InputError, ValueError)
    assert issubclass(ms.PhysicsError, ValueError)
    assert issubclass(ms.SolverError, RuntimeError)
    assert issubclass(ms.PhysicsWarning, UserWarning)


def test_vectorised_shape_preserved():
    g = np.linspace(0.001, 0.02, 12).reshape(3, 4)
    for model in ("exact", "dipole", "paper"):
        assert magnet_force(g, radius=R, thickness=H, model=model).shape == (3, 4)


def test_far_field_fit_matches_quadrature():
    from magspring.physics.magnets import _gl_integral

    a = 0.07
    z = np.geomspace(4.0001 * a, 1e4 * a, 400)
    np.testing.assert_allclose(pair_charge_integral(z, a), _gl_integral(z, a, a, derivative=False), rtol=2e-13)
    np.testing.assert_allclose(pair_charge_integral_derivative(z, a), _gl_integral(z, a, a, derivative=True),
                               rtol=2e-13)
