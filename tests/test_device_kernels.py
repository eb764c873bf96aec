"""Device tables in the kernels (issue 17): position-dependent K_t, eddy damping and smoothed guide friction.

Without tables nothing changes; a constant K_t table is the plain coil; the energy ledger closes with every device
term (1-DOF and quarter car, compiled and the independent scipy reference agreeing); a Coulomb-damped linear
oscillator on a shaker reaches Den Hartog's non-sticking amplitude; the adaptive DP5(4) keeps its 5th order on a
friction case (the smoothing is C-infinity); batches mix systems with and without tables.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import magspring as ms
from magspring.errors import InputError
from magspring.physics.device import DeviceTables
from magspring.physics.springs import PolynomialSpring
from magspring.solve import kernels as K
from magspring.solve.batch import run_batch
from magspring.solve.compiled import run_dp54
from magspring.solve.packing import initial_state, pack_excitation, pack_system

PM = ms.PhysicalModel.from_preset("paper-n52", transducer="ratio")  # the plain constant-c_e model (issue 17)
L = PM.suspension_travel
Y = np.linspace(0.0, L, 41)
COIL = ms.Coil(k_t=75.0, r_coil=2.0, r_load=2.0)
COIL_L = ms.Coil(k_t=75.0, r_coil=2.0, r_load=2.0, inductance=0.02)
SINE = ms.Sinusoid(frequency=1.5, amplitude=4.0)


def varied(**kw) -> DeviceTables:
    """K_t falling off away from mid-travel, eddy damping rising towards the ends, friction rising at the ends."""
    x = (Y - L / 2) / (L / 2)
    base = dict(gap=Y, k_t=75.0 * (1.0 - 0.4 * x**2), c_eddy=80.0 + 150.0 * x**2, friction=30.0 + 40.0 * x**4,
                stiction_ratio=1.4, v_reg=1e-3, v_stribeck=0.02)
    base.update(kw)
    return DeviceTables(**base)


def test_device_none_packs_as_today():
    """device=None keeps the packed arrays of a plain system: no device flag, the force table alone, no new state."""
    for sysm in (PM, ms.QuarterCar.from_preset("medium-car", device=None)):  # the preset carries a device
        ps = pack_system(sysm)
        assert ps.p[K.P_DEV] == 0 and ps.p[K.P_NTAB] == ps.tab.shape[1]
        assert ps.tab.shape[0] == 3
        assert "eddy_energy" not in ps.state_names and "friction_energy" not in ps.state_names
    r = ms.simulate(PM, SINE, 2.0, store=False)
    assert r.ledger.eddy is None and r.ledger.friction is None
    assert "mean_eddy_power_W" not in r.summary and "eddy_dissipation_J" not in r.ledger.as_dict()


@pytest.mark.parametrize("coil", [COIL, COIL_L], ids=["no-inductance", "inductance"])
def test_constant_kt_table_is_the_plain_coil(coil):
    """A constant K_t table gives the plain coil's run (RK4: same steps, so to round-off; the losses are 0)."""
    plain = ms.PhysicalModel.from_preset("paper-n52", coil=coil)
    dev = ms.PhysicalModel.from_preset("paper-n52", coil=coil, device=DeviceTables(gap=Y, k_t=np.full(Y.size, 75.0)))
    a = ms.simulate(plain, SINE, 3.0, method="rk4", store=False)
    b = ms.simulate(dev, SINE, 3.0, method="rk4", store=False)
    for key in ("mean_electrical_power_W", "mean_load_power_W", "rms_body_acceleration_m_s2", "max_gap_m",
                "mean_input_power_W"):
        assert b.summary[key] == pytest.approx(a.summary[key], rel=1e-12, abs=1e-15), key
    assert b.summary["mean_eddy_power_W"] == 0.0 and b.summary["mean_friction_power_W"] == 0.0


