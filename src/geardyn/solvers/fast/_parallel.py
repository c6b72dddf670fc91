"""The linear kernel on numba's threads, for large batches (Monte Carlo, long sweeps).

Imported (and compiled, or loaded from the cache) only when a batch reaches
:data:`geardyn.solvers.fast.engine.PARALLEL_POINTS` points: below that, starting the threads
costs more than they save, and on a loaded machine two threads can be slower than one.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ._freshness import refresh
from ._linear import run_points

refresh(__name__)  # before the kernels below compile or load

_SIG = (
    "void(f8[::1], f8[::1], f8[::1], f8[::1], f8[:, ::1], f8[:, ::1], f8[:, ::1], f8[:, ::1], "
    "f8[::1], f8[::1], c16[:, ::1], c16[:, ::1], f8[::1], i8[::1], f8[:, ::1], i8)"
)


@nb.njit(_SIG, cache=True, parallel=True, error_model="numpy")
def linear_batch_parallel(
    M: np.ndarray,
    c: np.ndarray,
    F: np.ndarray,
    e0: np.ndarray,
    S: np.ndarray,
    A: np.ndarray,
    B: np.ndarray,
    amp: np.ndarray,
    dpsi: np.ndarray,
    nu: np.ndarray,
    Z: np.ndarray,
    R: np.ndarray,
    rates: np.ndarray,
    sets: np.ndarray,
    out: np.ndarray,
    blocks: int,
) -> None:
    """:func:`geardyn.solvers.fast._linear.linear_batch` split into *blocks* blocks of points
    run on the threads (:func:`geardyn.solvers.fast._linear.run_points` each)."""
    P = rates.size
    blocks = max(1, min(P, blocks))
    for blk in nb.prange(blocks):
        run_points(
            blk * P // blocks, (blk + 1) * P // blocks,
            M, c, F, e0, S, A, B, amp, dpsi, nu, Z, R, rates, sets, out,
        )  # fmt: skip
