"""Dask: a value check refused inside a chunk names the pose's index in the whole batch.

See :func:`posekit.core._dask.located`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import posekit as pk

da = pytest.importorskip("dask.array")

SHAPE = (6, 20)
CHUNKS = (2, 5)
BAD = (5, 12)  # the third chunk along each batch dimension


def _numpy_message(f: Callable[..., Any], *args: Any) -> str:
    with pytest.raises(ValueError, match="index") as info:
        f(*args)
    return str(info.value)


def _dask_message(f: Callable[..., Any], *args: Any) -> str:
    out = f(*args)  # lazy: nothing raised yet
    with pytest.raises(ValueError, match="index") as info:
        (da.compute(*out, scheduler="sync") if isinstance(out, tuple) else out.compute())
    return str(info.value)


def _chunked(a: np.ndarray) -> Any:
    return da.from_array(a, chunks=(*CHUNKS, *a.shape[2:]))


def _rotations() -> np.ndarray:
    return pk.rand_r(np.random.default_rng(11), SHAPE)


@pytest.mark.parametrize("f", [pk.r2q, pk.tr2angvec, pk.trlog, pk.tr2rpy], ids=lambda f: f.__name__)
def test_a_bad_rotation_in_the_third_chunk_names_its_global_index(f: Callable[..., Any]) -> None:
    R = _rotations()
    R[BAD] *= 2.0
    want = _numpy_message(f, R)
    assert "(at batch index (5, 12))" in want
    assert _dask_message(f, _chunked(R)) == want


def test_a_non_finite_entry_names_its_global_entry_index() -> None:
    q = pk.rand_q(np.random.default_rng(12), SHAPE)
    q[(*BAD, 2)] = np.nan
    q2 = pk.rand_q(np.random.default_rng(13), SHAPE)
    want = _numpy_message(pk.qqmul, q2, q)
    assert "at index (5, 12, 2)" in want
    assert _dask_message(pk.qqmul, _chunked(q2), _chunked(q)) == want
    # a NumPy batch beside the dask one is split into the same chunks
    assert _dask_message(pk.qqmul, _chunked(q2), q) == want
    # a single pose broadcast against the batch: the offender is in the batch
    assert _dask_message(pk.qqmul, da.from_array(q2[0, 0]), _chunked(q)) == _numpy_message(
        pk.qqmul, q2[0, 0], q
    )


def test_a_zero_quaternion_in_a_later_chunk_of_a_flat_batch() -> None:
    q = pk.rand_q(np.random.default_rng(14), (100,))
    q[87] = 0.0
    want = _numpy_message(pk.q2r, q)
    assert "(at batch index (87,))" in want
    assert _dask_message(pk.q2r, da.from_array(q, chunks=(30, 4))) == want


def test_an_argument_broadcast_across_chunks_keeps_the_chunk_index_and_says_so() -> None:
    # q1 (1, 20, 4) broadcasts along the first batch dimension, split in chunks of 2:
    # a block past the first chunk there cannot tell which pose was meant; the block at
    # offset 0 along it can (whichever of them the scheduler runs first raises)
    q = pk.rand_q(np.random.default_rng(15), SHAPE)
    q1 = q[:1].copy()
    q1[0, 12, 0] = np.inf
    got = _dask_message(pk.qqmul, da.from_array(q1, chunks=(1, 5, 4)), _chunked(q))
    want = _numpy_message(pk.qqmul, q1, q)
    assert "at index (0, 12, 0)" in want
    within = want.replace("(0, 12, 0)", "(0, 2, 0)") + " [batch index within its dask chunk]"
    assert got in (want, within)
