"""Keep numba's on-disk cache of a kernel module fresh when a module it calls changes.

numba stamps a cached kernel with the content of its own source file only: a kernel that
calls compiled functions of another module (``_bsweep`` calls ``_backlash``, which calls
``_phasor`` and ``_kernels``) keeps its old machine code after that other file changes, and
gives the old results without a word. A fresh install is not affected (every file is new),
an edited checkout or an upgrade in place can be.

So every kernel module calls :func:`refresh` before its kernels are compiled or loaded. It
hashes the module's (transitive) dependencies of :data:`DEPENDS` and keeps that digest in a
small ``<module>.deps`` file next to numba's index files; when the digest has changed (or
is missing beside an index), the module's index and data files are removed, so numba
compiles it again. :func:`is_fresh` is the same check without the removal, used to announce
and run the compile ahead of use (:mod:`.warm`).

This module is plain Python: hashing the dependencies costs well under a millisecond.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

__all__ = ["DEPENDS", "cache_dir", "digest", "indexed", "is_fresh", "refresh"]

_ROOT = Path(os.path.abspath(__file__)).parents[2]
"""The ``geardyn`` package directory, as imported: not resolved, because numba names a cache
directory after the source path as imported (through any symlink)."""

_IMPORTED: dict[str, str] = {}
"""Kernel module -> the digest of its source as this process imported it (:func:`refresh`)."""

DEPENDS: dict[str, tuple[str, ...]] = {
    "solvers.fast._kernels": (),
    "solvers.fast._phasor": ("solvers.fast._kernels",),
    "solvers.fast._linear": ("solvers.fast._kernels",),
    "solvers.fast._history": ("solvers.fast._kernels",),
    "solvers.fast._floquet": ("solvers.fast._kernels",),
    "solvers.fast._hill": ("solvers.fast._kernels",),
    "solvers.fast._backlash": ("solvers.fast._phasor", "solvers.fast._kernels"),
    "solvers.fast._bsweep": ("solvers.fast._backlash",),
    "continuation._kernel": ("solvers.fast._backlash", "solvers.fast._kernels"),
}
"""Kernel module (relative to ``geardyn``) -> the kernel modules whose compiled functions it
calls directly (a test of the suite checks it against the imports of each module)."""


def _name(module: str) -> str:
    return module.removeprefix("geardyn.")


def _file(module: str) -> Path:
    return _ROOT.joinpath(*_name(module).split(".")).with_suffix(".py")


def dependencies(module: str) -> list[str]:
    """Every kernel module *module* depends on, directly or not (sorted)."""
    seen: set[str] = set()
    todo = list(DEPENDS[_name(module)])
    while todo:
        m = todo.pop()
        if m not in seen:
            seen.add(m)
            todo.extend(DEPENDS[m])
    return sorted(seen)


def _source(module: str) -> str:
    return hashlib.sha256(_file(module).read_bytes()).hexdigest()


def digest(modules: Iterable[str], *, imported: bool = False) -> str:
    """SHA-256 over the names and sources of the kernel *modules*; with *imported*, each
    source as this process imported it (when it did), so that a file edited since then is
    not taken for the code numba links against."""
    h = hashlib.sha256()
    for m in modules:
        h.update(m.encode())
        seen = _IMPORTED.get(m) if imported else None
        h.update((seen or _source(m)).encode())
    return h.hexdigest()


def _probe(py_file: str | Path) -> Any:
    """numba's cache of a function "defined in" *py_file*, or None when numba would not cache
    that file's kernels. Its path and source stamp depend on the file only, and
    FunctionCache applies numba's locators (NUMBA_CACHE_DIR, the package's ``__pycache__``
    when writable, the user-wide cache, any NUMBA_CACHE_LOCATOR_CLASSES)."""
    from numba.core.caching import FunctionCache

    space: dict[str, object] = {}
    exec(compile("def probe():\n    pass\n", str(py_file), "exec"), space)
    try:
        return FunctionCache(space["probe"])  # type: ignore[no-untyped-call]
    except RuntimeError:  # no locator
        return None


def cache_dir(py_file: str | Path) -> Path | None:
    """The directory numba caches the kernels of *py_file* in, or None when numba would not
    cache them."""
    probe = _probe(py_file)
    return None if probe is None else Path(probe.cache_path)


def indexed(py_file: str | Path, kernels: Iterable[str]) -> bool:
    """Has each of the functions *kernels* of *py_file* (qualified names, ``"linear_batch"``)
    an index in numba's cache that numba would load: one written by this numba and Python for
    the file as it is now, with entries? (numba stamps an index with its own file's content,
    and keeps the index of a kernel whose line moved beside the new one.) Each candidate is
    read by numba's own index reader; one it cannot read counts as absent."""
    from numba.core.caching import IndexDataCacheFile

    probe = _probe(py_file)
    if probe is None:
        return False
    try:
        stamp = probe._impl.locator.get_source_stamp()
        python = probe._impl.filename_base.rsplit(".", 1)[1]  # "py311": numba's own suffix
    except (AttributeError, OSError, IndexError):
        return False
    where = Path(probe.cache_path)

    def loads(index: Path) -> bool:
        try:
            reader = IndexDataCacheFile(str(where), index.name[:-4], stamp)  # type: ignore[no-untyped-call]
            return bool(reader._load_index())  # type: ignore[no-untyped-call]
        except Exception:  # best effort: any index it cannot read counts as absent
            return False

    stem = Path(py_file).stem
    return all(
        any(loads(i) for i in where.glob(f"{stem}.{kernel}-*.{python}.nbi")) for kernel in kernels
    )


def _check(module: str, *, imported: bool) -> tuple[Path, str, bool] | None:
    """(the stamp file of *module*, the digest it should hold, does it hold it), or None when
    nothing is to check (no dependencies, or no cache)."""
    deps = dependencies(module)
    where = cache_dir(_file(module)) if deps else None
    if where is None:
        return None
    stamp = where / f"{_file(module).stem}.deps"
    want = digest(deps, imported=imported)
    try:
        return stamp, want, stamp.read_bytes() == want.encode()
    except OSError:
        return stamp, want, False


def is_fresh(module: str) -> bool:
    """Was the cache of *module* written against its dependencies as they are now? (True
    for a module without dependencies: numba's own stamp covers it.)"""
    state = _check(module, imported=False)
    return state is None or state[2]


def refresh(module: str) -> bool:
    """Remove the cached kernels of *module* when its dependencies changed since they were
    written (or when that is unknown); returns True when files were removed. Called by each
    kernel module before its kernels are compiled or loaded (its dependencies are imported
    by then: their sources as imported enter the digest); never raises for a cache it
    cannot read or write (numba then compiles without caching, as it would anyway)."""
    name = _name(module)
    try:
        _IMPORTED[name] = _source(name)
        state = _check(name, imported=True)
        if state is None or state[2]:
            return False
        stamp, want, _ = state
        stem = _file(name).stem
        stale = [p for p in stamp.parent.glob(f"{stem}.*") if p.suffix in (".nbi", ".nbc")]
        for p in stale:
            p.unlink(missing_ok=True)
        tmp = stamp.with_name(f"{stamp.name}.{os.getpid()}.tmp")
        tmp.write_text(want)
        tmp.replace(stamp)  # atomic: a concurrent process reads the old or the new digest
        return bool(stale)
    except OSError:
        return False
