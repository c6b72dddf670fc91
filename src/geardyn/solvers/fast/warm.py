"""Compile the fast engine's kernels ahead of use (``geardyn warm``), in parallel processes.

The kernels are compiled by numba with explicit signatures when their module is first
imported, then loaded from numba's on-disk cache by every later process (tens of milliseconds).
They come in independent groups, so a command compiles only what it needs:

==========  =====================================================  ===============================
group       kernels                                                used by
==========  =====================================================  ===============================
linear      exact period map, closed-form metrics (:mod:`._linear`)  linear sweeps, Monte Carlo
history     time history of a steady state (:mod:`._history`)       ``solve(..., solver="fast")``
backlash    event-driven backlash propagation (:mod:`._bsweep`)     backlash sweeps, continuation
smooth      Gauss collocation (:mod:`._hill`)                        smooth stiffness, charts
floquet     piecewise-constant monodromy (:mod:`._floquet`)          stability charts, Floquet
==========  =====================================================  ===============================

A large linear batch (Monte Carlo, a long sweep) runs the ``linear`` kernel itself on Python
threads, block by block (it releases the GIL): no kernel of its own to compile. (A numba
``parallel=True`` kernel did this until 12-24: as fast, the same numbers, but 20–40 s more
to compile, on the critical path of ``geardyn warm``.)

The inner functions of the linear and backlash kernels are ``register_jitable``: compiled
into their entry kernel, not each into a library of its own, which numba would optimise and
emit again with its whole call tree (those groups compile 25–30 % faster, with bit-identical
results).

:func:`warm` compiles the groups that are not cached yet, each in its own process and as
many at a time as there are CPUs, so the first run waits for the slowest group, not for the
sum.

Examples
--------
>>> sorted(GROUPS)
['backlash', 'floquet', 'history', 'linear', 'smooth']
"""

from __future__ import annotations

import importlib
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

__all__ = ["GROUPS", "cached", "groups_for", "warm"]

GROUPS: dict[str, tuple[str, tuple[str, ...]]] = {
    "linear": ("_linear", ("linear_batch",)),
    "history": ("_history", ("linear_history",)),
    "backlash": ("_bsweep", ("backlash_sweep",)),
    "smooth": ("_hill", ("hill_batch", "hill_monodromy", "trig_extremum")),
    "floquet": ("_floquet", ("piecewise_monodromy",)),
}
"""group -> (module of geardyn.solvers.fast, its entry kernels)."""

_COMPILE_SECONDS = {
    "backlash": 42.7,
    "linear": 22.2,
    "smooth": 11.7,
    "history": 3.8,
    "floquet": 2.4,
}
"""Compile time of each group [s, one core of this project's machine on 2026-12-24] — only to
order the work: the longest first."""

_HERE = Path(os.path.abspath(__file__)).parent  # as imported: see _freshness._ROOT


def cached(group: str) -> bool:
    """Are all entry kernels of *group* in numba's cache, written for their own file as it is
    now and against the kernel modules they call as those are now (:mod:`._freshness`)?

    (numba can still pass over an index written for another CPU and recompile; this is the
    check used to announce the wait, not a guarantee.)"""
    from ._freshness import indexed, is_fresh

    module, kernels = GROUPS[group]
    if not indexed(_HERE / f"{module}.py", kernels):
        return False
    return is_fresh(f"solvers.fast.{module}")


def groups_for(model: object, *, history: bool = False) -> list[str]:
    """The kernel groups a steady-state computation of *model* needs."""
    from ...models import BacklashMesh

    if isinstance(model, BacklashMesh):
        return ["backlash", "linear"]  # the in-contact orbits come from the linear kernel
    k = getattr(model, "nominal_stiffness", None)
    if k is None:
        return []
    out = ["linear" if k.is_piecewise_constant else "smooth"]
    if history and k.is_piecewise_constant:
        out.append("history")
    return out


def compile_group(group: str) -> float:
    """Import (compile or load) the kernels of *group* in this process; seconds taken."""
    t0 = time.perf_counter()
    importlib.import_module(f"geardyn.solvers.fast.{GROUPS[group][0]}")
    return time.perf_counter() - t0


def warm(
    groups: Iterable[str] | None = None,
    *,
    jobs: int | None = None,
    force: bool = False,
    report: Callable[[str], None] | None = None,
) -> dict[str, float]:
    """Compile the kernel *groups* (default all) that are not cached, in parallel processes.

    Returns {group: seconds} of the groups compiled (an empty dict when all were cached).
    *report* receives one line per group as it finishes. A group whose process fails raises
    :class:`~geardyn.errors.SolverError` with that process's stderr; the compiles still
    running are then stopped.
    """
    names = list(GROUPS) if groups is None else list(groups)
    unknown = sorted(set(names) - set(GROUPS))
    if unknown:
        from ...errors import InputError

        raise InputError(f"unknown kernel group(s) {unknown}; choose from {sorted(GROUPS)}")
    todo = [g for g in names if force or not cached(g)]
    if not todo:
        return {}
    # the longest compiles first, so that the short ones fill the other processes meanwhile
    todo.sort(key=lambda g: -_COMPILE_SECONDS.get(g, 0.0))
    n = max(1, jobs or os.cpu_count() or 1)
    done: dict[str, float] = {}
    running: list[tuple[str, float, subprocess.Popen[bytes]]] = []
    queue: Sequence[str] = list(todo)
    logs: dict[str, Any] = {}
    try:
        while queue or running:
            while queue and len(running) < n:
                g, queue = queue[0], queue[1:]
                cmd = [
                    sys.executable,
                    "-c",
                    f"from {__name__} import compile_group; compile_group({g!r})",
                ]
                # stderr to a file, not a pipe: a full pipe would stall a child nobody reads yet
                logs[g] = tempfile.TemporaryFile()  # noqa: SIM115 - closed in the finally
                proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=logs[g])
                running.append((g, time.perf_counter(), proc))
            finished = [r for r in running if r[2].poll() is not None]
            if not finished:
                time.sleep(0.05)
                continue
            for g, t0, proc in finished:
                running.remove((g, t0, proc))
                proc.wait()
                logs[g].seek(0)
                err = logs[g].read()
                if proc.returncode != 0:
                    from ...errors import SolverError

                    raise SolverError(
                        f"compiling the {g!r} kernels failed: "
                        f"{err.decode(errors='replace').strip()}"
                    )
                done[g] = time.perf_counter() - t0
                if report:
                    report(f"  {g}: compiled in {done[g]:.1f} s")
    finally:
        # a failure (or Ctrl-C) stops the compiles still running: none is left behind
        for _, _, proc in running:
            proc.kill()
            proc.wait()
        for log in logs.values():
            log.close()
    return done
