"""Compiled event-driven kernel for the backlash mesh (exact piecewise-linear propagation).

In each stiffness segment j and contact regime r (+1 drive flank, 0 apart, −1 back flank) the
equation M ξ'' + c ξ' + S ξ = A + B ε(ψ) has constant coefficients (S = K_j, A = F ± K_j b,
B = K_j in contact; S = 0, A = F, B = 0 apart) and the closed-form solution of
:mod:`._kernels`. The regime changes where δ = ξ − ε crosses ±b; the crossing instant is
bracketed on a step grid fine enough for the fastest frequency (with a check of the derivative
for grazing) and refined by safeguarded Newton to round-off: crossings are located exactly.
The grid samples (and the Gauss nodes of the recorded period) come by recurrence from exact
one-step maps and rotating phasors (:mod:`._phasor`); roots, extrema and their refinement are
evaluated from the closed form.

Steady state: march periods from the initial state, then shooting — Newton on P(y) − y with
the exact monodromy Jacobian (the product of the pieces' transition matrices; the vector field
is continuous across δ = ±b, so no saltation term) — accepted only if it converges and the
orbit is stable (Floquet multipliers inside the unit circle). If period-1 fails, periods 2..8
(subharmonics) are tested on the marched orbit; otherwise the point is reported unsettled.
"""

from __future__ import annotations

import math

import numpy as np
from numba.extending import register_jitable

from . import _phasor as ph_
from ._freshness import refresh
from ._kernels import (
    GL_W,
    GL_X,
    amplitudes,
    compose,
    particular,
    transition,
)

refresh(__name__)  # before the kernels below compile or load
# inner functions: register_jitable (compiled into the entry kernels, see .warm)

N_OUT_B = 16
"""rms, mean, ptp, x_max, x_min, f_max, f_min, mu, x0, v0, loss, back, periods, impacts,
n_cross, order."""
MAX_CROSS = 256
STABLE = 1.0 - 1e-9
"""A converged orbit is accepted as the steady state only if max|μ| < STABLE."""


@register_jitable
def _te_d(
    psi: float, rate: float, e0: float, amp: np.ndarray, nu: np.ndarray, ph: np.ndarray
) -> tuple[float, float, float]:
    e = e0
    d1 = 0.0
    d2 = 0.0
    for k in range(nu.size):
        w = nu[k] * rate
        arg = nu[k] * psi + ph[k]
        s = math.sin(arg)
        e += amp[k] * s
        d1 += amp[k] * w * math.cos(arg)
        d2 -= amp[k] * w * w * s
    return e, d1, d2


@register_jitable
def contact_amplitudes(
    K: np.ndarray, M: float, c: float, rate: float, amp: np.ndarray, nu: np.ndarray, ph: np.ndarray
) -> tuple[np.ndarray, np.ndarray, float]:
    """(hre, him, wfast): the contact amplitudes [segment, harmonic] of the particular solution
    (S = B = K_j) and the fastest frequency, max(ν_k·rate, √(K_max/M)), that sets the step of
    :func:`_period`."""
    nseg = K.size
    nh = nu.size
    hre = np.empty((nseg, nh))
    him = np.empty((nseg, nh))
    for j in range(nseg):
        amplitudes(K[j], K[j], M, c, rate, amp, nu, ph, hre[j], him[j])
    wfast = 0.0
    for k in range(nh):
        wfast = max(wfast, abs(nu[k]) * rate)
    Kmax = 0.0
    for j in range(nseg):
        Kmax = max(Kmax, K[j])
    return hre, him, max(wfast, math.sqrt(Kmax / M))


@register_jitable
def _max_multiplier(p00: float, p01: float, p10: float, p11: float) -> float:
    """max|μ| of the 2×2 monodromy from its trace and determinant."""
    tr = p00 + p11
    dt = p00 * p11 - p01 * p10
    disc = 0.25 * tr * tr - dt
    mu = math.sqrt(max(dt, 0.0))
    if disc >= 0.0:
        rt = math.sqrt(disc)
        mu = max(abs(0.5 * tr + rt), abs(0.5 * tr - rt))
    return mu


@register_jitable
def _regime(d: float, dd: float, b: float) -> int:
    if d > b or (d == b and dd > 0.0):
        return 1
    if d < -b or (d == -b and dd < 0.0):
        return -1
    return 0


