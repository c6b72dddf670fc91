"""Compiled linear kernel of the fast engine: exact period map, fixed point, Floquet multiplier
and the steady-state metrics in closed form, for many points in one call.

On segment j of constant coefficients (length T_j = Δψ_j/ω_mesh) the steady state is

    ξ(τ) = a0_j + Re Σ_k q_jk e^{iω_k τ} + x_h(τ),    ω_k = ν_k ω_mesh,

a constant, one complex amplitude per excitation harmonic (the particular part) and the
homogeneous part x_h of M ξ'' + c ξ' + S_j ξ = 0, whose state y_h = (x_h, x_h') moves by the
exact transition matrix Φ_j (:mod:`._kernels`). The harmonics live in the phase ψ: their
phasors at the segment boundaries and over each segment do not depend on the speed and are
computed once per model (:func:`geardyn.solvers.fast.prepare.prepare`).

Metrics in closed form (the damped closed forms of ``docs/theory.md § 6``, the monodromy of
§ 12.1), no quadrature nodes:

* ∫ e^{zτ} dτ over a segment is (e^{zT} − 1)/z (a series for |zT| ≤ 1/2); the harmonic
  products of ∫ξ² are sums of such terms;
* ∫ x_h dτ = −(Δv_h + 2σ Δx_h)/ω_j² and ∫ e^{μτ} x_h dτ = [(J + μI)^{-1}(e^{μT} y_h(T) −
  y_h(0))]_0 with J the 2×2 system matrix (from the ODE itself, valid for any damping);
* ∫ x_h² dτ from the complex exponential of the underdamped segment, or (σ ≥ √D) from the
  three identities d(x²)/dτ = 2xv, d(xv)/dτ = v² − ω²x² − 2σxv, d(v²)/dτ = −2ω²xv − 4σv².
* where these parts cancel (ξ barely follows the static steps: far above resonance, heavy
  damping) the second moment is taken again about the mean, those segments by quadrature
  (:data:`CANCEL`).

Extrema of ξ and of the mesh force F − M ξ'': samples |λ|Δ ≤ 0.8 apart, propagated by
multiplication (harmonic phasors rotated, y_h by Φ(Δ)), then every sampling step that can
hold the global one (a sample within the bound Δ²/8·max|f''| of the best value) is scanned for
its maxima, refined by safeguarded Newton on the Taylor series of the closed form about the
step's first sample (20 terms: exact to round-off for |λδ| ≤ 0.8).

The Floquet multiplier comes with a round-off bound of the monodromy
(:func:`geardyn.solvers.fast._kernels.multiplier`):
a point is unstable only when max|μ| exceeds 1 by more than that bound.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numba.extending import register_jitable

from ._freshness import refresh
from ._kernels import GL_W, GL_X, compose, cs, fixed_point, multiplier

refresh(__name__)  # before the kernels below compile or load
# inner functions: register_jitable (compiled into the entry kernels, see .warm)

N_OUT = 11
"""Outputs per point: rms, mean, ptp, x_max, x_min, f_max, f_min, mu, x0, v0, mu_tol."""
THETA = 0.8
"""Largest |λ|Δ between extremum samples (λ: harmonic frequencies and |ω_j| + σ)."""
NTAYLOR = 20
"""Taylor coefficients c_0..c_19 about a sample: (0.8)^19/19! < 1e-18."""
NROOT = 11
"""Terms of the series that locate the stationary points: (0.8)^11/11! ≈ 2e-9 of the
bracket, which enters the value squared."""
ILLINOIS = 4
"""Illinois steps that locate the extremum of f' inside a scanned piece (see :func:`_refine`)."""
NSCAN = 2
"""Pieces of a refinement bracket (one sampling step) scanned for stationary points (see
:func:`_refine`)."""
INV_FACT = np.array([1.0 / math.factorial(n) for n in range(NTAYLOR)])
AMPLIFICATION = 30.0
"""Above this dynamic amplification S/|S − Mω_k² + icω_k| of a harmonic in a segment (a
nearly undamped resonance) its particular and homogeneous parts are large and cancel: the
moments of that segment are then taken by Gauss–Legendre quadrature of ξ itself."""
CANCEL = 1e3
"""A segment's ∫(ξ − x̄)² below 1/CANCEL of its largest closed-form parts ((a0_j − x̄)²T_j when
ξ hardly follows the static step a0_j: high speed or heavy damping) loses up to eps·CANCEL of
its digits to cancellation; the second moment is then taken about the mean, that segment by
quadrature (:func:`_quadrature`)."""

