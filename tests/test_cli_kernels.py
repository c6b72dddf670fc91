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


@pytest.mark.parametrize(("n", "threaded"), [(PARALLEL_POINTS - 1, False), (PARALLEL_POINTS, True)])
def test_a_long_sweep_also_needs_the_threaded_kernel(
    n: int, threaded: bool, monkeypatch: pytest.MonkeyPatch
) -> None:
    """From PARALLEL_POINTS speeds on the linear kernel runs on numba's threads
    (engine.run_linear), so that group must be compiled (and announced) too."""
    monkeypatch.setenv("NUMBA_NUM_THREADS", "2")
    assert ("threads" in kernels_for(_with_points(_load("default"), n))) is threaded
    monkeypatch.setenv("NUMBA_NUM_THREADS", "1")
    assert "threads" not in kernels_for(_with_points(_load("default"), n))


def test_a_chunked_sweep_does_not_need_the_threaded_kernel(monkeypatch: pytest.MonkeyPatch) -> None:
    """With a checkpoint or chunk_size the linear kernel runs per chunk (64 points): below
    PARALLEL_POINTS, so the threads group is not compiled for nothing."""
    monkeypatch.setenv("NUMBA_NUM_THREADS", "2")
    built = _with_points(_load("default"), PARALLEL_POINTS)
    for change in ({"chunk_size": 64}, {"checkpoint": "ck"}):
        sweep = dataclasses.replace(built.case.sweep, **change)
        chunked = dataclasses.replace(built, case=dataclasses.replace(built.case, sweep=sweep))
        assert "threads" not in kernels_for(chunked)
