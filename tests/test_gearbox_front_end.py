"""Gearbox case files, ``geardyn modes``, the gearbox report and their errors."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from geardyn.assembly import modes
from geardyn.cli import main
from geardyn.errors import ConfigError
from geardyn.io import build, load_case, loads_case
from geardyn.io._gearbox_build import build_gearbox

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

PAIR_BOX = """
[load]
torque = "100 N*m"
[speed]
speed = "3000 rpm"
range = ["2000 rpm", "24000 rpm"]  # holds the crossings ω_n/(l z1), l = 1, 2, 3
points = 12
[[bodies]]
name = "pinion"
teeth = 20
module = "3 mm"
face_width = "20 mm"
[[bodies]]
name = "wheel"
teeth = 40
module = "3 mm"
face_width = "20 mm"
[[meshes]]
name = "m"
driver = "pinion"
driven = "wheel"
model = "constant"
value = "400 N/um"
harmonics = ["1 um"]
"""


def test_two_body_case_is_the_pair() -> None:
    b = build_gearbox(loads_case(PAIR_BOX))
    gb = b.gearbox
    g1, g2 = gb.body("pinion").gear, gb.body("wheel").gear
    assert g1 is not None and g2 is not None
    I1, I2, r1, r2 = g1.polar_inertia, g2.polar_inertia, g1.base_radius, g2.base_radius
    M = I1 * I2 / (r1**2 * I2 + r2**2 * I1)  # seed eq. (9)
    assert modes(gb).frequencies[1] == pytest.approx(math.sqrt(4e8 / M), rel=1e-12, abs=0)
    assert gb.nominal_mesh_forces[0] == pytest.approx(100.0 / r1, rel=1e-12, abs=0)  # eq. (10)


def test_examples_build() -> None:
    two = build_gearbox(load_case(EXAMPLES / "two-stage.toml")).gearbox
    assert two.dof_count == 14 and [m.name for m in two.meshes] == ["mesh1", "mesh2"]
    assert two.input_body == "motor"
    pl = build_gearbox(load_case(EXAMPLES / "planetary.toml"))
    assert pl.layout is not None and pl.gearbox.dof_count == 3 * (4 + 3)


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("[[meshes]]\nname", "[[meshes]]\nnam"), "unknown key 'nam' in \\[meshes\\[0\\]\\]"),
        (('value = "400 N/um"', 'value = "-4 N/um"'), "meshes\\[0\\].value"),
        (('driver = "pinion"', 'driver = "pinon"'), "did you mean 'pinion'"),
        (
            (
                'module = "3 mm"\nface_width = "20 mm"\n[[bodies]]',
                'module = "3 mm"\nface_width = "20 mm"\n[[bodies]]\nname = "idle"\n'
                'inertia = "1 kg*m^2"\n[[bodies]]',
            ),
            "'idle' is connected to nothing",
        ),
        (
            (
                'name = "wheel"\nteeth = 40\nmodule = "3 mm"',
                'name = "wheel"\nteeth = 40\nmodule = "2 mm"',
            ),
            "same module",
        ),
        (("[load]", "[pair]\ncenter_distance = '90 mm'\n[load]"), "\\[pair\\] does not apply"),
    ],
)
def test_bad_gearbox_cases(edit: tuple[str, str], message: str) -> None:
    text = PAIR_BOX.replace(*edit, 1)
    assert text != PAIR_BOX
    with pytest.raises(ConfigError, match=message):
        build_gearbox(loads_case(text))


def test_a_shaft_stiffness_needs_its_per_radian() -> None:
    # pint takes the radian as dimensionless: "2e4 N*m" (the "/rad" forgotten) passed as a
    # torsional stiffness of 2e4 N·m/rad. It is refused now, naming the key.
    text = (EXAMPLES / "two-stage.toml").read_text(encoding="utf-8")
    bad = text.replace('stiffness = "2e4 N*m/rad"', 'stiffness = "2e4 N*m"', 1)
    assert bad != text
    with pytest.raises(ConfigError, match=r"shafts\[0\]\.stiffness.*not per angle") as err:
        loads_case(bad)
    assert str(err.value).count("e.g.") == 1  # the fix once, not the example twice
    torque = text.replace('torque = "60 N*m"', 'torque = "60 N*m/rad"', 1)
    assert torque != text
    with pytest.raises(ConfigError, match=r"load\.torque.*an angle in its unit"):
        loads_case(torque)


def test_planetary_case_errors() -> None:
    text = (EXAMPLES / "planetary.toml").read_text(encoding="utf-8")
    with pytest.raises(ConfigError, match="cannot assemble"):
        build_gearbox(loads_case(text.replace("planets = 4", "planets = 7")))
    with pytest.raises(ConfigError, match="planets.*planet_angles"):
        loads_case(text.replace("planets = 4", "planet_angles = ['0 deg']\nplanets = 4"))


def test_pair_commands_refuse_a_gearbox_case() -> None:
    with pytest.raises(ConfigError, match="describes a gearbox"):
        build(loads_case(PAIR_BOX))


def test_modes_command(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["modes", str(EXAMPLES / "planetary.toml"), "--out", str(tmp_path / "m")]) == 0
    text = capsys.readouterr().out
    assert "translational" in text and "planet" in text and "rotational" in text
    data = json.loads((tmp_path / "m" / "modes.json").read_text(encoding="utf-8"))
    assert len(data["frequencies_Hz"]) == 21 and data["types"][0] == "rigid"
    assert (tmp_path / "m" / "modes.png").stat().st_size > 1000
    assert "ring addendum h_a* = 0.91" in text  # the note of the build
    assert (
        main(
            [
                "modes",
                str(EXAMPLES / "planetary.toml"),
                "--count",
                "50",
                "--out",
                str(tmp_path / "n"),
            ]
        )
        == 0
    )
    assert "50 modes asked for, the gearbox has 21" in capsys.readouterr().out
    # a pair case is refused with one line and exit status 2
    assert main(["modes", "default"]) == 2
    assert "not a gearbox" in capsys.readouterr().err


@pytest.mark.slow
def test_gearbox_report(tmp_path: Path) -> None:
    path = tmp_path / "box.toml"
    path.write_text(PAIR_BOX, encoding="utf-8")
    assert main(["report", str(path), "--out", str(tmp_path / "r")]) == 0
    html = (tmp_path / "r" / "report.html").read_text(encoding="utf-8")
    assert "Interference diagram" in html and "Steady-state sweep" in html
    rows = (tmp_path / "r" / "gearbox-sweep.csv").read_text(encoding="utf-8").splitlines()
    assert len(rows) == 13 and "dynamic_factor[m]" in rows[0]
    summary = json.loads((tmp_path / "r" / "summary.json").read_text(encoding="utf-8"))
    crit = summary["critical_speeds"]
    # the pair's only elastic mode: order-l crossings at ω_n/(l z1)
    wn = 2 * math.pi * summary["natural_frequencies_Hz"][1]
    speeds = sorted(c["speed_rpm"] for c in crit)
    expect = sorted(wn / (k * 20) * 60 / (2 * math.pi) for k in (1, 2, 3))
    assert len(speeds) == 3  # (the range used to hold none: the comparison could not fail)
    np.testing.assert_allclose(speeds, expect, rtol=1e-9)


def test_json_schema_knows_the_gearbox_arrays() -> None:
    """The editor schema validates [[bodies]], [[meshes]]... entries like the loader: the
    examples pass, an unknown key in a [[meshes]] entry and a mesh model's key given for
    another model are flagged."""
    import tomllib

    import jsonschema

    from geardyn.io.json_schema import case_json_schema

    v = jsonschema.Draft7Validator(case_json_schema())
    for name in ("two-stage.toml", "planetary.toml"):
        data = tomllib.loads((EXAMPLES / name).read_text(encoding="utf-8"))
        assert list(v.iter_errors(data)) == [], name
    data = tomllib.loads(PAIR_BOX)
    data["meshes"][0]["nam"] = "x"
    assert any("nam" in e.message for e in v.iter_errors(data))
    data = tomllib.loads(PAIR_BOX)
    data["meshes"][0]["single_pair_stiffness"] = "250 N/um"  # applies to 'rectangular' only
    assert list(v.iter_errors(data))
    data = tomllib.loads((EXAMPLES / "two-stage.toml").read_text(encoding="utf-8"))
    data["shafts"][0]["stiffness"] = "2e4 N*m"  # a torque, not per angle (the loader agrees)
    assert list(v.iter_errors(data))


def test_mesh_error_names_its_entry_once() -> None:
    """A [[meshes]] error reads "meshes[0] ('m'): ...", the entry named once."""
    text = PAIR_BOX.replace('model = "constant"\nvalue = "400 N/um"', 'model = "rectangular"')
    text = text.replace(
        'model = "rectangular"', 'model = "rectangular"\nsingle_pair_stiffness = "200 N/um"'
    )
    no_geometry = text.replace(
        'module = "3 mm"\nface_width = "20 mm"\n',
        "inertia = '1e-3 kg*m^2'\nbase_radius = '30 mm'\n",
    )
    assert no_geometry.count("base_radius") == 2
    with pytest.raises(ConfigError) as err:
        build_gearbox(loads_case(no_geometry))
    assert str(err.value).startswith("meshes[0] ('m'): contact_ratio is missing")
    iso = no_geometry.replace('model = "rectangular"\nsingle_pair_stiffness = "200 N/um"', "")
    with pytest.raises(ConfigError) as err:
        build_gearbox(loads_case(iso))
    assert str(err.value).startswith("meshes[0] ('m'): model = 'iso-rectangular' needs")
