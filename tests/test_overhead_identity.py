"""The engine's low-overhead paths give exactly what the plain computations give (issue 21, "engine speed").

Each fast path of simulate()/build_result is compared with an independent computation: the comfort-band table with
the comfort functions, the winding figures with the Winding methods, the memoised demagnetisation verdict with the
margin computed afresh, the summary's rates and ledger with numpy on the raw run, the content-keyed constants after
the packing is edited, and the frozen results built without ``__init__`` with those built with it.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import magspring as ms
from magspring.metrics.comfort import comfort_band, paper_comfort_band
from magspring.metrics.exposure import ISO_COMFORT_BANDS, PAPER_COMFORT_BANDS
from magspring.result import EnergyLedger, SimulationResult, _frozen
from magspring.solve import assemble, device_summary
from magspring.solve import kernels as K
from magspring.solve.api import _packed_sine, _selection
from magspring.solve.compiled import RawRun, _read_row, run_adaptive, run_rk4
from magspring.solve.packing import initial_state, pack_excitation, pack_system

SINE = ms.Sinusoid(frequency=10.0, amplitude=10.0)


def _band_values(bands) -> list[float]:
    limits = sorted({x for b in bands for x in (b.lower, b.upper) if math.isfinite(x)})
    vals = [0.0, 1e-300, 5e-324, 1e300, 3.7, 0.55, 0.9, 1.3, 2.2]
    for x in limits:
        vals += [x, math.nextafter(x, math.inf), math.nextafter(x, -math.inf) if x > 0 else x]
    vals += list(np.random.default_rng(1).uniform(0.0, 4.0, 300))
    return vals


@pytest.mark.parametrize(("scale", "fn", "bands"), [("paper", paper_comfort_band, PAPER_COMFORT_BANDS),
                                                    ("iso", comfort_band, ISO_COMFORT_BANDS)])
def test_comfort_band_table_gives_the_functions_verdict(scale, fn, bands):
    for v in _band_values(bands):
        want = fn(float(v))
        assert assemble._band(scale, float(v)) == (want.primary, want.labels), v
    for bad in (-1.0, math.nan, math.inf):  # outside the table: the function itself, which refuses them
        with pytest.raises(ms.InputError):
            fn(bad)
        with pytest.raises(ms.InputError):
            assemble._band(scale, bad)


def _winding():
    system = ms.PhysicalModel.from_preset("paper-n52")
    winding = system.device.winding
    assert winding is not None
    return winding


def test_winding_figures_match_the_winding_methods():
    w = _winding()
    limit = w.current_density_limit * w.wire_area  # the current at the density limit [A]
    currents = [0.0, 1e-3, 0.1, 1.0, 3.0, 0.5 * limit, limit, math.nextafter(limit, 0.0), 1.0001 * limit, 5 * limit]
    fired = 0
    for i in currents:
        loss = i * i * 1.7  # any copper loss [W] (the summary's uses the coil's resistance)
        j, rise, warn = device_summary._winding_figures(w, i, loss)
        assert j == float(w.current_density(i))
        assert rise == float(w.temperature_rise(loss))
        assert warn == w.limit_warnings(i)
        fired += bool(warn)
    assert fired  # the currents above the limits gave warnings


def test_memoised_demag_verdict_is_the_fresh_one():
    system = ms.PhysicalModel.from_preset("paper-n52")
    spring = system.spring
    for gaps in ((0.004, 0.02), (0.0101, 0.0101), (0.03,)):
        entries, flag = device_summary._demag(spring, gaps)
        fresh = [(g, *device_summary._margin.__wrapped__(spring, g)) for g in gaps]
        gap, margin, h_rev, magnet = min(fresh, key=lambda c: c[1])
        assert dict(entries) == {"demag_margin_min": margin, "demag_reverse_field_A_per_m": h_rev,
                                 "demag_worst_gap_m": gap, "demag_worst_magnet": magnet,
                                 "demag_grade": spring.grade, "demag_temperature_C": float(spring.temperature)}
        assert (flag is not None) == (margin < 0.0)
        assert device_summary._demag(spring, gaps) == (entries, flag)  # from the memo
    twin = dataclasses.replace(spring)  # another object, equal: its own memo, the same verdict
    assert device_summary._demag(twin, (0.004, 0.02)) == device_summary._demag(spring, (0.004, 0.02))


def _raw(system, exc, duration=2.0, **kw):
    psys = pack_system(system)
    pexc = pack_excitation(exc, duration)
    psys = dataclasses.replace(psys, s0=initial_state(psys, pexc))
    if kw.pop("rk4", False):
        raw = run_rk4(psys, pexc, duration, h=1e-3, decim=2, settle=0.5, store=False)
    else:
        raw = run_adaptive("dp54", psys, pexc, duration, rtol=1e-6, atol=1e-9 * psys.scales, max_step=math.inf,
                           dt_out=2e-3, settle=0.5, store=False, max_steps=10**7, **kw)
    return psys, pexc, raw


CASES = {
    "paper": (ms.PaperModel.from_preset("paper-n52"), SINE, {}),
    "physical": (ms.PhysicalModel.from_preset("paper-n52"), SINE, {}),
    "car-noise": (ms.QuarterCar.from_preset("medium-car"), ms.WhiteNoise(psd=0.05, band=100.0, seed=3), {"rk4": True}),
    "physical-contact": (ms.PhysicalModel.from_preset("paper-n52", device=None),
                         ms.Sinusoid(frequency=8.0, amplitude=300.0), {}),
}


@pytest.mark.parametrize("case", list(CASES))
def test_rates_and_ledger_match_numpy_on_the_raw_run(case):
    system, exc, kw = CASES[case]
    psys, pexc, raw = _raw(system, exc, **kw)
    t_end = float(raw.info[K.I_T])
    out = assemble.summarize(system, psys, raw, 0.5, t_end)
    led = assemble.ledger_from(psys, pexc, raw, t_end)
    p = psys.p
    ts = float(raw.info[K.I_SETTLE_T])
    # the window [settle, end]: none when the run stopped before it began (ts = -1)
    ds, tw = (raw.s_final - raw.s_settle, max(t_end - ts, 0.0)) if ts >= 0 else (np.zeros(psys.n), 0.0)
    two = psys.model == K.MODEL_2DOF
    iw, im, ie, ib = (K.S2_WIN, K.S2_EM, K.S2_EE, K.S2_EB) if two else (K.S1_WIN, K.S1_EM, K.S1_EE, K.S1_EB)
    if tw > 0:
        pe = float(ds[ie] / tw)
        want = {"mean_input_power_W": float(ds[iw] / tw), "mean_electrical_power_W": pe,
                "mean_mechanical_power_W": float(ds[im] / tw)}
        frac = p[K.P_RLOAD] / p[K.P_RTOT] if p[K.P_RTOT] > 0 else 1.0
        want["mean_load_power_W"] = pe * frac
        for k, v in want.items():
            assert out[k] == v and type(out[k]) is type(v), k  # the same value and type (numpy scalar or float)
        idx = [im, ie, ib] + ([K.S2_ET] if two else [])
        if p[K.P_DEV] > 0:
            idx += [int(p[K.P_SED]), int(p[K.P_SFR])]
        assert out["mean_dissipated_power_W"] == float(sum(float(ds[i] / tw) for i in idx))
        assert (led.input_work, led.mechanical, led.electrical, led.duration) == (
            float(ds[iw]), float(ds[im]), float(ds[ie]), tw)
    else:
        assert out["mean_input_power_W"] is None and led == EnergyLedger(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    n = float(raw.info[K.I_NACC])
    if n > 0:
        gi = assemble._GAP
        assert out["min_gap_m"] == float(raw.acc[4, gi]) and out["max_gap_m"] == float(raw.acc[3, gi])
        assert out["gap_margin_m"] == float(min(raw.acc[4, gi], p[K.P_L] - raw.acc[3, gi]))
    contact = int(raw.info[K.I_STATUS]) == K.ST_CONTACT
    assert (out["contact_time_s"] is not None) == contact
    if case == "physical-contact":
        assert contact
        assert out["contact_speed_m_per_s"] == abs(float(raw.info[K.I_EVENT_V]))


def test_constants_follow_an_edited_packing():
    psys = pack_system(ms.PhysicalModel.from_preset("paper-n52"))
    c = assemble._constants(psys)
    assert c.L == float(psys.p[K.P_L]) and c.coil
    assert assemble._constants(psys) is c  # the memo
    psys.p[K.P_L] *= 2.0  # the caller's own copy, edited in place: new constants
    assert assemble._constants(psys).L == 2.0 * c.L
    psys.p[K.P_RTOT] = 0.0
    assert not assemble._constants(psys).coil and assemble._constants(psys).load_frac == 1.0


def test_frozen_builds_what_init_builds():
    for cls in (RawRun, SimulationResult, EnergyLedger):
        assert not hasattr(cls, "__slots__") and not hasattr(cls, "__post_init__")
    values = {f.name: i for i, f in enumerate(dataclasses.fields(EnergyLedger))}
    fast, slow = _frozen(EnergyLedger, **values), EnergyLedger(**values)
    assert fast == slow and vars(fast) == vars(slow)
    with pytest.raises(dataclasses.FrozenInstanceError):
        fast.tyre = 1.0
    r = ms.simulate(ms.PaperModel.from_preset("paper-n52"), SINE, 0.5)
    assert list(vars(r)) == [f.name for f in dataclasses.fields(SimulationResult)]
    assert vars(dataclasses.replace(r)).keys() == vars(r).keys()
    _, _, raw = _raw(ms.PaperModel.from_preset("paper-n52"), SINE, 0.5)
    assert list(vars(raw)) == [f.name for f in dataclasses.fields(RawRun)]


def test_sine_packing_and_selection_memos():
    a = _packed_sine(SINE)
    assert _packed_sine(SINE) is a
    fresh = pack_excitation(SINE, 3.0)
    assert np.array_equal(a.ex, fresh.ex) and a.meta == fresh.meta and a.kind == fresh.kind
    twin = ms.Sinusoid(frequency=10.0, amplitude=10.0)
    assert np.array_equal(_packed_sine(twin).ex, a.ex)
    assert _selection(("gap", "velocity")).tolist() == [assemble._NAMES.index("gap"), assemble._NAMES.index("velocity")]
    with pytest.raises(ms.InputError, match="unknown signal"):
        _selection(("gap", "nope"))


def test_read_rows_share_writable_arrays_and_copy_read_only_ones():
    a = np.arange(4.0)
    assert np.shares_memory(_read_row(a), a) and _read_row(a).shape == (1, 4)
    a.flags.writeable = False
    row = _read_row(a)
    assert not np.shares_memory(row, a) and row.flags.writeable and row.flags.c_contiguous
    strided = np.arange(8.0)[::2]
    assert _read_row(strided).flags.c_contiguous and _read_row(strided).tolist() == [[0.0, 2.0, 4.0, 6.0]]
