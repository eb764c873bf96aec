"""Bad arguments to ``simulate`` and ``run_batch`` give one clear InputError naming the argument, the value given and
the fix - never a TypeError, ZeroDivisionError or numpy error from inside, nor a run that silently ignores them."""

from __future__ import annotations

import math
import warnings

import pytest

import magspring as ms
from magspring.errors import InputError
from magspring.solve.batch import BatchPoint, run_batch, run_batches

P = ms.PaperModel.from_preset("paper-n52")
S = ms.Sinusoid(frequency=10, amplitude=10)


def _refused(call, *words):
    """``call()`` raises an InputError (a ValueError) on one line that contains every one of ``words``."""
    with pytest.raises(InputError) as exc:
        call()
    msg = str(exc.value)
    assert isinstance(exc.value, ValueError) and "\n" not in msg, msg
    for w in words:
        assert w in msg, (w, msg)
    return msg


# 1. signals


@pytest.mark.parametrize("bad, words", [
    (5, ("signals must be a name or a sequence of names", "got 5", "valid signals: gap")),
    (b"gap", ("signals must be a name or a sequence of names", "got b'gap'")),
    ([1], ("signals must be names (str)", "got 1 (int) at index 0")),
    (["gap", ["velocity"]], ("got ['velocity'] (list) at index 1",)),
])
def test_signals_not_names_are_refused(bad, words):
    _refused(lambda: ms.simulate(P, S, 0.1, signals=bad), *words)


def test_signals_names_still_accepted():
    r = ms.simulate(P, S, 0.1, signals="gap")
    assert list(r.signals) == ["gap"]
    r = ms.simulate(P, S, 0.1, signals=iter(["gap", "velocity"]))  # any iterable of names
    assert list(r.signals) == ["gap", "velocity"]


# 2. run_batch's options are checked as simulate's


@pytest.mark.parametrize("kw, words", [
    ({"output_rate": 0}, ("output_rate must be > 0", "got 0")),
    ({"output_rate": math.inf}, ("output_rate must be finite", "got inf")),
    ({"output_rate": math.nan}, ("output_rate must be finite", "got nan")),
    ({"max_step": 0}, ("max_step must be > 0 [s]", "got 0", "math.inf: no limit")),
    ({"max_step": "x"}, ("max_step must be > 0 [s]", "got 'x'")),
    ({"rtol": 1e-20}, ("rtol must be >=", "100 machine epsilons", "got 1e-20")),
    ({"workers": 2.5}, ("workers must be an integer >= 1", "got 2.5 (float)", "workers=None")),
    ({"workers": 0}, ("workers must be an integer >= 1", "got 0")),
    ({"workers": True}, ("workers must be an integer >= 1", "got True (bool)")),
    ({"chunk_size": 0}, ("chunk_size must be an integer >= 1", "got 0", "chunk_size=None")),
    ({"chunk_size": 1.5}, ("chunk_size must be an integer >= 1", "got 1.5")),
    ({"max_steps": 0}, ("max_steps must be an integer >= 1", "got 0")),
])
def test_run_batch_options_are_refused(kw, words):
    _refused(lambda: run_batch([(P, S)], 0.1, **kw), *words)


def test_run_batches_options_are_refused():
    _refused(lambda: run_batches([([(P, S)], 0.1, {"output_rate": 0})]), "output_rate must be > 0")
    _refused(lambda: run_batches([([(P, S)], 0.1, {})], workers=0), "workers must be an integer >= 1, got 0")


def test_run_batch_points_must_be_pairs():
    _refused(lambda: run_batch([P, S], 0.1), "each point must be a BatchPoint or a (system, excitation) pair",
             "got PaperModel at index 0")
    _refused(lambda: run_batch([(P, S), (P, S, S)], 0.1), "got tuple at index 1")
    _refused(lambda: run_batch(P, 0.1), "points must be a sequence", "got PaperModel")


def test_run_batch_valid_options_still_run():
    rs = run_batch([BatchPoint(P, S), [P, S]], 0.1, workers=1, chunk_size=1, max_steps=10**6, output_rate=1000)
    assert [r.status for r in rs] == ["ok", "ok"]


# 3. atol


@pytest.mark.parametrize("bad, words", [
    ([1e-9, 1e-9], ("atol must be a number > 0, or 6 of them, one per state component (gap_deviation, velocity",
                    "got 2 value(s) of shape (2,)", "atol=None")),
    ([[1e-9] * 6], ("shape (1, 6)",)),
    ("x", ("atol must be a number > 0, or 6 of them", "got 'x'")),
    (math.nan, ("atol must be a number > 0", "got nan")),
    (True, ("got True",)),
    (-1.0, ("atol must be > 0 for every state component (gap_deviation", "got -1.0", "e.g. atol=1e-9")),
    ([1e-9, 1e-9, 0.0, 1e-9, 1e-9, 1e-9], ("atol must be > 0 for every state component", "0.0")),
])
def test_atol_is_refused_with_the_value_and_the_shape(bad, words):
    _refused(lambda: ms.simulate(P, S, 0.1, atol=bad), *words)


