"""The code blocks of docs/backends.md run as written wherever their library is installed."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

PAGE = Path(__file__).resolve().parents[1] / "docs" / "backends.md"
BLOCKS = re.findall(r"```python\n(.*?)```", PAGE.read_text(encoding="utf-8"), re.S)


def test_the_page_has_its_blocks() -> None:
    assert [b.split("\n", 1)[0] for b in BLOCKS] == [
        "import torch",
        "import numpy as np",
        "import torch",
        "import jax",
        "import dask.array as da",
        "import dask.array as da",
    ]


# torch.compile: Dynamo's note on array-api-compat's caches, inductor's own deprecations
@pytest.mark.filterwarnings("ignore:Dynamo detected a call to a `functools.lru_cache`")
@pytest.mark.filterwarnings("ignore::DeprecationWarning:torch")
@pytest.mark.parametrize(
    "block", BLOCKS, ids=["torch", "torch-cpu", "torch-compile", "jax", "dask", "dask-mean"]
)
def test_block_runs(block: str) -> None:
    lines = [ln for ln in block.split("\n") if ln.startswith("import ") and "numpy" not in ln]
    pytest.importorskip(lines[0].split()[1].split(".")[0])
    pytest.importorskip("array_api_compat")
    exec(compile(block, str(PAGE), "exec"), {})