_SIG = (
    "void(f8[::1], f8[::1], f8[::1], f8[::1], f8[:, ::1], f8[:, ::1], f8[:, ::1], f8[:, ::1], "
    "f8[::1], f8[::1], c16[:, ::1], c16[:, ::1], f8[::1], i8[::1], f8[:, ::1])"
)


@register_jitable(error_model="numpy")
def _integral(z: complex, P: complex, T: float) -> complex:
    """∫_0^T e^{zτ} dτ given P = e^{zT}: (P − 1)/z, or T Σ (zT)^n/(n+1)! for |zT| <= 1/2."""
    w = z * T
    if w.real * w.real + w.imag * w.imag > 0.25:
        return (P - 1.0) / z
    s = 1.0 + 0.0j
    t = 1.0 + 0.0j
    for n in range(1, 17):
        t = t * w / (n + 1)
        s += t
    return T * s


@register_jitable(error_model="numpy")
def _integral_i(om: float, P: complex, T: float) -> complex:
    """∫_0^T e^{iωτ} dτ given P = e^{iωT} (ω real): −i(P − 1)/ω, a series for |ωT| <= 1/2."""
    if abs(om * T) > 0.5:
        return complex(P.imag / om, (1.0 - P.real) / om)
    return _integral(complex(0.0, om), P, T)


@register_jitable(error_model="numpy")
def _value(coef: np.ndarray, t: float) -> float:
    """Σ coef[m] t^m (Horner)."""
    p = 0.0
    for m in range(coef.size - 1, -1, -1):
        p = p * t + coef[m]
    return p


@register_jitable(error_model="numpy")
def _slopes(coef: np.ndarray, n: int, t: float) -> tuple[float, float]:
    """(p', p'') at t of p = Σ_{m<n} coef[m] t^m (Horner)."""
    p1 = 0.0
    p2 = 0.0
    for m in range(n - 1, 0, -1):
        p2 = p2 * t + p1
        p1 = p1 * t + m * coef[m]
    return p1, p2


@register_jitable(error_model="numpy")
def _stationary(
    coef: np.ndarray, n: int, sign: float, a: float, b: float, qa: float, qb: float
) -> float:
    """The zero of sign·p' in [a, b] (p: the first n terms of *coef*), where it falls from
    > 0 to <= 0: safeguarded Newton from the secant of sign·p' (its values qa, qb at the
    ends), stopped at a step of 1e-9 of the bracket (the value is then
    exact to round-off)."""
    t = a - qa * (b - a) / (qb - qa) if qb != qa else 0.5 * (a + b)
    if not (a < t < b):
        t = 0.5 * (a + b)
    stop = 1e-9 * (b - a)
    for _ in range(60):
        g, dg = _slopes(coef, n, t)
        g *= sign
        if g == 0.0:
            break
        if g > 0.0:
            a = t
        else:
            b = t
        tn = t - g / (sign * dg) if dg != 0.0 else 0.5 * (a + b)
        if not (a < tn < b):
            tn = 0.5 * (a + b)
        step = abs(tn - t)
        t = tn
        if step <= stop or b - a <= stop:
            break
    return t


