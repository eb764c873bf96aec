"""Three-magnet spring (paper Eqs. 7-8, corrected) against independent computations.

Truth used here, written independently of ``physics/spring.py``:
* the net force spelt out from the pair law, ``F(y) = magnet_force(y) - magnet_force(L - y)``;
* the tangent stiffness from Richardson-extrapolated central differences of that force (error O(h^4));
* the equilibrium from ``scipy.optimize.bisect`` on that force;
* the potential energy from adaptive ``scipy.integrate.quad`` of that force;
* the small-amplitude natural frequency from a time integration of the nonlinear equation of motion.
"""

import math
import warnings

import numpy as np
import pytest
from scipy import integrate, optimize

import magspring as ms
from magspring.constants import NDFEB_DENSITY, G
from magspring.physics.magnets import contact_force, magnet_force
from magspring.physics.spring import MagneticSpring

MODELS = ("exact", "dipole", "paper")
PAPER = dict(radius=0.12, thickness=0.12, travel=0.5)  # the paper-n52 preset geometry
BENCH = dict(radius=0.01, thickness=0.01, travel=0.05)


def net_force(y, spring):
    """Independent net force: bottom repulsion (+y) minus top repulsion at gap L - y."""
    kw = dict(radius=spring.radius, thickness=spring.thickness, remanence=spring.remanence, model=spring.model,
              fixed_radius=spring.fixed_radius, fixed_thickness=spring.fixed_thickness,
              fixed_remanence=spring.fixed_remanence)
    y = np.asarray(y, float)
    return magnet_force(y, **kw) - magnet_force(spring.travel - y, **kw)


def richardson_derivative(f, x, h):
    """Two-level Richardson extrapolation of central differences: error O(h^4)."""
    d1 = (f(x + h) - f(x - h)) / (2 * h)
    d2 = (f(x + h / 2) - f(x - h / 2)) / h
    return (4 * d2 - d1) / 3


# -- sign conventions ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("model", MODELS)
def test_sign_conventions(model):
    s = MagneticSpring(**PAPER, model=model)
    L = s.travel
    y = np.array([0.05, 0.2, 0.3, 0.45]) * (L / 0.5)
    # bottom pushes +y and top pushes -y: both reported as positive magnitudes of the pair law
    np.testing.assert_array_equal(s.bottom_force(y), magnet_force(y, radius=0.12, thickness=0.12, model=model))
    np.testing.assert_array_equal(s.top_force(y), magnet_force(L - y, radius=0.12, thickness=0.12, model=model))
    assert np.all(s.bottom_force(y) > 0) and np.all(s.top_force(y) > 0)
    f = s.force(y)
    np.testing.assert_array_equal(f, s.bottom_force(y) - s.top_force(y))
    assert f[0] > 0 and f[1] > 0  # lower half: net push up
    assert f[2] < 0 and f[3] < 0  # upper half: net push down
    # symmetric spring: exactly zero at mid-travel (L - L/2 == L/2 in floating point), antisymmetric about it
    assert float(s.force(L / 2)) == 0.0
    np.testing.assert_allclose(s.force(L - y), -f, rtol=1e-13)


def test_force_vectorised_shape():
    s = MagneticSpring(**PAPER)
    y = np.linspace(0.01, 0.49, 12).reshape(3, 4)
    assert s.force(y).shape == (3, 4)
    assert s.stiffness(y).shape == (3, 4)
    assert s.potential_energy(y).shape == (3, 4)


# -- tangent stiffness ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("geom", [PAPER, BENCH])
def test_stiffness_matches_richardson_derivative(model, geom):
    s = MagneticSpring(**geom, model=model)
    L = s.travel
    for frac in (0.03, 0.2, 0.5, 0.77, 0.97):
        y = frac * L
        h = min(y, L - y) / 128
        ref = -richardson_derivative(lambda t: net_force(t, s), y, h)
        # truncation O((h/d)^4), d the distance to the nearer contact: measured 1.3e-6 at h = d/32 and falling
        # 256x per 4x smaller h, so ~5e-9 at h = d/128; rounding ~1e-16 F/(h k) < 1e-11. Bound: 5e-8.
        assert float(s.stiffness(y)) == pytest.approx(float(ref), rel=5e-8)


