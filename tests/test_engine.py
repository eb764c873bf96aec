"""The simulation engine against truth: scipy's RK45, closed-form linear solutions, convergence orders, energy
conservation, the white-noise power law, contact detection and input validation."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from scipy import signal

import magspring as ms
from conftest import M, linear_model, linear_response
from magspring.metrics.bound import white_noise_bound


# --- compiled DP5(4) is scipy's RK45, step for step -------------------------------------------------------------
@pytest.mark.parametrize("system", ["physical", "paper", "linear"])
@pytest.mark.parametrize("rtol", [1e-3, 1e-6, 1e-9])
def test_dp54_reproduces_scipy_rk45_step_for_step(system, rtol):
    sysm = {"physical": lambda: ms.PhysicalModel.from_preset("paper-n52"),
            "paper": lambda: ms.PaperModel.from_preset("paper-n52"),
            "linear": linear_model}[system]()
    exc = ms.Sinusoid(frequency=3.0, amplitude=2.0)
    a = ms.simulate(sysm, exc, 2.0, rtol=rtol, method="dp54")
    b = ms.simulate(sysm, exc, 2.0, rtol=rtol, method="reference")
    assert a.status == b.status == "ok"
    # same number of right-hand-side evaluations: same initial step, same accepted and rejected steps
    assert a.stats["function_evaluations"] == b.stats["function_evaluations"]
    scale = np.max(np.abs(b["gap"] - b["gap"][0])) + 1e-300
    np.testing.assert_allclose(a["gap"], b["gap"], rtol=0, atol=1e-10 * scale + 1e-15)
    np.testing.assert_allclose(a["velocity"], b["velocity"], rtol=1e-9, atol=1e-12)
    assert a.summary["mean_electrical_power_W"] == pytest.approx(b.summary["mean_electrical_power_W"], rel=1e-8)


def test_rk4_on_sampled_input_matches_reference():
    sysm = ms.PhysicalModel.from_preset("paper-n52", transducer="ratio")  # constant c_e: the integrator's test
    rec = ms.WhiteNoise(psd=0.05, band=50.0, seed=3, sample_rate=200.0).sample(1.0)
    a = ms.simulate(sysm, rec, 1.0, method="rk4", step=rec.dt / 4, output_rate=200.0)
    b = ms.simulate(sysm, rec, 1.0, method="reference", rtol=1e-10, max_step=rec.dt / 4, output_rate=200.0)
    np.testing.assert_allclose(a["gap"], b["gap"], rtol=0, atol=1e-9)


# --- convergence orders on a linear oscillator with a closed form -------------------------------------------------
def _max_error(method, h):
    exc = ms.Sinusoid(frequency=2.0, amplitude=3.0)
    kw = dict(method="rk4", step=h) if method == "rk4" else dict(method="dp54", max_step=h, rtol=0.5, atol=1e3)
    r = ms.simulate(linear_model(), exc, 2.0, output_rate=1.0 / h, **kw)
    x = r["gap"] - 5.0
    return np.max(np.abs(x - linear_response(r.time, 3.0, 2 * math.pi * 2.0)))


@pytest.mark.parametrize("method, order", [("rk4", 4), ("dp54", 5)])
def test_convergence_order_against_closed_form(method, order):
    hs = [0.02, 0.01, 0.005]
    errs = [_max_error(method, h) for h in hs]
    slopes = np.diff(np.log(errs)) / np.diff(np.log(hs))
    assert np.all(slopes > order - 0.35), (errs, slopes)
    assert errs[-1] < 1e-5


def test_linear_oscillator_matches_closed_form_at_default_tolerance():
    exc = ms.Sinusoid(frequency=1.7, amplitude=2.0)
    r = ms.simulate(linear_model(), exc, 4.0)
    x = r["gap"] - 5.0
    np.testing.assert_allclose(x, linear_response(r.time, 2.0, 2 * math.pi * 1.7), rtol=0, atol=1e-9)


def test_small_amplitude_magnetic_spring_follows_linear_frequency_response():
    sysm = ms.PhysicalModel.from_preset("paper-n52", transducer="ratio")  # linear limit of a constant c_e (no friction)
    k = float(sysm.spring.stiffness(sysm.equilibrium_gap))
    c = sysm.total_damping
    for f in (0.5, 1.86, 5.0):
        w = 2 * math.pi * f
        a = 1e-4  # tiny: the nonlinearity is negligible
        r = ms.simulate(sysm, ms.Sinusoid(frequency=f, amplitude=a), 12.0, settle=8.0)
        amp = 0.5 * (r.summary["max_gap_m"] - r.summary["min_gap_m"])
        expect = M * a / abs(k - M * w * w + 1j * c * w)
        assert amp == pytest.approx(expect, rel=2e-3)
        # mean electrical power of the linear limit: 0.5 c_e w^2 |X|^2
        p_lin = 0.5 * sysm.electrical_damping * w * w * expect**2
        assert r.summary["mean_electrical_power_W"] == pytest.approx(p_lin, rel=5e-3)


# --- energy ledger ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("model", ["physical", "paper"])
def test_energy_ledger_closes_on_sinusoid(model):
    sysm = ms.PhysicalModel.from_preset("paper-n52") if model == "physical" else ms.PaperModel.from_preset("paper-n52")
    r = ms.simulate(sysm, ms.Sinusoid(frequency=4.0, amplitude=5.0), 10.0, settle=2.0)
    assert r.status == "ok"
    assert r.ledger.residual_rel <= 1e-6
    assert r.ledger.input_work > 0 and r.ledger.dissipated > 0


def test_energy_ledger_closes_with_coil_inductance_and_bump_stops():
    coil = ms.Coil(k_t=75.0, r_coil=2.0, r_load=2.0, inductance=0.02)
    spring = ms.get_preset("paper-n52").spring
    sysm = ms.PhysicalModel(spring=spring, mass=400.0, c_mech=200.0, coil=coil,
                            bump_stop=ms.BumpStop(stiffness=5e5, clearance=0.08, damping=800.0))
    r = ms.simulate(sysm, ms.Sinusoid(frequency=1.5, amplitude=9.0), 6.0)
    assert r.summary["bump_stop_first_s"] is not None  # the stop was hit
    assert r.ledger.bump_stops > 0
    assert r.ledger.residual_rel <= 1e-6


def test_energy_ledger_on_noise_converges_at_fourth_order():
    sysm = ms.PhysicalModel.from_preset("paper-n52")
    rec = ms.WhiteNoise.from_g2(9.8e-4, 2000.0, seed=2).sample(5.0)
    res = [ms.simulate(sysm, rec, 5.0, store=False, step=rec.dt / s).ledger.residual_rel for s in (1, 2)]
    assert res[0] < 2e-4  # default step (the sample interval): integration error of the ledger, stated
    assert res[1] < res[0] / 10  # RK4: a factor 16 per halving


def test_white_noise_mean_dissipation_equals_m_g_over_4():
    """Crandall & Mark (1963): a white base acceleration of one-sided PSD G gives mean input power m G / 4 for any
    spring and damping; checked on the nonlinear magnetic spring."""
    sysm = ms.PhysicalModel.from_preset("paper-n52")
    g_psd = 0.0943  # the paper's 9.8e-4 g^2/Hz
    noise = ms.WhiteNoise(psd=g_psd, band=200.0, seed=11)
    r = ms.simulate(sysm, noise, 400.0, store=False, settle=5.0)
    expect = white_noise_bound(mass=400.0, psd=g_psd)
    # statistical tolerance: correlation time ~1/(zeta wn) = 0.29 s -> ~1400 independent samples, std ~4 %
    assert r.summary["mean_dissipated_power_W"] == pytest.approx(expect, rel=0.12)
    assert r.summary["mean_input_power_W"] == pytest.approx(r.summary["mean_dissipated_power_W"], rel=0.01)


# --- contact, radicand rule, non-finite -------------------------------------------------------------------------
def test_contact_is_detected_and_reported_like_scipy_events():
    sysm = ms.PhysicalModel.from_preset("paper-n52")
    exc = ms.Sinusoid(frequency=1.0, amplitude=40.0)
    a = ms.simulate(sysm, exc, 5.0)
    b = ms.simulate(sysm, exc, 5.0, method="reference")
    assert a.status == b.status == "contact"
    assert a.summary["contact_time_s"] == pytest.approx(b.summary["contact_time_s"], rel=1e-9)
    assert a.summary["contact_speed_m_per_s"] == pytest.approx(b.summary["contact_speed_m_per_s"], rel=1e-6)
    assert a.summary["contact_side"] in ("bottom", "top")
    assert "contact" in a.message and "stopped" in a.message
    assert a.time[-1] <= a.summary["contact_time_s"] + 1e-12  # nothing integrated through contact
    assert np.all(a["gap"] >= 0) and np.all(a["gap"] <= sysm.spring.travel)


def test_contact_on_overloaded_spring_with_rk4():
    sysm = ms.PhysicalModel.from_preset("paper-n52")
    rec = ms.SampledSignal.from_arrays(np.arange(0, 3, 1e-3), acceleration=np.full(3000, 60.0))
    r = ms.simulate(sysm, rec, 2.9)
    assert r.status == "contact" and r.summary["contact_side"] == "bottom"
    assert 0 < r.summary["contact_time_s"] < 2.9


def test_paper_radicand_rules():
    base = ms.PaperModel.from_preset("paper-n52")
    exc = ms.Sinusoid(frequency=1.0, amplitude=30.0)
    stop = ms.simulate(base, exc, 5.0)
    assert stop.status == "radicand-negative" and stop.summary["radicand_negative_time_s"] > 0
    for rule in ("abs", "zero"):
        r = ms.simulate(ms.PaperModel.from_preset("paper-n52", radicand_rule=rule), exc, 5.0)
        assert r.status == "ok", r.message
        assert r.meta["radicand_rule"] == rule


def test_paper_eq11_mean_is_negative_for_eq10_as_printed():
    # Eq. 10 adds +a(t) to y''; Eq. 11 is written for +a as the base acceleration: the signs disagree, so the
    # printed Eq. 11 averages to minus the input power
    r = ms.simulate(ms.PaperModel.from_preset("paper-n52"), ms.Sinusoid(frequency=10.0, amplitude=10.0), 20.0,
                    settle=5.0)
    assert r.summary["mean_eq11_power_W"] < 0
    assert r.summary["mean_eq11_power_W"] == pytest.approx(-r.summary["mean_input_power_W"], rel=0.02)


def test_no_nonfinite_values_in_an_ok_result():
    for sysm in (ms.PhysicalModel.from_preset("paper-n52"),
                 ms.PaperModel.from_preset("paper-n52", radicand_rule="abs", force_law="dipole")):
        for a in (0.1, 10.0, 100.0):
            r = ms.simulate(sysm, ms.Sinusoid(frequency=5.0, amplitude=a), 2.0)
            if r.status == "ok":
                for v in r.signals.values():
                    assert np.all(np.isfinite(v))
                for k, v in r.summary.items():
                    if isinstance(v, float):
                        assert math.isfinite(v), k


# --- excitations ------------------------------------------------------------------------------------------------
def test_white_noise_psd_and_rms_match_request():
    noise = ms.WhiteNoise.from_g2(9.8e-4, 2000.0, seed=5)
    rec = noise.sample(60.0)
    g0 = 9.8e-4 * 9.80665**2
    assert np.std(rec.acceleration) == pytest.approx(math.sqrt(g0 * 2000.0), rel=0.01)
    f, pxx = signal.welch(rec.acceleration, fs=1 / rec.dt, nperseg=4096)  # one-sided, per Hz
    band = (f > 20) & (f < 1900)
    assert np.mean(pxx[band]) == pytest.approx(g0, rel=0.02)
    assert np.mean(pxx[f > 2100]) < 1e-3 * g0


def test_noise_is_deterministic_for_a_seed():
    a = ms.WhiteNoise(psd=1.0, band=10.0, seed=4).sample(2.0).acceleration
    b = ms.WhiteNoise(psd=1.0, band=10.0, seed=4).sample(2.0).acceleration
    c = ms.WhiteNoise(psd=1.0, band=10.0, seed=5).sample(2.0).acceleration
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)


def test_sinusoid_displacement_form():
    s = ms.Sinusoid(frequency=2.0, displacement=0.01)
    assert s.accel_amplitude == pytest.approx(0.01 * (4 * math.pi) ** 2)
    t = np.linspace(0, 1, 11)
    np.testing.assert_allclose(s.displacement_at(t), -0.01 * np.cos(4 * math.pi * t))


def test_iso_weighted_acceleration_of_steady_sinusoid():
    from magspring.metrics.comfort import wk_weighting

    sysm = linear_model()
    f = 4.0
    r = ms.simulate(sysm, ms.Sinusoid(frequency=f, amplitude=1.0), 20.0, settle=10.0, output_rate=1000.0)
    body_amp = 0.5 * (np.max(r["body_acceleration"][-1000:]) - np.min(r["body_acceleration"][-1000:]))
    assert r.summary["a_w_m_s2"] == pytest.approx(body_amp * wk_weighting(f) / math.sqrt(2), rel=2e-3)
    assert r.summary["iso_comfort_band"]
    assert r.summary["paper_comfort_band"]


# --- bad input --------------------------------------------------------------------------------------------------
SYS = ms.PhysicalModel.from_preset("bench")


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: ms.simulate(SYS, ms.Sinusoid(frequency=1, amplitude=1), -1.0), "duration must be > 0"),
        (lambda: ms.simulate(SYS, ms.Sinusoid(frequency=1, amplitude=1), 1.0, method="euler"), "valid values"),
        (lambda: ms.Sinusoid(frequency=0.0, amplitude=1.0), "frequency must be > 0"),
        (lambda: ms.Sinusoid(frequency=-2.0, amplitude=1.0), "frequency must be > 0"),
        (lambda: ms.Sinusoid(frequency=2.0), "exactly one of amplitude"),
        (lambda: ms.WhiteNoise(psd=0.0, band=10, seed=1), "psd must be > 0"),
        (lambda: ms.WhiteNoise(psd=-1.0, band=10, seed=1), "psd must be > 0"),
        (lambda: ms.WhiteNoise(psd=1.0, band=100, seed=1, sample_rate=150.0), "Nyquist"),
        (lambda: ms.WhiteNoise(psd=1.0, band=10, seed="x"), "seed must be"),
        (lambda: ms.simulate(SYS, ms.WhiteNoise(psd=1.0, band=2000, seed=1), 1.0, output_rate=1000.0), "Nyquist"),
        (lambda: ms.SampledSignal(dt=0.01, acceleration=np.ones(5), velocity=np.ones(4)), "mismatched lengths"),
        (lambda: ms.SampledSignal(dt=0.01), "needs acceleration"),
        (lambda: ms.SampledSignal(dt=0.01, acceleration=[1.0, np.nan, 2.0]), "non-finite"),
        (lambda: ms.SampledSignal.from_arrays([0, 1, 3], acceleration=[1, 2, 3]), "not uniformly sampled"),
        (lambda: ms.SampledSignal.from_arrays([0, 1, 2], acceleration=[1, 2]), "shape"),
        (lambda: ms.simulate(SYS, ms.SampledSignal(dt=0.01, acceleration=np.ones(11)), 5.0), "covers 0.1 s"),
        (lambda: ms.simulate(SYS, "sine", 1.0), "excitation must be"),
        (lambda: ms.simulate(object(), ms.Sinusoid(frequency=1, amplitude=1), 1.0), "cannot simulate"),
        (lambda: ms.simulate(SYS, ms.Sinusoid(frequency=1, amplitude=1), 1.0, settle=2.0), "settle"),
        (lambda: ms.simulate(SYS, ms.Sinusoid(frequency=1, amplitude=1), 1.0, rtol=0.0), "rtol must be > 0"),
        (lambda: ms.simulate(SYS, ms.Sinusoid(frequency=1, amplitude=1), 1.0, atol=-1.0), "atol must be > 0"),
        (lambda: ms.PaperModel.from_preset("paper-n52", radicand_rule="ignore"), "valid values"),
        (lambda: ms.PaperModel.from_preset("paper-n52", gravity_sign=0), "gravity_sign"),
        (lambda: ms.PhysicalModel(spring=SYS.spring, mass=-1.0), "mass must be > 0"),
        (lambda: ms.PhysicalModel(spring=SYS.spring, mass=1.0, c_mech=-3.0), "c_mech must be >= 0"),
        (lambda: ms.PhysicalModel(spring=SYS.spring, mass=1.0, c_elec=1.0,
                                  coil=ms.Coil(k_t=1, r_coil=1, r_load=1)), "either c_elec or coil"),
    ],
)
def test_bad_input_gives_clear_errors(call, match):
    with pytest.raises(ms.InputError, match=match):
        call()


def test_result_api_and_exports():
    r = ms.simulate(SYS, ms.Sinusoid(frequency=5, amplitude=1), 1.0)
    df = r.to_dataframe()
    assert "gap [m]" in df.columns and df.index.name == "time [s]"
    ds = r.to_xarray()
    assert ds["gap"].attrs["units"] == "m" and ds.attrs["status"] == "ok"
    with pytest.raises(ms.InputError, match="unknown signal"):
        r["nope"]
    fig = r.plot()
    assert len(fig.axes) >= 3
    assert r.meta["magspring_version"] == ms.__version__


def test_every_kernel_is_compiled_without_reference_counting():
    """The kernels run without numba's NRT (``_nrt=False``): its atomic incref/decref on every array handed between
    the inlined helpers cost the right-hand side 3-5x its arithmetic (measured; see the entry-point comment in
    kernels/drivers.py). A kernel added without it would compile and silently bring that cost back into every loop that
    calls it."""
    import importlib
    import inspect
    import pkgutil
    import re

    from magspring.solve import kernels as K

    # the kernels are a package, one module per job: read them all
    src = "".join(inspect.getsource(importlib.import_module(f"{K.__name__}.{m.name}"))
                  for m in pkgutil.iter_modules(K.__path__))
    decorators = re.findall(r"^@njit\((.*)\)$", src, flags=re.M)
    assert len(decorators) >= 30
    assert [d for d in decorators if "_nrt=False" not in d] == []
    ws = K.workspace(7)
    assert ws.shape == (K.WS_ROWS, K.NOBS)  # the scratch rows the integrators slice (state of 7 < NOBS columns)


def test_jit_cache_is_reused_by_a_second_process(tmp_path):
    """A second process must load the compiled kernels from numba's cache, not recompile them."""
    code = (
        "import json, magspring as ms\n"
        "from magspring.solve import kernels as K\n"
        "r = ms.simulate(ms.PhysicalModel.from_preset('bench'), ms.Sinusoid(frequency=2, amplitude=1), 0.5)\n"
        "r2 = ms.simulate(ms.PhysicalModel.from_preset('bench'), ms.WhiteNoise(psd=1, band=20, seed=1), 0.5)\n"
        "st = {f.py_func.__name__: (sum(f.stats.cache_hits.values()), sum(f.stats.cache_misses.values()))\n"
        "      for f in K.ENTRIES.values() if f.overloads}\n"
        "print(json.dumps(st))\n"
    )
    for _ in range(2):  # the first run may populate the cache; the second must hit it
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=600)
    stats = json.loads(out.stdout.strip().splitlines()[-1])
    assert len(stats) == 2, stats  # the specialised DP5(4) and RK4 entries of the 1-DOF model
    for name, (hits, misses) in stats.items():
        assert hits >= 1 and misses == 0, (name, hits, misses)


