"""Conventional comparison springs (paper Fig. 3): polynomial springs, the polytropic air spring, Fig. 3 curves."""

import math

import mpmath
import numpy as np
import pytest

import magspring as ms
from magspring.constants import G
from magspring.physics.magnets import magnet_force
from magspring.physics.spring import MagneticSpring
from magspring.physics.springs import PolynomialSpring, air_spring_coefficients, fig3_curves


def test_polynomial_force_and_stiffness():
    s = PolynomialSpring(k1=2.0e4, k2=3.0e5, k3=-4.0e6)
    x = np.array([-0.05, 0.0, 0.01, 0.1])
    np.testing.assert_allclose(s.force(x), 2e4 * x + 3e5 * x**2 - 4e6 * x**3, rtol=1e-15, atol=0)
    np.testing.assert_allclose(s.stiffness(x), 2e4 + 6e5 * x - 1.2e7 * x**2, rtol=1e-15)
    assert s.name == "polynomial"


def test_linear_constructor_frequency():
    s = PolynomialSpring.linear(400.0, 1.5)
    assert s.k2 == 0.0 and s.k3 == 0.0 and s.name == "linear"
    assert math.sqrt(s.k1 / 400.0) / (2 * math.pi) == pytest.approx(1.5, rel=1e-15)


def test_duffing_constructor():
    s = PolynomialSpring.duffing(400.0, 1.5, hardening=0.8, reference=0.1)
    assert s.k1 == pytest.approx(400.0 * (2 * math.pi * 1.5) ** 2, rel=1e-15)
    assert s.k3 * 0.1**2 == pytest.approx(0.8 * s.k1, rel=1e-14)  # cubic / linear force = 0.8 at x_ref
    assert s.k2 == 0.0


def polytropic_force(x, *, area, v0, p_abs, p_atm, n):
    """Gauge force of a sealed chamber compressed by x: p V^n = const, F = (p - p_atm) A."""
    return area * (p_abs * (v0 / (v0 - area * x)) ** n - p_atm)


@pytest.mark.parametrize("mass, freq, p_gauge, n", [(400.0, 1.2, 6e5, 1.4), (100.0, 2.0, 3e5, 1.0),
                                                     (1000.0, 0.9, 1e6, 1.3)])
def test_air_spring_k1_k2_by_numerical_taylor_expansion(mass, freq, p_gauge, n):
    with mpmath.workdps(40):
        p_atm = mpmath.mpf(101325)
        p_abs = mpmath.mpf(p_gauge) + p_atm
        area = mpmath.mpf(mass) * mpmath.mpf(G) / mpmath.mpf(p_gauge)  # the gauge pressure carries the load
        k1_target = mpmath.mpf(mass) * (2 * mpmath.pi * freq) ** 2

        def f(x, v0):
            return polytropic_force(x, area=area, v0=v0, p_abs=p_abs, p_atm=p_atm, n=mpmath.mpf(n))

        # static balance, then the volume that gives the wanted small-amplitude stiffness (numerical
        # derivative; bracketing solver on the normalised residual, the stiffness falls with the volume)
        assert float(f(0, mpmath.mpf(1))) == pytest.approx(mass * G, rel=1e-15)
        v0 = mpmath.findroot(lambda v: mpmath.diff(lambda x: f(x, v), 0) / k1_target - 1,
                             (mpmath.mpf("1e-6"), mpmath.mpf(10)), solver="anderson")
        k1_num = float(mpmath.diff(lambda x: f(x, v0), 0))
        k2_num = float(mpmath.diff(lambda x: f(x, v0), 0, 2) / 2)
    k1, k2 = air_spring_coefficients(mass, freq, pressure=p_gauge, n=n)
    # mpmath differentiates to ~30 digits; the library works in float64: 1e-12 relative
    assert k1 == pytest.approx(k1_num, rel=1e-12)
    assert k2 == pytest.approx(k2_num, rel=1e-12)
    assert k2 > 0  # gas springs harden in compression
    air = PolynomialSpring.air(mass, freq, pressure=p_gauge, n=n)
    assert (air.k1, air.k2, air.k3) == (k1, k2, 0.0)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(mass=0.0, frequency=1.0), r"mass must be > 0 \[kg\]"),
        (dict(mass=400.0, frequency=-1.0), r"frequency must be > 0 \[Hz\]"),
        (dict(mass=400.0, frequency=1.0, pressure=0.0), r"pressure must be > 0 \[Pa\]"),
        (dict(mass=400.0, frequency=1.0, n=0.0), r"n must be > 0 \[-\]"),
        (dict(mass=float("nan"), frequency=1.0), "mass must be finite"),
        (dict(mass="400", frequency=1.0), "mass must be a real number"),
        (dict(mass=400.0, frequency=1.0, p_atm=-1.0), r"p_atm must be > 0"),
    ],
)
def test_air_spring_bad(kwargs, match):
    with pytest.raises(ms.InputError, match=match):
        air_spring_coefficients(**kwargs)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(k1=0.0), r"k1 must be > 0 \[N/m\]"),
        (dict(k1=-1.0), r"k1 must be > 0"),
        (dict(k1=1.0, k2=float("nan")), "k2 must be finite"),
        (dict(k1=1.0, k3="big"), "k3 must be a real number"),
        (dict(k1=1.0, name=3), "name must be a string"),
    ],
)
def test_polynomial_bad(kwargs, match):
    with pytest.raises(ms.InputError, match=match):
        PolynomialSpring(**kwargs)