@register_jitable
def _period(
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
    hre: np.ndarray,
    him: np.ndarray,
    wfast: float,
    x: float,
    v: float,
    record: bool,
    acc: np.ndarray,
    cross: np.ndarray,
) -> tuple[float, float, float, float, float, float, int]:
    """Propagate one excitation period from (x, v) at ψ = psi0[0].

    Returns (x, v, J00, J01, J10, J11, n_cross). With *record*, accumulates in *acc*:
    [∫1, ∫(ξ−ξref), ∫(ξ−ξref)², xmax, xmin, fmax, fmin, t_free, t_back, impacts] and stores
    crossing phases in *cross*.
    """
    j00, j01, j10, j11 = 1.0, 0.0, 0.0, 1.0
    ncross = 0
    sigma = 0.5 * c / M
    nh = nu.size
    # one allocation for the work arrays: phasors z, rotations w, a e^{iφ} = ar + i·ai, the
    # sampler state, and for the recorded period the work of _accumulate and its node
    # tables (._phasor)
    ns = ph_.slot_size(GL_X.size, nh) if record else 1
    nw = 8 + ph_.N_ST + 2 * nh + 3 * GL_X.size
    buf = np.empty(6 * nh + ph_.N_ST + nw + (ph_.NSLOT + 1) * ns)
    zr, zi, wr, wi = buf[0:nh], buf[nh : 2 * nh], buf[2 * nh : 3 * nh], buf[3 * nh : 4 * nh]
    ar, ai = buf[4 * nh : 5 * nh], buf[5 * nh : 6 * nh]
    o = 6 * nh
    st = buf[o : o + ph_.N_ST]
    wk = buf[o + ph_.N_ST : o + ph_.N_ST + nw]
    o += ph_.N_ST + nw
    tabs = buf[o : o + (ph_.NSLOT + 1) * ns].reshape((ph_.NSLOT + 1, ns))
    tabs[:, 0] = math.nan
    tabs[ph_.NSLOT, 0] = 0.0
    for k in range(nh):
        ar[k] = amp[k] * math.cos(ph[k])
        ai[k] = amp[k] * math.sin(ph[k])
    xref = acc[10]
    for j in range(K.size):
        Kj = K[j]
        T = dpsi[j] / rate
        tau0 = 0.0
        psi_a = psi0[j]
        e, de, _ = _te_d(psi_a, rate, e0, amp, nu, ph)
        r = _regime(x - e, v - de, b)
        zero_pieces = 0
        while tau0 < T:
            # piece of regime r starting at psi_a (absolute phase), state (x, v)
            if r != 0:
                xs, vs, _ = particular(psi_a, Kj, F + r * Kj * b, Kj, e0, rate, hre[j], him[j], nu)
                hx, hv = x - xs, v - vs
            else:
                hx, hv = 0.0, 0.0
            span = T - tau0
            wj = math.sqrt(Kj / M) + sigma if r != 0 else sigma
            h = min(span, 0.25 * math.pi / max(wfast, wj, 1e-300))
            nstep = max(1, math.ceil(span / h))
            h = span / nstep
            # switching function: r=+1 -> δ−b, r=−1 -> δ+b, r=0 -> both (watch the nearer)
            t_hit = -1.0
            new_r = r
            dg_prev = 0.0
            g_up_prev, g_lo_prev = 0.0, 0.0
            # samples by recurrence (exact one-step maps, phasors), resynchronised from the
            # closed form every RESYNC steps (._phasor)
            ph_.start(st, r, h, Kj, M, c, F, b, e0, x, v, hx, hv)
            ph_.rotations(rate * h, nu, wr, wi)
            p, q = 0.0, 0.0
            for s in range(nstep + 1):
                tt = s * h
                if s % ph_.RESYNC == 0:
                    p, q = ph_.exact(st, tt, psi_a + rate * tt, Kj, M, c, F, nu, zr, zi, x, v)
                else:
                    p, q = ph_.step(st, p, q)
                    ph_.advance(zr, zi, wr, wi)
                xx, vv, ee, dee = ph_.sample(st, p, q, rate, e0, ar, ai, nu, hre[j], him[j], zr, zi)
                g_up = xx - ee - b
                g_lo = xx - ee + b
                dg = vv - dee
                # an extremum inside the step can reach a surface only if it lies within
                # h·max|δ'| of the sampled values (δ' vanishes inside, so |δ'| <= that bound)
                reach = 1.5 * h * max(abs(dg), abs(dg_prev))
                near = (
                    (r == 1 and min(g_up, g_up_prev) < reach)
                    or (r == -1 and max(g_lo, g_lo_prev) > -reach)
                    or (r == 0 and (max(g_up, g_up_prev) > -reach or min(g_lo, g_lo_prev) < reach))
                )
                if s > 0 and near and (dg > 0.0) != (dg_prev > 0.0):
                    # an extremum of δ inside the step: make sure no grazing crossing hides there
                    te_ = _extremum(
                        r,
                        tt - h,
                        tt,
                        psi_a,
                        rate,
                        Kj,
                        M,
                        c,
                        F,
                        b,
                        e0,
                        hre[j],
                        him[j],
                        nu,
                        ar,
                        ai,
                        x,
                        v,
                        hx,
                        hv,
                        # Newton's start: the zero of δ' interpolated between the samples
                        tt - h * dg / (dg - dg_prev),
                    )
                    xm, _, _, em, _, _ = ph_.state_and_te(
                        r, te_, psi_a, rate, Kj, M, c, F, b, e0, hre[j], him[j], nu, ar, ai,
                        x, v, hx, hv,
                    )  # fmt: skip
                    gm_up, gm_lo = xm - em - b, xm - em + b
                    hidden = (
                        (r == 1 and gm_up < 0.0 and g_up >= 0.0)
                        or (r == -1 and gm_lo > 0.0 and g_lo <= 0.0)
                        or (r == 0 and gm_up > 0.0 and g_up <= 0.0)
                        or (r == 0 and gm_lo < 0.0 and g_lo >= 0.0)
                    )
                    if hidden:
                        target = 1.0 if (r == 1 or (r == 0 and gm_up > 0.0)) else -1.0
                        t_hit = _root(
                            r,
                            target,
                            tt - h,
                            te_,
                            psi_a,
                            rate,
                            Kj,
                            M,
                            c,
                            F,
                            b,
                            e0,
                            hre[j],
                            him[j],
                            nu,
                            ar,
                            ai,
                            x,
                            v,
                            hx,
                            hv,
                        )
                        new_r = 0 if r != 0 else (1 if target > 0 else -1)
                        break
                dg_prev = dg
                g_up_prev, g_lo_prev = g_up, g_lo
                if s > 0:
                    # sign change (or grazing extremum) of the relevant surface in (t_prev, tt]
                    found = False
                    if r == 1 and g_up < 0.0:
                        found = True
                        target = 1.0
                    elif r == -1 and g_lo > 0.0:
                        found = True
                        target = -1.0
                    elif r == 0 and g_up > 0.0:
                        found = True
                        target = 1.0
                    elif r == 0 and g_lo < 0.0:
                        found = True
                        target = -1.0
                    if found:
                        lo_t, hi_t = tt - h, tt
                        t_hit = _root(
                            r,
                            target,
                            lo_t,
                            hi_t,
                            psi_a,
                            rate,
                            Kj,
                            M,
                            c,
                            F,
                            b,
                            e0,
                            hre[j],
                            him[j],
                            nu,
                            ar,
                            ai,
                            x,
                            v,
                            hx,
                            hv,
                        )
                        new_r = (1 if target > 0 else -1) if r == 0 else 0
                        break
            if t_hit >= 0.0 and t_hit <= 1e-13 * T:
                zero_pieces += 1
                if zero_pieces > 2:  # chatter on the surface: keep the regime for this piece
                    t_hit = -1.0
            else:
                zero_pieces = 0
            end = T if t_hit < 0.0 else tau0 + t_hit
            piece_len = end - tau0
            if record:
                _accumulate(
                    r,
                    piece_len,
                    psi_a,
                    rate,
                    Kj,
                    M,
                    c,
                    F,
                    b,
                    e0,
                    hre[j],
                    him[j],
                    nu,
                    x,
                    v,
                    hx,
                    hv,
                    wfast,
                    xref,
                    acc,
                    ar,
                    ai,
                    tabs,
                    wk,
                )
            # transition matrix of the piece (exact monodromy factor)
            if r != 0:
                f00, f01, f10, f11 = transition(Kj, M, c, piece_len)
            else:
                f00, f01, f10, f11 = transition(0.0, M, c, piece_len)
            j00, j01, j10, j11 = compose(f00, f01, f10, f11, j00, j01, j10, j11)
            x, v, _, _, _, _ = ph_.state_and_te(
                r, piece_len, psi_a, rate, Kj, M, c, F, b, e0, hre[j], him[j], nu, ar, ai,
                x, v, hx, hv,
            )  # fmt: skip
            psi_a = psi_a + rate * piece_len
            tau0 = end
            if t_hit >= 0.0:
                if record:
                    if ncross < cross.size:
                        cross[ncross] = psi_a
                    if r == 0:
                        acc[9] += 1.0
                ncross += 1
                r = new_r
            if ncross > 100000:
                break
    return x, v, j00, j01, j10, j11, ncross


