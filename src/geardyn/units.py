"""Units: the only module that knows rpm, mm, µm, deg and N/(mm·µm).

Inside geardyn every quantity is an SI float (m, kg, s, rad, N, N/m). Non-SI values appear only
at the edges (case files, command line, reports) and are converted here, once.

Gear-rating stiffnesses (ISO 6336-1 c', c_γ) are *per unit face width* in N/(mm·µm). In SI they
are N/m per metre of face width, i.e. N/m²::

    1 N/(mm·µm) = 1 N / (1e-3 m · 1e-6 m) = 1e9 N/m²,
    K [N/m] = c [N/(mm·µm)] · 1e9 · b [m]            (docs/theory.md § 7.4)

Unit strings (``"3 mm"``, ``"1500 rpm"``, ``"18 N/(mm*um)"``) are parsed with pint, imported only
when a string is actually parsed; a number followed by one of the common units of the case files
(:data:`QUICK_UNITS`) is converted directly, without importing pint (the same factors as pint's
definitions; a test compares the two).

Examples
--------
>>> round(rpm_to_rad_per_s(1500.0), 6)
157.079633
>>> stiffness_per_width_to_si(20.0) * 0.020     # 20 N/(mm·µm) over a 20 mm face, in N/m
400000000.0
>>> parse_quantity("3 mm", "length")
0.003
>>> parse_quantity("1500 rpm", "angular_speed") == rpm_to_rad_per_s(1500)
True
"""

from __future__ import annotations

import math
import re
from functools import lru_cache
from typing import Any

from .errors import UnitError

__all__ = [
    "DIMENSIONS",
    "MM",
    "UM",
    "deg_to_rad",
    "format_quantity",
    "mass_per_width_to_si",
    "parse_quantity",
    "pretty_unit",
    "rad_per_s_to_rpm",
    "rad_to_deg",
    "rpm_to_rad_per_s",
    "si_to_mass_per_width",
    "si_to_stiffness_per_width",
    "stiffness_per_width_to_si",
]

MM = 1e-3
"""One millimetre in metres."""
UM = 1e-6
"""One micrometre in metres."""
N_PER_MM_UM = 1e9
"""One N/(mm·µm) in N/m² (stiffness per unit face width)."""
KG_PER_MM = 1e3
"""One kg/mm in kg/m (mass per unit face width, ISO 6336-1's m_red)."""


def rpm_to_rad_per_s(speed_rpm: float) -> float:
    """Convert a speed in rev/min to rad/s."""
    return speed_rpm * (2.0 * math.pi / 60.0)


def rad_per_s_to_rpm(speed: float) -> float:
    """Convert a speed in rad/s to rev/min."""
    return speed * (60.0 / (2.0 * math.pi))


def deg_to_rad(angle_deg: float) -> float:
    """Convert degrees to radians."""
    return math.radians(angle_deg)


def rad_to_deg(angle: float) -> float:
    """Convert radians to degrees."""
    return math.degrees(angle)


def stiffness_per_width_to_si(stiffness_N_per_mm_um: float) -> float:
    """Stiffness per unit face width: N/(mm·µm) -> N/m² (multiply by the face width in m)."""
    return stiffness_N_per_mm_um * N_PER_MM_UM


def si_to_stiffness_per_width(stiffness_per_width: float) -> float:
    """Stiffness per unit face width: N/m² -> N/(mm·µm)."""
    return stiffness_per_width / N_PER_MM_UM


def mass_per_width_to_si(mass_kg_per_mm: float) -> float:
    """Mass per unit face width: kg/mm -> kg/m (ISO 6336-1 prints m_red in kg/mm).

    Examples
    --------
    >>> mass_per_width_to_si(0.36503)          # m_red 0.36503 kg/mm
    365.03
    """
    return mass_kg_per_mm * KG_PER_MM


def si_to_mass_per_width(mass_per_width: float) -> float:
    """Mass per unit face width: kg/m -> kg/mm.

    Examples
    --------
    >>> si_to_mass_per_width(365.03)
    0.36503
    """
    return mass_per_width / KG_PER_MM


# Dimension name -> (pint dimensionality check unit, SI unit string used for conversion)
DIMENSIONS: dict[str, tuple[str, str]] = {
    "length": ("m", "m"),
    "angle": ("rad", "rad"),
    "angular_speed": ("rad/s", "rad/s"),
    "frequency": ("Hz", "Hz"),
    "time": ("s", "s"),
    "mass": ("kg", "kg"),
    "inertia": ("kg*m**2", "kg*m**2"),
    "density": ("kg/m**3", "kg/m**3"),
    "force": ("N", "N"),
    "torque": ("N*m", "N*m"),
    "torsional_stiffness": ("N*m", "N*m/rad"),  # pint takes the radian as dimensionless
    "power": ("W", "W"),
    "stiffness": ("N/m", "N/m"),
    "stiffness_per_width": ("N/m**2", "N/m**2"),
    "damping": ("N*s/m", "N*s/m"),
    "pressure": ("Pa", "Pa"),
    "dimensionless": ("dimensionless", "dimensionless"),
}