def test_atol_scalar_and_vector_give_the_same_run():
    a = ms.simulate(P, S, 0.1, atol=1e-9, store=False)
    b = ms.simulate(P, S, 0.1, atol=[1e-9] * 6, store=False)
    assert a.summary == b.summary and a.stats["atol"] == b.stats["atol"] == [1e-9] * 6


# 4. max_steps


@pytest.mark.parametrize("bad", [0, -5, 2.5, True, 5e7, "100"])
def test_max_steps_must_be_a_positive_int(bad):
    _refused(lambda: ms.simulate(P, S, 0.1, max_steps=bad), "max_steps must be an integer >= 1", f"got {bad!r}")


def test_max_steps_is_checked_on_a_kept_plan_too():
    ms.simulate(P, S, 0.1, store=False)  # the plan of this argument set is kept...
    _refused(lambda: ms.simulate(P, S, 0.1, store=False, max_steps=0), "got 0")  # ...but not for another max_steps


def test_max_step_that_cannot_cover_the_duration_within_max_steps_is_refused():
    # every step is at most max_step long: 1 s / 1e-4 s = 1e4 steps > 1000, a true lower bound (the old code ran and
    # returned status "max-steps")
    _refused(lambda: ms.simulate(P, S, 1.0, max_step=1e-4, max_steps=1000), "max_step=0.0001 s",
             "at least 1e+04 steps", "max_steps=1000", "raise max_steps")
    _refused(lambda: run_batch([(P, S)], 1.0, max_step=1e-4, max_steps=1000, method="dp54"), "max_steps=1000")
    r = ms.simulate(P, S, 0.1, max_step=1e-4, max_steps=1000, store=False)  # 1000 steps of 1e-4 s: may finish
    assert r.status == "ok"
    assert ms.simulate(P, S, 1.0, method="rk4", max_step=1e-4, max_steps=1000).status == "ok"  # RK4: unused


# 5. RK4 step


def test_rk4_step_not_shorter_than_the_duration_is_refused():
    _refused(lambda: ms.simulate(P, S, 1.0, method="rk4", step=10.0), "the RK4 step (10 s)",
             "shorter than the duration (1 s)", "step=None")
    _refused(lambda: ms.simulate(P, S, 1.0, method="rk4", step=1.0), "the RK4 step (1 s)")
    _refused(lambda: ms.simulate(P, S, 1.0, method="rk4", step=0.0), "step must be > 0")


def test_rk4_tiny_step_is_counted_against_the_work_limit():
    # the up-front estimate counts duration / step RK4 steps of the given step
    _refused(lambda: ms.simulate(P, S, 2.0, method="rk4", step=1e-10, store=False), "2e+10 RK4 steps of 1e-10 s",
             "MAX_RUN_WORK")


def test_output_rate_is_checked_before_the_noise_band():
    noise = ms.WhiteNoise(psd=1.0, band=20.0, seed=1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        _refused(lambda: ms.simulate(P, noise, 0.1, output_rate="x"), "output_rate must be a real number", "'x'")


def test_requested_signals_that_will_not_be_stored_are_named_in_a_warning():
    paper = ms.PaperModel.from_preset("paper-n52")
    sine = ms.Sinusoid(frequency=10.0, amplitude=10.0)
    with pytest.warns(UserWarning, match=r"signals \['tyre_force'\] do not apply to this system"):
        r = ms.simulate(paper, sine, 0.2, signals=("gap", "tyre_force"))
    assert list(r.signals) == ["gap"]
    with pytest.warns(UserWarning, match=r"signals=\['gap'\] has no effect with store=False"):
        r = ms.simulate(paper, sine, 0.2, signals=("gap",), store=False)
    assert r.signals == {}
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # signals that apply and are stored: no warning
        ms.simulate(ms.QuarterCar.from_preset("medium-car"), sine, 0.2, signals=("gap", "tyre_force"))


def test_an_rk4_step_given_to_an_adaptive_run_is_named_in_a_warning():
    with pytest.warns(UserWarning, match=r"step=0.001 is the fixed step of method='rk4'; the dop853 run ignores it"):
        r = ms.simulate(P, S, 0.2, method="dop853", step=1e-3)
    assert r.status == "ok"
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the step of an RK4 run: no warning
        ms.simulate(P, S, 0.2, method="rk4", step=1e-3)
