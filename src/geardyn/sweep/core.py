"""Speed sweeps: steady-state DTE, mesh force, dynamic factor and contact loss against speed.

:func:`sweep` runs any one-DOF model level over a speed grid with

* ``solver="fast"`` (default when supported): the steady state computed directly
  (:mod:`geardyn.solvers.fast`) — exact for piecewise-constant stiffness;
* ``solver="numerical"``: period-by-period integration until the steady state is detected
  (:mod:`.settle`) — any model, slower.

Up and down sweeps continue from the previous speed's steady state, so the branches of a
nonlinear (backlash) mesh — jumps, hysteresis — show. Points are grouped in chunks that run on
the chosen executor (:mod:`.executors`) and, with ``checkpoint=``, are stored as they finish
(:mod:`.checkpoint`): an interrupted sweep resumes without recomputing them. A point that fails
or never settles is reported with its reason; the rest of the sweep completes.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _checks as chk
from ..errors import InputError, UnsupportedModelError
from ..models import BacklashMesh, TorsionalModel
from ..solvers import SOLVERS
from ..solvers.fast import status as st
from .checkpoint import Checkpoint, fingerprint
from .executors import check_executor, describe, session
from .settle import settle

__all__ = ["SweepResult", "sweep"]

FloatArray = NDArray[np.float64]
Direction = Literal["up", "down"]

FIELDS = (
    "rms",
    "mean",
    "peak_to_peak",
    "max_mesh_force",
    "min_mesh_force",
    "dynamic_factor",
    "multiplier",
    "contact_loss_fraction",
    "back_contact_fraction",
    "impacts_per_period",
    "periods",
    "x0",
    "v0",
)
FLAGS = ("settled", "unstable")
CHUNK_FORMAT = "chunks with status codes (3)"
"""Part of the checkpoint fingerprint: chunks of an older layout (per-point messages; (2):
before the in-contact backlash status) belong to a different sweep and are refused, not
half-read or mixed."""


@dataclass(frozen=True, slots=True, kw_only=True)
class SweepResult:
    """Steady-state metrics against pinion speed (arrays in the order of ``speeds``).

    ``speeds`` are in the order they were solved: increasing for ``direction="up"``,
    decreasing for ``"down"``. See :class:`geardyn.solvers.fast.SteadyState` for the metrics;
    ``periods`` is the number of periods integrated to settle (numerical solver; NaN for the
    fast one). ``status`` holds one code of :mod:`geardyn.solvers.fast.status` per point and
    ``message`` the corresponding sentences (built when asked for).
    """

    speeds: FloatArray
    direction: str
    solver: str
    rms: FloatArray
    mean: FloatArray
    peak_to_peak: FloatArray
    max_mesh_force: FloatArray
    min_mesh_force: FloatArray
    dynamic_factor: FloatArray
    multiplier: FloatArray
    contact_loss_fraction: FloatArray
    back_contact_fraction: FloatArray
    impacts_per_period: FloatArray
    periods: FloatArray
    x0: FloatArray
    v0: FloatArray
    settled: NDArray[np.bool_]
    unstable: NDArray[np.bool_]
    status: NDArray[np.int64]
    nominal_force: float
    teeth_pinion: int
    model: str
    method: str = ""
    details: Mapping[int, str] = field(default_factory=dict)
    max_periods: int | None = None
    wall_time: float = 0.0
    executor: str = "serial"
    info: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        chk.freeze_arrays(self)
        object.__setattr__(self, "info", MappingProxyType(dict(self.info)))
        object.__setattr__(self, "details", MappingProxyType(dict(self.details)))

    @property
    def message(self) -> tuple[str, ...]:
        """Per point: how the steady state was obtained, or why it was not."""
        return st.messages(
            self.status,
            method=self.method,
            details=self.details,
            periods=self.periods,
            max_periods=self.max_periods,
        )

    @property
    def speeds_rpm(self) -> FloatArray:
        """Pinion speeds in rev/min (for display)."""
        return self.speeds * (60.0 / (2.0 * math.pi))

    @property
    def mesh_frequency(self) -> FloatArray:
        """ω_mesh = z1 Ω1 [rad/s]."""
        return self.speeds * self.teeth_pinion

    def as_rows(self) -> list[dict[str, Any]]:
        """One dict per point (for CSV/JSON)."""
        rows = []
        messages = self.message
        rpm = self.speeds_rpm  # a property: computed once, not once per point
        for i in range(self.speeds.size):
            row: dict[str, Any] = {
                "speed": float(self.speeds[i]),
                "speed_rpm": float(rpm[i]),
            }
            for f in FIELDS:
                row[f] = float(getattr(self, f)[i])
            for f in FLAGS:
                row[f] = bool(getattr(self, f)[i])
            row["status"] = int(self.status[i])
            row["message"] = messages[i]
            rows.append(row)
        return rows

    def sorted(self) -> SweepResult:
        """The same result ordered by increasing speed."""
        o = np.argsort(self.speeds, kind="stable")
        kw: dict[str, Any] = {f: getattr(self, f)[o] for f in (*FIELDS, *FLAGS, "speeds", "status")}
        where = {int(old): new for new, old in enumerate(o.tolist())}
        kw["details"] = {where[i]: text for i, text in self.details.items()}
        rest = {
            k: getattr(self, k)
            for k in (
                "direction",
                "solver",
                "nominal_force",
                "teeth_pinion",
                "model",
                "method",
                "max_periods",
                "wall_time",
                "executor",
                "info",
            )
        }
        return SweepResult(**kw, **rest)


def _continuation(model: Any) -> bool:
    """Does the steady state depend on the branch (nonlinear)? Then continue point to point."""
    return isinstance(model, BacklashMesh) or getattr(model, "level", "") == "eq39"


def _details(texts: Mapping[int, str]) -> dict[str, NDArray[Any]]:
    """Sparse per-point texts as two arrays (storable in a checkpoint .npz)."""
    keys = sorted(texts)
    return {
        "detail_index": np.asarray(keys, np.int64),
        "detail_text": np.asarray([texts[k] for k in keys], dtype=str),
    }


def _chunk_task(task: dict[str, Any]) -> dict[str, Any]:
    """Solve one chunk (top-level, picklable: runs in worker processes)."""
    model, speeds, solver = task["model"], task["speeds"], task["solver"]
    opts = task["options"]
    if solver == "fast":
        from ..solvers.fast.engine import steady_fields

        ss = steady_fields(
            model,
            speeds,
            task["initial_state"],
            opts.get("max_periods", 3000),
            opts.get("tol", 1e-11),
        )
        out = {f: ss[f] for f in FIELDS if f != "periods"}
        out["periods"] = np.full(speeds.size, math.nan)
        out["settled"] = ss["settled"]
        out["unstable"] = ss["unstable"]
        out["status"] = ss["status"]
        out["method"] = ss["method"]
        return {**out, **_details(ss["details"])}
    rows = []
    y = task["initial_state"]
    for sp in speeds:
        r = settle(model, float(sp), y if task["continue"] else None, **opts)
        if task["continue"] and np.all(np.isfinite(r["state"])):
            y = r["state"]
        rows.append(r)
    F = model.mesh_force
    out = {}
    for f in (
        "rms",
        "mean",
        "peak_to_peak",
        "max_mesh_force",
        "min_mesh_force",
        "contact_loss_fraction",
        "back_contact_fraction",
        "periods",
    ):
        out[f] = np.array([float(r[f]) if f in r else math.nan for r in rows])
    out["dynamic_factor"] = out["max_mesh_force"] / F if F else np.full(speeds.size, math.nan)
    out["multiplier"] = np.full(speeds.size, math.nan)
    out["impacts_per_period"] = np.full(speeds.size, math.nan)
    out["x0"] = np.array([float(r["state"][0]) for r in rows])
    out["v0"] = np.array([float(r["state"][1]) for r in rows])
    out["settled"] = np.array([bool(r["settled"]) for r in rows])
    out["unstable"] = np.zeros(speeds.size, bool)
    # "settled after n periods" follows from the code and `periods`; the rest is free text
    out["status"] = np.array(
        [
            st.NUMERICAL_SETTLED if r["settled"] else
            (st.NUMERICAL_FAILED if r["message"].startswith("failed") else st.NUMERICAL_NOT_SETTLED)
            for r in rows
        ],
        np.int64,
    )  # fmt: skip
    out["method"] = "period-by-period integration"
    texts = {i: r["message"] for i, r in enumerate(rows) if not r["settled"]}
    return {**out, **_details(texts)}


def sweep(
    model: Any,
    speeds: ArrayLike,
    *,
    solver: str | None = None,
    direction: Direction = "up",
    executor: object = "serial",
    workers: int | None = None,
    chunk_size: int | None = None,
    checkpoint: str | None = None,
    initial_state: ArrayLike | None = None,
    progress: Callable[[int, int], None] | None = None,
    **options: Any,
) -> SweepResult:
    """Steady state of *model* at every pinion speed in *speeds* [rad/s].

    Parameters
    ----------
    model
        A one-DOF mesh model (GeneralMesh, KuboMesh, ElasticMesh, LoadedTEMesh,
        ConstantCoefficientMesh, LoadDependentMesh, BacklashMesh).
    speeds
        Pinion speeds [rad/s] (> 0, finite, any order; sorted by ``direction``).
    solver
        ``"fast"`` (default when it supports the model) or ``"numerical"``.
    direction
        ``"up"`` (increasing speed) or ``"down"``; nonlinear models continue each point from
        the previous one along this direction.
    executor, workers
        See :mod:`geardyn.sweep.executors` (serial, processes, Dask). The executor is opened
        once for the whole sweep.
    chunk_size
        Points per task (and per checkpoint file). Default: the fast solver runs all points
        in one kernel call (serial, no checkpoint), 64 per chunk with a checkpoint, one chunk
        per worker on an executor; the numerical solver 4 per chunk.
    checkpoint
        A directory: finished chunks are stored there and reused by a rerun.
    initial_state
        (ξ, ξ') of the first point (continuation sweeps).
    progress
        ``progress(done, total)`` called as chunks finish (e.g. a tqdm update).
    **options
        Passed to the point solver: for "fast" ``max_periods``, ``tol``; for "numerical"
        ``max_periods``, ``tol``, ``rtol``, ``samples``.
    """
    s = chk.speeds("speeds", speeds).copy()
    chk.choice("direction", direction, ("up", "down"))
    check_executor(executor)
    if isinstance(model, TorsionalModel):
        raise UnsupportedModelError(
            "sweeps run on one-DOF models; sweep the two-DOF model through its reduced "
            "GeneralMesh (mass = the pair's equivalent mass M, mesh_force = its F, the same "
            "stiffness and TE: the same ξ, docs/theory.md § 2) or solve() it speed by speed"
        )
    if not callable(getattr(model, "system", None)):
        raise UnsupportedModelError(f"{type(model).__name__} is not a mesh model")
    if solver is None:
        solver = "fast" if SOLVERS["fast"].unsupported(model) is None else "numerical"
    if solver not in ("fast", "numerical"):
        raise InputError(f"solver must be 'fast' or 'numerical' for a sweep (got {solver!r})")
    if solver == "fast":
        reason = SOLVERS["fast"].unsupported(model)
        if reason is not None:
            raise UnsupportedModelError(f"the fast sweep does not support this model: {reason}")
    allowed = {
        "fast": {"max_periods", "tol"},
        "numerical": {"max_periods", "tol", "rtol", "samples"},
    }[solver]
    unknown = sorted(set(options) - allowed)
    if unknown:
        raise InputError(
            f"unknown sweep option(s) {unknown} for solver {solver!r}; allowed: {sorted(allowed)}"
        )
    if solver == "fast":
        if "max_periods" in options:
            chk.integer("max_periods", options["max_periods"], minimum=1)
        if "tol" in options:
            chk.positive("tol", options["tol"], hint="a relative tolerance such as 1e-11")
    order = np.argsort(s, kind="stable")
    if direction == "down":
        order = order[::-1]
    s = s[order]
    cont = _continuation(model)
    size = _chunk_size(chunk_size, solver, executor, workers, checkpoint, cont, s.size)
    chunks = [s[i : i + size] for i in range(0, s.size, size)]
    from ..solvers.fast.engine import check_state

    y0 = check_state(initial_state)
    store = None
    if checkpoint is not None:
        key = fingerprint(
            CHUNK_FORMAT,
            repr(model),
            s,
            solver,
            sorted(options.items()),
            direction,
            size,
            None if y0 is None else y0,
        )
        store = Checkpoint(checkpoint, key, CHUNK_FORMAT)
    t0 = time.perf_counter()
    results: list[dict[str, Any] | None] = [None] * len(chunks)
    if store is not None:
        for i in store.finished(len(chunks)):
            results[i] = store.load(i)
    done = sum(r is not None for r in results)
    if progress:
        progress(done, len(chunks))

    def record(i: int, r: dict[str, Any]) -> None:
        nonlocal done
        results[i] = r
        if store is not None:
            store.save(i, r)
        done += 1
        if progress:
            progress(done, len(chunks))

    base = {"model": model, "solver": solver, "options": options, "continue": cont}
    todo = [i for i, r in enumerate(results) if r is None]
    with session(executor if todo else "serial", workers) as ex:
        if cont:
            # a continuation chain is sequential: chunks run in order, each from the last state
            state = y0
            for i, ch in enumerate(chunks):
                if results[i] is None:
                    task = {**base, "speeds": ch, "initial_state": state}
                    record(i, ex.map(_chunk_task, [task])[0])
                r = results[i]
                assert r is not None
                last = np.array([r["x0"][-1], r["v0"][-1]])
                if np.all(np.isfinite(last)):
                    state = last
        else:
            tasks = [{**base, "speeds": chunks[i], "initial_state": None} for i in todo]
            ex.map(_chunk_task, tasks, lambda k, r: record(todo[k], r))
    done_results = [r for r in results if r is not None]
    if len(done_results) == 1:
        merged = {f: np.asarray(done_results[0][f]) for f in (*FIELDS, *FLAGS, "status")}
    else:
        merged = {
            f: np.concatenate([np.asarray(r[f]) for r in done_results])
            for f in (*FIELDS, *FLAGS, "status")
        }
    details: dict[int, str] = {}
    offset = 0
    for r in done_results:
        for k, text in zip(
            np.asarray(r.get("detail_index", ()), np.int64).tolist(),
            np.asarray(r.get("detail_text", ()), str).tolist(),
            strict=True,
        ):
            details[offset + k] = text
        offset += np.asarray(r["rms"]).size
    kwargs: dict[str, Any] = {f: np.asarray(merged[f], float) for f in FIELDS}
    method = str(done_results[0].get("method", "")) if done_results else ""
    return SweepResult(
        speeds=s,
        direction=direction,
        solver=solver,
        status=np.asarray(merged["status"], np.int64),
        method=method,
        details=details,
        max_periods=options.get("max_periods", 3000 if solver == "fast" else 400),
        nominal_force=float(model.mesh_force),
        teeth_pinion=int(model.teeth_pinion),
        model=type(model).__name__,
        wall_time=time.perf_counter() - t0,
        executor=describe(executor),
        settled=np.asarray(merged["settled"], bool),
        unstable=np.asarray(merged["unstable"], bool),
        **kwargs,
    )


def _chunk_size(
    given: int | None,
    solver: str,
    executor: object,
    workers: int | None,
    checkpoint: str | None,
    continuation: bool,
    n: int,
) -> int:
    """Points per chunk (see :func:`sweep`): as few chunks as the purpose needs."""
    if given is not None:
        return chk.integer("chunk_size", given, minimum=1)
    if solver == "numerical":
        return 4
    if checkpoint is not None or (continuation and executor != "serial"):
        return 64
    if executor == "serial":
        return max(1, n)
    import os

    parts = workers or max(1, os.cpu_count() or 1)
    return max(1, math.ceil(n / parts))
