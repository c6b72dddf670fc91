"""The fast engine at its limit (issue 10): every target, measured in one run, PASS/FAIL.

Models: the README's KuboMesh (M = 0.74 kg, F = 3333 N, rectangular stiffness k_s = 250 N/µm,
ε_α = 1.6, TE 2 and 0.5 µm, ζ = 0.05, z1 = 20) over 200 speeds from 0.3 to 1.6 ω_n/z1; the same
mesh with a 20 µm backlash (2 µm TE); the same mesh with a 100-term Fourier stiffness.

Baselines (benchmarks/baselines.py), timed in this run:

* the naive loop: one RK45 call over 300 mesh periods per speed (rtol 1e-8, default atol),
  timed on 3 speeds and scaled to 200;
* the competent loop: DOP853 restarted at every stiffness jump (and, with backlash, at every
  contact change located by events), atol scaled to the deflection, stopped when two Poincaré
  states agree to 1e-10 — timed on 10 speeds spread over the range and scaled to 200; the
  backlash loop starts every speed from the previous grid speed's steady state, as a
  continuation sweep at full resolution would;
* a bare closed-form kernel: the period map, its fixed point and max|μ| only, hand-written in
  numba, on the same 200 speeds.

Independent reference (not geardyn's solver): the steady state by matrix exponentials of the
augmented linear system per segment (scipy.linalg.expm, tests/expm_reference.py).

Run: ``python benchmarks/bench_engine.py`` (``make bench`` runs every benchmark).
"""

from __future__ import annotations

import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tests"))

import baselines  # noqa: E402
import expm_reference  # noqa: E402
from geardyn.excitation import MeshHarmonics  # noqa: E402
from geardyn.models import BacklashMesh, KuboMesh  # noqa: E402
from geardyn.stiffness import FourierStiffness, RectangularStiffness  # noqa: E402
from geardyn.sweep import Normal, Uniform, monte_carlo, sweep  # noqa: E402

Z1 = 20
RESULTS: list[tuple[str, str, str, bool]] = []
"""(target, measured, limit, passed) of every target of the run."""


def target(name: str, measured: str, limit: str, ok: bool) -> bool:
    RESULTS.append((name, measured, limit, ok))
    return ok


def median_time(fn: Callable[[], Any], repeats: int = 9) -> float:
    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def models() -> tuple[KuboMesh, BacklashMesh, KuboMesh, np.ndarray]:
    k = RectangularStiffness(single_pair_stiffness=2.5e8, contact_ratio=1.6)
    common: dict[str, Any] = {
        "mass": 0.74,
        "mesh_force": 3333.0,
        "teeth_pinion": Z1,
        "damping_ratio": 0.05,
        "stiffness": k,
    }
    lin = KuboMesh(**common, transmission_error=MeshHarmonics(amplitudes=[2e-6, 5e-7]))
    bl = BacklashMesh(**common, transmission_error=MeshHarmonics(amplitudes=[2e-6]), backlash=2e-5)
    kf = FourierStiffness.from_coefficients(k.fourier_coefficients(100))
    smooth = KuboMesh(
        **{**common, "stiffness": kf}, transmission_error=MeshHarmonics(amplitudes=[2e-6, 5e-7])
    )
    wn = lin.natural_frequency
    return lin, bl, smooth, np.linspace(0.3, 1.6, 200) * wn / Z1