def test_polynomial_bad_x():
    with pytest.raises(ms.InputError, match="non-finite"):
        PolynomialSpring(k1=1.0).force(float("inf"))
    with pytest.raises(ms.InputError, match="hardening must be finite"):
        PolynomialSpring.duffing(1.0, 1.0, hardening=float("nan"), reference=0.1)
    with pytest.raises(ms.InputError, match="reference must be > 0"):
        PolynomialSpring.duffing(1.0, 1.0, hardening=1.0, reference=0.0)


# -- Fig. 3 ---------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("preset", ["paper-n52", "bench"])
def test_fig3_unit_slope_at_origin_and_magnetic_curve(preset):
    p = ms.get_preset(preset)
    c = fig3_curves(p.spring, p.mass, points=4001)
    x = c["x"]
    assert x[0] == 0.0 and x[-1] == 1.0 and x.size == 4001
    dx = x[1] - x[0]
    for name in ("linear", "second_order", "duffing", "magnetic"):
        assert c[name][0] == 0.0
        # one-sided difference: slope error = curvature * dx / 2 <~ 4 * 2.5e-4 / 2 for these curves
        assert (c[name][1] - c[name][0]) / dx == pytest.approx(1.0, abs=1e-3), name
    # the magnetic curve spelt out from the pair law
    s = p.spring
    y0 = s.equilibrium(p.mass)
    k = float(s.stiffness(y0))

    def net(y):
        return magnet_force(y, radius=s.radius, thickness=s.thickness, remanence=s.remanence) - magnet_force(
            s.travel - y, radius=s.radius, thickness=s.thickness, remanence=s.remanence
        )

    np.testing.assert_allclose(c["magnetic"], (net(y0 * (1 - x)) - net(y0)) / (k * y0), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(c["second_order"], x + x**2, rtol=1e-15)
    np.testing.assert_allclose(c["duffing"], x + x**3, rtol=1e-15)
    # the paper's point: at large displacement the magnetic spring is far stiffer than the others
    big = x >= 0.8
    assert np.all(c["magnetic"][big] > c["second_order"][big])
    assert np.all(c["magnetic"][big] > c["duffing"][big])
    assert c["magnetic"][-1] > 1.5 * max(c["second_order"][-1], c["duffing"][-1])
    # and it is a hardening curve: every curve increases monotonically
    for name in ("linear", "second_order", "duffing", "magnetic"):
        assert np.all(np.diff(c[name]) > 0)


def test_fig3_dipole_spring_stops_short_of_contact():
    p = ms.get_preset("paper-n52")
    c = fig3_curves(p.spring.with_model("dipole"), p.mass, points=11)
    assert c["x"][-1] == pytest.approx(0.999, rel=1e-15)
    assert np.all(np.isfinite(c["magnetic"]))


@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        (dict(points=2), ms.InputError, "points must be an integer >= 3"),
        (dict(points=10.0), ms.InputError, "points must be an integer >= 3"),
        (dict(points=True), ms.InputError, "points must be an integer >= 3"),
        (dict(mass=0.0), ms.InputError, r"mass must be > 0 \[kg\]"),
        (dict(mass=1e6), ms.PhysicsError, "no static equilibrium"),
        (dict(spring="paper-n52"), ms.InputError, "spring must be a MagneticSpring, got str"),
    ],
)
def test_fig3_bad_input(kwargs, exc, match):
    args = dict(spring=MagneticSpring(radius=0.12, thickness=0.12, travel=0.5), mass=400.0)
    args.update(kwargs)
    with pytest.raises(exc, match=match):
        fig3_curves(args.pop("spring"), args.pop("mass"), **args)


def test_fig3_curves_on_a_given_grid():
    p = ms.get_preset("paper-n52")
    c = fig3_curves(p.spring, p.mass, points=11)
    same = fig3_curves(p.spring, p.mass, x=c["x"])
    np.testing.assert_array_equal(same["magnetic"], c["magnetic"])
    d = fig3_curves(p.spring.with_model("dipole"), p.mass, x=c["x"])
    assert np.isnan(d["magnetic"][-1]) and np.all(np.isfinite(d["magnetic"][:-1]))  # diverges at contact only
    with pytest.raises(ms.InputError, match=r"in \[0, 1\]"):
        fig3_curves(p.spring, p.mass, x=np.array([0.0, 1.5]))
