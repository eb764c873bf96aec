"""The compiled DOP853 integrator (method="dop853") against truth: its tableau against scipy's, closed-form linear
solutions, the orders of the step (8) and of the dense output (7), scipy's DOP853 on the paper, physical and
quarter-car models, the energy ledger, contact located to round-off, the statuses, and method="auto"."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.integrate._ivp import dop853_coefficients as SC

import magspring as ms
from conftest import linear_model, linear_response
from magspring.solve import kernels as K
from magspring.solve.api import auto_method
from magspring.solve.compiled_dop import run_dop853
from magspring.solve.kernels import dop853 as D
from magspring.solve.packing import initial_state, pack_excitation, pack_system
from magspring.solve.reference import _Model


# --- the tableau is Hairer's dop853, as scipy has it ----------------------------------------------------------------
def test_tableau_matches_scipy_dop853_coefficients():
    a = np.zeros((16, 16))
    for i in range(2, 17):
        for j in range(1, i):
            v = getattr(D, f"A{i}{j}", None)
            if v is not None:
                a[i - 1, j - 1] = v
    b = np.array([getattr(D, f"B{j}", 0.0) for j in range(1, 13)])
    a[12, :12] = b  # the FSAL stage is evaluated at the solution
    np.testing.assert_array_equal(a, SC.A)
    c = np.array([0.0] + [getattr(D, f"C{i}", 1.0) for i in range(2, 17)])
    np.testing.assert_array_equal(c, SC.C)
    e5 = np.array([getattr(D, f"ER{j}", 0.0) for j in range(1, 14)])
    np.testing.assert_array_equal(e5, SC.E5)
    e3 = np.zeros(13)
    e3[:12] = b
    e3[0] -= D.BHH1
    e3[8] -= D.BHH2
    e3[11] -= D.BHH3
    np.testing.assert_array_equal(e3, SC.E3)
    d = np.array([[getattr(D, f"D{r}{j}", 0.0) for j in range(1, 17)] for r in range(4, 8)])
    np.testing.assert_array_equal(d, SC.D)
    # order conditions of the weights: sum b = 1, sum b c^k = 1/(k+1) up to k = 7
    np.testing.assert_allclose([b @ SC.C[:12] ** k for k in range(8)], [1 / (k + 1) for k in range(8)], rtol=1e-13)


# --- one step on y'' = -y: local errors of the solution (order 8) and of the dense output (order 7) -----------------
def _one_step(h):
    """One DOP853 step from (cos 0, -sin 0) on y' = (y1, -y0) with the kernel's own stage, solution and dense-output
    functions (their Python versions); returns the step's error and the dense output's largest error [-]."""
    y = np.array([1.0, 0.0])
    k = np.zeros((16, 2))

    def f(s):
        return np.array([s[1], -s[0]])

    k[0] = f(y)
    ys = np.zeros(2)
    for st in range(1, 12):
        D._stage_input.py_func(st, y, k, h, ys)
        k[st] = f(ys)
    ynew = np.zeros(2)
    err = D._solution_and_error.py_func(y, k, h, np.full(2, 1e-3), 1e-3, ynew)
    assert np.isfinite(err)
    k[12] = f(ynew)
    for st in (13, 14, 15):
        D._stage_input.py_func(st, y, k, h, ys)
        k[st] = f(ys)
    r = np.zeros((7, 2))
    D._dense_coefficients.py_func(y, ynew, k, h, r)
    e_step = np.max(np.abs(ynew - [math.cos(h), -math.sin(h)]))
    e_dense = 0.0
    out = np.zeros(2)
    for th in np.linspace(0.05, 0.95, 19):
        D._dense8.py_func(y, r, th, out)
        e_dense = max(e_dense, np.max(np.abs(out - [math.cos(th * h), -math.sin(th * h)])))
    return e_step, e_dense


def test_one_step_local_errors_have_orders_8_and_7():
    hs = np.array([0.8, 0.4, 0.2])
    errs = np.array([_one_step(h) for h in hs])
    step_slope = np.diff(np.log(errs[:, 0])) / np.diff(np.log(hs))
    dense_slope = np.diff(np.log(errs[:, 1])) / np.diff(np.log(hs))
    assert np.all(step_slope > 8.6), (errs, step_slope)  # local error h^9: order 8
    assert np.all(dense_slope > 7.6), (errs, dense_slope)  # local error h^8: order 7
    assert np.all(dense_slope < 8.6)  # ... and no better: it is the 7th-order extension, not the step


# --- closed forms ---------------------------------------------------------------------------------------------------
def _errors(h, rate):
    """Largest error over the output samples, and the error at the end (the last step ends at t_end exactly) [m]."""
    exc = ms.Sinusoid(frequency=2.0, amplitude=3.0)
    r = ms.simulate(linear_model(), exc, 2.0, method="dop853", max_step=h, rtol=0.5, atol=1e3, output_rate=rate)
    assert r.stats["rejected_steps"] == 0 and r.stats["steps"] <= round(2.0 / h) + 8  # max_step sets the steps
    e = np.abs(r["gap"] - 5.0 - linear_response(r.time, 3.0, 2 * math.pi * 2.0))
    assert r.time[-1] == 2.0
    return float(np.max(e)), float(e[-1])


def test_global_convergence_order_8_against_closed_form():
    hs = np.array([0.04, 0.02, 0.01])
    errs = [_errors(h, 1.0)[1] for h in hs]
    slopes = np.diff(np.log(errs)) / np.diff(np.log(hs))
    assert np.all(slopes > 7.5), (errs, slopes)
    assert errs[-1] < 1e-11


def test_dense_output_error_is_order_7_and_below_the_steps_tolerance():
    # samples between the steps' ends: the dense output's error on top of the global error
    hs = np.array([0.04, 0.02])
    errs = [_errors(h, 7.3 / h)[0] for h in hs]
    slope = math.log(errs[0] / errs[1]) / math.log(2.0)
    assert slope > 6.7, (errs, slope)
    assert errs[-1] < 1e-9


def test_linear_oscillator_matches_closed_form_at_default_tolerance():
    exc = ms.Sinusoid(frequency=1.7, amplitude=2.0)
    r = ms.simulate(linear_model(), exc, 4.0, method="dop853")
    assert r.status == "ok" and r.method == "dop853"
    x = r["gap"] - 5.0
    np.testing.assert_allclose(x, linear_response(r.time, 2.0, 2 * math.pi * 1.7), rtol=0, atol=1e-9)


# --- scipy's DOP853 on the same ODE -----------------------------------------------------------------------------------
def _packed(sysm, exc, dur):
    """The packed system (with its initial state) and excitation of a run, and the reference path's Python
    right-hand side of the same ODE."""
    psys = pack_system(sysm)
    pexc = pack_excitation(exc, dur)
    psys = replace(psys, s0=initial_state(psys, pexc))
    return psys, pexc, _Model(psys, pexc)


@pytest.mark.parametrize("system", ["paper", "physical", "quarter-car"])
@pytest.mark.parametrize("rtol", [1e-6, 1e-9])
def test_agrees_with_scipy_dop853(system, rtol):
    sysm = {"paper": lambda: ms.PaperModel.from_preset("paper-n52", radicand_rule="abs"),
            "physical": lambda: ms.PhysicalModel.from_preset("paper-n52"),
            "quarter-car": lambda: ms.QuarterCar.from_preset("medium-car", device=None)}[system]()
    exc = ms.Sinusoid(frequency=3.0, amplitude=4.0)
    dur = 2.0
    a = ms.simulate(sysm, exc, dur, rtol=rtol, method="dop853")
    ref = ms.simulate(sysm, exc, dur, rtol=1e-13, method="dop853")
    assert a.status == ref.status == "ok"
    psys, _pexc, mdl = _packed(sysm, exc, dur)
    sol = solve_ivp(mdl.rhs, (0.0, dur), psys.s0.copy(), method="DOP853", rtol=rtol, atol=np.asarray(a.stats["atol"]),
                    t_eval=a.time)
    assert sol.status == 0
    gap = psys.y0 + (sol.y[0] if psys.model == K.MODEL_1DOF else sol.y[0] - sol.y[2])
    scale = np.max(np.abs(ref["gap"] - ref["gap"][0]))
    err_ms = np.max(np.abs(a["gap"] - ref["gap"]))
    err_sc = np.max(np.abs(gap - ref["gap"]))
    # same method, same tolerances: the same accuracy (the controllers differ: PI here, I in scipy). The tabulated
    # force of the physical model is a cubic spline whose higher derivatives jump at its nodes: there the error
    # depends on where the steps fall (either solver may be 15x the other's), so only the bound at the tolerance
    # applies
    assert err_ms <= 50 * rtol * scale, (err_ms, rtol * scale)
    if system != "physical":
        assert err_ms <= 3.0 * err_sc + 1e-13, (err_ms, err_sc)
    # ... for about the same number of evaluations (scipy evaluates the dense output's three extra stages on every
    # step, this kernel only on the steps that hold a sample: here every step but the first few)
    assert 0.6 < a.stats["function_evaluations"] / sol.nfev < 1.4


# --- energy ledger --------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("model", ["physical", "paper"])
def test_energy_ledger_closes_as_with_dp54(model):
    sysm = ms.PhysicalModel.from_preset("paper-n52") if model == "physical" else ms.PaperModel.from_preset("paper-n52")
    exc = ms.Sinusoid(frequency=4.0, amplitude=5.0)
    r = ms.simulate(sysm, exc, 10.0, settle=2.0, method="dop853")
    assert r.status == "ok"
    assert r.ledger.residual_rel <= 1e-6  # the bound tests/test_engine.py sets for DP5(4)
    assert r.ledger.input_work > 0 and r.ledger.dissipated > 0
    d = ms.simulate(sysm, exc, 10.0, settle=2.0, method="dp54")
    assert r.summary["mean_electrical_power_W"] == pytest.approx(d.summary["mean_electrical_power_W"], rel=1e-6)


def test_energy_ledger_closes_with_coil_inductance_and_bump_stops():
    coil = ms.Coil(k_t=75.0, r_coil=2.0, r_load=2.0, inductance=0.02)
    spring = ms.get_preset("paper-n52").spring
    sysm = ms.PhysicalModel(spring=spring, mass=400.0, c_mech=200.0, coil=coil,
                            bump_stop=ms.BumpStop(stiffness=5e5, clearance=0.08, damping=800.0))
    r = ms.simulate(sysm, ms.Sinusoid(frequency=1.5, amplitude=9.0), 6.0, method="dop853")
    assert r.summary["bump_stop_first_s"] is not None
    assert r.ledger.bump_stops > 0
    assert r.ledger.residual_rel <= 1e-6


# --- events and statuses --------------------------------------------------------------------------------------------
def test_contact_is_located_to_round_off_like_scipy_events():
    sysm = ms.PhysicalModel.from_preset("paper-n52")
    exc = ms.Sinusoid(frequency=1.0, amplitude=40.0)
    a = ms.simulate(sysm, exc, 5.0, method="dop853")
    b = ms.simulate(sysm, exc, 5.0, method="reference")
    assert a.status == b.status == "contact"
    assert a.summary["contact_time_s"] == pytest.approx(b.summary["contact_time_s"], rel=1e-9)
    assert a.summary["contact_speed_m_per_s"] == pytest.approx(b.summary["contact_speed_m_per_s"], rel=1e-6)
    assert a.summary["contact_side"] == b.summary["contact_side"]
    assert a.time[-1] <= a.summary["contact_time_s"] + 1e-12
    assert np.all(a["gap"] >= 0) and np.all(a["gap"] <= sysm.spring.travel)
    # the bisection on the dense output ends within round-off of the crossing: the final gap is zero to ~1e-14 m
    psys = pack_system(sysm)
    pexc = pack_excitation(exc, 5.0)
    psys = replace(psys, s0=initial_state(psys, pexc))
    raw = run_dop853(psys, pexc, 5.0, rtol=1e-8, atol=1e-11 * psys.scales, max_step=math.inf, dt_out=1 / 256,
                     settle=0.0, store=False, max_steps=10**7)
    assert raw.info[K.I_STATUS] == K.ST_CONTACT
    gap_end = psys.y0 + raw.s_final[0]
    side_gap = gap_end if raw.info[K.I_EVENT_SIDE] < 0 else float(psys.p[K.P_L]) - gap_end
    assert -1e-14 < side_gap <= 0.0


def test_radicand_stop_rule_and_max_steps():
    stop = ms.simulate(ms.PaperModel.from_preset("paper-n52"), ms.Sinusoid(frequency=1.0, amplitude=30.0), 5.0,
                       method="dop853")
    d = ms.simulate(ms.PaperModel.from_preset("paper-n52"), ms.Sinusoid(frequency=1.0, amplitude=30.0), 5.0,
                    method="dp54")
    assert stop.status == d.status == "radicand-negative"
    assert stop.summary["radicand_negative_time_s"] == pytest.approx(d.summary["radicand_negative_time_s"], rel=1e-7)
    r = ms.simulate(ms.PhysicalModel.from_preset("paper-n52"), ms.Sinusoid(frequency=2.0, amplitude=1.0), 5.0,
                    method="dop853", max_steps=7)
    assert r.status == "max-steps" and r.stats["steps"] == 7


def test_dense_output_only_on_steps_that_hold_a_sample():
    # a 1 Hz output on a 10 Hz response: most steps hold no sample and cost 12 evaluations, not 15
    sysm = ms.PaperModel.from_preset("paper-n52", radicand_rule="abs")
    exc = ms.Sinusoid(frequency=10.0, amplitude=10.0)
    r = ms.simulate(sysm, exc, 5.0, method="dop853", output_rate=1.0, rtol=1e-8)
    s = r.stats
    n_dense = (s["function_evaluations"] - 2 - 12 * s["steps"] - 11 * s["rejected_steps"]) / 3
    assert n_dense == int(n_dense) and 1 <= n_dense <= r.time.size
    dense = ms.simulate(sysm, exc, 5.0, method="dop853", rtol=1e-8)
    ds = dense.stats
    n_dense = (ds["function_evaluations"] - 2 - 12 * ds["steps"] - 11 * ds["rejected_steps"]) / 3
    assert ds["steps"] - 5 <= n_dense <= ds["steps"]  # every step samples but the first (tiny) ones
    np.testing.assert_allclose(r["gap"], dense["gap"][:: round(1.0 / dense.stats["output_interval_s"])], atol=1e-12)


# --- method="auto" --------------------------------------------------------------------------------------------------
def test_auto_picks_dop853_only_for_sinusoids_on_smooth_systems_at_tight_tolerances():
    paper = pack_system(ms.PaperModel.from_preset("paper-n52", radicand_rule="abs"))
    phys = pack_system(ms.PhysicalModel.from_preset("paper-n52"))
    lin = pack_system(linear_model())
    sine = ms.Sinusoid(frequency=10.0, amplitude=10.0)
    assert auto_method(sine, paper, 1e-8) == "dop853"
    assert auto_method(sine, paper, 1e-6) == "dop853"
    assert auto_method(sine, lin, 1e-8) == "dop853"
    assert auto_method(sine, paper, 1e-4) == "dp54"
    assert auto_method(sine, phys, 1e-8) == "dp54"  # tabulated force: higher derivatives jump at the nodes
    rec = ms.WhiteNoise(psd=0.05, band=50.0, seed=3, sample_rate=200.0).sample(1.0)
    assert auto_method(rec, paper, 1e-8) == "rk4"
    r = ms.simulate(ms.PaperModel.from_preset("paper-n52", radicand_rule="abs"), sine, 1.0)
    assert r.method == "dop853"
