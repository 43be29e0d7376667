"""Dask arrays: core functions stay lazy and run blockwise over the batch.

A core function called with a ``dask.array.Array`` (alone, or beside NumPy arrays and
Python numbers) returns a lazy ``dask.array.Array`` at once, nothing computed:

- The pose dimensions (the trailing ``(3, 3)``, ``(4, 4)``, ``(4,)``, ...) of every dask
  argument are put in one chunk (``rechunk``, only where they are not); the batch
  dimensions keep the user's chunks. Batch shapes broadcast as on NumPy (a single pose
  beside a batch, a dask batch beside a NumPy batch of the same shape).
- Each output block is the NumPy function applied to the input blocks
  (``dask.array.apply_gufunc``), so values are bit-identical to calling the function on
  the whole NumPy array; output shapes, chunks and dtypes are declared without computing
  (found by calling the NumPy function on empty batches of the same pose shapes and
  dtypes).
- Static checks (dtype, pose shape, options such as ``unit`` or ``seq``) raise at once,
  with the NumPy path's messages. **Value checks** (finite entries, "is a rotation",
  non-zero quaternions, ...) **raise at compute time**, the ``ValueError`` of the NumPy
  path naming the argument; its batch index counts from the start of the dask chunk the
  offending pose is in (the message says so).
- The averages :func:`~posekit.qmean` and :func:`~posekit.trmean` reduce over the whole
  batch: they refuse a dask array with a ``TypeError`` naming the argument and saying to
  compute it first (``pk.qmean(q.compute())``), rather than computing it silently; so
  does every function without a lazy path (the classes, through
  :func:`posekit._checks.as_real`). (A chunked Markley sum then one 4x4 eigenproblem is
  possible; not done: its sums would not equal NumPy's bit for bit, and the weight
  scaling and tie check would need lazy versions.)

Dask is imported only here, and this module only when a dask array reaches a core
function: ``import posekit`` never imports dask.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from .._checks import is_dask


def _angles(args: tuple[Any, ...], k: int = 0) -> tuple[int | None, ...]:
    """``f(*angles)``: one ``(..., 3)`` array or three arrays of angles (from position k)."""
    return (None,) * k + ((1,) if len(args) - k == 1 else (0,) * (len(args) - k))


def _tangent(args: tuple[Any, ...]) -> tuple[int | None, ...]:
    shape = tuple(getattr(args[0], "shape", ()))
    return (2,) if shape[-2:] in ((3, 3), (4, 4)) else (1,)


def _transl(args: tuple[Any, ...]) -> tuple[int | None, ...]:
    if len(args) == 1:
        return (2,) if tuple(getattr(args[0], "shape", ()))[-2:] == (4, 4) else (1,)
    return (0,) * len(args)


def _trinterp(args: tuple[Any, ...]) -> tuple[int | None, ...]:
    return (2, 0, None) if len(args) == 2 or args[2] is None else (2, 2, 0)


_FIXED: dict[str, tuple[int | None, ...]] = {
    "_elementary_batch": (None, 0, None, None),
    "_q2r": (1, None),
    "_qqmul": (1, 1),
    "_r2q": (2, None, None),
    "_tr2angvec": (2, None, None, None),
    "_tr2eul": (2, None, None, None, None),
    "_tr2rpy": (2, None, None, None, None),
    "trotx": (0, None),
    "troty": (0, None),
    "trotz": (0, None),
    "skew": (1,),
    "vex": (2,),
    "skewa": (1,),
    "vexa": (2,),
    "isrot": (2, None),
    "ishom": (2, None),
    "trnorm": (2,),
    "angvec2r": (0, 1, None),
    "angvec2tr": (0, 1, None),
    "tr2angvec": (2, None, None, None),
    "angdist": (2, 2, None),
    "angdiff": (0, 0, None),
    "tr2eul": (2, None, None, None, None),
    "tr2euler": (2, None, None),
    "tr2rpy": (2, None, None, None, None),
    "qslerp": (1, 1, 0, None),
    "trlog": (2, None),
    "tr2adjoint": (2,),
    "trjacl": (1, None),
    "trjacr": (1, None),
    "screw2tw": (1, 1, 0),
    "tw2screw": (1,),
    "q2r": (1,),
    "q2tr": (1,),
    "r2q": (2,),
    "qqmul": (1, 1),
    "qconj": (1,),
    "qnorm": (1,),
    "qunit": (1,),
    "qinv": (1,),
    "qvmul": (1, 1),
    "q2xyzw": (1,),
    "xyzw2q": (1,),
    "r2t": (2,),
    "t2r": (2,),
    "rt2tr": (2, 1),
    "tr2rt": (2,),
    "trinv": (2,),
    "homtrans": (2, 1),
    "oa2r": (1, 1),
    "oa2tr": (1, 1),
}

_VARIABLE: dict[str, Callable[[tuple[Any, ...]], tuple[int | None, ...]]] = {
    "eul2r": _angles,
    "eul2tr": _angles,
    "rpy2r": _angles,
    "rpy2tr": _angles,
    "euler2r": lambda a: _angles(a, 1),
    "euler2tr": lambda a: _angles(a, 1),
    "trexp": _tangent,
    "transl": _transl,
    "trinterp": _trinterp,
}


#: The averages reduce over the batch: refused, with the name of their pose argument.
REDUCTIONS = {"qmean": "q", "trmean": "T"}


def trails(name: str, args: tuple[Any, ...]) -> tuple[int | None, ...]:
    """The number of pose (trailing) dimensions of each positional argument of the core
    function ``name`` called with ``args``; None for an argument that is not a pose array."""
    if name in _VARIABLE:
        return _VARIABLE[name](args)
    t = _FIXED[name]
    return t[: len(args)] + (None,) * (len(args) - len(t))


def _probe(a: Any, t: int) -> Any:
    """An empty batch of ``a``'s pose shape and dtype (all of ``a`` if it has fewer dims)."""
    shape = tuple(a.shape)
    if len(shape) < t:
        return np.zeros(shape, dtype=a.dtype)
    return np.zeros((0, *shape[len(shape) - t :]), dtype=a.dtype)


