"""The fast engine: periodic steady states computed directly, vectorised over points.

* linear levels with a piecewise-constant stiffness (rectangular, tables of kind "previous"):
  the exact period map, its fixed point and the metrics in closed form (:mod:`._linear`),
  all points in one compiled call (large batches: in blocks on several threads);
* linear levels with a smooth stiffness: the period map by Gauss collocation of high order
  (:mod:`._hill`), its fixed point and the metrics, all points in one compiled call;
* :class:`~geardyn.models.BacklashMesh`: event-driven exact propagation with shooting
  (:mod:`._backlash`), continued from point to point so that up and down sweeps follow their
  own branch (jumps, hysteresis).

Nothing here integrates hundreds of transient periods: that is where the speed comes from.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ... import _checks as chk
from ...errors import InputError, UnsupportedModelError
from ...models import BacklashMesh
from ...models._common import mesh_periods
from . import status as st
from .prepare import LinearArrays, phasors, prepare, te_series
from .status import messages

FloatArray = NDArray[np.float64]
TWO_PI = 2.0 * math.pi


@dataclass(frozen=True, slots=True, kw_only=True)
class SteadyState:
    """Steady-state metrics per point (arrays of the shape of ``speeds``).

    Attributes
    ----------
    speeds
        Pinion speeds [rad/s].
    rms, mean, peak_to_peak
        DTE statistics over one period of the steady state [m] (RMS about the mean).
    max_mesh_force, min_mesh_force
        Extremes of the dynamic mesh force [N].
    dynamic_factor
        max_mesh_force / F.
    multiplier
        Largest Floquet multiplier modulus of the period map, per mesh period (> 1:
        parametrically unstable for the linear model, whose periodic solution then exists
        but is never reached).
    unstable
        multiplier > 1 by more than the round-off bound of the monodromy (linear models;
        :func:`geardyn.solvers.fast._kernels.multiplier`).
    contact_loss_fraction, back_contact_fraction
        Fraction of the period with the teeth apart / in back-flank contact (backlash model;
        0 otherwise). A linear model whose mesh force turns negative is flagged by
        ``min_mesh_force < 0`` instead.
    impacts_per_period
        Number of re-contacts per excitation period (backlash model).
    settled
        The steady state was found (for the linear engine always, unless singular).
    order
        1 for a period-1 response, k for a subharmonic of order k, 0 when not settled.
    status
        Per point: a code of :mod:`.status` (how the steady state was obtained, or why not);
        ``message`` gives the sentences.
    x0, v0
        State (ξ, ξ') at ψ = 0 of the steady state (the continuation state).
    """

    speeds: FloatArray
    rms: FloatArray
    mean: FloatArray
    peak_to_peak: FloatArray
    max_mesh_force: FloatArray
    min_mesh_force: FloatArray
    dynamic_factor: FloatArray
    multiplier: FloatArray
    unstable: NDArray[np.bool_]
    contact_loss_fraction: FloatArray
    back_contact_fraction: FloatArray
    impacts_per_period: FloatArray
    settled: NDArray[np.bool_]
    order: NDArray[np.int64]
    status: NDArray[np.int64]
    x0: FloatArray
    v0: FloatArray
    note: str = ""
    method: str = ""
    details: Mapping[int, str] = field(default_factory=dict)
    max_periods: int | None = None
    crossings: tuple[FloatArray, ...] = field(default_factory=tuple)

    def __post_init__(self) -> None:
        chk.freeze_arrays(self)
        object.__setattr__(self, "details", MappingProxyType(dict(self.details)))

    @property
    def message(self) -> tuple[str, ...]:
        """Per point: how the steady state was obtained, or why it was not."""
        return messages(
            self.status, method=self.method, details=self.details, max_periods=self.max_periods
        )


def _single(a: Any, dtype: Any = float) -> NDArray[Any]:
    """A writable contiguous copy with a leading axis of one parameter set."""
    return np.array(np.asarray(a, dtype)[None], dtype=dtype)


def run_linear(
    M: ArrayLike,
    c: ArrayLike,
    F: ArrayLike,
    e0: ArrayLike,
    S: ArrayLike,
    A: ArrayLike,
    B: ArrayLike,
    amp: ArrayLike,
    arrays: LinearArrays,
    rates: ArrayLike,
    sets: ArrayLike,
) -> FloatArray:
    """The compiled linear kernel on P points (parameter set sets[p] at mesh frequency
    rates[p]): outputs (P, N_OUT) of :mod:`._linear`; runs threaded for large batches."""
    from . import _linear

    r = np.array(rates, float).ravel()
    out = np.empty((r.size, _linear.N_OUT))
    args = (
        np.array(M, float).ravel(),
        np.array(c, float).ravel(),
        np.array(F, float).ravel(),
        np.array(e0, float).ravel(),
        np.array(S, float),
        np.array(A, float),
        np.array(B, float),
        np.array(amp, float).reshape(np.size(M), -1),
        np.array(arrays.dpsi, float),
        np.array(arrays.nu, float),
        np.array(arrays.Z),
        np.array(arrays.R),
        r,
        np.array(sets, np.int64).ravel(),
        out,
    )
    memo = _REUSE.get()
    key = _key(args[:-1]) if memo is not None else b""
    if memo and key in memo:
        return memo[key].copy()
    if r.size >= PARALLEL_POINTS and threads() > 1:
        _on_threads(args, threads())
    else:
        _linear.linear_batch(*args)
    if memo is not None and len(memo) < _REUSE_CALLS:
        memo[key] = out.copy()
    return out


def _on_threads(args: tuple[Any, ...], workers: int) -> None:
    """The linear kernel on blocks of points (4 per thread, for balance: low speeds cost
    more) run by *workers* Python threads: the kernel releases the GIL, so the blocks run
    in parallel. Each point is computed by the same compiled code as in one call, so the
    numbers are the same bit for bit; and no second kernel is compiled for it."""
    from concurrent.futures import ThreadPoolExecutor

    from . import _linear

    shared, (rates, sets, out) = args[:12], args[12:]
    blocks = min(rates.size, 4 * workers)
    edges = [b * rates.size // blocks for b in range(blocks + 1)]

    def block(b: int) -> None:
        lo, hi = edges[b], edges[b + 1]
        _linear.linear_batch(*(*shared, rates[lo:hi], sets[lo:hi], out[lo:hi]))

    with ThreadPoolExecutor(max_workers=workers, thread_name_prefix="geardyn-linear") as ex:
        list(ex.map(block, range(blocks)))  # list(): a block's exception is raised here


_REUSE: ContextVar[dict[bytes, FloatArray] | None] = ContextVar("linear_reuse", default=None)
_REUSE_CALLS = 4
"""Kernel calls kept by :func:`reusing_linear_rows` (a sweep up and down: two)."""


@contextmanager
def reusing_linear_rows() -> Iterator[None]:
    """Within this context a linear kernel call with the same inputs as an earlier one (of
    the first few) returns a copy of its outputs instead of computing them again.

    For a study that sweeps a linear mesh and then its contact-loss model on the same speeds
    (``sweep.contact_loss = "resolve"``): that model's in-contact orbits are the linear ones,
    the same kernel call (:func:`contact_arrays`). Off by default, so that repeated calls (a
    benchmark) always compute.

    Examples
    --------
    >>> from geardyn.models import BacklashMesh, KuboMesh
    >>> from geardyn.stiffness import RectangularStiffness
    >>> from geardyn.sweep import sweep
    >>> mesh = dict(mass=0.74, mesh_force=3333.0, teeth_pinion=28, damping_ratio=0.05,
    ...             stiffness=RectangularStiffness(single_pair_stiffness=2.5e8,
    ...                                            contact_ratio=1.6))
    >>> speeds = [20.0, 40.0, 60.0]  # rad/s: the teeth stay in contact
    >>> with reusing_linear_rows():
    ...     linear = sweep(KuboMesh(**mesh), speeds)
    ...     contact = sweep(BacklashMesh(**mesh, backlash=1e-3), speeds)  # reuses the rows
    >>> bool(np.all(contact.rms == linear.rms)), contact.message[0][:34]
    (True, 'period-1 steady state in drive con')
    """
    token = _REUSE.set({})
    try:
        yield
    finally:
        _REUSE.reset(token)


def _key(arrays: tuple[NDArray[Any], ...]) -> bytes:
    """A digest of the kernel's inputs: shapes, types and every byte."""
    import hashlib

    h = hashlib.blake2b(digest_size=20)
    for a in arrays:
        h.update(f"{a.dtype.str}{a.shape}".encode())
        h.update(np.ascontiguousarray(a).tobytes())
    return h.digest()


PARALLEL_POINTS = 5000
"""Batches at least this large run on several threads; smaller ones in one call. Two threads
against one on this project's 2-core machine (12-24, medians, three rounds, README KuboMesh):
1.3–1.7× at 5,000 points, 1.5–1.7× at 10,000, 1.8× at 20,000; at 2,000 anywhere from 0.5 to
1.4× (a loaded machine), below 1,000 slower."""


def threads() -> int:
    """Threads for a large batch: NUMBA_NUM_THREADS (numba's setting, honoured here too), else
    the CPUs this process may run on (numba's default: the affinity mask, as under taskset, a
    cpuset or a batch scheduler), else the CPU count."""
    import os

    env = os.environ.get("NUMBA_NUM_THREADS")
    if env and env.isdigit():
        return int(env)
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # no affinity mask on this platform
        return os.cpu_count() or 1


def linear_batch(arrays: LinearArrays, rates: ArrayLike) -> FloatArray:
    """Kernel outputs (P, N_OUT) of one model at the mesh frequencies *rates* [rad/s]."""
    a = arrays
    r = np.asarray(rates, float).ravel()
    return run_linear(
        [a.mass],
        [a.damping],
        [a.force],
        [a.e0],
        _single(a.S),
        _single(a.A),
        _single(a.B),
        _single(a.amp),
        a,
        r,
        np.zeros(r.size, np.int64),
    )


def check_speeds(speeds: ArrayLike) -> FloatArray:
    """A non-empty, finite, positive speed grid [rad/s]."""
    return chk.speeds("speeds", speeds)


def check_state(initial_state: ArrayLike | None) -> FloatArray | None:
    """None, or the state (ξ [m], ξ' [m/s]) that starts a continuation: two finite numbers."""
    if initial_state is None:
        return None
    y = chk.array1d("initial_state", initial_state, unit="m, m/s")
    if y.size != 2:
        raise InputError(
            f"initial_state must be the two numbers (ξ [m], ξ' [m/s]) of the first point (got "
            f"{y.size} values); e.g. (r.x0[-1], r.v0[-1]) of an earlier sweep r"
        )
    return y


def steady_state(
    model: Any,
    speeds: ArrayLike,
    *,
    initial_state: ArrayLike | None = None,
    max_periods: int = 3000,
    tol: float = 1e-11,
) -> SteadyState:
    """Steady state of *model* at each pinion speed [rad/s] (see the module docstring).

    For the backlash model the points are solved in the given order, each starting from the
    previous point's steady state (continuation): pass speeds increasing for an up sweep,
    decreasing for a down sweep. *initial_state* (ξ, ξ') starts the first point (default the
    static deflection in drive contact).
    """
    s = check_speeds(speeds)
    initial_state = check_state(initial_state)
    max_periods = chk.integer("max_periods", max_periods, minimum=1)
    tol = chk.positive("tol", tol, hint="a relative tolerance such as 1e-11")
    return SteadyState(**steady_fields(model, s, initial_state, max_periods, tol))


def steady_fields(
    model: Any,
    s: FloatArray,
    initial_state: ArrayLike | None,
    max_periods: int,
    tol: float,
) -> dict[str, Any]:
    """The fields of :class:`SteadyState` as plain arrays, for a checked speed grid *s* and
    checked options (the sweep's path: no validation twice, no frozen copies)."""
    if isinstance(model, BacklashMesh):
        return _backlash_sweep(model, s, initial_state, max_periods, tol)
    arrays = prepare(model)
    rates = s * model.teeth_pinion
    L = max(1, round(arrays.period / TWO_PI))
    undamped = arrays.damping == 0.0
    if arrays.piecewise_constant:
        out = linear_batch(arrays, rates)
        return _from_linear(out, s, model.mesh_force, arrays.note, "exact period map", undamped, L)
    from .smooth import steady_rows

    out, fails = steady_rows(model, rates)
    note = "time-domain collocation (smooth stiffness)" + (
        f"; {arrays.note}" if arrays.note else ""
    )
    return _from_linear(
        out, s, model.mesh_force, note, "Gauss collocation", undamped, L, details=fails
    )


def _from_linear(
    out: FloatArray,
    s: FloatArray,
    F: float,
    note: str,
    method: str,
    undamped: bool,
    L: int,
    details: Mapping[int, str] | None = None,
) -> dict[str, Any]:
    ok = np.isfinite(out[:, 0])
    mu_period, tol = out[:, 7], out[:, 10]
    unstable = mu_period > 1.0 + tol
    # the multiplier per mesh period (as floquet_multipliers reports it)
    mu = mu_period ** (1.0 / L) if L > 1 else mu_period
    status = np.where(ok, st.NEUTRAL if undamped else st.OK, st.RESONANT)
    status[ok & unstable] = st.UNSTABLE
    if details:
        status[list(details)] = st.FAILED
    zeros = np.zeros_like(s)
    return dict(  # noqa: C408 - the SteadyState fields, by keyword
        speeds=s,
        rms=out[:, 0],
        mean=out[:, 1],
        peak_to_peak=out[:, 2],
        max_mesh_force=out[:, 5],
        min_mesh_force=out[:, 6],
        dynamic_factor=out[:, 5] / F if F else np.full_like(s, math.nan),
        multiplier=mu,
        unstable=unstable,
        contact_loss_fraction=zeros,
        back_contact_fraction=zeros.copy(),
        impacts_per_period=zeros.copy(),
        settled=ok,
        order=np.where(ok, 1, 0).astype(np.int64),
        status=status.astype(np.int64),
        x0=out[:, 8],
        v0=out[:, 9],
        note=note,
        method=method,
        details=details or {},
    )


def backlash_arrays(model: BacklashMesh) -> dict[str, Any]:
    """Speed-independent kernel inputs of a backlash model."""
    k = model.nominal_stiffness
    if not k.is_piecewise_constant:
        raise UnsupportedModelError(
            "the fast backlash engine needs a piecewise-constant stiffness (rectangular or a "
            "'previous' table); use solver='numerical' for a smooth one"
        )
    if model.smoothing:
        raise UnsupportedModelError(
            "the fast backlash engine solves the exact dead zone; the smoothed law is for the "
            "numerical solver (smoothing=None here)"
        )
    e0, amp, nu, ph, _, note = te_series(model.transmission_error)
    reps = mesh_periods(model.transmission_error)
    segs = [(a, b, K) for a, b, K in k.segments() if b > a]
    psi0 = np.array([a + r * TWO_PI for r in range(reps) for a, _, _ in segs])
    dpsi = np.array([b - a for _ in range(reps) for a, b, _ in segs])
    K = np.array([K for _ in range(reps) for _, _, K in segs])
    return dict(  # noqa: C408 - keyword form reads like the kernel signature
        M=model.mass,
        c=model.damping,
        F=model.mesh_force,
        b=model.backlash,
        K=K,
        psi0=psi0,
        dpsi=dpsi,
        e0=e0,
        amp=amp,
        nu=nu,
        ph=ph,
        note=note,
    )


def contact_arrays(a: Mapping[str, Any]) -> LinearArrays:
    """The linear kernel's inputs of the backlash mesh in drive-flank contact (S = B = K_j,
    A = F: ξ_lin = ξ − b, see :mod:`._bsweep`) from :func:`backlash_arrays` output *a*."""
    K = np.asarray(a["K"], float)
    psi0, dpsi = np.asarray(a["psi0"], float), np.asarray(a["dpsi"], float)
    nu, ph = np.asarray(a["nu"], float), np.asarray(a["ph"], float)
    Z, R = phasors(psi0, dpsi, nu, ph)
    return LinearArrays(
        mass=float(a["M"]),
        damping=float(a["c"]),
        force=float(a["F"]),
        S=K,
        A=np.full_like(K, float(a["F"])),
        B=K,
        psi0=psi0,
        dpsi=dpsi,
        e0=float(a["e0"]),
        amp=np.asarray(a["amp"], float),
        nu=nu,
        ph=ph,
        period=float(np.sum(dpsi)),
        note=a["note"],
        piecewise_constant=True,
        Z=Z,
        R=R,
    )


def _default_start(model: BacklashMesh, initial_state: ArrayLike | None) -> bool:
    """Does the sweep start from the model's default state, at rest in drive contact (then
    its first in-contact orbit may come from the linear kernel, see :mod:`._bsweep`)?"""
    return (
        initial_state is None
        and model.initial_displacement is None
        and model.initial_velocity == 0.0
    )


def _backlash_sweep(
    model: BacklashMesh,
    s: FloatArray,
    initial_state: ArrayLike | None,
    max_periods: int,
    tol: float,
) -> dict[str, Any]:
    from . import _backlash, _bsweep

    a = backlash_arrays(model)
    if initial_state is None:
        te = model.transmission_error
        x, v = model._x0(0.0 if te is None else float(te(0.0))), model.initial_velocity
    else:
        y = np.asarray(initial_state, float).ravel()
        x, v = float(y[0]), float(y[1])
    rates = np.ascontiguousarray(s * model.teeth_pinion)
    o = np.empty((s.size, _backlash.N_OUT_B))
    cross = np.empty((s.size, _backlash.MAX_CROSS))
    codes = np.empty(s.size, np.int64)
    # the in-contact orbits in closed form (the kernel certifies each before it uses it)
    lin = linear_batch(contact_arrays(a), rates)
    _bsweep.backlash_sweep(
        a["M"], a["c"], a["F"], a["b"], rates,
        np.ascontiguousarray(a["K"], float), np.ascontiguousarray(a["psi0"], float),
        np.ascontiguousarray(a["dpsi"], float), a["e0"], np.array(a["amp"], float),
        np.array(a["nu"], float), np.array(a["ph"], float), x, v, max_periods, tol,
        lin, _default_start(model, initial_state), o, cross, codes,
    )  # fmt: skip
    crossings = tuple(
        cross[i, : int(min(o[i, 14], _backlash.MAX_CROSS))].copy() for i in range(s.size)
    )
    # kernel codes: 0 shooting, 1 marching, 2..8 subharmonic order, 9 undamped, −1 not settled,
    # −2 the certified in-contact orbit
    status = np.where(codes >= 0, codes + st.BACKLASH_SHOOTING, st.NOT_SETTLED).astype(np.int64)
    status[codes == _bsweep.IN_CONTACT] = st.BACKLASH_IN_CONTACT
    settled = (codes >= 0) | (codes == _bsweep.IN_CONTACT)
    status_order = o[:, 15].astype(np.int64)
    # the orbit's monodromy spans order·L mesh periods: report the multiplier per mesh period
    n_mesh = max(1, round(float(np.sum(a["dpsi"])) / TWO_PI))
    mu_mesh = np.power(o[:, 7], 1.0 / (np.maximum(status_order, 1) * n_mesh))
    F = model.mesh_force
    return dict(  # noqa: C408 - the SteadyState fields, by keyword
        speeds=s,
        rms=o[:, 0],
        mean=o[:, 1],
        peak_to_peak=o[:, 2],
        max_mesh_force=o[:, 5],
        min_mesh_force=o[:, 6],
        dynamic_factor=o[:, 5] / F if F else np.full_like(s, math.nan),
        multiplier=mu_mesh,
        unstable=np.zeros(s.size, bool),
        contact_loss_fraction=o[:, 10],
        back_contact_fraction=o[:, 11],
        impacts_per_period=o[:, 13],
        settled=settled,
        order=np.where(settled, status_order, 0),
        status=status,
        x0=o[:, 8],
        v0=o[:, 9],
        note=a["note"],
        method="event-driven exact propagation",
        details={},
        max_periods=max_periods,
        crossings=crossings,
    )