@pytest.mark.parametrize("model", MODELS)
def test_stiffness_positive_everywhere_for_equal_radii(model):
    s = MagneticSpring(**PAPER, model=model)
    y = np.linspace(1e-6, 0.5 - 1e-6, 501)
    k = s.stiffness(y)
    assert np.all(k > 0)
    # minimum at mid-travel for a symmetric spring, equal to twice the pair-law stiffness there
    assert int(np.argmin(k)) == 250
    assert float(k[250]) == pytest.approx(
        -2.0 * float(ms.magnet_force_gradient(0.25, radius=0.12, thickness=0.12, model=model)), rel=1e-12
    )


# -- equilibrium ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("geom, mass", [(PAPER, 400.0), (PAPER, 50.0), (PAPER, 2000.0), (BENCH, 0.5)])
def test_equilibrium_matches_independent_bisection(model, geom, mass):
    s = MagneticSpring(**geom, model=model)
    L = s.travel
    w = mass * G
    ref = optimize.bisect(lambda t: float(net_force(t, s)) - w, 1e-9 * L, L * (1 - 1e-9), xtol=1e-14 * L,
                          rtol=1e-15)
    y0 = s.equilibrium(mass)
    assert y0 == pytest.approx(ref, abs=1e-12 * L)  # both solvers converge to ~1e-14 L
    assert 0.0 < y0 < L / 2  # a downward load sits in the lower half
    assert float(s.force(y0)) == pytest.approx(w, rel=1e-9)


def test_equilibrium_paper_preset_values():
    # regression of the numbers quoted in the preset's source string (0.106 m, 1.86 Hz)
    p = ms.get_preset("paper-n52")
    assert p.spring.equilibrium(p.mass) == pytest.approx(0.106, abs=5e-4)
    assert p.spring.natural_frequency(p.mass) == pytest.approx(1.86, abs=5e-3)
    b = ms.get_preset("bench")
    assert b.spring.equilibrium(b.mass) == pytest.approx(0.0195, abs=5e-5)
    assert b.spring.natural_frequency(b.mass) == pytest.approx(7.3, abs=0.05)


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("mass", [10.0, 400.0, 1500.0])
def test_gravity_sign_plus_mirrors_symmetric_spring(model, mass):
    s = MagneticSpring(**PAPER, model=model)
    down = s.equilibrium(mass)
    up = s.equilibrium(mass, gravity_sign=+1)
    assert up == pytest.approx(s.travel - down, abs=1e-12)
    assert up > s.travel / 2
    assert float(s.stiffness(up)) == pytest.approx(float(s.stiffness(down)), rel=1e-8)


def test_equilibrium_moves_down_with_load_and_g():
    s = MagneticSpring(**PAPER)
    ys = [s.equilibrium(m) for m in (100.0, 400.0, 1600.0)]
    assert ys[0] > ys[1] > ys[2]
    # only the weight m g matters
    assert s.equilibrium(400.0, g=2 * G) == pytest.approx(s.equilibrium(800.0), abs=1e-13)


# -- natural frequency ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("model", MODELS)
def test_natural_frequency_is_sqrt_k_over_m(model):
    s = MagneticSpring(**PAPER, model=model)
    y0 = s.equilibrium(400.0)
    k = float(s.stiffness(y0))
    assert s.natural_frequency(400.0) == pytest.approx(math.sqrt(k / 400.0) / (2 * math.pi), rel=1e-14)


def test_natural_frequency_matches_small_oscillation_period():
    # integrate m y'' = F(y) - m g from y0 + a (a = 1e-4 y0) and time the zero crossings of y - y0
    s = MagneticSpring(**PAPER)
    m = 400.0
    y0 = s.equilibrium(m)
    fn = s.natural_frequency(m)
    amp = 1e-4 * y0

    def rhs(t, u):
        return [u[1], float(net_force(u[0], s)) / m - G]

    sol = integrate.solve_ivp(rhs, (0.0, 5.2 / fn), [y0 + amp, 0.0], rtol=1e-11, atol=1e-14, dense_output=True)
    t = np.linspace(0.0, 5.2 / fn, 20001)
    d = sol.sol(t)[0] - y0
    idx = np.flatnonzero(np.sign(d[:-1]) != np.sign(d[1:]))
    tz = [optimize.brentq(lambda x: sol.sol(x)[0] - y0, t[i], t[i + 1]) for i in idx]
    period = 2 * np.mean(np.diff(tz))
    # the amplitude-dependent frequency shift is O((a/y0)^2) ~ 1e-8; the zero-crossing timing ~1e-9
    assert 1.0 / period == pytest.approx(fn, rel=1e-5)


