"""Resonances on the sweep axes: mesh-order critical speeds, their band, ISO n_E1, ISO K_v.

The mesh excites the reduced model at k·ω_mesh = k z1 Ω1 (k = 1, 2, ... the harmonic orders of
the mesh stiffness and TE), so the critical pinion speeds are

    Ω_k = ω_n / (k z1)     [rad/s]      (n_k = 60 ω_n / (2π k z1) [1/min])

with ω_n = √(K̄/M). Because K varies over the mesh cycle, each critical speed spreads over the
band [√(K_min/M), √(K_max/M)]/(k z1). The ISO 6336-1 main resonance Ω_E1 = √(c_γα/m_red)/z1
(docs/theory.md § 8) is the k = 1 speed with the ISO stiffness; its ranges (subcritical, main
resonance, intermediate, supercritical) and the K_v curve (method B) overlay the simulated
dynamic factor. Parametric instabilities of a time-varying stiffness sit near
ω_mesh ≈ 2ω_n/k (see :mod:`.stability`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _checks as chk
from ..errors import InputError

__all__ = ["IsoOverlay", "ResonanceMarkers", "iso_overlay", "resonance_markers"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, slots=True, kw_only=True)
class ResonanceMarkers:
    """Critical pinion speeds [rad/s] of the mesh orders k and their stiffness bands."""

    orders: tuple[int, ...]
    speeds: FloatArray
    band_low: FloatArray
    band_high: FloatArray
    parametric: FloatArray
    natural_frequency: float

    def __post_init__(self) -> None:
        chk.freeze_arrays(self)

    def as_rows(self) -> list[dict[str, float]]:
        return [
            {
                "order": float(k),
                "speed": float(s),
                "band_low": float(lo),
                "band_high": float(hi),
                "parametric": float(p),
            }
            for k, s, lo, hi, p in zip(
                self.orders,
                self.speeds,
                self.band_low,
                self.band_high,
                self.parametric,
                strict=True,
            )
        ]


def resonance_markers(model: Any, orders: int | tuple[int, ...] = 3) -> ResonanceMarkers:
    """Mesh-order critical speeds Ω_k = ω_n/(k z1) with their bands (see the module docstring).

    ``parametric`` holds the speeds of the principal parametric resonances ω_mesh = 2ω_n/k.

    Examples
    --------
    >>> from geardyn.models import KuboMesh
    >>> from geardyn.stiffness import RectangularStiffness
    >>> m = KuboMesh(mass=1.0, mesh_force=1e3, teeth_pinion=20,
    ...              stiffness=RectangularStiffness(single_pair_stiffness=2e8, contact_ratio=1.5))
    >>> mk = resonance_markers(m, 2)
    >>> [round(float(v), 3) for v in mk.speeds]   # ω_n = √(3e8) = 17320.5 rad/s
    [866.025, 433.013]
    """
    ks = tuple(range(1, orders + 1)) if isinstance(orders, int) else tuple(orders)
    if not ks or any(int(k) < 1 for k in ks):
        raise InputError(f"orders must be positive integers (got {orders!r})")
    k = model.nominal_stiffness
    M = float(model.mass)
    z1 = int(model.teeth_pinion)
    wn = math.sqrt(float(k.mean) / M)
    lo = math.sqrt(float(k.minimum) / M)
    hi = math.sqrt(float(k.maximum) / M)
    kk = np.asarray(ks, float)
    return ResonanceMarkers(
        orders=ks,
        speeds=wn / (kk * z1),
        band_low=lo / (kk * z1),
        band_high=hi / (kk * z1),
        parametric=2.0 * wn / (kk * z1),
        natural_frequency=wn,
    )


@dataclass(frozen=True, slots=True, kw_only=True)
class IsoOverlay:
    """ISO 6336-1 method B along the sweep: Ω_E1, N, ranges and K_v per speed."""

    resonance_speed: float
    lower_limit: float
    speeds: FloatArray
    resonance_ratio: FloatArray
    ranges: tuple[str, ...]
    dynamic_factor: FloatArray
    range_edges: Mapping[str, float]

    def __post_init__(self) -> None:
        chk.freeze_arrays(self)
        object.__setattr__(self, "range_edges", MappingProxyType(dict(self.range_edges)))


def iso_overlay(
    pair: Any,
    speeds: ArrayLike,
    *,
    pinion_torque: float,
    effective_base_pitch_deviation: float,
    effective_profile_form_deviation: float,
    tip_relief: float,
    application_factor: float = 1.0,
) -> IsoOverlay:
    """K_v by ISO 6336-1 method B at every pinion speed [rad/s], for the overlay.

    Parameters
    ----------
    pair
        A :class:`~geardyn.geometry.GearPair`.
    pinion_torque
        T1 [N·m] (for the unit load K_A F_t/b).
    effective_base_pitch_deviation, effective_profile_form_deviation, tip_relief
        f_pb,eff, f_fα,eff, C_a [m] (see :func:`geardyn.iso6336.dynamic_factor`).
    """
    from .. import iso6336

    s = chk.speeds("speeds", speeds)  # every speed > 0: only the first is checked below
    w = iso6336.unit_load(pair, pinion_torque, application_factor=application_factor)
    stiff = iso6336.single_tooth_stiffness(pair, unit_load=w)
    # every speed-independent part (Ω_E1, N_S, B_p, B_f, B_k, C_v) once, checked, at the first
    # speed; then N = Ω1/Ω_E1 and K_v(N) of method B at each (the arithmetic of dynamic_factor)
    kv = iso6336.dynamic_factor(
        pair,
        pinion_speed=float(s[0]),
        unit_load=w,
        stiffness=stiff,
        effective_base_pitch_deviation=effective_base_pitch_deviation,
        effective_profile_form_deviation=effective_profile_form_deviation,
        tip_relief=tip_relief,
    )
    oe1, ns = kv.resonance_speed, kv.lower_resonance_limit
    ratio = [float(sp) / oe1 for sp in s]
    factors = (kv.pitch_factor, kv.profile_factor, kv.tip_relief_factor, kv.coefficients)
    return IsoOverlay(
        resonance_speed=oe1,
        lower_limit=ns,
        speeds=s,
        resonance_ratio=np.array(ratio),
        ranges=tuple(iso6336.resonance_range(n, unit_load=w) for n in ratio),
        dynamic_factor=np.array([iso6336.evaluate_dynamic_factor(n, ns, *factors) for n in ratio]),
        range_edges={
            "subcritical": ns * oe1,
            "main resonance": 1.15 * oe1,
            "intermediate": 1.5 * oe1,
        },
    )
