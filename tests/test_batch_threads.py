"""A threaded batch gives exactly the 1-thread results (issue 21 point 6: the results are assembled in the worker
threads; the order of points, chunks and threads must not change a single bit)."""

import math

import magspring as ms
from conftest import same_values
from magspring.solve.batch import run_batch


def test_threads_and_chunks_give_the_one_thread_results_exactly():
    paper = ms.PaperModel.from_preset("paper-n52", radicand_rule="abs")
    stop = ms.PaperModel.from_preset("paper-n52")  # the Eq. 9 rule stops some of these points: statuses differ
    phys = ms.PhysicalModel.from_preset("paper-n52")
    pts = [(m, ms.Sinusoid(frequency=f, amplitude=a)) for m in (paper, stop) for f in (0.3, 2.0, 7.0)
           for a in (0.5, 30.0, 95.0)]
    pts += [(phys, ms.Sinusoid(frequency=3.0, amplitude=2.0)), (phys, ms.WhiteNoise(psd=0.05, band=40.0, seed=3))]
    kw = {"rtol": 1e-6, "output_rate": 128.0, "settle": 0.5}
    one = run_batch(pts, 2.0, workers=1, **kw)
    assert len({r.status for r in one}) > 1  # ok and stopped points both present
    for workers, chunk in ((2, None), (2, 1), (3, 4)):
        many = run_batch(pts, 2.0, workers=workers, chunk_size=chunk, **kw)
        for k, (a, b) in enumerate(zip(one, many, strict=True)):
            assert a.status == b.status and a.message == b.message, k
            assert same_values(a.summary, b.summary), (k, workers, chunk)
            assert same_values(a.stats.get("function_evaluations"), b.stats.get("function_evaluations")), k
            assert a.ledger.residual_rel == b.ledger.residual_rel or (
                math.isnan(a.ledger.residual_rel) and math.isnan(b.ledger.residual_rel)), k
