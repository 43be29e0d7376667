"""Elementwise operations shared by the single-pose and the batched paths.

Each formula in posekit is written once, as arithmetic on matrix or vector *entries*.
The entries are Python floats on the single-pose fast path and NumPy arrays on the batched
path; the few non-arithmetic operations (trigonometry, ``where``) come from one of the two
namespaces below, so that the same formula serves both without being kept in step by hand.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from .._checks import FAST_SCALARS, FloatArray

PI = math.pi
TWO_PI = 2.0 * math.pi


class ScalarOps:
    """Operations on Python floats, for the single-pose fast path."""

    atan2 = staticmethod(math.atan2)
    hypot = staticmethod(math.hypot)
    sqrt = staticmethod(math.sqrt)
    cos = staticmethod(math.cos)
    sin = staticmethod(math.sin)

    @staticmethod
    def where(cond: Any, a: Any, b: Any) -> Any:
        return a if cond else b


class ArrayOps:
    """Operations on NumPy arrays, for the batched path."""

    atan2 = staticmethod(np.arctan2)
    hypot = staticmethod(np.hypot)
    sqrt = staticmethod(np.sqrt)
    cos = staticmethod(np.cos)
    sin = staticmethod(np.sin)
    where = staticmethod(np.where)


#: The namespace a formula computes with: :class:`ScalarOps` or :class:`ArrayOps`.
Ops = Any


def wrap_pi(a: Any, xp: Ops) -> Any:
    """Map an angle in (-3 pi, 3 pi] into (-pi, pi]."""
    a = xp.where(a > PI, a - TWO_PI, a)
    return xp.where(a <= -PI, a + TWO_PI, a)


def assemble(
    entries: Sequence[Any], batch: tuple[int, ...] | None, n: int, dtype: Any
) -> FloatArray:
    """Build an ``(*batch, n, n)`` array (or ``(n, n)`` when ``batch`` is None) from entries.

    The entries are in row-major order; on the batched path each may be an array of shape
    ``batch`` or a Python number.
    """
    if batch is None:
        return np.array(entries, dtype=np.float64).reshape(n, n)
    out = np.empty((*batch, n * n), dtype=dtype)
    for k, e in enumerate(entries):
        out[..., k] = e
    return out.reshape((*batch, n, n))


def stack_last(entries: Sequence[Any], batch: tuple[int, ...] | None, dtype: Any) -> FloatArray:
    """Build an ``(*batch, len(entries))`` array (or a 1-D array when ``batch`` is None)."""
    if batch is None:
        return np.array(entries, dtype=np.float64)
    out = np.empty((*batch, len(entries)), dtype=dtype)
    for k, e in enumerate(entries):
        out[..., k] = e
    return out


def entries(m: FloatArray, n: int = 3) -> list[Any]:
    """The ``n * n`` entries of a stack of matrices, row-major, as views of shape ``batch``."""
    return [m[..., i, j] for i in range(n) for j in range(n)]


def single_entries(m: object) -> list[float] | None:
    """The nine rotation entries of a single float64 3x3 or 4x4 array, else None.

    This is the gate of the fast path: it returns None for anything it does not handle
    cheaply (other types, dtypes, shapes, non-finite entries), and the caller then takes
    the validated batched path.
    """
    if type(m) is not np.ndarray or m.dtype != np.float64:
        return None
    if m.shape == (3, 3):
        r: list[float] = m.ravel().tolist()
    elif m.shape == (4, 4):
        r = m[:3, :3].ravel().tolist()
    else:
        return None
    if not math.isfinite(sum(r)):
        return None
    return r


def single_vector(v: object, n: int) -> list[float] | None:
    """The ``n`` entries of a single finite float vector (ndarray, list or tuple), else None."""
    t = type(v)
    if t is np.ndarray:
        if v.shape != (n,) or v.dtype != np.float64:  # type: ignore[attr-defined]
            return None
        e: list[float] = v.tolist()  # type: ignore[attr-defined]
    elif (t is list or t is tuple) and len(v) == n:  # type: ignore[arg-type]
        if not all(type(x) in FAST_SCALARS for x in v):  # type: ignore[attr-defined]
            return None
        e = [float(x) for x in v]  # type: ignore[attr-defined]
    else:
        return None
    if not math.isfinite(sum(e)):
        return None
    return e
