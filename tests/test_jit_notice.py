"""The first run on a machine compiles the integrators: one line per kernel says which and how long (issues 14, 21),
and only then."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import pytest

import magspring as ms
from magspring.cli import main
from magspring.solve import jit


@pytest.fixture
def fresh_notice(monkeypatch):
    """As in a new process on a machine with an empty cache: the kernels are about to compile."""
    jit._reset_for_tests()
    monkeypatch.setattr(jit, "compile_pending", lambda kernels=None: True)
    yield
    jit._reset_for_tests()


def test_an_empty_cache_is_detected_and_announced_once(tmp_path):
    """A fresh interpreter with an empty NUMBA_CACHE_DIR: pending, one line, then silence (no kernel is run)."""
    code = textwrap.dedent("""
        from magspring.solve import jit
        assert jit.compile_pending()
        assert jit.announce_compile() is True
        assert jit.announce_compile() is False
    """)
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    # an installed (site-packages) copy caches beside its sources only if NUMBA_CACHE_DIR is unset; the editable
    # checkout of the tests does too, so the cache index must not exist there for this check
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300)
    from magspring.solve import kernels as K

    cache_beside_sources = bool(K.integrate_dp54._cache._cache_file._load_index())
    if cache_beside_sources and proc.returncode != 0:
        pytest.skip("numba caches beside the sources here (writable checkout); NUMBA_CACHE_DIR is not consulted")
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr.count(jit.COMPILE_MESSAGE) == 1


def test_a_warm_process_says_nothing(capsys):
    for method in ("dp54", "rk4"):  # both entry kernels, so the test does not depend on which tests ran before
        ms.simulate(ms.PhysicalModel.from_preset("paper-n52"), ms.Sinusoid(frequency=2.0, amplitude=1.0), 0.2,
                    method=method)
    capsys.readouterr()  # a cold cache announced the compile above; from here on the process is warm
    jit._reset_for_tests()
    from magspring.solve import kernels as K

    used = [K.entry(m, K.MODEL_1DOF, True) for m in ("dp54", "rk4")]  # (the other entries may be uncached here)
    assert not jit.compile_pending(used)
    assert jit.announce_compile(used) is False
    assert "compiling" not in capsys.readouterr().err


def test_simulate_names_the_one_kernel_it_compiles_once(fresh_notice, capsys):
    from magspring.solve import kernels as K

    args = ["simulate", "--excitation", "sine", "--frequency", "2", "--amplitude", "1", "--duration", "0.2"]
    assert main(args) == 0
    assert main(args) == 0
    err = capsys.readouterr().err
    # the physical preset (device tables) on a sine: DP5(4), 1-DOF with tables
    line = jit.compile_message(K.entry("dp54", K.MODEL_1DOF, True))
    assert "(integrate_dp54_1dof)" in line and " s on 2 cores" in line
    assert err.count(line) == 1 and f"magspring: {line}" in err
    assert err.count("magspring: compiling") == 1  # only the kernel this run calls


def test_sweep_says_it_inside_its_display(fresh_notice, tmp_path, capsys):
    study = tmp_path / "s.toml"
    study.write_text(textwrap.dedent("""
        [study]
        name = "notice"
        [system]
        kind = "physical"
        [excitation]
        kind = "sine"
        frequency = "2Hz"
        amplitude = 1.0
        [run]
        duration = "0.2s"
        [parameters."excitation.frequency"]
        values = ["1Hz", "2Hz"]
    """))
    assert main(["sweep", str(study), "--out", str(tmp_path / "out"), "--workers", "1"]) == 0
    assert capsys.readouterr().err.count(jit.COMPILE_MESSAGE) == 1


def test_announcer_routes_the_line(fresh_notice):
    got = []
    with jit.compile_announcer(got.append):
        assert jit.announce_compile()
    assert got == [jit.COMPILE_MESSAGE]


def test_a_change_in_any_kernel_file_drops_the_whole_kernel_cache(tmp_path):
    # numba checks only the defining file's stamp: a change in forces.py would leave drivers' cached code stale
    from magspring.solve.kernels import _drop_stale_cache

    (tmp_path / "forces.py").write_text("A = 1\n")
    (tmp_path / "drivers.py").write_text("B = 2\n")
    cache = tmp_path / "__pycache__"
    cache.mkdir()
    for name in ("drivers.integrate_dp54-22.py311.nbi", "drivers.integrate_dp54-22.py311.1.nbc"):
        (cache / name).write_bytes(b"x")
    assert _drop_stale_cache(tmp_path)  # no stamp yet: whatever is cached may predate the sources
    assert not list(cache.glob("*.nb?"))
    (cache / "drivers.integrate_dp54-22.py311.nbi").write_bytes(b"x")  # numba writes a fresh cache
    assert not _drop_stale_cache(tmp_path)  # sources unchanged: the cache stays
    assert (cache / "drivers.integrate_dp54-22.py311.nbi").exists()
    (tmp_path / "forces.py").write_text("A = 3\n")  # edit a callee only
    assert _drop_stale_cache(tmp_path)
    assert not (cache / "drivers.integrate_dp54-22.py311.nbi").exists()
