"""``geardyn compare``, ``montecarlo`` and ``stability``: the studies beyond one response."""

from __future__ import annotations

import argparse
import time
from typing import Any

import numpy as np

from ..io import Built, OutputDir
from .commands import RPM, _load, _out, _say, _speed, _stages, _written
from .warm import prepare_kernels

__all__ = ["cmd_compare", "cmd_montecarlo", "cmd_stability"]


def _figure(out: OutputDir, built: Built, name: str, render: str, data: object) -> None:
    """Stage the PNG *name* drawn by ``geardyn.report.figures.<render>(data)`` if the case
    asks for PNG outputs."""
    if "png" not in built.case.outputs.formats:
        return
    from ..plot import png_bytes
    from ..report import figures

    fig = getattr(figures, render)(data)
    out.write_bytes(name, png_bytes(fig, dpi=built.case.outputs.dpi))


def cmd_montecarlo(args: argparse.Namespace) -> int:
    """geardyn montecarlo CASE [--samples N] [--seed S] [--out DIR]."""
    from ..io import csv_text, to_json
    from ..study import tolerance_study

    built = _load(args.case)
    formats = built.case.outputs.formats
    built.case.monte_carlo.require_tolerances()
    with _out(args, built) as out:
        t0 = time.perf_counter()
        n = built.case.monte_carlo.samples if args.samples is None else args.samples
        _say(f"monte carlo: {n} samples × {built.case.speed.points} speeds")
        prepare_kernels(["linear"])
        ts = tolerance_study(built, samples=args.samples, seed=args.seed)
        cols = ["speed_rpm"]
        data = [ts.speeds * RPM]
        for metric, unit in (("rms", "m"), ("peak_to_peak", "m"), ("dynamic_factor", "")):
            for q, row in zip(ts.percentiles, ts.bands[metric], strict=True):
                cols.append(f"{metric}_p{q:g}" + (f"_{unit}" if unit else ""))
                data.append(row)
        cols += ["unstable_fraction", "failed_fraction"]
        data += [ts.unstable_fraction, ts.failed_fraction]
        if ts.contact_loss_fraction is not None:
            cols.append("contact_loss_fraction")
            data.append(ts.contact_loss_fraction)
        rows = np.column_stack(data)
        qmax = max(ts.percentiles)
        top = ts.bands["dynamic_factor"][int(np.argmax(ts.percentiles))]
        finite = np.isfinite(top)
        if np.any(finite):
            i = int(np.argmax(np.where(finite, top, -np.inf)))
            _say(
                f"  P{qmax:g} of F_max/F peaks at {top[i]:.4g} ({ts.speeds[i] * RPM:.6g} rpm) "
                "where it is bounded"
            )
        if not np.all(finite):
            _say(
                f"  P{qmax:g} is unbounded at {int(np.count_nonzero(~finite))} speed(s): more "
                f"than {100 - qmax:g} % of the samples are parametrically unstable there"
            )
        if np.any(ts.failed_fraction > 0):
            _say(
                f"  note: {round(float(ts.failed_fraction.sum()) * ts.samples)} sample point(s) "
                "had no computable steady state (|μ| = 1 to round-off) and are left out "
                "(failed_fraction in the CSV)"
            )
        loss = ts.contact_loss_fraction
        if loss is not None and np.any(loss > 0):
            _say(
                f"  note: at {int(np.count_nonzero(loss))} speed(s) some samples lose contact "
                f"(up to {100 * float(loss.max()):.3g} % of them): the linear model is invalid for "
                "those samples (contact_loss_fraction in the CSV, shaded in the figure)"
            )
        if np.any(ts.unstable_fraction > 0):
            _say(
                f"  note: at {int(np.count_nonzero(ts.unstable_fraction))} speed(s) some "
                "samples are parametrically unstable (their steady state is never reached)"
            )
        if "csv" in formats:
            out.write_text("montecarlo.csv", csv_text(cols, rows))
        if "json" in formats:
            payload = {
                "case": built.case.name,
                "samples": ts.samples,
                "seed": ts.seed,
                "tolerances": {
                    k: {"distribution": d, "parameters": [a, b]}
                    for k, (d, a, b) in ts.tolerances.items()
                },
                "percentiles": list(ts.percentiles),
                "unstable_samples": "count as +inf: a percentile is inf (null here) where "
                "more than 100 - q % of the samples are unstable",
                "columns": {c: rows[:, j] for j, c in enumerate(cols)},
            }
            out.write_text("montecarlo.json", to_json(payload))
        _figure(out, built, "montecarlo.png", "render_tolerance", ts)
    _written(out, t0)
    return 0


def unstable_intervals(speeds: Any, mask: Any) -> list[tuple[float, float]]:
    """(first, last) speed of every run of consecutive unstable grid points (one per tongue).

    >>> unstable_intervals([1, 2, 3, 4, 5, 6], [False, True, True, False, True, False])
    [(2.0, 3.0), (5.0, 5.0)]
    """
    x = np.asarray(speeds, float)
    m = np.asarray(mask, bool)
    o = np.argsort(x, kind="stable")
    x, m = x[o], m[o]
    edges = np.flatnonzero(np.diff(np.concatenate([[0], m.astype(int), [0]])))
    return [(float(x[a]), float(x[b - 1])) for a, b in zip(edges[::2], edges[1::2], strict=True)]


