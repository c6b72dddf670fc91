"""Compiled pieces of the continuation (numba, cached on disk, compiled on first use).

Everything here is built on the exact one-period propagation of the fast engine,
``geardyn.solvers.fast._backlash._period`` (crossings of δ = ±b located to round-off, the exact
monodromy factor of every piece), called with the same inputs as ``backlash_point``. What this
module adds:

* :func:`evaluate` — the n-period map P^n(y; p), its exact Jacobian (the product of the
  per-period monodromies; the vector field is continuous across δ = ±b, so every saltation
  matrix is the identity, ``docs/theory.md § 12.1``) and its derivative along a direction of
  the kernel parameters by central differences (``docs/theory.md § 12.2``);
* :func:`metrics` — the steady-state metrics over the n periods of an orbit;
* :func:`march` — Poincaré samples once per excitation period and the Benettin sum of the
  largest Lyapunov exponent with the exact tangent map (``docs/theory.md § 12.5``);
* :func:`basin_batch` — many starts marched until each is within a tolerance of a known
  attractor (basins of attraction), in parallel over the starts.

The harmonic amplitudes of the particular solution in contact (``hre``, ``him``) and the
sampling frequency are the fast engine's (``_backlash.contact_amplitudes``), the orbit metrics
its own (``_backlash.orbit``); a test checks that the period map reproduces the engine's steady
states.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from ..solvers.fast._backlash import MAX_CROSS, N_OUT_B, _period, contact_amplitudes, orbit
from ..solvers.fast._freshness import refresh
from ..solvers.fast._kernels import compose

refresh(__name__)  # before the kernels below compile or load

N_METRICS = 11
"""rms, mean, ptp, x_max, x_min, f_max, f_min, loss fraction, back fraction, impacts per
excitation period, crossings over the orbit."""


@nb.njit(cache=True)
def _map(
    order: int,
    M: float,
    c: float,
    F: float,
    b: float,
    rate: float,
    K: np.ndarray,
    psi0: np.ndarray,
    dpsi: np.ndarray,
    e0: float,
    amp: np.ndarray,
    nu: np.ndarray,
    ph: np.ndarray,
    x: float,
    v: float,
    acc: np.ndarray,
    cross: np.ndarray,
    mid: int,
    mid_state: np.ndarray,
) -> tuple[float, float, float, float, float, float, int]:
    """P^order(x, v): end state, Jacobian (row-major) and the number of crossings; the
    state after *mid* periods goes to *mid_state*."""
    hre, him, wf = contact_amplitudes(K, M, c, rate, amp, nu, ph)
    p00, p01, p10, p11 = 1.0, 0.0, 0.0, 1.0
    ncross = 0
    for q in range(order):
        if q == mid:
            mid_state[0] = x
            mid_state[1] = v
        x, v, a00, a01, a10, a11, nc = _period(
            M, c, F, b, rate, K, psi0, dpsi, e0, amp, nu, ph, hre, him, wf, x, v, False, acc, cross
        )
        ncross += nc
        p00, p01, p10, p11 = compose(a00, a01, a10, a11, p00, p01, p10, p11)
    return x, v, p00, p01, p10, p11, ncross


@nb.njit(cache=True)
def evaluate(
    order: int,
    M: float,
    c: float,
    F: float,
    b: float,
    rate: float,
    K: np.ndarray,
    psi0: np.ndarray,
    dpsi: np.ndarray,
    e0: float,
    amp: np.ndarray,
    nu: np.ndarray,
    ph: np.ndarray,
    x: float,
    v: float,
    dc: float,
    dF: float,
    db: float,
    drate: float,
    dK: np.ndarray,
    damp: np.ndarray,
    h: float,
    mid: int,
    out: np.ndarray,
) -> None:
    """P^order at (x, v), its Jacobian and its parameter derivative, in *out*.

    out = [Px, Pv, J00, J01, J10, J11, dPx/dλ, dPv/dλ, n_cross, x_mid, v_mid] with
    (x_mid, v_mid) the state after *mid* periods. The parameters move along
    (dc, dF, db, drate, dK, damp) per unit of λ; the derivative is the central difference
    with step *h* (in λ); no derivative is computed when h == 0.
    """
    acc = np.zeros(11)
    cross = np.empty(1)
    ms = np.zeros(2)
    px, pv, j00, j01, j10, j11, nc = _map(
        order, M, c, F, b, rate, K, psi0, dpsi, e0, amp, nu, ph, x, v, acc, cross, mid, ms
    )
    out[0], out[1], out[2], out[3], out[4], out[5] = px, pv, j00, j01, j10, j11
    out[8] = nc
    out[9], out[10] = ms[0], ms[1]
    out[6] = 0.0
    out[7] = 0.0
    if h == 0.0:
        return
    for sgn in (1.0, -1.0):  # central difference along the parameter direction
        e = sgn * h
        xs, vs, _, _, _, _, _ = _map(
            order,
            M,
            c + e * dc,
            F + e * dF,
            b + e * db,
            rate + e * drate,
            K + e * dK,
            psi0,
            dpsi,
            e0,
            amp + e * damp,
            nu,
            ph,
            x,
            v,
            acc,
            cross,
            -1,
            ms,
        )
        out[6] += sgn * xs / (2.0 * h)
        out[7] += sgn * vs / (2.0 * h)


@nb.njit(cache=True)
def metrics(
    order: int,
    M: float,
    c: float,
    F: float,
    b: float,
    rate: float,
    K: np.ndarray,
    psi0: np.ndarray,
    dpsi: np.ndarray,
    e0: float,
    amp: np.ndarray,
    nu: np.ndarray,
    ph: np.ndarray,
    x: float,
    v: float,
    out: np.ndarray,
) -> None:
    """Steady-state metrics of the orbit through (x, v) over *order* periods (see
    :data:`N_METRICS`), accumulated by the engine's own quadrature of each piece."""
    hre, him, wf = contact_amplitudes(K, M, c, rate, amp, nu, ph)
    o = np.empty(N_OUT_B)
    orbit(
        order, M, c, F, b, rate, K, psi0, dpsi, e0, amp, nu, ph, hre, him, wf, x, v, True, o,
        np.empty(MAX_CROSS),
    )  # fmt: skip
    out[0:7] = o[0:7]  # rms, mean, ptp, x_max, x_min, f_max, f_min
    out[7], out[8], out[9], out[10] = o[10], o[11], o[13], o[14]