_ALIASES = {"µm": "um", "μm": "um", "rpm": "rpm", "°": "deg"}

QUICK_UNITS: dict[str, tuple[str, float]] = {
    "m": ("length", 1.0),
    "mm": ("length", 1e-3),
    "um": ("length", 1e-6),
    "deg": ("angle", math.pi / 180.0),
    "rad": ("angle", 1.0),
    "rpm": ("angular_speed", 2.0 * math.pi / 60.0),
    "rad/s": ("angular_speed", 1.0),
    "N": ("force", 1.0),
    "kN": ("force", 1e3),
    "N*m": ("torque", 1.0),
    "N*m/rad": ("torsional_stiffness", 1.0),
    "kg": ("mass", 1.0),
    "kg/m^3": ("density", 1.0),
    "kg*m^2": ("inertia", 1.0),
    "N/m": ("stiffness", 1.0),
    "N*s/m": ("damping", 1.0),
    "N/um": ("stiffness", 1e6),
    "N/(mm*um)": ("stiffness_per_width", 1e9),
    "N/mm^2": ("pressure", 1e6),
    "MPa": ("pressure", 1e6),
    "GPa": ("pressure", 1e9),
    "Pa": ("pressure", 1.0),
    "s": ("time", 1.0),
    "ms": ("time", 1e-3),
    "Hz": ("frequency", 1.0),
}
"""Unit -> (dimension, SI factor) converted without pint (anything else goes to pint)."""
_QUICK = re.compile(r"\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s+(\S+)\s*")


def _quick(text: str, dimension: str) -> float | None:
    """*text* in SI if it is a plain number and a unit of :data:`QUICK_UNITS` of the right
    dimension, else None (pint decides, with its error messages)."""
    m = _QUICK.fullmatch(text)
    if m is None:
        return None
    unit = QUICK_UNITS.get(m.group(2))
    if unit is None or unit[0] != dimension:
        return None
    return float(m.group(1)) * unit[1]


@lru_cache(maxsize=1)
def _registry() -> Any:
    import pint

    ureg: Any = pint.UnitRegistry()
    # "rpm" is defined by pint as revolutions per minute; make sure revolution->rad holds.
    return ureg


_NUMBER_FIRST = re.compile(r"[-+]?\s*\(*\s*(\d|\.\d|inf|nan)", re.IGNORECASE)
"""A quantity string starts with its number (after a sign and opening parentheses)."""


def _normalise(text: str) -> str:
    out = text.strip()
    for a, b in _ALIASES.items():
        out = out.replace(a, b)
    return re.sub(r"\brevs?\b", "revolution", out)  # "25 rev/s": pint knows "revolution"