@register_jitable(error_model="numpy")
def _refine(
    mode: int,
    sign: float,
    h: float,
    Q: np.ndarray,
    om: np.ndarray,
    a0: float,
    xh: float,
    vh: float,
    w2: float,
    sig2: float,
    F: float,
    M: float,
    re: np.ndarray,
    im: np.ndarray,
    coef: np.ndarray,
) -> float:
    """max of sign·f over [0, h] (offsets from a sample), f = ξ (mode 0) or F − M ξ''.

    *Q* holds the harmonic phasors q_k e^{iω_k τ} at the sample, (xh, vh) the homogeneous
    state there. The Taylor coefficients of f about the sample come from the closed form
    (harmonic k: (iω_k)^n; homogeneous: J^n y_h, J = [[0, 1], [−ω_j², −2σ]]): NTAYLOR of
    them, exact to round-off for |λδ| <= 0.8; the first NROOT locate the maxima.

    The bracket is scanned in NSCAN pieces for every maximum of sign·f: where sign·f' falls
    through zero, and where it keeps its sign over a piece but sign·f'' changes sign, at the
    pair of stationary points that the extremum of f' may hide there (two zeros of f' need a
    zero of f'' between them, Rolle). A slow swing with a faster small ripple on it can put
    such a pair inside one sampling step. Returns −inf when the bracket holds no maximum (the
    samples bound the extremum then). *re*, *im*, *coef* are work arrays.
    """
    off = 2 * mode  # F^{(n)} = −M ξ^{(n+2)}
    nt = coef.size
    nr = NROOT
    nh = Q.size
    for k in range(nh):
        re[k] = Q[k].real
        im[k] = Q[k].imag
    x, v = xh, vh
    scale = -M if mode == 1 else 1.0
    # all NTAYLOR coefficients (the values); the first NROOT locate the maxima
    for n in range(nt + off):
        m = n - off
        if m >= 0:
            d = x
            for k in range(nh):
                d += re[k]
            coef[m] = scale * d * INV_FACT[m]
        for k in range(nh):  # d/dτ: phasor times iω_k, homogeneous state times J
            r = -om[k] * im[k]
            im[k] = om[k] * re[k]
            re[k] = r
        x, v = v, -w2 * x - sig2 * v
    coef[0] += F if mode == 1 else a0
    best = -math.inf
    # NSCAN pieces; the first starts at the sample, whose f' and f'' are c1 and 2 c2
    ta = 0.0
    qa, ca = sign * coef[1], 2.0 * sign * coef[2]
    for piece in range(NSCAN):
        tb = h * (piece + 1) / NSCAN
        qb, cb = _slopes(coef, nr, tb)
        qb, cb = sign * qb, sign * cb
        a, b = 1.0, 0.0  # the bracket of a maximum, if any (a > b: none)
        qlo, qhi = qa, qb  # sign·f' at its ends
        if qa > 0.0 and qb <= 0.0:
            a, b = ta, tb
        elif (qa > 0.0) == (qb > 0.0) and (ca > 0.0) != (cb > 0.0):
            # f' has an extremum inside, where f'' = 0 (found by a few Illinois steps: f' is
            # flat there, so its value needs no precise location); a sign change of f' there
            # means two stationary points, the maximum at the first (f' > 0 at ta) or the
            # second (f' < 0 at ta)
            u, z, cu, cz = ta, tb, ca, cb
            tm, qm = ta, qa
            for _ in range(ILLINOIS):
                tm = u - cu * (z - u) / (cz - cu)
                qm, cm = _slopes(coef, nr, tm)
                qm, cm = sign * qm, sign * cm
                if (cm > 0.0) == (cu > 0.0):
                    u, cu = tm, cm
                    cz *= 0.5
                else:
                    z, cz = tm, cm
                    cu *= 0.5
            if (qm > 0.0) != (qa > 0.0):
                a, b, qlo, qhi = (ta, tm, qa, qm) if qa > 0.0 else (tm, tb, qm, qb)
        if a <= b:
            t = _stationary(coef, nr, sign, a, b, qlo, qhi)
            best = max(best, sign * _value(coef, t))
        ta, qa, ca = tb, qb, cb
    return best


@register_jitable(error_model="numpy")
def _slopes_at(
    mode: int, Q: np.ndarray, om: np.ndarray, xh: float, vh: float, w2: float, sig2: float, M: float
) -> tuple[float, float]:
    """(f', f'') at a sample from the closed form: f = ξ (mode 0) or F − M ξ'' (mode 1).
    Harmonic k contributes Re((iω_k)^n q_k), the homogeneous part (J^n y_h)_0 with
    J = [[0, 1], [−ω_j², −2σ]] (*sig2* = 2σ)."""
    n1 = 1 + 2 * mode
    x, v = xh, vh
    d1 = 0.0
    d2 = 0.0
    for n in range(n1 + 2):  # the homogeneous part's derivatives up to order n1 + 1
        if n == n1:
            d1 = x
        elif n == n1 + 1:
            d2 = x
        x, v = v, -w2 * x - sig2 * v
    for k in range(om.size):
        w = om[k]
        q = Q[k]
        if mode == 0:  # (iω) q and (iω)² q
            d1 += -w * q.imag
            d2 += -w * w * q.real
        else:  # (iω)³ q and (iω)⁴ q
            d1 += w * w * w * q.imag
            d2 += w * w * w * w * q.real
    scale = -M if mode == 1 else 1.0
    return scale * d1, scale * d2


