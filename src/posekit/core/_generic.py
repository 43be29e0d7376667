"""The generic path: array libraries other than NumPy (PyTorch, JAX, CuPy, array-API).

Imported on the first call with such an array (through :func:`posekit.core._ops.generic_in`
and the dispatch of :mod:`posekit.core._ops`), never on the NumPy and float paths, so that
``import posekit`` does not pay for it. :class:`GenericOps` computes the formulas on one
namespace, dtype and device; :func:`generic_in` reads an input; :func:`generic_blocks`
runs long PyTorch CPU batches in blocks.
"""

from __future__ import annotations

import contextlib
import math
import sys
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from ._ops import PI, TWO_PI, library, split_plan, tracing

#: PyTorch batches on the CPU longer than twice this run in blocks of this many poses:
#: each formula's temporaries then stay in cache, which makes PyTorch's elementwise
#: kernels two to four times faster per entry, while the per-operation overhead of eager
#: PyTorch (a few microseconds) stays small beside a block's work.
TORCH_BLOCK = 32768


def generic_blocks(
    generic: Callable[..., Any],
    xp: Any,
    args: tuple[Any, ...],
    kwargs: dict[str, Any],
    trails: tuple[int | None, ...],
) -> Any:
    """``generic(xp, *args, **kwargs)``, for long flat PyTorch CPU batches in blocks of
    :data:`TORCH_BLOCK` poses along the batch axis, concatenated (autograd follows the
    blocks). As :func:`blockwise` does on NumPy: ``trails`` gives the trailing dimensions
    of each positional argument; only arguments with one batch dimension of the same
    length are split, others are passed whole; anything else, traced calls (``torch.compile``)
    and other devices run unblocked, and an error raised in a block is raised again from the
    whole input so that its message names the right batch index."""
    ref = next(k for k, t in enumerate(trails) if t is not None)
    x = args[ref] if len(args) > ref else None
    if (
        library(x) != "torch"
        or x.ndim != trails[ref] + 1  # type: ignore[union-attr, operator]
        or len(x) <= 2 * TORCH_BLOCK  # type: ignore[arg-type]
        or x.device.type != "cpu"  # type: ignore[union-attr]
        or tracing(x)
    ):
        return generic(xp, *args, **kwargs)
    n = len(x)  # type: ignore[arg-type]
    split = split_plan(args, trails, n, lambda a: library(a) == "torch")
    if split is None:
        return generic(xp, *args, **kwargs)
    torch = sys.modules["torch"]
    recorded = torch.is_grad_enabled() and any(getattr(a, "requires_grad", False) for a in args)

    def block(i: int) -> Any:
        sliced = (a[i : i + TORCH_BLOCK] if s else a for a, s in zip(args, split, strict=True))
        return generic(xp, *sliced, **kwargs)

    try:
        first = block(0)
        if recorded or isinstance(first, tuple):
            parts = [first, *(block(i) for i in range(TORCH_BLOCK, n, TORCH_BLOCK))]
            if isinstance(first, tuple):
                return tuple(_join(p, n, recorded) for p in zip(*parts, strict=True))
            return _join(parts, n, recorded)
        return _fill(first, block, n)
    except (ValueError, TypeError):
        return generic(xp, *args, **kwargs)


class _Dest:
    """Per thread, while :func:`_fill` computes a block: ``rows``, the block's rows of the
    whole output flattened to ``(block, entries)``, which :meth:`GenericOps.stack` writes
    into (once, when the shapes match) instead of making a new array that is then copied,
    and ``used``, whether it did. Thread-local, so that concurrent calls never write into
    each other's outputs (``threading`` is imported with the first PyTorch block)."""

    local: Any = None

    @classmethod
    def get(cls) -> Any:
        if cls.local is None:
            import threading

            cls.local = threading.local()
        return cls.local


