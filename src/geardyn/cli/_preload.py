"""Import a command's plotting stack on a helper thread while the command computes.

matplotlib takes about half a second to import, as long as a default-case sweep computes. The
fast engine's entry kernels release the GIL (``nogil``), so on a machine with two cores the
import runs beside them instead of after them. Only third-party modules are imported here
(matplotlib's), none of geardyn's: the two threads never wait for each other's half-imported
modules. A failed import is left for the command's own import to report. (The import
contract keeps matplotlib's *use* to geardyn.plot and geardyn.report; this only loads it
early.)
"""

from __future__ import annotations

import importlib
import threading

__all__ = ["PLOTTING", "preload"]

PLOTTING = ("matplotlib.figure", "matplotlib.backends.backend_agg")
"""What :func:`geardyn.plot` needs to draw and write a PNG."""


def preload(modules: tuple[str, ...] = PLOTTING) -> threading.Thread:
    """Start importing *modules* on a daemon thread; join it before using them."""

    def run() -> None:
        for name in modules:
            try:
                importlib.import_module(name)
            except Exception:  # the command's own import reports it
                return

    thread = threading.Thread(target=run, name="geardyn-preload", daemon=True)
    thread.start()
    return thread
