"""Input handling across the package (issue 14): lazy sub-modules, presets of the wrong kind, override typos,
sizes typed in millimetres, and what ``magspring info`` prints."""

import json
import subprocess
import sys
import warnings

import pytest

import magspring as ms
from magspring.cli import main
from magspring.presets import PRESET_CLASSES, get_preset, preset_kind, preset_names, presets_of_kind

# -- 1. lazy sub-modules ------------------------------------------------------------------------------------

_LAZY = """
import json, sys
import magspring as ms
before = sorted(m for m in ("magspring.roads", "magspring.studies", "magspring.io", "magspring.report",
                            "magspring.metrics", "magspring.units", "pandas", "xarray", "matplotlib")
                if m in sys.modules)
names = {}
for name in ms.SUBMODULES:
    mod = getattr(ms, name)
    names[name] = (mod.__name__, mod is sys.modules["magspring." + name])
try:
    ms.no_such_module
    missing = None
except AttributeError as exc:
    missing = str(exc)
print(json.dumps({"before": before, "names": names, "dir": dir(ms), "missing": missing,
                  "iri": ms.roads.iri is sys.modules["magspring.excitation.iri"].iri}))
"""


def test_public_submodules_are_lazy_attributes_in_a_fresh_interpreter():
    # issue 14: `import magspring as ms; ms.roads` was an AttributeError
    run = subprocess.run([sys.executable, "-c", _LAZY], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    rep = json.loads(run.stdout)
    assert rep["before"] == [], "import magspring must not import these eagerly"
    for name in ("roads", "physics", "dynamics", "solve", "studies", "metrics", "excitation", "io", "report",
                 "presets", "units", "errors"):
        assert rep["names"][name] == [f"magspring.{name}", True], name
        assert name in rep["dir"], name
    assert rep["iri"] is True
    assert "compare" in rep["dir"] and "UnitsWarning" in rep["dir"]
    assert "has no attribute 'no_such_module'" in rep["missing"] and "roads" in rep["missing"]


# -- 2. a preset of the wrong kind ------------------------------------------------------------------------


def test_preset_kinds():
    assert preset_kind("paper-n52") == preset_kind("bench") == "1-dof"
    assert preset_kind("medium-car") == "quarter-car"
    assert set(presets_of_kind("1-dof")) | set(presets_of_kind("quarter-car")) == set(preset_names())
    assert PRESET_CLASSES == {"1-dof": ("PaperModel", "PhysicalModel"), "quarter-car": ("QuarterCar",)}
    with pytest.raises(ms.InputError, match=r"unknown preset 'benhc' \(did you mean 'bench'\?\)"):
        get_preset("benhc")


@pytest.mark.parametrize("cls", [ms.PaperModel, ms.PhysicalModel])
def test_one_dof_from_preset_with_a_quarter_car_preset(cls):
    # issue 14: PaperModel.from_preset("medium-car") was an AttributeError ('QuarterCar' has no 'spring')
    with pytest.raises(ms.InputError) as exc:
        cls.from_preset("medium-car")
    msg = str(exc.value)
    assert msg.startswith("medium-car is a quarter-car preset: use QuarterCar.from_preset('medium-car'); ")
    assert f"{cls.__name__} presets: paper-n52, bench" in msg


@pytest.mark.parametrize("cls", [ms.PaperModel, ms.PhysicalModel, ms.QuarterCar])
def test_from_preset_unknown_name(cls):
    with pytest.raises(ms.InputError) as exc:
        cls.from_preset("paper-n25")
    msg = str(exc.value)
    assert f"unknown preset 'paper-n25' for {cls.__name__}" in msg
    assert "paper-n52" in msg and "medium-car" in msg  # what fits, and what the other classes take
    with pytest.raises(ms.InputError, match=f"unknown preset 3 for {cls.__name__}"):
        cls.from_preset(3)


# -- 3. override keywords ----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "fragments"),
    [
        (lambda: ms.PaperModel.from_preset("paper-n52", radicand="abs"),
         ["PaperModel.from_preset('paper-n52')", "unknown field 'radicand' (did you mean 'radicand_rule'?)",
          "valid fields: spring, mass, damping"]),
        (lambda: ms.PhysicalModel.from_preset("bench", bumpstop=None),
         ["PhysicalModel.from_preset('bench')", "'bumpstop' (did you mean 'bump_stop'?)", "c_mech", "damping"]),
        (lambda: ms.PhysicalModel.from_preset(mas=3.0, zzz=1),
         ["unknown fields 'mas' (did you mean 'mass'?), 'zzz'"]),
        (lambda: ms.QuarterCar.from_preset(tyre_stifness=1e5),
         ["'tyre_stifness' (did you mean 'tyre_stiffness'?)"]),
        (lambda: ms.PhysicalModel.from_damping_ratio(get_preset("bench").spring, 0.5, zeta_m=0.1, zeta_e=0.1,
                                                     effciency=None),
         ["PhysicalModel.from_damping_ratio", "'effciency' (did you mean 'efficiency'?)"]),
        (lambda: ms.PhysicalModel.from_damping_ratio(get_preset("bench").spring, 0.5, zeta_m=0.1, zeta_e=0.1,
                                                     c_mech=1.0),
         ["c_mech is set by zeta_m / zeta_e"]),
    ],
)
def test_unknown_override_keywords_are_input_errors(call, fragments):
    with pytest.raises(ms.InputError) as exc:  # was a TypeError
        call()
    for f in fragments:
        assert f in str(exc.value), (f, str(exc.value))


