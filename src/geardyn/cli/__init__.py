"""The ``geardyn`` command: a thin shell over the API (argparse).

``geardyn demo | info | simulate | sweep | compare | montecarlo | stability | continue | ltca |
modes | report | figures | derive | schema | warm`` — ``geardyn COMMAND --help`` for each. User
errors (bad case file, bad option, unwritable output directory) print one line and exit with
status 2, never a traceback; Ctrl-C exits with 130, SIGTERM/SIGHUP with 128 + the signal number,
and none of them leaves partial output. The heavy modules (matplotlib, SymPy, numba) are imported
by the commands that need them.

Examples
--------
>>> main(["--version"])  # doctest: +ELLIPSIS
geardyn ...
0
"""

from __future__ import annotations

import argparse
import re
import signal
import sys
import threading
import warnings
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import Any, NoReturn

from .. import __version__
from ..errors import GearDynError

__all__ = ["build_parser", "main"]

EXIT_USAGE = 2
EXIT_INTERRUPTED = 130


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit status 2)."""

    def error(self, message: str) -> NoReturn:
        print(f"{self.prog}: error: {message} (see {self.prog} --help)", file=sys.stderr)
        raise SystemExit(EXIT_USAGE)


def _case_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "case", metavar="CASE", help="case file (TOML), or 'default' for the built-in default case"
    )


def _out_arg(p: argparse.ArgumentParser, default: str | None = None) -> None:
    where = f"default {default!r}" if default else "default: outputs.directory of the case"
    p.add_argument("--out", metavar="DIR", default=default, help=f"output directory ({where})")


def _speed_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--speed", metavar="S", help="pinion speed, e.g. '5000 rpm' (default: the case's)"
    )


def _sweep_args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--executor",
        metavar="E",
        help="'serial', 'processes', 'dask' or a Dask scheduler address tcp://host:8786 "
        "(default: sweep.executor of the case)",
    )
    p.add_argument("--workers", type=int, metavar="N", help="number of worker processes")
    p.add_argument("--checkpoint", metavar="DIR", help="checkpoint directory (resumes a sweep)")
    p.add_argument("--direction", choices=("up", "down", "both"), help="sweep direction")
    _no_progress_arg(p)


def _no_progress_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--no-progress",
        action="store_true",
        help="no progress display (on stderr: a bar on a terminal, plain lines in a log)",
    )


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``geardyn`` (one sub-command per task)."""
    from . import commands as c
    from . import studies as s

    parser = _Parser(
        prog="geardyn",
        description="Dynamics of spur-gear pairs: case files in, time responses, sweeps, "
        "reports and the seed paper's figures out.",
        epilog="Quick start: geardyn demo --out out. Case files: docs/case-file.md.",
    )
    parser.add_argument("--version", action="version", version=f"geardyn {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True

    p = sub.add_parser(
        "demo",
        help="run the built-in default case end to end (report and paper figures)",
        description="Run the built-in default case (NASA gear-noise-rig spur pair, Kubo model): "
        "print M, F, ω_n and the regime of its excitation, and write the report, its figures "
        "and data, and the seed paper's Figs. 6-10 (in DIR/paper).",
    )
    _out_arg(p, "out")
    _no_progress_arg(p)
    p.set_defaults(func=c.cmd_demo)

    p = sub.add_parser(
        "info",
        help="geometry, stiffness, M, F, ω_n, mesh frequency, resonances, ISO N and K_v",
        description="Print the derived quantities of a case (nothing is written); for a "
        "gearbox case: DOFs, bodies, meshes, natural frequencies, one-DOF equivalents and "
        "critical speeds.",
    )
    _case_arg(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    _speed_arg(p)
    p.set_defaults(func=c.cmd_info)

    p = sub.add_parser(
        "simulate",
        help="time response at the case speed (CSV, JSON, PNG)",
        description="Solve the case's model at its speed; write response.csv, response.json "
        "and response.png (outputs.formats of the case). A gearbox case: every mesh's DTE "
        "and force, every bearing's force (solver numerical, newmark, hht or fast).",
    )
    _case_arg(p)
    _out_arg(p)
    _speed_arg(p)
    _no_progress_arg(p)
    p.set_defaults(func=c.cmd_simulate)

    p = sub.add_parser(
        "sweep",
        help="speed sweep with resonance markers and ISO K_v (CSV, JSON, PNG)",
        description="Steady state at every speed of speed.range; write sweep-<direction>.csv, "
        "sweep.json and sweep.png. A gearbox case: per mesh and per bearing, with the "
        "critical speeds marked.",
    )
    _case_arg(p)
    _out_arg(p)
    _sweep_args(p)
    p.set_defaults(func=c.cmd_sweep)

    p = sub.add_parser(
        "compare",
        help="the model levels of the seed's ladder side by side (CSV, JSON, PNG)",
        description="Solve the model levels (default: eq6, eq11, fig3, fig4, fig5, 2dof, and "
        "eq39/backlash when the case defines them) numerically at the case speed and tabulate "
        "their steady-state metrics and their distance from the reference level; write "
        "compare.csv, compare.json and compare.png.",
    )
    _case_arg(p)
    _out_arg(p)
    p.add_argument("--levels", metavar="L,L", help="comma-separated levels, e.g. 'eq6,fig3,fig5'")
    p.add_argument("--reference", metavar="L", help="reference level (default eq6)")
    _speed_arg(p)
    _no_progress_arg(p)
    p.set_defaults(func=s.cmd_compare)

    p = sub.add_parser(
        "montecarlo",
        help="tolerance Monte Carlo over the speed range (CSV, JSON, PNG)",
        description="Sample [monte_carlo.tolerances] of the case and solve every sample's "
        "steady state at every speed of speed.range with the exact fast engine; write the "
        "percentiles of the DTE and the dynamic factor to montecarlo.csv, montecarlo.json "
        "and montecarlo.png.",
    )
    _case_arg(p)
    _out_arg(p)
    p.add_argument("--samples", type=int, metavar="N", help="samples (default: the case's)")
    p.add_argument("--seed", type=int, metavar="S", help="random seed (default: the case's)")
    p.set_defaults(func=s.cmd_montecarlo)

    p = sub.add_parser(
        "stability",
        help="parametric-stability chart over speed × stiffness variation (CSV, JSON, PNG)",
        description="Floquet multipliers of the case's mesh over speed.range × the relative "
        "stiffness variation ([stability]); the case's own variation is marked. Write "
        "stability.csv, stability.json and stability.png.",
    )
    _case_arg(p)
    _out_arg(p)
    _no_progress_arg(p)
    p.set_defaults(func=s.cmd_stability)

    from . import continuation as cont

    cont.add_parser(sub, _case_arg, _out_arg)
    from . import gearbox as g

    g.add_parsers(sub, _case_arg, _out_arg)

    p = sub.add_parser(
        "report",
        help="one-page HTML report of a case (figures embedded and written)",
        description="Run a case end to end and write report.html with its PNG figures and "
        "CSV/JSON data.",
    )
    _case_arg(p)
    _out_arg(p)
    _sweep_args(p)
    p.set_defaults(func=c.cmd_report)

    p = sub.add_parser(
        "figures",
        help="the seed paper's Figs. 6-10 with the corrected formulas",
        description="Recompute the seed paper's Figs. 6-10 (and a beat figure for eqs. 36-38) "
        "with the corrected formulas, the printed ones dashed where they differ; write the "
        "PNGs, notes.md and index.html to DIR/paper.",
    )
    _out_arg(p, "out")
    p.set_defaults(func=c.cmd_figures)

    p = sub.add_parser(
        "derive",
        help="Laplace derivation Ξ(s), ξ(t) for an excitation ξ0(t)",
        description="Solve ξ'' + 2ζω_n ξ' + ω_n² ξ = ω_n² ξ0(t) by the Laplace transform "
        "(SymPy) and print Ξ0(s), Ξ(s) and ξ(t), checked against the ODE.",
    )
    p.add_argument(
        "expression",
        metavar="EXPR",
        help="ξ0(t), e.g. 'X*sin(omega_e*t)': numbers, + - * / **, t, pi, parameter names and "
        "sin cos tan exp log sqrt sinh cosh tanh asin acos atan Heaviside Abs (read by a "
        "restricted parser, never run as Python)",
    )
    p.add_argument(
        "--natural-frequency",
        metavar="W",
        help="ω_n as a number [rad/s] or with a rotation unit ('6000 rad/s'); default: symbol",
    )
    p.add_argument(
        "--damping-ratio",
        metavar="Z",
        default="0",
        help="ζ (default 0, the seed's undamped model), or 'symbolic'",
    )
    p.add_argument("--initial-displacement", metavar="X0", help="ξ(0) [m] (default: symbol)")
    p.add_argument("--initial-velocity", metavar="V0", help="ξ'(0) [m/s] (default: symbol)")
    p.add_argument("--from-rest", action="store_true", help="ξ(0) = ξ'(0) = 0")
    p.add_argument("--latex", action="store_true", help="print LaTeX")
    p.set_defaults(func=c.cmd_derive)

    from .schema import add_schema_parser

    add_schema_parser(sub)
    from . import contact

    contact.add_parser(sub, _case_arg, _out_arg)
    from ..solvers.fast.warm import GROUPS
    from . import warm as w

    p = sub.add_parser(
        "warm",
        help="compile the fast engine's numba kernels ahead of use (cached afterwards)",
        description="Compile the kernel groups of the fast engine (default: all) that are not "
        "in numba's cache yet, in parallel processes: linear, history, backlash, smooth, "
        "floquet. Commands compile what they need on first use anyway.",
    )
    p.add_argument("groups", nargs="*", metavar="GROUP", help=f"groups: {', '.join(GROUPS)}")
    p.add_argument("--force", action="store_true", help="recompile even if cached")
    p.set_defaults(func=w.cmd_warm)
    return parser


class Terminated(KeyboardInterrupt):
    """SIGTERM or SIGHUP, raised like Ctrl-C so that every clean-up runs."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


def _raise_terminated(signum: int, _frame: object) -> None:
    raise Terminated(signum)


@contextmanager
def _terminate_like_interrupt() -> Iterator[None]:
    """Turn SIGTERM/SIGHUP into :class:`Terminated` for the duration of a command.

    Their default action kills the process at once, which would leave the staging directory
    of the outputs behind; raised as an exception, the same clean-up as for Ctrl-C runs.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    names = [n for n in ("SIGTERM", "SIGHUP") if hasattr(signal, n)]
    saved = {n: signal.signal(getattr(signal, n), _raise_terminated) for n in names}
    try:
        yield
    finally:
        for n, handler in saved.items():
            signal.signal(getattr(signal, n), handler)


_CONTROL = re.compile("[\x00-\x08\x0b-\x1f\x7f-\x9f\u202a-\u202e\u2066-\u2069]")


def printable(text: str) -> str:
    """*text* with control characters (terminal escape sequences, bidi overrides) shown as
    ``\\x1b``-style escapes: nothing a command prints can drive the terminal."""
    return _CONTROL.sub(lambda m: m.group().encode("unicode_escape").decode("ascii"), text)


def _one_line(text: str) -> str:
    return printable(" ".join(text.split()))


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``geardyn`` with *argv* (default ``sys.argv[1:]``); returns the exit status."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return int(exc.code) if isinstance(exc.code, int) else EXIT_USAGE
    prog = f"geardyn {args.command}"
    args.argv = ["geardyn", *(sys.argv[1:] if argv is None else argv)]

    def show(message: Any, category: Any, *_: Any, **__: Any) -> None:
        print(f"{prog}: warning: {_one_line(str(message))}", file=sys.stderr)

    with warnings.catch_warnings():
        warnings.simplefilter("default")
        warnings.showwarning = show
        try:
            with _terminate_like_interrupt():
                status: int = args.func(args)
            return status
        except GearDynError as exc:
            print(f"{prog}: error: {_one_line(str(exc))}", file=sys.stderr)
        except Terminated as exc:
            name = signal.Signals(exc.signum).name
            print(f"{prog}: terminated by {name}; no output was written", file=sys.stderr)
            return 128 + exc.signum
        except KeyboardInterrupt:
            print(f"{prog}: interrupted; no output was written", file=sys.stderr)
            return EXIT_INTERRUPTED
        except OSError as exc:
            what = exc.strerror or str(exc)
            where = f": {exc.filename}" if exc.filename else ""
            print(f"{prog}: error: {_one_line(what + where)}", file=sys.stderr)
    return EXIT_USAGE