def apply(f: Callable[..., Any], args: tuple[Any, ...], kwargs: dict[str, Any]) -> Any:
    """``f(*args, **kwargs)`` as a lazy dask array (or a tuple of them), blockwise.

    ``f`` is the public NumPy function; see the module docstring for the rules.
    """
    name = f.__name__
    if name in REDUCTIONS:
        arg = REDUCTIONS[name]
        raise TypeError(
            f"{arg}: {name} reduces over the whole batch and does not take a dask array; "
            f"compute it first: pk.{name}({arg}.compute())"
        )
    for key, v in kwargs.items():
        if is_dask(v):
            raise TypeError(f"{key}: pass dask arrays positionally to {name}, not by keyword")
    tr = trails(name, args)
    lazy = [k for k, (a, t) in enumerate(zip(args, tr, strict=True)) if _batched(a, t)]
    for k, a in enumerate(args):
        if is_dask(a) and k not in lazy:
            raise TypeError(f"{name}: argument {k + 1} is a dask array where no array is taken")
    probes = list(args)
    for k in lazy:
        probes[k] = _probe(args[k], tr[k])  # type: ignore[arg-type]
    meta = f(*probes, **kwargs)  # static checks raise here, at once
    if not isinstance(meta, (np.ndarray, tuple)):
        return meta  # isrot / ishom of a non-pose shape: plain False, as on NumPy
    return _gufunc(f, args, kwargs, lazy, tr, meta)


def _batched(a: Any, t: int | None) -> bool:
    """Whether argument ``a`` takes part in the blockwise map (dask, or a NumPy batch)."""
    if t is None:
        return False
    return is_dask(a) or (type(a) is np.ndarray and a.ndim > t)


def _gufunc(
    f: Callable[..., Any],
    args: tuple[Any, ...],
    kwargs: dict[str, Any],
    lazy: list[int],
    tr: tuple[int | None, ...],
    meta: Any,
) -> Any:
    import dask.array as da

    outs = meta if isinstance(meta, tuple) else (meta,)
    cores = [tr[k] or 0 for k in lazy]
    ins = _aligned([args[k] for k in lazy], cores)
    sig_in = [
        "(" + ",".join(f"i{k}_{j}" for j in range(t)) + ")"
        for k, t in zip(lazy, cores, strict=True)
    ]
    sizes: dict[str, int] = {}
    sig_out = []
    for m, o in enumerate(outs):
        names = [f"o{m}_{j}" for j in range(o.ndim - 1)]
        sizes.update(zip(names, o.shape[1:], strict=True))
        sig_out.append("(" + ",".join(names) + ")")
    signature = ",".join(sig_in) + "->" + ",".join(sig_out)
    block = _Block(f, args, kwargs, lazy)
    return da.apply_gufunc(  # type: ignore[no-untyped-call,unused-ignore]
        block,
        signature,
        *ins,
        output_sizes=sizes,
        vectorize=False,
        allow_rechunk=False,
        meta=tuple(outs) if len(outs) > 1 else outs[0],
    )


def _aligned(arrays: list[Any], cores: list[int]) -> list[Any]:
    """The arrays as dask arrays with their pose dimensions in one chunk and the same
    chunks along each (right-aligned) batch dimension: those of the first dask array
    with that dimension longer than 1 (NumPy batches are split to match)."""
    import dask.array as da

    batches = [tuple(a.shape[: a.ndim - t]) for a, t in zip(arrays, cores, strict=True)]
    nb = max(len(b) for b in batches)
    ref: list[Any] = [None] * nb
    for a, b in zip(arrays, batches, strict=True):
        for j, n in enumerate(b):
            pos = nb - len(b) + j
            if ref[pos] is None and n > 1 and is_dask(a):
                ref[pos] = a.chunks[j]
    out = []
    for a, b, t in zip(arrays, batches, cores, strict=True):
        chunks = [
            ref[nb - len(b) + j] if n > 1 and ref[nb - len(b) + j] is not None else (n,)
            for j, n in enumerate(b)
        ] + [(n,) for n in a.shape[a.ndim - t :]]
        x = a if is_dask(a) else da.from_array(a, chunks=-1)  # type: ignore[no-untyped-call,unused-ignore]
        want = tuple(tuple(c) for c in chunks)
        out.append(x if tuple(x.chunks) == want else x.rechunk(want))
    return out


class _Block:
    """The function a block runs: ``f`` of the NumPy blocks, the other arguments fixed.

    A ``ValueError`` (a value check) is raised again with a note that its batch index
    counts within the dask chunk.
    """

    def __init__(
        self, f: Callable[..., Any], args: tuple[Any, ...], kwargs: dict[str, Any], lazy: list[int]
    ) -> None:
        self.f, self.kwargs, self.lazy = f, kwargs, lazy
        self.fixed = [None if k in lazy else a for k, a in enumerate(args)]
        self.__name__ = f"posekit.{f.__name__}"

    def __call__(self, *blocks: Any) -> Any:
        full = list(self.fixed)
        for k, b in zip(self.lazy, blocks, strict=True):
            full[k] = b
        try:
            return self.f(*full, **self.kwargs)
        except ValueError as exc:
            raise ValueError(f"{exc} [batch index within its dask chunk]") from None