@register_jitable
def _gfun(
    r: int,
    target: float,
    tt: float,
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
) -> tuple[float, float]:
    xx, vv, _, ee, dee, _ = ph_.state_and_te(
        r, tt, psi_a, rate, K, M, c, F, b, e0, hre, him, nu, ar, ai, xa, va, hx, hv
    )
    return xx - ee - target * b, vv - dee


@register_jitable
def _extremum(
    r: int,
    lo: float,
    hi: float,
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
    guess: float,
) -> float:
    """Zero of δ' in [lo, hi] (δ' changes sign there), to round-off: Newton on δ' (with δ''
    from the closed form) kept in a bisection bracket, stopped when the step or the bracket
    falls below 4e-16·hi (the bisection's own resolution); started from *guess* if it lies
    inside the bracket, else from its midpoint."""
    tol = 4e-16 * max(hi, 1e-300)
    dlo, _ = _dgfun(r, lo, psi_a, rate, K, M, c, F, b, e0, hre, him, nu, ar, ai, xa, va, hx, hv)
    t = guess if lo < guess < hi else 0.5 * (lo + hi)
    for _ in range(160):
        dm, ddm = _dgfun(r, t, psi_a, rate, K, M, c, F, b, e0, hre, him, nu, ar, ai, xa, va, hx, hv)
        if dm == 0.0:
            return t
        if (dm > 0.0) == (dlo > 0.0):
            lo, dlo = t, dm
        else:
            hi = t
        if hi - lo <= tol:
            break
        if ddm != 0.0:
            nt = t - dm / ddm
            if abs(nt - t) <= tol and lo <= nt <= hi:
                return nt  # converged (the step may fall on the bracket's end t itself)
            if not (lo < nt < hi):
                nt = 0.5 * (lo + hi)
        else:
            nt = 0.5 * (lo + hi)
        t = nt
    return 0.5 * (lo + hi)


