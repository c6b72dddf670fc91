"""numba's cache of a kernel module is renewed when a kernel module it calls changes
(``solvers/fast/_freshness.py``): numba stamps a cached kernel with its own file only."""

from __future__ import annotations

import ast
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numba
import pytest

import geardyn
from geardyn.solvers.fast import _freshness as fr

ROOT = Path(geardyn.__file__).resolve().parent


def _kernel_imports(path: Path) -> set[str]:
    """The kernel modules (keys of DEPENDS) that *path* imports from."""
    package = path.relative_to(ROOT).with_suffix("").parts[:-1]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if not isinstance(node, ast.ImportFrom) or node.level == 0:
            continue
        base = list(package[: len(package) - node.level + 1])
        names = [node.module] if node.module else [a.name for a in node.names]
        for name in names:
            mod = ".".join([*base, *name.split(".")])
            if mod in fr.DEPENDS:
                found.add(mod)
    return found


def test_depends_is_the_kernel_imports() -> None:
    """DEPENDS lists exactly the kernel modules each kernel module imports, and every
    compiled module that imports a kernel module is in it (a new kernel module that calls
    another one, and is left out, would keep stale machine code)."""
    for mod, deps in fr.DEPENDS.items():
        assert fr._file(mod).is_file(), mod
        assert _kernel_imports(fr._file(mod)) == set(deps), mod
    for path in ROOT.rglob("*.py"):
        text = path.read_text()
        mod = ".".join(path.relative_to(ROOT).with_suffix("").parts)
        if "nb.njit" in text and _kernel_imports(path):
            assert mod in fr.DEPENDS, f"{mod} calls kernel modules but is not in DEPENDS"


def test_transitive_dependencies() -> None:
    names = {p.stem for p in fr.dependencies("geardyn.solvers.fast._bsweep")}
    assert names == {"_backlash", "_phasor", "_kernels"}
    assert fr.dependencies("solvers.fast._kernels") == []


def test_refresh_removes_only_the_stale_module(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(numba.config, "CACHE_DIR", str(tmp_path))
    where = fr.cache_dir(fr._file("solvers.fast._bsweep"))
    assert where is not None and tmp_path in where.parents
    where.mkdir(parents=True, exist_ok=True)
    own = [
        where / "_bsweep.backlash_sweep-110.py311.nbi",
        where / "_bsweep.in_contact-41.py311.1.nbc",
    ]
    other = where / "_backlash._period-400.py311.nbi"  # numba's own stamp covers this one
    for p in [*own, other]:
        p.write_bytes(b"x")
    # an index without a stamp: written by an older geardyn, its dependencies are unknown
    assert not fr.is_fresh("solvers.fast._bsweep")
    assert fr.refresh("solvers.fast._bsweep")
    assert not any(p.exists() for p in own) and other.exists()
    assert fr.is_fresh("solvers.fast._bsweep")
    # stamped as now: kept
    for p in own:
        p.write_bytes(b"x")
    assert not fr.refresh("solvers.fast._bsweep")
    assert all(p.exists() for p in own)
    # a dependency changed since the stamp was written
    (where / "_bsweep.deps").write_text("0" * 64)
    assert not fr.is_fresh("solvers.fast._bsweep")
    assert fr.refresh("solvers.fast._bsweep")
    assert not any(p.exists() for p in own) and other.exists()


_PROBE = """
import json, sys
from geardyn.solvers.fast import _floquet
print(json.dumps({"hits": len(_floquet.piecewise_monodromy.stats.cache_hits)}))
"""


def _probe(src: Path, cache: Path) -> dict[str, int]:
    env = {"PYTHONPATH": str(src), "NUMBA_CACHE_DIR": str(cache), "PATH": "/usr/bin:/bin"}
    out = subprocess.run(
        [sys.executable, "-c", _PROBE], env=env, capture_output=True, text=True, check=True
    )
    result: dict[str, int] = json.loads(out.stdout.strip().splitlines()[-1])
    return result


def test_a_changed_callee_recompiles_its_caller(tmp_path: Path) -> None:
    """End to end, in a copy of the package: after an edit of _kernels.py (whose compose,
    cs and multiplier _floquet's kernel calls), _floquet's kernel is compiled again instead
    of loaded from numba's cache, which still holds the old one under its unchanged file."""
    src = tmp_path / "src"
    shutil.copytree(ROOT, src / "geardyn", ignore=shutil.ignore_patterns("__pycache__"))
    cache = tmp_path / "cache"
    assert _probe(src, cache)["hits"] == 0  # compiled
    assert _probe(src, cache)["hits"] == 1  # loaded: nothing changed
    kernels = src / "geardyn" / "solvers" / "fast" / "_kernels.py"
    kernels.write_text(kernels.read_text() + "\n# an edit\n")
    assert _probe(src, cache)["hits"] == 0  # compiled again: its callee changed
    assert _probe(src, cache)["hits"] == 1
