"""numba's cache of a kernel module is renewed when a kernel module it calls changes
(``solvers/fast/_freshness.py``): numba stamps a cached kernel with its own file only."""

from __future__ import annotations

import ast
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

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
        if isinstance(node, ast.Import):
            mods = [a.name.removeprefix("geardyn.") for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level == 0:
                base = []
                names = [(node.module or "").removeprefix("geardyn.")]
            else:
                base = list(package[: len(package) - node.level + 1])
                names = [node.module] if node.module else [a.name for a in node.names]
            if node.module:  # from .x import y: y may be a module too
                names += [f"{node.module.removeprefix('geardyn.')}.{a.name}" for a in node.names]
            mods = [".".join([*base, *n.split(".")]) for n in names]
        else:
            continue
        found.update(m for m in mods if m in fr.DEPENDS)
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
        if "njit" in text and _kernel_imports(path):
            assert mod in fr.DEPENDS, f"{mod} calls kernel modules but is not in DEPENDS"


def test_transitive_dependencies() -> None:
    names = fr.dependencies("geardyn.solvers.fast._bsweep")
    assert names == ["solvers.fast._backlash", "solvers.fast._kernels", "solvers.fast._phasor"]
    assert fr.dependencies("solvers.fast._kernels") == []


def test_the_digest_takes_the_sources_as_imported(monkeypatch: pytest.MonkeyPatch) -> None:
    """A dependency edited after this process imported it: the stamp must describe the code
    numba links against (the imported one), not the file on disk."""
    deps = fr.dependencies("solvers.fast._bsweep")
    on_disk = fr.digest(deps)
    monkeypatch.setitem(fr._IMPORTED, "solvers.fast._kernels", "0" * 64)
    assert fr.digest(deps) == on_disk
    assert fr.digest(deps, imported=True) != on_disk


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


def _run(src: Path, cache: Path, code: str) -> dict[str, Any]:
    """The JSON that *code* prints last, run in a fresh interpreter on the package copy *src*
    with its own numba cache *cache*."""
    env = {"PYTHONPATH": str(src), "NUMBA_CACHE_DIR": str(cache), "PATH": "/usr/bin:/bin"}
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    result: dict[str, Any] = json.loads(out.stdout.strip().splitlines()[-1])
    return result


def _probe(src: Path, cache: Path) -> dict[str, Any]:
    return _run(src, cache, _PROBE)


@pytest.mark.parametrize("symlinked", [False, True])
def test_a_changed_callee_recompiles_its_caller(tmp_path: Path, symlinked: bool) -> None:
    """End to end, in a copy of the package: after an edit of _kernels.py (whose compose,
    cs and multiplier _floquet's kernel calls), _floquet's kernel is compiled again instead
    of loaded from numba's cache, which still holds the old one under its unchanged file.
    Also imported through a symlink: numba names the cache directory after the path as
    imported, and the stamp must sit beside its index."""
    real = tmp_path / "real"
    shutil.copytree(ROOT, real / "geardyn", ignore=shutil.ignore_patterns("__pycache__"))
    src = real
    if symlinked:
        src = tmp_path / "link"
        src.symlink_to(real, target_is_directory=True)
    cache = tmp_path / "cache"
    assert _probe(src, cache)["hits"] == 0  # compiled
    assert _probe(src, cache)["hits"] == 1  # loaded: nothing changed
    (stamp,) = cache.rglob("_floquet.deps")
    assert {p.parent for p in cache.rglob("_floquet.piecewise_monodromy-*.nbi")} == {stamp.parent}
    kernels = real / "geardyn" / "solvers" / "fast" / "_kernels.py"
    kernels.write_text(kernels.read_text() + "\n# an edit\n")
    assert _probe(src, cache)["hits"] == 0  # compiled again: its callee changed
    assert _probe(src, cache)["hits"] == 1


_CACHED = """
import json
from geardyn.solvers.fast import warm
print(json.dumps({"cached": warm.cached("floquet")}))
"""


@pytest.mark.slow
def test_cached_sees_an_index_stale_for_its_own_file(tmp_path: Path) -> None:
    """numba stamps an index with its own file's content; after an edit of that file the
    index is still there but numba will not load it. `geardyn warm` must then count the group
    as not compiled (it did count it as compiled and left the compile to the next command,
    which waited for it unannounced). Nor does an index of another Python version count
    (numba reads only its own Python's: two environments can share one checkout's cache)."""
    src = tmp_path / "src"
    shutil.copytree(ROOT, src / "geardyn", ignore=shutil.ignore_patterns("__pycache__"))
    cache = tmp_path / "cache"

    def cached() -> bool:
        return bool(_run(src, cache, _CACHED)["cached"])

    assert not cached()
    assert _probe(src, cache)["hits"] == 0  # compiled
    assert cached()
    (index,) = cache.rglob("_floquet.piecewise_monodromy-*.nbi")
    other = index.with_name(re.sub(r"\.py\d+", ".py29", index.name))
    index.rename(other)
    assert not cached()  # only another Python's index
    other.rename(index)
    assert cached()
    floquet = src / "geardyn" / "solvers" / "fast" / "_floquet.py"
    floquet.write_text(floquet.read_text() + "\n# an edit\n")
    assert not cached()  # the index is there, stale
    assert _probe(src, cache)["hits"] == 0  # and numba indeed compiles again
    assert cached()