@nb.njit(cache=True)
def metrics_batch(
    order: int,
    M: np.ndarray,
    c: np.ndarray,
    F: np.ndarray,
    b: np.ndarray,
    rate: np.ndarray,
    K: np.ndarray,
    psi0: np.ndarray,
    dpsi: np.ndarray,
    e0: float,
    amp: np.ndarray,
    nu: np.ndarray,
    ph: np.ndarray,
    x: np.ndarray,
    v: np.ndarray,
) -> np.ndarray:
    """:func:`metrics` for P points (per-point scalars, K[P, nseg], amp[P, nh])."""
    P = x.size
    out = np.empty((P, N_METRICS))
    for i in range(P):
        metrics(
            order,
            M[i],
            c[i],
            F[i],
            b[i],
            rate[i],
            K[i],
            psi0,
            dpsi,
            e0,
            amp[i],
            nu,
            ph,
            x[i],
            v[i],
            out[i],
        )
    return out


@nb.njit(cache=True)
def march(
    n_transient: int,
    n_record: int,
    M: float,
    c: float,
    F: float,
    b: float,
    rate: float,
    K: np.ndarray,
    psi0: np.ndarray,
    dpsi: np.ndarray,
    e0: float,
    amp: np.ndarray,
    nu: np.ndarray,
    ph: np.ndarray,
    x: float,
    v: float,
    sx: float,
    sv: float,
    samples: np.ndarray,
) -> tuple[float, float, float]:
    """March *n_transient* periods, then record *n_record* Poincaré samples (x, v) in
    *samples* [n_record, 2] while summing ln of the growth of a tangent vector (Benettin with
    the exact tangent map, renormalised every period in the scaled norm x/sx, v/sv).

    Returns (x, v, Σ ln growth over the recorded periods); the largest Lyapunov exponent is
    the sum over the recorded time. The tangent vector starts along (1, 1) scaled and is also
    advanced through the transient, so that it is aligned with the leading direction.
    """
    hre, him, wf = contact_amplitudes(K, M, c, rate, amp, nu, ph)
    acc = np.zeros(11)
    cross = np.empty(1)
    tx, tv = 1.0 / math.sqrt(2.0), 1.0 / math.sqrt(2.0)  # scaled tangent vector
    total = 0.0
    for n in range(n_transient + n_record):
        x, v, a00, a01, a10, a11, _ = _period(
            M, c, F, b, rate, K, psi0, dpsi, e0, amp, nu, ph, hre, him, wf, x, v, False, acc, cross
        )
        if not (math.isfinite(x) and math.isfinite(v)):
            return math.nan, math.nan, math.nan
        # tangent in physical units -> scaled
        px, pv = tx * sx, tv * sv
        qx = a00 * px + a01 * pv
        qv = a10 * px + a11 * pv
        ux, uv = qx / sx, qv / sv
        g = math.sqrt(ux * ux + uv * uv)
        if g == 0.0 or not math.isfinite(g):
            return x, v, -math.inf
        tx, tv = ux / g, uv / g
        if n >= n_transient:
            total += math.log(g)
            samples[n - n_transient, 0] = x
            samples[n - n_transient, 1] = v
    return x, v, total