def linear_case(lin: KuboMesh, speeds: np.ndarray) -> None:
    print("linear sweep, 200 speeds (README KuboMesh)")
    t_sweep = median_time(lambda: sweep(lin, speeds), repeats=21)
    res = sweep(lin, speeds)
    # bare closed-form kernel on the same speeds
    h = lin.transmission_error.harmonics()
    out = np.empty((speeds.size, 3))
    rates = speeds * Z1
    bare_args = (
        lin.mass, lin.damping, lin.mesh_force, 2.5e8, 0.6, np.array(h.amplitudes, float),
        np.array(h.phase_orders, float), np.array(h.phases, float), rates, out,
    )  # fmt: skip
    t_bare = median_time(lambda: baselines.bare_period_map(*bare_args), repeats=21)
    assert np.allclose(out[:, 0], res.x0, rtol=1e-10)  # the same steady states
    # naive and competent loops, and the independent reference
    naive_idx = [20, 100, 180]
    comp_idx = np.linspace(0, speeds.size - 1, 10).astype(int).tolist()
    t_naive, e_naive = [], []
    for i in naive_idx:
        t0 = time.perf_counter()
        rms = baselines.naive_point(lin, float(speeds[i]))
        t_naive.append(time.perf_counter() - t0)
        ref = expm_reference.of_model(lin, float(speeds[i]))
        e_naive.append(abs(rms - ref.rms) / ref.rms)
    t_comp, e_comp, e_fast = [], [], []
    for i in comp_idx:
        t0 = time.perf_counter()
        c = baselines.competent_point(lin, float(speeds[i]))
        t_comp.append(time.perf_counter() - t0)
        ref = expm_reference.of_model(lin, float(speeds[i]))
        e_comp.append(abs(c["rms"] - ref.rms) / ref.rms)
        e_fast.append(abs(res.rms[i] - ref.rms) / ref.rms)
    t_shoot, e_shoot = [], []
    for i in comp_idx:  # the same speeds, the user who exploits linearity (informational)
        t0 = time.perf_counter()
        c = baselines.competent_point(lin, float(speeds[i]), shoot=True)
        t_shoot.append(time.perf_counter() - t0)
        ref = expm_reference.of_model(lin, float(speeds[i]))
        e_shoot.append(abs(c["rms"] - ref.rms) / ref.rms)
    naive_total = statistics.median(t_naive) * speeds.size
    comp_total = statistics.mean(t_comp) * speeds.size
    shoot_total = statistics.mean(t_shoot) * speeds.size
    per = t_sweep / speeds.size * 1e6
    print(f"  geardyn sweep()            {t_sweep * 1e3:9.3f} ms  ({per:.2f} µs/speed)")
    print(f"  bare period map (numba)    {t_bare * 1e3:9.3f} ms  (period map, fixed point, max|μ|)")
    print(
        f"  competent loop (DOP853)    {comp_total:9.1f} s   (mean of {len(comp_idx)} speeds × 200)"
    )
    print(f"  naive loop (RK45, 300 T)   {naive_total:9.1f} s   (median of 3 speeds × 200)")
    print(
        f"  shooting loop (DOP853, 4 T) {shoot_total:8.2f} s   (linearity exploited: 3 periods "
        f"for the affine map + 1 dense; {shoot_total / t_sweep:,.0f}× geardyn, RMS error "
        f"{max(e_shoot):.1e}; not an issue-10 target)"
    )
    print(
        f"  RMS error vs expm reference: geardyn {max(e_fast):.1e}, competent {max(e_comp):.1e}, "
        f"naive {max(e_naive):.1e}"
    )
    target(
        "linear: vs competent loop",
        f"{comp_total / t_sweep:,.0f}×",
        "≥ 10,000×",
        comp_total / t_sweep >= 1e4,
    )
    target(
        "linear: vs naive loop",
        f"{naive_total / t_sweep:,.0f}×",
        "≥ 1,000,000×",
        naive_total / t_sweep >= 1e6,
    )
    target("linear: RMS vs expm reference", f"{max(e_fast):.1e}", "≤ 1e-10", max(e_fast) <= 1e-10)
    target(
        "linear: sweep() / bare period map",
        f"{t_sweep / t_bare:.2f}×",
        "≤ 2×",
        t_sweep / t_bare <= 2.0,
    )


def smooth_case(smooth: KuboMesh, speeds: np.ndarray) -> None:
    print("smooth stiffness: 100-term Fourier series, 200 speeds")
    from geardyn.solvers.fast import harmonic_balance as hb

    t = median_time(lambda: sweep(smooth, speeds), repeats=3)
    res = sweep(smooth, speeds)
    sub = [20, 100, 180]
    t0 = time.perf_counter()
    errs = [abs(res.rms[i] / hb.solve_point(smooth, float(speeds[i]))["rms"] - 1) for i in sub]
    t_hb = (time.perf_counter() - t0) / len(sub)
    per = t / speeds.size
    print(
        f"  geardyn sweep() {per * 1e3:.3f} ms/speed (Gauss collocation); harmonic balance "
        f"{t_hb * 1e3:.1f} ms/speed; RMS agreement {max(errs):.1e}"
    )
    target("smooth K, 100 terms: per speed", f"{per * 1e3:.3f} ms", "≤ 1 ms", per <= 1e-3)


