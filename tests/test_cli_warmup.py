"""``magspring warmup`` through the real entry point: every compiled path runs once and is reported."""

from __future__ import annotations

import json

from magspring.cli import main
from magspring.cli.warmup import WARMUPS


def test_warmup_runs_every_compiled_path_and_reports_it(capsys):
    assert main(["warmup", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [p["path"] for p in out["paths"]] == list(WARMUPS)
    assert all(p["seconds"] >= 0.0 for p in out["paths"])
    assert abs(out["total_s"] - sum(p["seconds"] for p in out["paths"])) < 1e-2
    assert "cache_dir" in out["numba_cache"]
    # together the paths call every specialised integrator entry (and the body kernel), each listed once
    from magspring.solve import kernels as K

    listed = [k for p in out["paths"] for k in p["kernels"]]
    assert len(listed) == len(set(listed))
    assert {e.py_func.__name__ for e in K.ENTRIES.values()} | {"integrate_body"} <= set(listed) | _already(out)
    assert all(set(p["compiled"]) <= set(p["kernels"]) for p in out["paths"])


def test_each_path_calls_the_entries_it_declares(capsys):
    """PATH_ENTRIES (which entries the second process takes) is what the paths really call."""
    from magspring.cli.warmup import PATH_ENTRIES
    from magspring.solve import jit

    assert list(PATH_ENTRIES) == list(WARMUPS)
    for key, (_what, run) in WARMUPS.items():
        with jit.recording() as called:
            run()
        entries = [k for k in called if k.startswith("integrate_") and k != "integrate_body"]
        assert entries == list(PATH_ENTRIES[key]), key


def test_the_second_process_takes_the_last_half_by_compile_time():
    from magspring.cli.warmup import _OWN_SECONDS, _second_process
    from magspring.solve.jit import COMPILE_SECONDS

    names = ["integrate_dp54_1dof_plain", "integrate_rk4_1dof_plain", "integrate_dop853_1dof",
             "integrate_dop853_2dof"]
    child = _second_process(names)
    assert child == names[len(names) - len(child):]  # a tail, in path order
    secs = {n: COMPILE_SECONDS[n][1] for n in names}
    half = 0.5 * (sum(secs.values()) + _OWN_SECONDS)
    assert sum(secs[n] for n in child) <= half < sum(secs[n] for n in names[len(names) - len(child) - 1:])
    assert _second_process([]) == []


def _already(out) -> set:
    """Entries this test process had compiled or loaded before the warmup ran (not listed as new by it)."""
    return set(out.get("preloaded", []))


def test_warmup_says_what_it_compiles(capsys):
    assert main(["warmup"]) == 0
    text = capsys.readouterr().out
    for what, _run in WARMUPS.values():
        assert f"compiling or loading: {what}" in text
    assert "all compiled paths ready in" in text
