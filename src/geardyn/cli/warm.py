"""``geardyn warm`` and the compile announcement of the commands that run the fast engine.

The fast engine's numba kernels are compiled once per environment and cached on disk. A
command that needs kernels not yet cached says so before it waits, and compiles only the
groups it needs, in parallel processes (:mod:`geardyn.solvers.fast.warm`); ``geardyn warm``
compiles all of them ahead of time (e.g. right after installation).
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Iterable
from typing import Any

from ..errors import InputError

__all__ = ["cmd_warm", "prepare_kernels"]


def prepare_kernels(groups: Iterable[str], *, load: bool = False) -> None:
    """Compile the kernel *groups* that are not cached yet, announcing the wait first; with
    *load* also load them all into this process now (loading holds the GIL: done before the
    CLI starts its helper import thread, see :mod:`._preload`)."""
    from ..solvers.fast.warm import cached, compile_group, warm
    from .commands import _say

    names = list(dict.fromkeys(groups))
    missing = [g for g in names if not cached(g)]
    if missing:
        _say(
            f"compiling the fast engine's kernels ({', '.join(missing)}): once per environment, "
            "a few seconds; later runs load them from the cache (`geardyn warm` compiles all "
            "of them ahead)"
        )
        warm(missing)
    if load:
        for g in names:
            compile_group(g)


def kernels_for(built: Any, *, report: bool = False) -> list[str]:
    """The kernel groups a sweep (and with *report* the report: also the time history and the
    Floquet multipliers) of *built* needs. A linear level whose sweep may resolve contact loss
    (``sweep.contact_loss = "resolve"``) also gets the backlash kernels, so that they compile
    beside the others instead of after them."""
    from ..models import BacklashMesh, LoadDependentMesh
    from ..solvers import SOLVERS
    from ..solvers.fast.warm import groups_for

    model = built.one_dof
    if SOLVERS["fast"].unsupported(model) is not None:
        return []
    groups = groups_for(model, history=report)
    if report and "linear" in groups:
        groups.append("floquet")
    linear = not isinstance(model, BacklashMesh | LoadDependentMesh)
    if linear and built.case.sweep.contact_loss == "resolve" and "linear" in groups:
        groups.append("backlash")
    return groups


def cmd_warm(args: argparse.Namespace) -> int:
    """geardyn warm [GROUP ...] [--force]."""
    from ..solvers.fast.warm import GROUPS, cached, warm
    from .commands import _say

    names = list(dict.fromkeys(args.groups)) or list(GROUPS)
    if "threads" in names:  # a group until 12-24
        _say(
            "note: 'threads' is no longer a kernel group (large batches run the linear "
            "kernel on several threads): nothing to compile for it"
        )
        names = [g for g in names if g != "threads"]
        if not names:
            return 0
    unknown = [g for g in names if g not in GROUPS]
    if unknown:
        raise InputError(
            f"unknown kernel group(s) {', '.join(map(repr, unknown))}; choose "
            f"from {', '.join(GROUPS)} (or name none to compile all)"
        )
    t0 = time.perf_counter()
    todo = [g for g in names if args.force or not cached(g)]
    if not todo:
        _say(f"all kernel groups are compiled and cached ({', '.join(names)})")
        return 0
    _say(f"compiling the fast engine's kernels: {', '.join(todo)} (in parallel processes)")
    warm(todo, force=args.force, report=_say)
    _say(f"done in {time.perf_counter() - t0:.1f} s; later runs load them from the cache")
    return 0