def parse_quantity(value: str | float | int, dimension: str, *, name: str = "value") -> float:
    """Parse *value* into an SI float of the given *dimension*.

    Parameters
    ----------
    value
        A number (taken as already SI) or a string with a unit, e.g. ``"3 mm"``,
        ``"1500 rpm"``, ``"20 deg"``, ``"18 N/(mm*um)"``, ``"5 um"``.
    dimension
        One of :data:`DIMENSIONS` (``"length"``, ``"angular_speed"``, ...).
    name
        Parameter name (or key path) used in error messages.

    Returns
    -------
    float
        The value in SI units.

    Raises
    ------
    UnitError
        If the string cannot be parsed or has the wrong dimension.

    Examples
    --------
    >>> parse_quantity("18 N/(mm*um)", "stiffness_per_width")
    18000000000.0
    >>> parse_quantity("20 deg", "angle")  # doctest: +ELLIPSIS
    0.349065850...
    """
    if dimension not in DIMENSIONS:
        raise ValueError(f"unknown dimension {dimension!r}; one of {sorted(DIMENSIONS)}")
    if isinstance(value, bool):
        raise UnitError(f"{name} must be a number or a quantity string (got {value!r})")
    if isinstance(value, int | float):
        out = float(value)
        if not math.isfinite(out):
            raise UnitError(f"{name} must be finite (got {out!r})")
        return out
    if not isinstance(value, str):
        raise UnitError(
            f"{name} must be a number or a quantity string such as '3 mm' "
            f"(got {type(value).__name__} {value!r})"
        )
    text = _normalise(value)
    quick = _quick(text, dimension)
    if quick is not None:
        return _finite(name, value, quick)
    import pint

    ureg = _registry()
    si_unit = DIMENSIONS[dimension][1]
    if not text:
        raise UnitError(f"{name} is an empty string; write a number with a unit, e.g. '3 mm'")
    if not _NUMBER_FIRST.match(text):
        # pint reads a bare unit as one of it ("mm" -> 1 mm): a lost number, never meant
        raise UnitError(
            f"{name} = {value!r} does not start with a number (a bare unit would be read as "
            "one of it); write the number and its unit, e.g. '3 mm'"
        )
    try:
        q = ureg.Quantity(text)
    except (pint.errors.PintError, ValueError, TypeError, AttributeError, SyntaxError) as exc:
        raise UnitError(f"{name} = {value!r} is not a quantity geardyn can read ({exc})") from exc
    if not isinstance(q, ureg.Quantity):
        q = ureg.Quantity(float(q), "dimensionless")
    target = ureg.Unit(si_unit)
    if dimension == "angular_speed" and q.dimensionality == ureg.Unit("Hz").dimensionality:
        # pint takes the radian as dimensionless, so "50 Hz" would silently read as 50 rad/s:
        # a speed must name its rotation unit (rpm, rev/s, turn/s, rad/s, deg/s).
        units = str(q.units)
        if not any(u in units for u in ("revolution", "turn", "radian", "degree", "rpm", "cycle")):
            raise UnitError(
                f"{name} = {value!r}: a rotation speed needs a rotation unit (e.g. '1500 rpm', "
                "'25 rev/s', '157 rad/s'); Hz or 1/s is ambiguous (turns or radians per second?)"
            )
        return _finite(name, value, float(q.to("radian/s").magnitude))
    if q.dimensionality != target.dimensionality:
        raise UnitError(
            f"{name} = {value!r} has dimension {q.dimensionality} but "
            f"{_article(dimension)} {dimension.replace('_', ' ')} is expected (e.g. in {si_unit})"
        )
    if dimension in ("torque", "torsional_stiffness"):
        _per_angle(name, value, dict(q.to_root_units().unit_items()).get("radian", 0), dimension)
    return _finite(name, value, float(q.to(target).magnitude))


def _per_angle(name: str, value: object, radians: float, dimension: str) -> None:
    """pint takes the radian as dimensionless, so a torque and a torsional stiffness share
    one dimensionality: tell them apart by the power of the angle in the unit (*radians*, in
    pint's root units: −1 for N·m/rad, N·m/deg, N·m/rev, N·m·rad⁻¹; 0 for N·m and J), or a
    forgotten "/rad" would pass."""
    if dimension == "torque" and radians != 0:
        raise UnitError(
            f"{name} = {value!r} has an angle in its unit (a torsional stiffness is per angle) "
            "but a torque is expected; write it in N*m, e.g. '70 N*m'"
        )
    if dimension == "torsional_stiffness" and radians != -1:
        raise UnitError(
            f"{name} = {value!r} is not per angle (N*m alone is a torque) but a torsional "
            "stiffness is expected; write it per radian, e.g. '3e4 N*m/rad'"
        )


def _article(word: str) -> str:
    return "an" if word[:1] in "aeiou" else "a"


def _finite(name: str, value: object, out: float) -> float:
    if not math.isfinite(out):
        raise UnitError(f"{name} must be finite (got {value!r})")
    return out


_POWERS = (("**2", "²"), ("**3", "³"), ("^2", "²"), ("^3", "³"))


def pretty_unit(unit: str) -> str:
    """The display spelling of a unit string: µm (not um), middle dots, superscripts.

    Every unit a user reads is spelled this way; case files may write either ("5 um" and
    "5 µm" both read).

    Examples
    --------
    >>> pretty_unit("N/(mm*um)"), pretty_unit("kg*m^2"), pretty_unit("rpm")
    ('N/(mm·µm)', 'kg·m²', 'rpm')
    """
    out = re.sub(r"\bum\b", "µm", unit)
    for a, b in _POWERS:
        out = out.replace(a, b)
    return out.replace("*", "·")


def format_quantity(value: float, unit: str, *, digits: int = 4) -> str:
    """Format an SI *value* for display in *unit* (mm, um, rpm, deg, N/(mm*um), Hz, ...).

    Examples
    --------
    >>> format_quantity(0.003, "mm")
    '3 mm'
    >>> format_quantity(rpm_to_rad_per_s(1500), "rpm")
    '1500 rpm'
    """
    scale = {
        "mm": 1e3,
        "um": 1e6,
        "µm": 1e6,
        "rpm": 60.0 / (2.0 * math.pi),
        "deg": 180.0 / math.pi,
        "N/(mm*um)": 1.0 / N_PER_MM_UM,
        "N/(mm·µm)": 1.0 / N_PER_MM_UM,
        "kg/mm": 1e-3,
    }.get(unit, 1.0)
    return f"{value * scale:.{digits}g} {pretty_unit(unit)}"