def test_constant_kt_table_is_the_plain_coil_on_the_quarter_car():
    car = ms.QuarterCar.from_preset("medium-car", device=None)
    dev = ms.QuarterCar.from_preset("medium-car", device=DeviceTables(gap=Y, k_t=np.full(Y.size, car.coil.k_t)))
    road = ms.Sinusoid(frequency=2.0, displacement=0.02)
    a = ms.simulate(car, road, 2.0, method="rk4", store=False)
    b = ms.simulate(dev, road, 2.0, method="rk4", store=False)
    for key in ("mean_electrical_power_W", "rms_dynamic_tyre_force_N", "rms_body_acceleration_m_s2"):
        assert b.summary[key] == pytest.approx(a.summary[key], rel=1e-12), key


def test_kt_table_changes_the_coupling_where_it_should():
    """K_t(y) below the constant everywhere but mid-travel: less electrical power than the plain coil."""
    a = ms.simulate(ms.PhysicalModel.from_preset("paper-n52", coil=COIL), SINE, 3.0, store=False)
    b = ms.simulate(ms.PhysicalModel.from_preset("paper-n52", coil=COIL, device=varied(c_eddy=None, friction=None)),
                    SINE, 3.0, store=False)
    assert b.summary["mean_electrical_power_W"] < a.summary["mean_electrical_power_W"]


@pytest.mark.parametrize("coil", [COIL, COIL_L], ids=["no-inductance", "inductance"])
def test_ledger_closes_1dof_and_reference_agrees(coil):
    sysm = ms.PhysicalModel.from_preset("paper-n52", coil=coil, device=varied())
    a = ms.simulate(sysm, SINE, 3.0, method="dp54", rtol=1e-8, settle=1.0)
    b = ms.simulate(sysm, SINE, 3.0, method="reference", rtol=1e-8, settle=1.0)
    for r in (a, b):
        assert r.status == "ok"
        assert r.ledger.residual_rel <= 1e-6
        assert r.ledger.eddy > 0 and r.ledger.friction > 0 and r.ledger.electrical > 0
    for key in ("mean_eddy_power_W", "mean_friction_power_W", "mean_electrical_power_W", "mean_load_power_W",
                "mean_dissipated_power_W"):
        assert a.summary[key] == pytest.approx(b.summary[key], rel=1e-6), key
    np.testing.assert_allclose(a["gap"], b["gap"], rtol=0, atol=1e-9)
    # the ledger lists the new terms and the total includes them
    d = a.ledger.as_dict()
    assert d["eddy_dissipation_J"] == a.ledger.eddy and d["friction_dissipation_J"] == a.ledger.friction
    total = a.summary["mean_dissipated_power_W"]
    parts = sum(a.summary[k] for k in ("mean_mechanical_power_W", "mean_electrical_power_W", "mean_eddy_power_W",
                                       "mean_friction_power_W"))
    assert total == pytest.approx(parts, rel=1e-12)


def test_ledger_closes_quarter_car_and_reference_agrees():
    from magspring.excitation.iso8608 import iso8608_profile

    car = ms.QuarterCar.from_preset("medium-car", device=varied())
    road = ms.Sinusoid(frequency=2.5, displacement=0.015)
    a = ms.simulate(car, road, 2.0, method="dp54", rtol=1e-8, settle=0.5)
    b = ms.simulate(car, road, 2.0, method="reference", rtol=1e-8, settle=0.5)
    for r in (a, b):
        assert r.status == "ok" and r.ledger.residual_rel <= 1e-6
        assert r.ledger.friction > 0 and r.ledger.eddy > 0
    for key in ("mean_eddy_power_W", "mean_friction_power_W", "mean_electrical_power_W"):
        assert a.summary[key] == pytest.approx(b.summary[key], rel=1e-6), key
    # a random road on the fixed-step RK4 path (the sweep's): the ledger closes as for the plain car on the same road
    # (tests/test_quarter_car.py::test_energy_ledger_closes_on_iso_profile_with_tyre_damping)
    prof = iso8608_profile("C", length=600.0, dx=0.05, seed=4)
    r = ms.simulate(car, prof.at_speed(80, unit="km/h"), 20.0, settle=1.0, store=False)
    assert r.status == "ok" and r.summary["mean_friction_power_W"] > 0
    assert r.ledger.residual_rel < 1e-5