# -- bottoming, max load, contact -----------------------------------------------------------------------------


def test_max_load_and_contact_forces_exact():
    s = MagneticSpring(**PAPER)
    f_contact = contact_force(radius=0.12, thickness=0.12)  # closed form, identical magnets touching
    far = float(magnet_force(0.5, radius=0.12, thickness=0.12))
    assert s.max_load == pytest.approx(f_contact - far, rel=1e-12)
    c0, cl = s.contact_forces()
    assert c0 == pytest.approx(s.max_load, rel=1e-15)
    assert cl == pytest.approx(-c0, rel=1e-13)
    # the net force is largest at bottom contact (monotone): a dense grid never exceeds it
    grid = s.force(np.linspace(0.0, 0.5, 2001))
    assert grid.max() <= s.max_load * (1 + 1e-14)


@pytest.mark.parametrize("model", ["dipole", "paper"])
def test_max_load_infinite_and_contact_forces_refused_for_diverging_laws(model):
    s = MagneticSpring(**PAPER, model=model)
    assert s.max_load == math.inf
    with pytest.raises(ms.InputError, match="diverges at contact"):
        s.contact_forces()


def test_bottoming_raises_physics_error_with_the_numbers():
    s = MagneticSpring(**PAPER)
    cap = s.max_load
    m_max = cap / G
    # just below the limit: an equilibrium close to contact exists
    y = s.equilibrium(0.999 * m_max)
    assert 0.0 < y < 0.01
    with pytest.raises(ms.PhysicsError) as exc:
        s.equilibrium(1.2 * m_max)
    msg = str(exc.value)
    assert f"{cap:.6g} N" in msg  # the largest load in N
    assert f"{m_max:.6g} kg" in msg  # and in kg
    assert f"{1.2 * m_max:g} kg" in msg  # the requested mass
    assert f"{1.2 * cap:.6g} N" in msg  # and its weight
    with pytest.raises(ms.PhysicsError, match="no static equilibrium"):
        s.natural_frequency(1.2 * m_max)
    with pytest.raises(ms.PhysicsError):
        s.equilibrium(1.2 * m_max, gravity_sign=+1)
    assert issubclass(ms.PhysicsError, ValueError)


# -- potential energy ----------------------------------------------------------------------------------------


@pytest.mark.parametrize("model", MODELS)
def test_potential_energy_consistent_with_force(model):
    s = MagneticSpring(**PAPER, model=model)
    L = s.travel
    assert float(s.potential_energy(L / 2)) == pytest.approx(0.0, abs=1e-12)
    for y in (5e-4, 0.04, 0.1, 0.2, 0.33, 0.46, 0.4995):
        h = min(y, L - y) / 128
        neg_dudy = -richardson_derivative(lambda t: s.potential_energy(t), y, h)
        # truncation ~5e-9 (as for the stiffness); U carries ~1e-13 relative quadrature/rounding error, amplified
        # by U/(h F) <~ 1e3 in the differences: bound 1e-7
        assert float(neg_dudy) == pytest.approx(float(s.force(y)), rel=1e-7)
        ref, _ = integrate.quad(lambda t: float(net_force(t, s)), L / 2, y, epsabs=0, epsrel=1e-12, limit=200)
        assert float(s.potential_energy(y)) == pytest.approx(-ref, rel=1e-9)
    # symmetric spring: U is even about mid-travel and has its minimum there
    np.testing.assert_allclose(s.potential_energy([0.1, 0.4]), s.potential_energy([0.4, 0.1]), rtol=1e-10)
    assert np.all(s.potential_energy([0.05, 0.2, 0.3, 0.45]) > 0)


