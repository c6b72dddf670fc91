"""The sub-commands of ``geardyn`` (each returns the exit status; errors are raised)."""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..errors import ConfigError, GearDynError, InputError
from ..io import Built, OutputDir, build, default_case, load_case
from ..io._spec import _is_number, parse_speed
from ..io.outputs import MANIFEST_NAME
from ..sweep.executors import check_executor
from ..units import parse_quantity
from . import printable
from ._preload import preload
from ._progress import Progress
from .warm import kernels_for, prepare_kernels

__all__ = [
    "cmd_demo",
    "cmd_derive",
    "cmd_figures",
    "cmd_info",
    "cmd_report",
    "cmd_simulate",
    "cmd_sweep",
]

RPM = 60.0 / (2.0 * math.pi)
NUMBA_NOTE = "its numba kernels compile on the first run, a few seconds, cached afterwards"
"""said by the commands whose own kernels (contact, continuation) ``geardyn warm`` does not
compile ahead"""


def _say(text: str) -> None:
    """Print a line; a closed pipe (``geardyn ... | head``) stops the printing, not the run."""
    try:
        print(printable(text), flush=True)
    except BrokenPipeError:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())


def _load(spec: str) -> Built:
    """Load and build the case *spec* (a path, or 'default' for the built-in case)."""
    builtin = spec == "default" and not Path(spec).exists()
    case = default_case() if builtin else load_case(spec)
    built = build(case)
    for w in built.warnings:
        print(f"geardyn: warning: {printable(w)}", file=sys.stderr)
    return built


def _speed(text: str | None) -> float | None:
    if text is None:
        return None
    if _is_number(text):
        raise ConfigError(
            f"--speed {text!r} has no unit; write it with one, e.g. --speed '{text} rpm' "
            f"(or '{text} rad/s')"
        )
    return parse_speed(text, "--speed")


def _out(args: argparse.Namespace, built: Any = None) -> OutputDir:
    """The OutputDir of a command: ``--out`` (or the case's ``outputs.directory``), locked
    for the run and recorded in its manifest under the command and the case (see
    :mod:`geardyn.io.outputs`). Every command writes through it."""
    target = args.out
    if target is not None and not str(target).strip():
        raise ConfigError("--out '' is an empty path; give an output directory, e.g. --out out")
    if target is None:
        target = built.case.outputs.directory if built is not None else "out"
    case = built.case if built is not None else None
    source = None
    if case is not None:
        source = case.source if case.source.startswith("<") else str(Path(case.source).resolve())
    return OutputDir(
        target,
        command=getattr(args, "command", None),
        case=None if case is None else case.name,
        case_file=source,
        argv=getattr(args, "argv", None),
    )


def _progress(disabled: bool) -> tuple[Callable[[int, int], None], Callable[[], None]]:
    """A progress(done, total) callback of the sweep chunks drawing on stderr (a bar on a
    terminal, plain lines in a log: :class:`geardyn.cli._progress.Progress`), and its closer."""
    bar = Progress("sweep", unit="chunk", disabled=disabled)
    return bar.update, bar.close


def _stages(args: argparse.Namespace, desc: str) -> Progress:
    """The progress display of a command whose work comes in stages (``fraction(f, label)``)."""
    return Progress(desc, disabled=bool(getattr(args, "no_progress", False)))


def _sweep_options(args: argparse.Namespace) -> dict[str, Any]:
    opts: dict[str, Any] = {}
    for name in ("executor", "workers", "checkpoint", "direction"):
        value = getattr(args, name, None)
        if value is not None:
            opts[name] = value
    ex = opts.get("executor")
    if ex is not None and ex not in ("serial", "processes", "dask") and "://" not in ex:
        raise ConfigError(
            f"--executor {ex!r} is not 'serial', 'processes', 'dask' or a Dask scheduler address "
            "such as tcp://10.0.0.5:8786"
        )
    if ex is not None:
        try:
            check_executor(ex)
        except InputError as exc:
            raise ConfigError(f"--{exc}") from None
    if opts.get("workers") is not None and opts["workers"] < 1:
        raise ConfigError(f"--workers {opts['workers']} must be >= 1")
    return opts


