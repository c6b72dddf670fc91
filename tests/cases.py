"""The reference gear mesh shared by the model, fast-engine and sweep tests.

A 30/60 mm base-radius pair (I = 1e-3, 8e-3 kg·m², 100 N·m on the pinion: M = 0.741 kg,
F = 3333 N), a rectangular stiffness (k_s = 2.5e8 N/m, ε_α = 1.6: K̄ = 4e8 N/m), two mesh
harmonics of TE (2 and 0.5 µm), ζ = 0.05, z1 = 20 — numbers of typical size, chosen by hand.
"""

from __future__ import annotations

import math
from typing import Any

from geardyn import TorsionalPair
from geardyn.excitation import MeshHarmonics
from geardyn.stiffness import RectangularStiffness

PAIR = TorsionalPair(
    base_radius_pinion=0.03,
    base_radius_wheel=0.06,
    inertia_pinion=1e-3,
    inertia_wheel=8e-3,
    drive_torque=100.0,
)
K = RectangularStiffness(single_pair_stiffness=2.5e8, contact_ratio=1.6)
TE = MeshHarmonics(amplitudes=[2e-6, 5e-7], phases=[0.0, 1.0])
Z1 = 20
COMMON: dict[str, Any] = {
    "mass": PAIR.equivalent_mass,
    "mesh_force": PAIR.mesh_force,
    "stiffness": K,
    "transmission_error": TE,
    "damping_ratio": 0.05,
    "teeth_pinion": Z1,
}
WN = math.sqrt(K.mean / PAIR.equivalent_mass)
"""ω_n = √(K̄/M) [rad/s]"""


SMALL_CASE = """
[gears]
module = "3 mm"
face_width = "20 mm"
[gears.pinion]
teeth = 20
[gears.wheel]
teeth = 40
[load]
torque = "100 N*m"
[speed]
speed = "3000 rpm"
"""
"""A small 20/40-tooth case file (m = 3 mm, b = 20 mm, 100 N·m, 3000 rpm) for the front-end
tests; [speed] is its last table, so keys appended to it land there."""


def run_python(code: str) -> Any:
    """``python -c code`` in a fresh interpreter (what a new process imports), checked; its
    CompletedProcess with text stdout and stderr."""
    import subprocess
    import sys

    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