def test_potential_energy_exact_at_contact():
    # the force has a g log g term at contact; U must stay accurate there (a plain Gauss rule loses ~2e-7)
    s = MagneticSpring(**BENCH)
    ref, _ = integrate.quad(lambda t: float(net_force(t, s)), 0.0, 0.025, epsabs=0, epsrel=1e-13, limit=200)
    assert float(s.potential_energy(0.0)) == pytest.approx(ref, rel=1e-11)
    assert float(s.potential_energy(0.05)) == pytest.approx(ref, rel=1e-11)


@pytest.mark.parametrize("model", ["dipole", "paper"])
def test_potential_energy_near_contact_diverging_laws(model):
    # 1/g^2 forces: U ~ 1/g near contact; compare with adaptive quadrature (a plain 64-point rule was 98 % off
    # at y = 1e-6 L)
    s = MagneticSpring(**PAPER, model=model)
    for y in (5e-7, 5e-4):
        ref, _ = integrate.quad(lambda t: float(net_force(t, s)), y, 0.25, epsabs=0, epsrel=1e-12, limit=500)
        assert float(s.potential_energy(y)) == pytest.approx(ref, rel=1e-10)
        assert float(s.potential_energy(0.5 - y)) == pytest.approx(ref, rel=1e-9)  # L - y loses digits of y


def test_potential_energy_unequal_fixed_magnets():
    for model in ("exact", "dipole"):
        s = MagneticSpring(radius=0.01, thickness=0.008, travel=0.05, fixed_radius=0.03, fixed_thickness=0.005,
                           fixed_remanence=1.2, model=model)
        for y in (1e-4, 0.01, 0.04):
            ref, _ = integrate.quad(lambda t, s=s: float(net_force(t, s)), y, 0.025, epsabs=0, epsrel=1e-13,
                                    limit=500)
            assert float(s.potential_energy(y)) == pytest.approx(ref, rel=1e-10)


# -- geometry --------------------------------------------------------------------------------------------------


def test_magnet_volume_and_mass():
    s = MagneticSpring(**PAPER)
    vol = 3 * math.pi * 0.12**2 * 0.12
    assert s.magnet_volume == pytest.approx(vol, rel=1e-15)
    assert s.magnet_mass == pytest.approx(vol * NDFEB_DENSITY, rel=1e-15)
    assert s.moving_magnet_mass == pytest.approx(vol / 3 * 7500.0, rel=1e-15)
    u = MagneticSpring(radius=0.05, thickness=0.02, travel=0.2, fixed_radius=0.08, fixed_thickness=0.03)
    vol_u = math.pi * (0.05**2 * 0.02 + 2 * 0.08**2 * 0.03)
    assert u.magnet_volume == pytest.approx(vol_u, rel=1e-15)
    assert u.magnet_mass == pytest.approx(vol_u * 7500.0, rel=1e-15)
    assert u.moving_magnet_mass == pytest.approx(math.pi * 0.05**2 * 0.02 * 7500.0, rel=1e-15)


def test_with_model_and_frozen():
    s = MagneticSpring(**PAPER)
    d = s.with_model("dipole")
    assert d.model == "dipole" and s.model == "exact" and d.radius == s.radius
    with pytest.raises(AttributeError):
        s.radius = 1.0  # type: ignore[misc]
    with pytest.raises(ms.InputError, match="valid values"):
        s.with_model("bogus")


# -- unequal fixed magnets -------------------------------------------------------------------------------------


def test_unequal_fixed_magnets_force_and_stiffness():
    s = MagneticSpring(radius=0.05, thickness=0.04, travel=0.3, fixed_radius=0.06, fixed_thickness=0.08,
                       fixed_remanence=1.3)
    y = np.array([0.0, 0.02, 0.1, 0.15, 0.25, 0.3])
    kw = dict(radius=0.05, thickness=0.04, fixed_radius=0.06, fixed_thickness=0.08, fixed_remanence=1.3)
    np.testing.assert_array_equal(s.force(y), magnet_force(y, **kw) - magnet_force(0.3 - y, **kw))
    assert float(s.force(0.15)) == 0.0  # both fixed magnets are identical: symmetric about mid-travel
    for yy in (0.02, 0.1, 0.25):
        h = min(yy, 0.3 - yy) / 128
        ref = -richardson_derivative(lambda t: magnet_force(t, **kw) - magnet_force(0.3 - t, **kw), yy, h)
        assert float(s.stiffness(yy)) == pytest.approx(float(ref), rel=5e-8)  # as the equal-radius test
    m = 50.0
    y0 = s.equilibrium(m)
    ref = optimize.bisect(lambda t: float(magnet_force(t, **kw) - magnet_force(0.3 - t, **kw)) - m * G,
                          0.0, 0.3, xtol=1e-15, rtol=1e-15)
    assert y0 == pytest.approx(ref, abs=1e-12)