@register_jitable
def _dgfun(
    r: int,
    tt: float,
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
) -> tuple[float, float]:
    """(δ', δ'') at τ into the piece."""
    _, vv, aa, _, d1, d2 = ph_.state_and_te(
        r, tt, psi_a, rate, K, M, c, F, b, e0, hre, him, nu, ar, ai, xa, va, hx, hv
    )
    return vv - d1, aa - d2


@register_jitable
def _root(
    r: int,
    target: float,
    lo: float,
    hi: float,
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
) -> float:
    """Root of δ − target·b in [lo, hi] (sign change guaranteed): Newton kept in a bisection
    bracket, to round-off."""
    glo, dlo = _gfun(
        r, target, lo, psi_a, rate, K, M, c, F, b, e0, hre, him, nu, ar, ai, xa, va, hx, hv
    )
    ghi, dhi = _gfun(
        r, target, hi, psi_a, rate, K, M, c, F, b, e0, hre, him, nu, ar, ai, xa, va, hx, hv
    )
    on_surface = abs(glo) <= 1e-13 * (abs(xa) + b)
    if on_surface or (glo > 0.0) == (ghi > 0.0):
        # No proper bracket: the piece starts on the surface (it has just switched there).
        # The crossing we want is the next one, after the extremum of δ inside the step.
        if (dlo > 0.0) == (dhi > 0.0):
            return lo
        te = _extremum(
            r, lo, hi, psi_a, rate, K, M, c, F, b, e0, hre, him, nu, ar, ai, xa, va, hx, hv,
            lo - (hi - lo) * dlo / (dhi - dlo),
        )  # fmt: skip
        ge, _ = _gfun(
            r, target, te, psi_a, rate, K, M, c, F, b, e0, hre, him, nu, ar, ai, xa, va, hx, hv
        )
        if (ge > 0.0) == (ghi > 0.0):
            return lo
        lo, glo = te, ge
    # start from the secant point of the bracket (its midpoint if that falls outside)
    t = lo - glo * (hi - lo) / (ghi - glo) if ghi != glo else 0.5 * (lo + hi)
    if not (lo < t < hi):
        t = 0.5 * (lo + hi)
    for _ in range(200):
        g, dg = _gfun(
            r, target, t, psi_a, rate, K, M, c, F, b, e0, hre, him, nu, ar, ai, xa, va, hx, hv
        )
        if g == 0.0:
            return t
        if (g > 0.0) == (glo > 0.0):
            lo, glo = t, g
        else:
            hi = t
        if dg != 0.0:
            nt = t - g / dg
            if abs(nt - t) <= 4e-16 * max(abs(t), 1e-300) and lo <= nt <= hi:
                return nt  # converged (the step may fall on the bracket's end t itself)
            if not (lo < nt < hi):
                nt = 0.5 * (lo + hi)
        else:
            nt = 0.5 * (lo + hi)
        if abs(nt - t) <= 4e-16 * max(abs(t), 1e-300) or hi - lo <= 4e-16 * max(hi, 1e-300):
            return nt
        t = nt
    return t


