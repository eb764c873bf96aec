"""Specialised kernel entries (issue 21, point 4): bit-for-bit the generic entries they replace, compiled lazily.

Every run calls the entry specialised for its integrator and model (``magspring.solve.kernels.entry``); the
generic entries (``integrate_dp54``, ``integrate_rk4``, the model a runtime value) stay for this comparison. The
results must be identical, not close: same arithmetic, same order. A fresh cache compiles only what a run needs.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import magspring as ms
from magspring.physics.device import DeviceTables
from magspring.solve import kernels as K
from magspring.solve.batch import run_batch
from magspring.solve.kernels.dop853_entry import integrate_dop853

PM = ms.PhysicalModel.from_preset("paper-n52", transducer="ratio")
L = PM.suspension_travel
Y = np.linspace(0.0, L, 41)
COIL = ms.Coil(k_t=75.0, r_coil=2.0, r_load=2.0)
COIL_L = ms.Coil(k_t=75.0, r_coil=2.0, r_load=2.0, inductance=0.02)
SINE = ms.Sinusoid(frequency=1.5, amplitude=4.0)
NOISE = ms.WhiteNoise(psd=1e-3, band=200.0, seed=3)
ROAD = ms.roads.iso8608_profile("C", length=30.0, dx=0.05, seed=2).at_speed(15.0, unit="m/s")
BUMPY = ms.Sinusoid(frequency=2.0, displacement=0.01)


def varied() -> DeviceTables:
    """K_t, eddy damping and friction varying over the travel (as in tests/test_device_kernels.py)."""
    x = (Y - L / 2) / (L / 2)
    return DeviceTables(gap=Y, k_t=75.0 * (1.0 - 0.4 * x**2), c_eddy=80.0 + 150.0 * x**2,
                        friction=30.0 + 40.0 * x**4, stiction_ratio=1.4, v_reg=1e-3, v_stribeck=0.02)


SYSTEMS = {
    "paper": lambda: ms.PaperModel.from_preset("paper-n52", radicand_rule="abs"),
    "paper-stop": lambda: ms.PaperModel.from_preset("paper-n52"),
    "physical": lambda: PM,
    "physical-tables": lambda: ms.PhysicalModel.from_preset("paper-n52", coil=COIL, device=varied()),
    "physical-tables-inductance": lambda: ms.PhysicalModel.from_preset("paper-n52", coil=COIL_L, device=varied()),
    "physical-inductance": lambda: ms.PhysicalModel.from_preset("paper-n52", coil=COIL_L),
    "quarter-car-plain": lambda: ms.QuarterCar.from_preset("medium-car", device=None),
    "quarter-car-device": lambda: ms.QuarterCar.from_preset("medium-car"),
    "quarter-car-tables": lambda: ms.QuarterCar.from_preset("medium-car", device=varied()),
}
CASES = [
    ("paper", SINE, 1.0), ("paper-stop", SINE, 1.0), ("paper", NOISE, 0.5),
    ("physical", SINE, 1.0), ("physical", NOISE, 0.5),
    ("physical-tables", SINE, 1.0), ("physical-tables", NOISE, 0.5),
    ("physical-tables-inductance", SINE, 1.0), ("physical-inductance", NOISE, 0.5),
    ("quarter-car-plain", ROAD, 1.0), ("quarter-car-plain", BUMPY, 1.0),
    ("quarter-car-device", ROAD, 1.0), ("quarter-car-tables", BUMPY, 1.0),
]
GENERIC = {"dp54": K.integrate_dp54, "rk4": K.integrate_rk4, "dop853": integrate_dop853}


@pytest.fixture
def generic(monkeypatch):
    """Route every run through the generic entries (the model a runtime value), as before the specialisation."""
    monkeypatch.setattr(K, "entry", lambda method, model, device=True: GENERIC[method])


def _same(a: ms.SimulationResult, b: ms.SimulationResult) -> None:
    assert a.status == b.status and a.flags == b.flags
    assert np.array_equal(a.time, b.time)
    assert a.signals.keys() == b.signals.keys()
    for k in a.signals:
        assert np.array_equal(a.signals[k], b.signals[k], equal_nan=True), k
    assert a.summary.keys() == b.summary.keys()
    for k, v in a.summary.items():
        w = b.summary[k]
        if isinstance(v, float) and isinstance(w, float):
            assert v == w or (np.isnan(v) and np.isnan(w)), (k, v, w)
        else:
            assert type(v) is type(w) and v == w, (k, v, w)
    sa = {k: v for k, v in a.stats.items() if "wall" not in k}
    sb = {k: v for k, v in b.stats.items() if "wall" not in k}
    assert sa == sb
    la, lb = a.ledger.as_dict(), b.ledger.as_dict()
    assert la.keys() == lb.keys() and all(np.array_equal(la[k], lb[k], equal_nan=True) for k in la)


def _runs(method: str) -> list[ms.SimulationResult]:
    return [ms.simulate(SYSTEMS[name](), exc, dur, method=method) for name, exc, dur in CASES]


@pytest.mark.parametrize("method", ["dp54", "rk4", "dop853"])
def test_specialised_entries_give_the_generic_results_bit_for_bit(method, monkeypatch):
    special = _runs(method)
    # the runs above went through the specialised entries, with and without device tables
    assert all(K.entry(method, m, d).overloads for m in (K.MODEL_1DOF, K.MODEL_2DOF) for d in (False, True))
    monkeypatch.setattr(K, "entry", lambda meth, model, device=True: GENERIC[meth])
    for (name, exc, _dur), a, b in zip(CASES, special, _runs(method), strict=True):
        try:
            _same(a, b)
        except AssertionError as e:
            raise AssertionError(f"{name} on {type(exc).__name__}, {method}: {e}") from None


def test_batches_through_the_specialised_entries_match_the_generic(monkeypatch):
    pts = [(SYSTEMS[name](), exc) for name, exc, _dur in CASES if not isinstance(exc, ms.WhiteNoise)]
    special = run_batch(pts, 0.5, workers=1)
    monkeypatch.setattr(K, "entry", lambda meth, model, device=True: GENERIC[meth])
    for a, b in zip(special, run_batch(pts, 0.5, workers=1), strict=True):
        _same(a, b)


def test_every_specialised_entry_is_named_and_unknown_pairs_say_what_exists():
    assert set(K.ENTRIES) >= {(m, k, d) for m in ("dp54", "rk4", "dop853") for k in (K.MODEL_1DOF, K.MODEL_2DOF)
                              for d in (False, True)}
    names = {e.py_func.__name__ for e in K.ENTRIES.values()}
    assert {f"integrate_{m}_{k}{d}" for m in ("dp54", "rk4", "dop853") for k in ("1dof", "2dof")
            for d in ("", "_plain")} <= names
    assert len(names) == len(K.ENTRIES)  # one cache name per entry
    with pytest.raises(ValueError, match=r"known \(integrator, model code\): .*\(.dp54., 0\)"):
        K.entry("dp54", 7)


def test_a_fresh_cache_compiles_only_the_kernels_the_run_needs(tmp_path):
    """The smallest run (the paper model, RK4, 0.05 s) in a new process with an empty NUMBA_CACHE_DIR compiles its
    own entry and nothing of the other integrator, the other model, the device tables or the body kernels; a second
    process loads it from the cache without compiling."""
    code = textwrap.dedent("""
        import json, warnings
        warnings.simplefilter("ignore")
        import magspring as ms
        from magspring.solve import kernels as K
        from magspring.solve.kernels import body as KB
        ms.simulate(ms.PaperModel.from_preset("paper-n52", radicand_rule="abs"),
                    ms.Sinusoid(amplitude=2.0, frequency=5.0), 0.05, method="rk4")
        everything = {d.py_func.__name__: d for d in [*K.ENTRIES.values(), K.integrate_dp54, K.integrate_rk4,
                                                     KB.integrate_body, K.rhs_2dof, K.observe_2dof, K.rhs_hot]}
        compiled = {n: len(d.overloads) for n, d in everything.items()}
        stats = {n: d.stats.cache_misses and sum(d.stats.cache_misses.values()) for n, d in everything.items()}
        print(json.dumps({"compiled": compiled, "misses": stats}))
    """)
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    runs = []
    for _ in range(2):
        proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=900)
        assert proc.returncode == 0, proc.stderr
        runs.append((json.loads(proc.stdout.strip().splitlines()[-1]), proc.stderr))
    (first, err1), (second, err2) = runs
    loaded = {n for n, c in first["compiled"].items() if c}
    assert loaded == {"integrate_rk4_1dof_plain"}, first
    assert first["misses"]["integrate_rk4_1dof_plain"] >= 1  # compiled here, not found in the (empty) cache
    assert "integrate_rk4_1dof_plain" in err1 and "compiling" in err1  # said which kernel it compiles
    # the cache index files written are those of the run's kernels only: no generic entry, no other model
    index = {f.name.split("-")[0] for f in (tmp_path / "cache").rglob("*.nbi")}
    assert "drivers.integrate_rk4_1dof_plain" in index
    assert not index & {"drivers.integrate_dp54", "drivers.integrate_rk4", "drivers.integrate_dp54_1dof_plain",
                        "drivers.integrate_rk4_1dof", "drivers.integrate_rk4_2dof_plain", "rhs.rhs_2dof",
                        "observe.observe_2dof", "rhs.rhs_hot", "body.integrate_body", "forces.device_terms",
                        "forces.friction_force"}, index
    assert not second["misses"]["integrate_rk4_1dof_plain"]  # the second process loaded it from the cache
    assert {n for n, c in second["compiled"].items() if c} == {"integrate_rk4_1dof_plain"}
    assert "compiling" not in err2
