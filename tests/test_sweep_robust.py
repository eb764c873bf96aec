"""Sweeps lose nothing and are never silently wrong: a kill at any moment resumes to the uninterrupted dataset,
a damaged chunk piece is recomputed (never used), and a huge sweep does not start without a confirmation."""

from __future__ import annotations

import io
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import textwrap
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import magspring.io.sweepstore as store_mod
import magspring.studies.sweep.run as sweep_mod  # where run_sweep looks up its executor and thresholds
from magspring.cli.app import main
from magspring.errors import InputError
from magspring.io.sweepstore import SweepStoreWarning, file_sha256, read_chunk, read_manifest
from magspring.studies.sweep import SweepSpec, estimate_sweep, run_sweep

# 3 chunks of 1 point, a few ms each
TINY_STUDY = """
[study]
name = "tiny"
metrics = ["mean_electrical_power_W", "max_travel_m"]
chunk_size = 1

[system]
kind = "physical"
preset = "bench"

[excitation]
kind = "sine"
amplitude = 1.0

[run]
duration = 0.2

[parameters."excitation.frequency"]
values = [1.0, 2.0, 3.0]
"""

# 10 chunks of 2 points, tens of ms each: long enough to be killed while it writes
SUBPROCESS_STUDY = """
[study]
name = "sigkill"
metrics = ["mean_electrical_power_W", "max_travel_m"]
chunk_size = 2

[system]
kind = "paper"
radicand_rule = "abs"

[excitation]
kind = "sine"

[run]
duration = "5s"

[parameters."excitation.frequency"]
range = { start = 0.5, stop = 8, num = 5, spacing = "log" }

[parameters."excitation.amplitude"]
values = [1.0, 10.0, 30.0, 50.0]
"""

HUGE_STUDY = """
[study]
name = "huge"
metrics = ["mean_electrical_power_W"]

[system]
kind = "physical"
preset = "bench"

[excitation]
kind = "sine"

[run]
duration = 0.2

[parameters."excitation.frequency"]
range = { start = 1, stop = 5, num = 500 }

[parameters."excitation.amplitude"]
range = { start = 0.1, stop = 1, num = 500 }

[parameters."excitation.phase"]
range = { start = 0, stop = 1, num = 400 }
"""


def _spec(tmp_path: Path, text: str = TINY_STUDY, name: str = "study.toml") -> SweepSpec:
    p = tmp_path / name
    p.write_text(textwrap.dedent(text), encoding="utf-8")
    return SweepSpec.from_toml(p)


def _run(spec: SweepSpec, out: Path, **kw) -> xr.Dataset:
    kw = {"progress": False, "workers": 1, "confirm": True, **kw}
    return run_sweep(spec, out, **kw)


def _assert_complete(out: Path, ref: xr.Dataset) -> None:
    """The folder holds the uninterrupted dataset, every piece matches its checksum, nothing is left over."""
    stored = xr.open_dataset(out / "result.nc", engine="h5netcdf").load()
    xr.testing.assert_equal(stored, ref)
    man = read_manifest(out)
    assert man["status"] == "complete" and man["chunks_done"] == list(range(man["n_chunks"]))
    for cid in range(man["n_chunks"]):
        assert file_sha256(out / "chunks" / f"chunk-{cid:06d}.nc") == man["chunk_sha256"][str(cid)]
    assert not (out / "sweep.lock").exists()
    left = [str(p.relative_to(out)) for p in out.rglob(".*")]
    assert left == [], f"temporary files left over: {left}"


# ------------------------------------------------------------------------------------------------------------------
# a kill at every write step (deterministic: the process dies with os._exit at the n-th file-system step)
# ------------------------------------------------------------------------------------------------------------------
_STEPS = (("os", "mkdir"), ("os", "link"), ("os", "replace"), ("os", "unlink"), ("tempfile", "mkstemp"))


def _install_steps(on_step) -> None:
    """Wrap the file-system calls a sweep makes; ``on_step(name)`` runs before each one.

    The folder a kill just after call k leaves is the one a kill just before call k + 1 leaves (a sweep computes
    between its writes, it does not write elsewhere), so "before each call" covers every state on disk.
    """
    mods = {"os": os, "tempfile": tempfile}
    for mod, name in _STEPS:
        real = getattr(mods[mod], name)

        def wrapped(*a, _real=real, _name=name, **k):
            on_step(_name)
            return _real(*a, **k)

        setattr(mods[mod], name, wrapped)