def _headline(built: Built, summary: Any) -> None:
    """Print M, F, ω_n and the regime of the case's excitation."""
    _say(f"case: {built.case.name}")
    _say(f"  equivalent mass M   = {built.mass:.5g} kg        (seed eq. 9)")
    _say(f"  mesh force F        = {built.mesh_force:.5g} N       (seed eq. 10)")
    wn = built.natural_frequency
    _say(f"  natural frequency   = {wn:.5g} rad/s (f_n = {wn / (2 * math.pi):.5g} Hz)")
    r = summary.regime
    if r is not None:
        from ..study import REGIME_NAMES

        sp = built.case.speed.speed or 0.0
        _say(
            f"  regime at {sp * RPM:.6g} rpm: {REGIME_NAMES[r.regime]} "
            f"(ω_mesh/ω_n = {r.frequency_ratio:.4g}, mesh excitation X = "
            f"{(summary.regime_amplitude or 0) * 1e6:.3g} µm, "
            f"amplification H = {r.amplification:.4g})"
        )


def cmd_info(args: argparse.Namespace) -> int:
    """geardyn info CASE [--json] [--speed S]."""
    from ..io import to_json
    from ..study import summarize
    from .gearbox import gearbox_case

    if (gcase := gearbox_case(args.case)) is not None:
        from .gearbox_run import info_gearbox

        return info_gearbox(args, gcase)
    built = _load(args.case)
    s = summarize(built, _speed(args.speed))
    _say(to_json(s.as_dict()).rstrip("\n") if args.json else s.format())
    return 0


def _simulation_json(built: Built, sim: Any) -> dict[str, Any]:
    from ..io import response_columns

    cols, rows = response_columns(sim.response)
    return {
        "case": built.case.name,
        "source": built.case.source,
        "level": sim.level,
        "solver": sim.solver,
        "speed_rad_per_s": sim.speed,
        "speed_rpm": sim.speed * RPM,
        "window_s": [sim.window.start, sim.window.end],
        "metrics": dict(sim.response.metrics),
        "overlays": [
            {"title": o.title, "max_difference_m": o.max_difference} for o in sim.overlays
        ],
        "notes": list(sim.notes),
        "columns": {c: rows[:, i] for i, c in enumerate(cols)},
    }


def cmd_simulate(args: argparse.Namespace) -> int:
    """geardyn simulate CASE [--out DIR] [--speed S]."""
    from ..io import csv_text, response_columns, to_json
    from ..study import simulate
    from .gearbox import gearbox_case

    if (gcase := gearbox_case(args.case)) is not None:
        from .gearbox_run import simulate_gearbox_case

        return simulate_gearbox_case(args, gcase)
    built = _load(args.case)
    speed = _speed(args.speed)
    formats = built.case.outputs.formats
    with _out(args, built) as out:
        t0 = time.perf_counter()
        bar = _stages(args, "simulate")
        try:
            sim = simulate(built, speed, progress=bar.fraction)
        finally:
            bar.close()
        m = sim.response.metrics
        _say(
            f"{built.level} model at {sim.speed * RPM:.6g} rpm, solver {sim.solver}: "
            f"rms DTE {m['rms'] * 1e6:.4g} µm, peak-to-peak {m['peak_to_peak'] * 1e6:.4g} µm"
            + (f", F_max/F {m['dynamic_factor']:.4f}" if "dynamic_factor" in m else "")
        )
        for o in sim.overlays:
            _say(f"  {o.title}: max |difference| {o.max_difference:.3g} m")
        for n in sim.notes:
            _say(f"  note: {n}")
        if "csv" in formats:
            out.write_text("response.csv", csv_text(*response_columns(sim.response)))
        if "json" in formats:
            out.write_text("response.json", to_json(_simulation_json(built, sim)))
        if "png" in formats:
            from ..plot import png_bytes
            from ..report.figures import render_response

            out.write_bytes(
                "response.png", png_bytes(render_response(sim), dpi=built.case.outputs.dpi)
            )
    _written(out, t0)
    return 0


def _names(names: list[str], limit: int = 12) -> str:
    more = f" (+{len(names) - limit} more)" if len(names) > limit else ""
    return ", ".join(names[:limit]) + more


