"""The speed sweep of a case with its resonance markers and the ISO 6336-1 overlay.

:func:`sweep_case` runs :func:`geardyn.sweep.sweep` over ``speed.range`` (up, down or both),
and adds the mesh-order critical speeds Ω_k = ω_n/(k z1) with their stiffness bands
(:func:`geardyn.sweep.resonance_markers`) and, when the gear geometry is known, the ISO
6336-1 main resonance n_E1 with its ranges and — with an ``[iso]`` section — the method-B K_v
at every speed (:func:`geardyn.sweep.iso_overlay`), to be drawn over the simulated dynamic
factor.

Examples
--------
>>> from geardyn.io import build, default_case
>>> st = sweep_case(build(default_case()))
>>> st.results[0].speeds.size, st.iso is not None
(600, True)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import iso6336
from ..errors import ConfigError
from ..io import Built
from ..models import BacklashMesh
from ..solvers.fast.engine import reusing_linear_rows
from ..sweep import (
    ResonanceMarkers,
    SweepResult,
    iso_overlay,
    quasi_static_peak,
    resonance_markers,
    sweep,
)
from .simulate import CONTACT_MODELS, check_run_length, fast_unsupported
from .summary import NO_ISO, iso_tip_relief

__all__ = [
    "CONTACT_MODELS",
    "ONE_SIDED",
    "IsoLines",
    "SweepStudy",
    "contact_loss",
    "contact_loss_model",
    "sweep_case",
    "sweep_speeds",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, slots=True, kw_only=True)
class IsoLines:
    """ISO 6336-1 along the sweep: n_E1 [rad/s], range edges [rad/s], K_v per speed (or None).

    ``mesh_stiffness`` is c_γα·b [N/m], the mean stiffness n_E1 is computed from (ISO 6336-1
    eq. 13 family); ``single_stiffness`` c′·b [N/m]; ``missing_kv`` says why K_v is None.
    """

    resonance_speed: float
    lower_limit: float
    range_edges: dict[str, float]
    dynamic_factor: FloatArray | None
    mesh_stiffness: float = math.nan
    single_stiffness: float = math.nan
    missing_kv: str = ""


@dataclass(frozen=True, slots=True, kw_only=True)
class SweepStudy:
    """Sweep results (one per direction), markers, ISO lines and notes.

    ``contact`` holds the sweeps of the contact-loss model (:func:`contact_loss_model`), run
    over the same speeds when the case's linear model loses contact somewhere
    (``sweep.contact_loss = 'resolve'``); ``contact_model`` describes it. ``quasi_static_force``
    is the low-speed peak of the mesh force (:func:`geardyn.sweep.quasi_static_peak`, NaN
    when undefined): F_max over it is the dynamic factor that compares with ISO K_v.
    """

    speeds: FloatArray
    results: tuple[SweepResult, ...]
    markers: ResonanceMarkers
    iso: IsoLines | None
    notes: tuple[str, ...]
    contact: tuple[SweepResult, ...] = ()
    contact_model: str = ""
    quasi_static_force: float = math.nan
    mean_stiffness: float = math.nan
    """K̄ [N/m] of the swept model (the critical speeds ω_n/(k z1) use it)"""
    stiffness_model: str = ""
    level: str = ""


def contact_loss(result: SweepResult) -> NDArray[np.bool_]:
    """Speeds where a *linear* model's mesh force turns negative: the teeth would separate,
    which that model does not describe (False everywhere for the backlash and eq. 39 models,
    which do)."""
    if result.model in CONTACT_MODELS:
        return np.zeros(result.speeds.size, bool)
    return np.asarray(result.min_mesh_force < 0, bool)


def sweep_speeds(built: Built) -> FloatArray:
    """The pinion speeds [rad/s] of ``speed.range``, ``points`` and ``spacing``."""
    sp = built.case.speed
    if sp.range is None:
        raise ConfigError(
            "speed.range is missing: the sweep needs range = ['1000 rpm', '15000 rpm'] in [speed]"
        )
    lo, hi = sp.range
    if sp.spacing == "log":
        return np.geomspace(lo, hi, sp.points)
    return np.linspace(lo, hi, sp.points)


def _iso(built: Built, speeds: FloatArray) -> IsoLines | None:
    pair, w = built.pair, built.unit_load
    if pair is None or w is None:
        return None
    iso = built.case.iso
    ca = iso_tip_relief(built)
    st = built.iso_stiffness  # on the common face width b = min(b1, b2), as ISO 6336-1
    stiff: dict[str, Any] = {
        "mesh_stiffness": math.nan if st is None else st.mesh_stiffness,
        "single_stiffness": math.nan if st is None else st.single_stiffness * st.face_width,
    }
    if iso is not None and ca is not None:
        ov = iso_overlay(
            pair,
            speeds,
            pinion_torque=built.case.load.torque,
            effective_base_pitch_deviation=iso.base_pitch_deviation,
            effective_profile_form_deviation=iso.profile_form_deviation,
            tip_relief=ca,
            application_factor=iso.application_factor,
        )
        return IsoLines(
            resonance_speed=ov.resonance_speed,
            lower_limit=ov.lower_limit,
            range_edges=dict(ov.range_edges),
            dynamic_factor=np.asarray(ov.dynamic_factor, float),
            **stiff,
        )
    oe1 = iso6336.resonance_speed(pair, unit_load=w)
    ns = iso6336.lower_resonance_limit(w)
    edges = {"subcritical": ns * oe1, "main resonance": 1.15 * oe1, "intermediate": 1.5 * oe1}
    return IsoLines(
        resonance_speed=oe1,
        lower_limit=ns,
        range_edges=edges,
        dynamic_factor=None,
        missing_kv=NO_ISO,
        **stiff,
    )


ONE_SIDED = 1e-3
"""Half-backlash [m] of the contact-loss model when the case gives none: 1 mm, far more than
the deflection of any tooth pair, so that the back flanks are never reached (checked: a back
contact would be reported)."""


def contact_loss_model(built: Built) -> tuple[BacklashMesh, str]:
    """The contact-loss companion of the case's linear model, and its description.

    The Kubo model (seed Fig. 3: the time-varying K0(F, ψ) and the unloaded TE ε̂0) with the
    dead zone of :class:`~geardyn.models.BacklashMesh`: in contact it is the linear model
    (ξ shifted by b), where the linear mesh force would turn negative the teeth separate. The
    half-backlash is ``model.half_backlash`` if the case gives it, else :data:`ONE_SIDED`.
    """
    m = built.one_dof
    b = built.case.model.half_backlash
    if b is None:
        what = (
            "the Kubo model with contact loss, one-sided (no model.half_backlash given: the "
            "teeth may separate, the back flanks are never reached)"
        )
        b = ONE_SIDED
    else:
        what = f"the Kubo model with backlash (b = {b * 1e6:.4g} µm, model.half_backlash)"
    model = BacklashMesh(
        mass=m.mass,
        mesh_force=m.mesh_force,
        stiffness=m.nominal_stiffness,
        transmission_error=m.transmission_error,
        damping_ratio=m.damping_ratio,
        teeth_pinion=m.teeth_pinion,
        backlash=b,
    )
    return model, what


def sweep_case(
    built: Built,
    *,
    executor: str | None = None,
    workers: int | None = None,
    checkpoint: str | None = None,
    direction: str | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> SweepStudy:
    """Sweep the case over ``speed.range`` (arguments override ``[sweep]``)."""
    cfg = built.case.sweep
    speeds = sweep_speeds(built)
    model = built.one_dof
    notes: list[str] = []
    if model is not built.model:
        notes.append("the 2-DOF level is swept through its reduced 1-DOF model (eq. 6, same ξ)")
    solver = None if cfg.solver == "auto" else cfg.solver
    reason = fast_unsupported(model)
    if solver is None and reason is not None:
        solver = "numerical"
        notes.append(f"swept with the numerical solver (period by period): {reason}")
    elif solver == "fast" and reason is not None:
        raise ConfigError(f"sweep.solver = 'fast' cannot sweep this case: {reason}; use 'auto'")
    if solver == "numerical":
        # the slowest speed costs the most natural periods; a point needs >= 2 periods
        check_run_length(
            built,
            float(speeds.min()),
            2.0,
            "the numerical sweep",
            "raise the first speed of speed.range"
            + ("" if reason else ", or use sweep.solver = 'auto' (the fast engine)"),
        )
    direction = direction or cfg.direction
    directions = ("up", "down") if direction == "both" else (direction,)
    if checkpoint is None and cfg.checkpoint is not None:
        checkpoint = str(built.case.resolve(cfg.checkpoint))  # relative to the case file

    def run(m: Any, prefix: str, how: str | None) -> list[SweepResult]:
        out = []
        for d in directions:
            where = None if checkpoint is None else f"{checkpoint}/{prefix}{d}"
            out.append(
                sweep(
                    m,
                    speeds,
                    solver=how,
                    direction=d,  # type: ignore[arg-type]
                    executor=executor or cfg.executor,
                    workers=workers or cfg.workers,
                    chunk_size=cfg.chunk_size,
                    checkpoint=where,
                    progress=progress,
                )
            )
        return out

    with reusing_linear_rows():  # the contact-loss sweep's in-contact orbits are these
        results = run(model, "", solver)
        contact: list[SweepResult] = []
        contact_what = ""
        lost = sum(int(np.count_nonzero(contact_loss(r))) for r in results)
        if lost and cfg.contact_loss == "resolve":
            companion, contact_what = contact_loss_model(built)
            why = fast_unsupported(companion)
            if why is None:
                contact = run(companion, "contact-", "fast")
                back = max(float(np.nanmax(r.back_contact_fraction)) for r in contact)
                if back > 0 and built.case.model.half_backlash is None:
                    notes.append(
                        "the one-sided contact-loss model reached the back flanks (|δ| > 1 mm): "
                        "give model.half_backlash"
                    )
            else:
                notes.append(
                    f"the contact-loss model was not run ({why}); the linear model is invalid "
                    "where its mesh force turns negative"
                )
    unstable = sum(int(np.count_nonzero(r.unstable)) for r in results)
    if unstable:
        notes.append(
            f"{unstable} speed(s) are parametrically unstable (Floquet multiplier > 1): the "
            "linear steady state exists there but is never reached"
        )
    unsettled = sum(int(np.count_nonzero(~r.settled)) for r in results)
    if unsettled:
        notes.append(f"{unsettled} speed(s) did not settle (see the messages in the CSV/JSON)")
    try:
        qs = quasi_static_peak(model)
    except (TypeError, AttributeError):  # a model without the pieces of the limit
        qs = math.nan
    return SweepStudy(
        speeds=speeds,
        results=tuple(results),
        markers=resonance_markers(model, cfg.orders),
        iso=_iso(built, speeds),
        notes=tuple(notes),
        contact=tuple(contact),
        contact_model=contact_what if contact else "",
        quasi_static_force=qs,
        mean_stiffness=float(getattr(model, "mean_stiffness", math.nan)),
        stiffness_model=built.case.stiffness.model,
        level=built.level,
    )


def rpm(speed: float) -> float:
    """rad/s -> rpm."""
    return speed * 60.0 / (2.0 * math.pi)