def _steps_of_a_run(spec: SweepSpec, out: Path) -> list[str]:
    seen: list[str] = []
    saved = {(m, n): getattr({"os": os, "tempfile": tempfile}[m], n) for m, n in _STEPS}
    try:
        _install_steps(seen.append)
        _run(spec, out)
    finally:
        for (m, n), f in saved.items():
            setattr({"os": os, "tempfile": tempfile}[m], n, f)
    return seen


def _killed_at(spec: SweepSpec, out: Path, step: int) -> int:
    """Run the sweep in a forked child that dies (os._exit, no clean-up) at file-system step ``step``."""
    pid = os.fork()
    if pid == 0:  # pragma: no cover - the child never returns into pytest
        code = 0
        try:
            count = [0]

            def on_step(name):
                if count[0] == step:
                    os._exit(99)
                count[0] += 1

            _install_steps(on_step)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                _run(spec, out)
        except BaseException:
            code = 1
        os._exit(code)
    _, status = os.waitpid(pid, 0)
    return os.waitstatus_to_exitcode(status)


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs os.fork")
def test_kill_at_every_write_step_resumes_to_the_uninterrupted_dataset(tmp_path, monkeypatch):
    monkeypatch.setattr(store_mod, "_THROTTLE_S", 0.0)  # the manifest is refreshed after every chunk: more states
    spec = _spec(tmp_path)
    ref = _run(spec, tmp_path / "ref")
    steps = _steps_of_a_run(spec, tmp_path / "count")
    assert len(steps) >= 6 + 2 * len(spec.chunks)  # folder, lock, manifest, pieces, result, ...
    states = set()
    failures: list[str] = []
    for k in range(len(steps)):
        out = tmp_path / f"kill-{k:03d}"
        code = _killed_at(spec, out, k)
        assert code == 99, f"the child did not die at step {k} {steps[k]} (exit code {code})"
        left = tuple(sorted(str(p.relative_to(out)) for p in out.rglob("*"))) if out.exists() else ()
        states.add(left)
        try:
            resumed = _run(spec, out, resume=True)
            xr.testing.assert_equal(resumed, ref)
            _assert_complete(out, ref)
        except Exception as exc:  # collected, so that the report lists every state that does not resume
            failures.append(f"killed before step {k} ({steps[k]}), folder {left}: {type(exc).__name__}: {exc}")
    assert not failures, "\n".join(failures)
    # the kills covered the first moments (a lock and a temporary manifest only) up to the last write
    assert any("sweep.lock" in s and not any(x == "manifest.json" for x in s) for s in states)
    assert any(any(x.startswith(".manifest.json.") for x in s) and "manifest.json" not in s for s in states)
    assert any("result.nc" in s and "sweep.lock" in s for s in states)


def test_first_millisecond_leftovers_resume_and_foreign_files_are_still_refused(tmp_path):
    spec = _spec(tmp_path)
    ref = _run(spec, tmp_path / "ref")
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    for extra in ((), ("chunks",)):
        out = tmp_path / f"early{len(extra)}"
        out.mkdir()
        (out / "sweep.lock").write_text(json.dumps({"pid": dead.pid, "host": socket.gethostname()}))
        (out / ".manifest.json.k2j_8x1q.tmp.json").write_text('{"format": "magspring-sw')
        for d in extra:
            (out / d).mkdir()
            (out / d / ".chunk-000000.nc.abcd1234.tmp.nc").write_bytes(b"CDF")
        resumed = _run(spec, out, resume=True)
        xr.testing.assert_equal(resumed, ref)
        _assert_complete(out, ref)
    # ... but leftovers next to a file magspring did not write are not a sweep folder
    out = tmp_path / "foreign"
    out.mkdir()
    (out / "sweep.lock").write_text(json.dumps({"pid": dead.pid, "host": socket.gethostname()}))
    (out / ".manifest.json.k2j_8x1q.tmp.json").write_text("{")
    (out / "notes.txt").write_text("keep me")
    with pytest.raises(InputError, match="not a magspring sweep folder"):
        _run(spec, out, resume=True)
    assert (out / "notes.txt").read_text() == "keep me" and (out / ".manifest.json.k2j_8x1q.tmp.json").exists()