@register_jitable(error_model="numpy")
def _jerk(
    r: int, K: float, M: float, c: float, v: float, a: float, d1: float, d2: float
) -> tuple[float, float]:
    """(ξ''', ξ'''') from the ODE: M ξ''' = −c ξ'' − K(ξ' − ε') in contact (−c ξ'' apart), with
    (d1, d2) = (ε', ε'')."""
    if r == 0:
        j = -c * a / M
        return j, -c * j / M
    j = (-c * a - K * (v - d1)) / M
    return j, (-c * j - K * (a - d2)) / M


@register_jitable(error_model="numpy")
def _refine_piece(
    mode: int,
    sign: float,
    t0: float,
    h: float,
    length: float,
    r: int,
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
    best: float,
) -> float:
    """Newton on f' = 0 near the sample t0 of a piece (f = ξ for mode 0, the mesh force
    F − M ξ'' for mode 1), kept within [t0 − h, t0 + h] ∩ [0, length]; returns sign·max."""
    lo, hi = max(0.0, t0 - h), min(length, t0 + h)
    t = t0
    for _ in range(12):
        x, v, a, _, e1, e2 = ph_.state_and_te(
            r, t, psi_a, rate, K, M, c, F, b, e0, hre, him, nu, ar, ai, xa, va, hx, hv
        )
        if mode == 0:
            f, d1, d2 = x, v, a
        else:
            j3, j4 = _jerk(r, K, M, c, v, a, e1, e2)
            f, d1, d2 = F - M * a, -M * j3, -M * j4
        best = max(best, sign * f)
        if d2 == 0.0:
            break
        tn = t - d1 / d2
        if not (lo <= tn <= hi) or abs(tn - t) <= 1e-15 * max(length, 1e-300):
            break
        t = tn
    return best


