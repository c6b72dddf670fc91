"""Compiled Gauss collocation of the Hill equation M ξ'' + c ξ' + S(ψ) ξ = g(ψ) (smooth S).

One excitation period of ψ = ω_mesh t is cut into N equal steps; on each step the state moves
by the s-stage Gauss–Legendre collocation method (implicit Runge–Kutta of order 2s = 12,
A-stable and symplectic: undamped steps keep det Φ = 1). For this linear system the stage
equations of the velocity stages V (the displacement stages are X = x_n + h A V) are

    (I + hγA + h² A K A) V = v_n 1 − h x_n A k + h A f,    k = S/M, f = g/M, γ = c/M,

an s × s system per step whose speed-independent parts (A K A, A k, A f at the nodes) are
computed once per model (:mod:`.smooth`). Solving it for the unit states and for the forcing
gives the step's transition matrix and affine part exactly (to the method's order): their
product over the period is the period map, its fixed point the periodic steady state and its
eigenvalues the Floquet multipliers (``docs/theory.md § 12.1``).

Mean and mean square are the Gauss sums h Σ b_i X_i and h Σ b_i X_i² (superconvergent: the
quadrature variables z' = ξ, z' = ξ² augment the system and the method keeps its order 2s).
The kernel also returns ξ and the mesh force F − g + c ξ' + S ξ at the N step ends, from which
:mod:`.smooth` takes the extrema.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numpy.polynomial import legendre

from ._freshness import refresh
from ._kernels import compose, fixed_point, multiplier

refresh(__name__)  # before the kernels below compile or load

STAGES = 6


def _butcher(s: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A, b, c) of the s-stage Gauss–Legendre method on [0, 1].

    a_ij = b_j Σ_k (2k+1) P̃_k(c_j) ∫_0^{c_i} P̃_k, P̃_k the shifted Legendre polynomials and
    ∫_0^x P̃_k = (P̃_{k+1}(x) − P̃_{k−1}(x))/(2(2k+1)) — no Vandermonde solve (exact to 1e-16,
    checked against mpmath in the tests)."""
    x, w = legendre.leggauss(s)
    c = 0.5 * (x + 1.0)
    b = 0.5 * w

    def shifted(k: int, t: np.ndarray) -> np.ndarray:
        e = np.zeros(k + 1)
        e[k] = 1.0
        return np.asarray(legendre.legval(2.0 * t - 1.0, e))

    A = np.zeros((s, s))
    for k in range(s):
        integ = c if k == 0 else (shifted(k + 1, c) - shifted(k - 1, c)) / (2.0 * (2 * k + 1))
        A += np.outer(integ, (2 * k + 1) * shifted(k, c) * b)
    return np.ascontiguousarray(A), np.ascontiguousarray(b), np.ascontiguousarray(c)


A_GL, B_GL, C_GL = _butcher(STAGES)

N_OUT = 6
"""Outputs per point: rms, mean, mu (per excitation period), mu_tol, x0, v0."""

_SIG = (
    "void(f8[:, ::1], f8[:, :, ::1], f8[:, ::1], f8[:, ::1], f8[:, ::1], f8[:, ::1], f8, f8, "
    "f8, f8, f8[::1], f8[:, ::1], f8[:, ::1], f8[:, ::1])"
)