def test_stale_and_live_locks(tmp_path):
    spec = _spec(tmp_path)
    ref = _run(spec, tmp_path / "ref")
    host = socket.gethostname()
    # a live process whose start time is not the lock's: the pid was reused, the writer is gone
    out = tmp_path / "reused"
    out.mkdir()
    (out / "sweep.lock").write_text(json.dumps({"pid": os.getppid(), "host": host, "proc_start": "-1"}))
    xr.testing.assert_equal(_run(spec, out), ref)
    # a lock left empty (a writer killed between creating and filling it) is stale once it is old
    out = tmp_path / "empty"
    out.mkdir()
    (out / "sweep.lock").write_text("")
    with pytest.raises(InputError, match=r"empty lock file sweep\.lock.*retry in"):
        _run(spec, out)
    old = time.time() - 3600
    os.utime(out / "sweep.lock", (old, old))
    xr.testing.assert_equal(_run(spec, out), ref)
    # the lock of a live sweep (same pid and start time) is refused, and left in place
    out = tmp_path / "live"
    out.mkdir()
    info = {"pid": os.getppid(), "host": host, "proc_start": store_mod._proc_start(os.getppid())}
    (out / "sweep.lock").write_text(json.dumps(info))
    with pytest.raises(InputError, match=r"another magspring sweep \(pid"):
        _run(spec, out)
    assert json.loads((out / "sweep.lock").read_text()) == info
    # another host's lock cannot be checked: refused
    (out / "sweep.lock").write_text(json.dumps({"pid": 1, "host": host + "-elsewhere"}))
    with pytest.raises(InputError, match="locked by a sweep on host"):
        _run(spec, out)


def test_sweep_lock_is_written_complete_and_released(tmp_path):
    spec = _spec(tmp_path)
    out = tmp_path / "s"
    seen = []

    def on_chunk(done, total, failed):
        seen.append(json.loads((out / "sweep.lock").read_text()))

    _run(spec, out, on_chunk=on_chunk)
    assert seen and all(s["pid"] == os.getpid() and s["host"] == socket.gethostname() for s in seen)
    assert not (out / "sweep.lock").exists()


@pytest.mark.skipif(sys.platform == "win32", reason="SIGKILL")
def test_sigkill_subprocess_from_the_first_millisecond_resumes(tmp_path):
    """Real kills: as soon as the lock appears (the first millisecond of writing), and after the first pieces."""
    study = tmp_path / "study.toml"
    study.write_text(textwrap.dedent(SUBPROCESS_STUDY), encoding="utf-8")
    spec = SweepSpec.from_toml(study)
    triggers = {
        "lock": lambda out: (out / "sweep.lock").exists(),
        "pieces": lambda out: len(list((out / "chunks").glob("chunk-*.nc"))) >= 3 if (out / "chunks").is_dir()
        else False,
    }
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    procs = {}
    for name in triggers:
        out = tmp_path / name
        procs[name] = (out, subprocess.Popen([sys.executable, "-m", "magspring", "sweep", str(study), "--out",
                                              str(out), "--workers", "1"], stdin=subprocess.DEVNULL,
                                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env))
    killed = {}
    try:
        deadline = time.monotonic() + 90
        while len(killed) < len(procs) and time.monotonic() < deadline:
            for name, (out, proc) in procs.items():
                if name not in killed and (triggers[name](out) or proc.poll() is not None):
                    proc.send_signal(signal.SIGKILL)
                    killed[name] = proc.wait(timeout=30)
            time.sleep(0.0005)
    finally:
        for _out, proc in procs.values():
            if proc.poll() is None:
                proc.kill()
                proc.wait(timeout=30)
    for name, (_out, proc) in procs.items():
        assert killed.get(name) == -signal.SIGKILL, f"{name}: {proc.stderr.read().decode()[-2000:]}"
    assert not (tmp_path / "pieces" / "result.nc").exists(), "the last kill landed after the end"
    ref = _run(spec, tmp_path / "ref", workers=2)
    for out, _proc in procs.values():
        resumed = _run(spec, out, resume=True, workers=2)
        xr.testing.assert_equal(resumed, ref)
        _assert_complete(out, ref)