@register_jitable
def _accumulate(
    r: int,
    length: float,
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
    xa: float,
    va: float,
    hx: float,
    hv: float,
    wfast: float,
    xref: float,
    acc: np.ndarray,
    ar: np.ndarray,
    ai: np.ndarray,
    tabs: np.ndarray,
    wk: np.ndarray,
) -> None:
    """Moments by Gauss–Legendre (exact to round-off on sub-intervals |ω|h <= 2) and the
    extrema of ξ and of the mesh force: sampled at the nodes and sub-interval ends, the best
    sample of the piece refined by Newton (:func:`_refine_piece`) when it comes within a
    tenth of the range of the extrema found so far (the first piece always)."""
    if length <= 0.0:
        return
    if r != 0:
        nsub = max(1, math.ceil(length * max(wfast, math.sqrt(K / M) + 0.5 * c / M) / 2.0))
    else:  # apart: ξ = x_a + v_a s(τ) + (F/M) g(τ), no oscillation (only e^{−2στ})
        nsub = max(1, math.ceil(length * c / M / 2.0))
    h = length / nsub
    nq, nh = GL_X.size, nu.size
    best = wk[0:4]  # sign·value of the piece's best samples and their τ
    at = wk[4:8]
    st = wk[8 : 8 + ph_.N_ST]
    zr = wk[8 + ph_.N_ST : 8 + ph_.N_ST + nh]
    zi = wk[8 + ph_.N_ST + nh : 8 + ph_.N_ST + 2 * nh]
    out = wk[8 + ph_.N_ST + 2 * nh : 8 + ph_.N_ST + 2 * nh + 3 * nq]
    # samples by recurrence (._phasor): the sub-interval ends advanced by the one-step map
    # over h, each Gauss node reached from its sub-interval's start by the map over its
    # offset (the same for every sub-interval: a table shared by the period's like pieces),
    # resynchronised from the closed form every RESYNC sub-intervals
    ph_.start(st, r, h, K, M, c, F, b, e0, xa, va, hx, hv)
    row = ph_.node_table(tabs, r, h, GL_X, K, M, c, F, rate, nu, hre, him, ar, ai)
    contact = r != 0
    xc = st[ph_.XC]
    p0, p1 = 0.0, 0.0
    # the running sums and best samples in scalars (kept in registers), same order of sums
    s0, s1, s2 = acc[0], acc[1], acc[2]
    bx, bxn, bf, bfn = -math.inf, -math.inf, -math.inf, -math.inf
    tx, txn, tf, tfn = 0.0, 0.0, 0.0, 0.0
    for i in range(nsub + 1):
        tt = i * h  # sub-interval ends (the force jumps at the piece ends)
        if i % ph_.RESYNC == 0:
            p0, p1 = ph_.exact(st, tt, psi_a + rate * tt, K, M, c, F, nu, zr, zi, xa, va)
        else:
            p0, p1 = ph_.base_step(row, contact, p0, p1, zr, zi)
        xx, vv, ee, _ = ph_.sample(st, p0, p1, rate, e0, ar, ai, nu, hre, him, zr, zi)
        ff = _force(r, K, b, c, xx, vv, ee)
        bx, tx = (xx, tt) if xx > bx else (bx, tx)
        bxn, txn = (-xx, tt) if -xx > bxn else (bxn, txn)
        bf, tf = (ff, tt) if ff > bf else (bf, tf)
        bfn, tfn = (-ff, tt) if -ff > bfn else (bfn, tfn)
        if i == nsub:
            break
        ph_.nodes_at(row, nq, p0, p1, zr, zi, out)
        for q in range(nq):
            tq = tt + 0.5 * h * (GL_X[q] + 1.0)
            wq = 0.5 * h * GL_W[q]
            xx, vv, ee = xc + out[q], out[nq + q], e0 + out[2 * nq + q]
            d = xx - xref
            s0 += wq
            s1 += wq * d
            s2 += wq * d * d
            ff = _force(r, K, b, c, xx, vv, ee)
            bx, tx = (xx, tq) if xx > bx else (bx, tx)
            bxn, txn = (-xx, tq) if -xx > bxn else (bxn, txn)
            bf, tf = (ff, tq) if ff > bf else (bf, tf)
            bfn, tfn = (-ff, tq) if -ff > bfn else (bfn, tfn)
    acc[0], acc[1], acc[2] = s0, s1, s2
    best[0], best[1], best[2], best[3] = bx, bxn, bf, bfn
    at[0], at[1], at[2], at[3] = tx, txn, tf, tfn
    span_x = acc[3] - acc[4] if acc[3] > acc[4] else math.inf
    span_f = acc[5] - acc[6] if acc[5] > acc[6] else math.inf
    for e in range(4):
        sign = 1.0 if e % 2 == 0 else -1.0
        current = sign * acc[3 + e]
        if best[e] < current - 0.1 * (span_x if e < 2 else span_f):
            continue
        v = _refine_piece(
            e // 2, sign, at[e], h, length, r, psi_a, rate, K, M, c, F, b, e0, hre, him, nu,
            ar, ai, xa, va, hx, hv, best[e],
        )  # fmt: skip
        if v > current:
            acc[3 + e] = sign * v
    if r == 0:
        acc[7] += length
    elif r == -1:
        acc[8] += length


