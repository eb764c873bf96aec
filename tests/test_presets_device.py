"""The 1-DOF presets' transducer comes from a declared coil and guide (issue 17), the paper's model is unchanged."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

import magspring as ms
from magspring.constants import GRADES
from magspring.physics.device import DeviceTables
from magspring.physics.guide import DEFAULT_GUIDE
from magspring.physics.spring import MagneticSpring
from magspring.physics.transducer import DampingSplit, Efficiency
from magspring.presets import (
    BENCH_GUIDE,
    BENCH_WINDING,
    PAPER_N52_WINDING,
    Preset,
    get_preset,
    preset_device,
    preset_guide,
    preset_source,
    preset_winding,
)

NAMES = ("paper-n52", "bench")
SINE = ms.Sinusoid(frequency=2.0, amplitude=1.0)


@pytest.mark.parametrize("name", NAMES)
def test_preset_coil_is_its_winding_at_the_static_gap(name):
    m = ms.PhysicalModel.from_preset(name)
    w = preset_winding(name)
    assert w is not None and w is get_preset(name).winding
    y0 = m.equilibrium_gap
    assert m.coil == w.to_coil(m.spring, y0, r_load=w.resistance)
    assert m.coil.k_t == float(w.coupling(m.spring, y0)) > 0.0
    assert m.coil.r_coil == w.resistance and m.coil.r_load == m.coil.r_coil  # matched load, chosen
    assert m.coil.inductance == w.inductance > 0.0
    assert m.c_elec is None
    # the winding is centred (its joint) on the moving magnet at the static gap, to the 8 frozen digits
    assert w.sections == 2 and w.centre == pytest.approx(y0 + m.spring.thickness / 2, abs=1e-8)


@pytest.mark.parametrize("name", NAMES)
def test_c_e_matches_the_zeta_e_of_the_ratio_model_at_y0(name):
    m = ms.PhysicalModel.from_preset(name)
    old = ms.PhysicalModel.from_preset(name, transducer="ratio")
    k, mass = old.stiffness, old.mass
    c_e = m.coil.k_t**2 / (m.coil.r_coil + m.coil.r_load)
    assert m.electrical_damping == pytest.approx(c_e, rel=1e-14)
    # sized for c_e = 2 zeta_e sqrt(k m) and frozen to 8 digits: measured -2e-7 (paper-n52) and -1e-7 (bench)
    assert c_e == pytest.approx(old.c_elec, rel=1e-6)
    assert c_e / (2.0 * math.sqrt(k * mass)) == pytest.approx(get_preset(name).damping.zeta_e, rel=1e-6)
    assert m.c_mech == old.c_mech  # zeta_m + zeta_p as before


def test_the_windings_are_buildable():
    assert (PAPER_N52_WINDING.turns, BENCH_WINDING.turns) == (444, 702)
    assert 0.2e-3 <= BENCH_WINDING.wire_diameter <= 0.5e-3  # a realistic bench wire
    bench = get_preset("bench").spring
    assert BENCH_WINDING.inner_radius > bench.radius + BENCH_GUIDE.clearance
    assert BENCH_WINDING.copper_mass < 0.1 * get_preset("bench").mass
    assert PAPER_N52_WINDING.inner_radius > get_preset("paper-n52").spring.radius


@pytest.mark.parametrize("name", NAMES)
def test_device_tables_are_the_declared_parts(name):
    m = ms.PhysicalModel.from_preset(name)
    pr = get_preset(name)
    assert preset_guide(name) is pr.guide is {"paper-n52": DEFAULT_GUIDE, "bench": BENCH_GUIDE}[name]
    ref = DeviceTables.from_parts(pr.spring, winding=preset_winding(name), guide=preset_guide(name))
    assert m.device == ref
    assert m.device.k_t is not None and m.device.friction is not None and m.device.c_eddy is None
    assert np.all(m.device.friction > 0.0)
    assert preset_device(name) == (m.coil, m.device)
    assert ms.PhysicalModel.from_preset(name).device is m.device  # built once per process
    src = preset_source(name)
    assert "declared coil" in src and "matched load" in src and "guide" in src
    assert {"paper-n52": "PAPER_N52_WINDING", "bench": "BENCH_WINDING"}[name] in src


@pytest.mark.parametrize("name", NAMES)
def test_ratio_transducer_is_the_constant_c_e_model(name):
    pr = get_preset(name)
    old = ms.PhysicalModel.from_preset(name, transducer="ratio")
    assert old.coil is None and old.device is None
    assert old == ms.PhysicalModel.from_damping_ratio(pr.spring, pr.mass, zeta_m=pr.damping.zeta_m + pr.damping.zeta_p,
                                                      zeta_e=pr.damping.zeta_e, efficiency=pr.efficiency)
    assert old.c_elec == pytest.approx(2.0 * pr.damping.zeta_e * math.sqrt(old.stiffness * pr.mass), rel=1e-14)


def test_explicit_damping_overrides_the_winding():
    m = ms.PhysicalModel.from_preset("paper-n52")
    a = ms.PhysicalModel.from_preset("paper-n52", c_elec=500.0)
    assert (a.c_elec, a.coil, a.device) == (500.0, None, None)
    coil = ms.Coil(k_t=75.0, r_coil=2.0, r_load=2.0)
    b = ms.PhysicalModel.from_preset("paper-n52", coil=coil)
    assert (b.coil, b.device) == (coil, None)
    c = ms.PhysicalModel.from_preset("paper-n52", device=None)
    assert c.coil == m.coil and c.device is None
    d = ms.PhysicalModel.from_preset("paper-n52", damping=DampingSplit(zeta_m=0.3, zeta_e=0.0))
    assert (d.c_elec, d.coil, d.device) == (0.0, None, None)
    e = ms.PhysicalModel.from_preset("paper-n52", transducer="winding", damping=DampingSplit(zeta_m=0.3, zeta_e=0.0))
    assert e.coil == m.coil and e.c_mech == pytest.approx(2.0 * m.c_mech, rel=1e-12)
    # another payload: the same winding, K_t taken at the new static gap
    f = ms.PhysicalModel.from_preset("paper-n52", mass=380.0)
    assert f.coil.k_t == float(PAPER_N52_WINDING.coupling(f.spring, f.equilibrium_gap)) != m.coil.k_t
    assert f.device is m.device
    with pytest.raises(ms.InputError, match="transducer must be"):
        ms.PhysicalModel.from_preset("paper-n52", transducer="coil")
    with pytest.raises(ms.InputError, match="do not pass c_elec"):
        ms.PhysicalModel.from_preset("paper-n52", transducer="winding", c_elec=10.0)


def test_a_preset_without_a_winding_keeps_the_ratio_model(monkeypatch):
    import magspring.presets as presets

    monkeypatch.setitem(presets._REGISTRY, "x-no-winding", lambda: replace(get_preset("bench"), name="x-no-winding",
                                                                          winding=None, guide=None))
    m = ms.PhysicalModel.from_preset("x-no-winding")
    assert m == ms.PhysicalModel.from_preset("bench", transducer="ratio")
    assert preset_winding("x-no-winding") is None and preset_device("x-no-winding") is None
    with pytest.raises(ms.InputError, match="declares no winding"):
        ms.PhysicalModel.from_preset("x-no-winding", transducer="winding")
    with pytest.raises(ms.InputError, match="tabulated with its winding"):
        replace(get_preset("bench"), winding=None)
    with pytest.raises(ms.InputError, match="r_load"):
        replace(get_preset("bench"), r_load=-1.0)
    assert isinstance(get_preset("bench"), Preset)


def test_bench_run_closes_the_ledger_with_the_derived_coil_and_friction():
    r = ms.simulate(ms.PhysicalModel.from_preset("bench"), SINE, 2.0, store=False)
    assert r.status == "ok" and r.ledger.residual_rel <= 1e-5
    assert r.ledger.friction is not None and r.ledger.friction > 0.0


def test_paper_model_is_the_paper_as_printed():
    """PaperModel.from_preset ignores the winding: the same values as before issue 17, and bit-identical runs."""
    literal = ms.PaperModel(spring=MagneticSpring(radius=0.12, thickness=0.12, travel=0.5, remanence=GRADES["N52"]),
                            mass=400.0, damping=DampingSplit(zeta_m=0.15, zeta_e=0.15, zeta_p=0.0),
                            efficiency=Efficiency(matching=0.5, mppt=0.9, system=0.25))
    p = ms.PaperModel.from_preset("paper-n52")
    assert p == literal
    a = ms.simulate(p, SINE, 1.0)
    b = ms.simulate(literal, SINE, 1.0)
    np.testing.assert_array_equal(a["gap"], b["gap"])
    assert a.summary["mean_electrical_power_W"] == b.summary["mean_electrical_power_W"]
