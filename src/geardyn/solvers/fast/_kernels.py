"""Compiled kernels of the fast engine (numba, cached on disk): exact piecewise propagation.

Within one segment of constant coefficients the mesh equation is

    M ξ'' + c ξ' + S ξ = A + B ε(ψ),   ε(ψ) = e0 + Σ_k a_k sin(ν_k ψ + φ_k),  ψ = ω_mesh t,

whose solution is exact: a particular part (a constant plus one complex amplitude per harmonic)
and a homogeneous part e^{−στ}[x_h C(τ) + (v_h + σ x_h) Sn(τ)] with σ = c/2M, D = S/M − σ²,
C = cos(√D τ), Sn = sin(√D τ)/√D (cosh, sinh/√−D when overdamped; Taylor series when
|D|τ² is small, so critical damping has no 0/0). These are the closed forms of
:mod:`geardyn.solvers.exact` written for compiled scalar loops.

These scalar pieces (and the 2×2 period-map algebra: :func:`compose`, :func:`fixed_point`,
:func:`multiplier`) are shared by the kernels of this package (:mod:`._linear`,
:mod:`._backlash`, :mod:`._history`, :mod:`._hill`, :mod:`._floquet`); they carry no explicit
signatures, so each is compiled only inside the kernels that use it.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from ._freshness import refresh

refresh(__name__)  # records the source this process compiles or loads (see _freshness)

# 10-point Gauss–Legendre nodes/weights on [-1, 1] (numpy.polynomial.legendre.leggauss(10))
_GL_X, _GL_W = np.polynomial.legendre.leggauss(10)
GL_X = np.ascontiguousarray(_GL_X)
GL_W = np.ascontiguousarray(_GL_W)
EPS = 2.220446049250313e-16


@nb.njit(cache=True)
def multiplier(p00: float, p01: float, p10: float, p11: float, factors: int) -> tuple[float, float]:
    """(max|μ|, bound of its round-off) of the 2×2 monodromy P, a product of *factors* maps.

    The bound propagates rounding of order (factors + 2)·eps in the entries of P to its trace
    and determinant, and from them to the eigenvalues (complex pair: |μ| = √det; real pair:
    |tr|/2 + √disc; a double root, where √ amplifies, gets √ of the discriminant's error).
    The entries of the state matrix carry units (p01 ~ 1/ω, p10 ~ ω) but the bound uses only
    the invariant products p00·p11 and p01·p10.
    """
    tr = p00 + p11
    det = p00 * p11 - p01 * p10
    g = 8.0 * (factors + 2) * EPS
    etr = g * (abs(p00) + abs(p11))
    edet = g * (abs(p00 * p11) + abs(p01 * p10))
    disc = 0.25 * tr * tr - det
    edisc = 0.5 * abs(tr) * etr + edet
    if disc > edisc:
        r = math.sqrt(disc)
        return 0.5 * abs(tr) + r, 0.5 * etr + 0.5 * edisc / r
    if disc < -edisc:
        mu = math.sqrt(max(det, 0.0))
        return mu, (0.5 * edet / mu if mu > 0.0 else math.sqrt(edet))
    return 0.5 * abs(tr) + math.sqrt(max(disc, 0.0)), 0.5 * etr + math.sqrt(edisc)


@nb.njit(cache=True)
def compose(
    f00: float, f01: float, f10: float, f11: float, p00: float, p01: float, p10: float, p11: float
) -> tuple[float, float, float, float]:
    """The 2×2 product Φ·P (a step's transition matrix after the period map so far)."""
    return (
        f00 * p00 + f01 * p10,
        f00 * p01 + f01 * p11,
        f10 * p00 + f11 * p10,
        f10 * p01 + f11 * p11,
    )


@nb.njit(cache=True)
def fixed_point(
    p00: float, p01: float, p10: float, p11: float, q0: float, q1: float
) -> tuple[bool, float, float]:
    """(found, x0, v0): the fixed point of the period map y -> P y + q, (I − P) y0 = q.

    Not found (a unit multiplier: undamped resonance) when det(I − P) = 1 − tr P + det P
    vanishes relative to its terms (similarity invariants only: the entries of P carry the
    units of the state), or when P, q are not finite.
    """
    a00, a01, a10, a11 = 1.0 - p00, -p01, -p10, 1.0 - p11
    dd = a00 * a11 - a01 * a10
    tr = p00 + p11
    det = p00 * p11 - p01 * p10
    if abs(dd) <= 1e-12 * (1.0 + abs(tr) + abs(det)) or not math.isfinite(dd + q0 + q1):
        return False, math.nan, math.nan
    return True, (a11 * q0 - a01 * q1) / dd, (-a10 * q0 + a00 * q1) / dd


@nb.njit(cache=True)
def cs(D: float, sigma: float, tau: float) -> tuple[float, float]:
    """C = e^{−στ}cos(√D τ), Sn = e^{−στ}sin(√D τ)/√D (hyperbolic for D < 0), stable."""
    u = D * tau * tau
    if abs(u) < 1e-3:
        e = math.exp(-sigma * tau)
        c = 1.0 - u / 2.0 + u * u / 24.0 - u * u * u / 720.0
        s = tau * (1.0 - u / 6.0 + u * u / 120.0 - u * u * u / 5040.0)
        return e * c, e * s
    if D > 0.0:
        w = math.sqrt(D)
        e = math.exp(-sigma * tau)
        return e * math.cos(w * tau), e * math.sin(w * tau) / w
    w = math.sqrt(-D)
    wt = w * tau
    if wt > 20.0:
        ep = math.exp((w - sigma) * tau)
        em = math.exp(-(w + sigma) * tau)
        return 0.5 * (ep + em), 0.5 * (ep - em) / w
    e = math.exp(-sigma * tau)
    sh = 0.5 * (math.expm1(wt) - math.expm1(-wt))
    ch = 1.0 + 0.5 * (math.expm1(wt) + math.expm1(-wt))
    return e * ch, e * sh / w


@nb.njit(cache=True)
def particular(
    psi: float,
    S: float,
    A: float,
    B: float,
    e0: float,
    rate: float,
    hre: np.ndarray,
    him: np.ndarray,
    nu: np.ndarray,
) -> tuple[float, float, float]:
    """Particular solution (ξ_p, ξ_p', ξ_p'') at phase ψ in a segment with S > 0."""
    x = (A + B * e0) / S
    v = 0.0
    a = 0.0
    for k in range(nu.size):
        arg = nu[k] * psi
        ca = math.cos(arg)
        sa = math.sin(arg)
        w = nu[k] * rate
        re = hre[k] * ca - him[k] * sa
        im = hre[k] * sa + him[k] * ca
        x += re
        v -= w * im
        a -= w * w * re
    return x, v, a


@nb.njit(cache=True)
def amplitudes(
    S: float,
    B: float,
    M: float,
    c: float,
    rate: float,
    amp: np.ndarray,
    nu: np.ndarray,
    ph: np.ndarray,
    hre: np.ndarray,
    him: np.ndarray,
) -> None:
    """Complex amplitudes H_k = B a_k e^{i(φ_k − π/2)}/(S − M ω_k² + i c ω_k), in place."""
    for k in range(nu.size):
        w = nu[k] * rate
        dr = S - M * w * w
        di = c * w
        # numerator B a (sin φ − i cos φ)
        nr = B * amp[k] * math.sin(ph[k])
        ni = -B * amp[k] * math.cos(ph[k])
        den = dr * dr + di * di
        if den <= (1e-13 * max(S, M * w * w)) ** 2:
            # undamped and exactly at resonance with this harmonic: no periodic solution
            hre[k] = math.nan
            him[k] = math.nan
            continue
        hre[k] = (nr * dr + ni * di) / den
        him[k] = (ni * dr - nr * di) / den


@nb.njit(cache=True)
def te_value(psi: float, e0: float, amp: np.ndarray, nu: np.ndarray, ph: np.ndarray) -> float:
    s = e0
    for k in range(nu.size):
        s += amp[k] * math.sin(nu[k] * psi + ph[k])
    return s


@nb.njit(cache=True)
def state_in_segment(
    tau: float,
    psi0: float,
    rate: float,
    S: float,
    A: float,
    B: float,
    M: float,
    c: float,
    e0: float,
    hre: np.ndarray,
    him: np.ndarray,
    nu: np.ndarray,
    hx: float,
    hv: float,
) -> tuple[float, float, float]:
    """(ξ, ξ', ξ'') at τ after the segment start, homogeneous initial part (hx, hv)."""
    sigma = 0.5 * c / M
    w2 = S / M
    D = w2 - sigma * sigma
    C, Sn = cs(D, sigma, tau)
    xp, vp, ap = particular(psi0 + rate * tau, S, A, B, e0, rate, hre, him, nu)
    xh = hx * C + (hv + sigma * hx) * Sn
    vh = hv * C - (w2 * hx + sigma * hv) * Sn
    ah = -2.0 * sigma * vh - w2 * xh
    return xp + xh, vp + vh, ap + ah


@nb.njit(cache=True)
def transition(S: float, M: float, c: float, tau: float) -> tuple[float, float, float, float]:
    """Φ(τ) = [[C + σSn, Sn], [−ω² Sn, C − σSn]] for the state (ξ, ξ')."""
    sigma = 0.5 * c / M
    w2 = S / M
    C, Sn = cs(w2 - sigma * sigma, sigma, tau)
    return C + sigma * Sn, Sn, -w2 * Sn, C - sigma * Sn


@nb.njit(cache=True)
def _mesh_force(
    F: float, A: float, B: float, S: float, c: float, x: float, v: float, eps: float
) -> float:
    # F_mesh = F − M ξ'' = F − (A + B ε − c ξ' − S ξ)
    return F - A - B * eps + c * v + S * x
