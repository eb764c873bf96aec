"""A run whose energy ledger does not close (too coarse an integration) says so: the flag "ledger-open" and a
sentence in its message, in single runs and batches; a run at the default tolerances carries neither."""

from __future__ import annotations

import magspring as ms
from magspring.result import FLAGS, LEDGER_OPEN_REL
from magspring.solve.batch import run_batch

SINE = ms.Sinusoid(frequency=10.0, amplitude=10.0)


def _paper():
    return ms.PaperModel.from_preset("paper-n52", radicand_rule="abs")


def test_a_coarse_run_is_flagged_and_says_how_far_its_ledger_is_open():
    r = ms.simulate(_paper(), SINE, 5.0, rtol=1e-2, store=False)
    assert r.status == "ok"
    assert r.ledger.residual_rel > LEDGER_OPEN_REL  # (0.53 here: half the input work unaccounted for)
    assert "ledger-open" in r.flags
    assert f"closes only to {r.ledger.residual_rel:.2g} of its largest term" in r.message
    assert "lower rtol" in r.message
    assert "ledger-open" in FLAGS


def test_runs_at_the_default_tolerances_are_not_flagged():
    for system in (_paper(), ms.PhysicalModel.from_preset("paper-n52"), ms.QuarterCar.from_preset("medium-car")):
        for method in ("auto", "rk4"):
            r = ms.simulate(system, SINE, 2.0, method=method, store=False)
            assert r.ledger.residual_rel < 1e-5
            assert "ledger-open" not in r.flags and "ledger" not in r.message


def test_batches_flag_the_same_runs():
    coarse, fine = run_batch([(_paper(), SINE), (_paper(), ms.Sinusoid(frequency=2.0, amplitude=1.0))], 5.0,
                             rtol=1e-2, workers=1)
    single = ms.simulate(_paper(), SINE, 5.0, rtol=1e-2, store=False)
    assert coarse.flags == single.flags and "ledger-open" in coarse.flags
    assert (fine.ledger.residual_rel > LEDGER_OPEN_REL) == ("ledger-open" in fine.flags)
