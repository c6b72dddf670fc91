"""Speed sweeps (issue 5): references, hysteresis, markers, K_v overlay, stability, executors."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from cases import COMMON, PAIR, WN, Z1, K
from geardyn import InputError, UnsupportedModelError, solve
from geardyn.excitation import MeshHarmonics
from geardyn.geometry import Gear, GearPair
from geardyn.iso6336 import dynamic_factor, unit_load
from geardyn.models import BacklashMesh, ConstantCoefficientMesh, KuboMesh, TorsionalModel
from geardyn.solvers.fast import steady_state
from geardyn.sweep import (
    Normal,
    Uniform,
    iso_overlay,
    monte_carlo,
    resonance_markers,
    stability_chart,
    sweep,
)
from geardyn.sweep import core as sweep_core

SPEEDS = np.linspace(0.2, 1.6, 120) * WN / Z1


def test_fast_sweep_equals_pointwise_steady_state_and_orders() -> None:
    m = KuboMesh(**COMMON)
    up = sweep(m, SPEEDS[::-1])  # given in any order: sorted by direction
    assert np.all(np.diff(up.speeds) > 0)
    ss = steady_state(m, up.speeds)
    assert np.array_equal(up.rms, ss.rms)
    down = sweep(m, SPEEDS, direction="down")
    assert np.all(np.diff(down.speeds) < 0)
    assert np.array_equal(down.sorted().rms, up.rms)  # linear: no branch dependence
    assert up.solver == "fast" and up.settled.all()
    rows = up.as_rows()
    assert rows[0]["speed"] == up.speeds[0] and "rms" in rows[0]


@pytest.mark.slow
def test_numerical_sweep_detects_the_steady_state() -> None:
    # The numerical sweep integrates period by period and detects the steady state; it must
    # agree with the fast engine (exact fixed point) to its settle tolerance.
    m = KuboMesh(**COMMON)
    speeds = SPEEDS[[10, 60, 110]]
    rn = sweep(m, speeds, solver="numerical", tol=1e-10, samples=2048)
    rf = sweep(m, speeds)
    assert rn.settled.all()
    assert np.all(rn.periods > 5)
    # sampled (trapezoid, 2048 per period) vs exact RMS: ~1e-6
    assert rn.rms == pytest.approx(rf.rms, rel=1e-5, abs=0)


def test_resonance_markers_and_the_simulated_peak() -> None:
    # Ω_k = ω_n/(k z1) with ω_n = √(K̄/M) (docs/theory.md § 4-5) and the band from K_min, K_max.
    m = ConstantCoefficientMesh(
        **{**COMMON, "stiffness": K.mean, "transmission_error": MeshHarmonics(amplitudes=[2e-6])}
    )
    mk = resonance_markers(m, 3)
    assert mk.speeds[0] == pytest.approx(WN / Z1, rel=1e-14, abs=0)
    assert mk.speeds[2] == pytest.approx(WN / (3 * Z1), rel=1e-14, abs=0)
    mk_rect = resonance_markers(KuboMesh(**COMMON), 1)
    assert mk_rect.band_low[0] == pytest.approx(math.sqrt(K.minimum / PAIR.equivalent_mass) / Z1)
    assert mk_rect.band_high[0] == pytest.approx(math.sqrt(K.maximum / PAIR.equivalent_mass) / Z1)
    # the simulated DTE of the constant-stiffness model peaks at r = √(1 − 2ζ²) of the marker
    # (Rao, eq. 3.31): within the grid spacing of a fine sweep
    s = np.linspace(0.9, 1.1, 2001) * mk.speeds[0]
    r = sweep(m, s)
    peak = r.speeds[int(np.argmax(r.rms))]
    assert peak == pytest.approx(mk.speeds[0] * math.sqrt(1 - 2 * 0.05**2), abs=s[1] - s[0])


def test_iso_kv_overlay_matches_iso6336() -> None:
    g = dict(module=0.003, face_width=0.03)
    pair = GearPair(pinion=Gear(teeth=20, **g), wheel=Gear(teeth=60, **g))
    speeds = np.linspace(200.0, 4000.0, 9)
    deviations = dict(
        effective_base_pitch_deviation=8e-6, effective_profile_form_deviation=7e-6, tip_relief=2e-6
    )
    ov = iso_overlay(pair, speeds, pinion_torque=200.0, **deviations)
    w = unit_load(pair, 200.0)
    for i, sp in enumerate(speeds):
        ref = dynamic_factor(
            pair,
            pinion_speed=float(sp),
            unit_load=w,
            effective_base_pitch_deviation=8e-6,
            effective_profile_form_deviation=7e-6,
            tip_relief=2e-6,
        )
        assert ov.dynamic_factor[i] == pytest.approx(ref.dynamic_factor, rel=1e-14, abs=0)
        assert ov.ranges[i] == ref.resonance_range
        assert ov.resonance_ratio[i] == ref.resonance_ratio  # the same arithmetic, N = Ω1/Ω_E1
    assert set(ov.ranges) >= {"subcritical", "supercritical"}
    assert ov.range_edges["main resonance"] == pytest.approx(1.15 * ov.resonance_speed)
    for bad in ([100.0, 0.0], [100.0, -5.0], [100.0, math.nan]):
        with pytest.raises(InputError, match="speeds"):
            iso_overlay(pair, bad, pinion_torque=200.0, **deviations)


def test_backlash_up_and_down_sweeps_show_hysteresis() -> None:
    # Softening nonlinearity: near resonance the down sweep stays on the large branch while the
    # up sweep jumps later/earlier; away from resonance both agree exactly. Each branch point is
    # a periodic orbit (verified with the numerical solver from its state).
    m = BacklashMesh(
        **{**COMMON, "transmission_error": MeshHarmonics(amplitudes=[2e-6])}, backlash=2e-5
    )
    s = np.linspace(0.3, 1.6, 200) * WN / Z1
    up = sweep(m, s)
    down = sweep(m, s, direction="down").sorted()
    rel = np.abs(up.rms - down.rms) / up.rms
    assert np.sum(rel > 1e-3) > 5  # a hysteresis region exists
    assert np.max(rel[:10]) < 1e-9 and np.max(rel[-20:]) < 1e-9  # unique far from it
    i = int(np.argmax(rel))
    assert up.contact_loss_fraction[i] != down.contact_loss_fraction[i]
    for res in (up, down):
        sp = float(res.speeds[i])
        T = 2 * math.pi / (Z1 * sp)
        r = solve(m, [0.0, T], speed=sp, rtol=1e-12, initial_state=[res.x0[i], res.v0[i]])
        assert r.displacement[-1] == pytest.approx(res.x0[i], rel=1e-8, abs=0)


def test_stability_chart_tongues_and_brute_force_growth() -> None:
    # Damped Mathieu equation x'' + 2ζx' + (1 + a cos ψ)x = 0, ψ = r t: the first tongue opens
    # at r = 2 (Nayfeh & Mook, Nonlinear Oscillations, § 5.2); between tongues it is stable.
    ch = stability_chart([1.3, 2.0], [0.3], damping_ratio=0.01, kind="sinusoidal")
    assert ch.unstable.tolist() == [[False, True]]
    # Floquet vs brute force: integrate the same Hill equation over 40 periods (solve_ivp).
    from scipy.integrate import solve_ivp

    a, r, z = 0.3, 2.0, 0.01
    mu = stability_chart([r], [a], damping_ratio=z, kind="sinusoidal").multiplier[0, 0]

    def f(t: float, y: np.ndarray) -> list[float]:
        return [y[1], -2 * z * y[1] - (1 + a * math.cos(r * t)) * y[0]]

    T = 2 * math.pi / r
    sol = solve_ivp(f, (0, 40 * T), [1.0, 0.0], rtol=1e-12, atol=1e-14, t_eval=[20 * T, 40 * T])
    amp = np.hypot(sol.y[0], sol.y[1])
    assert math.log(amp[1] / amp[0]) / 20 == pytest.approx(math.log(mu), rel=2e-3, abs=0)


def test_sweep_points_are_flagged_unstable() -> None:
    m = KuboMesh(**{**COMMON, "damping_ratio": 0.02})
    r = sweep(m, SPEEDS)
    assert r.unstable.any() and not r.unstable.all()
    i = int(np.flatnonzero(r.unstable)[0])
    assert "UNSTABLE" in r.message[i]


def test_monte_carlo() -> None:
    m = KuboMesh(**COMMON)
    s = SPEEDS[::10]
    mc = monte_carlo(
        m,
        s,
        {"te_scale": Normal(mean=1.0, std=0.1), "stiffness_scale": Uniform(low=0.95, high=1.05)},
        samples=50,
        seed=3,
    )
    assert mc.rms.shape == (50, s.size)
    again = monte_carlo(
        m,
        s,
        {"te_scale": Normal(mean=1.0, std=0.1), "stiffness_scale": Uniform(low=0.95, high=1.05)},
        samples=50,
        seed=3,
    )
    assert np.array_equal(mc.rms, again.rms)  # reproducible with a seed
    # zero spread reproduces the nominal sweep exactly
    nominal = monte_carlo(m, s, {"te_scale": Normal(mean=1.0, std=0.0)}, samples=3)
    assert np.allclose(nominal.rms, sweep(m, s).rms[None, :], rtol=1e-14, atol=0)
    p = mc.percentile("rms", [5, 95])
    assert np.all(p[0] <= p[1])
    with pytest.raises(InputError, match="negative spread|std must be >= 0"):
        Normal(mean=1.0, std=-0.1)
    with pytest.raises(InputError, match="negative spread"):
        Uniform(low=1.0, high=0.5)
    with pytest.raises(InputError, match="unknown tolerance parameter"):
        monte_carlo(m, s, {"te_scal": Normal(mean=1.0, std=0.1)})


@pytest.mark.slow
def test_executors_give_identical_results() -> None:
    from dask.distributed import Client, LocalCluster

    m = KuboMesh(**COMMON)
    bm = BacklashMesh(
        **{**COMMON, "transmission_error": MeshHarmonics(amplitudes=[2e-6])}, backlash=2e-5
    )
    ref = sweep(m, SPEEDS, chunk_size=16)
    refb = sweep(bm, SPEEDS, chunk_size=16)
    proc = sweep(m, SPEEDS, chunk_size=16, executor="processes", workers=2)
    assert np.array_equal(proc.rms, ref.rms) and proc.message == ref.message
    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        Client(cluster) as client,
    ):
        dk = sweep(m, SPEEDS, chunk_size=16, executor=client)
        dkb = sweep(bm, SPEEDS, chunk_size=16, executor=client)
    assert np.array_equal(dk.rms, ref.rms)
    assert np.array_equal(dkb.rms, refb.rms) and np.array_equal(dkb.x0, refb.x0)
    assert dk.executor.startswith("dask client")


def test_interrupted_sweep_resumes_from_its_checkpoint(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    m = BacklashMesh(
        **{**COMMON, "transmission_error": MeshHarmonics(amplitudes=[2e-6])}, backlash=2e-5
    )
    full = sweep(m, SPEEDS, chunk_size=10)
    calls = {"n": 0}
    real = sweep_core._chunk_task

    def counting(task):  # type: ignore[no-untyped-def]
        calls["n"] += 1
        return real(task)

    monkeypatch.setattr(sweep_core, "_chunk_task", counting)

    def stop_after_three(done: int, total: int) -> None:
        if done == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sweep(m, SPEEDS, chunk_size=10, checkpoint=str(tmp_path), progress=stop_after_three)
    assert calls["n"] == 3
    assert not list(tmp_path.glob("*.part"))  # nothing half-written
    calls["n"] = 0
    resumed = sweep(m, SPEEDS, chunk_size=10, checkpoint=str(tmp_path))
    assert calls["n"] == 12 - 3  # finished chunks not recomputed
    assert np.array_equal(resumed.rms, full.rms) and resumed.message == full.message
    # another sweep may not reuse this checkpoint
    with pytest.raises(InputError, match="belongs to a different sweep"):
        sweep(m, SPEEDS[:50], chunk_size=10, checkpoint=str(tmp_path))


def test_failed_points_are_reported_and_the_rest_completes() -> None:
    # Undamped inside the parametric tongue the numerical settle sees the response grow; the
    # sweep reports that point as failed with the reason and finishes the others.
    m = KuboMesh(**{**COMMON, "damping_ratio": 0.0, "transmission_error": None})
    speeds = np.array([0.5, 1.0]) * WN / Z1
    r = sweep(m, speeds, solver="numerical", max_periods=30)
    assert r.message[1].startswith("failed") and "grows without bound" in r.message[1]
    assert math.isnan(r.rms[1]) and not r.settled[1]
    assert not r.message[0].startswith("failed")


@pytest.mark.parametrize(
    ("speeds", "fragment"),
    [
        ([], "at least 1"),
        ([100.0, -5.0], "speeds must be > 0"),
        ([0.0, 100.0], "speeds must be > 0"),
        ([100.0, math.nan], "finite"),
    ],
)
def test_bad_grids(speeds: list[float], fragment: str) -> None:
    with pytest.raises(InputError, match=fragment):
        sweep(KuboMesh(**COMMON), speeds)


def test_other_bad_input() -> None:
    with pytest.raises(InputError, match="backlash must be > 0"):
        BacklashMesh(**COMMON, backlash=0.0)
    with pytest.raises(InputError, match="direction must be one of"):
        sweep(KuboMesh(**COMMON), SPEEDS, direction="sideways")  # type: ignore[arg-type]
    with pytest.raises(InputError, match="executor must be"):
        sweep(KuboMesh(**COMMON), SPEEDS, executor="threads")
    with pytest.raises(UnsupportedModelError, match="one-DOF"):
        sweep(TorsionalModel(pair=PAIR, stiffness=K, teeth_pinion=Z1), SPEEDS)
    with pytest.raises(InputError, match="unknown sweep option"):
        sweep(KuboMesh(**COMMON), SPEEDS, rtol=1e-9)


@pytest.mark.slow  # waits for the 10 s connection timeout
def test_unreachable_dask_scheduler() -> None:
    with pytest.raises(InputError, match="cannot be reached"):
        sweep(KuboMesh(**COMMON), SPEEDS, executor="tcp://127.0.0.1:9")
