"""The adaptive integrators' output samples interpolate only the state components they read (issue 21).

Without batch sums (``OMIT_BATCH``: deterministic input, or ``standard_errors=False``) a full sample reads the
positions and velocities, plus the coil current where an inductance makes it a state; the energy integrals are not
observables, and the sample that opens the averaging window still takes the whole state. With batch sums every
sample interpolates the whole state (a batch start keeps it). The two must give the same observables, counters and
states bit for bit; an interpolation left out that a sample did read (a stale component) would change them.
"""

from __future__ import annotations

import numpy as np
import pytest

import magspring as ms
from conftest import packed, run_packed
from magspring.result import SIGNALS
from magspring.solve import kernels as K

IDX = {n: i for i, n in enumerate(SIGNALS)}
COIL_L = ms.Coil(k_t=75.0, r_coil=2.0, r_load=2.0, inductance=5e-3)
SYSTEMS = {
    "paper": lambda: ms.PaperModel.from_preset("paper-n52", radicand_rule="abs"),
    "physical": lambda: ms.PhysicalModel.from_preset("paper-n52"),
    "physical-coil-inductance": lambda: ms.PhysicalModel.from_preset("paper-n52", coil=COIL_L),
    "quarter-car": lambda: ms.QuarterCar.from_preset("medium-car"),
    "quarter-car-inductance": lambda: ms.QuarterCar.from_preset("medium-car", device=None, coil=COIL_L),
}
STORED = np.array([IDX[n] for n in ("gap", "velocity", "relative_acceleration", "coil_current", "load_power",
                                    "electrical_power", "body_acceleration", "tyre_force")], dtype=np.int64)


@pytest.mark.parametrize("method", ["dp54", "dop853"])
@pytest.mark.parametrize("name", list(SYSTEMS))
def test_samples_without_batches_equal_the_whole_state_samples(name, method):
    sysm = SYSTEMS[name]()
    exc = ms.Sinusoid(frequency=2.0, displacement=0.01) if name.startswith("quarter") else ms.Sinusoid(
        frequency=3.0, amplitude=4.0)
    ps, pe = packed(sysm, exc, 1.0)
    kw = {"settle": 0.37, "store": True, "sel": STORED}
    whole = run_packed(method, ps, pe, 0, **kw)  # batch sums on: every sample interpolates all n components
    part = run_packed(method, ps, pe, K.OMIT_BATCH, **kw)  # positions and velocities (and a current state) only
    assert whole.info[K.I_STATUS] == K.ST_OK
    assert np.array_equal(part.time, whole.time) and np.array_equal(part.obs, whole.obs)
    assert np.array_equal(part.acc, whole.acc)
    assert np.array_equal(part.info, whole.info)
    assert np.array_equal(part.s_final, whole.s_final) and np.array_equal(part.s_settle, whole.s_settle)