def _fill(first: Any, block: Callable[[int], Any], n: int) -> Any:
    out = first.new_empty((n, *first.shape[1:]))
    out[:TORCH_BLOCK] = first
    flat = out.reshape(n, -1)
    dest = _Dest.get()
    for i in range(TORCH_BLOCK, n, TORCH_BLOCK):
        rows = flat[i : i + TORCH_BLOCK]
        dest.rows, dest.used = rows, False
        try:
            p = block(i)
        finally:
            used = dest.used
            dest.rows, dest.used = None, False
        if p.data_ptr() != rows.data_ptr() or not p.is_contiguous():
            # written elsewhere; a result that is a view of what was written here is copied
            # out first, so that the two never overlap
            out[i : i + len(p)] = p.clone() if used else p
    return out


def _join(parts: Sequence[Any], n: int, recorded: bool) -> Any:
    """Blocks of a result joined along the batch axis: copied into one new tensor (as
    fast again as ``torch.cat``), or concatenated when autograd records them."""
    if recorded:
        return sys.modules["torch"].cat(parts)
    first = parts[0]
    out = first.new_empty((n, *first.shape[1:]))
    i = 0
    for p in parts:
        out[i : i + len(p)] = p
        i += len(p)
    return out


#: PyTorch constants by (value, dtype, device): see :meth:`GenericOps.const`.
_TORCH_CONSTS: dict[tuple[Any, Any, Any], Any] = {}