@register_jitable
def _force(r: int, K: float, b: float, c: float, x: float, v: float, e: float) -> float:
    """Mesh force K g(δ) + c ξ' (= F − M ξ'')."""
    d = x - e
    g = d - b if r == 1 else (d + b if r == -1 else 0.0)
    return K * g + c * v


@register_jitable
def scales(K: np.ndarray, F: float, b: float, amp: np.ndarray, wfast: float) -> tuple[float, float]:
    """(x, v) scales of the convergence test: b + F/K_max + Σ|a_k|, times wfast for v."""
    Kmax = 0.0
    for j in range(K.size):
        Kmax = max(Kmax, K[j])
    sx = b + abs(F) / Kmax
    for k in range(amp.size):
        sx += abs(amp[k])
    return sx, sx * wfast


@register_jitable
def _shoot(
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
    hre: np.ndarray,
    him: np.ndarray,
    wfast: float,
    sx: float,
    sv: float,
    scale_x: float,
    scale_v: float,
    tol: float,
    marching: bool,
    dummy: np.ndarray,
    cross: np.ndarray,
) -> tuple[bool, float, float, float, int]:
    """Newton on P(y) − y = 0 from (sx, sv) with the exact monodromy (at most 12 periods):
    (converged, x, v, max|μ| of the orbit, periods evaluated)."""
    a00, a01, a10, a11 = 1.0, 0.0, 0.0, 1.0
    for it in range(12):
        px, pv, a00, a01, a10, a11, _ = _period(
            M, c, F, b, rate, K, psi0, dpsi, e0, amp, nu, ph, hre, him, wfast, sx, sv,
            marching, dummy, cross,
        )  # fmt: skip
        rx, rv = px - sx, pv - sv
        if abs(rx) / scale_x + abs(rv) / scale_v < tol:
            return True, sx, sv, _max_multiplier(a00, a01, a10, a11), it + 1
        m00, m01, m10, m11 = a00 - 1.0, a01, a10, a11 - 1.0
        det = m00 * m11 - m01 * m10
        if det == 0.0 or not math.isfinite(det):
            return False, sx, sv, math.nan, it + 1
        sx -= (m11 * rx - m01 * rv) / det
        sv -= (-m10 * rx + m00 * rv) / det
    return False, sx, sv, math.nan, 12


