"""The JSON Schema of a case file, generated from the same key specs as ``docs/case-file.md``.

Editors with a TOML language server (Taplo, and the *Even Better TOML* extension of VS Code
built on it) validate and complete a case file against this schema: unknown keys, wrong types,
choices, ranges and the shape of a quantity (a number in SI, or a string with a unit such as
``"3.175 mm"``) are flagged while typing. geardyn itself checks more (the dimension of a unit,
and rules between keys such as ``[gears]`` versus the direct ``[pair]`` keys); run
``geardyn info CASE`` for the full check.

The schema is walked generically from :class:`~geardyn.io.case.Case`: every key that carries a
:class:`~geardyn.io._spec.Spec` (:func:`~geardyn.io._spec.key`) appears, with its
description, unit, bounds, choices, default and example, and every ``section`` key becomes a
nested object, so a new section added to the case appears here without further code. The
package ships the generated file (``geardyn/data/case.schema.json``); ``geardyn schema``
writes it, ``python docs/build_api.py`` regenerates it and the test suite fails when the
shipped file is out of date.

Examples
--------
>>> schema = case_json_schema()
>>> schema["properties"]["gears"]["properties"]["pinion"]["properties"]["module"]["description"]
... # doctest: +ELLIPSIS
'normal module m_n. A length: a string with a unit (e.g. "3.175 mm"), or a number in m ...'
>>> sorted(schema["required"])
['load', 'speed']
"""

from __future__ import annotations

import json
import math
import tomllib
from dataclasses import MISSING, Field, fields
from importlib import resources
from typing import Any

from ..units import DIMENSIONS
from ._spec import KINDS, MAX_STRING, Spec, display, range_text, spec_of

__all__ = ["SCHEMA_DRAFT", "case_json_schema", "case_json_schema_text", "shipped_schema_text"]

SCHEMA_DRAFT = "http://json-schema.org/draft-07/schema#"
"""The JSON Schema dialect (draft-07: understood by Taplo and by python-jsonschema)."""

NUMBER = r"[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?"
QUANTITY_PATTERN = rf"^\s*{NUMBER}\s*\S.*$"
"""A quantity string: a number, then its unit (``"3.175 mm"``, ``"18 N/(mm*um)"``)."""

DIMENSIONLESS_PATTERN = rf"^\s*{NUMBER}(?:\s*\S.*)?$"
"""A dimensionless quantity string: a number, optionally with a unit (``"50"``, ``"50 %"``)."""

ROTATION_PATTERN = "|".join(
    ["".join(f"[{c.upper()}{c}]" for c in u) for u in ("rpm", "rev", "turn", "rad", "deg", "cycle")]
    + ["°"]
)
"""A speed string must name a rotation unit (the case loader refuses Hz and 1/s: pint reads
them as rad/s); the same rule as :data:`geardyn.io._spec._ROTATION`, without inline flags."""
PER_ANGLE_PATTERN = (
    r"/\s*\(?\s*(m?rad|deg|degree|rev|revolution|turn|cycle|arcmin|arcsec|°)|rad\*\*-1|rad\^-1"
)
"""A unit per angle (N·m/rad, N·m/deg, N·m/rev, N·m·rad⁻¹): a torsional stiffness has one, a
torque has none. The loader decides from pint's root units (:func:`geardyn.units.parse_quantity`);
this text rule covers the forms it accepts, for an editor."""

_UNIT_RULES: dict[str, dict[str, Any]] = {
    "angular_speed": {"allOf": [{"pattern": ROTATION_PATTERN}]},
    "torsional_stiffness": {"allOf": [{"pattern": PER_ANGLE_PATTERN}]},
    "torque": {"not": {"pattern": PER_ANGLE_PATTERN}},
}
"""What a quantity string of these dimensions must (or must not) name besides its number and
unit: the loader's rules that pint's dimensions alone do not make."""
_UNIT_NOTES = {
    "angular_speed": " A speed string names a rotation unit (rpm, rad/s, rev/s, deg/s), not Hz.",
    "torsional_stiffness": " Per angle (N*m/rad, N*m/deg): N*m alone is a torque.",
    "torque": " Not per angle (N*m/rad is a torsional stiffness).",
}
"""The same rules, said in the description an editor shows."""


def _si_unit(s: Spec) -> str:
    """The SI unit a bare number stands for (``geardyn.units.DIMENSIONS``)."""
    si = DIMENSIONS.get(s.dimension, ("", "SI units"))[1]
    return si.replace("**", "^")


def _example_value(s: Spec) -> Any:
    """The spec's example (TOML syntax) as a JSON value, or MISSING if it does not parse."""
    if not s.example:
        return MISSING
    try:
        return tomllib.loads(f"x = {s.example}")["x"]
    except tomllib.TOMLDecodeError:
        return MISSING


