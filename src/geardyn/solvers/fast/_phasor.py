"""Samples of a backlash piece by recurrence, and one closed-form evaluation of ξ and ε.

Within one piece of :mod:`._backlash` (constant regime and stiffness) the state on a uniform
grid τ_s = s·h follows from exact one-step maps: the homogeneous part of a contact piece by
the transition matrix Φ(h) of :func:`._kernels.transition`, a free piece (M ξ'' + c ξ' = F,
autonomous) by its affine one-step map (carried as ξ − x_a, so that its rounding scales with
the motion, not with ξ), and every harmonic of the TE and of the particular solution by the
phasor z_k = e^{iν_k ψ}, rotated by e^{iν_k·rate·h} per step. One phasor per harmonic serves
both ε = e0 + Σ Im(a_k e^{iφ_k} z_k) and ξ_p = ξ_c + Σ Re(H_k z_k). The recurrence drifts by
about one rounding per step; :func:`exact` resynchronises the sampler from the closed form
every :data:`RESYNC` steps, so a sample agrees with the closed form to a few tens of roundings.

The Gauss nodes of the recorded period sit at the same offsets in every sub-interval of a
piece: :func:`node_table` stores, once per kind of piece, the matrix that maps the sampler
state and phasors at a sub-interval's start to all its nodes (:func:`nodes_at`).

:func:`state_and_te` is the closed form at one instant (for roots, extrema and their
refinement) with one sin/cos per harmonic for both ξ and ε.

The sampler state is one small array *st* (layout below) plus the phasor arrays, all views of
one work array of :func:`._backlash._period`, which allocates nothing per piece.
"""

from __future__ import annotations

import math

import numpy as np
from numba.extending import register_jitable

from ._freshness import refresh
from ._kernels import cs, transition

refresh(__name__)  # before the kernels below compile or load
# inner functions: register_jitable (compiled into the entry kernels, see .warm)

RESYNC = 32
"""Steps between two exact evaluations of the closed form."""

# layout of the sampler state st
_R, _XC, _HX, _HV, _F00, _F01, _F10, _F11 = range(8)
N_ST = 8
XC = _XC


@register_jitable
def free_coeffs(tau: float, M: float, c: float) -> tuple[float, float, float]:
    """(s(τ), g(τ), e^{−2στ}) of the free motion ξ = x_a + v_a s + (F/M) g, ξ' = v_a e + (F/M) s."""
    sig2 = c / M  # 2σ
    u = sig2 * tau
    if abs(u) < 1e-4:
        sn = tau * (1.0 - u / 2.0 + u * u / 6.0 - u * u * u / 24.0)
        gg = tau * tau * (0.5 - u / 6.0 + u * u / 24.0 - u * u * u / 120.0)
    else:
        sn = -math.expm1(-u) / sig2
        gg = (tau - sn) / sig2
    return sn, gg, math.exp(-u)


@register_jitable
def rotations(dpsi: float, nu: np.ndarray, wr: np.ndarray, wi: np.ndarray) -> None:
    """w_k = e^{iν_k·dpsi}, in place."""
    for k in range(nu.size):
        a = nu[k] * dpsi
        wr[k] = math.cos(a)
        wi[k] = math.sin(a)


@register_jitable
def start(
    st: np.ndarray,
    r: int,
    h: float,
    K: float,
    M: float,
    c: float,
    F: float,
    b: float,
    e0: float,
    x: float,
    v: float,
    hx: float,
    hv: float,
) -> None:
    """Set up the one-step map of a piece of regime r from (x, v) (homogeneous part (hx, hv))."""
    st[_R] = r
    st[_HX], st[_HV] = hx, hv
    if r != 0:
        st[_XC] = (F + r * K * b + K * e0) / K
    else:
        st[_XC] = x  # apart, the sampler carries ξ − x_a (its rounding scales with the motion)
    one_step(st[_F00:], r, h, K, M, c, F)


@register_jitable
def one_step(m: np.ndarray, r: int, h: float, K: float, M: float, c: float, F: float) -> None:
    """m[:4] = the map over h: Φ(h) in contact, (s(h), g(h), e^{−2σh}, F/M) apart."""
    if r != 0:
        m[0], m[1], m[2], m[3] = transition(K, M, c, h)
    else:
        sn, gg, e = free_coeffs(h, M, c)
        m[0], m[1], m[2], m[3] = sn, gg, e, F / M