@register_jitable(error_model="numpy")
def _quadrature(
    j: int,
    sig: float,
    xref: float,
    H: np.ndarray,
    Z: np.ndarray,
    om: np.ndarray,
    seg: np.ndarray,
) -> tuple[float, float]:
    """(∫(ξ − xref), ∫(ξ − xref)²) over segment j by 10-point Gauss–Legendre on sub-intervals
    with |λ|h <= 4 (error below 1e-12), ξ evaluated exactly at every node."""
    w2, T, a0 = seg[j, 0], seg[j, 1], seg[j, 2]
    hx, hv = seg[j, 13], seg[j, 14]
    lam = math.sqrt(w2) + sig
    for k in range(om.size):
        lam = max(lam, abs(om[k]))
    n = max(1, math.ceil(T * lam / 4.0))
    h = T / n
    m1 = 0.0
    m2 = 0.0
    for i in range(n):
        for q in range(GL_X.size):
            tau = (i + 0.5 * (GL_X[q] + 1.0)) * h
            C, Sn = cs(w2 - sig * sig, sig, tau)
            d = a0 - xref + (C + sig * Sn) * hx + Sn * hv
            for k in range(om.size):
                z = H[j, k] * Z[j, k] * complex(math.cos(om[k] * tau), math.sin(om[k] * tau))
                d += z.real
            wq = 0.5 * h * GL_W[q]
            m1 += wq * d
            m2 += wq * d * d
    return m1, m2


@register_jitable(error_model="numpy")
def n_samples(
    S: np.ndarray, dpsi: np.ndarray, nu: np.ndarray, M: float, c: float, rate: float
) -> int:
    """Number of extremum samples of one point (see :func:`_extrema`)."""
    sig = 0.5 * c / M
    wmax = 0.0
    for k in range(nu.size):
        wmax = max(wmax, abs(nu[k]) * rate)
    n = 0
    for j in range(S.size):
        lam = max(wmax, math.sqrt(S[j] / M) + 2.0 * sig)
        n += max(1, math.ceil(dpsi[j] / rate * lam / THETA)) + 1
    return n


