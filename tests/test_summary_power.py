"""Compute only what is asked (issue 21, point 1): ``summary="power"`` and the observable groups of the kernels.

A run that asks for less (``simulate(..., summary="power")``, ``run_batch(..., summary="power")``) must give, for
everything it does report, exactly the values of the full run (same arithmetic, not close; the sinusoid's
base acceleration, Eq. 11 power and tyre force to 1e-13 of their size,
``conftest.assert_same_summary``), and must not compute
the rest: the kernels leave the right-hand side out of the output samples, the accumulators of the omitted
observables keep their initial values and the summary has none of their metrics.
"""

from __future__ import annotations

import numpy as np
import pytest

import magspring as ms
from conftest import assert_same_summary, packed, run_packed
from magspring.errors import InputError
from magspring.result import SIGNALS
from magspring.solve import kernels as K
from magspring.solve.batch import run_batch
from magspring.solve.compiled import omit_mask

COIL = ms.Coil(k_t=75.0, r_coil=2.0, r_load=2.0)
SYSTEMS = {
    "paper": lambda: ms.PaperModel.from_preset("paper-n52", radicand_rule="abs"),
    "physical-coil": lambda: ms.PhysicalModel.from_preset("paper-n52", coil=COIL),
    "quarter-car": lambda: ms.QuarterCar.from_preset("medium-car", device=None),
}
SINE = ms.Sinusoid(frequency=2.0, amplitude=3.0)
BUMPY = ms.Sinusoid(frequency=2.0, displacement=0.01)
NOISE = ms.WhiteNoise(psd=1e-3, band=200.0, seed=3)
# the metrics that need the right-hand side (or the Wk filter) at every output sample: absent from "power"
FORCE_KEYS = ("relative_acceleration", "body_acceleration", "peak_electrical_power", "a_w_m_s2", "vdv_m_s175",
              "crest_factor_weighted", "comfort_band")


def _input(name):
    return BUMPY if name == "quarter-car" else SINE


@pytest.mark.parametrize("method", ["dp54", "dop853", "rk4"])
@pytest.mark.parametrize("name", list(SYSTEMS))
def test_power_summary_is_the_full_runs_values_less_the_acceleration_metrics(name, method):
    sysm, exc = SYSTEMS[name](), _input(name)
    full = ms.simulate(sysm, exc, 1.0, method=method, store=False)
    lean = ms.simulate(sysm, exc, 1.0, method=method, store=False, summary="power")
    assert full.status == lean.status == "ok"
    assert_same_summary(lean.summary, full.summary)
    missing = set(full.summary) - set(lean.summary)
    assert missing and all(any(f in k for f in FORCE_KEYS) for k in missing), sorted(missing)
    assert not any(any(f in k for f in FORCE_KEYS) for k in lean.summary), sorted(lean.summary)
    for key in ("mean_electrical_power_W", "mean_input_power_W", "min_gap_m", "mean_eq11_power_W",
                "rms_relative_velocity_m_s", "peak_magnetic_force_N"):
        assert key in lean.summary
    assert lean.ledger.as_dict() == full.ledger.as_dict()
    assert {k: v for k, v in lean.stats.items() if "wall" not in k and k != "wk_filter"} == \
        {k: v for k, v in full.stats.items() if "wall" not in k and k != "wk_filter"}
    # the lean run does not design the filter it would not apply, and says so (test below)
    assert lean.stats["wk_filter"].startswith("not computed") and full.stats["wk_filter"].startswith("ISO 2631-1 Wk")


@pytest.mark.parametrize("method", ["dp54", "dop853", "rk4"])
def test_stored_signals_of_a_power_run_are_the_full_runs(method):
    sysm = SYSTEMS["quarter-car"]()
    sig = ("gap", "eq11_power", "tyre_force", "coil_current", "velocity")
    full = ms.simulate(sysm, BUMPY, 1.0, method=method)
    lean = ms.simulate(sysm, BUMPY, 1.0, method=method, signals=sig, summary="power")
    assert np.array_equal(lean.time, full.time)
    assert set(lean.signals) == {s for s in sig if s in full.signals}
    for s in lean.signals:
        assert np.array_equal(lean.signals[s], full.signals[s]), s
    # a stored signal that needs the right-hand side brings its group back, with its metrics
    acc = ms.simulate(sysm, BUMPY, 1.0, method=method, signals=("gap", "body_acceleration"), summary="power")
    assert np.array_equal(acc["body_acceleration"], full["body_acceleration"])
    assert acc.summary["rms_body_acceleration_m_s2"] == full.summary["rms_body_acceleration_m_s2"]
    assert "a_w_m_s2" not in acc.summary


