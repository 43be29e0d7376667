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
  path naming the argument, and its index is the offender's index in the whole batch
  (each block reads its offsets from tiny lazy ``arange`` marks, one per batch
  dimension). Only an argument broadcast along a batch dimension split into several
  chunks (size 1 beside a longer batch) leaves the index within the chunk (the message
  then says so).
- The averages :func:`~posekit.qmean` and :func:`~posekit.trmean` reduce over the batch
  in two lazy stages (:func:`mean`): each block gives its partial sums (``Σ w q qᵀ``, and
  ``Σ w t``, ``Σ w`` for transforms, scaled by powers of two per block), then one small
  task per output block adds them up and solves the 4x4 eigenproblem. No task holds more
  than a block; the result equals NumPy's to rounding (the sums are added in another
  order), not bit for bit. Functions without a lazy path (the classes, through
  :func:`posekit._checks.as_real`) refuse a dask array with a ``TypeError`` saying to
  compute it first.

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


#: The averages reduce over the batch (:func:`mean`), with the name of their pose argument.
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
        return mean(f, *args, **kwargs)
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


def mean(f: Callable[..., Any], x: Any, weights: Any = None, axis: Any = None) -> Any:
    """``qmean`` or ``trmean`` (``f``) of a dask batch, lazily, in two stages: each block
    gives its partial sums (:func:`~posekit.core.average.mean_parts`), then one small
    task per output block sums those of its blocks and solves the 4x4 eigenproblems
    (:func:`~posekit.core.average.mean_finish`). Static checks (shapes, dtypes, axis,
    an empty batch, NumPy weights) raise at once; value checks at compute time, with
    the offender's index in the whole batch (:func:`located`)."""
    import dask.array as da

    from .._checks import as_real, batch_axes, check_nonempty
    from .average import parts_length

    name, arg = f.__name__, REDUCTIONS[f.__name__]
    core = 1 if name == "qmean" else 2
    x = x if is_dask(x) else as_real(x, arg, finite=False)  # NumPy: split as the weights
    f(_identities(x, core), None, axis)  # the static checks of x and axis, on one pose
    batch = tuple(x.shape[: x.ndim - core])
    axes = batch_axes(axis, len(batch))
    check_nonempty(batch, axes, arg, "quaternion" if core == 1 else "pose")
    w = None if weights is None else _mean_weights(weights, batch, axes)
    ins = _aligned([x] if w is None else [x, w], [core] if w is None else [core, 0])
    marks = _marks(ins, [core, 0][: len(ins)])
    idx = tuple(f"b{j}" for j in range(len(batch)))
    pairs: list[Any] = [ins[0], (*idx, *(f"t{j}" for j in range(core)))]
    if w is not None:
        pairs += [ins[1], idx]
    n = 0 if core == 1 else x.shape[-1]
    P = da.blockwise(  # type: ignore[no-untyped-call,unused-ignore]
        _Stage(name, axes, w is not None, len(ins)),
        (*idx, "k"),
        *pairs,
        *(a for j, m in enumerate(marks) for a in (m, (idx[j],))),
        new_axes={"k": parts_length(n)},
        adjust_chunks={idx[j]: 1 for j in axes},
        concatenate=True,
        dtype=x.dtype,
        meta=np.empty((0,) * (len(batch) + 1), dtype=x.dtype),
    )
    return _finished(P, name, axes, n, marks)


def _finished(P: Any, name: str, axes: tuple[int, ...], n: int, marks: list[Any]) -> Any:
    """The second stage of :func:`mean`: one :class:`_Finish` task per output block, on
    the partial sums ``P`` of its blocks along ``axes`` (concatenated)."""
    import dask.array as da

    idx = tuple(f"b{j}" for j in range(P.ndim - 1))
    kept = [j for j in range(len(idx)) if j not in axes]
    tail = ("r0",) if n == 0 else ("r0", "r1")
    return da.blockwise(  # type: ignore[no-untyped-call,unused-ignore]
        _Finish(name, axes, n),
        (*(idx[j] for j in kept), *tail),
        P,
        (*idx, "k"),
        *(a for j in kept for a in (marks[j], (idx[j],))),
        new_axes=dict(zip(tail, (4,) if n == 0 else (n, n), strict=True)),
        concatenate=True,
        dtype=P.dtype,
        meta=np.empty((0,) * (len(kept) + len(tail)), dtype=P.dtype),
    )


