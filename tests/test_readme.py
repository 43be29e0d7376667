"""The README's Python blocks run as written, in order, and print what their comments say."""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt

README = Path(__file__).resolve().parents[1] / "README.md"


def blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), re.S)


def test_readme_blocks_run_and_print_what_they_say() -> None:
    code = blocks()
    assert len(code) >= 2
    namespace: dict[str, object] = {}
    out = io.StringIO()
    try:
        with contextlib.redirect_stdout(out):
            for block in code:
                exec(compile(block, str(README), "exec"), namespace)
    finally:
        plt.close("all")
    printed = out.getvalue().splitlines()
    promised = [m.group(1) for block in code for m in re.finditer(r"# prints (.*)$", block, re.M)]
    assert promised, "the README promises no printed line"
    assert printed == promised