def den_hartog_amplitude(r: float, beta: float) -> float:
    """Non-sticking steady amplitude of ``m x'' + k x + F sgn(x') = F0 cos(w t)`` in units of F0/k (Den Hartog,
    "Forced vibrations with combined Coulomb and viscous friction", Trans. ASME APM-53 (1931) 107-115, Eq. 13 with
    no viscous damping): ``sqrt(V^2 - (beta U)^2)``, ``V = 1/(1 - r^2)``, ``U = sin(pi/r) / (r (1 + cos(pi/r)))``,
    ``r = w / w_n``, ``beta = F / F0``."""
    v = 1.0 / (1.0 - r * r)
    u = math.sin(math.pi / r) / (r * (1.0 + math.cos(math.pi / r)))
    return math.sqrt(v * v - (beta * u) ** 2)


@pytest.mark.parametrize("r", [0.8, 1.2])
def test_coulomb_oscillator_on_a_shaker_reaches_den_hartog(r):
    """A linear spring mass (no magnet) on a shaker with constant Coulomb friction F = 0.3 m a (no stops)."""
    m, fn, acc, beta = 1.0, 1.0, 1.0, 0.3
    spring = PolynomialSpring.linear(mass=m, frequency=fn)
    dev = DeviceTables(gap=np.linspace(0.0, 2.0, 3), friction=np.full(3, beta * m * acc), v_reg=1e-4)
    sysm = ms.PhysicalModel(spring=spring, mass=m, travel=2.0, static_gap=1.0, device=dev)
    f = r * fn
    n_cyc = 40
    res = ms.simulate(sysm, ms.Sinusoid(frequency=f, amplitude=acc), n_cyc / f, settle=(n_cyc - 8) / f,
                      method="dp54", rtol=1e-8, store=False)
    assert res.status == "ok" and res.ledger.residual_rel <= 1e-6
    amp = 0.5 * (res.summary["max_gap_m"] - res.summary["min_gap_m"])
    x_st = m * acc / spring.k1  # F0 / k with F0 = m a (base acceleration as an inertial force)
    assert amp / x_st == pytest.approx(den_hartog_amplitude(r, beta), rel=0.02)
    # without friction the same drive gives the undamped amplitude 1/|1 - r^2|: friction must have mattered
    assert abs(amp / x_st - 1.0 / abs(1 - r * r)) > 0.05 / abs(1 - r * r)


def test_dp54_keeps_its_order_with_friction():
    """With the error control off (huge tolerances) and steps capped at h, the DP5(4) solution (the propagated
    5th-order one) of a stick-slip-prone friction oscillator converges at order ~5 as h halves: the smoothed friction
    is C-infinity (a sign(v) law would drop the order to 1 at every reversal)."""
    m = 1.0
    spring = PolynomialSpring.linear(mass=m, frequency=1.0)
    dev = DeviceTables(gap=np.linspace(0.0, 2.0, 5), friction=np.full(5, 0.05), stiction_ratio=1.5, v_reg=1e-3,
                       v_stribeck=0.01)
    sysm = ms.PhysicalModel(spring=spring, mass=m, travel=2.0, static_gap=1.0, device=dev)
    ps = pack_system(sysm)
    pe = pack_excitation(ms.Sinusoid(frequency=0.5, amplitude=0.5), 2.0)
    from dataclasses import replace

    ps = replace(ps, s0=initial_state(ps, pe))

    def final(h):
        raw = run_dp54(ps, pe, 2.0, rtol=1e3, atol=1e6 * np.ones(ps.n), max_step=h, dt_out=0.5, settle=0.0,
                       store=False, max_steps=10_000_000)
        assert int(raw.info[K.I_STATUS]) == K.ST_OK and raw.info[K.I_NREJ] == 0
        return raw.s_final[[K.S1_X, K.S1_V, int(ps.p[K.P_SFR])]]

    ref = final(2e-3 / 64)
    hs = [2e-3, 1e-3, 5e-4, 2.5e-4]  # the finest error is ~1e-12 of the scale: above round-off
    err = [np.max(np.abs(final(h) - ref) / np.array([1e-2, 1e-2, 1e-3])) for h in hs]
    orders = [math.log2(err[k] / err[k + 1]) for k in range(len(err) - 1)]
    assert min(orders) > 4.5, (err, orders)