def _identities(x: Any, core: int) -> Any:
    """One NumPy pose of ``x``'s dimensions (batch dimensions of length 1), pose shape
    (``core`` trailing dimensions) and dtype: the identity quaternion or matrix where
    the pose shape is one (zeros otherwise, for the shape check to refuse)."""
    shape = tuple(x.shape)
    if len(shape) >= core:
        shape = (*(1,) * (len(shape) - core), *shape[len(shape) - core :])
    probe = np.zeros(shape, dtype=x.dtype)
    if core == 1 and shape[-1:] == (4,):
        probe[..., 0] = 1
    elif core == 2 and len(shape) >= 2 and shape[-1] == shape[-2]:
        probe[...] = np.eye(shape[-1], dtype=x.dtype)
    return probe


def _mean_weights(weights: Any, batch: tuple[int, ...], axes: tuple[int, ...]) -> Any:
    """The weights of a mean over a dask batch, broadcast to it as a dask array; NumPy
    weights checked at once as on the NumPy path, dask weights' dtype and shape."""
    import dask.array as da

    from .._checks import as_real, raise_where

    lazy_w = is_dask(weights)
    if lazy_w:
        as_real(np.zeros(0, weights.dtype), "weights")  # the NumPy path's dtype check
        w = weights
    else:
        w = as_real(weights, "weights")
    try:
        fits = np.broadcast_shapes(tuple(w.shape), batch) == batch
    except ValueError:
        fits = False
    if not fits:
        raise ValueError(
            f"weights: expected a shape that broadcasts to the batch shape {batch}, "
            f"got {tuple(w.shape)}"
        )
    if lazy_w:
        return da.broadcast_to(w, batch)  # type: ignore[no-untyped-call,unused-ignore]
    raise_where(w < 0.0, "weights: expected non-negative weights, got a negative one")
    full = np.broadcast_to(w, batch)
    raise_where(full.max(axis=axes) == 0.0, "weights: expected weights that are not all zero")
    return full


class _Stage:
    """The first stage of :func:`mean`: the packed partial sums of a block."""

    def __init__(self, name: str, axes: tuple[int, ...], weighted: bool, n: int) -> None:
        self.name, self.axes, self.weighted, self.n = name, axes, weighted, n
        self.__name__ = f"posekit.{name}-parts"

    def __call__(self, *blocks: Any) -> Any:
        from .average import mean_parts

        x, w, marks = blocks[0], (blocks[1] if self.weighted else None), blocks[self.n :]
        located_blocks = [(x, x.ndim - len(marks))]
        if w is not None:
            located_blocks.append((w, 0))
        args = [self.name, x, w, self.axes]
        return located(mean_parts, args, {}, marks, located_blocks)


