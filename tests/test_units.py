"""Quantities with units at the edges: every unit of every kind, bare numbers, and clear errors."""

import math

import pytest

import magspring as ms
from magspring.units import UNITS, parse_quantity

# SI factors typed in again from their definitions (not read from UNITS)
EXPECTED = {
    "length": {"m": 1.0, "mm": 1e-3, "cm": 1e-2, "km": 1e3, "um": 1e-6, "in": 0.0254},
    "mass": {"kg": 1.0, "g": 1e-3, "t": 1e3},
    "time": {"s": 1.0, "ms": 1e-3, "min": 60.0, "h": 3600.0},
    "frequency": {"hz": 1.0, "khz": 1e3},
    "speed": {"m/s": 1.0, "km/h": 1000 / 3600, "kmh": 1000 / 3600, "kph": 1000 / 3600, "mph": 1609.344 / 3600},
    "acceleration": {"m/s2": 1.0, "m/s^2": 1.0, "g": 9.80665},
    "accel_psd": {"(m/s2)2/hz": 1.0, "(m/s^2)^2/hz": 1.0, "m2/s4/hz": 1.0, "g2/hz": 9.80665**2,
                  "g^2/hz": 9.80665**2},
    "resistance": {"ohm": 1.0, "kohm": 1e3, "mohm": 1e-3, "Mohm": 1e6},
    "flux_density": {"t": 1.0, "mt": 1e-3},
    "force": {"n": 1.0, "kn": 1e3},
    "stiffness": {"n/m": 1.0, "kn/m": 1e3, "n/mm": 1e3},
    "power": {"w": 1.0, "kw": 1e3},
}


def test_every_kind_is_covered():
    assert set(EXPECTED) == set(UNITS)
    for kind in UNITS:
        assert set(EXPECTED[kind]) == set(UNITS[kind]), kind


@pytest.mark.parametrize("kind, unit, factor", [(k, u, f) for k, t in EXPECTED.items() for u, f in t.items()])
def test_every_unit(kind, unit, factor):
    # one ulp-level tolerance: the factors are products/quotients of exact decimals
    assert parse_quantity(f"2.5{unit}", kind) == pytest.approx(2.5 * factor, rel=1e-15)
    assert parse_quantity(f"2.5 {unit}", kind) == pytest.approx(2.5 * factor, rel=1e-15)
    assert parse_quantity(f"  -4e-2{unit} ", kind) == pytest.approx(-0.04 * factor, rel=1e-15)


@pytest.mark.parametrize("kind", list(UNITS))
def test_bare_numbers_are_si(kind):
    assert parse_quantity("0.12", kind) == 0.12
    assert parse_quantity(3, kind) == 3.0
    assert parse_quantity(0.5, kind) == 0.5
    assert parse_quantity(".5", kind) == 0.5
    if kind == "speed":  # a bare speed above 70 m/s is refused ("did you mean km/h?"): tests/test_cli_inputs.py
        assert parse_quantity("5e1", kind) == 50.0
    else:
        assert parse_quantity("1e3", kind) == 1000.0


def test_case_insensitive_examples():
    assert parse_quantity("25MM", "length") == pytest.approx(0.025, rel=1e-15)
    assert parse_quantity("100 KM/H", "speed") == pytest.approx(100 / 3.6, rel=1e-15)
    assert parse_quantity("10Hz", "frequency") == 10.0
    assert parse_quantity("1.45T", "flux_density") == 1.45
    assert parse_quantity("450mT", "flux_density") == pytest.approx(0.45, rel=1e-15)
    assert parse_quantity("9.8e-4g2/Hz", "accel_psd") == pytest.approx(9.8e-4 * 9.80665**2, rel=1e-15)
    assert parse_quantity("2kN/m", "stiffness") == 2000.0


def test_mega_and_milli_ohm_are_not_confused():
    assert parse_quantity("1MOhm", "resistance") == 1e6
    assert parse_quantity("1Mohm", "resistance") == 1e6
    assert parse_quantity("1mOhm", "resistance") == pytest.approx(1e-3, rel=1e-15)
    assert parse_quantity("4.7 kOhm", "resistance") == pytest.approx(4700.0, rel=1e-15)
    assert parse_quantity("8\u03a9", "resistance") == 8.0  # Greek capital omega
    assert parse_quantity("8\u2126", "resistance") == 8.0  # ohm sign
    assert parse_quantity("2 M\u03a9", "resistance") == 2e6


@pytest.mark.parametrize("kind", list(UNITS))
def test_unknown_unit_lists_the_valid_ones(kind):
    with pytest.raises(ms.InputError) as exc:
        parse_quantity("3parsec", kind)
    msg = str(exc.value)
    assert f"unknown {kind} unit 'parsec'" in msg
    assert "valid units: " + ", ".join(UNITS[kind]) in msg


def test_unknown_kind_lists_the_valid_ones():
    with pytest.raises(ms.InputError, match="unknown quantity kind 'volume'; valid: length, mass, time"):
        parse_quantity("1", "volume")


@pytest.mark.parametrize("text", ["", "mm", "abc", "1,5mm", "nan", "inf", "--1", "1e", "e5"])
def test_unreadable_text(text):
    with pytest.raises(ms.InputError, match=r"cannot read|unknown length unit"):
        parse_quantity(text, "length")


def test_non_finite_and_wrong_types():
    with pytest.raises(ms.InputError, match="must be finite"):
        parse_quantity("1e999mm", "length")
    with pytest.raises(ms.InputError, match="must be finite"):
        parse_quantity(float("nan"), "length")
    with pytest.raises(ms.InputError, match="must be finite"):
        parse_quantity(math.inf, "mass")
    with pytest.raises(ms.InputError, match="expected a length, got True"):
        parse_quantity(True, "length")
    with pytest.raises(ms.InputError, match="cannot read None"):
        parse_quantity(None, "length")  # type: ignore[arg-type]
    # an example of the right form is given
    with pytest.raises(ms.InputError, match=r"e\.g\. '100km/h'"):
        parse_quantity("fast", "speed")