@nb.njit(cache=True, error_model="numpy")
def _step(
    n: int,
    h: float,
    gam: float,
    kS: np.ndarray,
    AkA: np.ndarray,
    Ak: np.ndarray,
    Af: np.ndarray,
    kf: np.ndarray,
    mat: np.ndarray,
    rhs: np.ndarray,
    X: np.ndarray,
    forced: bool,
) -> tuple[float, float, float, float, float, float]:
    """Transition (p00, p01, p10, p11) and affine part (q0, q1) of step n; the stage
    displacements for the unit states and the forcing into X[0:3, :]."""
    s = STAGES
    for i in range(s):
        for j in range(s):
            mat[i, j] = h * gam * A_GL[i, j] + h * h * AkA[n, i, j]
        mat[i, i] += 1.0
        rhs[0, i] = -h * Ak[n, i]
        rhs[1, i] = 1.0
        rhs[2, i] = h * Af[n, i] if forced else 0.0
    # Gaussian elimination with partial pivoting, three right-hand sides
    for col in range(s):
        piv = col
        big = abs(mat[col, col])
        for r in range(col + 1, s):
            if abs(mat[r, col]) > big:
                piv, big = r, abs(mat[r, col])
        if piv != col:
            for j in range(s):
                mat[col, j], mat[piv, j] = mat[piv, j], mat[col, j]
            for q in range(3):
                rhs[q, col], rhs[q, piv] = rhs[q, piv], rhs[q, col]
        d = mat[col, col]
        for r in range(col + 1, s):
            f = mat[r, col] / d
            if f != 0.0:
                for j in range(col + 1, s):
                    mat[r, j] -= f * mat[col, j]
                for q in range(3):
                    rhs[q, r] -= f * rhs[q, col]
    for q in range(3):
        for i in range(s - 1, -1, -1):
            acc = rhs[q, i]
            for j in range(i + 1, s):
                acc -= mat[i, j] * rhs[q, j]
            rhs[q, i] = acc / mat[i, i]
    # rhs now holds V for the states (1, 0), (0, 1) and the forcing; X = x_n + h A V, and
    # x_{n+1} = x_n + h Σ b V, v_{n+1} = v_n + h Σ b (−k X − γ V + f)
    xv = xa = vv = va = fv = fa = 0.0
    for i in range(s):
        ax = 0.0
        av = 0.0
        af = 0.0
        for j in range(s):
            ax += A_GL[i, j] * rhs[0, j]
            av += A_GL[i, j] * rhs[1, j]
            af += A_GL[i, j] * rhs[2, j]
        X0 = 1.0 + h * ax
        X1 = h * av
        X2 = h * af
        X[0, i], X[1, i], X[2, i] = X0, X1, X2
        k = kS[n, i]
        bi = B_GL[i]
        xv += bi * rhs[0, i]
        xa += bi * (-k * X0 - gam * rhs[0, i])
        vv += bi * rhs[1, i]
        va += bi * (-k * X1 - gam * rhs[1, i])
        fv += bi * rhs[2, i]
        fa += bi * (-k * X2 - gam * rhs[2, i] + (kf[n, i] if forced else 0.0))
    return 1.0 + h * xv, h * vv, h * xa, 1.0 + h * va, h * fv, h * fa


@nb.njit(_SIG, cache=True, error_model="numpy")
def hill_batch(
    kS: np.ndarray,
    AkA: np.ndarray,
    Ak: np.ndarray,
    Af: np.ndarray,
    kf: np.ndarray,
    Se_ge: np.ndarray,
    M: float,
    c: float,
    F: float,
    dpsi: float,
    rates: np.ndarray,
    out: np.ndarray,
    xs: np.ndarray,
    fs: np.ndarray,
) -> None:
    """Steady states at the mesh frequencies *rates*: out[p] (see :data:`N_OUT`) and ξ, the
    mesh force at the N step ends in xs[p], fs[p].

    kS, kf: S/M and g/M at the nodes (N steps × STAGES); AkA, Ak, Af: the speed-independent
    products A K A, A k, A f of the stage equations; Se_ge: (2, N) the stiffness S and the
    forcing g at the step starts; dpsi the step in ψ.
    """
    N = kS.shape[0]
    s = STAGES
    gam = c / M
    mat = np.empty((s, s))
    rhs = np.empty((3, s))
    X = np.empty((3, s))
    trans = np.empty((N, 6))
    stages = np.empty((N, 3, s))
    for p in range(rates.size):
        h = dpsi / rates[p]
        p00, p01, p10, p11, q0, q1 = 1.0, 0.0, 0.0, 1.0, 0.0, 0.0
        for n in range(N):
            f00, f01, f10, f11, g0, g1 = _step(n, h, gam, kS, AkA, Ak, Af, kf, mat, rhs, X, True)
            trans[n, 0], trans[n, 1], trans[n, 2], trans[n, 3] = f00, f01, f10, f11
            trans[n, 4], trans[n, 5] = g0, g1
            for q in range(3):
                for i in range(s):
                    stages[n, q, i] = X[q, i]
            p00, p01, p10, p11 = compose(f00, f01, f10, f11, p00, p01, p10, p11)
            nq0 = f00 * q0 + f01 * q1 + g0
            nq1 = f10 * q0 + f11 * q1 + g1
            q0, q1 = nq0, nq1
        mu, tol = multiplier(p00, p01, p10, p11, N)
        out[p, 2] = mu
        out[p, 3] = tol
        found, x0, v0 = fixed_point(p00, p01, p10, p11, q0, q1)
        if not found:
            out[p, 0] = out[p, 1] = out[p, 4] = out[p, 5] = math.nan
            for n in range(N):
                xs[p, n] = math.nan
                fs[p, n] = math.nan
            continue
        # moments about the first sample's static estimate (no cancellation), and samples
        xref = Se_ge[1, 0] / Se_ge[0, 0]
        x, v = x0, v0
        s1 = 0.0
        s2 = 0.0
        for n in range(N):
            xs[p, n] = x
            fs[p, n] = F - Se_ge[1, n] + c * v + Se_ge[0, n] * x
            for i in range(s):
                xi = x * stages[n, 0, i] + v * stages[n, 1, i] + stages[n, 2, i] - xref
                s1 += B_GL[i] * xi
                s2 += B_GL[i] * xi * xi
            nx = trans[n, 0] * x + trans[n, 1] * v + trans[n, 4]
            v = trans[n, 2] * x + trans[n, 3] * v + trans[n, 5]
            x = nx
        mean_d = s1 / N
        out[p, 0] = math.sqrt(max(s2 / N - mean_d * mean_d, 0.0))
        out[p, 1] = xref + mean_d
        out[p, 4] = x0
        out[p, 5] = v0