@register_jitable(error_model="numpy")
def _extrema(
    M: float,
    F: float,
    sig: float,
    H: np.ndarray,
    Z: np.ndarray,
    om: np.ndarray,
    seg: np.ndarray,
    rot: np.ndarray,
    val: np.ndarray,
    stq: np.ndarray,
    sth: np.ndarray,
    re: np.ndarray,
    im: np.ndarray,
    coef: np.ndarray,
    out: np.ndarray,
) -> None:
    """out[3:7] = x_max, x_min, f_max, f_min over the period.

    Samples |λ|Δ <= THETA apart (values and states into *val*, *stq*, *sth*), then every
    step with a sample within the segment's bound Δ²/8·max|f''| of the best value so far,
    and whose end slopes allow a maximum inside, is scanned and refined (:func:`_refine`).
    These are not only the discrete local extrema of the samples: a maximum next to a
    minimum inside one step makes none. The bound uses |x_h^{(n)}| <= (ω_j + 2σ)^n
    ‖(ω_j x_h, v_h)‖/ω_j (the energy norm does not grow, ‖J‖ <= ω_j + 2σ in it).
    """
    nseg, nh = H.shape
    wmax = 0.0
    for k in range(nh):
        wmax = max(wmax, abs(om[k]))
    best0, best1, best2, best3 = -math.inf, math.inf, -math.inf, math.inf
    i0 = 0
    for j in range(nseg):
        w2, T, a0 = seg[j, 0], seg[j, 1], seg[j, 2]
        wj = math.sqrt(w2)
        lam = max(wmax, wj + 2.0 * sig)
        N = max(1, math.ceil(T * lam / THETA))
        dt = T / N
        C, Sn = cs(w2 - sig * sig, sig, dt)
        g00, g01, g10, g11 = C + sig * Sn, Sn, -w2 * Sn, C - sig * Sn
        bx = 0.0
        bf = 0.0
        for k in range(nh):
            q = H[j, k] * Z[j, k]
            stq[i0, k] = q
            rot[k] = complex(math.cos(om[k] * dt), math.sin(om[k] * dt))
            w4 = om[k] * om[k]
            aq = abs(q)
            bx += aq * w4
            bf += aq * w4 * w4
        xh, vh = seg[j, 13], seg[j, 14]
        en = math.sqrt(w2 * xh * xh + vh * vh) / wj
        r2 = (wj + 2.0 * sig) * (wj + 2.0 * sig)
        seg[j, 15] = 0.125 * dt * dt * (bx + r2 * en)
        seg[j, 16] = 0.125 * dt * dt * M * (bf + r2 * r2 * en)
        seg[j, 17] = dt
        seg[j, 18] = N
        for i in range(N + 1):
            ii = i0 + i
            if i == N:  # the exact end state
                for k in range(nh):
                    stq[ii, k] = H[j, k] * Z[j + 1, k]
                xh, vh = seg[j, 19], seg[j, 20]
            elif i > 0:
                nxh = g00 * xh + g01 * vh
                vh = g10 * xh + g11 * vh
                xh = nxh
                for k in range(nh):
                    stq[ii, k] = stq[ii - 1, k] * rot[k]
            xx = a0 + xh
            acc = -w2 * xh - 2.0 * sig * vh
            for k in range(nh):
                z = stq[ii, k].real
                xx += z
                acc -= om[k] * om[k] * z
            ff = F - M * acc
            sth[ii, 0] = xh
            sth[ii, 1] = vh
            val[ii, 0] = xx
            val[ii, 1] = ff
            best0 = max(best0, xx)
            best1 = min(best1, xx)
            best2 = max(best2, ff)
            best3 = min(best3, ff)
        i0 += N + 1
    out[3], out[4], out[5], out[6] = best0, best1, best2, best3
    # refine the candidates
    i0 = 0
    for j in range(nseg):
        w2, a0 = seg[j, 0], seg[j, 2]
        dt = seg[j, 17]
        N = int(seg[j, 18])
        for e in range(4):
            col = e // 2
            s = 1.0 if e % 2 == 0 else -1.0
            margin = seg[j, 15 + col]
            known, qk, ck = -1, 0.0, 0.0  # the sample whose (f', f'') are in (qk, ck)
            for i in range(N):
                # step [τ_i, τ_i+1]: on it f <= max(f_i, f_i+1) + Δ²/8·max|f''| (the chord
                # plus the interpolation bound), so only steps within the margin of the best
                # value so far can hold the extremum; each is scanned whole (a maximum next to
                # a minimum inside one step gives no discrete local maximum of the samples)
                if max(s * val[i0 + i, col], s * val[i0 + i + 1, col]) + margin < s * out[3 + e]:
                    continue
                # a maximum inside needs s·f' to fall through zero, or (a pair) s·f'' to
                # change sign while s·f' keeps its sign: exact slopes at both samples first
                if known == i:  # the previous step's end sample
                    qa, ca = qk, ck
                else:
                    qa, ca = _slopes_at(
                        col, stq[i0 + i], om, sth[i0 + i, 0], sth[i0 + i, 1], w2, 2.0 * sig, M
                    )
                qb, cb = _slopes_at(
                    col, stq[i0 + i + 1], om, sth[i0 + i + 1, 0], sth[i0 + i + 1, 1], w2,
                    2.0 * sig, M,
                )  # fmt: skip
                known, qk, ck = i + 1, qb, cb
                qa, ca, qb, cb = s * qa, s * ca, s * qb, s * cb
                falls = qa > 0.0 >= qb
                pair = (qa > 0.0) == (qb > 0.0) and (ca > 0.0) != (cb > 0.0)
                if not (falls or pair):
                    continue
                r = _refine(
                    col,
                    s,
                    dt,
                    stq[i0 + i],
                    om,
                    a0,
                    sth[i0 + i, 0],
                    sth[i0 + i, 1],
                    w2,
                    2.0 * sig,
                    F,
                    M,
                    re,
                    im,
                    coef,
                )
                if r > s * out[3 + e]:
                    out[3 + e] = s * r
        i0 += N + 1