def test_paper_two_magnet_system_of_eq2_as_printed_has_no_equilibrium():
    with pytest.raises(ms.PhysicsError, match="no static equilibrium"):
        _ = ms.PaperModel.from_preset("paper-n52", magnets=2).equilibrium_gap
    m = ms.PaperModel.from_preset("paper-n52", magnets=2, gravity_sign=-1, radicand_rule="abs")
    y0 = m.equilibrium_gap
    f = float(ms.magnet_force(y0, radius=0.12, thickness=0.12, model="paper", mu0=1.26e-6))
    assert f == pytest.approx(400.0 * 9.80665, rel=1e-10)
    a = ms.simulate(m, ms.Sinusoid(frequency=2.0, amplitude=1.0), 3.0, method="dp54")  # the scipy-RK45 clone
    b = ms.simulate(m, ms.Sinusoid(frequency=2.0, amplitude=1.0), 3.0, method="reference")
    assert a.stats["function_evaluations"] == b.stats["function_evaluations"]
    assert a.summary["eq9_radicand_negative_fraction"] == 1.0  # Eq. 6 as printed: F_mag < 0 everywhere
    with pytest.raises(ms.InputError, match="magnets must be"):
        ms.PaperModel.from_preset("paper-n52", magnets=1)


# -- issue 14: near contact, display, plotting ------------------------------------------------------------------------
@pytest.fixture(scope="module")
def rough_road_run():
    """The physical quarter car on an ISO 8608 class E road at 130 km/h: completes, but within a millimetre of
    the bottom magnet."""
    from magspring.roads import iso8608_profile

    # the constant-K_t coil of v0.3 (the preset's wound coil loses coupling far from the static gap and touches)
    # on the bare 40 kg wheel, without the device's unsprung parts (the scenario this test was built on)
    car = ms.QuarterCar.from_preset("medium-car", device=None, masses=None, unsprung_mass=40.0)
    road = iso8608_profile("E", length=2000.0, dx=0.05, seed=1).at_speed(130, unit="km/h")
    return ms.simulate(car, road, road.duration)