_MONO_SIG = "void(f8[:, ::1], f8[:, :, ::1], f8[:, ::1], f8, f8, f8[::1], f8[:, ::1])"


@nb.njit(_MONO_SIG, cache=True, error_model="numpy")
def hill_monodromy(
    kS: np.ndarray,
    AkA: np.ndarray,
    Ak: np.ndarray,
    gam: float,
    dpsi: float,
    rates: np.ndarray,
    out: np.ndarray,
) -> None:
    """Homogeneous period map of ξ'' + γ ξ' + k(ψ) ξ = 0 at every mesh frequency of *rates*:
    out[p] = (p00, p01, p10, p11, max|μ|, round-off bound of max|μ|)."""
    N = kS.shape[0]
    s = STAGES
    mat = np.empty((s, s))
    rhs = np.empty((3, s))
    X = np.empty((3, s))
    for p in range(rates.size):
        h = dpsi / rates[p]
        p00, p01, p10, p11 = 1.0, 0.0, 0.0, 1.0
        for n in range(N):
            f00, f01, f10, f11, _, _ = _step(n, h, gam, kS, AkA, Ak, Ak, kS, mat, rhs, X, False)
            p00, p01, p10, p11 = compose(f00, f01, f10, f11, p00, p01, p10, p11)
        mu, tol = multiplier(p00, p01, p10, p11, N)
        out[p, 0], out[p, 1], out[p, 2], out[p, 3] = p00, p01, p10, p11
        out[p, 4], out[p, 5] = mu, tol


_NEWTON_SIG = "void(c16[:, ::1], f8[::1], f8, f8, f8[::1])"


@nb.njit(_NEWTON_SIG, cache=True, error_model="numpy")
def trig_extremum(
    C: np.ndarray, t0: np.ndarray, sign: float, width: float, out: np.ndarray
) -> None:
    """Extremum of y(t) = Re Σ_m C[p, m] e^{2πimt/N} near t0[p] (N = 2(C.shape[1] − 1)), by
    Newton on y' kept within t0 ± width; out[p] = the extreme value (sign +1 max, −1 min)."""
    P, nm = C.shape
    N = 2 * (nm - 1)
    for p in range(P):
        t = t0[p]
        lo, hi = t - width, t + width
        best = -math.inf
        for it in range(5):
            z = complex(math.cos(2.0 * math.pi * t / N), math.sin(2.0 * math.pi * t / N))
            e = 1.0 + 0.0j
            y = 0.0
            d1 = 0.0
            d2 = 0.0
            for m in range(nm):
                ce = C[p, m] * e
                k = 2.0 * math.pi * m / N
                y += ce.real
                d1 -= k * ce.imag
                d2 -= k * k * ce.real
                e *= z
            best = max(best, sign * y)
            if it == 4 or d2 == 0.0:
                break
            tn = t - d1 / d2
            if not (lo <= tn <= hi):
                break
            t = tn
        out[p] = sign * best