@register_jitable(error_model="numpy")
def _moments(
    sig: float,
    xref: float,
    x0: float,
    v0: float,
    H: np.ndarray,
    Z: np.ndarray,
    R: np.ndarray,
    om: np.ndarray,
    Q: np.ndarray,
    seg: np.ndarray,
    guard: bool,
) -> tuple[float, float, bool]:
    """(∫(ξ − xref), ∫(ξ − xref)², cancelled) over the period; stores the homogeneous states
    at the segment ends in *seg*. A segment whose ∫(ξ − xref)² is below 1/CANCEL of its
    largest parts ((a0 − xref)²T; the terms of the identities for ∫x_h² when σ ≥ √D) lost
    digits to cancellation (*cancelled*); with *guard* it is taken by quadrature instead, as
    are the nearly resonant segments always."""
    nseg, nh = H.shape
    cancelled = False
    s1 = 0.0
    s2 = 0.0
    x, v = x0, v0
    for j in range(nseg):
        w2, T, a0 = seg[j, 0], seg[j, 1], seg[j, 2]
        f00, f01, f10, f11 = seg[j, 7], seg[j, 8], seg[j, 9], seg[j, 10]
        hx0, hv0 = x - seg[j, 3], v - seg[j, 4]
        hx1 = f00 * hx0 + f01 * hv0
        hv1 = f10 * hx0 + f11 * hv0
        seg[j, 13], seg[j, 14], seg[j, 19], seg[j, 20] = hx0, hv0, hx1, hv1
        b0 = a0 - xref
        if seg[j, 21] > AMPLIFICATION:
            m1, m2 = _quadrature(j, sig, xref, H, Z, om, seg)
            s1 += m1
            s2 += m2
            x = seg[j, 5] + hx1
            v = seg[j, 6] + hv1
            continue
        # ∫ x_h and ∫ x_h² (see the module docstring)
        ixh = -((hv1 - hv0) + 2.0 * sig * (hx1 - hx0)) / w2
        D = w2 - sig * sig
        if D > 0.0 and sig * sig <= D:
            wd = math.sqrt(D)
            lam = complex(-sig, wd)
            h = complex(hx0, -(hv0 + sig * hx0) / wd)
            eT = complex(seg[j, 11], wd * seg[j, 12])
            ixx = 0.5 * (h * h * _integral(2.0 * lam, eT * eT, T)).real
            # ∫ e^{−2στ} = −expm1(−2σT)/(2σ), → T undamped
            e2 = -math.expm1(-2.0 * sig * T) / (2.0 * sig) if sig > 0.0 else T
            ixx += 0.5 * (h.real * h.real + h.imag * h.imag) * e2
            big = b0 * b0 * T
        else:
            ixv = 0.5 * (hx1 * hx1 - hx0 * hx0)
            ivv = -((hv1 * hv1 - hv0 * hv0) + 2.0 * w2 * ixv) / (4.0 * sig)
            ixx = (ivv - 2.0 * sig * ixv - (hx1 * hv1 - hx0 * hv0)) / w2
            # the parts of these identities cancel when the damping is heavy
            pv = (hv1 * hv1 + hv0 * hv0 + w2 * (hx1 * hx1 + hx0 * hx0)) / (4.0 * sig)
            px = sig * (hx1 * hx1 + hx0 * hx0) + abs(hx1 * hv1) + abs(hx0 * hv0)
            big = b0 * b0 * T + (pv + px) / w2
        m1 = b0 * T + ixh
        m2 = b0 * b0 * T + 2.0 * b0 * ixh + ixx
        big += 2.0 * abs(b0) * (abs(hv1) + abs(hv0) + 2.0 * sig * (abs(hx1) + abs(hx0))) / w2
        for k in range(nh):
            qk = H[j, k] * Z[j, k]
            Q[k] = qk
            Pk = R[j, k]
            mu_k = complex(0.0, om[k])
            hk = (qk * _integral_i(om[k], Pk, T)).real
            m1 += hk
            m2 += 2.0 * b0 * hk
            # ∫ e^{iω_k τ} x_h = [(J + μI)^{-1}(e^{μT} y_h(T) − y_h(0))]_0, μ = iω_k
            r0 = Pk * hx1 - hx0
            r1 = Pk * hv1 - hv0
            g = ((mu_k - 2.0 * sig) * r0 - r1) / (mu_k * (mu_k - 2.0 * sig) + w2)
            m2 += 2.0 * (qk * g).real
            # harmonic products: ½Re(q_k q_l E(i(ω_k+ω_l))) + ½Re(q_k q̄_l E(i(ω_k−ω_l)))
            m2 += 0.5 * (qk * qk * _integral_i(2.0 * om[k], Pk * Pk, T)).real
            m2 += 0.5 * (qk.real * qk.real + qk.imag * qk.imag) * T
            for ll in range(k):
                ql = Q[ll]
                Pl = R[j, ll]
                m2 += (qk * ql * _integral_i(om[k] + om[ll], Pk * Pl, T)).real
                m2 += (
                    qk * ql.conjugate() * _integral_i(om[k] - om[ll], Pk * Pl.conjugate(), T)
                ).real
        if big > CANCEL * abs(m2):
            if guard:
                m1, m2 = _quadrature(j, sig, xref, H, Z, om, seg)
            cancelled = True
        s1 += m1
        s2 += m2
        x = seg[j, 5] + hx1
        v = seg[j, 6] + hv1
    return s1, s2, cancelled


