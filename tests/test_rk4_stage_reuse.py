"""RK4's first stage reuses the right-hand side an output sample has just evaluated at the same time and state
(issue 21: the sample and the stage computed the same derivative twice).

The reuse must not change a bit: a run whose samples do not evaluate the right-hand side (the force group left out,
``OMIT_FORCE``) evaluates every stage itself, so its trajectory, counters and every statistic it shares with the full
run must equal the full run's exactly; with the reuse wrong (a stale or a different derivative) they would not.
"""

from __future__ import annotations

import numpy as np
import pytest

import magspring as ms
from conftest import packed, run_packed
from magspring.result import SIGNALS
from magspring.solve import kernels as K
from magspring.solve.compiled import run_rk4

IDX = {n: i for i, n in enumerate(SIGNALS)}
COIL = ms.Coil(k_t=75.0, r_coil=2.0, r_load=2.0, inductance=5e-3)
SYSTEMS = {
    "paper": lambda: ms.PaperModel.from_preset("paper-n52", radicand_rule="abs"),
    "physical": lambda: ms.PhysicalModel.from_preset("paper-n52"),
    "physical-coil-inductance": lambda: ms.PhysicalModel.from_preset("paper-n52", coil=COIL),
    "quarter-car": lambda: ms.QuarterCar.from_preset("medium-car"),
    "quarter-car-plain": lambda: ms.QuarterCar.from_preset("medium-car", device=None),
}
NOISE = ms.WhiteNoise(psd=1e-3, band=200.0, seed=7)
BUMPY = ms.Sinusoid(frequency=2.0, displacement=0.01)
SINE = ms.Sinusoid(frequency=3.0, amplitude=4.0)
STORED = np.array([IDX["gap"], IDX["velocity"]], dtype=np.int64)


def _same_trajectory(full, plain):
    assert np.array_equal(full.s_final, plain.s_final)
    assert np.array_equal(full.s_settle, plain.s_settle)
    assert np.array_equal(full.info, plain.info)
    assert np.array_equal(full.time, plain.time) and np.array_equal(full.obs, plain.obs)
    ix = K.POWER_ACC  # the statistics both runs accumulate
    assert np.array_equal(full.acc[:5, ix], plain.acc[:5, ix])


@pytest.mark.parametrize("name", list(SYSTEMS))
@pytest.mark.parametrize("inp", ["sine", "noise"])
def test_reused_first_stage_leaves_the_run_unchanged(name, inp):
    exc = NOISE if inp == "noise" else (BUMPY if name.startswith("quarter") else SINE)
    ps, pe = packed(SYSTEMS[name](), exc, 1.0)
    kw = {"settle": 0.3, "store": True, "sel": STORED}
    full = run_packed("rk4", ps, pe, 0, **kw)  # samples evaluate the right-hand side: the next stage reuses it
    plain = run_packed("rk4", ps, pe, K.OMIT_FORCE | K.OMIT_AW | K.OMIT_BATCH, **kw)  # every stage evaluated
    assert full.info[K.I_STATUS] == K.ST_OK
    _same_trajectory(full, plain)


@pytest.mark.parametrize("decim", [1, 3])
def test_reuse_at_every_step_and_at_the_end_of_a_sampled_record(decim):
    """Samples at every step (decim 1) and at every third; the run ends on the record's last sample, where the
    sample's interpolation clamps differently from the stage's (no reuse there)."""
    rate = 1000.0
    t = np.arange(0.0, 0.5 + 0.5 / rate, 1.0 / rate)
    rng = np.random.default_rng(11)
    rec = ms.SampledSignal.from_arrays(t, acceleration=rng.normal(0.0, 3.0, t.size))
    ps, pe = packed(ms.PhysicalModel.from_preset("paper-n52"), rec, float(t[-1]))
    kw = {"settle": 0.1, "store": True, "sel": STORED}
    full = run_rk4(ps, pe, float(t[-1]), h=1.0 / rate, decim=decim, omit=0, **kw)
    plain = run_rk4(ps, pe, float(t[-1]), h=1.0 / rate, decim=decim, omit=K.OMIT_FORCE | K.OMIT_AW | K.OMIT_BATCH,
                    **kw)
    assert full.info[K.I_STATUS] == K.ST_OK
    _same_trajectory(full, plain)


def test_simulate_reports_four_stage_evaluations_per_step():
    """The evaluation count is the stages' (4 per step), the reused ones included."""
    r = ms.simulate(SYSTEMS["physical"](), SINE, 0.5, method="rk4")
    assert r.stats["function_evaluations"] == 4 * r.stats["steps"]