# A small moving magnet between wide thin fixed magnets: the exact pair force peaks at a finite gap (magpylib
# confirms it, tests/test_magnets_magpylib.py), so the spring is not monotone near contact.
PEAKED = dict(radius=0.01, thickness=0.01, travel=0.05, fixed_radius=0.03, fixed_thickness=0.005)


def test_peaked_pair_force_max_load_is_the_true_maximum():
    s = MagneticSpring(**PEAKED)
    assert not s.monotone
    assert MagneticSpring(**PAPER).monotone
    y = np.linspace(0.0, 0.05, 20001)
    brute = net_force(y, s)
    f0 = s.contact_forces()[0]
    assert brute.max() > 1.2 * f0  # the peak is well away from contact
    # max_load is the maximum of the net force: >= every grid value, and within the grid's O(dy^2) of it
    assert s.max_load >= brute.max() * (1 - 1e-12)
    assert s.max_load == pytest.approx(brute.max(), rel=1e-6)


def test_peaked_pair_force_equilibrium_is_the_stable_root():
    s = MagneticSpring(**PEAKED)
    f0 = s.contact_forces()[0]
    for w in (0.5 * f0, 0.5 * (f0 + s.max_load), 0.99 * s.max_load):
        m = w / G
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # a single stable root: no warning
            y0 = s.equilibrium(m)
        assert float(s.force(y0)) == pytest.approx(w, rel=1e-9)
        assert float(s.stiffness(y0)) > 0  # stable
        # independently: the stable root is the largest root of F - w below mid-travel
        y = np.linspace(0.0, 0.025, 2001)
        r = net_force(y, s) - w
        i = np.flatnonzero((r[:-1] > 0) & (r[1:] <= 0))[-1]
        ref = optimize.bisect(lambda t, w=w: float(net_force(t, s)) - w, y[i], y[i + 1], xtol=1e-15,
                              rtol=1e-15)
        assert y0 == pytest.approx(ref, abs=1e-12)
        assert 1.0 / (2 * math.pi) * math.sqrt(float(s.stiffness(y0)) / m) == pytest.approx(
            s.natural_frequency(m), rel=1e-12
        )
    with pytest.raises(ms.PhysicsError, match=f"{s.max_load:.6g} N"):
        s.equilibrium(1.01 * s.max_load / G)


def test_peaked_pair_force_has_negative_stiffness_near_contact():
    s = MagneticSpring(**PEAKED)
    assert float(s.stiffness(1e-4)) < 0 < float(s.stiffness(0.025))