@register_jitable
def exact(
    st: np.ndarray,
    tau: float,
    psi: float,
    K: float,
    M: float,
    c: float,
    F: float,
    nu: np.ndarray,
    zr: np.ndarray,
    zi: np.ndarray,
    xs: float,
    vs: float,
) -> tuple[float, float]:
    """Resynchronise at τ into the piece (phase ψ): phasors and the sampler state from the
    closed form: the homogeneous part in contact, (ξ − x_a, ξ') apart, where (xs, vs) = (x_a,
    v_a) is the piece's initial state."""
    for k in range(nu.size):
        a = nu[k] * psi
        zr[k] = math.cos(a)
        zi[k] = math.sin(a)
    if st[_R] != 0:
        sigma = 0.5 * c / M
        w2 = K / M
        C, Sn = cs(w2 - sigma * sigma, sigma, tau)
        hx, hv = st[_HX], st[_HV]
        return hx * C + (hv + sigma * hx) * Sn, hv * C - (w2 * hx + sigma * hv) * Sn
    sn, gg, e = free_coeffs(tau, M, c)
    f = F / M
    return vs * sn + f * gg, vs * e + f * sn


@register_jitable
def step(st: np.ndarray, p: float, q: float) -> tuple[float, float]:
    """One step of the sampler state (p, q)."""
    return apply(st[_R] != 0, st[_F00], st[_F01], st[_F10], st[_F11], p, q)


@register_jitable
def apply(
    contact: bool, m0: float, m1: float, m2: float, m3: float, p: float, q: float
) -> tuple[float, float]:
    """The map (m0..m3) of :func:`one_step` applied to the sampler state (p, q)."""
    if contact:
        return m0 * p + m1 * q, m2 * p + m3 * q
    return p + q * m0 + m3 * m1, q * m2 + m3 * m0


@register_jitable
def advance(zr: np.ndarray, zi: np.ndarray, wr: np.ndarray, wi: np.ndarray) -> None:
    """z_k ← z_k·w_k."""
    for k in range(zr.size):
        a, bb = zr[k], zi[k]
        zr[k] = a * wr[k] - bb * wi[k]
        zi[k] = a * wi[k] + bb * wr[k]


@register_jitable
def sample(
    st: np.ndarray,
    p: float,
    q: float,
    rate: float,
    e0: float,
    ar: np.ndarray,
    ai: np.ndarray,
    nu: np.ndarray,
    hre: np.ndarray,
    him: np.ndarray,
    zr: np.ndarray,
    zi: np.ndarray,
) -> tuple[float, float, float, float]:
    """(ξ, ξ', ε, ε') from the sampler state (p, q) and the phasors (ar + i·ai = a e^{iφ})."""
    contact = st[_R] != 0
    x = st[_XC] + p
    v = q
    e = e0
    de = 0.0
    for k in range(nu.size):
        w = nu[k] * rate
        e += ar[k] * zi[k] + ai[k] * zr[k]
        de += w * (ar[k] * zr[k] - ai[k] * zi[k])
        if contact:
            x += hre[k] * zr[k] - him[k] * zi[k]
            v -= w * (hre[k] * zi[k] + him[k] * zr[k])
    return x, v, e, de


NSLOT = 4
"""Node tables kept per period (a period's pieces of equal stiffness, regime and sub-interval
share one: in a period without contact changes, one per kind of stiffness segment)."""


@register_jitable
def slot_size(nq: int, nh: int) -> int:
    """Length of one node table for nq nodes per sub-interval and nh harmonics."""
    return 3 + 2 * nh + 4 + 2 * nh + (3 + 2 * nh) * 3 * nq