def test_physical_from_preset_damping_overrides():
    base = ms.PhysicalModel.from_preset("paper-n52")
    # c_mech / c_elec / coil replace what the damping ratios give (was: TypeError, multiple values for c_mech)
    m = ms.PhysicalModel.from_preset("paper-n52", c_mech=10.0)
    assert m.c_mech == 10.0 and m.c_elec == base.c_elec
    coil = ms.Coil(k_t=75.0, r_coil=2.0, r_load=2.0)
    m = ms.PhysicalModel.from_preset("paper-n52", coil=coil)
    assert m.coil == coil and m.c_elec is None and m.c_mech == base.c_mech
    assert m.electrical_damping == pytest.approx(75.0**2 / 4.0)
    m = ms.PhysicalModel.from_preset("paper-n52", damping=ms.DampingSplit(zeta_m=0.3, zeta_e=0.0))
    assert m.c_elec == 0.0 and m.c_mech == pytest.approx(2.0 * base.c_mech, rel=1e-12)
    with pytest.raises(ms.InputError, match="damping must be a DampingSplit"):
        ms.PhysicalModel.from_preset("paper-n52", damping=0.3)
    p = ms.PaperModel.from_preset("paper-n52", radicand_rule="abs", mass=300.0)
    assert (p.radicand_rule, p.mass) == ("abs", 300.0)


# -- 4. sizes with no suspension -------------------------------------------------------------------------------


def test_masses_in_grams_warn_in_the_1dof_models():
    spring = get_preset("paper-n52").spring
    with pytest.warns(ms.UnitsWarning, match=r"mass = 400000 kg: did you mean 400000 g = 400 kg\? magspring takes SI"):
        ms.PaperModel(spring=spring, mass=400e3)
    with pytest.warns(ms.UnitsWarning, match="mass = 400000 kg") as rec:
        ms.PhysicalModel(spring=spring, mass=400e3)
    assert rec[0].filename == __file__
    with pytest.warns(ms.UnitsWarning, match=r"travel = 300 m: did you mean 300 mm = 0.3 m"):
        ms.PhysicalModel(spring=ms.PolynomialSpring(k1=5e4), mass=400.0, travel=300.0, static_gap=150.0)


def test_no_preset_or_from_preset_triggers_the_units_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error", ms.UnitsWarning)
        for name in preset_names():
            get_preset(name)
        for name in presets_of_kind("1-dof"):
            ms.PaperModel.from_preset(name)
            ms.PhysicalModel.from_preset(name)
        for name in presets_of_kind("quarter-car"):
            car = ms.QuarterCar.from_preset(name)
            car.with_suspension(ms.PolynomialSpring(k1=car.suspension_stiffness))


# -- 5. magspring info ---------------------------------------------------------------------------------------------


def test_info_prints_no_markup_tags(capsys):
    # issue 14: the console has markup off, so "[b]magspring 0.1.0[/b]" was printed as text
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    assert "[b]" not in out and "[/b]" not in out
    assert out.splitlines()[0].startswith(f"magspring {ms.__version__} - Python ")


def test_info_lists_bundled_roads_when_the_listing_exists(capsys, monkeypatch):
    from magspring.io import roads as io_roads

    fake = {"road-a": ("/x/a.txt", "first"), "road-b": ("/x/b.txt", "second")}
    monkeypatch.setattr(io_roads, "bundled_roads", lambda: fake, raising=False)
    assert main(["info", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["bundled_roads"] == ["road-a", "road-b"]
    assert main(["info"]) == 0
    assert "bundled roads: road-a, road-b" in capsys.readouterr().out.splitlines()


def test_info_works_without_the_bundled_roads_listing(capsys, monkeypatch):
    from magspring.io import roads as io_roads

    monkeypatch.delattr(io_roads, "bundled_roads", raising=False)
    assert main(["info", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["bundled_roads"] is None
    assert main(["info"]) == 0
    assert "bundled roads: (this version cannot list them)" in capsys.readouterr().out
