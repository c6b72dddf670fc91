"""Figures without pyplot: a :class:`~matplotlib.figure.Figure` per plot, no global state.

Plots take their data and an optional Axes and return the Axes; :func:`new_figure` makes a
figure with constrained layout and :func:`save` writes it (PNG by default). Nothing here calls
``show()`` or changes ``rcParams``.
"""

from __future__ import annotations

import io
from collections.abc import Iterator
from contextlib import contextmanager, nullcontext, suppress
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.layout_engine import ConstrainedLayoutEngine

__all__ = [
    "MS",
    "RPM",
    "UM",
    "axes_or_new",
    "flag_spans",
    "headroom",
    "new_figure",
    "png_bytes",
    "save",
]

UM = 1e6
"""m -> µm."""
MS = 1e3
"""s -> ms."""
RPM = 60.0 / (2.0 * 3.141592653589793)
"""rad/s -> rpm."""

COLORS = {
    "main": "#1f5fa8",
    "exact": "#d2541b",
    "numerical": "#1f5fa8",
    "printed": "#7a7a7a",
    "envelope": "#2e8b57",
    "reference": "#444444",
    "damped": "#9b59b6",
    "iso": "#b22222",
    "band": "#7f8fb8",
}


def new_figure(
    nrows: int = 1,
    ncols: int = 1,
    *,
    width: float = 8.0,
    height: float = 4.5,
    sharex: bool = False,
    **kw: Any,
) -> tuple[Figure, Any]:
    """A Figure (constrained layout) and its Axes (one, or an array)."""
    fig = Figure(figsize=(width, height), layout="constrained")
    axes = fig.subplots(nrows, ncols, sharex=sharex, squeeze=True, **kw)
    return fig, axes


def axes_or_new(ax: Axes | None, **kw: Any) -> Axes:
    """*ax*, or the Axes of a new one-panel figure."""
    if ax is not None:
        return ax
    _, new = new_figure(**kw)
    out: Axes = new
    return out


def flag_spans(x: Any, flag: Any) -> list[tuple[float, float]]:
    """Intervals [x_lo, x_hi] covering the runs of flagged points (x increasing), each edge
    half-way to the next unflagged point (for ``axvspan``)."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], np.asarray(flag).astype(int), [0]])))
    out = []
    for a, b in zip(edges[::2], edges[1::2], strict=True):
        lo = 0.5 * (x[a - 1] + x[a]) if a > 0 else x[a]
        hi = 0.5 * (x[b - 1] + x[b]) if b < x.size else x[b - 1]
        out.append((float(lo), float(hi)))
    return out


def headroom(ax: Axes, fraction: float = 0.3) -> None:
    """Raise the top of the y axis by *fraction* of its span (room for a legend)."""
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi + fraction * (hi - lo))


def png_bytes(fig: Figure, *, dpi: int = 130) -> bytes:
    """The figure as PNG bytes."""
    buf = io.BytesIO()
    with _laid_out(fig, dpi):
        fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


@contextmanager
def _laid_out(fig: Figure, dpi: int) -> Iterator[None]:
    """Within: *fig*'s constrained layout done once, at *dpi*, and the engine set aside.

    A figure with a layout engine is drawn twice by ``savefig`` (once to lay it out, then
    for the output); laid out ahead, at the resolution that savefig would lay it out at, it
    is drawn once, to the same pixels (tested at several dpi)."""
    engine = fig.get_layout_engine()
    manager = getattr(fig.canvas, "manager", None)
    if not isinstance(engine, ConstrainedLayoutEngine) or manager is not None or not fig.axes:
        yield  # pyplot's figures (a window to keep) and empty ones: savefig as it is
        return
    own = fig.dpi
    fig.set_dpi(dpi)
    try:
        with suppress(ValueError):  # as Figure.draw: a layout it cannot solve is left as is
            engine.execute(fig)
        fig.set_layout_engine(None)
        yield
    finally:
        fig.set_layout_engine(engine)
        fig.set_dpi(own)


def save(fig: Figure, path: str | Path, *, dpi: int = 130) -> Path:
    """Write *fig* to *path* (format from the suffix)."""
    p = Path(path)
    # vector formats lay out at 72 dpi: left to savefig
    with _laid_out(fig, dpi) if p.suffix.lower() == ".png" else nullcontext():
        fig.savefig(p, dpi=dpi)
    return p
