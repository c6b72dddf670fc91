"""The machinery of the case-file schema: one :class:`Spec` per key, parsed and checked here.

Every section of a case file is a frozen dataclass whose fields carry a :class:`Spec` in their
metadata (:func:`key`). The same specs drive the TOML loader (:mod:`geardyn.io.case`), the
``__post_init__`` validation of sections built in Python, and the generated case-file
reference (``docs/case-file.md``). Values are converted to SI once, here, with
:func:`geardyn.units.parse_quantity`; a bare number given for a dimensional key is taken as SI.

Examples
--------
>>> s = Spec(kind="quantity", doc="module", dimension="length", unit="mm", minimum=0.0,
...          plausible=(1e-5, 0.2), example="'3 mm'")
>>> parse_value("gears.pinion.module", s, "3.175 mm")
0.003175
>>> parse_value("gears.pinion.module", s, "3 kg")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
geardyn.errors.ConfigError: gears.pinion.module = '3 kg' has dimension [mass] but a length ...
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Iterable, Mapping
from dataclasses import MISSING, Field, dataclass, field, fields
from functools import lru_cache
from typing import Any

from ..errors import ConfigError, GearDynError
from ..units import parse_quantity, pretty_unit

__all__ = [
    "Spec",
    "check_section",
    "did_you_mean",
    "display",
    "key",
    "parse_speed",
    "parse_value",
    "range_text",
    "spec_of",
]

MAX_STRING = 400
"""Longest string value accepted (a longer one is certainly not a quantity or a choice)."""

_ROTATION = re.compile(r"rpm|rev|turn|rad|deg|°|cycle", re.IGNORECASE)
"""A speed string must name a rotation unit: pint reads 1 Hz (and 1/s) as 1 rad/s."""

KINDS = (
    "quantity",
    "number",
    "integer",
    "boolean",
    "string",
    "choice",
    "path",
    "quantity_list",
    "quantity_range",
    "choice_list",
    "mapping",
    "section",
)


@dataclass(frozen=True, slots=True, kw_only=True)
class Spec:
    """How one key of a case file is read, checked and documented.

    Parameters
    ----------
    kind
        One of ``quantity`` (a number with a unit), ``number``, ``integer``, ``boolean``,
        ``string``, ``choice``, ``path``, ``quantity_list``, ``quantity_range`` (two increasing
        quantities), ``choice_list``, ``mapping`` (free-form table checked elsewhere) or
        ``section`` (a sub-table described by another dataclass).
    doc
        One line for the reference and the error messages.
    dimension
        For quantities: a :data:`geardyn.units.DIMENSIONS` name.
    unit
        Display unit (``"mm"``, ``"rpm"``...) for the reference and the messages.
    minimum, minimum_open
        Hard lower bound in SI (``>=``, or ``>`` when open).
    maximum, maximum_open
        Hard upper bound in SI.
    plausible
        (low, high) in SI: outside is refused as implausible (a unit mix-up, usually).
    choices, aliases
        Allowed strings and accepted synonyms (alias -> choice).
    required
        The key must be given.
    example
        A value in TOML syntax, used in messages and the reference.
    default_doc
        How the default is described when it is computed (e.g. "ISO 6336-1 c'").
    applies
        The values of the section's selector key (``stiffness.model``, ``model.level``) for
        which this key is used; empty = always.
    section
        The dataclass of a ``section`` key.
    """

    kind: str
    doc: str
    dimension: str = ""
    unit: str = ""
    minimum: float | None = None
    minimum_open: bool = False
    maximum: float | None = None
    maximum_open: bool = False
    plausible: tuple[float, float] | None = None
    choices: tuple[str, ...] = ()
    aliases: Mapping[str, str] = field(default_factory=dict)
    required: bool = False
    example: str = ""
    default_doc: str = ""
    applies: tuple[str, ...] = ()
    section: Any = None

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"unknown spec kind {self.kind!r}")


def key(default: Any = MISSING, *, factory: Any = None, **spec: Any) -> Any:
    """A dataclass field carrying its :class:`Spec` (required when no default is given)."""
    if factory is not None:
        return field(default_factory=factory, metadata={"spec": Spec(**spec)})
    s = Spec(required=default is MISSING, **spec)
    if default is MISSING:
        return field(metadata={"spec": s})
    return field(default=default, metadata={"spec": s})


def spec_of(f: Field[Any]) -> Spec | None:
    """The :class:`Spec` of a dataclass field (None for internal fields)."""
    s = f.metadata.get("spec")
    return s if isinstance(s, Spec) else None


def did_you_mean(word: str, options: Iterable[str]) -> str:
    """``"; did you mean 'x'?"`` for the closest option, or ``""``."""
    close = difflib.get_close_matches(word, list(options), n=1, cutoff=0.6)
    return f"; did you mean {close[0]!r}?" if close else ""


@lru_cache(maxsize=64)
def _unit_scale(unit: str, dimension: str) -> float:
    return parse_quantity(f"1 {unit}", dimension)


def display(value: float, s: Spec) -> str:
    """*value* [SI] in the display unit of *s* (``'3.175 mm'``)."""
    if s.kind in ("quantity", "quantity_list", "quantity_range") and s.unit:
        scale = _unit_scale(s.unit, s.dimension)
        return f"{value / scale:.6g} {pretty_unit(s.unit)}"
    return f"{value:.6g}"


def range_text(s: Spec) -> str:
    """The bounds of *s* in its display unit (``'> 0 mm; plausible 0.01 mm … 200 mm'``), for
    the case-file reference and the JSON Schema; ``""`` when unbounded."""
    parts = []
    if s.minimum is not None:
        parts.append(f"{'>' if s.minimum_open else '≥'} {display(s.minimum, s)}")
    if s.maximum is not None:
        parts.append(f"{'<' if s.maximum_open else '≤'} {display(s.maximum, s)}")
    if s.plausible is not None:
        parts.append(f"plausible {display(s.plausible[0], s)} … {display(s.plausible[1], s)}")
    return "; ".join(parts)


def _fail(path: str, raw: object, why: str, fix: str = "") -> ConfigError:
    text = f"{path} = {_show(raw)} {why}"
    if fix:
        text += f"; {fix}"
    return ConfigError(text.replace("\n", " "))


def _show(raw: object) -> str:
    text = repr(raw)
    return text if len(text) <= 80 else text[:77] + "..."


def _type_name(raw: object) -> str:
    names = {bool: "boolean", int: "integer", float: "number", str: "string", list: "array"}
    for t, n in names.items():
        if type(raw) is t:
            return n
    if isinstance(raw, Mapping):
        return "table"
    return type(raw).__name__


def _a(noun: str) -> str:
    """*noun* with its indefinite article ("an integer", "a string")."""
    return f"an {noun}" if noun[:1] in "aeiou" else f"a {noun}"


def _example(s: Spec) -> str:
    return f"write it like {s.example}" if s.example else ""


def _bounds(path: str, raw: object, value: float, s: Spec) -> float:
    if not math.isfinite(value):
        raise _fail(path, raw, "is not finite", _example(s))
    lo, hi = s.minimum, s.maximum
    if lo is not None and (value < lo or (s.minimum_open and value == lo)):
        op = ">" if s.minimum_open else ">="
        raise _fail(path, raw, f"must be {op} {display(lo, s)}", _example(s))
    if hi is not None and (value > hi or (s.maximum_open and value == hi)):
        op = "<" if s.maximum_open else "<="
        raise _fail(path, raw, f"must be {op} {display(hi, s)}", _example(s))
    if s.plausible is not None:
        p_lo, p_hi = s.plausible
        if not p_lo <= value <= p_hi:
            what = f"is implausible ({display(value, s)}): expected {display(p_lo, s)} to "
            what += display(p_hi, s)
            fix = _example(s)
            if not isinstance(raw, str) and s.kind == "quantity":
                fix = f"a number without a unit is read in SI units; {fix}"
            raise _fail(path, raw, what, fix)
    return value


_CONTROL = re.compile("[\x00-\x08\x0b-\x1f\x7f-\x9f\u202a-\u202e\u2066-\u2069]")
"""Control characters (ESC of terminal escape sequences, C1 controls, bidi overrides); tabs and
line breaks are allowed."""


def _no_control(path: str, raw: str) -> None:
    """Refuse a string with control characters: printed raw they would drive the terminal."""
    m = _CONTROL.search(raw)
    if m is not None:
        raise ConfigError(
            f"{path} contains the control character U+{ord(m.group()):04X} at position "
            f"{m.start() + 1} (terminal escape sequences and other control characters are "
            "not allowed in case-file strings); remove it"
        )


def _quantity(path: str, s: Spec, raw: object) -> float:
    if isinstance(raw, bool) or not isinstance(raw, int | float | str):
        raise _fail(path, raw, f"is {_a(_type_name(raw))}, not a quantity", _example(s))
    if isinstance(raw, str):
        if len(raw) > MAX_STRING:
            raise _fail(path, raw, "is too long to be a quantity", _example(s))
        if s.dimension == "angular_speed" and not _ROTATION.search(raw):
            why = (
                "has no rotation unit: write the speed in rpm, revolution/s, turn/s, rad/s or "
                "deg/s (pint would read Hz or 1/s as rad/s)"
            )
            raise _fail(path, raw, why, _example(s))
        try:
            value = parse_quantity(raw, s.dimension, name=path)
        except GearDynError as exc:
            text = re.sub(r" \(e\.g\. in [^)]*\)$", "", str(exc))
            text = re.sub(r", e\.g\. '[^']*'$", "", text)
            fix = f" (e.g. {s.example})" if s.example else ""
            raise ConfigError(f"{text}{fix}".replace("\n", " ")) from None
        except Exception as exc:  # pint's expression parser raises many kinds of errors
            why = f"is not a quantity geardyn can read ({type(exc).__name__})"
            raise _fail(path, raw, why, _example(s)) from None
    else:
        value = float(raw)
    return _bounds(path, raw, value, s)


def _number(path: str, s: Spec, raw: object) -> float:
    if isinstance(raw, bool) or not isinstance(raw, int | float):
        raise _fail(path, raw, f"is {_a(_type_name(raw))}, not a number", _example(s))
    return _bounds(path, raw, float(raw), s)


def _integer(path: str, s: Spec, raw: object) -> int:
    if isinstance(raw, float) and math.isfinite(raw) and raw.is_integer():
        raw = int(raw)
    if isinstance(raw, bool) or not isinstance(raw, int):
        raise _fail(path, raw, f"is {_a(_type_name(raw))}, not an integer", _example(s))
    _bounds(path, raw, float(raw), s)
    return raw


def _choice(path: str, s: Spec, raw: object) -> str:
    if not isinstance(raw, str):
        raise _fail(path, raw, f"is {_a(_type_name(raw))}, not a string", _example(s))
    if raw in s.choices:
        return raw
    if raw in s.aliases:
        return s.aliases[raw]
    options = (*s.choices, *s.aliases)
    hint = did_you_mean(raw, options) if len(raw) <= MAX_STRING else ""
    allowed = ", ".join(repr(c) for c in s.choices)
    raise _fail(path, raw, f"is not one of {allowed}{hint}")


def _list(path: str, raw: object, s: Spec) -> list[Any]:
    if not isinstance(raw, list | tuple):
        raise _fail(path, raw, f"is {_a(_type_name(raw))}, not an array", _example(s))
    return list(raw)


def parse_value(path: str, s: Spec, raw: object) -> Any:
    """Read the raw TOML value *raw* of the key *path* according to *s* (SI out).

    Raises
    ------
    ConfigError
        Naming *path*, the value received and how to fix it.
    """
    kind = s.kind
    if kind == "quantity":
        return _quantity(path, s, raw)
    if kind == "number":
        return _number(path, s, raw)
    if kind == "integer":
        return _integer(path, s, raw)
    if kind == "boolean":
        if not isinstance(raw, bool):
            raise _fail(path, raw, f"is {_a(_type_name(raw))}, not true or false")
        return raw
    if kind in ("string", "path"):
        if not isinstance(raw, str):
            raise _fail(path, raw, f"is {_a(_type_name(raw))}, not a string", _example(s))
        if kind == "path" and not raw.strip():
            raise _fail(path, raw, "is an empty path", _example(s))
        if len(raw) > 4 * MAX_STRING:
            raise _fail(path, raw, "is too long")
        _no_control(path, raw)
        return raw
    if kind == "choice":
        return _choice(path, s, raw)
    if kind == "quantity_list":
        items = _list(path, raw, s)
        return tuple(_quantity(f"{path}[{i}]", s, v) for i, v in enumerate(items))
    if kind == "quantity_range":
        items = _list(path, raw, s)
        if len(items) != 2:
            raise _fail(path, raw, f"has {len(items)} values, not 2", _example(s))
        lo, hi = (_quantity(f"{path}[{i}]", s, v) for i, v in enumerate(items))
        if not hi > lo:
            why = "is empty (both ends are equal)" if hi == lo else "is in the wrong order"
            raise _fail(path, raw, why, f"give the lower value first, {_example(s)}")
        return (lo, hi)
    if kind == "choice_list":
        items = _list(path, raw, s)
        out = tuple(_choice(f"{path}[{i}]", s, v) for i, v in enumerate(items))
        if len(set(out)) != len(out):
            raise _fail(path, raw, "lists a value twice")
        return out
    if kind == "mapping":
        if not isinstance(raw, Mapping):
            raise _fail(path, raw, f"is {_a(_type_name(raw))}, not a table", _example(s))
        return dict(raw)
    # section
    if isinstance(raw, s.section):
        return raw
    raise _fail(path, raw, f"must be a {s.section.__name__}")


SPEED = Spec(
    kind="quantity",
    doc="a speed",
    dimension="angular_speed",
    unit="rpm",
    minimum=0.0,
    minimum_open=True,
    plausible=(1e-3 * 2.0 * math.pi / 60.0, 1e6 * 2.0 * math.pi / 60.0),
    example="'5000 rpm'",
)


def parse_speed(text: str, name: str) -> float:
    """A positive angular speed [rad/s] from *text* (a number is rad/s; a string needs a
    rotation unit, see :data:`_ROTATION`).

    Examples
    --------
    >>> round(parse_speed("3000 rpm", "--speed"), 6)
    314.159265
    """
    raw: object = float(text) if _is_number(text) else text
    return float(parse_value(name, SPEED, raw))


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def check_section(obj: Any, path: str) -> None:
    """Validate every field of the section dataclass *obj* against its spec (in place).

    Used by ``__post_init__``: values built in Python are checked like values read from TOML
    (numbers are SI). Lists become tuples; aliases become their choice.
    """
    for f in fields(obj):
        s = spec_of(f)
        if s is None:
            continue
        value = getattr(obj, f.name)
        if value is None and not s.required:
            continue
        if value is None:
            raise ConfigError(f"{path}.{f.name} is missing: {s.doc}; {_example(s)}")
        object.__setattr__(obj, f.name, parse_value(f"{path}.{f.name}", s, value))