# -- bad input ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(radius=-0.1, thickness=0.1, travel=0.3), r"radius must be > 0 \[m\]"),
        (dict(radius=0.0, thickness=0.1, travel=0.3), r"radius must be > 0 \[m\]"),
        (dict(radius=0.1, thickness=0.0, travel=0.3), r"thickness must be > 0 \[m\]"),
        (dict(radius=0.1, thickness=-1.0, travel=0.3), r"thickness must be > 0 \[m\]"),
        (dict(radius=0.1, thickness=0.1, travel=0.0), r"travel must be > 0 \[m\]"),
        (dict(radius=0.1, thickness=0.1, travel=-0.3), r"travel must be > 0 \[m\]"),
        (dict(radius=float("nan"), thickness=0.1, travel=0.3), "radius must be finite"),
        (dict(radius=0.1, thickness=float("inf"), travel=0.3), "thickness must be finite"),
        (dict(radius="0.1", thickness=0.1, travel=0.3), "radius must be a real number"),
        (dict(radius=None, thickness=0.1, travel=0.3), "radius must be a real number"),
        (dict(radius=True, thickness=0.1, travel=0.3), "radius must be a real number"),
        (dict(radius=0.1, thickness=0.1, travel=0.3, remanence=0.0), r"remanence must be > 0 \[T\]"),
        (dict(radius=0.1, thickness=0.1, travel=0.3, remanence=-1.4), r"remanence must be > 0 \[T\]"),
        (dict(radius=0.1, thickness=0.1, travel=0.3, fixed_radius=-0.1), r"fixed_radius must be > 0 \[m\]"),
        (dict(radius=0.1, thickness=0.1, travel=0.3, fixed_thickness=0.0), r"fixed_thickness must be > 0"),
        (dict(radius=0.1, thickness=0.1, travel=0.3, fixed_remanence=-1.0), r"fixed_remanence must be > 0 \[T\]"),
        (dict(radius=0.1, thickness=0.1, travel=0.3, mu0=0.0), r"mu0 must be > 0"),
        (dict(radius=0.1, thickness=0.1, travel=0.3, model="magic"),
         r"unknown force model 'magic'; valid values: 'exact', 'dipole', 'paper'"),
        (dict(radius=0.1, thickness=0.1, travel=0.3, model=3), "valid values: 'exact', 'dipole', 'paper'"),
        (dict(radius=0.1, thickness=0.1, travel=0.3, model="paper", fixed_radius=0.2), "identical magnets"),
    ],
)
def test_bad_construction(kwargs, match):
    with pytest.raises(ms.InputError, match=match):
        MagneticSpring(**kwargs)


@pytest.mark.parametrize("method", ["force", "bottom_force", "top_force", "potential_energy", "stiffness"])
@pytest.mark.parametrize("bad", [-1e-3, 0.5 + 1e-9, 2.0])
def test_y_outside_travel_rejected(method, bad):
    s = MagneticSpring(**PAPER)
    with pytest.raises(ms.InputError, match=r"y must lie in [\[(]0, 0.5[\])] \[m\].*got (-0.001|0.500000001|2.0)$"):
        getattr(s, method)(bad)


@pytest.mark.parametrize("model", ["dipole", "paper"])
@pytest.mark.parametrize("bad", [0.0, 0.5])
def test_contact_rejected_for_diverging_laws(model, bad):
    s = MagneticSpring(**PAPER, model=model)
    with pytest.raises(ms.InputError, match=r"y must lie in \(0, 0.5\)"):
        s.force(bad)


def test_exact_allows_contact_but_stiffness_needs_interior():
    s = MagneticSpring(**PAPER)
    assert np.all(np.isfinite(s.force([0.0, 0.5])))
    with pytest.raises(ms.InputError, match=r"y must lie in \(0, 0.5\)"):
        s.stiffness(0.0)


@pytest.mark.parametrize(
    "bad, match",
    [
        (float("nan"), "non-finite"),
        (float("inf"), "non-finite"),
        ([0.1, float("nan")], "non-finite"),
        ("0.1", "must be a number"),
        (None, "must be a number"),
        (True, "booleans"),
        (["0.1"], "must be a number"),
        ([0.1, None], "only real numbers"),
        (0.1 + 0j, "complex"),
    ],
)
def test_y_bad_types_rejected(bad, match):
    s = MagneticSpring(**PAPER)
    with pytest.raises(ms.InputError, match=match):
        s.force(bad)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(mass=0.0), r"mass must be > 0 \[kg\]"),
        (dict(mass=-400.0), r"mass must be > 0 \[kg\]"),
        (dict(mass=float("nan")), "mass must be finite"),
        (dict(mass="400kg"), "mass must be a real number"),
        (dict(mass=400.0, gravity_sign=0), "gravity_sign must be -1 or \\+1"),
        (dict(mass=400.0, gravity_sign=2), "gravity_sign must be -1 or \\+1"),
        (dict(mass=400.0, gravity_sign=True), "gravity_sign must be -1 or \\+1"),
        (dict(mass=400.0, g=0.0), r"g must be > 0 \[m/s\^2\]"),
        (dict(mass=400.0, g=-9.8), r"g must be > 0"),
    ],
)
def test_equilibrium_bad_input(kwargs, match):
    s = MagneticSpring(**PAPER)
    with pytest.raises(ms.InputError, match=match):
        s.equilibrium(**kwargs)