def monte_carlo_case(lin: KuboMesh, speeds: np.ndarray) -> None:
    tol = {
        "te_scale": Normal(mean=1.0, std=0.15),
        "stiffness_scale": Uniform(low=0.9, high=1.1),
        "damping_ratio": Normal(mean=0.05, std=0.005),
    }
    t = median_time(lambda: monte_carlo(lin, speeds, tol, samples=1000), repeats=3)
    print(f"Monte Carlo 1,000 samples × 200 speeds: {t:.3f} s (median of 3)")
    target("Monte Carlo 1,000 × 200", f"{t:.3f} s", "< 1 s", t < 1.0)


def backlash_case(bl: BacklashMesh, speeds: np.ndarray) -> None:
    print("backlash sweep, 200 speeds (continuation up)")
    t = median_time(lambda: sweep(bl, speeds), repeats=9)
    res = sweep(bl, speeds)
    idx = np.linspace(1, speeds.size - 1, 10).astype(int).tolist()
    t_comp, errs, unsettled = [], [], 0
    for i in idx:
        state = (float(res.x0[i - 1]), float(res.v0[i - 1]))
        t0 = time.perf_counter()
        c = baselines.competent_point(bl, float(speeds[i]), state=state, max_periods=1000)
        dt = time.perf_counter() - t0
        if c["periods"] >= 1000:  # did not settle: left out (a cheaper, conservative baseline)
            unsettled += 1
            continue
        t_comp.append(dt)
        ref = baselines.competent_point(
            bl, float(speeds[i]), state=state, rtol=1e-12, tol=1e-11, max_periods=1000
        )
        errs.append(abs(res.rms[i] - ref["rms"]) / ref["rms"])
    comp_total = statistics.mean(t_comp) * speeds.size
    print(
        f"  geardyn sweep() {t * 1e3:.2f} ms; competent event-located loop {comp_total:.1f} s "
        f"(mean of {len(t_comp)} speeds × 200; {unsettled} of {len(idx)} did not settle within "
        f"1000 periods and are left out); RMS vs the loop at rtol 1e-12: {max(errs):.1e}"
    )
    target(
        "backlash: vs competent event-located loop",
        f"{comp_total / t:,.0f}×",
        "≥ 10,000×",
        comp_total / t >= 1e4,
    )


_STARTUP = "import time; t = time.perf_counter(); import geardyn; print(time.perf_counter() - t)"


def _run(args: list[str], env: dict[str, str] | None = None) -> tuple[float, str]:
    t0 = time.perf_counter()
    out = subprocess.run(args, capture_output=True, text=True, env=env, check=True)
    return time.perf_counter() - t0, out.stdout


def startup_case() -> None:
    py = sys.executable
    geardyn = str(Path(py).parent / "geardyn")
    # warm = every cache in place, Python's bytecode cache too: an installed package has its
    # .pyc files (pip writes them), so a machine that sets PYTHONDONTWRITEBYTECODE (this one
    # does) would time the compilation of geardyn's sources to bytecode at every start
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["MPLBACKEND"] = "Agg"
    _run([py, "-c", _STARTUP], env)  # writes the bytecode cache
    imports = [float(_run([py, "-c", _STARTUP], env)[1]) for _ in range(5)]
    t_import = statistics.median(imports)
    print(f"import geardyn: {t_import:.3f} s (median of 5 processes)")
    target("import geardyn", f"{t_import:.3f} s", "< 0.5 s", t_import < 0.5)
    light = {}
    for args in (["--version"], ["info", "default"], ["schema"]):
        _run([geardyn, *args], env)
        light[" ".join(args)] = statistics.median(_run([geardyn, *args], env)[0] for _ in range(5))
    slowest = max(light, key=light.__getitem__)
    print(
        "commands that compute little (median of 5): "
        + ", ".join(f"geardyn {k} {v:.2f} s" for k, v in light.items())
    )
    target(
        f"light command (slowest: {slowest})",
        f"{light[slowest]:.2f} s",
        "about 1 s (≤ 1 s)",
        light[slowest] <= 1.0,
    )
    with tempfile.TemporaryDirectory() as d:
        cmd = [geardyn, "sweep", "default", "--out", d, "--no-progress"]
        _run(cmd, env)  # warm: kernels cached, files written once
        warm = statistics.median(_run(cmd, env)[0] for _ in range(5))
    print(f"geardyn sweep default --out d (warm): {warm:.2f} s (median of 5)")
    target("warm `geardyn sweep default`", f"{warm:.2f} s", "< 3 s", warm < 3.0)
    with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as d:
        fresh = dict(env, NUMBA_CACHE_DIR=cache)
        first, text = _run([geardyn, "demo", "--out", d + "/a", "--no-progress"], fresh)
        again, _ = _run([geardyn, "demo", "--out", d + "/b", "--no-progress"], fresh)
    wait = first - again
    announced = "compiling the fast engine's kernels" in text
    print(
        f"first `geardyn demo` in a fresh environment {first:.1f} s, a second one {again:.1f} s: "
        f"compile wait {wait:.1f} s, announced: {announced}"
    )
    target("first run: compile wait", f"{wait:.1f} s", "< 10 s, announced", wait < 10 and announced)