def _written(out: OutputDir, t0: float) -> None:
    """Say what a command wrote, and what its run removed or replaced (the manifest)."""
    names = [str(p.relative_to(out.target)) for p in out.written]
    _say(
        f"wrote {len(out.written)} file(s) to {out.target}/: {_names(names)} "
        f"[{time.perf_counter() - t0:.1f} s]"
    )
    u = out.update
    if u.removed:
        _say(
            f"  removed {len(u.removed)} file(s) of the previous run of this command that this "
            f"run did not write: {_names(list(u.removed))}"
        )
    if u.kept:
        _say(
            f"  note: kept {len(u.kept)} file(s) of the previous run of this command, modified "
            f"since: {_names(list(u.kept))}"
        )
    for command, case, files in u.replaced:
        who = f"geardyn {command}" if command else "a script"
        _say(
            f"  note: replaced {len(files)} file(s) of an earlier {who} run"
            + (f" of {case!r}" if case else "")
            + f": {_names(list(files))} ({MANIFEST_NAME} lists which file belongs to which run)"
        )
    if out.stale_removed:
        _say(f"  removed {out.stale_removed} staging folder(s) left by an interrupted earlier run")


def _sweep(built: Built, args: argparse.Namespace) -> Any:
    from ..study import sweep_case

    update, close = _progress(bool(getattr(args, "no_progress", False)))
    try:
        return sweep_case(built, progress=update, **_sweep_options(args))
    finally:
        close()


def cmd_sweep(args: argparse.Namespace) -> int:
    """geardyn sweep CASE [--out DIR] [--executor E] [--workers N] [--checkpoint DIR]."""
    from ..io import to_json
    from ..study import sweep_speeds, sweep_study_json, write_sweep_tables
    from .gearbox import gearbox_case

    if (gcase := gearbox_case(args.case)) is not None:
        from .gearbox_run import sweep_gearbox_case

        return sweep_gearbox_case(args, gcase)
    built = _load(args.case)
    speeds = sweep_speeds(built)
    formats = built.case.outputs.formats
    with _out(args, built) as out:
        t0 = time.perf_counter()
        _say(
            f"sweep: {speeds.size} speeds {speeds[0] * RPM:.6g}-{speeds[-1] * RPM:.6g} rpm, "
            f"{built.level} model"
        )
        prepare_kernels(kernels_for(built), load=True)
        # matplotlib imports on a helper thread while the kernels (loaded now: that holds the
        # GIL) compute without the GIL
        plotting = preload() if "png" in formats else None
        st = _sweep(built, args)
        found = sweep_study_json(st)
        for line in found["summary"]:
            _say(f"  {line}")
        for n in st.notes:
            _say(f"  note: {n}")
        rows_json = write_sweep_tables(st, out, csv="csv" in formats)
        if "json" in formats:
            payload = {"case": built.case.name, **found, **rows_json}
            out.write_text("sweep.json", to_json(payload))
        if plotting is not None:
            plotting.join()
            from ..plot import png_bytes
            from ..report.figures import render_sweep

            out.write_bytes("sweep.png", png_bytes(render_sweep(st), dpi=built.case.outputs.dpi))
    _written(out, t0)
    return 0


def _report(built: Built, args: argparse.Namespace, out: OutputDir) -> Any:
    from ..report import write_report

    update, close = _progress(bool(getattr(args, "no_progress", False)))
    try:
        res = write_report(
            built,
            out,
            sweep_options=_sweep_options(args),
            progress=update,
            log=lambda m: _say(f"  {m}"),
        )
    finally:
        close()
    if res.sweep is not None:
        from ..study import headline_lines

        for line in headline_lines(res.sweep):
            _say(f"    {line}")
        for n in res.sweep.notes:
            _say(f"    note: {n}")
    return res


