"""The code blocks of docs/backends.md run as written wherever their library is installed."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

PAGE = Path(__file__).resolve().parents[1] / "docs" / "backends.md"
BLOCKS = re.findall(r"```python\n(.*?)```", PAGE.read_text(encoding="utf-8"), re.S)


def test_the_page_has_one_block_per_library() -> None:
    assert [b.split("\n", 1)[0] for b in BLOCKS] == [
        "import torch",
        "import jax",
        "import dask.array as da",
    ]


@pytest.mark.parametrize("block", BLOCKS, ids=["torch", "jax", "dask"])
def test_block_runs(block: str) -> None:
    pytest.importorskip(block.split("\n", 1)[0].split()[1].split(".")[0])
    pytest.importorskip("array_api_compat")
    exec(compile(block, str(PAGE), "exec"), {})
