"""Blocked evaluation of long batches gives the unblocked result, errors included."""

from __future__ import annotations

import os

import numpy as np
import pytest

import posekit as pk
from posekit.core._ops import BLOCK

N = 2 * BLOCK + 1234  # long enough to be split, with a ragged last block
CHUNK = 4000  # short enough not to be split


@pytest.fixture(scope="module")
def data() -> dict[str, np.ndarray]:
    rng = np.random.default_rng(5)
    return {
        "theta": rng.uniform(-4, 4, N),
        "angles": rng.uniform(-4, 4, (N, 3)),
        "v": rng.normal(size=(N, 3)),
        "xi": rng.normal(size=(N, 6)),
        "q": rng.normal(size=(N, 4)),
        "q2": rng.normal(size=(N, 4)),
        "R": pk.rand_r(6, (N,)),
        "T": pk.rand_tr(7, (N,)),
    }


CASES = {
    "rotx": (pk.rotx, ("theta",), {}),
    "trotz": (pk.trotz, ("theta",), {"unit": "deg"}),
    "skew": (pk.skew, ("v",), {}),
    "eul2r": (pk.eul2r, ("angles",), {}),
    "rpy2tr": (pk.rpy2tr, ("angles",), {"order": "zyx"}),
    "tr2eul": (pk.tr2eul, ("R",), {"flip": True}),
    "tr2rpy": (pk.tr2rpy, ("T",), {}),
    "q2r": (pk.q2r, ("q",), {}),
    "r2q": (pk.r2q, ("R",), {}),
    "r2q of transforms": (pk.r2q, ("T",), {}),
    "qqmul": (pk.qqmul, ("q", "q2"), {}),
    "qvmul": (pk.qvmul, ("q", "v"), {}),
    "qnorm": (pk.qnorm, ("q",), {}),
    "angvec2r": (pk.angvec2r, ("theta", "v"), {}),
    "tr2angvec": (pk.tr2angvec, ("R",), {}),
    "trexp": (pk.trexp, ("xi",), {}),
    "trlog": (pk.trlog, ("T",), {"twist": True}),
    "trjacl": (pk.trjacl, ("v",), {"inv": True}),
    "oa2r": (pk.oa2r, ("v", "angles"), {}),
    "trinv": (pk.trinv, ("T",), {}),
}


def _chunked(f, args, kwargs):
    parts = [f(*(a[i : i + CHUNK] for a in args), **kwargs) for i in range(0, N, CHUNK)]
    if isinstance(parts[0], tuple):
        return tuple(np.concatenate(p) for p in zip(*parts, strict=True))
    return np.concatenate(parts)


def _pairs(got, want):
    return zip(*(((got,), (want,)) if not isinstance(got, tuple) else (got, want)), strict=True)


@pytest.fixture
def one_path(monkeypatch: pytest.MonkeyPatch) -> None:
    """The same path (compiled kernels or not) for the whole batch and for every chunk."""
    if os.environ.get("POSEKIT_KERNELS") != "always":
        monkeypatch.setenv("POSEKIT_KERNELS", "off")


@pytest.mark.usefixtures("one_path")
@pytest.mark.parametrize("name", sorted(CASES))
def test_blocked_equals_unblocked(name: str, data: dict[str, np.ndarray]) -> None:
    f, keys, kwargs = CASES[name]
    args = [data[k] for k in keys]
    for g, w in _pairs(f(*args, **kwargs), _chunked(f, args, kwargs)):
        assert g.shape == w.shape
        assert g.dtype == w.dtype
        np.testing.assert_array_equal(g, w)


@pytest.mark.usefixtures("one_path")
def test_euler_sequence_with_its_string_argument(data: dict[str, np.ndarray]) -> None:
    R = pk.euler2r("zxz", data["angles"])
    want = _chunked(lambda a: pk.euler2r("zxz", a), [data["angles"]], {})
    np.testing.assert_array_equal(R, want)
    angles = pk.tr2euler(R, "zxz")
    np.testing.assert_array_equal(angles, _chunked(lambda m: pk.tr2euler(m, "zxz"), [R], {}))


def test_an_error_in_a_late_block_names_the_right_index(data: dict[str, np.ndarray]) -> None:
    q = data["q"].copy()
    q[N - 3] = 0.0
    with pytest.raises(ValueError, match=rf"batch index \({N - 3},\)"):
        pk.q2r(q)
    R = data["R"].copy()
    R[BLOCK + 7, 1, 2] = np.nan
    with pytest.raises(ValueError, match=rf"at index \({BLOCK + 7}, 1, 2\)"):
        pk.tr2eul(R)


@pytest.mark.parametrize("name", sorted(CASES))
def test_long_batches_are_evaluated_in_blocks(name: str, data: dict[str, np.ndarray]) -> None:
    """Peak temporaries stay far below the output's size, which only blocks achieve."""
    import tracemalloc

    f, keys, kwargs = CASES[name]
    reps = 16 * BLOCK // N + 1  # a block is then at most 1/16 of the batch
    args = [np.concatenate([data[k]] * reps) for k in keys]
    f(*args, **kwargs)  # a compiled kernel's first call loads it
    tracemalloc.start()
    try:
        out = f(*args, **kwargs)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    size = sum(o.nbytes for o in (out if isinstance(out, tuple) else (out,)))
    assert peak - size < 0.5 * size