def test_near_contact_is_flagged_not_reported_plain_ok(rough_road_run):
    r = rough_road_run
    s = r.summary
    assert r.status == "ok"  # the run completed: the status stays ok ...
    assert s["gap_margin_m"] < 1e-3
    assert s["near_contact"] is True and s["near_contact_threshold_m"] == 1e-3  # ... but it is flagged
    # within a millimetre of an N52 magnet the reverse field exceeds H_cj: flagged too (issue 17)
    assert r.flags == ("near-contact", "demagnetisation") and s["near_contact_side"] == "bottom"
    assert s["demag_margin_min"] < 0 and "irreversible demagnetisation expected" in r.message
    assert f"came within {s['gap_margin_m'] * 1e3:.3g} mm of contact" in r.message
    assert f"peak magnet force {s['peak_magnetic_force_N'] / 1e3:.3g} kN" in r.message
    # the peak magnet force is that of the stored samples (the net spring force is monotonic in the gap)
    assert s["peak_magnetic_force_N"] == pytest.approx(np.max(np.abs(r["magnetic_force"])), rel=1e-12)
    assert s["peak_magnetic_force_N"] > 1e4


def test_near_contact_threshold_is_an_argument():
    r = ms.simulate(SYS, ms.Sinusoid(frequency=2.0, amplitude=1.0), 2.0)
    m = r.summary["gap_margin_m"]
    assert r.summary["near_contact"] is False and r.flags == () and "came within" not in r.message
    assert r.summary["peak_magnetic_force_N"] == pytest.approx(np.max(np.abs(r["magnetic_force"])), rel=1e-12)
    r2 = ms.simulate(SYS, ms.Sinusoid(frequency=2.0, amplitude=1.0), 2.0, near_contact=2 * m)
    assert r2.status == "ok" and r2.summary["near_contact"] is True and r2.flags == ("near-contact",)
    with pytest.raises(ms.InputError, match="near_contact"):
        ms.simulate(SYS, ms.Sinusoid(frequency=2.0, amplitude=1.0), 2.0, near_contact=-1.0)


