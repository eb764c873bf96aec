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


def _already(out) -> set:
    """Entries this test process had compiled or loaded before the warmup ran (not listed as new by it)."""
    return set(out.get("preloaded", []))


def test_warmup_says_what_it_compiles(capsys):
    assert main(["warmup"]) == 0
    text = capsys.readouterr().out
    for what, _run in WARMUPS.values():
        assert f"compiling or loading: {what}" in text
    assert "all compiled paths ready in" in text