_MEMORY = """
import resource, sys, numpy as np
sys.path.insert(0, {here!r})
from bench_engine import models
from geardyn.sweep import sweep
lin, bl, smooth, speeds = models()
sweep(lin, np.linspace(speeds[0], speeds[-1], 10000))
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0)
"""


def executors_case(lin: KuboMesh, bl: BacklashMesh, speeds: np.ndarray) -> None:
    from geardyn.sweep import executors

    many = np.linspace(speeds[0], speeds[-1], 100_000)
    t_serial = median_time(lambda: sweep(lin, many), repeats=3)
    t0 = time.perf_counter()
    sweep(lin, many, executor="processes", workers=2)
    t_proc = time.perf_counter() - t0
    pools = []
    real = executors.ProcessPoolExecutor

    class Counting(real):  # type: ignore[misc, valid-type]
        def __init__(self, *a: Any, **kw: Any) -> None:
            pools.append(1)
            super().__init__(*a, **kw)

    executors.ProcessPoolExecutor = Counting  # type: ignore[misc]
    try:
        chain = np.linspace(speeds[0], speeds[-1], 800)
        t0 = time.perf_counter()
        sweep(bl, chain)
        t_bs = time.perf_counter() - t0
        t0 = time.perf_counter()
        sweep(bl, chain, executor="processes", workers=2, chunk_size=64)
        t_bp = time.perf_counter() - t0
    finally:
        executors.ProcessPoolExecutor = real  # type: ignore[misc]
    print(
        f"executors: linear 10^5 speeds serial {t_serial:.2f} s, processes(2) {t_proc:.2f} s "
        f"(incl. pool start); backlash continuation 800 speeds serial {t_bs:.2f} s, "
        f"processes(2) {t_bp:.2f} s with {len(pools)} pool for {math.ceil(800 / 64)} chunks"
    )
    target(
        "continuation on processes: pools opened",
        f"{len(pools)}",
        "1 (never one per chunk)",
        len(pools) == 1,
    )
    mem = float(_run([sys.executable, "-c", _MEMORY.format(here=str(HERE))])[1].split()[-1])
    print(f"10,000-speed sweep: peak resident memory {mem:.0f} MB")
    target("10,000-speed sweep memory", f"{mem:.0f} MB", "< 500 MB", mem < 500)


def main() -> bool:
    lin, bl, smooth, speeds = models()
    sweep(lin, speeds[:2])
    sweep(bl, speeds[:2])
    sweep(smooth, speeds[:2])
    linear_case(lin, speeds)
    smooth_case(smooth, speeds)
    monte_carlo_case(lin, speeds)
    backlash_case(bl, speeds)
    executors_case(lin, bl, speeds)
    startup_case()
    return all(ok for *_, ok in RESULTS)


def table() -> str:
    w = max(len(r[0]) for r in RESULTS)
    lines = [f"{'target':<{w}}  {'measured':>14}  {'limit':<24}  result"]
    for name, measured, limit, ok in RESULTS:
        lines.append(f"{name:<{w}}  {measured:>14}  {limit:<24}  {'PASS' if ok else 'FAIL'}")
    return "\n".join(lines)


if __name__ == "__main__":
    ok = main()
    print()
    print(table())
    sys.exit(0 if ok else 1)
