"""The CLI's helper thread that imports matplotlib while the kernels compute (cli/_preload.py)."""

from __future__ import annotations

import subprocess
import sys

from geardyn.cli._preload import PLOTTING, preload


def test_preload_imports_the_plotting_stack_in_a_fresh_process() -> None:
    code = (
        "import sys; from geardyn.cli._preload import preload; "
        "assert 'matplotlib' not in sys.modules; t = preload(); t.join(); "
        f"print(all(m in sys.modules for m in {PLOTTING!r}))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "True"


def test_a_module_that_cannot_be_imported_is_left_to_the_caller() -> None:
    t = preload(("geardyn_no_such_module", "json"))
    t.join(timeout=30)
    assert not t.is_alive()  # returned quietly at the failing module, nothing raised
