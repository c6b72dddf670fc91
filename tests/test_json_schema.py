"""The JSON Schema of case files: shipped and up to date, and in agreement with the loader.

The schema is generated from the key specs (the loader's own source of truth); these tests
check it from outside — every example case, the default case and the user guide's complete
cases validate; values the loader refuses for their type, unit form, range or choice are
refused by the schema too; and every key's documented example is accepted by both.
"""

from __future__ import annotations

import json
import re
import tomllib
from dataclasses import fields
from pathlib import Path
from typing import Any

import jsonschema
import pytest

from cases import SMALL_CASE
from geardyn.errors import ConfigError
from geardyn.io import case_from_dict, loads_case
from geardyn.io._spec import KINDS, spec_of
from geardyn.io.case import Case
from geardyn.io.json_schema import (
    HANDLED_KINDS,
    case_json_schema,
    case_json_schema_text,
    shipped_schema_text,
)

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "examples").glob("*.toml"))

MINIMAL = SMALL_CASE
"""The small front-end case (tests/cases.py): valid, and the base of every edit below."""


@pytest.fixture(scope="module")
def validator() -> jsonschema.Draft7Validator:
    schema = case_json_schema()
    jsonschema.Draft7Validator.check_schema(schema)  # a valid draft-07 schema
    return jsonschema.Draft7Validator(schema)


def _errors(validator: jsonschema.Draft7Validator, data: dict[str, Any]) -> list[str]:
    return [e.message for e in validator.iter_errors(data)]


def test_shipped_schema_is_up_to_date() -> None:
    assert shipped_schema_text() == case_json_schema_text(), "run: python docs/build_api.py"


def test_every_spec_kind_has_a_schema() -> None:
    """A new spec kind must be taught to the generator (else its keys would be unchecked)."""
    assert set(KINDS) == HANDLED_KINDS


def test_examples_exist() -> None:
    assert len(EXAMPLES) >= 5


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_every_example_validates(path: Path, validator: jsonschema.Draft7Validator) -> None:
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    assert _errors(validator, data) == []


def test_default_case_and_user_guide_cases_validate(validator: jsonschema.Draft7Validator) -> None:
    from geardyn.io import default_case_text

    texts = [default_case_text(), MINIMAL]
    guide = (ROOT / "docs" / "user-guide.md").read_text(encoding="utf-8")
    texts += [b for b in re.findall(r"```toml\n(.*?)```", guide, flags=re.S) if "[load]" in b]
    for text in texts:
        assert _errors(validator, tomllib.loads(text)) == []


# Each edit makes MINIMAL invalid for one reason; the loader must refuse it as well (so the
# schema is no stricter than geardyn), and the schema must flag it (so it is useful).
BAD = {
    "unknown top-level table": ("[sped]\nspeed = '1 rpm'", None),
    "unknown key": ("[damping]\nratoi = 0.05", None),
    "wrong type": ("[damping]\nratio = 'high'", None),
    "quantity without a number": ("[simulation]\nduration = 'ms'", None),
    "number outside the plausible range": ("[simulation]\nduration = 1e9", None),
    "negative integer": ("[sweep]\norders = 0", None),
    "choice": ("[stiffness]\nmodel = 'magic'", None),
    "speed in Hz": ("[sweep]\npoints = 10", ("speed", "speed", "50 Hz")),
    "torque per radian": ("", ("load", "torque", "70 N*m/rad")),
    "range with one value": ("", ("speed", "range", ["1000 rpm"])),
    "key of another stiffness model": ("[stiffness]\nmodel = 'constant'\nmatch = 'mean'", None),
    "key of a non-default model only": ("[stiffness]\nsingle_pair_stiffness = '80 N/um'", None),
    "boolean for a number": ("[damping]\nratio = true", None),
    "missing required table": ("", ("load", None, None)),
}


def _bad_case(extra: str, edit: tuple[str, str | None, Any] | None) -> dict[str, Any]:
    data = tomllib.loads(MINIMAL + "\n" + extra)
    if edit is not None:
        table, name, value = edit
        if name is None:
            del data[table]
        else:
            data[table][name] = value
    return data


