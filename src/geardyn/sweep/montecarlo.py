"""Tolerance Monte Carlo: the spread of the DTE over speed for manufacturing variation.

Each sample draws the uncertain parameters from their distributions and solves the steady state
at every speed with the fast linear engine (all samples × speeds in one batch of the compiled
kernel, run in blocks on several threads).
Supported parameters (all optional):

==================  =====================================================================
name                meaning
==================  =====================================================================
stiffness_scale     factor on the mesh stiffness K(ψ) (material, contact pattern)
te_scale            factor on every transmission-error amplitude (profile/pitch quality)
te_amplitude_<k>    the k-th TE harmonic amplitude itself [m] (k = 1, 2, ...)
damping_ratio       ζ (absolute)
mass_scale          factor on the equivalent mass
force_scale         factor on the nominal mesh force (load)
==================  =====================================================================
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _checks as chk
from ..errors import InputError, UnsupportedModelError

__all__ = ["MonteCarloResult", "Normal", "Uniform", "monte_carlo"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, slots=True, kw_only=True)
class Normal:
    """Normal distribution N(mean, std²); std >= 0."""

    mean: float
    std: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "mean", chk.real("mean", self.mean))
        s = chk.real("std", self.std)
        if s < 0:
            raise InputError(f"std must be >= 0 (got {s!r}): a spread cannot be negative")
        object.__setattr__(self, "std", s)

    def sample(self, rng: np.random.Generator, n: int) -> FloatArray:
        return rng.normal(self.mean, self.std, n)


@dataclass(frozen=True, slots=True, kw_only=True)
class Uniform:
    """Uniform distribution on [low, high]; high >= low."""

    low: float
    high: float

    def __post_init__(self) -> None:
        lo, hi = chk.real("low", self.low), chk.real("high", self.high)
        if hi < lo:
            raise InputError(f"high must be >= low (got low={lo!r}, high={hi!r}): negative spread")
        object.__setattr__(self, "low", lo)
        object.__setattr__(self, "high", hi)

    def sample(self, rng: np.random.Generator, n: int) -> FloatArray:
        return rng.uniform(self.low, self.high, n)


@dataclass(frozen=True, slots=True, kw_only=True)
class MonteCarloResult:
    """Metrics per (sample, speed): arrays of shape (samples, speeds)."""

    speeds: FloatArray
    parameters: Mapping[str, FloatArray]
    rms: FloatArray
    peak_to_peak: FloatArray
    max_mesh_force: FloatArray
    dynamic_factor: FloatArray
    unstable: NDArray[np.bool_]
    min_mesh_force: FloatArray | None = None
    """smallest mesh force [N]: < 0 where the sample's teeth would separate (contact loss,
    outside the linear model's validity)"""

    def __post_init__(self) -> None:
        chk.freeze_arrays(self)
        object.__setattr__(
            self,
            "parameters",
            MappingProxyType({k: chk.frozen(v) for k, v in self.parameters.items()}),
        )

    def percentile(self, metric: str, q: float | ArrayLike) -> FloatArray:
        """Percentile(s) over the samples of *metric* at every speed (NaN-aware)."""
        data = getattr(self, metric)
        return np.asarray(np.nanpercentile(data, np.asarray(q, float), axis=0))


PARAMS = ("stiffness_scale", "te_scale", "damping_ratio", "mass_scale", "force_scale")


def monte_carlo(
    model: Any,
    speeds: ArrayLike,
    tolerances: Mapping[str, Normal | Uniform],
    *,
    samples: int = 1000,
    seed: int | None = 0,
) -> MonteCarloResult:
    """Sample *tolerances*, solve every sample at every speed (see the module docstring)."""
    from ..solvers.fast import check_speeds
    from ..solvers.fast.engine import run_linear
    from ..solvers.fast.prepare import prepare

    s = check_speeds(speeds)
    n = chk.integer("samples", samples, minimum=1)
    from ..models import BacklashMesh

    if isinstance(model, BacklashMesh):
        raise UnsupportedModelError(
            "monte_carlo runs the linear fast engine; for the backlash mesh (nonlinear, branch "
            "dependent) sample the model yourself and call sweep() per sample"
        )
    base = prepare(model)
    if not base.piecewise_constant:
        raise UnsupportedModelError(
            "monte_carlo needs a piecewise-constant stiffness (the exact fast engine); sample "
            "the model yourself and call sweep() for a smooth one"
        )
    nh = base.amp.size
    for name, dist in tolerances.items():
        ok = name in PARAMS or (
            name.startswith("te_amplitude_") and name[13:].isdigit() and 1 <= int(name[13:]) <= nh
        )
        if not ok:
            raise InputError(
                f"unknown tolerance parameter {name!r}; use one of {', '.join(PARAMS)} or "
                f"te_amplitude_1..te_amplitude_{nh}"
            )
        if not isinstance(dist, Normal | Uniform):
            raise InputError(f"tolerance {name!r} must be Normal(...) or Uniform(...)")
    rng = np.random.default_rng(seed)
    draws = {name: dist.sample(rng, n) for name, dist in sorted(tolerances.items())}
    ones = np.ones(n)
    ks = draws.get("stiffness_scale", ones)
    ms = draws.get("mass_scale", ones)
    fs = draws.get("force_scale", ones)
    ts = draws.get("te_scale", ones)
    zeta = draws.get("damping_ratio", np.full(n, float(model.damping_ratio)))
    bad = (ks <= 0) | (ms <= 0) | (zeta < 0) | (fs <= 0)
    if np.any(bad):
        i = int(np.flatnonzero(bad)[0])
        raise InputError(
            f"sample {i} drew a non-physical value (stiffness_scale={ks[i]:g}, "
            f"mass_scale={ms[i]:g}, force_scale={fs[i]:g}, damping_ratio={zeta[i]:g}); "
            "narrow the distributions"
        )
    amp = np.outer(ts, base.amp)
    for k in range(nh):
        key = f"te_amplitude_{k + 1}"
        if key in draws:
            amp[:, k] = draws[key]
    Kbar = float(model.mean_stiffness)
    M = base.mass * ms
    c = 2.0 * zeta * np.sqrt(Kbar * ks * M)
    F = base.force * fs
    # S and B scale with the stiffness, A with the load (eq. 6 family and Fig. 5 alike); one
    # parameter set per sample, shared by all its speeds (sets), one kernel call in all
    m = s.size
    out = run_linear(
        M,
        c,
        F,
        base.e0 * ts,
        np.outer(ks, base.S),
        np.outer(fs, base.A),
        np.outer(ks, base.B),
        amp,
        base,
        np.tile(s * model.teeth_pinion, n),
        np.repeat(np.arange(n), m),
    ).reshape(n, m, -1)
    forces = F[:, None]
    return MonteCarloResult(
        speeds=s,
        parameters=draws,
        rms=out[:, :, 0],
        peak_to_peak=out[:, :, 2],
        max_mesh_force=out[:, :, 5],
        dynamic_factor=out[:, :, 5] / forces,
        unstable=out[:, :, 7] > 1.0 + out[:, :, 10],
        min_mesh_force=out[:, :, 6],
    )