@register_jitable
def backlash_point(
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
    x_init: float,
    v_init: float,
    max_periods: int,
    tol: float,
    out: np.ndarray,
    cross: np.ndarray,
) -> int:
    """Steady state of the backlash mesh at one speed. Returns a status code:
    0 period-1 (shooting converged, stable); 1 period-1 by marching; 2..8 subharmonic order;
    9 period-1 of an undamped mesh (neutrally stable); −1 not settled within *max_periods*."""
    hre, him, wfast = contact_amplitudes(K, M, c, rate, amp, nu, ph)
    dummy = np.zeros(11)
    # runtime flags, not literals: numba would compile _period once per literal value
    marching = max_periods < 0
    recording = max_periods >= 0
    scale_x, scale_v = scales(K, F, b, amp, wfast)
    x, v = x_init, v_init
    hist_x = np.zeros(9)
    hist_v = np.zeros(9)
    status = -1
    periods = 0
    order = 1
    # shoot at once from the given state (in a sweep: the previous speed's orbit, close to
    # this one); march only if that fails or converges to an unstable orbit
    ok, sx, sv, mu, ne = _shoot(
        M, c, F, b, rate, K, psi0, dpsi, e0, amp, nu, ph, hre, him, wfast, x, v,
        scale_x, scale_v, tol, marching, dummy, cross,
    )  # fmt: skip
    periods += ne
    if ok and mu < STABLE:
        x, v = sx, sv
        status = 0
    elif ok and c == 0.0 and abs(mu - 1.0) < 1e-6:
        x, v = sx, sv
        status = 9
    for n in range(max_periods if status == -1 else 0):
        xn, vn, _, _, _, _, _ = _period(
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
            wfast,
            x,
            v,
            marching,
            dummy,
            cross,
        )
        periods += 1
        # shift the Poincaré history
        for q in range(8, 0, -1):
            hist_x[q] = hist_x[q - 1]
            hist_v[q] = hist_v[q - 1]
        hist_x[0], hist_v[0] = x, v
        res = abs(xn - x) / scale_x + abs(vn - v) / scale_v
        x, v = xn, vn
        if res < tol:
            status = 1
            break
        if n >= 8 and (n & (n - 1)) == 0:  # shoot at n = 8, 16, 32, ... (cheap when it fails)
            ok, sx, sv, mu, ne = _shoot(
                M, c, F, b, rate, K, psi0, dpsi, e0, amp, nu, ph, hre, him, wfast, x, v,
                scale_x, scale_v, tol, marching, dummy, cross,
            )  # fmt: skip
            periods += ne
            if ok and mu < STABLE:
                x, v = sx, sv
                status = 0
                break
            if ok and c == 0.0 and abs(mu - 1.0) < 1e-6:
                x, v = sx, sv
                status = 9  # undamped: a periodic orbit, neutrally stable
                break
        # subharmonic check on the marched orbit
        if n >= 16:
            for q in range(2, 9):
                if (abs(x - hist_x[q - 1]) / scale_x + abs(v - hist_v[q - 1]) / scale_v) < tol:
                    # the true period may be a divisor of q that is still converging more
                    # slowly (a multiplier near −1): take the smallest that nearly repeats
                    order = q
                    for d in range(1, q):
                        if q % d == 0:
                            err = (
                                abs(x - hist_x[d - 1]) / scale_x + abs(v - hist_v[d - 1]) / scale_v
                            )
                            if err < 1e3 * tol:
                                order = d
                                break
                    status = order if order >= 2 else 1
                    break
            if status >= 2:
                break
    # metrics over `order` periods from the final state
    orbit(
        order, M, c, F, b, rate, K, psi0, dpsi, e0, amp, nu, ph, hre, him, wfast, x, v,
        recording, out, cross,
    )  # fmt: skip
    out[8], out[9] = x, v
    out[12] = periods
    return status


@register_jitable
def orbit(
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
    hre: np.ndarray,
    him: np.ndarray,
    wfast: float,
    x: float,
    v: float,
    record: bool,
    out: np.ndarray,
    cross: np.ndarray,
) -> None:
    """The metrics of the orbit through (x, v) over *order* periods, recorded by
    :func:`_period`, in out[:16] as :data:`N_OUT_B` (all but x0, v0 and periods: out[8], out[9],
    out[12] are left alone); the crossing phases of all periods in *cross*."""
    acc = np.zeros(11)
    acc[3], acc[4], acc[5], acc[6] = -math.inf, math.inf, -math.inf, math.inf
    acc[10] = x
    ncross = 0
    p00, p01, p10, p11 = 1.0, 0.0, 0.0, 1.0
    cbuf = np.empty(cross.size)  # contiguous, like the marching calls: one specialisation
    for _ in range(order):
        x, v, a00, a01, a10, a11, nc = _period(
            M, c, F, b, rate, K, psi0, dpsi, e0, amp, nu, ph, hre, him, wfast, x, v, record,
            acc, cbuf,
        )  # fmt: skip
        for q in range(min(nc, cross.size - ncross)):
            cross[ncross + q] = cbuf[q]
        ncross += nc
        p00, p01, p10, p11 = compose(a00, a01, a10, a11, p00, p01, p10, p11)
    total = acc[0]
    mean_d = acc[1] / total
    out[0] = math.sqrt(max(acc[2] / total - mean_d * mean_d, 0.0))
    out[1] = acc[10] + mean_d
    out[2] = acc[3] - acc[4]
    out[3], out[4], out[5], out[6] = acc[3], acc[4], acc[5], acc[6]
    out[7] = _max_multiplier(p00, p01, p10, p11)
    out[10] = acc[7] / total
    out[11] = acc[8] / total
    out[13] = acc[9] / order
    out[14] = ncross
    out[15] = order
