"""The fast engine at its limit (issue 10) and the engine bugs of issue 14 (1, 2, 3, 8).

References, each independent of the code under test:

* the linear steady state by matrix exponentials of the augmented system (scipy.linalg.expm,
  tests/expm_reference.py), against the closed-form metrics of the kernel;
* harmonic balance (a separate method, kept for the time history) and tight numerical
  integration for the Gauss-collocation engine of smooth stiffnesses;
* the monodromy by solve_ivp (rtol 1e-13) for the collocation monodromy of a Mathieu chart;
* scipy.special.mathieu_a / mathieu_b (the characteristic values bounding the stable regions of
  the Mathieu equation) for the undamped stability chart;
* the exact trace of an undamped two-segment Hill equation (Hill's criterion |tr P| > 2) for the
  stability rule of the sweeps;
* dense integration with the numerical solver (segmented DOP853 with located contact events)
  for the backlash extrema.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import expm_reference
from cases import COMMON, SMALL_CASE, WN, Z1, K, run_python
from geardyn import solve
from geardyn.excitation import MeshHarmonics
from geardyn.models import BacklashMesh, KuboMesh
from geardyn.solvers.fast import status as st
from geardyn.solvers.fast import steady_state
from geardyn.stiffness import FourierStiffness, RectangularStiffness
from geardyn.sweep import max_multiplier, stability_chart, sweep

# ---------------------------------------------------------------- linear closed forms ---


@pytest.mark.parametrize("zeta", [0.05, 0.0, 1.0, 3.0])
def test_linear_metrics_match_the_matrix_exponential_reference(zeta: float) -> None:
    # Issue 10: metrics in closed form, results unchanged. RMS, mean, peak-to-peak and the
    # mesh-force extrema of the kernel vs expm of the augmented system (exact to ~1e-14; the
    # tolerances leave 100× for round-off). ζ = 0 takes the quadrature fallback near the
    # undamped resonances of a segment, ζ = 1 and 3 the heavily damped closed forms; the
    # speeds include one inside a parametric tongue (1.02, unstable for ζ = 0). abs=0: lengths
    # here are ~1e-9..1e-5 m, below pytest.approx's default abs=1e-12 would make rel idle.
    m = KuboMesh(**{**COMMON, "damping_ratio": zeta})
    speeds = np.array([0.17, 0.395, 1.02, 1.5] if zeta < 2 else [0.395, 1.5]) * WN / Z1
    ss = steady_state(m, speeds)
    F = m.mesh_force
    for i, sp in enumerate(speeds):
        r = expm_reference.of_model(m, float(sp))
        assert ss.rms[i] == pytest.approx(r.rms, rel=1e-11, abs=0)
        assert ss.mean[i] == pytest.approx(r.mean, rel=1e-12, abs=0)
        assert ss.peak_to_peak[i] == pytest.approx(r.x_max - r.x_min, rel=1e-11, abs=0)
        assert ss.max_mesh_force[i] == pytest.approx(r.f_max, abs=1e-11 * F)
        assert ss.min_mesh_force[i] == pytest.approx(r.f_min, abs=1e-11 * F)
        assert ss.x0[i] == pytest.approx(r.x0, rel=1e-11, abs=0)


def test_linear_extrema_on_a_dense_speed_grid() -> None:
    # Found by the in-contact backlash cross-check (tests/test_backlash_contact.py) and a
    # review: a maximum inside one sampling step together with a minimum (a slow swing with
    # a faster small ripple on it) gives no discrete local maximum of the samples, and a
    # bracket with f' of one sign at both ends was given up. F_max was up to 4.3e-4 F low in
    # 1.3662-1.3715 ω_n/z1, ptp 3e-6 low at 0.7658 (the pair in a segment's last step). Now
    # every step that the bound admits is scanned. The grid holds those speeds and a dense
    # band through them. Reference: expm of the augmented system (Brent-refined extrema);
    # abs 1e-11 F as in the test above.
    m = KuboMesh(**COMMON)
    grid = (
        np.concatenate(
            [
                np.linspace(0.3, 1.6, 27),
                np.linspace(1.362, 1.372, 21),
                [0.765833, 1.36667, 1.3705882352941179],
            ]
        )
        * WN
        / Z1
    )
    ss = steady_state(m, grid)
    F = m.mesh_force
    for i, sp in enumerate(grid):
        r = expm_reference.of_model(m, float(sp))
        assert ss.max_mesh_force[i] == pytest.approx(r.f_max, abs=1e-11 * F), sp
        assert ss.min_mesh_force[i] == pytest.approx(r.f_min, abs=1e-11 * F), sp
        assert ss.peak_to_peak[i] == pytest.approx(r.x_max - r.x_min, rel=1e-11, abs=0), sp


@pytest.mark.parametrize(
    ("zeta", "ratio"), [(0.05, 20.0), (0.05, 40.0), (3.0, 4.0), (40.0, 0.21), (40.0, 4.0)]
)
def test_linear_rms_when_the_response_is_small_beside_the_static_steps(
    zeta: float, ratio: float
) -> None:
    # Review of issue 10: far above resonance (ω_mesh = 20-40 ω_n) or heavily damped, ξ hardly
    # follows the static steps F/K_j, and the closed-form ∫(ξ − x̄)² of a segment is a sum of
    # parts ~(F/K_j − x̄)²T that cancel to ~rms²T: the RMS lost up to 2e-8 (ζ = 40) and 6e-9
    # (ζ = 0.05 at 40 ω_n). Reference: expm of the augmented system, converged to 3e-13
    # (4 vs 16 Gauss nodes per radian); the tolerance leaves 30× for that.
    m = KuboMesh(**{**COMMON, "damping_ratio": zeta})
    sp = ratio * WN / Z1
    r = expm_reference.of_model(m, sp)
    ss = steady_state(m, [sp])
    assert ss.rms[0] == pytest.approx(r.rms, rel=1e-11, abs=0)
    assert ss.mean[0] == pytest.approx(r.mean, rel=1e-12, abs=0)


@pytest.mark.parametrize("ratio", [0.03, 0.051])
def test_undamped_extrema_at_low_speed_among_many_near_equal_peaks(ratio: float) -> None:
    # Review of issue 10: undamped and far below resonance, each segment rings through ~20
    # free periods with peaks of nearly equal height; the global extremum must be found
    # among all of them (the expm reference refined only 6 places and missed it by up to
    # 1e-3 N/N). Reference: expm, every local maximum of its nodes near the best refined by
    # Brent on the exact solution (checked against 5,000 samples per segment, each of the
    # best 60 refined); exact to round-off of ~1e-13 F, tolerance 1e-11 F.
    m = KuboMesh(**{**COMMON, "damping_ratio": 0.0})
    sp = ratio * WN / Z1
    r = expm_reference.of_model(m, sp)
    ss = steady_state(m, [sp])
    F = m.mesh_force
    assert ss.max_mesh_force[0] == pytest.approx(r.f_max, rel=0, abs=1e-11 * F)
    assert ss.min_mesh_force[0] == pytest.approx(r.f_min, rel=0, abs=1e-11 * F)
    assert ss.peak_to_peak[0] == pytest.approx(r.x_max - r.x_min, rel=1e-11, abs=0)


def test_sweep_is_one_kernel_call_with_status_codes(monkeypatch: pytest.MonkeyPatch) -> None:
    # Issue 10: one kernel call per sweep, status codes instead of per-point strings (the
    # sentences are derived on demand and are the same as before for these codes).
    from geardyn.solvers.fast import _linear

    calls = []
    real = _linear.linear_batch

    def spy(*a: object) -> None:
        calls.append(1)
        real(*a)

    monkeypatch.setattr(_linear, "linear_batch", spy)
    m = KuboMesh(**{**COMMON, "damping_ratio": 0.02})
    r = sweep(m, np.linspace(0.3, 1.6, 150) * WN / Z1)
    assert len(calls) == 1
    assert r.status.dtype == np.int64
    assert set(np.unique(r.status).tolist()) == {st.OK, st.UNSTABLE}
    i = int(np.flatnonzero(r.unstable)[0])
    assert "UNSTABLE" in r.message[i] and r.message[0] == "periodic steady state (exact period map)"
    s2 = sweep(m, r.speeds, direction="down").sorted()
    assert np.array_equal(s2.status, r.status) and s2.message == r.message


def test_threaded_kernel_equals_the_serial_one(monkeypatch: pytest.MonkeyPatch) -> None:
    # Large batches run as blocks of the same compiled kernel on several threads: the same
    # numbers, bit for bit; also with fewer points than blocks, and with blocks of unequal size.
    from geardyn.solvers.fast import _linear, engine
    from geardyn.solvers.fast.prepare import prepare

    a = prepare(KuboMesh(**COMMON))
    kernel = _linear.linear_batch
    for n in (64, 5, 67):
        rates = np.linspace(0.2, 2.0, n) * WN
        serial = engine.linear_batch(a, rates)
        calls: list[int] = []

        def spy(*args: object, calls: list[int] = calls) -> None:
            calls.append(np.size(args[12]))  # the block's rates
            kernel(*args)

        with monkeypatch.context() as mp:
            mp.setattr(engine, "PARALLEL_POINTS", 1)
            mp.setattr(engine, "threads", lambda: 2)
            mp.setattr(_linear, "linear_batch", spy)
            assert np.array_equal(engine.linear_batch(a, rates), serial, equal_nan=True)
        assert len(calls) == min(n, 8) and sum(calls) == n  # 4 blocks per thread, all points


# ------------------------------------------------------------------- smooth stiffness ---


def test_smooth_stiffness_collocation_matches_harmonic_balance_and_integration() -> None:
    # Issue 10 item 2: the steady state of a 30-term Fourier stiffness by Gauss collocation
    # vs harmonic balance (another method: Galerkin on the harmonics, converged to 1e-12) and
    # its extrema vs the harmonic-balance series synthesised on 2^20 points per period.
    from geardyn.solvers.fast import harmonic_balance as hb

    kf = FourierStiffness.from_coefficients(K.fourier_coefficients(30))
    m = KuboMesh(**{**COMMON, "stiffness": kf})
    speeds = np.array([0.4, 0.95, 1.3]) * WN / Z1
    ss = steady_state(m, speeds)
    assert "collocation" in ss.note and np.all(ss.status == st.OK)
    for i, sp in enumerate(speeds):
        r = hb.solve_point(m, float(sp))
        assert ss.rms[i] == pytest.approx(r["rms"], rel=1e-10, abs=0)
        assert ss.mean[i] == pytest.approx(r["mean"], rel=1e-12, abs=0)
        X, N = r["coefficients"], (r["coefficients"].size - 1) // 2
        G = 2**20
        spec = np.zeros(G, complex)
        n = np.arange(-N, N + 1)
        spec[n % G] = X
        x = np.real(np.fft.ifft(spec) * G)
        spec[n % G] = -((n * Z1 * sp) ** 2) * X
        f = m.mesh_force - m.mass * np.real(np.fft.ifft(spec) * G)
        # the dense grid itself is exact to ~(2π/G)² f'' ≈ 1e-10 relative
        assert ss.peak_to_peak[i] == pytest.approx(np.ptp(x), rel=1e-9, abs=0)
        assert ss.max_mesh_force[i] == pytest.approx(f.max(), rel=1e-9, abs=0)
        assert ss.min_mesh_force[i] == pytest.approx(f.min(), rel=1e-9, abs=0)


def test_collocation_monodromy_matches_direct_integration() -> None:
    # Issue 14 bug 3 / issue 10 item 2: the chart of a smooth wave has no slicing error
    # (the old 128-slice product was off by ~1e-4 in max|μ|). Reference: the monodromy of
    # ξ'' + 2ζξ' + (1 + a cos rt)ξ = 0 from solve_ivp (DOP853, rtol 1e-13) of two unit states.
    from scipy.integrate import solve_ivp

    a, r, z = 0.4, 1.7, 0.03
    mu = stability_chart([r], [a], damping_ratio=z, kind="sinusoidal").multiplier[0, 0]

    def f(t: float, y: np.ndarray) -> list[float]:
        return [y[1], -2 * z * y[1] - (1 + a * math.cos(r * t)) * y[0]]

    T = 2 * math.pi / r
    cols = [
        solve_ivp(f, (0, T), y0, method="DOP853", rtol=1e-13, atol=1e-15).y[:, -1]
        for y0 in ([1.0, 0.0], [0.0, 1.0])
    ]
    ref = np.max(np.abs(np.linalg.eigvals(np.column_stack(cols))))
    assert mu == pytest.approx(ref, rel=1e-10, abs=0)


# ---------------------------------------------------------------- one stability rule ---


def test_undamped_mathieu_chart_flags_only_unstable_points() -> None:
    # Issue 14 bug 1: with ζ = 0, max|μ| in the stable bands is 1 ± ~1e-15; the chart must
    # not flag them. ξ'' + (1 + a cos ψ)ξ = 0, ψ = r t, is Mathieu's y'' + (α − 2q cos 2τ)y = 0
    # with τ = rt/2, α = 4/r², q = −2a/r²; it is stable for α between a_m(|q|) and b_{m+1}(|q|)
    # (scipy.special.mathieu_a, mathieu_b), unstable between b_m and a_m.
    from scipy.special import mathieu_a, mathieu_b

    amp = 0.3
    r = np.linspace(0.8, 3.5, 200)
    ch = stability_chart(r, [amp], damping_ratio=0.0, kind="sinusoidal")
    alpha, q = 4.0 / r**2, 2.0 * amp / r**2
    expected, margin = [], []
    for al, qq in zip(alpha, q, strict=True):
        edges = [mathieu_a(0, qq)]
        for k in range(1, 8):
            edges += [mathieu_b(k, qq), mathieu_a(k, qq)]
        # unstable below a_0 and inside (b_k, a_k)
        inside = al < edges[0] or any(edges[2 * k - 1] < al < edges[2 * k] for k in range(1, 8))
        expected.append(inside)
        margin.append(min(abs(al - e) for e in edges))
    expected_a, ok = np.array(expected), np.array(margin) > 1e-6  # skip the edges themselves
    assert np.sum(~expected_a & ok) > 100  # most points are stable
    assert np.array_equal(ch.unstable[0][ok], expected_a[ok])
    # the rectangular wave of the same chart, undamped: flagged exactly where |tr P| > 2 (the
    # trace is computed from the chart's own stiffness values, see _hill_trace)
    rect = stability_chart(r, [amp], damping_ratio=0.0, kind="rectangular", contact_ratio=1.6)
    assert np.all(rect.tolerance > 0) and np.all(rect.tolerance < 1e-10)
    # the wave of the stability_chart docstring: K = 1 + a(1 − f) over 2πf, 1 − af over
    # 2π(1 − f), f = ε_α − 1, M = 1 and ω_mesh = r: the segments last 2πf/r and 2π(1 − f)/r
    f = 0.6
    tr = np.array(
        [
            _hill_trace(1 + amp * (1 - f), 1 - amp * f, 2 * math.pi * f / x,
                        2 * math.pi * (1 - f) / x, 1.0)
            for x in r
        ]
    )  # fmt: skip
    sharp = np.abs(np.abs(tr) - 2.0) > 1e-9
    assert (np.abs(tr) > 2.0).any() and (np.abs(tr) < 2.0).any()
    assert np.array_equal(rect.unstable[0][sharp], (np.abs(tr) > 2.0)[sharp])


def _hill_trace(k1: float, k2: float, t1: float, t2: float, M: float) -> float:
    """tr P of the undamped two-segment Hill equation: 2 c1 c2 − (w1/w2 + w2/w1) s1 s2."""
    w1, w2 = math.sqrt(k1 / M), math.sqrt(k2 / M)
    c1, s1, c2, s2 = math.cos(w1 * t1), math.sin(w1 * t1), math.cos(w2 * t2), math.sin(w2 * t2)
    return 2 * c1 * c2 - (w1 / w2 + w2 / w1) * s1 * s2


def test_one_stability_rule_for_sweeps_charts_and_monte_carlo() -> None:
    # Issue 14 bug 1: one tolerance everywhere. An undamped rectangular mesh: the sweep, the
    # Monte Carlo (zero spread) and max_multiplier flag exactly the points where Hill's trace
    # |tr P| exceeds 2 (points within 1e-9 of the edge are left out: round-off decides there).
    from geardyn.sweep import Uniform, monte_carlo

    m = KuboMesh(**{**COMMON, "damping_ratio": 0.0, "transmission_error": None})
    speeds = np.linspace(0.3, 2.4, 300) * WN / Z1
    segs = [(b - a, k) for a, b, k in K.segments() if b > a]
    tr = np.array(
        [
            _hill_trace(
                segs[0][1], segs[1][1], segs[0][0] / (Z1 * s), segs[1][0] / (Z1 * s), m.mass
            )
            for s in speeds
        ]
    )
    expected = np.abs(tr) > 2.0
    ok = np.abs(np.abs(tr) - 2.0) > 1e-9
    r = sweep(m, speeds)
    mu, tol = max_multiplier(m, speeds)
    mc = monte_carlo(m, speeds, {"te_scale": Uniform(low=1.0, high=1.0)}, samples=2)
    assert expected.any() and (~expected).any()
    assert np.array_equal(r.unstable[ok], expected[ok])
    assert np.array_equal((mu > 1 + tol)[ok], expected[ok])
    assert np.array_equal(mc.unstable[0][ok], expected[ok])


# --------------------------------------------------------------------------- backlash ---


def test_backlash_extrema_are_refined() -> None:
    # Issue 14 bug 2: the backlash kernel took its extrema from samples (dynamic factor low by
    # up to 5.6e-4, peak-to-peak by 3.2e-3). The down branch of the hysteresis case at
    # ω_mesh/ω_n = 0.72 against the orbit by the numerical solver (segmented DOP853, rtol
    # 1e-13, events at δ = ±b): 20,000 samples of the period, then 4,000 more within two
    # samples of each extremum (an impact makes the force minimum sharp), exact to ~1e-9.
    m = BacklashMesh(
        **{**COMMON, "transmission_error": MeshHarmonics(amplitudes=[2e-6])}, backlash=2e-5
    )
    s = np.linspace(0.3, 1.6, 200) * WN / Z1
    down = sweep(m, s, direction="down").sorted()
    i = int(np.argmin(np.abs(down.speeds * Z1 / WN - 0.72)))
    sp = float(down.speeds[i])
    T = 2 * math.pi / (Z1 * sp)
    y0 = [down.x0[i], down.v0[i]]
    t = np.linspace(0, T, 20001)
    r = solve(m, t, speed=sp, rtol=1e-13, initial_state=y0)

    def extreme(values: np.ndarray, sign: float, field: str) -> float:
        j = int(np.argmax(sign * values))
        local = np.linspace(t[max(j - 2, 0)], t[min(j + 2, t.size - 1)], 4001)
        rl = solve(m, np.concatenate([[0.0], local]), speed=sp, rtol=1e-13, initial_state=y0)
        return sign * float(np.max(sign * getattr(rl, field)[1:]))

    F = m.mesh_force
    f_max = extreme(r.mesh_force, 1.0, "mesh_force")
    ptp = extreme(r.displacement, 1.0, "displacement") - extreme(
        r.displacement, -1.0, "displacement"
    )
    assert down.dynamic_factor[i] == pytest.approx(f_max / F, rel=1e-8, abs=0)
    assert down.peak_to_peak[i] == pytest.approx(ptp, rel=1e-8, abs=0)
    # the force minimum is at a re-contact (δ = ±b: continuous force, its slope jumps by
    # K|δ'| ≈ 1e8 N/s), where samples converge linearly: within |ΔF'| h ≈ 1e-4 N of the corner
    # value, and never below it
    f_min = extreme(r.mesh_force, -1.0, "mesh_force")
    assert 0.0 <= f_min - down.min_mesh_force[i] <= 1e-6 * F


# ------------------------------------------------------------------------------- CLI ---


def test_cli_stability_lists_each_unstable_interval(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # Issue 14 bug 3: two tongues in the speed range must be two intervals, not one range
    # spanning the stable gap between them. Light damping, speeds across ω_mesh = ω_n (k = 2)
    # and 2ω_n (k = 1): the intervals printed are the runs of the case's unstable points.
    from geardyn.cli import main
    from geardyn.io import build, loads_case
    from geardyn.study import stability_study

    text = (
        SMALL_CASE.replace(
            'speed = "3000 rpm"',
            'speed = "3000 rpm"\nrange = ["2000 rpm", "40000 rpm"]\npoints = 400',
        )
        + '[damping]\nratio = 0.005\n[stiffness]\nmodel = "rectangular"\n'
        + 'single_pair_stiffness = "250 N/um"\n'
    )
    case = tmp_path / "c.toml"
    case.write_text(text)
    ss = stability_study(build(loads_case(text)))
    unstable = ss.case_multiplier > 1.0 + 1e-9  # damped: far from round-off
    runs = np.flatnonzero(np.diff(np.concatenate([[0], unstable.astype(int), [0]])))
    assert runs.size // 2 >= 2  # two tongues really are in the range
    assert main(["stability", str(case), "--out", str(tmp_path / "o")]) == 0
    out = capsys.readouterr().out.splitlines()
    line = next(li for li in out if "unstable" in li and "rpm" in li and "speeds" not in li)
    assert line.count(" rpm") == runs.size // 2


def test_cli_warm_and_the_compile_announcement(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    # Issue 10 item 4: `geardyn warm`; a command that must compile says so before it waits,
    # and compiles only the groups it needs.
    from geardyn.cli import main, warm
    from geardyn.solvers.fast import warm as fw

    assert main(["warm", "linear"]) == 0  # cached by the tests above
    assert "cached" in capsys.readouterr().out
    asked: list[list[str]] = []
    monkeypatch.setattr(fw, "cached", lambda g: False)
    monkeypatch.setattr(fw, "warm", lambda groups, **kw: asked.append(list(groups)) or {})
    warm.prepare_kernels(["linear", "history", "linear"])
    out = capsys.readouterr().out
    assert "compiling the fast engine's kernels (linear, history)" in out
    assert asked == [["linear", "history"]]


def test_cli_warm_refuses_an_unknown_group_in_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    # Review of issue 10: a bad group name gets one line naming it and the valid groups
    # (argparse's choice list also offered "[]", an artefact of nargs="*").
    from geardyn.cli import main

    assert main(["warm", "bogus"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "'bogus'" in err[0] and "[]" not in err[0]
    assert all(g in err[0] for g in ("linear", "history", "backlash", "smooth", "floquet"))


def test_warm_reports_a_failed_compile_with_the_childs_stderr(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # Review: a group whose compiling process fails raises SolverError quoting that process's
    # stderr (here the child's KeyError: the child's GROUPS does not know the made-up group),
    # and the other group still compiling is stopped, not left running behind the error.
    from geardyn.errors import SolverError
    from geardyn.solvers.fast import warm as fw

    monkeypatch.setitem(fw.GROUPS, "broken", ("_no_such_module", ("kernel",)))
    monkeypatch.setitem(fw.GROUPS, "sleepy", ("_no_such_module", ("kernel",)))
    started: dict[str, subprocess.Popen[bytes]] = {}
    real_popen = subprocess.Popen

    def popen(cmd: list[str], **kw: object) -> subprocess.Popen[bytes]:
        group = "sleepy" if "'sleepy'" in cmd[-1] else "broken"
        if group == "sleepy":  # a compile that takes long
            cmd = [sys.executable, "-c", "import time; time.sleep(120)"]
        started[group] = real_popen(cmd, **kw)  # type: ignore[call-overload]
        return started[group]

    monkeypatch.setattr(fw.subprocess, "Popen", popen)
    with pytest.raises(SolverError) as info:
        fw.warm(["sleepy", "broken"], jobs=2)
    assert "compiling the 'broken' kernels failed" in str(info.value)
    assert "KeyError: 'broken'" in str(info.value)  # the child's own traceback line
    assert set(started) == {"sleepy", "broken"}
    assert started["sleepy"].poll() is not None  # stopped and reaped, not left behind


@pytest.mark.parametrize(
    ("stiffness", "groups"),
    [
        ('model = "iso-rectangular"', ["floquet"]),  # rectangular chart, piecewise case row
        ('model = "constant"', ["floquet", "smooth"]),  # "auto": a one-level K gets the sine
        # a piecewise-constant table of many levels gets the sine too
        ('model = "pe"\nfillet_foundation = false\ntabulate = 64', ["floquet", "smooth"]),
    ],
)
def test_cli_stability_announces_the_kernels_of_the_chart_it_draws(
    stiffness: str, groups: list[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # Review: with stability.kind = "auto" (the default) a piecewise-constant stiffness that is
    # not two-level gets the sinusoidal chart (Gauss collocation: the smooth kernels); the CLI
    # compiled only floquet then, and the smooth kernels compiled later, unannounced.
    from geardyn.cli import main, studies

    asked: list[list[str]] = []

    class StopError(Exception):
        pass

    def prepare(g: list[str]) -> None:
        asked.append(list(g))
        raise StopError

    monkeypatch.setattr(studies, "prepare_kernels", prepare)
    case = tmp_path / "c.toml"
    case.write_text(SMALL_CASE + 'range = ["1000 rpm", "9000 rpm"]\n[stiffness]\n' + stiffness)
    with pytest.raises(StopError):
        main(["stability", str(case), "--out", str(tmp_path / "o")])
    assert asked == [groups]


def test_checkpoint_of_an_older_format_is_refused_as_such(tmp_path: Path) -> None:
    # Review of issue 10: the chunks now store status codes; a checkpoint written before (its
    # manifest holds only the fingerprint) is refused saying why, not as "a different sweep".
    import json

    from geardyn.errors import InputError

    m = KuboMesh(**COMMON)
    s = np.linspace(0.3, 1.6, 8) * WN / Z1
    sweep(m, s, checkpoint=str(tmp_path / "new"))  # this version's manifest: reused silently
    assert sweep(m, s, checkpoint=str(tmp_path / "new")).rms.size == 8
    (tmp_path / "old").mkdir()
    (tmp_path / "old" / "manifest.json").write_text(json.dumps({"fingerprint": "0" * 64}))
    with pytest.raises(InputError, match="written by an older geardyn.*delete it"):
        sweep(m, s, checkpoint=str(tmp_path / "old"))


@pytest.mark.parametrize("bad", [[1e-5], [1e-5, 0.0, 3.0], [math.nan, 0.0]])
def test_a_bad_initial_state_is_refused_naming_it(bad: list[float]) -> None:
    # Review of issue 10: a one-number state raised IndexError, a three-number one was cut to
    # two, a NaN one left every point of the continuation silently unsettled.
    from geardyn.errors import InputError

    m = BacklashMesh(
        **{**COMMON, "transmission_error": MeshHarmonics(amplitudes=[2e-6])}, backlash=2e-5
    )
    s = np.linspace(0.6, 1.2, 3) * WN / Z1
    with pytest.raises(InputError, match="initial_state"):
        sweep(m, s, initial_state=bad)
    with pytest.raises(InputError, match="initial_state"):
        steady_state(m, s, initial_state=bad)


def test_import_geardyn_loads_no_heavy_module() -> None:
    # Issue 10 item 4: `import geardyn` stays light (scipy, pint, numba, matplotlib, sympy and
    # dask are imported by the functions that use them).
    assert _heavy_after("import geardyn\n") == "[]"


def _heavy_after(code: str) -> str:
    """The heavy packages a fresh interpreter has imported after running *code*."""
    heavy = ("scipy", "pint", "numba", "matplotlib", "sympy", "dask", "tqdm")
    report = (
        "import sys\n"
        f"print(sorted({{m.split('.')[0] for m in sys.modules if m.split('.')[0] in {heavy!r}}}))"
    )
    return str(run_python(code + report).stdout.strip())


@pytest.mark.parametrize("argv", [["info", "default"], ["schema"], ["--version"]])
def test_light_commands_load_no_heavy_module(argv: list[str]) -> None:
    # Issue 10 item 4, "a CLI command that computes little starts in about a second". Before,
    # `info default` imported numba (through the LTCA study, which geardyn.study imported
    # eagerly) and `schema` pint's registry (three display units missing from the quick
    # table): 1.5 s and 2.1 s, against 0.63 s and 0.83 s after (benchmarks/bench_engine.py's
    # start-up case, 12-24, medians of 5 on this project's 2-core machine). Timings vary with
    # the machine; what this test holds fixed is their cause, the heavy imports.
    code = (
        "import io, contextlib\n"
        "from geardyn.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    try:\n"
        f"        main({argv!r})\n"
        "    except SystemExit:\n"
        "        pass\n"
    )
    assert _heavy_after(code) == "[]"


def test_quick_units_match_pint() -> None:
    # The pint-free fast path of common unit strings gives pint's numbers exactly.
    from geardyn import units

    ureg = units._registry()
    for unit, (dim, _) in units.QUICK_UNITS.items():
        si = "radian/s" if dim == "angular_speed" else units.DIMENSIONS[dim][1]
        for x in ("3.175", "1", "0", "-2.5", "1e-3", "7850", "12794"):
            quick = units.parse_quantity(f"{x} {unit}", dim)
            assert quick == ureg.Quantity(f"{x} {unit}").to(si).magnitude


# ------------------------------------------------------------------------- executors ---


@pytest.mark.slow
def test_continuation_sweep_opens_one_pool(monkeypatch: pytest.MonkeyPatch) -> None:
    # Issue 14 bug 8: a continuation sweep on processes opened a new pool for every chunk
    # (20-26× slower than serial). Now one pool serves every chunk, with the same results.
    from geardyn.sweep import executors

    pools = []
    real = executors.ProcessPoolExecutor

    class Counting(real):  # type: ignore[misc, valid-type]
        def __init__(self, *a: object, **kw: object) -> None:
            pools.append(1)
            super().__init__(*a, **kw)

    monkeypatch.setattr(executors, "ProcessPoolExecutor", Counting)
    m = BacklashMesh(
        **{**COMMON, "transmission_error": MeshHarmonics(amplitudes=[2e-6])}, backlash=2e-5
    )
    s = np.linspace(0.6, 1.2, 12) * WN / Z1
    ref = sweep(m, s, chunk_size=3)
    par = sweep(m, s, chunk_size=3, executor="processes", workers=1)
    assert len(pools) == 1
    assert np.array_equal(par.rms, ref.rms) and np.array_equal(par.x0, ref.x0)


def test_rectangular_mesh_with_no_te_is_solved_by_the_linear_kernel() -> None:
    # a case with no excitation harmonics at all (nh = 0): constant particular solution
    m = KuboMesh(
        **{
            **COMMON,
            "transmission_error": None,
            "stiffness": RectangularStiffness(single_pair_stiffness=2.5e8, contact_ratio=1.6),
        }
    )
    r = expm_reference.steady_state(
        m.mass, m.damping, m.mesh_force,
        [(a, b, k) for a, b, k in K.segments() if b > a], [], [], [], 0.8 * WN,
    )  # fmt: skip
    ss = steady_state(m, [0.8 * WN / Z1])
    assert ss.rms[0] == pytest.approx(r.rms, rel=1e-11, abs=0)
    assert ss.max_mesh_force[0] == pytest.approx(r.f_max, rel=1e-12, abs=0)