# -- presets ------------------------------------------------------------------------------------------------


def test_presets_have_sources_and_fresh_objects():
    for name in ("paper-n52", "bench"):
        p = ms.get_preset(name)
        assert p.name == name and isinstance(p.spring, MagneticSpring)
        assert "chosen:" in p.source  # geometry is not a published number
        assert p.efficiency.total == pytest.approx(0.1125, rel=1e-15)
        assert ms.get_preset(name) is not p
    assert "paper: mass 400 kg" in ms.get_preset("paper-n52").source
    assert ms.get_preset("paper-n52").mass == 400.0


def test_unknown_preset_lists_valid_names():
    with pytest.raises(ms.InputError, match=r"unknown preset 'nope'; valid presets: .*paper-n52.*bench"):
        ms.get_preset("nope")
    with pytest.raises(ms.InputError, match="unknown preset 3"):
        ms.get_preset(3)


def test_register_validates():
    from magspring.presets import register

    with pytest.raises(ms.InputError, match="non-empty string"):
        register("", lambda: None)
    with pytest.raises(ms.InputError, match="must be callable"):
        register("x-test", 3)


def test_equilibrium_is_solved_once_per_load_and_replays_its_warnings(monkeypatch):
    # simulate() asks for the static gap on every run: the immutable spring memoises the root per (m, sign, g)
    s = MagneticSpring(**PAPER)
    calls = []
    solve = MagneticSpring._solve_equilibrium

    def counting(self, m, sign, g):
        calls.append((m, sign, g))
        if m == 300.0:
            warnings.warn("several stable equilibria (test)", ms.PhysicsWarning, stacklevel=2)
        return solve(self, m, sign, g)

    monkeypatch.setattr(MagneticSpring, "_solve_equilibrium", counting)
    y1 = s.equilibrium(400.0)
    y2 = s.equilibrium(400.0)
    assert y1 == y2 and len(calls) == 1
    assert s.equilibrium(400.0, gravity_sign=1) != y1 and len(calls) == 2  # another key, another solve
    fresh = MagneticSpring(**PAPER)  # memo per instance, same answer
    assert fresh.equilibrium(400.0) == y1 and len(calls) == 3
    for _ in range(2):  # the warning of the first solve is given again on the memoised call
        with pytest.warns(ms.PhysicsWarning, match="several stable"):
            s.equilibrium(300.0)
    assert len(calls) == 4
    with pytest.raises(ms.PhysicsError):  # failures are not memoised: they raise every time
        s.equilibrium(1e7)
    with pytest.raises(ms.PhysicsError):
        s.equilibrium(1e7)


# -- sizes in millimetres (issue 14) ------------------------------------------------------------------------


def test_millimetres_typed_as_metres_warn_and_are_still_accepted():
    with pytest.warns(ms.UnitsWarning) as rec:
        s = MagneticSpring(radius=120, thickness=120, travel=500)
    msgs = [str(w.message) for w in rec]
    assert len(msgs) == 3
    assert msgs[0].startswith("radius = 120 m: did you mean 120 mm = 0.12 m? magspring takes SI units")
    assert msgs[1].startswith("thickness = 120 m: did you mean 120 mm = 0.12 m?")
    assert msgs[2].startswith("travel = 500 m: did you mean 500 mm = 0.5 m?")
    assert all(w.filename == __file__ for w in rec)  # points at the caller, not at magspring's internals
    assert issubclass(ms.UnitsWarning, UserWarning) and s.radius == 120
    with pytest.warns(ms.UnitsWarning, match="fixed_radius = 150 m"):
        MagneticSpring(radius=0.1, thickness=0.1, travel=0.3, fixed_radius=150)


def test_suspension_sizes_do_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error", ms.UnitsWarning)
        MagneticSpring(radius=2.0, thickness=0.5, travel=2.0)  # at the limit: no warning
        MagneticSpring(**PAPER)
        MagneticSpring(**BENCH)