# ------------------------------------------------------------------------------------------------------------------
# damaged chunk pieces
# ------------------------------------------------------------------------------------------------------------------
def _flip_a_metric(piece: Path, metric: str = "mean_electrical_power_W") -> float:
    """Flip one exponent bit of a stored metric value in place (the file keeps its size); return the value."""
    rec = read_chunk(piece)
    vals = rec["floats"][metric]
    v = float(vals[np.isfinite(vals)][0])
    raw = bytearray(piece.read_bytes())
    needle = np.array([v], dtype=">f8").tobytes()
    at = bytes(raw).index(needle)
    raw[at] ^= 0x20  # an exponent bit: the value becomes ~1e150 times larger or smaller
    size = piece.stat().st_size
    piece.write_bytes(bytes(raw))
    assert piece.stat().st_size == size
    assert not np.array_equal(read_chunk(piece)["floats"][metric], vals, equal_nan=True)  # still readable
    return v


def test_bit_flipped_chunk_is_recomputed_not_used(tmp_path):
    spec = _spec(tmp_path)
    out = tmp_path / "s"
    ref = _run(spec, out)
    piece = out / "chunks" / "chunk-000001.nc"
    _flip_a_metric(piece)
    with pytest.warns(SweepStoreWarning, match=r"chunk-000001\.nc.*damaged.*SHA-256.*chunk 1 is recomputed"):
        again = _run(spec, out, resume=True)
    assert again.attrs["chunks_computed"] == 1 and again.attrs["chunks_reused"] == len(spec.chunks) - 1
    xr.testing.assert_equal(again, ref)
    _assert_complete(out, ref)
    assert read_manifest(out)["sessions"][-1]["chunks_damaged"] == [1]


def test_bit_flipped_chunk_without_a_recorded_checksum_is_recomputed(tmp_path):
    """A piece finished after the last manifest refresh is checked against the digest stored in it."""
    spec = _spec(tmp_path)
    out = tmp_path / "s"
    ref = _run(spec, out)
    man = json.loads((out / "manifest.json").read_text())
    del man["chunk_sha256"]["2"]
    man["chunks_done"].remove(2)
    sound = out / "chunks" / "chunk-000000.nc"
    man["chunk_sha256"].pop("0")
    (out / "manifest.json").write_text(json.dumps(man))
    _flip_a_metric(out / "chunks" / "chunk-000002.nc")
    before = file_sha256(sound)
    with pytest.warns(SweepStoreWarning, match=r"chunk-000002\.nc.*damaged.*content") as rec:
        again = _run(spec, out, resume=True)
    assert len([w for w in rec if issubclass(w.category, SweepStoreWarning)]) == 1  # the sound piece is kept
    assert again.attrs["chunks_computed"] == 1 and file_sha256(sound) == before
    xr.testing.assert_equal(again, ref)
    _assert_complete(out, ref)


def test_piece_damaged_during_the_run_is_rewritten_before_result(tmp_path):
    spec = _spec(tmp_path)
    ref = _run(spec, tmp_path / "ref")
    out = tmp_path / "s"
    flipped = []

    def on_chunk(done, total, failed):
        if not flipped:
            piece = next((out / "chunks").glob("chunk-*.nc"))
            _flip_a_metric(piece)
            flipped.append(piece.name)

    with pytest.warns(SweepStoreWarning, match=r"chunk-\d+\.nc.*changed on disk.*rewritten") as rec:
        ds = _run(spec, out, on_chunk=on_chunk)
    assert flipped and flipped[0] in str(rec[0].message)
    xr.testing.assert_equal(ds, ref)
    _assert_complete(out, ref)
    with warnings.catch_warnings():
        warnings.simplefilter("error", SweepStoreWarning)
        again = _run(spec, out, resume=True)
    assert again.attrs["chunks_computed"] == 0
    xr.testing.assert_equal(again, ref)