class _Finish:
    """The second stage of :func:`mean`: the means of the partial sums of all the blocks
    along the reduced axes (``blocks[0]``, concatenated), for one output block."""

    def __init__(self, name: str, axes: tuple[int, ...], n: int) -> None:
        self.name, self.axes, self.n = name, axes, n
        self.__name__ = f"posekit.{name}-finish"

    def __call__(self, P: Any, *marks: Any) -> Any:
        from .average import mean_finish

        kept = tuple(m.shape[0] for m in marks)
        out_batch = (np.broadcast_to(0.0, kept), 0)  # the output's batch, for located
        return located(mean_finish, [self.name, P, self.axes, self.n], {}, marks, [out_batch])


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
    flat = _marks(ins, cores)  # each shaped to broadcast along its batch dimension alone
    marks = [m[(slice(None),) + (None,) * (len(flat) - 1 - j)] for j, m in enumerate(flat)]
    signature = ",".join(sig_in + ["()"] * len(marks)) + "->" + ",".join(sig_out)
    block = _Block(f, args, kwargs, lazy, cores)
    return da.apply_gufunc(  # type: ignore[no-untyped-call,unused-ignore]
        block,
        signature,
        *ins,
        *marks,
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


def _marks(arrays: list[Any], cores: list[int]) -> list[Any]:
    """One lazy ``arange`` per batch dimension of the blockwise map (the arrays of
    :func:`_aligned`), 1-D, chunked as that dimension: a block's first entry of each is
    its offset in the whole batch (for :func:`located`). Tiny: one integer per pose along
    one dimension."""
    import dask.array as da

    batches = [
        (a.shape[: a.ndim - t], a.chunks[: a.ndim - t]) for a, t in zip(arrays, cores, strict=True)
    ]
    nb = max(len(b) for b, _ in batches)
    chunks: list[Any] = [(1,)] * nb
    for b, c in batches:
        for j, n in enumerate(b):
            if n > 1:
                chunks[nb - len(b) + j] = c[j]
    return [da.arange(sum(c), chunks=(c,)) for c in chunks]  # type: ignore[no-untyped-call,unused-ignore]


class _Block:
    """The function a block runs: ``f`` of the NumPy blocks, the other arguments fixed.

    The last ``len(marks)`` blocks are the index marks of :func:`_marks`: a
    ``ValueError`` (a value check) is raised again with its batch index made global
    (:func:`located`).
    """

    def __init__(
        self,
        f: Callable[..., Any],
        args: tuple[Any, ...],
        kwargs: dict[str, Any],
        lazy: list[int],
        cores: list[int],
    ) -> None:
        self.f, self.kwargs, self.lazy, self.cores = f, kwargs, lazy, cores
        self.fixed = [None if k in lazy else a for k, a in enumerate(args)]
        self.__name__ = f"posekit.{f.__name__}"

    def __call__(self, *blocks: Any) -> Any:
        n = len(self.lazy)
        full = list(self.fixed)
        for k, b in zip(self.lazy, blocks[:n], strict=True):
            full[k] = b
        return located(
            self.f, full, self.kwargs, blocks[n:], list(zip(blocks[:n], self.cores, strict=True))
        )


_BATCH_INDEX = " (at batch index ("
_ENTRY_INDEX = " at index ("


def located(
    f: Callable[..., Any],
    args: list[Any],
    kwargs: dict[str, Any],
    marks: tuple[Any, ...],
    blocks: list[tuple[Any, int]],
) -> Any:
    """``f(*args, **kwargs)`` on the NumPy blocks of one dask block, whose value checks
    name an index within the block: raised again with the index in the whole batch (the
    block's offsets read from its ``marks``, one per batch dimension, right-aligned).

    ``blocks`` are the batched arguments' blocks with their numbers of pose dimensions.
    An entry index (``at index (...)``, of a non-finite entry) is offset along the batch
    dimensions of the block holding that entry. A batch index is ambiguous where an
    argument is broadcast along a batch dimension split into several chunks (size 1
    beside a longer batch): it is then left as it is, and the message says that it
    counts within the chunk.
    """
    try:
        return f(*args, **kwargs)
    except ValueError as exc:
        message = str(exc)
        found, pose = _index(message, _ENTRY_INDEX), 0
        if found is not None:  # the block holding that non-finite entry
            local = found[2]
            blocks = [(b, t) for b, t in blocks if b.ndim == len(local) and _bad_at(b, local)]
            blocks, pose = blocks[:1], (blocks[0][1] if blocks else 0)
        elif (found := _index(message, _BATCH_INDEX)) is not None:
            local = found[2]
        if found is None or not blocks:
            raise
        starts = [int(m.flat[0]) if m.size else 0 for m in marks]
        for b, t in blocks:
            batch = b.shape[: b.ndim - t]
            for j, n in enumerate(batch):
                pos = len(marks) - len(batch) + j
                if n == 1 and marks[pos].shape[0] > 1 and starts[pos] > 0:
                    raise ValueError(f"{message} [batch index within its dask chunk]") from None
        nbatch = len(local) - pose
        offsets = (starts[len(starts) - nbatch :] if nbatch else []) + [0] * pose
        where = tuple(i + o for i, o in zip(local, offsets, strict=True))
        raise ValueError(message[: found[0]] + str(where) + message[found[1] :]) from None


def _index(message: str, key: str) -> tuple[int, int, list[int]] | None:
    """Where the index tuple after ``key`` in ``message`` starts and ends, and its
    integers; None if there is none."""
    start = message.find(key)
    if start < 0:
        return None
    start += len(key) - 1
    end = message.find(")", start) + 1
    try:
        return start, end, [int(i) for i in message[start + 1 : end - 1].split(",") if i.strip()]
    except ValueError:
        return None


def _bad_at(b: Any, index: list[int]) -> bool:
    """Whether entry ``index`` of the NumPy block ``b`` is NaN or infinite."""
    try:
        return not bool(np.isfinite(b[tuple(index)]))
    except (IndexError, TypeError):
        return False
