"""Compiled backlash sweep: continuation over speeds, with the in-contact orbits taken from
the linear kernel.

While the teeth stay in drive-flank contact (δ = ξ − ε > b over the whole period) the
backlash mesh M ξ'' + c ξ' + K(ψ) g(ξ − ε) = F is the linear mesh
M ξ'' + c ξ' + K(ψ)(ξ − ε) = F shifted by b (the dead zone of ``docs/theory.md § 4``):
ξ = ξ_lin + b, with the same ξ', ξ'' and mesh force F − M ξ'' = K(δ − b) + c ξ'. Its steady
state, metrics and multiplier are then the linear kernel's (:mod:`._linear`, exact closed
form), and one event-located period of the backlash propagation (:func:`._backlash._period`)
certifies them: started from the linear fixed point shifted by b, the period must start in
drive contact, cross no contact surface (crossings and grazing are located exactly there)
and return to its start within the sweep's tolerance.

That costs one plain period instead of the shooting iterations and the recorded period of
:func:`._backlash.backlash_point` (the recorded period alone costs about five plain ones),
and it is used only where continuation would find the same orbit: at a point that follows an
orbit in full contact (or the first point, started in drive contact by default). Every other
point is solved by :func:`._backlash.backlash_point` from the previous point's orbit, so a
sweep that follows a contact-loss branch stays on it.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numba.extending import register_jitable

from ._backlash import (
    STABLE,
    _max_multiplier,
    _period,
    _regime,
    _te_d,
    backlash_point,
    contact_amplitudes,
    scales,
)
from ._freshness import refresh

refresh(__name__)  # before the kernels below compile or load
# inner functions: register_jitable (compiled into the entry kernels, see .warm)

IN_CONTACT = -2
"""Kernel status of a point whose orbit is the certified in-contact linear orbit (the codes of
:func:`._backlash.backlash_point` are 0..9 and −1)."""


@register_jitable
def in_contact(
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
    tol: float,
    lin: np.ndarray,
    out: np.ndarray,
    cross: np.ndarray,
    record: bool,
) -> bool:
    """The in-contact steady state from the linear kernel's outputs *lin* (``._linear``
    :data:`~._linear.N_OUT` columns), certified by one backlash period (see the module);
    fills *out* (:data:`~._backlash.N_OUT_B`) and returns True, or returns False and leaves
    the point to :func:`~._backlash.backlash_point`. *record* must be False (a runtime flag:
    numba would compile :func:`_period` once more for a literal)."""
    x, v = lin[8] + b, lin[9]
    if not (math.isfinite(x) and math.isfinite(v) and lin[7] < STABLE):
        return False
    e, de, _ = _te_d(psi0[0], rate, e0, amp, nu, ph)
    if _regime(x - e, v - de, b) != 1:
        return False
    hre, him, wfast = contact_amplitudes(K, M, c, rate, amp, nu, ph)
    scale_x, scale_v = scales(K, F, b, amp, wfast)
    dummy = np.zeros(11)
    px, pv, a00, a01, a10, a11, nc = _period(
        M, c, F, b, rate, K, psi0, dpsi, e0, amp, nu, ph, hre, him, wfast, x, v, record,
        dummy, cross,
    )  # fmt: skip
    if nc != 0 or not abs(px - x) / scale_x + abs(pv - v) / scale_v < tol:
        return False
    mu = _max_multiplier(a00, a01, a10, a11)
    if not mu < STABLE:
        return False
    out[0] = lin[0]
    out[1] = lin[1] + b
    out[2] = lin[2]
    out[3] = lin[3] + b
    out[4] = lin[4] + b
    out[5] = lin[5]
    out[6] = lin[6]
    out[7] = mu
    out[8] = x
    out[9] = v
    out[10] = 0.0  # time apart
    out[11] = 0.0  # time on the back flanks
    out[12] = 1.0  # periods propagated
    out[13] = 0.0  # impacts
    out[14] = 0.0  # crossings
    out[15] = 1.0  # order
    return True


_SWEEP_SIG = (
    "void(f8, f8, f8, f8, f8[::1], f8[::1], f8[::1], f8[::1], f8, f8[::1], f8[::1], f8[::1], "
    "f8, f8, i8, f8, f8[:, ::1], b1, f8[:, ::1], f8[:, ::1], i8[::1])"
)


# nogil: the CLI imports the plotting stack on another thread meanwhile (cli/_preload.py)
@nb.njit(_SWEEP_SIG, cache=True, nogil=True)
def backlash_sweep(
    M: float,
    c: float,
    F: float,
    b: float,
    rates: np.ndarray,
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
    lin: np.ndarray,
    contact_start: bool,
    out: np.ndarray,
    cross: np.ndarray,
    status: np.ndarray,
) -> None:
    """The steady state at every mesh frequency of *rates*, in order, each point started
    from the previous one (continuation); out[i], cross[i] and status[i] per point
    (:data:`IN_CONTACT`, or the code of :func:`._backlash.backlash_point`).

    *lin* [i] holds the linear kernel's outputs of the in-contact mesh at rates[i] (NaN rows
    where there are none); they are used after an orbit in full contact, and at the first
    point when *contact_start* (the default start in drive contact), see the module.
    """
    x, v = x_init, v_init
    follows_contact = contact_start
    plain = max_periods < 0  # False: a runtime flag, see in_contact
    for i in range(rates.size):
        if follows_contact and in_contact(
            M, c, F, b, rates[i], K, psi0, dpsi, e0, amp, nu, ph, tol, lin[i], out[i],
            cross[i], plain,
        ):  # fmt: skip
            status[i] = IN_CONTACT
        else:
            status[i] = backlash_point(
                M, c, F, b, rates[i], K, psi0, dpsi, e0, amp, nu, ph, x, v, max_periods, tol,
                out[i], cross[i],
            )  # fmt: skip
        follows_contact = (
            (status[i] == 0 or status[i] == IN_CONTACT)
            and out[i, 14] == 0.0
            and out[i, 10] == 0.0
            and out[i, 11] == 0.0
        )
        if math.isfinite(out[i, 8]):
            x, v = out[i, 8], out[i, 9]