def _jsonable(value: Any) -> Any:
    if isinstance(value, tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return MISSING
    return value


def _default(f: Field[Any], s: Spec) -> Any:
    """The default in the form a user writes it (quantities with their display unit)."""
    if s.required or f.default is MISSING or f.default is None or s.kind == "section":
        return MISSING
    d = f.default
    if s.kind == "quantity" and s.unit:
        return display(d, s)
    if s.kind in ("quantity_list", "quantity_range") and s.unit:
        return [display(v, s) for v in d]
    return _jsonable(d)


def _bounds(s: Spec) -> dict[str, float]:
    """minimum/maximum (SI) of a number given for the key: hard bounds and the plausible range
    (the loader refuses a value outside either)."""
    out: dict[str, float] = {}
    lo, hi = s.minimum, s.maximum
    if s.plausible is not None:
        p_lo, p_hi = s.plausible
        if lo is None or p_lo > lo:
            lo, open_lo = p_lo, False
        else:
            open_lo = s.minimum_open
        if hi is None or p_hi < hi:
            hi, open_hi = p_hi, False
        else:
            open_hi = s.maximum_open
    else:
        open_lo, open_hi = s.minimum_open, s.maximum_open
    if lo is not None:
        out["exclusiveMinimum" if open_lo else "minimum"] = float(lo)
    if hi is not None:
        out["exclusiveMaximum" if open_hi else "maximum"] = float(hi)
    return out


def _quantity(s: Spec) -> dict[str, Any]:
    """One quantity: a number in SI (with the bounds in SI) or a string with a unit."""
    if s.dimension == "dimensionless":
        string: dict[str, Any] = {"type": "string", "pattern": DIMENSIONLESS_PATTERN}
    else:
        string = {"type": "string", "pattern": QUANTITY_PATTERN, **_UNIT_RULES.get(s.dimension, {})}
    string["maxLength"] = MAX_STRING
    number: dict[str, Any] = {"type": "number", **_bounds(s)}
    return {"anyOf": [string, number]}


def _describe(s: Spec, name: str) -> str:
    text = s.doc.rstrip(".") + "."
    if s.kind in ("quantity", "quantity_list", "quantity_range"):
        what = s.dimension.replace("_", " ") if s.dimension in DIMENSIONS else "quantity"
        unit = f'e.g. "1 {s.unit}"' if s.unit else 'e.g. "1"'
        ex = _example_value(s)
        if isinstance(ex, str):
            unit = f'e.g. "{ex}"'
        elif isinstance(ex, list) and ex and isinstance(ex[0], str):
            unit = f'e.g. "{ex[0]}"'
        if s.dimension == "dimensionless":
            text += f" A number, or a string ({unit})."
        else:
            article = "An" if what[:1] in "aeiou" else "A"
            text += f" {article} {what}: a string with a unit ({unit}), or a number in "
            text += f"{_si_unit(s)} (SI)."
        text += _UNIT_NOTES.get(s.dimension, "")
    if s.kind == "quantity_range":
        text += " Two values, [low, high], low < high."
    r = range_text(s)
    if r:
        text += f" Range: {r}."
    if s.aliases:
        text += " Also: " + ", ".join(f"{a!r} = {c!r}" for a, c in s.aliases.items()) + "."
    if s.default_doc:
        text += f" Default: {s.default_doc}."
    if s.example:
        text += f" Example: {name} = {s.example}"
    return text


def _key_schema(f: Field[Any], s: Spec) -> dict[str, Any]:
    """The schema of one non-section key."""
    kind = s.kind
    out: dict[str, Any]
    if kind == "quantity":
        out = _quantity(s)
    elif kind == "number":
        out = {"type": "number", **_bounds(s)}
    elif kind == "integer":
        out = {"type": "integer", **{k: int(v) for k, v in _bounds(s).items()}}
    elif kind == "boolean":
        out = {"type": "boolean"}
    elif kind == "string":
        out = {"type": "string", "maxLength": 4 * MAX_STRING}
    elif kind == "path":
        out = {"type": "string", "pattern": r"\S", "maxLength": 4 * MAX_STRING}
    elif kind == "choice":
        out = {"type": "string", "enum": [*s.choices, *s.aliases]}
    elif kind == "choice_list":
        item = {"type": "string", "enum": [*s.choices, *s.aliases]}
        out = {"type": "array", "items": item, "uniqueItems": True}
    elif kind == "quantity_list":
        out = {"type": "array", "items": _quantity(s)}
    elif kind == "quantity_range":
        out = {"type": "array", "items": _quantity(s), "minItems": 2, "maxItems": 2}
    elif kind == "mapping":
        out = {"type": "object"}
    else:  # pragma: no cover - every kind of _spec.KINDS is handled (tested)
        raise ValueError(f"no JSON Schema for spec kind {kind!r}")
    out = {"description": _describe(s, f.name), **out}
    default = _default(f, s)
    if default is not MISSING:
        out["default"] = default
    example = _example_value(s)
    if example is not MISSING:
        out["examples"] = [example]
    return out


HANDLED_KINDS = frozenset(KINDS)
"""The spec kinds the generator understands (all of :data:`geardyn.io._spec.KINDS`)."""


def _selector_rules(cls: Any) -> list[dict[str, Any]]:
    """if/else rules: a key that applies to some values of the section's selector only is
    refused for the others (as ``Section.check_given`` does)."""
    selector = getattr(cls, "SELECTOR", "")
    if not selector:
        return []
    sel_field = next(f for f in fields(cls) if f.name == selector)
    sel = spec_of(sel_field)
    assert sel is not None
    rules = []
    for f in fields(cls):
        s = spec_of(f)
        if s is None or not s.applies:
            continue
        names = [*s.applies, *(a for a, c in sel.aliases.items() if c in s.applies)]
        cond: dict[str, Any] = {"properties": {selector: {"enum": names}}}
        if sel_field.default not in s.applies:
            cond["required"] = [selector]
        rules.append({"if": cond, "else": {"not": {"required": [f.name]}}})
    return rules


def _section(cls: Any, doc: str = "") -> dict[str, Any]:
    """The schema of a section dataclass (a TOML table)."""
    props: dict[str, Any] = {}
    required: list[str] = []
    for f in fields(cls):
        s = spec_of(f)
        if s is None:
            continue
        if s.kind == "section":
            props[f.name] = _section(s.section, s.doc)
        else:
            props[f.name] = _key_schema(f, s)
        if s.required:
            required.append(f.name)
    first = " ".join((cls.__doc__ or "").split("\n\n")[0].split()).replace("``", "")
    out: dict[str, Any] = {"type": "object", "description": first or doc}
    out["properties"] = props
    out["additionalProperties"] = False
    if required:
        out["required"] = required
    rules = _selector_rules(cls)
    if rules:
        out["allOf"] = rules
    return out


def _gears(section: dict[str, Any], gear_cls: Any) -> dict[str, Any]:
    """``[gears]``: keys written in ``[gears]`` itself apply to both gears (as the loader's
    ``_load_gears``), so a gear's required key may come from either table."""
    gear = _section(gear_cls)
    shared = dict(gear["properties"])
    needed = gear.pop("required", [])
    out = dict(section)
    out["properties"] = {**section["properties"], **shared}
    for which in ("pinion", "wheel"):
        doc = section["properties"][which]["description"]
        out["properties"][which] = {**gear, "description": doc}
    out["required"] = ["pinion", "wheel"]
    out["allOf"] = [
        {"anyOf": [{"required": [k]}, {"properties": {which: {"required": [k]}}}]}
        for which in ("pinion", "wheel")
        for k in needed
    ]
    return out


def case_json_schema() -> dict[str, Any]:
    """The JSON Schema (draft-07) of a case file, as a dictionary."""
    from ._geometry_sections import GearSpec, GearsSpec
    from .case import Case

    schema: dict[str, Any] = {"$schema": SCHEMA_DRAFT, "title": "geardyn case file"}
    body = _section(Case)
    body["description"] = (
        'A geardyn case file (TOML). Quantities are strings with a unit ("3.175 mm", '
        '"1500 rpm", "18 N/(mm*um)") or numbers in SI units. Reference: docs/case-file.md.'
    )
    for name, f in ((f.name, f) for f in fields(Case)):
        s = spec_of(f)
        if s is not None and s.kind == "section" and s.section is GearsSpec:
            body["properties"][name] = _gears(body["properties"][name], GearSpec)
    from ._gearbox_sections import GEARBOX_LISTS

    for name, cls in GEARBOX_LISTS.items():  # [[bodies]], [[meshes]]...: arrays of tables
        entry = _section(cls)
        body["properties"][name] = {
            "type": "array",
            "description": f"[[{name}]] entries of a gearbox case: {entry['description']}",
            "items": entry,
        }
    schema.update(body)
    return schema


def case_json_schema_text() -> str:
    """The schema as JSON text (deterministic, UTF-8 characters kept, trailing newline)."""
    return json.dumps(case_json_schema(), indent=2, ensure_ascii=False) + "\n"


def shipped_schema_text() -> str:
    """The schema file shipped with the package (``geardyn/data/case.schema.json``)."""
    path = resources.files("geardyn").joinpath("data/case.schema.json")
    return path.read_text(encoding="utf-8")