def test_cli_resume_names_the_damaged_chunk(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(sys, "stdin", io.StringIO(""))
    study = tmp_path / "study.toml"
    study.write_text(textwrap.dedent(TINY_STUDY), encoding="utf-8")
    out = tmp_path / "s"
    assert main(["sweep", str(study), "--out", str(out), "--workers", "1", "--json"]) == 0
    ref = json.loads(capsys.readouterr().out)
    _flip_a_metric(out / "chunks" / "chunk-000000.nc")
    assert main(["sweep", str(study), "--out", str(out), "--workers", "1", "--json", "--resume"]) == 0
    cap = capsys.readouterr()
    rep = json.loads(cap.out)
    assert "warning" in cap.err and "chunk-000000.nc" in cap.err and "recomputed" in cap.err
    assert rep["chunks_computed"] == 1 and rep["metrics"] == ref["metrics"]


# ------------------------------------------------------------------------------------------------------------------
# the estimate and the confirmation of large sweeps
# ------------------------------------------------------------------------------------------------------------------
def test_huge_sweep_needs_confirmation(tmp_path, capsys, monkeypatch):
    study = tmp_path / "huge.toml"
    study.write_text(textwrap.dedent(HUGE_STUDY), encoding="utf-8")
    spec = SweepSpec.from_toml(study)
    assert spec.n_points == 10**8
    out = tmp_path / "huge"

    def no_computing(*a, **k):
        raise AssertionError("the sweep started computing without a confirmation")

    monkeypatch.setattr(sweep_mod, "_local_executor", no_computing)
    with pytest.raises(InputError, match=r"100,000,000 points.*pass confirm=True \(magspring sweep --yes\)"):
        run_sweep(spec, out, progress=False)
    assert not out.exists()  # nothing was written
    monkeypatch.setattr(sys, "stdin", io.StringIO(""))  # not a terminal
    assert main(["sweep", str(study), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[0].startswith("magspring sweep: 100,000,000 points to compute, estimated")
    assert len(err) == 2 and err[1].startswith("magspring: error:") and "--yes" in err[1]
    assert "stdin is not a terminal" in err[1] and not out.exists()
    # on a terminal the user is asked; a "no" computes nothing
    monkeypatch.setattr(sys, "stdin", type("Tty", (io.StringIO,), {"isatty": lambda self: True})("n\n"))
    assert main(["sweep", str(study), "--out", str(out)]) == 2
    assert "not confirmed" in capsys.readouterr().err and not out.exists()


def test_long_estimate_needs_confirmation_small_one_does_not(tmp_path, capsys, monkeypatch):
    spec = _spec(tmp_path)
    est = estimate_sweep(spec, workers=1)
    assert est["n_todo"] == spec.n_points and est["seconds_per_point"] > 0 and not est["needs_confirm"]
    assert est["estimated_wall_s"] == pytest.approx(spec.n_points * est["seconds_per_point"])
    # the threshold is on the estimated time: make it tiny, and the same sweep needs a confirmation
    monkeypatch.setattr(sweep_mod, "CONFIRM_SECONDS", 1e-9)
    with pytest.raises(InputError, match=r"3 points to compute, estimated .* per point.*pass confirm=True"):
        run_sweep(spec, tmp_path / "a", progress=False, workers=1)
    assert not (tmp_path / "a").exists()
    ds = run_sweep(spec, tmp_path / "a", progress=False, workers=1, confirm=True)
    assert ds.attrs["chunks_computed"] == len(spec.chunks)
    # a resume counts only the points still to compute
    (tmp_path / "a" / "chunks" / "chunk-000001.nc").unlink()
    est = estimate_sweep(spec, tmp_path / "a", resume=True, workers=1)
    assert est["n_todo"] == len(spec.chunks[1]) and "1 of 3 points" in est["summary"]
    monkeypatch.setattr(sys, "stdin", io.StringIO(""))
    study = tmp_path / "study.toml"
    assert main(["sweep", str(study), "--out", str(tmp_path / "b"), "--workers", "1"]) == 2
    assert "--yes" in capsys.readouterr().err and not (tmp_path / "b").exists()
    assert main(["sweep", str(study), "--out", str(tmp_path / "b"), "--workers", "1", "--yes", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["n_points"] == spec.n_points


def test_fig5_example_runs_without_confirmation():
    spec = SweepSpec.from_toml(Path(__file__).resolve().parents[1] / "examples" / "fig5-grid.toml")
    est = estimate_sweep(spec, workers=2)
    assert est["n_todo"] == 2500 and est["seconds_per_point"] is not None and not est["needs_confirm"]