@register_jitable
def node_table(
    tabs: np.ndarray,
    r: int,
    h: float,
    nodes: np.ndarray,
    K: float,
    M: float,
    c: float,
    F: float,
    rate: float,
    nu: np.ndarray,
    hre: np.ndarray,
    him: np.ndarray,
    ar: np.ndarray,
    ai: np.ndarray,
) -> np.ndarray:
    """The table of a piece: sub-interval h, node offsets h·nodes, regime r, stiffness K.

    Row layout: key (r, K, h, Re H, Im H); the map over h and its rotations w = e^{iν·rate·h};
    then a matrix A of (3 + 2 nh) rows × 3 nq columns such that the nodes' (ξ − ξ_c, ξ', ε − e0)
    are A·(1, p, p', Re z, Im z) for the sampler state (p, p') and phasors z at the
    sub-interval's start (:func:`nodes_at`): per node q the map over its offset o_q and the
    harmonics H·w_q, iω H·w_q, a e^{iφ}·w_q (w_q = e^{iν·rate·o_q}). Looked up in *tabs*
    (rows 0..NSLOT−1; row NSLOT holds the round-robin counter), computed on a miss.
    """
    nh = nu.size
    nq = nodes.size
    for s in range(NSLOT):
        row: np.ndarray = tabs[s]
        if row[0] != r or row[1] != K or row[2] != h:
            continue
        same = True
        for k in range(nh):
            if row[3 + k] != hre[k] or row[3 + nh + k] != him[k]:
                same = False
                break
        if same:
            return row
    s = int(tabs[NSLOT, 0]) % NSLOT
    tabs[NSLOT, 0] = s + 1
    row = tabs[s]
    row[0], row[1], row[2] = r, K, h
    for k in range(nh):  # a loop, not a slice assignment: that would compile numba's
        row[3 + k] = hre[k]  # shape-mismatch message (string formatting), seconds of compile
        row[3 + nh + k] = him[k]
    o = 3 + 2 * nh
    one_step(row[o:], r, h, K, M, c, F)
    rotations(rate * h, nu, row[o + 4 : o + 4 + nh], row[o + 4 + nh : o + 4 + 2 * nh])
    hm = row[o : o + 4].copy()  # the map over h and its rotations
    hwr, hwi = row[o + 4 : o + 4 + nh], row[o + 4 + nh : o + 4 + 2 * nh]
    o += 4 + 2 * nh
    nc = 3 * nq
    A = row[o : o + (3 + 2 * nh) * nc]
    A[:] = 0.0
    # the Gauss nodes are symmetric, o_{n−1−q} = h − o_q: the second half's maps are
    # Φ(h)·Φ(o_q)⁻¹ (contact; apart, the free map is cheap and computed directly) and its
    # rotations w(h)·conj(w_q)
    maps = np.empty((nq, 4))
    qwr, qwi = np.empty((nq, nh)), np.empty((nq, nh))
    for q in range(nq):
        mq = nq - 1 - q
        m = maps[q]
        if q <= mq:
            oq = 0.5 * h * (nodes[q] + 1.0)
            one_step(m, r, oq, K, M, c, F)
            rotations(rate * oq, nu, qwr[q], qwi[q])
            continue
        if r != 0:
            p = maps[mq]
            det = p[0] * p[3] - p[1] * p[2]
            i00, i01, i10, i11 = p[3] / det, -p[1] / det, -p[2] / det, p[0] / det
            m[0] = hm[0] * i00 + hm[1] * i10
            m[1] = hm[0] * i01 + hm[1] * i11
            m[2] = hm[2] * i00 + hm[3] * i10
            m[3] = hm[2] * i01 + hm[3] * i11
        else:
            one_step(m, r, h - 0.5 * h * (nodes[mq] + 1.0), K, M, c, F)
        for k in range(nh):
            qwr[q, k] = hwr[k] * qwr[mq, k] + hwi[k] * qwi[mq, k]
            qwi[q, k] = hwi[k] * qwr[mq, k] - hwr[k] * qwi[mq, k]
    for q in range(nq):
        m = maps[q]
        if r != 0:  # Φ(o_q) on the homogeneous state
            A[nc + q], A[2 * nc + q] = m[0], m[1]
            A[nc + nq + q], A[2 * nc + nq + q] = m[2], m[3]
        else:  # (ξ − x_a, ξ') → (+ s ξ' + f g, e ξ' + f s)
            sn, gg, e, f = m[0], m[1], m[2], m[3]
            A[q], A[nq + q] = f * gg, f * sn
            A[nc + q], A[2 * nc + q] = 1.0, sn
            A[2 * nc + nq + q] = e
        for k in range(nh):
            wr, wi = qwr[q, k], qwi[q, k]
            w = nu[k] * rate
            re_, im_ = (3 + k) * nc, (3 + nh + k) * nc
            if r != 0:
                xr = hre[k] * wr - him[k] * wi  # H w_q
                xi = hre[k] * wi + him[k] * wr
                A[re_ + q], A[im_ + q] = xr, -xi
                A[re_ + nq + q], A[im_ + nq + q] = -w * xi, -w * xr  # iω H w_q
            cr = ar[k] * wr - ai[k] * wi  # a e^{iφ} w_q: ε gets Im(… z)
            ci = ar[k] * wi + ai[k] * wr
            A[re_ + 2 * nq + q], A[im_ + 2 * nq + q] = ci, cr
    return row


