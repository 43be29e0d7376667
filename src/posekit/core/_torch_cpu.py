"""Eager PyTorch tensors on the CPU that need no gradient: computed by the NumPy path.

A CPU tensor shares its memory with a NumPy array (``Tensor.numpy()`` and
``torch.from_numpy`` copy nothing), and posekit's NumPy path (with its compiled kernels
when numba is installed) is faster than eager PyTorch's one pass per operation: two to ten
times at a million poses, more for single poses. So a call whose tensors are all plain
float32 or float64 CPU tensors that do not require a gradient, outside ``torch.compile``
and ``torch.func`` transforms, runs on the NumPy path and its arrays come back as
tensors of the same dtype: the same values as the NumPy path (bit for bit), the same
errors. Anything else (a tensor that requires a gradient, another device, another dtype,
tracing) takes the generic path, which records the operations for autograd.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import Any

import numpy as np

#: Whether eligible calls take the NumPy path (tests switch it off to test the generic
#: path on plain tensors).
ENABLED = True

_NO = object()


def takes(args: tuple[Any, ...], kwargs: dict[str, Any]) -> bool:
    """Whether a call with these arguments (one of them a tensor) runs on the NumPy path:
    every tensor among them qualifies (:func:`_array`), outside ``torch.compile``."""
    if not ENABLED:
        return False
    torch = sys.modules["torch"]
    if torch.compiler.is_compiling():
        return False
    return all(_array(x, torch) is not _NO for x in (*args, *kwargs.values()))


def run(f: Callable[..., Any], args: tuple[Any, ...], kwargs: dict[str, Any]) -> Any:
    """``f`` (a public function, or its NumPy path) on the tensors of ``args`` and
    ``kwargs`` as NumPy arrays, with its arrays back as tensors; for a call that
    :func:`takes`."""
    torch = sys.modules["torch"]
    a = [_array(x, torch) for x in args]
    k = {key: _array(x, torch) for key, x in kwargs.items()}
    tensors = [x for x in (*args, *kwargs.values()) if isinstance(x, torch.Tensor)]
    f32 = all(x.dtype == torch.float32 for x in tensors)
    return _tensors(f(*a, **k), torch, f32)


def _array(x: Any, torch: Any) -> Any:
    """A qualifying tensor as the NumPy array sharing its memory, any other argument as
    it is, and :data:`_NO` for a tensor that does not qualify."""
    if not isinstance(x, torch.Tensor):
        return x
    if (
        type(x) is not torch.Tensor
        or x.requires_grad
        or x.device.type != "cpu"
        or x.dtype not in (torch.float32, torch.float64)
        or _wrapped(x, torch)
    ):
        return _NO
    try:
        return x.numpy()
    except RuntimeError:  # a lazy negation or another view NumPy cannot share
        return _NO


def _wrapped(x: Any, torch: Any) -> bool:
    """Whether ``x`` is a ``torch.func`` (functorch) wrapper: vmap, grad, jacrev."""
    test = getattr(getattr(torch._C, "_functorch", None), "is_functorch_wrapped_tensor", None)
    return bool(test(x)) if test is not None else False


def _tensors(r: Any, torch: Any, f32: bool) -> Any:
    """The NumPy path's result with its arrays and NumPy scalars as tensors (a copy only
    for an array torch cannot share: read-only or with negative strides). With ``f32``
    (every tensor argument float32) a float64 result is rounded to float32, as the
    generic path computes it (the NumPy path's single poses compute in float64)."""
    if isinstance(r, tuple):
        return tuple(_tensors(e, torch, f32) for e in r)
    if isinstance(r, list):
        return [_tensors(e, torch, f32) for e in r]
    if isinstance(r, np.generic):
        r = np.asarray(r)
    if isinstance(r, np.ndarray):
        if f32 and r.dtype == np.float64:
            r = r.astype(np.float32)
        elif not r.flags.writeable or any(s < 0 for s in r.strides):
            r = r.copy()
        return torch.from_numpy(r)
    return r
