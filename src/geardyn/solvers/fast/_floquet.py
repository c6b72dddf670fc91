"""Compiled monodromy of a piecewise-constant Hill equation (the stability charts and the
Floquet multipliers of :mod:`geardyn.sweep.stability`; separate from the steady-state kernels so
that a chart compiles only this)."""

from __future__ import annotations

import numba as nb
import numpy as np

from ._freshness import refresh
from ._kernels import compose, cs, multiplier

refresh(__name__)  # before the kernels below compile or load

_MONO_SIG = "void(f8[::1], f8[::1], f8, f8, f8[::1], f8[:, ::1])"


@nb.njit(_MONO_SIG, cache=True, error_model="numpy")
def piecewise_monodromy(
    S: np.ndarray, dpsi: np.ndarray, M: float, c: float, rates: np.ndarray, out: np.ndarray
) -> None:
    """Homogeneous period map of M ξ'' + c ξ' + S_j ξ = 0 over the segments (S_j, Δψ_j) at
    every mesh frequency of *rates*: out[p] = (p00, p01, p10, p11, max|μ|, round-off bound)."""
    sig = 0.5 * c / M
    for p in range(rates.size):
        p00, p01, p10, p11 = 1.0, 0.0, 0.0, 1.0
        for j in range(S.size):
            w2 = S[j] / M
            C, Sn = cs(w2 - sig * sig, sig, dpsi[j] / rates[p])
            f00, f01, f10, f11 = C + sig * Sn, Sn, -w2 * Sn, C - sig * Sn
            p00, p01, p10, p11 = compose(f00, f01, f10, f11, p00, p01, p10, p11)
        mu, tol = multiplier(p00, p01, p10, p11, S.size)
        out[p, 0], out[p, 1], out[p, 2], out[p, 3] = p00, p01, p10, p11
        out[p, 4], out[p, 5] = mu, tol
