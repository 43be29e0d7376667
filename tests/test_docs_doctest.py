"""The ``>>>`` examples of the documentation pages are doctests: a renamed function or a
wrong printed value fails here (and so in CI), not only when a reader tries it.

Each fenced ``pycon`` block of a page under ``docs/`` runs in order, sharing one namespace
per page, with numpy's print options restored afterwards.
"""

from __future__ import annotations

import doctest
import re
from pathlib import Path

import numpy as np
import pytest

DOCS = Path(__file__).resolve().parents[1] / "docs"
FENCE = re.compile(r"^```pycon\n(.*?)^```", re.MULTILINE | re.DOTALL)
PAGES = sorted(
    p for p in DOCS.rglob("*.md") if "_build" not in p.parts and FENCE.search(p.read_text())
)


def blocks(text: str) -> list[str]:
    return [m.group(1) for m in FENCE.finditer(text)]


def first_lines(text: str) -> list[int]:
    """The line (from 0) of the file on which each block's text starts."""
    return [text.count("\n", 0, m.start(1)) for m in FENCE.finditer(text)]


def test_the_guide_has_doctests() -> None:
    names = {p.relative_to(DOCS).as_posix() for p in PAGES}
    assert {"guide/euler.md", "guide/rpy.md", "guide/quaternions.md"} <= names


def test_blocks_are_found_with_their_output() -> None:
    text = "x\n```pycon\n>>> 1 + 1\n2\n```\ny\n```pycon\n>>> 3\n3\n```\n"
    assert blocks(text) == [">>> 1 + 1\n2\n", ">>> 3\n3\n"]


def run(path: Path) -> doctest.TestResults:
    parser = doctest.DocTestParser()
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    globs: dict[str, object] = {}
    saved = np.get_printoptions()
    try:
        text = path.read_text()
        for k, (block, line) in enumerate(zip(blocks(text), first_lines(text), strict=True)):
            test = parser.get_doctest(block, globs, f"{path.name}[{k}]", str(path), line)
            runner.run(test, clear_globs=False)
    finally:
        np.set_printoptions(**saved)
    return runner.summarize(verbose=False)


def test_a_wrong_printed_value_fails(tmp_path: Path) -> None:
    page = tmp_path / "page.md"
    page.write_text("```pycon\n>>> import posekit as pk\n>>> float(pk.rotx(0.0)[0, 0])\n2.0\n```\n")
    assert run(page).failed == 1


@pytest.mark.parametrize("path", PAGES, ids=lambda p: p.relative_to(DOCS).as_posix())
def test_page_doctests(path: Path) -> None:
    result = run(path)
    assert result.attempted > 0
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {path}"