def cmd_report(args: argparse.Namespace) -> int:
    """geardyn report CASE [--out DIR] [sweep options]."""
    from .gearbox import gearbox_case, report_gearbox

    gcase = gearbox_case(args.case)
    if gcase is not None:
        return report_gearbox(args, gcase)
    built = _load(args.case)
    with _out(args, built) as out:
        t0 = time.perf_counter()
        _say(f"report of {built.case.name}")
        prepare_kernels(kernels_for(built, report=True))
        _report(built, args, out)
    _written(out, t0)
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    """geardyn demo [--out DIR]: the default case end to end, and the paper figures."""
    from ..report import write_paper_figures
    from ..study import summarize

    t0 = time.perf_counter()
    built = build(default_case())
    with _out(args, built) as out:
        _headline(built, summarize(built))
        _say("running the report ...")
        prepare_kernels(kernels_for(built, report=True))
        _report(built, args, out)
        _say("  the seed paper's Figs. 6-10 ...")
        write_paper_figures(out, prefix="paper/", dpi=built.case.outputs.dpi)
    _written(out, t0)
    _say(f"open {out.target / 'report.html'} and {out.target / 'paper' / 'index.html'}")
    return 0


def cmd_figures(args: argparse.Namespace) -> int:
    """geardyn figures [--out DIR]."""
    from ..report import write_paper_figures

    t0 = time.perf_counter()
    with _out(args) as out:
        figs = write_paper_figures(out, prefix="paper/")
        for f in figs:
            head = f"Fig. {f.number}" if f.number != "—" else "beat"
            _say(f"{head:>8} {f.equations}: {f.title}")
    _written(out, t0)
    return 0


def _number(text: str | None, name: str, dimension: str) -> float | None:
    if text is None:
        return None
    try:
        return parse_quantity(text if not _is_number(text) else float(text), dimension, name=name)
    except GearDynError as exc:
        raise ConfigError(str(exc)) from None


def cmd_derive(args: argparse.Namespace) -> int:
    """geardyn derive EXPR [--natural-frequency W] [--damping-ratio Z] [--latex]."""
    from ..solvers import derive

    wn = None
    if args.natural_frequency is not None:
        wn = parse_speed(args.natural_frequency, "--natural-frequency")
    if args.damping_ratio == "symbolic":
        zeta = None
    else:
        zeta = _number(args.damping_ratio, "--damping-ratio", "dimensionless")
    x0: float | None
    v0: float | None
    if args.from_rest:
        for option, given in (
            ("--initial-displacement", args.initial_displacement),
            ("--initial-velocity", args.initial_velocity),
        ):
            if given is not None:
                raise ConfigError(
                    f"{option} {given!r} conflicts with --from-rest (ξ(0) = ξ'(0) = 0); give "
                    f"either --from-rest or {option}, not both"
                )
        x0, v0 = 0.0, 0.0
    else:
        x0 = _number(args.initial_displacement, "--initial-displacement", "length")
        v0 = None
        text = args.initial_velocity
        if text is not None:
            if not _is_number(text) or not math.isfinite(float(text)):
                raise ConfigError(
                    f"--initial-velocity {text!r} must be a finite number in m/s (e.g. 0.01)"
                )
            v0 = float(text)
    d = derive(
        args.expression,
        natural_frequency=wn,
        damping_ratio=zeta,
        initial_displacement=x0,
        initial_velocity=v0,
    )
    ok = d.check()
    if args.latex:
        tex = d.latex()
        _say(f"\\xi_0(t) = {tex['excitation']}")
        _say(f"\\Xi_0(s) = {tex['excitation_transform']}")
        _say(f"{tex['transform_equation']}")
        _say(f"\\Xi(s) = {tex['transform']}")
        _say(f"\\xi(t) = {tex['response']}")
    else:
        _say("ODE:   ξ'' + 2ζω_n ξ' + ω_n² ξ = ω_n² ξ0(t)   (seed eq. 17, with damping)")
        _say(f"ξ0(t) = {d.excitation}")
        _say(f"Ξ0(s) = {d.excitation_transform}")
        _say(f"transformed ODE: {d.transform_equation.lhs} = {d.transform_equation.rhs}")
        _say(f"Ξ(s)  = {d.transform}")
        _say(f"ξ(t)  = {d.response}")
    _say(
        "check: ξ(t) satisfies the ODE and both initial conditions"
        if ok
        else "check: FAILED — ξ(t) does not satisfy the ODE (please report this)"
    )
    return 0 if ok else 1