@register_jitable
def nodes_at(
    row: np.ndarray, nq: int, p: float, pv: float, zr: np.ndarray, zi: np.ndarray, out: np.ndarray
) -> None:
    """out[:3 nq] = the nodes' (ξ − ξ_c, ξ', ε − e0) of the sub-interval whose sampler state is
    (p, pv) and phasors z (the table's matrix times (1, p, pv, Re z, Im z))."""
    nh = zr.size
    nc = 3 * nq
    o = 3 + 2 * nh + 4 + 2 * nh
    for col in range(nc):
        out[col] = row[o + col] + p * row[o + nc + col] + pv * row[o + 2 * nc + col]
    for k in range(nh):
        a, bb = zr[k], zi[k]
        ra, rb = o + (3 + k) * nc, o + (3 + nh + k) * nc
        for col in range(nc):
            out[col] += a * row[ra + col] + bb * row[rb + col]


@register_jitable
def base_step(
    row: np.ndarray, contact: bool, p: float, pv: float, zr: np.ndarray, zi: np.ndarray
) -> tuple[float, float]:
    """One sub-interval: the phasors rotated and the sampler state mapped by the table's h."""
    nh = zr.size
    o = 3 + 2 * nh
    for k in range(nh):
        a, bb = zr[k], zi[k]
        wr, wi = row[o + 4 + k], row[o + 4 + nh + k]
        zr[k] = a * wr - bb * wi
        zi[k] = a * wi + bb * wr
    return apply(contact, row[o], row[o + 1], row[o + 2], row[o + 3], p, pv)


@register_jitable
def state_and_te(
    r: int,
    tau: float,
    psi_a: float,
    rate: float,
    K: float,
    M: float,
    c: float,
    F: float,
    b: float,
    e0: float,
    hre: np.ndarray,
    him: np.ndarray,
    nu: np.ndarray,
    ar: np.ndarray,
    ai: np.ndarray,
    xa: float,
    va: float,
    hx: float,
    hv: float,
) -> tuple[float, float, float, float, float, float]:
    """(ξ, ξ', ξ'', ε, ε', ε'') at τ into a piece from the closed form, one sin/cos per harmonic.

    ξ by the same operations as the contact solution of :func:`._kernels.state_in_segment`
    and the free one of :func:`free_coeffs` (it also gives the end state of every piece); ε and its
    derivatives from the same phasor, ε = e0 + Σ Im(a_k e^{iφ_k} e^{iν_k ψ}) (ar + i·ai =
    a e^{iφ}), instead of a second sin/cos of ν_k ψ + φ_k.
    """
    psi = psi_a + rate * tau
    e = e0
    e1 = 0.0
    e2 = 0.0
    contact = r != 0
    xp = (F + r * K * b + K * e0) / K if contact else 0.0
    vp = 0.0
    ap = 0.0
    for k in range(nu.size):
        arg = nu[k] * psi
        ca = math.cos(arg)
        sa = math.sin(arg)
        w = nu[k] * rate
        s_ = ar[k] * sa + ai[k] * ca  # a sin(νψ + φ)
        c_ = ar[k] * ca - ai[k] * sa  # a cos(νψ + φ)
        e += s_
        e1 += w * c_
        e2 -= w * w * s_
        if contact:
            re = hre[k] * ca - him[k] * sa
            im = hre[k] * sa + him[k] * ca
            xp += re
            vp -= w * im
            ap -= w * w * re
    if contact:
        sigma = 0.5 * c / M
        w2 = K / M
        C, Sn = cs(w2 - sigma * sigma, sigma, tau)
        xh = hx * C + (hv + sigma * hx) * Sn
        vh = hv * C - (w2 * hx + sigma * hv) * Sn
        ah = -2.0 * sigma * vh - w2 * xh
        return xp + xh, vp + vh, ap + ah, e, e1, e2
    sn, gg, ex = free_coeffs(tau, M, c)
    f = F / M
    v = va * ex + f * sn
    return xa + va * sn + f * gg, v, f - (c / M) * v, e, e1, e2
