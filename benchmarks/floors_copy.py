"""The copy floor of a batch case: the least time to read its input once and write its
output once.

For N poses with K input and M output numbers each (r2q: K = 9, M = 4), a loop over the
poses reads every input entry and writes every output entry with the most trivial
combination that still depends on all of them: output entry j is the sum of the input
entries ``j, j + M, j + 2M, ...`` (an input entry beyond the first M adds into one output
entry; an output entry beyond the first K copies one input entry), unrolled with constant
indices as the kernels' reads and writes are. The loop is compiled by numba the way
posekit's kernels are (``njit``, no fastmath; threaded with ``prange`` from
:data:`posekit.core._kernels.PARALLEL` poses on, as they are), and its output is
allocated in the timed call, as posekit's is. Without numba the column is a NumPy
approximation (a sum over each pose's inputs broadcast into the output), labelled as such.

The inputs are the case's arrays with N poses, laid side by side as one ``(N, K)`` array
beforehand (untimed: the same bytes are read), in their dtype; arrays without the batch axis (one
transform for N points) are left out, being read once in all. The output width M is that
of posekit's result on the same inputs, computed beforehand.
"""

from __future__ import annotations

import importlib.util
from typing import Any

import numpy as np

from .registry import Inputs, Timed, Variant

_LOOPS: dict[tuple[int, int, bool], Any] = {}


def numba_here() -> bool:
    """Whether numba can be imported (the floor is then a compiled loop)."""
    return importlib.util.find_spec("numba") is not None


def source(k: int, m: int) -> str:
    """The text of the copy loop for K inputs and M outputs per pose, unrolled (as the
    kernels' reads and writes are: constant indices, no arithmetic on them)."""
    lines = ["def copy(a, out):", "    for i in prange(a.shape[0]):"]
    for j in range(m):
        terms = [f"a[i, {c}]" for c in range(j, k, m)] or [f"a[i, {j % k}]"]
        lines.append(f"        out[i, {j}] = " + " + ".join(terms))
    return "\n".join(lines) + "\n"


def _loop(k: int, m: int, parallel: bool) -> Any:
    """The compiled copy loop, serial or threaded (compiled once per shape)."""
    key = (k, m, parallel)
    if key not in _LOOPS:
        from numba import njit, prange

        scope: dict[str, Any] = {"prange": prange}
        exec(compile(source(k, m), f"<copy floor {k} -> {m}>", "exec"), scope)
        _LOOPS[key] = njit(parallel=parallel)(scope["copy"])
    return _LOOPS[key]


def _widths(result: Any) -> list[tuple[int, ...]]:
    parts = result if isinstance(result, tuple | list) else (result,)
    return [np.asarray(p).shape[1:] for p in parts]


def prepare_for(mine: Variant) -> Any:
    """The ``prepare`` of the copy floor of the case whose posekit variant is ``mine``."""

    def prepare(x: Inputs) -> Timed:
        arrays = [v for v in x.values() if isinstance(v, np.ndarray)]
        n = max(len(a) for a in arrays if a.ndim)
        a = np.ascontiguousarray(
            np.concatenate([b.reshape(n, -1) for b in arrays if b.ndim and len(b) == n], axis=1)
        )
        m = sum(int(np.prod(s)) for s in _widths(mine.read(mine.prepare(x)())))
        return _timed(a, m)

    prepare.setup = (  # type: ignore[attr-defined]
        "inputs side by side as one (N, K) array; output width from posekit's result"
    )
    return prepare


def _timed(a: np.ndarray, m: int) -> Timed:
    n = len(a)
    if numba_here():
        from posekit.core._kernels import PARALLEL

        loop = _loop(a.shape[1], m, n >= PARALLEL)
        loop(a[:1], np.empty((1, m), a.dtype))  # compiled beforehand

        def call() -> np.ndarray:
            out = np.empty((n, m), a.dtype)
            loop(a, out)
            return out

        return call

    def approx() -> np.ndarray:
        out = np.empty((n, m), a.dtype)
        np.sum(a, axis=1, keepdims=True, out=out[:, :1])
        out[:, 1:] = out[:, :1]
        return out

    return approx


def variant(mine: Variant) -> Variant:
    """The copy-floor variant of a batch case (not checked: its values mean nothing)."""
    call = (
        "numba loop: read K, write M per pose"
        if numba_here()
        else "NumPy approximation (no numba): a.sum(axis=1) into the output"
    )
    return Variant("copy", call, prepare_for(mine), read=lambda r: r, checked=False)
