"""The kernel groups a CLI command compiles and announces before it waits (cli/warm.py)."""

from __future__ import annotations

import dataclasses

import pytest

from geardyn.cli.commands import _load
from geardyn.cli.warm import kernels_for
from geardyn.solvers.fast.engine import PARALLEL_POINTS


def _with_points(built, n):  # type: ignore[no-untyped-def]
    speed = dataclasses.replace(built.case.speed, points=n)
    return dataclasses.replace(built, case=dataclasses.replace(built.case, speed=speed))


def test_the_default_case_needs_the_linear_and_backlash_kernels() -> None:
    # fig3 level (linear) that resolves contact loss with the backlash kernels
    assert kernels_for(_load("default")) == ["linear", "backlash"]


def test_a_long_sweep_needs_no_kernel_of_its_own() -> None:
    """From PARALLEL_POINTS speeds the linear kernel runs on several threads
    (engine.run_linear), the same kernel: nothing more to compile or announce (there was a
    threads group until 12-24)."""
    long = _with_points(_load("default"), PARALLEL_POINTS)
    assert kernels_for(long) == ["linear", "backlash"]


def test_warm_threads_is_a_note_not_an_error(capsys: pytest.CaptureFixture[str]) -> None:
    # Scripts that name the removed group keep working, and are told why nothing happens.
    from geardyn.cli import main

    assert main(["warm", "threads"]) == 0
    assert "no longer a kernel group" in capsys.readouterr().out