class GenericOps:
    """Operations on the arrays of one array-API namespace, one dtype and one device.

    The elementary functions of :class:`ArrayOps`, with Python numbers accepted wherever
    an array is, plus the adapters the formulas need (``stack``, ``assemble``, ``cols``)
    and the record of value checks made under tracing (``bad``, see :meth:`refuse`).
    """

    def __init__(self, xp: Any, dtype: Any, device: Any, traced: bool) -> None:
        self.xp, self.dtype, self.device, self.traced = xp, dtype, device, traced
        self.torch = not traced and xp.__name__.endswith("torch")
        self.numpy_backed = xp.__name__.split(".")[-1] in ("numpy", "array_api_strict")
        self.bad: Any = None
        self.sqrt, self.cos, self.sin, self.atan2 = xp.sqrt, xp.cos, xp.sin, xp.atan2
        self.abs, self.maximum, self.hypot = xp.abs, xp.maximum, xp.hypot

    def quiet(self, **kw: Any) -> Any:
        """``np.errstate(**kw)`` for namespaces computed by NumPy (array-api-strict), a
        null context for the others (and ``torch.compile`` cannot trace ``errstate``)."""
        return np.errstate(**kw) if self.numpy_backed else contextlib.nullcontext()

    def const(self, v: Any) -> Any:
        """``v`` as an array of this dtype and device (arrays pass through). PyTorch's
        0-d constants are made once per value, dtype and device (each costs a few
        microseconds to make, and the formulas use a handful of values over and over)."""
        if not isinstance(v, (int, float)):
            return v
        if self.torch:
            key = (v, self.dtype, self.device)
            c = _TORCH_CONSTS.get(key)
            if c is None:
                c = _TORCH_CONSTS[key] = self.xp.asarray(v, dtype=self.dtype, device=self.device)
            return c
        return self.xp.asarray(v, dtype=self.dtype, device=self.device)

    def where(self, cond: Any, a: Any, b: Any) -> Any:
        return self.xp.where(cond, self.const(a), self.const(b))

    @staticmethod
    def stop(x: Any) -> Any:
        """``x`` cut from automatic differentiation (``detach`` on PyTorch,
        ``lax.stop_gradient`` on JAX; unchanged on libraries without autodiff)."""
        lib = library(x)
        if lib == "torch":
            return x.detach()
        if lib == "jax":  # a JAX array: jax is imported
            return sys.modules["jax"].lax.stop_gradient(x)
        return x

    @staticmethod
    def keep(x: Any) -> Any:
        """``x``, computed once: under ``jax.jit`` an optimisation barrier, so that XLA
        does not compute ``x`` again inside every fused consumer (``x`` elsewhere)."""
        if library(x) == "jax":
            return sys.modules["jax"].lax.optimization_barrier(x)
        return x

    def inv_norm(self, n2: Any) -> Any:
        """``1 / sqrt(n2)``, exactly 1 where ``n2`` is 1 to 4 eps (a unit input kept as is),
        with the derivative of ``1 / sqrt(n2)`` there too (not the snapped constant's 0)."""
        g = 1.0 / self.sqrt(n2)
        tol = 4.0 * float(self.xp.finfo(self.dtype).eps)
        return self.where(self.abs(n2 - 1.0) <= tol, 1.0 + (g - self.stop(g)), g)

    def wrap(self, a: Any) -> Any:
        a = self.where(a > PI, a - TWO_PI, a)
        return self.where(a <= -PI, a + TWO_PI, a)

    def polar(self, y: Any, x: Any, tol: float) -> tuple[Any, Any, Any, Any, Any]:
        """As :class:`ScalarOps`; the radius from its square, the double where at 0 (the
        radius 0 there)."""
        n2 = x * x + y * y
        small = n2 <= tol * tol
        n = self.sqrt(self.where(small, 1.0, n2))
        return (
            self.where(small, 0.0, n),
            self.where(small, 1.0, x / n),
            self.where(small, 0.0, y / n),
            self.where(small, 0.0, y),
            self.where(small, 1.0, x),
        )

    def stack(self, entries: Sequence[Any], axis: int = -1) -> Any:
        """Stack entries (arrays that broadcast, or Python numbers) along a new last axis."""
        xp = self.xp
        arrays = [e for e in entries if not isinstance(e, (int, float))]
        shape = xp.broadcast_arrays(*arrays)[0].shape if len(arrays) > 1 else arrays[0].shape
        full = [
            xp.full(shape, e, dtype=self.dtype, device=self.device)
            if isinstance(e, (int, float))
            else xp.broadcast_to(e, shape)
            for e in entries
        ]
        dest = _Dest.local
        rows = None if dest is None else getattr(dest, "rows", None)
        if (
            rows is not None
            and axis == -1
            and tuple(rows.shape) == (*shape, len(full))
            and rows.dtype == self.dtype
        ):
            dest.rows, dest.used = None, True
            if len(full) <= 9:
                # NumPy interleaves a few entries two to four times as fast as torch.stack
                # (its strided writes); the views share the tensors' memory, nothing records
                # gradients here (see generic_blocks)
                np.stack([e.numpy() for e in full], axis=-1, out=rows.numpy())
                return rows
            return sys.modules["torch"].stack(full, dim=-1, out=rows)
        return xp.stack(full, axis=axis)

    def assemble(self, entries: Sequence[Any], n: int) -> Any:
        """An ``(..., n, n)`` array from its ``n * n`` entries in row-major order."""
        s = self.stack(entries)
        return self.xp.reshape(s, (*s.shape[:-1], n, n))

    def matrix(self, e: Sequence[Any], hom: bool) -> Any:
        """Nine rotation entries as ``(..., 3, 3)``, or with ``hom`` as ``(..., 4, 4)``
        with zero translation, NaN where a traced check refused (:meth:`out`)."""
        if hom:
            e = (*e[0:3], 0.0, *e[3:6], 0.0, *e[6:9], 0.0, 0.0, 0.0, 0.0, 1.0)
        return self.out(self.assemble(e, 4 if hom else 3), 2)

    def refuse(self, bad: Any, message: str) -> None:
        """A failed value check: ``ValueError`` (with the first batch index) on an eager
        array; under tracing, ``bad`` is kept so that :meth:`out` puts NaN there (also
        when only ``bad`` is traced: a concrete array closed over by ``jax.jit``)."""
        if self.traced or tracing(bad):
            self.bad = bad if self.bad is None else (self.bad | bad)
            return
        xp = self.xp
        if bool(xp.any(bad)):
            idx = ""
            if bad.ndim:
                first = [int(i[0]) for i in xp.nonzero(bad)]
                idx = f" (at batch index {tuple(first)})"
            raise ValueError(message + idx)

    def refuse_zero(self, n2: Any, message: str) -> Any:
        """:meth:`refuse` where ``n2`` (a norm or a squared norm) is 0, and ``n2`` back, with 1 in
        the refused entries under tracing so that nothing divides by zero (eagerly a
        refusal has raised: nothing to replace, and no ``where`` to pay for)."""
        bad = n2 == 0.0
        self.refuse(bad, message)
        if self.traced or tracing(bad):
            return self.where(bad, 1.0, n2)
        return n2

    def _in_range(self, n2: Any, tiny: float) -> bool:
        """Eagerly: whether every ``n2`` is at least ``tiny`` and finite (not NaN),
        by one reduction (PyTorch: ``aminmax``, one pass; elsewhere the minimum of
        ``n2 + 0 n2``, NaN exactly where ``n2`` is NaN or infinite)."""
        if self.torch and n2.ndim:
            lo, hi = sys.modules["torch"].aminmax(self.stop(n2))
            return bool((lo >= tiny) & (hi < math.inf))
        with self.quiet(invalid="ignore"):
            m = self.xp.min(n2 + self.stop(n2) * 0.0) if n2.ndim else n2 + 0.0 * n2
        return bool(m >= tiny)

    def scale_free(
        self,
        c: list[Any],
        n2: Any,
        a: Any,
        k: int,
        name: str,
        zero: str | None,
        carried: bool = False,
    ) -> tuple[list[Any], Any, Any]:
        """For a formula that does not depend on the norm of the vector ``c`` (the entries
        of the poses of ``a``, ``k`` trailing dimensions; ``n2 = |c|²``): ``c`` and
        ``n2`` rescaled by ``max |cᵢ|`` where ``n2`` would overflow or is not a normal
        number (as :func:`scaled` does on NumPy), and the scale ``m`` (``c = m c'``; 1
        where nothing was done), zero vectors refused with ``zero`` (kept with None),
        NaN and infinity refused. The scale is cut from the gradient (a constant factor:
        formulas in ``m`` and ``c'`` keep their derivatives). Eagerly one reduction tells
        that nothing needs doing (:meth:`_in_range`).

        ``carried``: ``c`` is the whole last axis of ``a`` (``k = 1``), and the caller's
        formula divides every output entry by ``n2`` (or its root), so that under tracing a
        zero, NaN or infinite vector makes all its outputs NaN by itself (a rescaled
        infinity is NaN): no refusal mask is then kept (it would cost a quarter of
        ``q2r``'s time under ``jax.jit``), and the scale is not returned (None)."""
        xp = self.xp
        tiny = float(xp.finfo(self.dtype).smallest_normal)
        traced = self.traced or tracing(n2)
        if not traced and self._in_range(n2, tiny):
            return c, n2, 1.0
        if not (traced and carried):
            self.refuse_nonfinite(a, k, name)
        if traced and library(n2) == "jax":
            # under jax.jit the rescaling runs only for a batch that needs it (lax.cond
            # on one reduction; under vmap both branches, as where would)
            c, n2, f = self._rescaled_jax(c, n2, tiny, a if carried else None)
        else:
            c, n2, f = self._rescaled(c, n2, tiny)
        if zero is None or (traced and carried):
            return c, n2, f
        return c, self.refuse_zero(n2, zero), f

    def _rescaled_jax(
        self, c: list[Any], n2: Any, tiny: float, a: Any
    ) -> tuple[list[Any], Any, Any]:
        """:meth:`_rescaled` under ``jax.jit`` in a ``lax.cond``: for a batch that needs
        it. The operands of a cond are materialised: with ``a`` (``c`` its last axis) the
        cond takes and returns the array read, which costs nothing when no pose needs
        rescaling, and ``c`` and ``n2`` are computed again from what it returns (the
        columns as operands cost as much as the whole formula); no scale is returned."""
        lax = sys.modules["jax"].lax
        ok = self.xp.all((n2 >= tiny) & (n2 < math.inf))
        if a is None:
            return lax.cond(
                ok,
                lambda c, n2: (c, n2, self.xp.ones_like(n2)),
                lambda c, n2: self._rescaled(c, n2, tiny),
                c,
                n2,
            )
        n = len(c)

        def rescaled(a: Any) -> Any:
            c2, _, _ = self._rescaled([a[..., i] for i in range(n)], n2_of(a), tiny)
            return self.stack(c2)

        def n2_of(a: Any) -> Any:
            s = a[..., 0] * a[..., 0]
            for i in range(1, n):
                s = s + a[..., i] * a[..., i]
            return s

        a = lax.cond(ok, lambda a: a, rescaled, a)
        return [a[..., i] for i in range(n)], n2_of(a), None

    def _rescaled(self, c: list[Any], n2: Any, tiny: float) -> tuple[list[Any], Any, Any]:
        """:meth:`scale_free`'s arithmetic: ``c / m``, its squared norm, and ``m``."""
        big = self.maximum(
            self.maximum(self.abs(c[0]), self.abs(c[1])),
            self.maximum(self.abs(c[2]), self.abs(c[-1])),
        )
        for e in c[3:-1]:
            big = self.maximum(big, self.abs(e))
        f = self.keep(
            self.stop(self.where(((n2 < tiny) | (n2 == math.inf)) & (big > 0.0), big, 1.0))
        )
        c = [e / f for e in c]
        n2 = c[0] * c[0]
        for e in c[1:]:
            n2 = n2 + e * e
        return c, n2, f

    def finite_out(self, result: Any, trailing: int, inputs: Sequence[tuple[Any, int, str]]) -> Any:
        """:meth:`out` of a ``result`` computed from ``inputs`` read with ``finite=False``
        (each ``(array, trailing dimensions, name)``), by arithmetic that carries NaN and
        infinity from any input entry to the result: eagerly the result alone is tested
        (one sum), and the inputs only when it is not finite, to name the one refused."""
        if not (self.traced or tracing(result)):
            with self.quiet(invalid="ignore"):
                z = self.xp.sum(self.stop(result) * 0.0)
            if not bool(self.xp.isnan(z)):
                return result
        for a, k, name in inputs:
            self.refuse_nonfinite(a, k, name)
        return self.out(result, trailing)

    def nonfinite(self, a: Any, k: int) -> Any:
        """Where a pose of ``a`` (``k`` trailing dimensions) holds NaN or infinity:
        ``x * 0`` is NaN exactly for those, and a sum keeps the NaN (two passes over the
        data, where ``isfinite`` and ``all`` make five)."""
        with self.quiet(invalid="ignore"):
            z = self.stop(a) * 0.0
        return self.xp.isnan(self.xp.sum(z, axis=tuple(range(-k, 0))) if k else z)

    def refuse_nonfinite(self, a: Any, k: int, name: str) -> None:
        """:meth:`refuse` of the poses of ``a`` with NaN or infinity. Eagerly, one sum of
        the whole array answers first, and the poses are located only when it is NaN."""
        message = f"{name}: expected finite numbers, got NaN or infinity"
        if self.traced or tracing(a):
            self.refuse(self.nonfinite(a, k), message)
            return
        with self.quiet(invalid="ignore"):
            z = self.xp.isnan(self.xp.sum(self.stop(a) * 0.0))
        # under jax.jit, arithmetic on a concrete array closed over is traced all the same
        if tracing(z) or bool(z):
            self.refuse(self.nonfinite(a, k), message)

    def merge(self, other: GenericOps) -> None:
        """Take over the traced refusals of the ops of another argument."""
        if other.bad is not None:
            self.bad = other.bad if self.bad is None else (self.bad | other.bad)
        self.traced = self.traced or other.traced

    def reduce(self, shape: tuple[int, ...], axes: tuple[int, ...]) -> None:
        """For a reduction over ``axes`` of a batch of ``shape`` (means): a traced refusal
        of any pose reduced makes the whole reduced output NaN."""
        if self.bad is not None:
            self.bad = self.xp.any(self.xp.broadcast_to(self.bad, shape), axis=axes)

    def fold(self, f: Any) -> Any:
        """A per-pose quantity ``f`` (batch shape) with NaN in the poses a traced value
        check refused, and nothing left for :meth:`out` to mark: for a caller whose result
        is NaN wherever ``f`` is (a factor of every entry). Under ``jax.jit`` the check
        then runs in the pass that makes ``f``, not in a pass of its own."""
        if self.bad is None:
            return f
        f, self.bad = self.where(self.bad, math.nan, f), None
        return f

    def out(self, result: Any, trailing: int) -> Any:
        """``result`` with NaN in the poses a traced value check refused."""
        if self.bad is None:
            return result
        # kept: XLA would otherwise compute the checks again for every entry of the result
        mask = self.xp.reshape(self.keep(self.bad), (*self.bad.shape, *(1,) * trailing))
        return self.where(mask, math.nan, result)