@nb.njit(cache=True, parallel=True)
def basin_batch(
    M: float,
    c: float,
    F: float,
    b: float,
    rate: float,
    K: np.ndarray,
    psi0: np.ndarray,
    dpsi: np.ndarray,
    e0: float,
    amp: np.ndarray,
    nu: np.ndarray,
    ph: np.ndarray,
    x0: np.ndarray,
    v0: np.ndarray,
    att_x: np.ndarray,
    att_v: np.ndarray,
    att_id: np.ndarray,
    sx: float,
    sv: float,
    radius: float,
    max_periods: int,
    label: np.ndarray,
    periods: np.ndarray,
    final: np.ndarray,
) -> None:
    """March each start (x0[i], v0[i]) until its Poincaré point is within *radius* (scaled
    norm) of one of the attractor points (att_x, att_v) — it is then labelled att_id of that
    point — or *max_periods* have passed (label −1, final state kept for a later look)."""
    hre, him, wf = contact_amplitudes(K, M, c, rate, amp, nu, ph)
    r2 = radius * radius
    na = att_x.size
    for i in nb.prange(x0.size):
        acc = np.zeros(11)
        cross = np.empty(1)
        x, v = x0[i], v0[i]
        lab = -1
        n = 0
        while n < max_periods:
            x, v, _, _, _, _, _ = _period(
                M,
                c,
                F,
                b,
                rate,
                K,
                psi0,
                dpsi,
                e0,
                amp,
                nu,
                ph,
                hre,
                him,
                wf,
                x,
                v,
                False,
                acc,
                cross,
            )
            n += 1
            if not (math.isfinite(x) and math.isfinite(v)):
                lab = -2
                break
            for a in range(na):
                dx = (x - att_x[a]) / sx
                dv = (v - att_v[a]) / sv
                if dx * dx + dv * dv < r2:
                    lab = att_id[a]
                    break
            if lab >= 0:
                break
        label[i] = lab
        periods[i] = n
        final[i, 0] = x
        final[i, 1] = v