@pytest.mark.parametrize("method", ["dp54", "dop853", "rk4"])
def test_omitted_observables_are_not_computed(method):
    """The kernels leave the force group out: its accumulators keep their initial values (0, 0, 0, -inf, +inf, 0),
    its stored rows are 0, the batch sums are not made; the state group is accumulated as in the full run."""
    ps, pe = packed(SYSTEMS["physical-coil"](), SINE, 1.0)
    sel = np.arange(K.NOBS, dtype=np.int64)
    kw = {"settle": 0.0, "store": True, "sel": sel}

    full = run_packed(method, ps, pe, 0, **kw)
    lean = run_packed(method, ps, pe, K.OMIT_FORCE | K.OMIT_AW | K.OMIT_BATCH, **kw)
    omitted = np.flatnonzero(K.OBS_GROUP)
    kept = [k for k in K.ACC_IDX if K.OBS_GROUP[k] == 0]
    init = np.array([0.0, 0.0, 0.0, -np.inf, np.inf, 0.0])
    for k in omitted:
        assert np.array_equal(lean.acc[:, k], init), k
        if k != K.O_PLOAD:  # (with a coil circuit the load power comes with the current, from the state)
            assert not np.any(lean.obs[k]), k
        assert np.any(full.obs[k]) or k == K.O_AW, k
    assert np.array_equal(lean.acc[:5, kept], full.acc[:5, kept])
    for k in kept:
        assert np.array_equal(lean.obs[k], full.obs[k]), k
    assert np.array_equal(lean.info, full.info) and np.array_equal(lean.s_final, full.s_final)
    assert not np.any(lean.batches[:-1, K.B_N]) and np.all(full.batches[:-1, K.B_N] > 0)  # no batch sums made
    assert lean.omit == K.OMIT_FORCE | K.OMIT_AW | K.OMIT_BATCH and not lean.filt_ok


def test_omit_mask_follows_the_summary_the_stored_signals_and_the_input():
    full, force = K.OMIT_FORCE | K.OMIT_AW, K.OMIT_BATCH
    assert omit_mask("full") == 0 and omit_mask("full", stochastic=False) == force
    assert omit_mask("power") == full
    assert omit_mask("power", store=True) == 0  # every signal stored: every group computed
    idx = {n: i for i, n in enumerate(SIGNALS)}
    assert omit_mask("power", np.array([idx["gap"], idx["tyre_force"]]), store=True) == full
    assert omit_mask("power", np.array([idx["body_acceleration"]]), store=True) == K.OMIT_AW
    assert omit_mask("power", np.array([idx["weighted_body_acceleration"]]), store=True) == 0
    assert omit_mask("power", np.array([idx["body_acceleration"]]), store=False) == full
    with pytest.raises(ValueError, match="summary must be one of"):
        omit_mask("means")
    with pytest.raises(InputError, match="summary"):
        ms.simulate(SYSTEMS["paper"](), SINE, 0.1, summary="means")


def test_random_input_keeps_its_batch_standard_errors_in_a_power_run():
    sysm = SYSTEMS["physical-coil"]()
    full = ms.simulate(sysm, NOISE, 2.0, method="rk4", store=False, settle=0.5)
    lean = ms.simulate(sysm, NOISE, 2.0, method="rk4", store=False, settle=0.5, summary="power")
    assert_same_summary(lean.summary, full.summary)
    assert "mean_electrical_power_W_se" in lean.summary and "a_w_m_s2_se" not in lean.summary


def test_batch_power_summary_matches_single_power_runs():
    pts = [(SYSTEMS[n](), _input(n)) for n in SYSTEMS] + [(SYSTEMS["paper"](), NOISE)]
    out = run_batch(pts, 0.5, workers=1, summary="power")
    full = run_batch(pts, 0.5, workers=1)
    for (sysm, exc), a, b in zip(pts, out, full, strict=True):
        single = ms.simulate(sysm, exc, 0.5, store=False, summary="power")
        assert a.summary.keys() == single.summary.keys()
        assert_same_summary(a.summary, single.summary)
        assert_same_summary(a.summary, b.summary)
        assert "rms_body_acceleration_m_s2" in b.summary and "rms_body_acceleration_m_s2" not in a.summary


def test_a_run_that_does_not_read_the_weighting_does_not_design_its_filter(monkeypatch):
    from magspring.solve import api

    designed = []
    real = api._wk_filter
    monkeypatch.setattr(api, "_wk_filter", lambda fs: designed.append(fs) or real(fs))
    system, sine = SYSTEMS["paper"](), ms.Sinusoid(frequency=3.0, amplitude=2.0)
    for summary in ("power", "unweighted"):
        (b,) = run_batch([(system, sine)], 1.0, workers=1, summary=summary)
        r = ms.simulate(system, sine, 1.0, store=False, summary=summary)
        r2 = ms.simulate(system, sine, 1.0, summary=summary, signals=("gap",))
        assert designed == []  # none of them reads the weighted acceleration
        for res in (b, r, r2):
            assert res.stats["wk_filter"] == (f"not computed: summary={summary!r} does not read the ISO 2631-1 "
                                              f"weighted acceleration")
    # what reads it designs it: a full summary (single and batched), and a stored weighted acceleration
    full = ms.simulate(system, sine, 1.0, store=False)
    (bfull,) = run_batch([(system, sine)], 1.0, workers=1)
    aw = ms.simulate(system, sine, 1.0, summary="power", signals=("weighted_body_acceleration",))
    assert len(designed) == 3
    for res in (full, bfull, aw):
        assert res.stats["wk_filter"].startswith("ISO 2631-1 Wk")
    assert np.any(np.asarray(aw["weighted_body_acceleration"]) != 0.0)
    assert full.summary["a_w_m_s2"] > 0.0 and bfull.summary["a_w_m_s2"] == full.summary["a_w_m_s2"]
