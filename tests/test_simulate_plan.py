"""simulate()'s memoised plans and build_result's table-driven copies change no result (issue 21, "engine speed").

A sinusoid run's validated plan is kept per argument set (``api._PLANS``): each test compares a run that uses a kept
plan with one that derives it afresh (the memo emptied), bit for bit, and checks that a new argument set (another
type, a changed module limit, a recycled id) goes through the checks again. The copies of the metadata, the 'completed'
message, the device parts and the small rewrites in the summary are compared with the plain computations
they replace.
"""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np
import pytest

import magspring as ms
from conftest import assert_bit_identical, assert_same_result
from magspring.errors import InputError
from magspring.result import EnergyLedger
from magspring.solve import api, assemble, compiled, device_summary, packing
from magspring.solve import kernels as K

SINE = ms.Sinusoid(frequency=10.0, amplitude=10.0)


ISSUE = {"method": "auto", "rtol": 1e-6, "summary": "power", "signals": ("gap", "velocity")}


def _systems():
    return {
        "paper": ms.PaperModel.from_preset("paper-n52", radicand_rule="abs"),
        "physical": ms.PhysicalModel.from_preset("paper-n52"),
        "quarter-car": ms.QuarterCar.from_preset("medium-car"),
    }


CASES = {
    "issue": ISSUE,
    "full": {},
    "rk4": {"method": "rk4", "signals": ["gap"]},
    "dp54-nostore": {"method": "dp54", "store": False, "settle": 1.0, "summary": "unweighted"},
}


@pytest.mark.parametrize("name", list(_systems()))
@pytest.mark.parametrize("case", list(CASES))
def test_kept_plan_gives_the_fresh_plans_result(name, case, monkeypatch):
    system, kw = _systems()[name], CASES[case]
    api._PLANS.clear()
    fresh = ms.simulate(system, SINE, 2.0, **kw)
    assert len(api._PLANS) == 1
    (plan,) = api._PLANS.entries.values()
    kept = ms.simulate(system, SINE, 2.0, **kw)  # the kept plan
    assert_same_result(kept, fresh)
    # the plan is the one the checks derive, and its kernel inputs are kernel_inputs of it, unwritten by the runs
    again = api._plan(system, SINE, 2.0, kw.get("method", "auto"), kw.get("rtol", 1e-8), None, None,
                      kw.get("settle", 0.0), kw.get("store", True), math.inf, None, kw.get("signals"), 1e-3,
                      kw.get("summary", "full"))
    for field in api._Plan._fields:
        a, b = getattr(plan, field), getattr(again, field)
        if field == "inputs":
            assert a.device == b.device
            for x, y in zip(a[:-1], b[:-1], strict=True):
                assert_bit_identical(x, y, field)
        elif field == "run_sys" and plan.run_sys is not plan.psys:  # the quarter car's own start
            assert np.array_equal(a.s0, b.s0) and a.p is b.p
        elif isinstance(a, np.ndarray) or field in ("psys", "pexc"):
            assert a is b or np.array_equal(a, b), field
        else:
            assert_bit_identical(a, b, field)
    # simulate() without the memo at all gives the same again
    monkeypatch.setattr(api, "_plan_key", lambda *a, **k: None)
    assert_same_result(ms.simulate(system, SINE, 2.0, **kw), fresh)


def test_new_argument_sets_are_checked_again(monkeypatch):
    system = _systems()["paper"]
    api._PLANS.clear()
    ms.simulate(system, SINE, 1.0, **ISSUE)
    for bad, match in (({"rtol": True}, "rtol must be a real number"), ({"settle": 1.0}, "settle"),
                       ({"signals": ("gap", "nope")}, "unknown signal"), ({"method": "nope"}, "unknown method")):
        with pytest.raises(InputError, match=match):
            ms.simulate(system, SINE, 1.0, **{**ISSUE, **bad})
    with pytest.raises(InputError, match="duration must be a real number"):
        ms.simulate(system, SINE, True, **ISSUE)  # True == 1: another type, another key
    ms.simulate(system, SINE, 1, **ISSUE)  # an int duration is valid, with a plan of its own
    ms.simulate(system, SINE, 5.0, store=True, output_rate=1000.0)
    monkeypatch.setattr(api, "MAX_STORED_BYTES", 1e3)  # a module limit changed: the same arguments are refused
    with pytest.raises(InputError, match="refusing a run too large"):
        ms.simulate(system, SINE, 5.0, store=True, output_rate=1000.0)


def test_values_come_from_this_calls_arguments():
    system = _systems()["paper"]
    api._PLANS.clear()
    for settle, near in ((0.0, 1e-3), (-0.0, -0.0), (0, np.float64(0.002)), (0.0, 0.0)):
        r = ms.simulate(system, SINE, 1.0, settle=settle, near_contact=near, **ISSUE)
        assert repr(r.meta["settle_s"]) == repr(float(settle))  # -0.0 and 0.0 share a plan, not a value
        assert_bit_identical(r.summary["near_contact_threshold_m"], float(near))
    # an iterator of signal names is read once, by the checks (no plan for it)
    r = ms.simulate(system, SINE, 1.0, signals=iter(["gap"]))
    assert list(r.signals) == ["gap"]


