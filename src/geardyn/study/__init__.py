"""Running a case: derived quantities, time response, spectrum and speed sweep (no plotting).

=================================  ============================================================
:func:`summarize`                  geometry, stiffness, M, F, ω_n, resonances, ISO N and K_v
:func:`excitation_regime`          far from / near / at resonance at the case speed (seed § IV)
:func:`simulate`                   time response with exact/numerical overlays
:func:`dte_spectrum`               spectrum of the steady-state DTE, harmonics and sidebands
:func:`sweep_case`                 speed sweep with resonance markers and the ISO overlay
:func:`headline_lines`             what a sweep found, in sentences (nothing left out silently)
:func:`mesh_inputs`                K(ψ) and ε̂0(ψ) sampled for plots
:func:`tolerance_study`            tolerance Monte Carlo over the speed range (percentiles)
:func:`stability_study`            Floquet stability chart over speed × stiffness variation
:func:`compare_case`               the model levels side by side on the case's pair
:func:`continuation_study`         branches, bifurcations, diagram and basins ([continuation])
:func:`ltca_study`                 LTCA: STE, K0(F, ψ), Harris map, spectrum, deviation MC
=================================  ============================================================

The results are frozen data; :mod:`geardyn.plot` draws them and :mod:`geardyn.report` puts
them on one page.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from .continuation import ContinuationStudy, ParameterAxis, continuation_study, parameter_axis
from .headline import headline_lines, sweep_headline, sweep_study_json, write_sweep_tables
from .inputs import MeshInputs, mesh_inputs
from .levels import DEFAULT_LEVELS, LevelComparison, compare_case
from .simulate import Overlay, Simulation, case_speed, fast_unsupported, simulate, time_samples
from .spectrum import Peak, Spectrum, dte_spectrum
from .summary import (
    LEVEL_NAMES,
    REGIME_NAMES,
    Entry,
    Summary,
    excitation_regime,
    iso_tip_relief,
    loaded_te_harmonic,
    summarize,
)
from .sweeping import (
    IsoLines,
    SweepStudy,
    contact_loss,
    contact_loss_model,
    sweep_case,
    sweep_speeds,
)
from .tolerance import StabilityStudy, ToleranceStudy, stability_study, tolerance_study

if TYPE_CHECKING:
    from .contact import LtcaMonteCarlo, LtcaStudy, ltca_monte_carlo, ltca_study

_LAZY = dict.fromkeys(("LtcaMonteCarlo", "LtcaStudy", "ltca_monte_carlo", "ltca_study"), "contact")
"""Names whose module is imported at first use: the LTCA study imports numba (through
:mod:`geardyn.contact`), which the commands that run no LTCA (``info`` of a pair case,
``schema``, a sweep's set-up) should not wait for."""

if not TYPE_CHECKING:  # to mypy, the names above are plain imports: a misspelling is an error

    def __getattr__(name: str) -> Any:
        """The lazy names of :data:`_LAZY`, imported at first use (PEP 562)."""
        module = _LAZY.get(name)
        if module is None:
            raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f".{module}", __name__), name)
        globals()[name] = value  # imported once
        return value

    def __dir__() -> list[str]:
        """The module's names, the lazy ones included."""
        return sorted({*globals(), *_LAZY})


__all__ = [
    "DEFAULT_LEVELS",
    "LEVEL_NAMES",
    "REGIME_NAMES",
    "ContinuationStudy",
    "Entry",
    "IsoLines",
    "LevelComparison",
    "LtcaMonteCarlo",
    "LtcaStudy",
    "MeshInputs",
    "Overlay",
    "ParameterAxis",
    "Peak",
    "Simulation",
    "Spectrum",
    "StabilityStudy",
    "Summary",
    "SweepStudy",
    "ToleranceStudy",
    "case_speed",
    "compare_case",
    "contact_loss",
    "contact_loss_model",
    "continuation_study",
    "dte_spectrum",
    "excitation_regime",
    "fast_unsupported",
    "headline_lines",
    "iso_tip_relief",
    "loaded_te_harmonic",
    "ltca_monte_carlo",
    "ltca_study",
    "mesh_inputs",
    "parameter_axis",
    "simulate",
    "stability_study",
    "summarize",
    "sweep_case",
    "sweep_headline",
    "sweep_speeds",
    "sweep_study_json",
    "time_samples",
    "tolerance_study",
    "write_sweep_tables",
]