def test_batch_mixes_systems_with_and_without_tables():
    dev = ms.PhysicalModel.from_preset("paper-n52", coil=COIL, device=varied())
    plain = ms.PhysicalModel.from_preset("paper-n52", coil=COIL)
    car = ms.QuarterCar.from_preset("medium-car", device=varied())
    road = ms.Sinusoid(frequency=2.0, displacement=0.01)
    pts = [(plain, SINE), (dev, SINE), (car, road), (ms.QuarterCar.from_preset("medium-car"), road)]
    out = run_batch(pts, 2.0, workers=1)
    for (sysm, exc), rb in zip(pts, out, strict=True):
        rs = ms.simulate(sysm, exc, 2.0, store=False)
        for key in ("mean_electrical_power_W", "mean_dissipated_power_W", "rms_body_acceleration_m_s2"):
            assert rb.summary[key] == pytest.approx(rs.summary[key], rel=1e-12), key
        assert ("mean_friction_power_W" in rb.summary) == (sysm.device is not None)
        if sysm.device is not None:
            assert rb.summary["mean_friction_power_W"] == pytest.approx(rs.summary["mean_friction_power_W"],
                                                                        rel=1e-12)


@pytest.mark.parametrize(("kw", "match"), [
    (dict(gap=[0.0, 0.1, 0.3]), "uniform"),
    (dict(gap=[0.0, 0.1, 0.2], k_t=[1.0, 2.0]), "values but the gap grid has 3"),
    (dict(gap=[0.0, 0.1, 0.2], k_t=[0.0, 0.0, 0.0]), "k_t is zero at every node"),
    (dict(gap=[0.0, 0.1, 0.2], c_eddy=[1.0, -1.0, 2.0]), "c_eddy must be >= 0"),
    (dict(gap=[0.0, 0.1, 0.2], friction=[1.0, np.nan, 2.0]), "not finite"),
    (dict(gap=[0.0, 0.1, 0.2], friction=[1.0, -2.0, 2.0]), "friction must be >= 0"),
    (dict(gap=[0.0, 0.1, 0.2], v_reg=2e-3), "v_reg must be <= 1e-3"),
    (dict(gap=[0.0, 0.1, 0.2], v_reg=0.0), "v_reg"),
    (dict(gap=[0.0, 0.1, 0.2], stiction_ratio=0.9), "stiction_ratio"),
    (dict(gap=[0.0, 0.1, 0.2], v_stribeck=5e-4), "v_stribeck"),
    (dict(gap=[0.0]), "at least 2 nodes"),
])
def test_device_tables_validation(kw, match):
    with pytest.raises(InputError, match=match):
        DeviceTables(**kw)


def test_device_tables_must_cover_the_travel_and_need_a_coil_for_kt():
    short = DeviceTables(gap=np.linspace(0.0, 0.9 * L, 5), friction=np.ones(5))
    with pytest.raises(InputError, match="must cover the travel"):
        ms.PhysicalModel.from_preset("paper-n52", device=short)
    with pytest.raises(InputError, match="needs a coil"):
        ms.PhysicalModel.from_preset("paper-n52", transducer="ratio",
                                     device=DeviceTables(gap=Y, k_t=np.full(Y.size, 50.0)))
    with pytest.raises(InputError, match="DeviceTables"):
        ms.QuarterCar.from_preset("medium-car", device={"gap": Y})


def test_device_tables_equality_and_interpolant():
    a, b = varied(), varied()
    assert a == b and hash(a) == hash(b) and a != varied(stiction_ratio=1.2)
    assert (ms.PhysicalModel.from_preset("paper-n52", coil=COIL, device=a)
            == ms.PhysicalModel.from_preset("paper-n52", coil=COIL, device=b))
    # the kernels' Hermite panels reproduce the shape-preserving interpolant the tables define
    ps = pack_system(ms.PhysicalModel.from_preset("paper-n52", coil=COIL, device=a))
    yq = np.linspace(0.0, L, 997)
    for name in ("k_t", "c_eddy"):
        got = [K.device_terms(float(y), 0.0, ps.p, ps.tab)[0 if name == "k_t" else 1] for y in yq]
        np.testing.assert_allclose(got, a.evaluate(name, yq), rtol=1e-12, atol=1e-12)
    ff = [K.device_terms(float(y), 0.3, ps.p, ps.tab)[2] for y in yq]
    np.testing.assert_allclose(ff, a.friction_force(yq, 0.3), rtol=1e-12)
    # friction opposes the motion and peaks (stiction) at speeds of a few v_reg
    v = np.array([-0.5, -0.003, 0.003, 0.5])
    f = a.friction_force(L / 2, v)
    assert np.all(f * v < 0) and abs(f[2]) > abs(f[3])