def test_a_recycled_id_is_not_trusted():
    system = _systems()["paper"]
    api._PLANS.clear()
    ms.simulate(system, SINE, 1.0, **ISSUE)
    (key, plan), = api._PLANS.entries.items()
    other = ms.PaperModel.from_preset("paper-n52", radicand_rule="abs", mass=401.0)
    api._PLANS.entries[key] = plan._replace(psys=packing.shared_pack(other))  # as if the id were another object's
    fresh = ms.simulate(system, SINE, 1.0, **ISSUE)
    assert api._PLANS.entries[key].psys is packing.shared_pack(system)  # derived again, and replaced
    api._PLANS.clear()
    assert_same_result(ms.simulate(system, SINE, 1.0, **ISSUE), fresh)


def test_kernel_inputs_are_the_one_point_arrays():
    for system in _systems().values():
        psys = packing.pack_system(system)
        pexc = packing.pack_excitation(SINE, 1.0)
        atol = 1e-9 * psys.scales
        got = compiled.kernel_inputs(psys, pexc, 5, np.array([2, 1]), atol=atol, dt_out=0.002)
        p = psys.p.copy()
        p[K.P_OMIT] = 5
        want = (np.array([psys.model]), p[None], psys.tab[None], pexc.ex[None], pexc.exa[None], pexc.exv[None],
                pexc.exd[None], psys.s0[None], atol[None], np.array([0.002]), np.array([2, 1]))
        assert got.device is bool(psys.p[K.P_DEV] > 0.0)
        for x, y in zip(got[:-1], want, strict=True):
            assert x.dtype == y.dtype and x.shape == y.shape and np.array_equal(x, y)
            assert x.flags.writeable and x.flags.c_contiguous  # (a read-only array would type another signature)
        assert not np.shares_memory(got.p, psys.p) and not np.shares_memory(got.s0, psys.s0)
        assert np.shares_memory(got.tab, psys.tab)  # read only by the kernel: a view
        assert compiled.kernel_inputs(psys, pexc).sel.tolist() == list(range(K.NOBS))


def test_metadata_copy_is_fresh_meta():
    for system in _systems().values():
        meta = packing.shared_pack(system).meta
        for _ in range(2):  # the plan found, then kept
            out = assemble._fresh_packed_meta(meta)
            assert_bit_identical(out, packing.fresh_meta(meta))
            assert list(out) == list(meta)
            stack = [(out, meta)]
            while stack:  # every nested container a copy
                a, b = stack.pop()
                items = a.items() if isinstance(a, dict) else enumerate(a)
                for k, v in items:
                    if type(v) in (dict, list, tuple):
                        assert v is not b[k] or (type(v) is tuple and not v)
                        stack.append((v, b[k]))
    nested = {"a": 1.0, "d": {"x": [1, [2, 3]], "t": (4, {"y": 5})}, "l": [{"z": 6}]}
    assert_bit_identical(assemble._fresh_packed_meta(nested), packing.fresh_meta(nested))
    grown = dict(nested)
    assemble._fresh_packed_meta(grown)
    grown["new"] = {"w": 7}  # a dict that gained a key: its plan is found again
    copy = assemble._fresh_packed_meta(grown)
    assert copy["new"] == {"w": 7} and copy["new"] is not grown["new"]


def test_ok_message():
    for d in (5.0, 0.1, 1e-7, 123456789.0, 5):
        assert assemble._message("ok", np.zeros(K.I_SIZE), 0.0, d) == f"completed {d:g} s"


def test_device_parts_and_ledger_residual():
    for system in (*_systems().values(), ms.PhysicalModel.from_preset("paper-n52", device=None),
                   ms.PhysicalModel.from_preset("paper-n52", transducer="ratio")):
        parts = device_summary._parts_of(system)
        assert device_summary._parts_of(system) is parts or parts is None
        assert device_summary._parts_of(dataclasses.replace(system)) == parts  # an equal object, looked up afresh
        spring = device_summary._spring_of(system)
        if spring is None:
            assert parts is None
            continue
        coil = getattr(system, "coil", None)
        assert parts[:3] == (spring, float(spring.travel), coil)
        if coil is not None:
            assert parts[3:5] == (float(coil.r_coil) + float(coil.r_load), float(coil.r_coil))
            assert parts[5] is getattr(getattr(system, "device", None), "winding", None)
    rng = np.random.default_rng(2)
    for _ in range(300):
        v = rng.normal(size=7) * 10.0 ** rng.integers(-8, 8, size=7)
        led = EnergyLedger(*v[:6], duration=1.0, eddy=None if v[6] > 0 else float(v[6]), friction=float(v[5]))
        ref = max(abs(led.input_work), led.dissipated, abs(led.stored_change), 1e-300)
        assert_bit_identical(led.residual_rel, abs(led.residual) / ref)


