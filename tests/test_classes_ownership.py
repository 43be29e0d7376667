"""The classes own their data: no constructor shares memory with, or changes the flags of,
what the caller passed, whatever the array-like (ndarray, view, list, ``__array__``
object, memoryview, read-only array)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import posekit as pk
from posekit import SE3, SO3, Quaternion, Twist3, UnitQuaternion


class Exposes:
    """An array-like whose ``__array__`` hands out its own buffer (no copy)."""

    def __init__(self, a: np.ndarray) -> None:
        self.a = a

    def __array__(self, dtype: Any = None, copy: Any = None) -> np.ndarray:
        return self.a


class Sub(np.ndarray):
    """A trivial ndarray subclass (``np.asarray`` gives a view of it)."""


def _view(src: np.ndarray) -> tuple[object, np.ndarray]:
    big = np.zeros((2, *src.shape))
    big[1] = src
    return big[1], big


def _readonly(src: np.ndarray) -> tuple[object, np.ndarray]:
    src.setflags(write=False)
    return src, src


#: How a caller may hand over the array ``src``: (the argument, the buffer to watch).
WRAPPERS: dict[str, Callable[[np.ndarray], tuple[object, np.ndarray]]] = {
    "ndarray": lambda a: (a, a),
    "read-only": _readonly,
    "view": _view,
    "list": lambda a: (a.tolist(), a),
    "__array__": lambda a: (Exposes(a), a),
    "read-only __array__": lambda a: (Exposes(_readonly(a)[0]), a),  # type: ignore[arg-type]
    "memoryview": lambda a: (memoryview(a), a),
    "subclass": lambda a: (a.view(Sub), a),
    "float32 __array__": lambda a: (Exposes(a.astype(np.float32)), a),
}

_T = pk.transl(1.0, 2.0, 3.0) @ pk.rpy2tr(0.1, 0.2, 0.3)
_Q = pk.r2q(_T)

#: Every constructor path that takes an array: (what it reads, how it is called).
PATHS: dict[str, tuple[np.ndarray, Callable[[object], Any]]] = {
    "SO3(R)": (_T[:3, :3], lambda x: SO3(x)),
    "SO3(R, check=False)": (_T[:3, :3], lambda x: SO3(x, check=False)),
    "SE3(T)": (_T, lambda x: SE3(x)),
    "SE3(T, check=False)": (_T, lambda x: SE3(x, check=False)),
    "SE3(R)": (_T[:3, :3], lambda x: SE3(x)),
    "SE3(R, t)": (_T[:3, 3], lambda t: SE3(SO3(), t)),
    "SE3.from_3x4": (_T[:3], lambda x: SE3.from_3x4(x)),
    "SE3.from_3x4(check=False)": (_T[:3], lambda x: SE3.from_3x4(x, check=False)),
    "SE3.from_tq": (_Q, lambda q: SE3.from_tq([0, 0, 0], q)),
    "UnitQuaternion(q)": (_Q, lambda x: UnitQuaternion(x)),
    "UnitQuaternion(q, check=False)": (_Q, lambda x: UnitQuaternion(x, check=False)),
    "UnitQuaternion(R)": (_T[:3, :3], lambda x: UnitQuaternion(x)),
    "UnitQuaternion(s, v)": (_Q[1:], lambda v: UnitQuaternion(_Q[0], v, atol=1e-6)),
    "UnitQuaternion.from_xyzw": (pk.q2xyzw(_Q), lambda x: UnitQuaternion.from_xyzw(x)),
    "Quaternion(q)": (_Q, lambda x: Quaternion(x)),
    "Quaternion(q, check=False)": (_Q, lambda x: Quaternion(x, check=False)),
    "Quaternion(R)": (_T[:3, :3], lambda x: Quaternion(x)),
    "Quaternion.from_xyzw": (pk.q2xyzw(_Q), lambda x: Quaternion.from_xyzw(x)),
    "Twist3(S)": (np.arange(6.0), lambda x: Twist3(x)),
    "Twist3(se3)": (pk.skewa(np.arange(6.0)), lambda x: Twist3(x)),
    "Twist3(v, w)": (np.arange(3.0), lambda v: Twist3(v, [0.0, 0.0, 1.0])),
}


def _flags(a: np.ndarray) -> tuple[bool, ...]:
    f = a.flags
    return (f.writeable, f.owndata, f.c_contiguous, f.aligned)


@pytest.mark.parametrize("wrap", list(WRAPPERS), ids=list(WRAPPERS))
@pytest.mark.parametrize("path", list(PATHS), ids=list(PATHS))
def test_objects_own_their_data(path: str, wrap: str) -> None:
    value, construct = PATHS[path]
    arg, buffer = WRAPPERS[wrap](np.array(value))
    before = _flags(buffer)
    obj = construct(arg)
    assert not np.shares_memory(obj.A, buffer)
    assert _flags(buffer) == before
    assert not obj.A.flags.writeable
    if buffer.flags.writeable:  # the caller's later writes do not reach the object
        held = obj.A.copy()
        buffer[...] = 0.0
        np.testing.assert_array_equal(obj.A, held)


@settings(max_examples=30, deadline=None)
@given(
    st.sampled_from(sorted(WRAPPERS)),
    st.sampled_from(sorted(PATHS)),
    st.integers(0, 3),
)
def test_batches_own_their_data(wrap: str, path: str, n: int) -> None:
    """The same for batches of any length (including empty ones, but for an empty list,
    which has no trailing shape to read)."""
    assume(not (wrap == "list" and n == 0))
    value, construct = PATHS[path]
    stack = np.broadcast_to(value, (n, *value.shape)).copy()
    arg, buffer = WRAPPERS[wrap](stack)
    before = _flags(buffer)
    obj = construct(arg)
    assert not np.shares_memory(obj.A, buffer)
    assert _flags(buffer) == before


def test_a_fresh_array_from_a_list_is_kept_without_a_second_copy() -> None:
    """owned_copy copies only what it must: NumPy's array of a list is already private."""
    from posekit._pose import owned_copy

    a = np.array([[1.0, 0.0], [0.0, 1.0]])
    assert owned_copy(a, [[1.0, 0.0], [0.0, 1.0]]) is a
    assert owned_copy(a, a) is not a
    assert owned_copy(a, Exposes(a)) is not a
    assert owned_copy(a, memoryview(a)) is not a