def cmd_stability(args: argparse.Namespace) -> int:
    """geardyn stability CASE [--out DIR]."""
    from ..io import csv_text, to_json
    from ..study import stability_study
    from ..study.tolerance import stability_kind

    built = _load(args.case)
    formats = built.case.outputs.formats
    with _out(args, built) as out:
        t0 = time.perf_counter()
        # the chart's wave and the case's own stiffness each need floquet (piecewise constant)
        # or smooth (Gauss collocation); "auto" is resolved as the study resolves it
        piecewise = built.nominal_stiffness.is_piecewise_constant
        chart = stability_kind(built)
        groups = {"floquet" if chart == "rectangular" else "smooth"}
        groups.add("floquet" if piecewise else "smooth")
        prepare_kernels(sorted(groups))
        bar = _stages(args, "stability")
        try:
            ss = stability_study(built, progress=bar.fraction)
        finally:
            bar.close()
        unstable = ss.case_unstable
        _say(
            f"stability: {ss.kind} wave, case variation {ss.case_amplitude:.4g}, "
            f"ζ = {ss.chart.damping_ratio:g}; {int(unstable.sum())} of {ss.speeds.size} speeds "
            "parametrically unstable for this mesh"
        )
        for n in ss.notes:
            _say(f"  note: {n}")
        if np.any(unstable):
            runs = ", ".join(
                f"{lo:.6g} rpm" if lo == hi else f"{lo:.6g}-{hi:.6g} rpm"
                for lo, hi in unstable_intervals(ss.speeds * RPM, unstable)
            )
            _say(f"  unstable at {runs} (max|μ| > 1 beyond round-off)")
        ch = ss.chart
        if "csv" in formats:
            grid = np.column_stack(
                [
                    np.repeat(ch.amplitude, ss.speeds.size),
                    np.tile(ss.speeds * RPM, ch.amplitude.size),
                    np.tile(ch.frequency_ratio, ch.amplitude.size),
                    ch.multiplier.ravel(),
                ]
            )
            cols = ["amplitude", "speed_rpm", "frequency_ratio", "max_abs_multiplier"]
            out.write_text("stability.csv", csv_text(cols, grid))
        if "json" in formats:
            payload = {
                "case": built.case.name,
                "kind": ss.kind,
                "contact_ratio": ss.contact_ratio,
                "higher_level_share": ss.higher_level_share,
                "notes": list(ss.notes),
                "damping_ratio": ch.damping_ratio,
                "natural_frequency_rad_s": ss.natural_frequency,
                "case_amplitude": ss.case_amplitude,
                "speed_rpm": ss.speeds * RPM,
                "frequency_ratio": ch.frequency_ratio,
                "amplitude": ch.amplitude,
                "max_abs_multiplier": ch.multiplier,
                "case_max_abs_multiplier": ss.case_multiplier,
            }
            out.write_text("stability.json", to_json(payload))
        _figure(out, built, "stability.png", "render_stability", ss)
    _written(out, t0)
    return 0


def cmd_compare(args: argparse.Namespace) -> int:
    """geardyn compare CASE [--levels L,L,...] [--reference L] [--speed S] [--out DIR]."""
    from ..io import csv_text, to_json
    from ..study import compare_case

    built = _load(args.case)
    speed = _speed(args.speed)
    levels = None if args.levels is None else [x.strip() for x in args.levels.split(",")]
    formats = built.case.outputs.formats
    with _out(args, built) as out:
        t0 = time.perf_counter()
        bar = _stages(args, "compare")
        try:
            lc = compare_case(
                built, levels=levels, reference=args.reference, speed=speed, progress=bar.fraction
            )
        finally:
            bar.close()
        c = lc.comparison
        _say(
            f"model levels at {lc.speed * RPM:.6g} rpm, steady-state window of "
            f"{built.case.simulation.window_periods} mesh periods, reference {c.reference}:"
        )
        for line in c.format().splitlines():
            _say(f"  {line}")
        for s in lc.skipped:
            _say(f"  note: skipped {s}")
        table = c.as_table()
        if "csv" in formats:
            units = {
                "rms": "rms_m",
                "peak_to_peak": "peak_to_peak_m",
                "max_mesh_force": "max_mesh_force_N",
                "dynamic_factor": "dynamic_factor",
                "max_difference": "max_difference_m",
                "relative_difference": "relative_difference",
                "wall_time": "wall_time_s",
            }
            rows = np.array([[row[k] for k in units] for row in table], float)
            head, *body = csv_text(list(units.values()), rows).splitlines()
            names = [f"{r['name']},{r['model']}" for r in table]
            lines = [f"level,model,{head}", *(f"{n},{b}" for n, b in zip(names, body, strict=True))]
            out.write_text("compare.csv", "\n".join(lines) + "\n")
        if "json" in formats:
            payload = {
                "case": built.case.name,
                "speed_rpm": lc.speed * RPM,
                "reference": c.reference,
                "window_s": [c.window.start, c.window.end],
                "levels": table,
                "skipped": list(lc.skipped),
            }
            out.write_text("compare.json", to_json(payload))
        _figure(out, built, "compare.png", "render_levels", lc)
    _written(out, t0)
    return 0
