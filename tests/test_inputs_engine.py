"""Requests too large for memory or time are refused up front with an InputError that gives the numbers and the fix
(issue 14, item 1): no MemoryError traceback, no run that cannot finish."""

from __future__ import annotations

import pytest

import magspring as ms
from magspring.cli import main
from magspring.errors import InputError
from magspring.excitation import signals as sig
from magspring.solve import api
from magspring.solve.batch import run_batch

SYS = ms.PhysicalModel.from_preset("paper-n52")
SINE = ms.Sinusoid(frequency=10.0, amplitude=10.0)


def _err_line(capsys) -> str:
    cap = capsys.readouterr()
    lines = cap.err.strip().splitlines()
    assert len(lines) == 1, cap.err  # one error line, no traceback
    assert lines[0].startswith("magspring: error: ")
    assert cap.out == ""
    return lines[0]


def test_cli_duration_1e9_is_refused_with_the_numbers(capsys):
    argv = ["simulate", "--excitation", "sine", "--frequency", "10", "--amplitude", "10", "--duration", "1e9"]
    assert main(argv) == 2
    line = _err_line(capsys)
    for w in ("5e+11 samples", "TB", "MAX_STORED_BYTES", "store=False", "--duration", "integration steps"):
        assert w in line, (w, line)


def test_cli_frequency_1e9_is_refused_with_the_numbers(capsys):
    argv = ["simulate", "--excitation", "sine", "--frequency", "1e9", "--amplitude", "10"]
    assert main(argv) == 2
    line = _err_line(capsys)
    for w in ("2e+11 integration steps", "1e+09 Hz", "lower the excitation frequency", "MAX_RUN_WORK"):
        assert w in line, (w, line)


def test_python_output_rate_1e12_is_refused():
    with pytest.raises(InputError, match=r"output rate 1e\+12 Hz\) needs .* TB") as exc:
        ms.simulate(SYS, SINE, 20.0, output_rate=1e12)
    assert "lower output_rate" in str(exc.value)


def test_store_false_does_not_lift_the_work_limit():
    # the work estimate (steps + output samples) applies without trajectories too; max_steps is small so that the
    # old code returns quickly (status "max-steps") instead of raising
    with pytest.raises(InputError, match="integration steps") as exc:
        ms.simulate(SYS, SINE, 1e9, store=False, max_steps=1000)
    assert "samples of" not in str(exc.value)  # nothing is stored: no storage complaint


def test_storage_limit_names_store_false_and_store_false_runs(monkeypatch):
    monkeypatch.setattr(api, "MAX_STORED_BYTES", 1e6)
    with pytest.raises(InputError, match="pass store=False"):
        ms.simulate(SYS, SINE, 1.0, output_rate=1e5)
    r = ms.simulate(SYS, SINE, 1.0, output_rate=1e5, store=False)
    assert r.status == "ok" and r.time.size == 0
    # fewer stored signals fit in the same limit (here: 2 columns x 1e5 samples x 8 bytes = 1.6 MB still too much,
    # 1e4 samples of one signal and time fit)
    r = ms.simulate(SYS, SINE, 1.0, output_rate=1e4, signals=["gap"])
    assert r.status == "ok" and list(r.signals) == ["gap"]


def test_check_run_size_estimates():
    est = api.check_run_size(20.0, 1e-3, "dp54", f_excitation=10.0, f_fast=2.0)
    assert est["output_samples"] == 20001
    assert est["stored_bytes"] == 8 * 20001 * (ms.result.SIGNALS.__len__() + 1)
    assert est["integration_steps"] == 20.0 * api.MIN_STEPS_PER_PERIOD * 10.0
    est = api.check_run_size(10.0, 1e-3, "rk4", h=1e-4, store=False)
    assert est["integration_steps"] == pytest.approx(1e5) and est["stored_bytes"] == 0.0


def test_white_noise_record_too_long_is_refused_before_allocating():
    noise = ms.WhiteNoise(psd=1.0, band=2000.0, seed=1)
    with pytest.raises(InputError, match=r"5e\+12 samples .*TB per float64 array.*shorten the duration"):
        noise.sample(1e9)
    with pytest.raises(InputError, match="MAX_RECORD_SAMPLES"):
        ms.combine(SINE, noise, duration=1e9)
    with pytest.raises(InputError, match="white-noise record"):
        ms.simulate(SYS, noise, 1e9, store=False)
    assert noise.samples_for(1.0) == 5001


def test_record_limit_is_a_module_attribute(monkeypatch):
    noise = ms.WhiteNoise(psd=1.0, band=20.0, seed=1)
    assert noise.sample(10.0).n == 501
    monkeypatch.setattr(sig, "MAX_RECORD_SAMPLES", 100)
    with pytest.raises(InputError, match=r"501 samples .* limit of 100 samples"):
        noise.sample(10.0)


def test_batch_refuses_a_point_too_large():
    with pytest.raises(InputError, match="integration steps"):
        run_batch([(SYS, ms.Sinusoid(frequency=1e9, amplitude=1.0))], 20.0, max_steps=1000)