def test_peak_force_and_dissipation_rewrites():
    system = _systems()["physical"]
    psys = packing.shared_pack(system)
    c = assemble._constants(psys)
    L = c.L
    ds = list(np.random.default_rng(3).normal(size=psys.n))
    for tw in (0.5, 3.0, 1e-9):
        want = float(sum([ds[i] / tw for i in c.idiss]))
        assert_bit_identical(float(sum(map(tw.__rtruediv__, c.take_diss(ds)))), want)

    def summary_force(g_lo, g_hi):
        raw = _raw_with_gaps(psys, g_lo, g_hi)
        return assemble.summarize(system, psys, raw, 0.0, 1.0).get("peak_magnetic_force_N")

    cases = ((0.3 * L, 0.6 * L), (0.45 * L, 0.97 * L), (0.03 * L, 0.55 * L), (0.0, 0.5 * L), (0.5 * L, L),
             (-1.0, 2 * L), (0.2 * L, 0.2 * L))
    for g_lo, g_hi in cases:
        fpk = [abs(float(K.spring_force(g, psys.p, psys.tab)[0])) for g in (g_lo, g_hi) if 0.0 < g < L]
        want = max(fpk) if fpk and math.isfinite(fpk[0]) and math.isfinite(fpk[-1]) else None
        assert summary_force(g_lo, g_hi) == want, (g_lo, g_hi)


def _raw_with_gaps(psys, g_lo: float, g_hi: float) -> compiled.RawRun:
    """A RawRun whose averaging window saw gaps between g_lo and g_hi [m] (the rest zeros)."""
    acc = np.zeros((K.NACC, K.NOBS))
    acc[3, assemble._GAP], acc[4, assemble._GAP] = g_hi, g_lo
    info = np.zeros(K.I_SIZE)
    info[K.I_NACC], info[K.I_T], info[K.I_SETTLE_T] = 10.0, 1.0, 0.0
    info[K.I_EVENT_T] = info[K.I_BUMP_T] = info[K.I_LIFTOFF_T] = -1.0
    z = np.zeros(psys.n)
    return compiled.RawRun(np.zeros(0), np.zeros((0, 0)), acc, info, z, z.copy(), 0.0, dt_out=0.01, omit=K.OMIT_AW)


def test_inlined_rms_and_peak_are_the_helpers():
    system = _systems()["paper"]
    psys = packing.shared_pack(system)
    L = assemble._constants(psys).L
    vi = assemble._NAMES.index("velocity")
    cases = [(4.0, 0.3, -0.5), (-0.0, -0.0, 0.0), (0.0, math.nan, 1.0), (math.nan, 1.0, math.nan), (-1e-300, 2.0, -2.0),
             (math.inf, math.inf, -math.inf), (9.0, -3.0, 3.0)]
    for sq, hi, lo in cases:
        raw = _raw_with_gaps(psys, 0.3 * L, 0.6 * L)
        raw.acc[1, vi], raw.acc[3, vi], raw.acc[4, vi] = sq, hi, lo
        out = assemble.summarize(system, psys, raw, 0.0, 1.0)
        assert_bit_identical(out["rms_relative_velocity_m_s"], assemble._sqrt0(sq / 10.0))
        assert_bit_identical(out["peak_relative_velocity_m_s"], assemble._peak(hi, lo))


def test_filter_rows_only_where_the_kernel_reads_them():
    sos, _note = api._wk_filter(500.0)
    assert sos is not None
    rows = compiled._filter_rows(sos, 0)
    assert_bit_identical(rows, compiled.weighting_rows(sos)[None])
    assert compiled._filter_rows(sos, 0) is not rows  # each run its own (the kernel keeps the filter's state in it)
    for omit in (K.OMIT_AW, K.OMIT_AW | K.OMIT_FORCE):
        assert compiled._filter_rows(sos, omit).shape == (1, 0, 8)
    assert compiled._filter_rows(None, 0).shape == (1, 0, 8)
    r = ms.simulate(_systems()["paper"], SINE, 2.0)
    assert r.summary["a_w_m_s2"] > 0.1 * r.summary["rms_body_acceleration_m_s2"]  # the filter ran


def test_packing_warnings_point_at_the_caller(noting_packer):
    system = ms.PaperModel.from_preset("paper-n52", mass=402.0)  # a new object: packed by the first run
    for _ in range(3):  # its plan derived, then kept
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            ms.simulate(system, SINE, 0.5, **ISSUE)
        notes = [w for w in caught if "packing note" in str(w.message)]
        assert len(notes) == 1 and notes[0].filename == __file__
