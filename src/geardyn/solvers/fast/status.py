"""Status codes of steady-state points: integers in the hot paths, text only when asked for.

A sweep of 10⁵ points returns one small integer per point; :func:`messages` turns them into
the per-point sentences (the same for every point of a code, with the point's own numbers
where a code has them: the subharmonic order, the periods a numerical point took to settle).
Points whose text cannot be derived from a code (a numerical failure with its exception, a
harmonic-balance failure) carry it in a sparse ``details`` mapping {index: text}.

Examples
--------
>>> import numpy as np
>>> messages(np.array([0, 2, 13]), method="exact period map")[1][:40]
'periodic steady state exists but is para'
>>> messages(np.array([13]))[0]
'subharmonic steady state of order 3 (period 3 excitation periods)'
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

__all__ = ["STATUS", "messages"]

OK = 0
NEUTRAL = 1
UNSTABLE = 2
RESONANT = 3
FAILED = 4
BACKLASH_SHOOTING = 10
BACKLASH_MARCHING = 11
BACKLASH_NEUTRAL = 19
NOT_SETTLED = -1
NUMERICAL_SETTLED = 20
NUMERICAL_NOT_SETTLED = 21
NUMERICAL_FAILED = 22
BACKLASH_IN_CONTACT = 23

STATUS: Mapping[int, str] = {
    OK: "periodic steady state ({method})",
    NEUTRAL: "periodic steady state ({method}); undamped: neutrally stable (|μ| = 1), "
    "transients never decay",
    UNSTABLE: "periodic steady state exists but is parametrically UNSTABLE (|μ| > 1 per mesh "
    "period beyond round-off; see the multiplier): the response grows",
    RESONANT: "no periodic solution: a harmonic or the period map is resonant (undamped "
    "resonance, a unit multiplier)",
    FAILED: "{method} failed",
    BACKLASH_SHOOTING: "period-1 steady state (shooting, stable)",
    BACKLASH_MARCHING: "period-1 steady state (marching)",
    BACKLASH_NEUTRAL: "period-1 periodic orbit of an undamped mesh (neutrally stable: "
    "transients never decay)",
    NOT_SETTLED: "not settled: no periodic response within {max_periods} periods (chaotic or slow)",
    NUMERICAL_SETTLED: "settled after {periods} periods",
    NUMERICAL_NOT_SETTLED: "not settled after {max_periods} periods",
    NUMERICAL_FAILED: "failed",
    BACKLASH_IN_CONTACT: "period-1 steady state in drive contact all period (the linear mesh's "
    "closed form, certified by one event-located period; stable)",
}
"""Text of every code; codes 12-18 are the backlash subharmonics of order code − 10. The
backlash codes are 10-19 and 23 (:data:`BACKLASH_IN_CONTACT`, added after the numerical ones:
codes are never renumbered)."""


def _text(code: int, method: str, periods: float, max_periods: int | None) -> str:
    if 12 <= code <= 18:
        k = code - 10
        return f"subharmonic steady state of order {k} (period {k} excitation periods)"
    text = STATUS.get(code, f"status {code}")
    return text.format(
        method=method,
        periods="?" if not np.isfinite(periods) else int(periods),
        max_periods="max_periods" if max_periods is None else max_periods,
    )


def messages(
    status: NDArray[np.int64],
    *,
    method: str = "",
    details: Mapping[int, str] | None = None,
    periods: NDArray[np.float64] | None = None,
    max_periods: int | None = None,
) -> tuple[str, ...]:
    """The sentence of every point (see the module docstring)."""
    codes = np.asarray(status, np.int64)
    cache: dict[int, str] = {}
    out = []
    per_point = periods is not None
    for i, c in enumerate(codes.tolist()):
        if details and i in details:
            out.append(details[i])
            continue
        if per_point and c == NUMERICAL_SETTLED:
            assert periods is not None
            out.append(_text(c, method, float(periods[i]), max_periods))
            continue
        text = cache.get(c)
        if text is None:
            text = cache[c] = _text(c, method, float("nan"), max_periods)
        out.append(text)
    return tuple(out)