def _stick_slip(r: float, beta: float, v_reg: float, periods: int = 60, last: int = 10):
    """Kernel (smoothed friction) and event-driven reference (exact sticking) on the same shaker case."""
    from magspring.physics.coulomb import coulomb_oscillator

    m, fn, acc = 1.0, 1.0, 1.0
    w, k = 2 * math.pi * fn * r, (2 * math.pi * fn) ** 2
    T = 2 * math.pi / w
    F = beta * m * acc
    ref = coulomb_oscillator(m, k, F, m * acc, w, t_end=periods * T)
    sel = ref.t >= (periods - last) * T
    stops = ref.stops[ref.stops[:, 0] >= (periods - last) * T]
    spring = PolynomialSpring.linear(mass=m, frequency=fn)
    dev = DeviceTables(gap=np.linspace(0.0, 2.0, 3), friction=np.full(3, F), v_reg=v_reg)
    sysm = ms.PhysicalModel(spring=spring, mass=m, travel=2.0, static_gap=1.0, device=dev)
    res = ms.simulate(sysm, ms.Sinusoid(frequency=r * fn, amplitude=acc), periods * T,
                      settle=(periods - last) * T, method="dp54", rtol=1e-9, output_rate=2000 * r)
    s2 = res.time >= (periods - last) * T
    return dict(
        amp=0.5 * (res.summary["max_gap_m"] - res.summary["min_gap_m"]),
        amp_ref=0.5 * (ref.x[sel].max() - ref.x[sel].min()),
        p=res.summary["mean_friction_power_W"],
        p_ref=F * np.sum(np.abs(np.diff(ref.x[sel]))) / (last * T),  # F times the distance slid, per second
        stop_ref=float(np.sum(stops[:, 1] - stops[:, 0])) / (last * T),
        slow=float(np.mean(np.abs(res["velocity"][s2]) < 20 * v_reg)),
        residual=res.ledger.residual_rel)


def test_smoothed_friction_against_the_event_driven_reference_in_the_stick_slip_region():
    """Inside the stick-slip region (w/w_n = 2, F/F0 = 0.7: no non-sticking solution; the reference sticks for 18 %
    of each period) the kernel's smoothed friction creeps where the reference sticks: |v| stays below 20 v_reg for
    at least the reference's sticking time, and amplitude and friction loss converge to the reference's as v_reg
    falls (measured: +13.6 % at 1 mm/s, +1.8 % at 0.1 mm/s; the error is set by v_reg against the motion's peak
    velocity, here ~22 mm/s). Below resonance (w/w_n = 0.5, F/F0 = 0.5; sticks 17.5 %) it is within 1 %."""
    coarse, fine = _stick_slip(2.0, 0.7, 1e-3), _stick_slip(2.0, 0.7, 1e-4)
    assert fine["stop_ref"] == pytest.approx(0.18, abs=0.01)  # the reference stops (H3's case: 2 x 0.090 T)
    for c in (coarse, fine):
        assert c["residual"] <= 1e-6
        assert c["slow"] >= c["stop_ref"]  # creeping (|v| < 20 v_reg) at least while the reference sticks
    err = {name: (abs(c["amp"] / c["amp_ref"] - 1), abs(c["p"] / c["p_ref"] - 1)) for name, c in
           (("coarse", coarse), ("fine", fine))}
    assert max(err["fine"]) < 0.03
    assert err["fine"][0] < err["coarse"][0] / 4 and err["fine"][1] < err["coarse"][1] / 4  # converges with v_reg
    low = _stick_slip(0.5, 0.5, 1e-4)
    assert low["stop_ref"] > 0.1 and low["slow"] >= low["stop_ref"]
    assert low["amp"] == pytest.approx(low["amp_ref"], rel=0.01)
    assert low["p"] == pytest.approx(low["p_ref"], rel=0.01)
