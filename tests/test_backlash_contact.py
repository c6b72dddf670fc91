"""The backlash sweep's in-contact orbits from the linear kernel (``solvers.fast._bsweep``).

In drive contact the backlash mesh is the linear mesh shifted by b (docs/theory.md § 4,
Appendix B), so the sweep takes those orbits from the linear kernel and certifies each with one
event-located period. The reference here is the same sweep kernel with the linear rows blanked
(NaN): every point is then solved by shooting and its recorded period (quadrature, extrema
refined on the backlash closed form), an independent path through different code. Agreement
is asked to 1e-11 of each field's scale: both paths are exact closed forms, and the shooting
tolerance (1e-11 of the state scale) bounds the difference of their fixed points.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from cases import COMMON, WN, Z1, K
from geardyn.models import BacklashMesh
from geardyn.solvers.fast import _backlash, _bsweep, engine

MODEL = BacklashMesh(**COMMON, backlash=2e-5)
SPEEDS = np.linspace(0.3, 1.6, 120) * WN / Z1
FIELDS = ("rms", "mean", "ptp", "x_max", "x_min", "f_max", "f_min", "mu", "x0", "v0", "loss")


def _run(speeds: np.ndarray, lin: np.ndarray, contact_start: bool = True) -> dict[str, Any]:
    a = engine.backlash_arrays(MODEL)
    n = speeds.size
    out = np.empty((n, _backlash.N_OUT_B))
    cross = np.empty((n, _backlash.MAX_CROSS))
    codes = np.empty(n, np.int64)
    x, v = MODEL._x0(float(MODEL.transmission_error(0.0))), 0.0
    _bsweep.backlash_sweep(
        a["M"], a["c"], a["F"], a["b"], np.ascontiguousarray(speeds * Z1), *(np.array(a[k], float)
        for k in ("K", "psi0", "dpsi")), a["e0"], *(np.array(a[k], float) for k in ("amp", "nu",
        "ph")), x, v, 3000, 1e-11,
        np.ascontiguousarray(lin), contact_start, out, cross, codes,
    )  # fmt: skip
    return {"out": out, "codes": codes}


def _linear_rows(speeds: np.ndarray) -> np.ndarray:
    a = engine.backlash_arrays(MODEL)
    return engine.linear_batch(engine.contact_arrays(a), speeds * Z1)


@pytest.mark.parametrize("direction", ["up", "down"])
def test_in_contact_orbits_equal_the_shooting_ones(direction: str) -> None:
    s = SPEEDS if direction == "up" else SPEEDS[::-1]
    lin = _linear_rows(s)
    fast = _run(s, lin)
    ref = _run(s, np.full_like(lin, np.nan))
    # the certified points say so; shooting finds the same stable period-1 orbit there
    took = fast["codes"] == _bsweep.IN_CONTACT
    np.testing.assert_array_equal(fast["codes"][~took], ref["codes"][~took])
    assert np.all(ref["codes"][took] == 0)
    o, r = fast["out"], ref["out"]
    for col, name in enumerate(FIELDS):
        scale = np.max(np.abs(r[:, col])) or 1.0
        assert np.max(np.abs(o[:, col] - r[:, col])) <= 1e-11 * scale, name
    np.testing.assert_array_equal(o[:, 14], r[:, 14])  # crossings per period
    # the shortcut was taken (one period propagated) at in-contact points only, and at most of
    # them; without linear rows every point needs shooting plus its recorded period
    np.testing.assert_array_equal(took, o[:, 12] == 1)
    assert np.all(r[:, 12] >= 2)
    assert np.all(r[took, 14] == 0)
    in_contact = r[:, 14] == 0
    assert took.sum() >= 0.8 * in_contact.sum() > 0
    assert 0 < (~in_contact).sum()  # the grid also crosses contact loss


def test_a_wrong_linear_row_is_refused_not_used() -> None:
    """A linear row whose fixed point is off by 1e-6 of the state scale fails the closing
    test of the certifying period; the point is then solved by shooting."""
    lin = _linear_rows(SPEEDS)
    bad = lin.copy()
    bad[:, 8] += 1e-6 * (MODEL.backlash + MODEL.mesh_force / (2 * K.single_pair_stiffness))
    fast = _run(SPEEDS, bad)
    ref = _run(SPEEDS, np.full_like(lin, np.nan))
    assert np.all(fast["out"][:, 12] >= 2)
    np.testing.assert_allclose(fast["out"][:, 0], ref["out"][:, 0], rtol=1e-12)


def test_the_first_point_waits_for_a_given_start() -> None:
    """With a start the user gave (contact_start False) the first point is shot from it."""
    lin = _linear_rows(SPEEDS[:3])
    given = _run(SPEEDS[:3], lin, contact_start=False)
    assert given["out"][0, 12] >= 2
    assert given["out"][1, 12] == 1


def test_a_model_started_with_a_velocity_is_shot_from_it() -> None:
    """The model's own start (initial_velocity) is a given start too: the sweep must agree
    with the same start passed as initial_state (the shortcut only replaces the default start
    at rest in drive contact)."""
    from geardyn.sweep import sweep

    moving = BacklashMesh(**COMMON, backlash=2e-5, initial_velocity=0.5)
    x0 = moving._x0(float(moving.transmission_error(0.0)))
    s = [0.75 * WN / Z1]  # two orbits coexist here: the start picks one
    a = sweep(moving, s)
    b = sweep(MODEL, s, initial_state=(x0, 0.5))
    np.testing.assert_array_equal(a.rms, b.rms)
    np.testing.assert_array_equal(a.contact_loss_fraction, b.contact_loss_fraction)
    assert a.contact_loss_fraction[0] > 0  # the start leads onto the contact-loss orbit


def test_a_certified_point_reports_how_it_was_obtained() -> None:
    from geardyn.solvers.fast import status as st
    from geardyn.sweep import sweep

    res = sweep(MODEL, SPEEDS[:4])
    assert np.all(res.status == st.BACKLASH_IN_CONTACT)  # low speed: in contact all period
    assert np.all(res.settled)
    assert "drive contact all period" in res.message[0]
    assert "shooting" not in res.message[0]


def test_a_study_reuses_the_linear_rows_only_inside_its_context(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """engine.reusing_linear_rows: a repeated linear kernel call with the same inputs returns
    the first call's outputs inside the context, and is computed again outside it."""
    from geardyn.solvers.fast import _linear

    calls = []
    kernel = _linear.linear_batch
    monkeypatch.setattr(_linear, "linear_batch", lambda *a: calls.append(1) or kernel(*a))
    first = _linear_rows(SPEEDS)
    again = _linear_rows(SPEEDS)
    assert len(calls) == 2  # outside: always computed (a benchmark repeats calls)
    with engine.reusing_linear_rows():
        a = _linear_rows(SPEEDS)
        b = _linear_rows(SPEEDS)
        other = _linear_rows(SPEEDS[::-1])  # other inputs: computed
        b[:] = 0.0  # a copy: the kept outputs are not the caller's array
        c = _linear_rows(SPEEDS)
    assert len(calls) == 4
    for x in (a, c):
        np.testing.assert_array_equal(x, first)
    np.testing.assert_array_equal(again, first)
    np.testing.assert_array_equal(other, first[::-1])


def test_the_cli_study_sweeps_the_contact_model_as_a_direct_sweep() -> None:
    """The default case sweeps its linear level, then the contact-loss model on the same
    speeds, reusing the linear rows: the contact-loss results are those of a direct sweep."""
    from geardyn.cli.commands import _load
    from geardyn.study.sweeping import contact_loss_model, sweep_case, sweep_speeds
    from geardyn.sweep import sweep

    built = _load("default")
    study = sweep_case(built)
    model, _ = contact_loss_model(built)
    direct = sweep(model, sweep_speeds(built))
    assert study.contact
    for name in ("rms", "peak_to_peak", "max_mesh_force", "status", "contact_loss_fraction"):
        np.testing.assert_array_equal(getattr(study.contact[0], name), getattr(direct, name))