@register_jitable(error_model="numpy")
def _point(
    M: float,
    c: float,
    F: float,
    e0: float,
    S: np.ndarray,
    A: np.ndarray,
    B: np.ndarray,
    amp: np.ndarray,
    dpsi: np.ndarray,
    nu: np.ndarray,
    Z: np.ndarray,
    R: np.ndarray,
    rate: float,
    H: np.ndarray,
    seg: np.ndarray,
    Q: np.ndarray,
    om: np.ndarray,
    rot: np.ndarray,
    val: np.ndarray,
    stq: np.ndarray,
    sth: np.ndarray,
    re: np.ndarray,
    im: np.ndarray,
    coef: np.ndarray,
    out: np.ndarray,
) -> None:
    """One point: period map, fixed point, multiplier and metrics into *out* (see module)."""
    nseg = S.size
    nh = nu.size
    sig = 0.5 * c / M
    for k in range(nh):
        om[k] = nu[k] * rate
    resonant = False
    # ---- segment data and the period map y -> P y + q ----------------------------------
    p00, p01, p10, p11 = 1.0, 0.0, 0.0, 1.0
    q0, q1 = 0.0, 0.0
    total = 0.0
    for j in range(nseg):
        Sj = S[j]
        w2 = Sj / M
        T = dpsi[j] / rate
        a0 = (A[j] + B[j] * e0) / Sj
        xs, vs, xe, ve = a0, 0.0, a0, 0.0
        amplified = 0.0
        for k in range(nh):
            wk = om[k]
            den = complex(Sj - M * wk * wk, c * wk)
            if abs(den) <= 1e-13 * max(Sj, M * wk * wk):
                resonant = True  # undamped and exactly at resonance with this harmonic
                den = 1.0 + 0.0j
            h = B[j] * amp[k] / den
            H[j, k] = h
            amplified = max(amplified, Sj / abs(den))
            zs = h * Z[j, k]
            ze = h * Z[j + 1, k]
            xs += zs.real
            vs -= wk * zs.imag
            xe += ze.real
            ve -= wk * ze.imag
        C, Sn = cs(w2 - sig * sig, sig, T)
        f00, f01, f10, f11 = C + sig * Sn, Sn, -w2 * Sn, C - sig * Sn
        seg[j, 0] = w2
        seg[j, 1] = T
        seg[j, 2] = a0
        seg[j, 3] = xs
        seg[j, 4] = vs
        seg[j, 5] = xe
        seg[j, 6] = ve
        seg[j, 7] = f00
        seg[j, 8] = f01
        seg[j, 9] = f10
        seg[j, 10] = f11
        seg[j, 11] = C
        seg[j, 12] = Sn
        seg[j, 21] = amplified
        d0 = xe - (f00 * xs + f01 * vs)
        d1 = ve - (f10 * xs + f11 * vs)
        p00, p01, p10, p11 = compose(f00, f01, f10, f11, p00, p01, p10, p11)
        nq0 = f00 * q0 + f01 * q1 + d0
        nq1 = f10 * q0 + f11 * q1 + d1
        q0, q1 = nq0, nq1
        total += T
    mu, tol = multiplier(p00, p01, p10, p11, nseg)
    out[7] = mu
    out[10] = tol
    # the fixed point; none when the period map is singular or a harmonic was resonant
    found, x0, v0 = fixed_point(p00, p01, p10, p11, q0, q1)
    if resonant or not found:
        for i in (0, 1, 2, 3, 4, 5, 6, 8, 9):
            out[i] = math.nan
        return
    out[8] = x0
    out[9] = v0
    # ---- moments in closed form, about xref (the time average of the constants) ---------
    xref = 0.0
    for j in range(nseg):
        xref += seg[j, 2] * seg[j, 1]
    xref /= total
    s1, s2, cancelled = _moments(sig, xref, x0, v0, H, Z, R, om, Q, seg, False)
    mean_d = s1 / total
    var = s2 / total - mean_d * mean_d
    if cancelled or mean_d * mean_d > CANCEL * var:
        # the response is small beside the static steps a0_j − xref (high speed, heavy
        # damping): again about the mean, cancelling segments by quadrature of ξ itself
        xref += mean_d
        s1, s2, cancelled = _moments(sig, xref, x0, v0, H, Z, R, om, Q, seg, True)
        mean_d = s1 / total
        var = s2 / total - mean_d * mean_d
    out[0] = math.sqrt(max(var, 0.0))
    out[1] = xref + mean_d
    _extrema(M, F, sig, H, Z, om, seg, rot, val, stq, sth, re, im, coef, out)
    out[2] = out[3] - out[4]