def test_result_repr_is_a_short_summary():
    r = ms.simulate(SYS, ms.Sinusoid(frequency=5, amplitude=1), 1.0)
    text = repr(r)
    lines = text.splitlines()
    assert len(lines) <= 10 and len(text) < 1200, text
    assert lines[0].startswith("SimulationResult: ") and "PhysicalModel" in lines[0]
    assert "sine 5 Hz" in text and "status ok" in text and "mean electrical power" in text
    assert "array(" not in text and "dp54" in text


def test_result_html_is_a_table_with_escaped_strings():
    from dataclasses import replace

    r = ms.simulate(SYS, ms.Sinusoid(frequency=5, amplitude=1), 1.0)
    r = replace(r, meta={**r.meta, "model": "<script>alert(1)</script>"}, message="a & b <i>")
    h = r._repr_html_()
    assert h.startswith("<table") and h.count("<tr>") >= 6 and len(h) < 5000
    assert "<script>" not in h and "&lt;script&gt;alert(1)&lt;/script&gt;" in h
    assert "a &amp; b &lt;i&gt;" in h


def test_plot_is_shown_once_under_a_notebook_kernel(monkeypatch):
    import io
    import types

    import matplotlib.pyplot as plt

    r = ms.simulate(SYS, ms.Sinusoid(frequency=5, amplitude=1), 1.0)
    plt.close("all")
    fig = r.plot()  # a script: a pyplot figure, for plt.show()
    assert fig.number in plt.get_fignums()
    plt.close("all")
    shell = types.SimpleNamespace(kernel=object())
    monkeypatch.setitem(sys.modules, "IPython", types.SimpleNamespace(get_ipython=lambda: shell))
    fig = r.plot()  # a Jupyter kernel: not left open for the inline backend to show a second time
    assert plt.get_fignums() == []
    buf = io.BytesIO()
    fig.savefig(buf, format="png")  # still a working figure
    assert buf.getvalue()[:4] == b"\x89PNG"


def test_quarter_car_default_plot_shows_travel_tyre_load_and_body_acceleration(rough_road_run):
    import matplotlib.pyplot as plt

    fig = rough_road_run.plot(window=(0.0, 1.0))
    labels = [a.get_ylabel().split("\n")[0] for a in fig.axes]
    assert labels[:3] == ["gap", "tyre force", "body acceleration"]
    assert "base acceleration" not in labels and "excitation" not in labels
    plt.close(fig)
