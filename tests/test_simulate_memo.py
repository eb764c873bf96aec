"""simulate()'s per-call Python work (issue 21): the packing memo and the table-driven summary change no result.

Every comparison is bit for bit (same keys in the same order, same types, same bytes), against results computed in
the same test run by the path the memo skips (a fresh packing, an equal but distinct system object) or by the
per-signal statistics as they were written before the summary became table-driven (``_reference_stats``).
"""

from __future__ import annotations

import dataclasses
import gc
import math

import numpy as np
import pytest

import magspring as ms
from conftest import assert_bit_identical, assert_same_result
from magspring.errors import InputError
from magspring.solve import assemble, packing
from magspring.solve import kernels as K

SINE = ms.Sinusoid(frequency=10.0, amplitude=10.0)


def _systems():
    return {
        "paper": ms.PaperModel.from_preset("paper-n52"),
        "paper-exact": ms.PaperModel.from_preset("paper-n52", force_law="exact"),
        "physical": ms.PhysicalModel.from_preset("paper-n52"),
        "quarter-car": ms.QuarterCar.from_preset("medium-car"),
    }


def _same_packing(a, b):
    assert a.model == b.model and a.state_names == b.state_names
    assert_bit_identical(a.y0, b.y0, "y0")
    for name in ("p", "tab", "s0", "scales"):
        assert_bit_identical(getattr(a, name), getattr(b, name), name)
    assert_bit_identical(a.meta, b.meta, "meta")


@pytest.mark.parametrize("name", list(_systems()))
def test_memoised_packing_is_the_fresh_packing(name):
    system = _systems()[name]
    fresh = packing._pack_uncached(system)
    shared = packing.shared_pack(system)
    assert packing.shared_pack(system) is shared  # the second call is the memo's
    _same_packing(shared, fresh)
    own = packing.pack_system(system)
    _same_packing(own, fresh)
    assert own.p is not shared.p and own.tab is not shared.tab and own.meta is not shared.meta
    own.p[:] = np.nan  # the caller's copy: editing it reaches neither the memo nor later packings
    own.meta.clear()
    _same_packing(packing.pack_system(system), fresh)


@pytest.mark.parametrize("name", list(_systems()))
@pytest.mark.parametrize("case", ["auto", "rtol-1e-8", "no-store", "signals", "noise-rk4"])
@pytest.mark.filterwarnings("ignore:signals .* do not apply to this system")  # one list for every model
def test_repeated_runs_are_bit_identical(name, case):
    """A fresh system (memo miss), the same object again (memo hit) and an equal copy (another miss) agree."""
    exc, kw = SINE, {"rtol": 1e-6}
    if case == "rtol-1e-8":
        kw = {"rtol": 1e-8}
    elif case == "no-store":
        kw = {"rtol": 1e-6, "store": False, "settle": 1.0}
    elif case == "signals":
        kw = {"rtol": 1e-6, "signals": ["gap", "tyre_force", "coil_current"]}
    elif case == "noise-rk4":
        exc, kw = ms.WhiteNoise(psd=0.05, band=100.0, seed=3), {"settle": 1.0}
    system = _systems()[name]
    first = ms.simulate(system, exc, 3.0, **kw)
    again = ms.simulate(system, exc, 3.0, **kw)
    twin = ms.simulate(dataclasses.replace(system), exc, 3.0, **kw)
    assert_same_result(first, again)
    assert_same_result(first, twin)
    if case == "noise-rk4":
        assert any(k.endswith("_se") for k in first.summary)  # the standard-error branch ran


def _reference_stats(raw, bm):
    """The per-signal summary statistics as summarize() computed them before the table (key -> value, in order)."""
    acc, n = raw.acc, float(raw.info[K.I_NACC])
    mean = acc[0] / n
    rms = np.sqrt(np.maximum(acc[1] / n, 0.0))
    mabs = acc[2] / n
    pk = np.maximum(np.abs(acc[3]), np.abs(acc[4]))
    out, se = {}, {}
    names = assemble._NAMES

    def put(name, key, unit, *, signed_mean=True, with_rms=True, with_abs=True, with_peak=True):
        i = names.index(name)
        batched = bm is not None and i in K.BATCH_IDX
        if signed_mean:
            out[f"mean_{key}_{unit}"] = float(mean[i])
            if batched:
                se[f"mean_{key}_{unit}"] = assemble.standard_error(bm.mean[:, i])
        if with_abs:
            out[f"mean_abs_{key}_{unit}"] = float(mabs[i])
            if batched:
                se[f"mean_abs_{key}_{unit}"] = assemble.standard_error(bm.mean_abs[:, i])
        if with_rms:
            out[f"rms_{key}_{unit}"] = float(rms[i])
            if batched:
                se[f"rms_{key}_{unit}"] = assemble.rms_standard_error(bm.mean_square[:, i], rms[i])
        if with_peak:
            out[f"peak_{key}_{unit}"] = float(pk[i])

    put("relative_acceleration", "relative_acceleration", "m_s2")
    put("body_acceleration", "body_acceleration", "m_s2")
    put("base_acceleration", "base_acceleration", "m_s2")
    put("electrical_power", "electrical_power", "W", signed_mean=False, with_abs=False, with_rms=False)
    put("eq11_power", "eq11_power", "W")
    put("eq13_power_gap", "eq13_power_gap", "W", with_abs=False)
    put("eq13_power_deviation", "eq13_power_deviation", "W", with_abs=False)
    put("velocity", "relative_velocity", "m_s", signed_mean=False)
    wi = names.index("weighted_body_acceleration")
    if raw.filt_ok:
        out["a_w_m_s2"] = float(rms[wi])
        if bm is not None:
            se["a_w_m_s2"] = assemble.rms_standard_error(bm.mean_square[:, wi], rms[wi])
        out["crest_factor_weighted"] = float(pk[wi] / rms[wi]) if rms[wi] > 0 else None
    return out, se


