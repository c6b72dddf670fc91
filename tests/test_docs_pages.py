"""The hand-written documentation holds together: the theory manual keeps the section numbers
the code cites, the house-style page keeps its numbering, and relative links resolve."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [
    *sorted((ROOT / "docs").rglob("*.md")),
    ROOT / "README.md",
    ROOT / "examples" / "README.md",
]

# The numbering cited across the code as `docs/theory.md § N` (fixed: never renumber).
THEORY = [str(n) for n in range(1, 13)] + [f"7.{k}" for k in range(1, 9)]
THEORY += [f"10.{k}" for k in range(1, 5)] + [f"11.{k}" for k in range(1, 5)]
THEORY += [f"12.{k}" for k in range(1, 7)]
STYLE = [str(n) for n in range(1, 5)] + [f"2.{k}" for k in range(1, 11)]


def _headings(path: Path) -> list[str]:
    text = path.read_text(encoding="utf-8")
    return re.findall(r"^#{2,3} § ([0-9.]+?)\.? ", text, flags=re.M)


@pytest.mark.parametrize(("page", "numbers"), [("theory.md", THEORY), ("dev/style.md", STYLE)])
def test_cited_section_numbers_exist_once(page: str, numbers: list[str]) -> None:
    found = _headings(ROOT / "docs" / page)
    for n in numbers:
        assert found.count(n) == 1, f"docs/{page} § {n}"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_a_page_opens_with_its_title(page: Path) -> None:
    # docs/sweeps.md once began with 18 lines of its start-up section, pasted above its title
    # by an edit; a page starts with its one level-1 heading (the generated api.md too).
    text = page.read_text(encoding="utf-8")
    assert text.startswith("# "), f"{page.name} does not start with its '# ' title"
    n = len(re.findall(r"^# ", text, flags=re.M)) - _fenced_h1(text)
    assert n == 1, f"{page.name}: {n} level-1 headings outside code blocks"


def _fenced_h1(text: str) -> int:
    """Lines starting with '# ' inside fenced code blocks (comments of shell or Python)."""
    n = 0
    for block in re.findall(r"^```.*?^```", text, flags=re.M | re.S):
        n += len(re.findall(r"^# ", block, flags=re.M))
    return n


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_relative_links_resolve(page: Path) -> None:
    text = page.read_text(encoding="utf-8")
    for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", text):
        if re.match(r"[a-z]+:", target):  # http:, https:, mailto:
            continue
        assert (page.parent / target).exists(), f"{page.name}: broken link {target}"


# Development notes that live outside the repository (spelled so that this file does not match).
OUTSIDE = ("PHYSICS" + ".md", "STYLE" + ".md", "shared" + "/", "/work" + "/")


def test_nothing_points_outside_the_repository() -> None:
    # The repository stands on its own: the docs (and their scripts), the package (docstrings,
    # messages, the schema), the examples, the benchmarks, the tests, the Makefile and
    # pyproject.toml cite docs/theory.md, never notes or paths kept outside it.
    pages = [ROOT / name for name in ("README.md", "Makefile", "pyproject.toml")]
    for sub, pattern in (
        ("docs", "*"),
        ("src", "*"),
        ("examples", "*"),
        ("benchmarks", "*.py"),
        ("tests", "*.py"),
    ):
        pages += [p for p in (ROOT / sub).rglob(pattern) if p.is_file()]
    pages = [p for p in pages if "__pycache__" not in p.parts and p.suffix not in (".nbi", ".nbc")]
    assert len(pages) > 100
    for page in pages:
        text = page.read_text(encoding="utf-8", errors="replace")
        for outside in OUTSIDE:
            assert outside not in text, f"{page.relative_to(ROOT)} mentions {outside}"