@pytest.mark.parametrize("why", list(BAD))
def test_schema_and_loader_refuse_the_same_mistakes(
    why: str, validator: jsonschema.Draft7Validator
) -> None:
    data = _bad_case(*BAD[why])
    with pytest.raises(ConfigError):
        case_from_dict(data)
    assert _errors(validator, data), f"the schema accepts a case with a {why}"


def test_shared_gear_keys_may_sit_in_gears_or_in_each_gear(
    validator: jsonschema.Draft7Validator,
) -> None:
    """[gears] keys apply to both gears; a gear without its module anywhere is refused."""
    data = tomllib.loads(MINIMAL)
    del data["gears"]["module"]
    data["gears"]["pinion"]["module"] = "3 mm"
    assert _errors(validator, data)  # the wheel has no module
    with pytest.raises(ConfigError):
        case_from_dict(data)
    data["gears"]["wheel"]["module"] = "3 mm"
    assert _errors(validator, data) == []
    assert case_from_dict(data).gears is not None


def _walk(cls: Any, path: str) -> list[tuple[str, Any, Any]]:
    out = []
    for f in fields(cls):
        s = spec_of(f)
        if s is None:
            continue
        if s.kind == "section":
            out += _walk(s.section, f"{path}.{f.name}" if path else f.name)
        else:
            out.append((f"{path}.{f.name}" if path else f.name, f, s))
    return out


def _sub_schema(schema: dict[str, Any], path: str) -> dict[str, Any]:
    node = schema
    for part in path.split("."):
        node = node["properties"][part]
    return node


def test_every_key_is_in_the_schema_and_its_example_is_valid_for_both() -> None:
    """Walking the sections independently of the generator: every key is described, and
    its documented example passes the key's schema and the loader's parser."""
    from geardyn.io._spec import parse_value

    schema = case_json_schema()
    keys = _walk(Case, "")
    assert len(keys) > 80
    for path, _field, s in keys:
        node = _sub_schema(schema, path)
        assert node["description"].startswith(s.doc.rstrip(".")), path
        if not s.example:
            continue
        value = tomllib.loads(f"x = {s.example}")["x"]
        parse_value(path, s, value)  # the loader accepts it
        if s.kind != "mapping":
            jsonschema.validate(value, node, cls=jsonschema.Draft7Validator)


def test_quantities_accept_unit_strings_and_si_numbers() -> None:
    node = _sub_schema(case_json_schema(), "gears.pinion.module")
    jsonschema.validate("3.175 mm", node)
    jsonschema.validate(0.003175, node)  # SI number
    for bad in ("mm", "3", 3.0, True):  # no number; no unit (3 m is implausible); 3 m; a bool
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate(bad, node)
    speed = _sub_schema(case_json_schema(), "speed.speed")
    jsonschema.validate("1500 RPM", speed)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate("25 Hz", speed)


def test_cli_writes_the_schema(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from geardyn.cli import main

    out = tmp_path / "schemas"
    out.mkdir()
    assert main(["schema", "--out", str(out)]) == 0
    written = (out / "case.schema.json").read_text(encoding="utf-8")
    assert json.loads(written) == case_json_schema()
    assert main(["schema"]) == 0  # to standard output
    assert json.loads(capsys.readouterr().out) == case_json_schema()
    assert main(["schema", "--out", str(tmp_path / "no" / "x.json")]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "does not exist" in err
    assert not (tmp_path / "no").exists()
    # Review: `--out cases/` (README, user guide) names a directory even when it does not
    # exist yet: it is created and gets case.schema.json (it used to become a file "cases")
    assert main(["schema", "--out", str(tmp_path / "cases") + "/"]) == 0
    assert json.loads((tmp_path / "cases" / "case.schema.json").read_text()) == case_json_schema()
    assert main(["schema", "--out", str(tmp_path / "no" / "deeper") + "/"]) == 2
    assert not (tmp_path / "no").exists()


def test_schema_of_a_valid_case_loads() -> None:
    """The minimal case used above is itself valid for geardyn (so BAD isolates one fault)."""
    assert loads_case(MINIMAL).gears is not None