@pytest.mark.parametrize("name", list(_systems()))
@pytest.mark.parametrize("noise", [False, True])
def test_table_driven_statistics_match_the_previous_code(name, noise, monkeypatch):
    seen = []
    original = assemble.summarize

    def spy(system, psys, raw, settle, t_end, *, stochastic=False, **given):  # given: what build_result has
        out = original(system, psys, raw, settle, t_end, stochastic=stochastic, **given)
        seen.append((raw, t_end, stochastic, out))
        return out

    monkeypatch.setattr(assemble, "summarize", spy)
    exc = ms.WhiteNoise(psd=0.05, band=100.0, seed=3) if noise else SINE
    ms.simulate(_systems()[name], exc, 3.0, settle=0.5)
    (raw, t_end, stochastic, out), = seen
    assert stochastic == noise
    ref, se = _reference_stats(raw, assemble.batch_means(raw, t_end) if stochastic else None)
    assert ref
    keys = [k for k in out if k in ref]
    assert keys == list(ref)  # the same keys, in the same order
    for k in keys:
        assert_bit_identical(out[k], ref[k], k)
        if k in se and math.isfinite(se[k]):
            assert_bit_identical(out[f"{k}_se"], float(se[k]), f"{k}_se")


def test_each_result_owns_its_metadata():
    system = ms.QuarterCar.from_preset("medium-car")
    r1 = ms.simulate(system, SINE, 1.0)
    nested = [k for k, v in r1.meta.items() if isinstance(v, dict)]
    assert nested  # the quarter car's description has nested records (coil, device...)
    for k in nested:
        r1.meta[k]["edited"] = True
    r2 = ms.simulate(system, SINE, 1.0)
    assert not any("edited" in r2.meta[k] for k in nested)
    assert_bit_identical(r2.meta, ms.simulate(dataclasses.replace(system), SINE, 1.0).meta)


def test_packing_warnings_are_replayed_on_every_run(noting_packer):
    system = ms.PaperModel.from_preset("paper-n52", mass=401.0)  # a new object: not in the memo
    for _ in range(2):
        with pytest.warns(ms.PhysicsWarning, match="packing note"):
            ms.simulate(system, SINE, 0.5)


def test_memo_is_bounded_and_forgets_dead_systems():
    for k in range(packing._MEMO_SIZE + 5):
        packing.shared_pack(ms.PaperModel.from_preset("paper-n52", mass=300.0 + k))
    assert len(packing._MEMO) <= packing._MEMO_SIZE
    system = ms.PaperModel.from_preset("paper-n52", mass=350.5)
    packing.shared_pack(system)
    key = id(system)
    assert key in packing._MEMO
    del system
    gc.collect()
    assert key not in packing._MEMO


def test_refused_systems_are_not_memoised():
    with pytest.raises(InputError, match="cannot simulate"):
        packing.shared_pack(object())
    with pytest.raises(ms.PhysicsError):  # no static equilibrium: raised on every call, nothing cached
        packing.shared_pack(ms.PaperModel.from_preset("paper-n52", magnets=2))


def test_scalar_fast_paths_keep_the_checks():
    from magspring._validate import as_finite_array, check_real

    for v in (0.25, np.float64(0.25)):
        a = as_finite_array("x", v)
        assert a.dtype == np.float64 and a.shape == () and float(a) == 0.25
    assert check_real("x", 2.5) == 2.5 and type(check_real("x", 3)) is float
    for bad in (math.inf, math.nan, np.float64(math.nan)):
        with pytest.raises(InputError):
            as_finite_array("x", bad)
        with pytest.raises(InputError):
            check_real("x", bad)
    with pytest.raises(InputError):
        check_real("x", True)
