"""A PNG of a constrained-layout figure is laid out once ahead and drawn once
(plot/_base.py): the pixels are those of matplotlib's own two-pass savefig."""

from __future__ import annotations

import io

import numpy as np
import pytest
from PIL import Image

from geardyn.plot import png_bytes, save
from geardyn.plot._base import new_figure


def _figure():  # type: ignore[no-untyped-def]
    fig, (a, b) = new_figure(2, 1, width=7.0, height=5.0, sharex=True)
    x = np.linspace(1.0, 100.0, 400)
    a.semilogy(x, 1.0 + x**2, label="a long legend entry")
    a.set_title("above the axis: a left title", loc="left", fontsize="small")
    a.legend(loc="upper left", ncols=2)
    b.plot(x, 1e6 + np.sin(x), label="offset text on the y axis")
    b.set_xlabel("speed [rpm]")
    b.set_ylabel("force [N]")
    b.twinx().set_ylabel("second axis [-]")
    return fig


def _reference(fig, dpi: int) -> bytes:  # type: ignore[no-untyped-def]
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)  # matplotlib: layout pass, then the draw
    return buf.getvalue()


def _pixels(data: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(data)))


@pytest.mark.parametrize("dpi", [72, 130, 200])
def test_the_pixels_are_those_of_savefig(dpi: int) -> None:
    ours = _pixels(png_bytes(_figure(), dpi=dpi))
    ref = _pixels(_reference(_figure(), dpi))
    assert ours.shape == ref.shape
    np.testing.assert_array_equal(ours, ref)


def test_the_figure_keeps_its_layout_engine_and_dpi(tmp_path) -> None:  # type: ignore[no-untyped-def]
    fig = _figure()
    engine, dpi = fig.get_layout_engine(), fig.dpi
    png_bytes(fig, dpi=150)
    save(fig, tmp_path / "f.png", dpi=150)
    assert fig.get_layout_engine() is engine and fig.dpi == dpi
    np.testing.assert_array_equal(
        _pixels((tmp_path / "f.png").read_bytes()), _pixels(_reference(_figure(), 150))
    )


def test_the_figure_is_drawn_once(monkeypatch: pytest.MonkeyPatch) -> None:
    from matplotlib.figure import Figure

    draws = []
    draw = Figure.draw
    monkeypatch.setattr(Figure, "draw", lambda self, r: draws.append(1) or draw(self, r))
    _reference(_figure(), 100)
    assert len(draws) == 2  # matplotlib's savefig of a constrained-layout figure: twice
    draws.clear()
    png_bytes(_figure(), dpi=100)
    assert len(draws) == 1
