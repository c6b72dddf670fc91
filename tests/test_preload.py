"""The CLI's helper thread that imports matplotlib while the kernels compute (cli/_preload.py)."""

from __future__ import annotations

from cases import run_python
from geardyn.cli._preload import PLOTTING


def test_preload_imports_the_plotting_stack_in_a_fresh_process() -> None:
    code = (
        "import sys; from geardyn.cli._preload import preload; "
        "assert 'matplotlib' not in sys.modules; t = preload(); t.join(); "
        f"print(all(m in sys.modules for m in {PLOTTING!r}))"
    )
    out = run_python(code)
    assert out.stdout.strip() == "True"


def test_a_module_that_cannot_be_imported_is_left_to_the_caller() -> None:
    # the thread stops quietly at the failing module: no traceback on stderr (an exception
    # escaping a thread is printed there), and the modules after it are not imported
    code = (
        "import sys; from geardyn.cli._preload import preload; "
        "preload(('geardyn_no_such_module', 'matplotlib.figure')).join(); "
        "print('matplotlib' in sys.modules)"
    )
    out = run_python(code)
    assert out.stdout.strip() == "False"
    assert out.stderr == ""
