"""Lean output samples (issue 21): a run without the force group whose stored signals are all read by the power
summary (``OMIT_AUX``, set by the kernels) computes at each sample only those observables, from the position and
velocity components of the state, and gives exactly the full run's values for everything it reports or stores
(but the sinusoid's values of the adaptive integrators' lean samples, to 1e-13 of their size: ``conftest``).
"""

from __future__ import annotations

import numpy as np
import pytest

import magspring as ms
from conftest import assert_same_accumulators, assert_same_signal, assert_same_summary, packed, run_packed
from magspring.result import SIGNALS
from magspring.solve import kernels as K

COIL = ms.Coil(k_t=75.0, r_coil=2.0, r_load=2.0)
SYSTEMS = {
    "paper": lambda: ms.PaperModel.from_preset("paper-n52", radicand_rule="abs"),
    "physical": lambda: ms.PhysicalModel.from_preset("paper-n52"),
    "physical-coil": lambda: ms.PhysicalModel.from_preset("paper-n52", coil=COIL),
    "quarter-car": lambda: ms.QuarterCar.from_preset("medium-car", device=None),
}
SINE = ms.Sinusoid(frequency=3.0, amplitude=4.0)
BUMPY = ms.Sinusoid(frequency=2.0, displacement=0.01)
NOISE = ms.WhiteNoise(psd=1e-3, band=200.0, seed=5)
IDX = {n: i for i, n in enumerate(SIGNALS)}
# the stored signals a lean run may keep (neither the force group nor OBS_AUX)
LEAN_SIGNALS = ("gap", "velocity", "base_acceleration", "eq11_power", "eq13_power_gap", "eq13_power_deviation",
                "eq9_radicand", "tyre_force", "tyre_contact")


def _input(name):
    return BUMPY if name == "quarter-car" else SINE


def test_the_lean_groups_are_what_the_power_summary_reads():
    assert set(K.POWER_ACC.tolist()) == {IDX[n] for n in ("gap", "velocity", "base_acceleration", "eq11_power",
                                                          "eq13_power_gap", "eq13_power_deviation", "tyre_force")}
    assert not np.any(K.OBS_GROUP[K.OBS_AUX > 0]), "an auxiliary observable is in the state group only"
    assert all(K.OBS_GROUP[IDX[n]] == 0 and K.OBS_AUX[IDX[n]] == 0 for n in LEAN_SIGNALS)
    assert K.OMIT_AUX not in (K.OMIT_FORCE, K.OMIT_AW, K.OMIT_BATCH)


@pytest.mark.parametrize("method", ["dp54", "dop853", "rk4"])
@pytest.mark.parametrize("name", list(SYSTEMS))
@pytest.mark.filterwarnings("ignore:signals .* do not apply to this system")  # one list for every model
def test_lean_stored_signals_and_summary_are_the_full_runs(name, method):
    """Stored lean signals, summary, ledger and counters equal the full run's, with an averaging window that opens
    inside the run (the sample that opens it reads the whole state)."""
    sysm, exc = SYSTEMS[name](), _input(name)
    kw = {"method": method, "settle": 0.37, "rtol": 1e-7}
    full = ms.simulate(sysm, exc, 1.0, **kw)
    lean = ms.simulate(sysm, exc, 1.0, **kw, summary="power", signals=LEAN_SIGNALS)
    assert full.status == lean.status == "ok"
    assert np.array_equal(lean.time, full.time)
    assert lean.signals and set(lean.signals) <= set(full.signals)
    for s in lean.signals:
        assert_same_signal(s, lean, full)  # (the sinusoid's values of the adaptive lean samples: to 1e-13)
    assert_same_summary(lean.summary, full.summary)
    assert lean.ledger.as_dict() == full.ledger.as_dict()
    assert lean.stats["function_evaluations"] == full.stats["function_evaluations"]


def test_random_input_in_a_lean_run_keeps_its_batches():
    """Random input: the lean samples read the whole state (the batch starts need it); the standard errors are the
    full run's."""
    sysm = SYSTEMS["physical-coil"]()
    kw = {"method": "rk4", "settle": 0.5}
    full = ms.simulate(sysm, NOISE, 2.0, **kw)
    lean = ms.simulate(sysm, NOISE, 2.0, **kw, summary="power", signals=("gap", "velocity"))
    assert "mean_electrical_power_W_se" in lean.summary
    for k, v in lean.summary.items():
        assert full.summary[k] == v, k
    assert np.array_equal(lean["gap"], full["gap"])


@pytest.mark.parametrize("method", ["dp54", "dop853", "rk4"])
@pytest.mark.parametrize("stored", [("gap", "velocity"), ("gap", "excitation")])
def test_auxiliary_observables_are_computed_only_when_stored(method, stored):
    """Without the force group the kernels leave the auxiliary observables (excitation, magnet force, base velocity
    and displacement, coil current and voltage, unsprung displacement) out unless a stored signal is one of them:
    the excitation's accumulators then keep their initial values; the accumulated lean observables, the counters
    and the final and window-start states are the full run's either way."""
    ps, pe = packed(SYSTEMS["physical-coil"](), SINE, 1.0)
    sel = np.array([IDX[s] for s in stored], dtype=np.int64)
    kw = {"settle": 0.2, "store": True, "sel": sel}

    full = run_packed(method, ps, pe, 0, **kw)
    lean = run_packed(method, ps, pe, K.OMIT_FORCE | K.OMIT_AW | K.OMIT_BATCH, **kw)
    assert_same_accumulators(lean.acc, full.acc, int(full.info[K.I_NACC]))
    assert np.array_equal(lean.obs, full.obs)
    assert np.array_equal(lean.info, full.info)
    assert np.array_equal(lean.s_final, full.s_final) and np.array_equal(lean.s_settle, full.s_settle)
    exc_acc = lean.acc[:5, K.O_EXC]
    if "excitation" in stored:
        assert np.array_equal(exc_acc, full.acc[:5, K.O_EXC])
    else:
        assert np.array_equal(exc_acc, [0.0, 0.0, 0.0, -np.inf, np.inf])
