"""Unit strings at the edge (geardyn.units): conversions and the ambiguous cases refused."""

from __future__ import annotations

import math

import pytest

from geardyn.errors import UnitError
from geardyn.units import parse_quantity, rad_per_s_to_rpm, rpm_to_rad_per_s


@pytest.mark.parametrize(
    ("text", "dimension", "expected"),
    [
        ("3 mm", "length", 3e-3),
        ("5 um", "length", 5e-6),
        ("5 µm", "length", 5e-6),
        ("20 deg", "angle", math.radians(20)),
        ("1500 rpm", "angular_speed", 1500 * 2 * math.pi / 60),
        ("25 rev/s", "angular_speed", 25 * 2 * math.pi),
        ("157 rad/s", "angular_speed", 157.0),
        ("360 deg/s", "angular_speed", 2 * math.pi),
        # 1 N/(mm·µm) = 1e9 N/m² (docs/theory.md § 7.4)
        ("18 N/(mm*um)", "stiffness_per_width", 18e9),
        ("70 N*m", "torque", 70.0),
        ("3e4 N*m/rad", "torsional_stiffness", 3e4),
        # 1 N·m/deg = 180/π N·m/rad (the definition of the degree)
        ("1 N*m/deg", "torsional_stiffness", 180.0 / math.pi),
        # 1 rev = 2π rad, 1 mrad = 1e-3 rad (definitions)
        ("1 N*m/rev", "torsional_stiffness", 1.0 / (2.0 * math.pi)),
        ("1 N*m/mrad", "torsional_stiffness", 1e3),
        ("3e4 N*m*rad**-1", "torsional_stiffness", 3e4),
        ("70 J", "torque", 70.0),
        ("50 Hz", "frequency", 50.0),
    ],
)
def test_conversions(text: str, dimension: str, expected: float) -> None:
    assert parse_quantity(text, dimension) == pytest.approx(expected, rel=1e-14, abs=0)


@pytest.mark.parametrize(
    ("text", "dimension", "fragment"),
    [
        ("50 Hz", "angular_speed", "needs a rotation unit"),  # turns or radians per second?
        ("3 kg", "length", "a length is expected"),
        ("", "length", "empty string"),
        ("three mm", "length", "does not start with a number"),
        ("mm", "length", "does not start with a number"),  # pint: 1 mm
        ("nan mm", "length", "finite"),
        # pint takes the radian as dimensionless: without these two guards a forgotten
        # "/rad" in a shaft stiffness, or a stray one in a torque, passed unnoticed
        ("3e4 N*m", "torsional_stiffness", "not per angle"),
        ("3e4 J", "torsional_stiffness", "not per angle"),
        ("70 N*m/rad", "torque", "an angle in its unit"),
        ("70 N*m / deg", "torque", "an angle in its unit"),
        ("70 N*m/rev", "torque", "an angle in its unit"),
        ("70 N*m/mrad", "torque", "an angle in its unit"),
        ("70 N*m*rad", "torque", "an angle in its unit"),
        # other mistakes keep their own message (the angle test comes after the dimension's)
        ("2e4 N/m", "torsional_stiffness", "a torsional stiffness is expected"),
        ("70 N/rad", "torque", "a torque is expected"),
    ],
)
def test_refused(text: str, dimension: str, fragment: str) -> None:
    with pytest.raises(UnitError, match=fragment):
        parse_quantity(text, dimension)


def test_round_trip() -> None:
    assert rad_per_s_to_rpm(rpm_to_rad_per_s(1234.5)) == pytest.approx(1234.5, rel=1e-15, abs=0)