def generic_in(
    x: Any, xp: Any, name: str, trailing: tuple[int, ...], finite: bool = True
) -> tuple[Any, GenericOps]:
    """``x`` (an array of namespace ``xp``) as a real floating array with the trailing
    shape ``trailing``, and the :class:`GenericOps` of its dtype and device.

    Integers become float64; booleans and complex numbers are a ``TypeError``; a wrong
    shape is a ``ValueError`` (both always raised, traced or not); with ``finite``, NaN
    or infinity is refused by :meth:`GenericOps.refuse`.
    """
    from array_api_compat import device as device_of

    a = x if hasattr(x, "__array_namespace__") or library(x) in ("torch", "cupy") else xp.asarray(x)
    if xp.isdtype(a.dtype, "integral"):
        a = xp.astype(a, xp.float64)
    elif not xp.isdtype(a.dtype, "real floating"):
        raise TypeError(f"{name}: expected real numbers, got an array of dtype {a.dtype}")
    k = len(trailing)
    if a.ndim < k or tuple(a.shape[a.ndim - k :]) != trailing:
        expected = "(..., " + ", ".join(str(n) for n in trailing) + ")"
        raise ValueError(f"{name}: expected shape {expected}, got shape {tuple(a.shape)}")
    traced = tracing(a)
    if k == 2 and not traced and library(a) == "torch":  # matrices (vectors: no gain)
        a = planar(a, k)
    ops = GenericOps(xp, a.dtype, device_of(a), traced)
    if finite:
        ops.refuse_nonfinite(a, k, name)
    return a, ops


#: Batches of at least this many poses are laid out component-first (:func:`planar`).
PLANAR_MIN = 512


def planar(a: Any, k: int) -> Any:
    """A torch tensor ``a`` with its ``k`` trailing (pose) dimensions laid out outermost in
    memory, same shape and values: each entry ``a[..., i, j]`` is then a contiguous array
    of the batch shape, and PyTorch's elementwise kernels on entries run at full speed
    (about nine times faster than on the strided views of a row-major batch). One copy,
    skipped for small batches and for a layout that is planar already."""
    nd = a.ndim
    batch = nd - k
    if batch == 0 or math.prod(a.shape[:batch]) < PLANAR_MIN:
        return a
    perm = (*range(batch, nd), *range(batch))
    moved = a.permute(perm)
    if moved.is_contiguous():
        return a
    back = sorted(range(nd), key=perm.__getitem__)
    return moved.contiguous().permute(back)