@register_jitable(error_model="numpy")
def run_points(
    lo: int,
    hi: int,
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
) -> None:
    """Points lo..hi−1 of :func:`linear_batch`, with one set of work arrays."""
    nseg = dpsi.size
    nh = nu.size
    H = np.empty((nseg, nh), np.complex128)
    seg = np.empty((nseg, 22))
    Q = np.empty(nh, np.complex128)
    om = np.empty(nh)
    rot = np.empty(nh, np.complex128)
    re = np.empty(nh)
    im = np.empty(nh)
    coef = np.empty(NTAYLOR)
    size = 0
    for p in range(lo, hi):
        q = sets[p]
        size = max(size, n_samples(S[q], dpsi, nu, M[q], c[q], rates[p]))
    val = np.empty((size, 2))
    stq = np.empty((size, nh), np.complex128)
    sth = np.empty((size, 2))
    for p in range(lo, hi):
        q = sets[p]
        _point(
            M[q], c[q], F[q], e0[q], S[q], A[q], B[q], amp[q], dpsi, nu, Z, R, rates[p],
            H, seg, Q, om, rot, val, stq, sth, re, im, coef, out[p],
        )  # fmt: skip


# nogil: the CLI imports the plotting stack on another thread meanwhile (cli/_preload.py),
# and a large batch runs as blocks on Python threads (engine.run_linear)
@nb.njit(_SIG, cache=True, nogil=True, error_model="numpy")
def linear_batch(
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
) -> None:
    """Steady states of P points: point p has mesh frequency rates[p] and the parameter set
    sets[p] (rows of M, c, F, e0, S, A, B, amp); the phase data (dpsi, nu, Z, R) are shared.
    Writes out[p, :N_OUT] (see :data:`N_OUT`)."""
    run_points(0, rates.size, M, c, F, e0, S, A, B, amp, dpsi, nu, Z, R, rates, sets, out)
