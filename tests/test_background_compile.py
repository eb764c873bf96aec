"""The first ``magspring reproduce`` compiles the integrators it will need in a second process while it runs (issue
21, point 5): which entries each study needs, the wait for one the child is compiling, the cache lock, and a fresh
cache where the child's compiled entry is loaded, not compiled again, and gives the same numbers."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

import pytest

from magspring.solve import background as B
from magspring.solve import jit
from magspring.studies.reproduce import STUDY_KERNELS, kernels_for


def test_every_study_declares_entries_that_exist():
    from magspring.studies.paper import STUDIES

    assert set(STUDY_KERNELS) == set(STUDIES)
    names = set(B.entry_names())
    assert {k for ks in STUDY_KERNELS.values() for k in ks} <= names
    assert len(names) == 12  # 3 integrators x 2 models x with and without device tables


def test_kernels_for_keeps_the_run_order_once_each():
    assert kernels_for(["fig3", "fig7", "fig5", "fig7", "nope"]) == [
        "integrate_rk4_1dof_plain", "integrate_rk4_1dof", "integrate_dop853_1dof_plain", "integrate_dp54_1dof"]
    assert kernels_for([]) == []


def test_unknown_entry_names_are_refused_with_the_known_ones():
    with pytest.raises(ValueError, match=r"no specialised kernel entry named 'integrate_nope'.*integrate_rk4_2dof"):
        B.BackgroundCompile(["integrate_nope"])
    with pytest.raises(ValueError, match=r"known: .*integrate_dp54_1dof"):
        B.compile_entry("integrate_nope")


def test_the_child_reports_a_failure_and_goes_on(capsys):
    assert B.main(["integrate_nope"]) == 1
    line = capsys.readouterr().out.strip()
    assert line.startswith("failed integrate_nope ") and "ValueError" in line


@pytest.mark.parametrize("value, expect", [("0", False), ("off", False), ("no", False), ("1", True)])
def test_the_switch(monkeypatch, value, expect):
    monkeypatch.setenv(B.ENV_SWITCH, value)
    monkeypatch.setattr(os, "cpu_count", lambda: 2)
    assert B.enabled() is expect


def test_one_cpu_compiles_in_process(monkeypatch):
    monkeypatch.delenv(B.ENV_SWITCH, raising=False)
    monkeypatch.setattr(os, "cpu_count", lambda: 1)
    assert B.enabled() is False


def test_the_cache_lock_wraps_numba_save_and_load_once():
    from numba.core import caching

    assert B.lock_numba_cache() is True
    assert B.lock_numba_cache() is True  # idempotent: wrapped once
    cls = caching.IndexDataCacheFile
    assert cls.save.__name__ == "save_locked" and cls.load.__name__ == "load_locked"


class _FakeChild:
    """Stands in for a BackgroundCompile: pending until waited for."""

    def __init__(self, names):
        self.names = tuple(names)
        self.started = 0.0
        self.waited: list[str] = []

    def pending(self, name):
        return name in self.names and name not in self.waited

    def wait(self, name=None, timeout=None):
        self.waited.append(name)
        return True


class _Kernel:
    """A dispatcher-like object: a name, no compiled overload."""

    def __init__(self, name):
        def f():
            pass

        f.__name__ = name
        self.py_func = f
        self.overloads = {}


def test_a_kernel_the_child_compiles_is_waited_for_not_announced(monkeypatch):
    monkeypatch.setattr(jit, "compile_pending", lambda kernels=None: True)
    jit._reset_for_tests()
    child = _FakeChild(["integrate_a"])
    lines: list[str] = []
    monkeypatch.setattr(jit, "_background", [child])
    a, b = _Kernel("integrate_a"), _Kernel("integrate_b")
    with jit.compile_announcer(lines.append):
        assert jit.announce_compile([a, b], wait=False)  # b is compiled here: announced; a only later waited for
        assert child.waited == []
        assert len(lines) == 1 and "integrate_b" in lines[0] and "integrate_a" not in lines[0]
        assert jit.wait_background(a) is True
        assert child.waited == ["integrate_a"] and "waiting for integrate_a" in lines[-1]
        assert jit.wait_background(a) is False  # reported: nothing more to wait for
        assert jit.wait_background(b) is False  # not the child's
    jit._reset_for_tests()


def test_a_child_that_does_not_deliver_is_not_waited_for_forever(monkeypatch):
    monkeypatch.setattr(jit, "compile_pending", lambda kernels=None: True)
    child = _FakeChild(["integrate_a"])
    timeouts = []

    def wait(name=None, timeout=None):
        timeouts.append(timeout)
        return False  # timed out, or the child died before compiling it

    child.wait = wait
    monkeypatch.setattr(jit, "_background", [child])
    lines: list[str] = []
    with jit.compile_announcer(lines.append):
        assert jit.wait_background(_Kernel("integrate_a")) is True
    assert timeouts == [jit.WAIT_LIMIT_S] and "compiling it here" in lines[-1]


def test_recording_collects_what_each_block_announced(monkeypatch):
    monkeypatch.setattr(jit, "compile_pending", lambda kernels=None: False)
    with jit.recording() as outer:
        jit.announce_compile([_Kernel("k1")])
        with jit.recording() as inner:
            jit.announce_compile([_Kernel("k2"), _Kernel("k1")])
    assert outer == ["k1", "k2"] and inner == ["k2", "k1"]
    assert {"k1", "k2"} <= set(jit.requested_kernels())


def test_nothing_to_compile_starts_no_child():
    with jit.background_compile([]) as bg:
        assert bg is None


def test_a_fresh_cache_loads_the_childs_entry_and_gives_the_same_numbers(tmp_path):
    """An empty NUMBA_CACHE_DIR: a child compiles ``integrate_rk4_1dof_plain`` while the parent is about to run
    it; the parent waits, loads it from the cache (no compile of its own) and gets the numbers of a process that
    compiled it itself."""
    code = textwrap.dedent("""
        import json, sys, warnings
        warnings.simplefilter("ignore")
        import magspring as ms
        from magspring.solve import jit, kernels as K
        name = "integrate_rk4_1dof_plain"
        fn = next(d for d in K.ENTRIES.values() if d.py_func.__name__ == name)
        lines = []
        todo = [name] if sys.argv[1] == "child" else []
        with jit.compile_announcer(lines.append), jit.background_compile(todo) as bg:
            r = ms.simulate(ms.PaperModel.from_preset("paper-n52", radicand_rule="abs"),
                            ms.Sinusoid(amplitude=2.0, frequency=5.0), 0.5, method="rk4")
        print(json.dumps({"child": bg is not None, "misses": sum(fn.stats.cache_misses.values()),
                          "hits": sum(fn.stats.cache_hits.values()), "lines": lines,
                          "summary": {k: v for k, v in r.summary.items() if isinstance(v, float)}}))
    """)
    out = {}
    for mode in ("child", "self"):
        env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / f"cache-{mode}"), B.ENV_SWITCH: "1"}
        proc = subprocess.run([sys.executable, "-c", code, mode], capture_output=True, text=True, env=env,
                              timeout=900)
        assert proc.returncode == 0, proc.stderr
        out[mode] = json.loads(proc.stdout.strip().splitlines()[-1])
    child, own = out["child"], out["self"]
    assert child["child"] and not own["child"]
    assert child["misses"] == 0 and child["hits"] == 1, child  # loaded what the child compiled
    assert own["misses"] == 1, own  # compiled it itself
    assert any("waiting for integrate_rk4_1dof_plain" in ln for ln in child["lines"]), child["lines"]
    assert child["summary"] == own["summary"]  # the same compiled code: the same numbers, bit for bit
    assert any((tmp_path / "cache-child").rglob("*rk4_1dof_plain*.nbi"))
