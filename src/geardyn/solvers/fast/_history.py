"""Compiled time history of a linear steady state (``solve(..., solver="fast")``)."""

from __future__ import annotations

import numba as nb
import numpy as np

from ._freshness import refresh
from ._kernels import _mesh_force, amplitudes, particular, state_in_segment, te_value, transition

refresh(__name__)  # before the kernels below compile or load

_SIG = (
    "f8[:, ::1](f8, f8, f8, f8, f8[::1], f8[::1], f8[::1], f8[::1], f8[::1], f8, f8[::1], "
    "f8[::1], f8[::1], f8, f8, f8[::1])"
)


@nb.njit(_SIG, cache=True)
def linear_history(
    M: float,
    c: float,
    F: float,
    rate: float,
    S: np.ndarray,
    A: np.ndarray,
    B: np.ndarray,
    psi0: np.ndarray,
    dpsi: np.ndarray,
    e0: float,
    amp: np.ndarray,
    nu: np.ndarray,
    ph: np.ndarray,
    x0: float,
    v0: float,
    psi_eval: np.ndarray,
) -> np.ndarray:
    """(ξ, ξ', F_mesh) of the periodic steady state at the phases *psi_eval* (any range)."""
    nseg = S.size
    nh = nu.size
    hre = np.empty((nseg, nh))
    him = np.empty((nseg, nh))
    hx = np.empty(nseg)
    hv = np.empty(nseg)
    x, v = x0, v0
    for j in range(nseg):
        amplitudes(S[j], B[j], M, c, rate, amp, nu, ph, hre[j], him[j])
        xs, vs, _ = particular(psi0[j], S[j], A[j], B[j], e0, rate, hre[j], him[j], nu)
        hx[j], hv[j] = x - xs, v - vs
        f00, f01, f10, f11 = transition(S[j], M, c, dpsi[j] / rate)
        xe, ve, _ = particular(psi0[j] + dpsi[j], S[j], A[j], B[j], e0, rate, hre[j], him[j], nu)
        x = xe + f00 * hx[j] + f01 * hv[j]
        v = ve + f10 * hx[j] + f11 * hv[j]
    period = psi0[nseg - 1] + dpsi[nseg - 1] - psi0[0]
    out = np.empty((3, psi_eval.size))
    for i in range(psi_eval.size):
        p = psi0[0] + (psi_eval[i] - psi0[0]) % period
        j = nseg - 1
        for jj in range(nseg):
            if p < psi0[jj] + dpsi[jj]:
                j = jj
                break
        tau = (p - psi0[j]) / rate
        xx, vv, _ = state_in_segment(
            tau, psi0[j], rate, S[j], A[j], B[j], M, c, e0, hre[j], him[j], nu, hx[j], hv[j]
        )
        out[0, i] = xx
        out[1, i] = vv
        out[2, i] = _mesh_force(F, A[j], B[j], S[j], c, xx, vv, te_value(p, e0, amp, nu, ph))
    return out
