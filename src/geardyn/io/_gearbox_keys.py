"""Key templates shared by the gearbox sections (:mod:`._gearbox_sections`,
:mod:`._planetary_sections`)."""

from __future__ import annotations

from typing import Any

_K: dict[str, Any] = {"kind": "quantity", "dimension": "stiffness", "unit": "N/um", "minimum": 0.0}
_KT: dict[str, Any] = {
    "kind": "quantity",
    "dimension": "torsional_stiffness",
    "unit": "N*m/rad",
    "minimum": 0.0,
}
_INERTIA: dict[str, Any] = {
    "kind": "quantity",
    "dimension": "inertia",
    "unit": "kg*m^2",
    "minimum": 0.0,
    "minimum_open": True,
    "plausible": (1e-12, 1e8),
    "example": "'2e-3 kg*m^2'",
}
_MASS: dict[str, Any] = {
    "kind": "quantity",
    "dimension": "mass",
    "unit": "kg",
    "minimum": 0.0,
    "minimum_open": True,
    "plausible": (1e-6, 1e6),
    "example": "'1.2 kg'",
}
