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


def test_warmup_says_what_it_compiles(capsys):
    assert main(["warmup"]) == 0
    text = capsys.readouterr().out
    for what, _run in WARMUPS.values():
        assert f"compiling or loading: {what}" in text
    assert "all compiled paths ready in" in text
