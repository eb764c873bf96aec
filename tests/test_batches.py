"""Several batches on one pool (``run_batches``) and the lean summaries the studies ask for (issue 21: the warm cost
of ``magspring reproduce``).

``run_batches`` only schedules: each job must give exactly (bit for bit) what ``run_batch`` gives it alone.
``summary="unweighted"`` and ``standard_errors=False`` only leave work out: every value they report must be the full
run's value, exactly, and what they leave out must be absent. The forensics runs ask for both: their readings must
be the full summary's.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import magspring as ms
from conftest import same_values
from magspring.errors import InputError
from magspring.solve.batch import run_batch, run_batches
from magspring.solve.compiled import omit_mask
from magspring.solve.kernels import layout as L

PAPER = ms.PaperModel.from_preset("paper-n52", radicand_rule="abs")
PHYS = ms.PhysicalModel.from_preset("paper-n52")
NOISE = ms.WhiteNoise(psd=1e-3, band=200.0, seed=3)
AW_KEYS = ("a_w_m_s2", "vdv_m_s175", "crest_factor_weighted", "iso_comfort_band", "iso_comfort_bands")


def _jobs():
    road = ms.SampledSignal(dt=0.01, displacement=0.01 * np.sin(np.linspace(0.0, 40.0, 301)))
    return [
        ([(PAPER, ms.Sinusoid(frequency=f, amplitude=3.0)) for f in (0.5, 2.0, 6.0)], 1.5,
         {"rtol": 1e-6, "settle": 0.3}),
        ([(PHYS, NOISE), (PAPER, NOISE)], 2.0, {"settle": 0.5}),
        ([(PAPER, road), (PHYS, road)], 2.5, {"settle": 1.0, "summary": "unweighted", "output_rate": 300.0}),
        ([], 1.0, {}),
        ([(PAPER, NOISE)], 1.0, {"summary": "power", "standard_errors": False}),
    ]


def test_run_batches_gives_each_job_what_run_batch_gives_it_alone():
    jobs = _jobs()
    got = run_batches(jobs, workers=2)
    assert [len(g) for g in got] == [len(p) for p, _, _ in jobs]
    for (pts, dur, opts), res in zip(jobs, got, strict=True):
        alone = run_batch(pts, dur, workers=1, **opts)
        for a, b in zip(alone, res, strict=True):
            assert a.status == b.status and a.message == b.message
            assert same_values(a.summary, b.summary)
            assert a.stats.get("function_evaluations") == b.stats.get("function_evaluations")
            assert a.ledger.residual_rel == b.ledger.residual_rel or (
                math.isnan(a.ledger.residual_rel) and math.isnan(b.ledger.residual_rel))


def test_run_batches_refuses_options_run_batch_does_not_take_per_batch():
    with pytest.raises(InputError, match="workers"):
        run_batches([([(PAPER, ms.Sinusoid(frequency=1.0, amplitude=1.0))], 1.0, {"workers": 2})])
    with pytest.raises(InputError, match="settle"):  # run_batch's own checks still apply to every job
        run_batches([([(PAPER, ms.Sinusoid(frequency=1.0, amplitude=1.0))], 1.0, {"settle": 2.0})])
    assert run_batches([]) == []


def test_unweighted_summary_is_the_full_one_without_the_weighted_metrics():
    assert omit_mask("unweighted") == L.OMIT_AW
    assert omit_mask("unweighted", stochastic=False) == L.OMIT_AW | L.OMIT_BATCH
    assert omit_mask("unweighted", sel=np.array([L.O_AW]), store=True) == 0  # a stored a_w needs the filter
    pts = [(PAPER, NOISE), (PHYS, ms.Sinusoid(frequency=2.0, amplitude=3.0))]
    full = run_batch(pts, 2.0, workers=1, settle=0.5)
    lean = run_batch(pts, 2.0, workers=1, settle=0.5, summary="unweighted")
    for a, b in zip(full, lean, strict=True):
        assert a.summary["a_w_m_s2"] > 0 and "vdv_m_s175" in a.summary
        kept = {k: v for k, v in a.summary.items() if not k.startswith(AW_KEYS)}
        assert same_values(kept, {k: v for k, v in b.summary.items() if not k.startswith(AW_KEYS)})
        assert not any(k.startswith(AW_KEYS) for k in b.summary)  # None values are left out of a summary
    one = ms.simulate(PAPER, NOISE, 2.0, settle=0.5, store=False, summary="unweighted")
    assert same_values(one.summary, lean[0].summary)


def test_no_standard_errors_keeps_every_value():
    full, lean = (run_batch([(PHYS, NOISE)], 2.0, workers=1, settle=0.5, standard_errors=se)[0] for se in (True, False))
    assert "mean_electrical_power_W_se" in full.summary
    assert not any(k.endswith("_se") for k in lean.summary)
    assert same_values({k: v for k, v in full.summary.items() if not k.endswith("_se")}, lean.summary)


def test_forensics_readings_are_the_full_summarys():
    from magspring.io.roads import load_brisbane_like_table
    from magspring.studies import forensics_roads as fr

    table = load_brisbane_like_table()
    systems = [PAPER, fr.with_damping_rule(fr.stiffened_model(PAPER, 5.0), 0.3)]
    ctx = {"seed": 1}
    for road in ("iso8608-profile", "feature-sine"):
        runs = fr._variant_jobs(systems, road, 3.61, table, 20.0, 30.0, 5.0, ctx)
        assert all(opts["summary"] == "unweighted" and not opts["standard_errors"] for _, _, opts in runs.jobs)
        lean, _ = fr._run_all(systems, [runs], 2)[0]
        full_jobs = [(p, d, {k: v for k, v in o.items() if k not in fr._RUN_OPTIONS}) for p, d, o in runs.jobs]
        full, _ = fr._variant_results(systems, runs, run_batches(full_jobs, workers=1))
        assert all(r["status"] == "ok" for r in full)
        assert same_values(lean, full)
