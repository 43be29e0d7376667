"""Elementwise operations shared by the single-pose and the batched paths.

Each formula in posekit is written once, as arithmetic on matrix or vector *entries*.
The entries are Python floats on the single-pose fast path and NumPy arrays on the batched
path; the few non-arithmetic operations (trigonometry, ``where``) come from one of the two
namespaces below, so that the same formula serves both without being kept in step by hand.
"""

from __future__ import annotations

import contextlib
import functools
import math
import sys
from collections.abc import Callable, Sequence
from operator import mul
from typing import Any, TypeVar

import numpy as np

from .._checks import FloatArray, ForeignArray, as_real, fast_floats, raise_where
from . import _kernels

PI = math.pi
TWO_PI = 2.0 * math.pi
F64 = np.dtype(np.float64)


def _wrap_scalar(a: float) -> float:
    if a > PI:
        return a - TWO_PI
    if a <= -PI:
        return a + TWO_PI
    return a


def _wrap_array(a: Any) -> Any:
    a = np.where(a > PI, a - TWO_PI, a)
    return np.where(a <= -PI, a + TWO_PI, a)


def _rint_scalar(a: float) -> float:
    return float(round(a))  # ties to even, as np.rint


def _polar_scalar(y: float, x: float, tol: float) -> tuple[float, float, float, float]:
    n = math.hypot(x, y)
    if n <= tol:
        return n, 0.0, 1.0, 0.0
    a = math.atan2(y, x)
    return n, (PI if a <= -PI else a), x / n, y / n


def _polar_array(y: Any, x: Any, tol: float) -> tuple[Any, Any, Any, Any]:
    n = np.hypot(x, y)
    small = n <= tol
    safe = np.where(small, 1.0, n)
    a = np.where(small, 0.0, np.arctan2(y, x))
    a = np.where(a <= -PI, PI, a)
    return n, a, np.where(small, 1.0, x / safe), np.where(small, 0.0, y / safe)


class ScalarOps:
    """Operations on Python floats, for the single-pose fast path.

    Besides the elementary functions (``fmod`` exact, ``rint`` rounding ties to even):
    ``wrap(a)`` maps an angle in (-3π, 3π] into
    (-π, π]; ``polar(y, x, tol)`` gives ``(r, θ, cos θ, sin θ)`` of the point (x, y) with
    θ in (-π, π], and ``(r, 0, 1, 0)`` where ``r <= tol``.
    """

    atan2 = staticmethod(math.atan2)
    hypot = staticmethod(math.hypot)
    sqrt = staticmethod(math.sqrt)
    cos = staticmethod(math.cos)
    sin = staticmethod(math.sin)
    fmod = staticmethod(math.fmod)
    rint = staticmethod(_rint_scalar)

    wrap = staticmethod(_wrap_scalar)
    polar = staticmethod(_polar_scalar)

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
    fmod = staticmethod(np.fmod)
    rint = staticmethod(np.rint)
    where = staticmethod(np.where)
    wrap = staticmethod(_wrap_array)
    polar = staticmethod(_polar_array)


#: The namespace a formula computes with: :class:`ScalarOps` or :class:`ArrayOps`.
Ops = Any


def assemble(
    entries: Sequence[Any], batch: tuple[int, ...] | None, n: int, dtype: Any
) -> FloatArray:
    """Build an ``(*batch, n, n)`` array (or ``(n, n)`` when ``batch`` is None) from entries.

    The entries are in row-major order; on the batched path each may be an array of shape
    ``batch`` or a Python number.
    """
    if batch is None:
        return np.array(entries).reshape(n, n)
    # start from zeros (calloc) and skip the constant zero entries: fewer strided writes
    out = np.zeros((*batch, n * n), dtype=dtype)
    for k, e in enumerate(entries):
        if type(e) is not float or e != 0.0:
            out[..., k] = e
    return out.reshape((*batch, n, n))


def stack_last(entries: Sequence[Any], batch: tuple[int, ...] | None, dtype: Any) -> FloatArray:
    """Build an ``(*batch, len(entries))`` array (or a 1-D array when ``batch`` is None)."""
    if batch is None:
        return np.array(entries)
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
    if type(m) is not np.ndarray or m.dtype is not F64:
        return None
    shape = m.shape
    if shape == (3, 3):
        r: list[float] = m.ravel().tolist()
    elif shape == (4, 4):
        t = m.ravel().tolist()
        if not math.isfinite(sum(t)):
            return None
        return [t[0], t[1], t[2], t[4], t[5], t[6], t[8], t[9], t[10]]
    else:
        return None
    if not math.isfinite(sum(r)):
        return None
    return r


def single_vector(v: object, n: int) -> list[float] | None:
    """The ``n`` entries of a single finite float vector (ndarray, list or tuple), else None."""
    t = type(v)
    if t is np.ndarray:
        if v.shape != (n,) or v.dtype is not F64:  # type: ignore[attr-defined]
            return None
        e: list[float] = v.tolist()  # type: ignore[attr-defined]
    elif (t is list or t is tuple) and len(v) == n:  # type: ignore[arg-type]
        f = fast_floats(v)
        if f is None:
            return None
        e = f
    else:
        return None
    if not math.isfinite(sum(e)):
        return None
    return e


_SAFE_SQUARES = {np.dtype(np.float64): (1e-280, 1e280), np.dtype(np.float32): (1e-30, 1e30)}


def scaled(c: Sequence[Any], batch: tuple[int, ...] | None) -> tuple[list[Any], Any, Any]:
    """Components rescaled so that their squared norm neither underflows nor overflows.

    Returns ``(c', n2, m)`` with ``c = m c'`` and ``n2 = |c'|²``; ``m`` is 1 wherever the
    squared norm of ``c`` is safely representable (and for zero vectors), so the common
    case costs one range check. Scale-invariant formulas use ``c'`` and ``n2``; norms are
    ``m sqrt(n2)``.
    """
    if batch is None:
        n2 = sum(map(mul, c, c))
        if 1e-280 <= n2 <= 1e280 or not any(c):
            return list(c), n2, 1.0
        m = max(abs(x) for x in c)
        u = [x / m for x in c]
        return u, sum(x * x for x in u), m
    with np.errstate(over="ignore"):
        n2 = sum(x * x for x in c)
    lo, hi = _SAFE_SQUARES.get(np.asarray(n2).dtype, (1e-280, 1e280))
    bad = ~((n2 >= lo) & (n2 <= hi))
    if not np.any(bad):
        return list(c), n2, 1.0
    m = np.abs(c[0])
    for x in c[1:]:
        m = np.maximum(m, np.abs(x))
    m = np.where(bad & (m > 0.0), m, 1.0)
    u = [x / m for x in c]
    return u, sum(x * x for x in u), m


_F = TypeVar("_F", bound=Callable[..., Any])


def unit_rows(v: FloatArray, name: str, noun: str = "vector") -> list[Any]:
    """The components of ``v / |v|`` for vectors ``(..., 3)``, scale-safe (:func:`scaled`).

    Raises ``ValueError`` naming ``name`` (a non-zero ``noun`` expected) for a zero vector,
    with its batch index.
    """
    c, n2, _ = scaled([v[..., k] for k in range(3)], v.shape[:-1])
    raise_where(n2 == 0.0, f"{name}: expected a non-zero {noun}, got a zero vector")
    n = np.sqrt(n2)
    return [x / n for x in c]


def as_points(x: object, name: str) -> FloatArray:
    """``x`` as points given as rows, shape ``(..., 3)``; points given as columns,
    ``(3, N)`` with N != 3, get an error that says so."""
    a = as_real(x, name)
    if a.ndim >= 1 and a.shape[-1] == 3:
        return a
    hint = ""
    if a.ndim >= 2 and a.shape[-2] == 3:
        hint = f"; points are rows: pass {name}.T"
    raise ValueError(f"{name}: expected shape (..., 3), got shape {tuple(a.shape)}{hint}")


def row_norms(v: FloatArray) -> Any:
    """``|v|`` for vectors ``(..., 3)``, scale-safe (:func:`scaled`), shape ``(...)``."""
    _, n2, m = scaled([v[..., k] for k in range(3)], v.shape[:-1])
    return m * np.sqrt(n2)


#: Batches longer than this are evaluated in blocks of ``BLOCK`` poses, so that each
#: formula's temporaries stay in cache and the peak memory stays near the output's size.
BLOCK = 8192


def blockwise(
    trails: tuple[int | None, ...],
    generic: Callable[..., Any] | None = None,
    kernel: Callable[..., bool] | None = None,
) -> Callable[[_F], _F]:
    """Evaluate a batched function in blocks of :data:`BLOCK` poses along one batch axis.

    ``trails[k]`` is the number of trailing (non-batch) dimensions of positional argument
    k, None for an argument that is not an array (the first array argument decides).
    Only flat batches are split: every array argument has at most one batch dimension
    and those present have the same length N > 2 BLOCK; anything else, and keyword
    arguments, pass through unchanged, so the result is the unblocked one. An error raised
    in a block is raised again from the whole input, so its message names the right batch
    index. The loop runs over blocks, never over poses.

    With ``generic``, calls with non-NumPy arrays go to ``generic(xp, *args, **kwargs)``,
    as :func:`dispatch` sends them (one wrapper instead of two on the NumPy path): the
    NumPy path runs first and an input adapter stops it with
    :class:`~posekit._checks.ForeignArray`, so NumPy calls pay no type test.
    With ``kernel`` (a test of the arguments, such as :func:`same_batch`), a batch that
    passes it and takes the compiled kernels (:func:`_kernels.takes`) goes whole to ``f``,
    which hands it to its kernel.
    """

    def decorate(f: _F) -> _F:
        ref = next(k for k, t in enumerate(trails) if t is not None)
        lead = trails[ref] + 1  # type: ignore[operator]

        @functools.wraps(f)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            try:
                x = args[ref] if len(args) > ref else None
                if type(x) is not np.ndarray or x.ndim != lead or len(x) <= 2 * BLOCK:
                    return f(*args, **kwargs)
                if kernel is not None and _kernels.takes(x) and kernel(*args, **kwargs):
                    return f(*args, **kwargs)
                return _blocked(f, trails, args, kwargs, len(x))
            except ForeignArray as exc:
                if generic is None:
                    raise
                return _elsewhere(exc, wrapper, generic, args, kwargs, trails)

        return wrapper  # type: ignore[return-value]

    return decorate


def _blocked(
    f: Any, trails: tuple[int | None, ...], args: tuple[Any, ...], kwargs: Any, n: int
) -> Any:
    """``f(*args, **kwargs)`` for a flat batch of ``n`` > 2 BLOCK poses, by blocks."""
    split = _split_plan(args, trails, n, lambda a: type(a) is np.ndarray)
    if split is None:
        return f(*args, **kwargs)
    try:
        return _by_blocks(f, args, split, n, kwargs)
    except ForeignArray:
        raise
    except (ValueError, TypeError):
        return f(*args, **kwargs)


def _split_plan(
    args: tuple[Any, ...], trails: tuple[int | None, ...], n: int, ours: Callable[[Any], bool]
) -> list[bool] | None:
    """Which positional arguments a blocked call splits along the batch axis: the arrays
    (``ours``) with one batch dimension of length ``n``; arrays with no batch dimension,
    non-arrays and arguments beyond ``trails`` pass whole. None when an array has another
    batch shape (the call then runs unblocked)."""
    split = []
    for a, t in zip(args, trails, strict=False):
        if t is None or not ours(a) or a.ndim <= t:
            split.append(False)
        elif a.ndim == t + 1 and len(a) == n:
            split.append(True)
        else:
            return None
    return split + [False] * (len(args) - len(split))


def _elsewhere(
    exc: ForeignArray,
    wrapper: Any,
    generic: Callable[..., Any],
    args: Any,
    kwargs: Any,
    trails: tuple[int | None, ...] | None = None,
) -> Any:
    """A call whose NumPy path met an array of another library (:class:`ForeignArray`,
    raised by an input adapter): ``generic(xp, ...)`` with that library's namespace, or
    :func:`lazy` for Dask; a mix of libraries (keyword arguments included) is the
    ``TypeError`` of :func:`foreign`."""
    xp = foreign((*args, *kwargs.values()))
    if xp is LAZY:
        return lazy(wrapper, *args, **kwargs)
    if xp is None:
        raise exc
    if trails is not None:
        return generic_blocks(generic, xp, args, kwargs, trails)
    return generic(xp, *args, **kwargs)


def any_args(*args: Any, **kwargs: Any) -> bool:
    """The ``kernel`` test of :func:`blockwise` for functions whose kernel takes any call."""
    return True


def float64_args(*args: Any, **kwargs: Any) -> bool:
    """The ``kernel`` test of :func:`blockwise` for kernels used on float64 only (the Euler
    angles: on float32, NumPy's vectorised trigonometry is as fast)."""
    return any(type(a) is np.ndarray and a.dtype == F64 for a in args)


def same_batch(a: Any, b: Any, *args: Any, **kwargs: Any) -> bool:
    """The ``kernel`` test of :func:`blockwise` for two arrays with one batch shape and
    dtype (the kernels do not broadcast)."""
    return type(b) is np.ndarray and b.dtype == a.dtype and b.shape[:-1] == a.shape[:-1]


def _by_blocks(f: Any, args: tuple[Any, ...], split: list[bool], n: int, kwargs: Any) -> Any:
    def part(i: int) -> Any:
        sliced = (a[i : i + BLOCK] if s else a for a, s in zip(args, split, strict=True))
        return f(*sliced, **kwargs)

    first = part(0)
    single = not isinstance(first, tuple)
    firsts = (first,) if single else first
    outs = [np.empty((n, *p.shape[1:]), dtype=p.dtype) for p in firsts]
    for o, p in zip(outs, firsts, strict=True):
        o[:BLOCK] = p
    for i in range(BLOCK, n, BLOCK):
        res = part(i)
        for o, p in zip(outs, (res,) if single else res, strict=True):
            o[i : i + BLOCK] = p
    return outs[0] if single else tuple(outs)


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
        _library(x) != "torch"
        or x.ndim != trails[ref] + 1  # type: ignore[union-attr, operator]
        or len(x) <= 2 * TORCH_BLOCK  # type: ignore[arg-type]
        or x.device.type != "cpu"  # type: ignore[union-attr]
        or tracing(x)
    ):
        return generic(xp, *args, **kwargs)
    n = len(x)  # type: ignore[arg-type]
    split = _split_plan(args, trails, n, lambda a: _library(a) == "torch")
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


# -- other array libraries -------------------------------------------------------------
#
# Arrays that are not NumPy's (torch, JAX, CuPy, array-api-strict, ...) take the generic
# path: :func:`foreign` finds their namespace (array-api-compat, imported only then), a
# :class:`GenericOps` built from it computes the same formulas, and the input adapters
# below read and assemble arrays without in-place writes, fancy indexing or a Python
# branch on array values. NumPy arrays, Python numbers and sequences never come here.
# A Dask branch belongs in :func:`dispatch`, where the namespace is known.

#: Types that always take today's NumPy paths (checked before anything else).
_NATIVE = frozenset(
    {np.ndarray, float, int, bool, list, tuple, str, type(None), np.float64, np.float32}
)


def _library(x: object) -> str:
    top = type(x).__module__.split(".")[0]
    return "jax" if top == "jaxlib" else top


def foreign(args: Sequence[Any]) -> Any:
    """The array namespace of the non-NumPy arrays among ``args``, or None for none.

    Raises ``TypeError`` naming both libraries when the arrays come from two (a NumPy
    array beside a torch tensor counts: convert one of them). Dask arrays (beside NumPy
    arrays or alone) give :data:`LAZY`: the caller maps its NumPy function over the blocks
    with :func:`lazy`.
    """
    # numbers and flags are skipped first: torch.compile cannot read a builtin type's module
    if any(type(a) not in _NATIVE and _library(a) == "dask" for a in args):
        return _lazy_or_mix(args)
    arrays = [
        a
        for a in args
        if type(a) not in _NATIVE
        and not isinstance(a, (np.ndarray, np.generic))
        and hasattr(a, "__array_namespace__") | (_library(a) in ("torch", "cupy"))
    ]
    if not arrays:
        return None
    libs = {_library(a) for a in arrays}
    libs |= {"numpy" for a in args if isinstance(a, np.ndarray)}
    if len(libs) > 1:
        raise TypeError(
            "expected arrays from one array library, got a mix of "
            + " and ".join(sorted(libs))
            + "; convert them to one library first"
        )
    try:
        from array_api_compat import array_namespace
    except ImportError:
        lib = next(iter(libs))
        raise ImportError(
            f"posekit needs array-api-compat for {lib} arrays: pip install array-api-compat "
            f"(or the extra, e.g. pip install 'posekit[{lib}]')"
        ) from None
    return array_namespace(*arrays)


#: What :func:`foreign` gives for dask arrays: map the NumPy function over blocks.
LAZY = "dask"


def _lazy_or_mix(args: Sequence[Any]) -> str:
    libs = {_library(a) for a in args if type(a) not in _NATIVE and hasattr(a, "shape")}
    libs -= {"numpy", "dask"}
    if libs:
        raise TypeError(
            "expected arrays from one array library, got a mix of dask and "
            + " and ".join(sorted(libs))
            + "; convert them to one library first"
        )
    return LAZY


def lazy(f: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
    """``f(*args, **kwargs)`` with dask arrays among ``args``: a lazy dask array whose
    blocks are ``f`` of NumPy blocks (see :mod:`posekit.core._dask`, imported only now)."""
    from ._dask import apply

    return apply(f, args, kwargs)


def tracing(x: object) -> bool:
    """Whether ``x`` is being traced (``jax.jit``, ``torch.compile``): its values are
    unknown, so value checks follow the rule of :mod:`posekit._checks`."""
    jax = sys.modules.get("jax")
    if jax is not None and isinstance(x, jax.core.Tracer):
        return True
    torch = sys.modules.get("torch")
    return torch is not None and bool(torch.compiler.is_compiling())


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
        lib = type(x).__module__.partition(".")[0]
        if lib == "torch":
            return x.detach()
        if lib in ("jax", "jaxlib"):  # a JAX array: jax is imported
            return sys.modules["jax"].lax.stop_gradient(x)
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

    def polar(self, y: Any, x: Any, tol: float) -> tuple[Any, Any, Any, Any]:
        """As :class:`ScalarOps`; the radius from its square, the double where at 0."""
        n2 = x * x + y * y
        small = n2 <= tol * tol
        n = self.sqrt(self.where(small, 1.0, n2))
        a = self.where(small, 0.0, self.atan2(self.where(small, 0.0, y), self.where(small, 1.0, x)))
        a = self.where(a <= -PI, PI, a)
        return (
            self.where(small, 0.0, n),
            a,
            self.where(small, 1.0, x / n),
            self.where(small, 0.0, y / n),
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

    def checked_norm2(self, n2: Any, a: Any, k: int, name: str, huge: str) -> Any:
        """The squared norms ``n2`` of the poses of ``a`` (``k`` trailing dimensions, read
        with ``finite=False``), with the value checks of ``a`` made on them: NaN or
        infinity in ``a``, and a norm that overflows (refused with ``huge``). Eagerly one
        reduction answers both (:meth:`_in_range`); the tests that name the poses run
        only when it fails."""
        if not (self.traced or tracing(n2)) and self._in_range(n2, 0.0):
            return n2
        self.refuse_nonfinite(a, k, name)
        self.refuse(n2 == math.inf, huge)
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
        self, c: list[Any], n2: Any, a: Any, k: int, name: str, zero: str | None
    ) -> tuple[list[Any], Any, Any]:
        """For a formula that does not depend on the norm of the vector ``c`` (the entries
        of the poses of ``a``, ``k`` trailing dimensions; ``n2 = |c|²``): ``c`` and
        ``n2`` rescaled by ``max |cᵢ|`` where ``n2`` would overflow or is not a normal
        number (as :func:`scaled` does on NumPy), and the scale ``m`` (``c = m c'``; 1
        where nothing was done), zero vectors refused with ``zero`` (kept with None),
        NaN and infinity refused. The scale is cut from the gradient (a constant factor:
        formulas in ``m`` and ``c'`` keep their derivatives). Eagerly one reduction tells
        that nothing needs doing (:meth:`_in_range`)."""
        xp = self.xp
        tiny = float(xp.finfo(self.dtype).smallest_normal)
        if not (self.traced or tracing(n2)) and self._in_range(n2, tiny):
            return c, n2, 1.0
        self.refuse_nonfinite(a, k, name)
        big = self.maximum(
            self.maximum(self.abs(c[0]), self.abs(c[1])),
            self.maximum(self.abs(c[2]), self.abs(c[-1])),
        )
        for e in c[3:-1]:
            big = self.maximum(big, self.abs(e))
        f = self.stop(self.where(((n2 < tiny) | (n2 == math.inf)) & (big > 0.0), big, 1.0))
        c = [e / f for e in c]
        n2 = c[0] * c[0]
        for e in c[1:]:
            n2 = n2 + e * e
        return c, (n2 if zero is None else self.refuse_zero(n2, zero)), f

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

    def out(self, result: Any, trailing: int) -> Any:
        """``result`` with NaN in the poses a traced value check refused."""
        if self.bad is None:
            return result
        mask = self.xp.reshape(self.bad, (*self.bad.shape, *(1,) * trailing))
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

    a = (
        x
        if hasattr(x, "__array_namespace__") or _library(x) in ("torch", "cupy")
        else xp.asarray(x)
    )
    if xp.isdtype(a.dtype, "integral"):
        a = xp.astype(a, xp.float64)
    elif not xp.isdtype(a.dtype, "real floating"):
        raise TypeError(f"{name}: expected real numbers, got an array of dtype {a.dtype}")
    k = len(trailing)
    if a.ndim < k or tuple(a.shape[a.ndim - k :]) != trailing:
        expected = "(..., " + ", ".join(str(n) for n in trailing) + ")"
        raise ValueError(f"{name}: expected shape {expected}, got shape {tuple(a.shape)}")
    traced = tracing(a)
    if k == 2 and not traced and _library(a) == "torch":  # matrices (vectors: no gain)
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


def cols(a: Any, n: int) -> list[Any]:
    """The ``n`` components along the last axis of ``a``."""
    return [a[..., k] for k in range(n)]


def other(*args: Any) -> Any:
    """:func:`foreign` of ``args`` when one of them is not of a NumPy-path type, else None:
    the test a public function makes, inline, after its single-pose fast path."""
    for a in args:
        if type(a) not in _NATIVE:
            return foreign(args)
    return None


def eager_other(*args: Any) -> Any:
    """:func:`other` for callers with no lazy path (the classes): None for Dask arrays,
    which then meet the NumPy path's refusal ("compute first")."""
    xp = other(*args)
    return None if xp is LAZY else xp


def eager_foreign(args: Sequence[Any]) -> Any:
    """:func:`foreign` for callers with no lazy path: None for Dask arrays (as
    :func:`eager_other`)."""
    xp = foreign(args)
    return None if xp is LAZY else xp


def dispatch(generic: Callable[..., Any]) -> Callable[[_F], _F]:
    """Send calls with non-NumPy arrays to ``generic(xp, *args, **kwargs)``.

    The NumPy path runs first, at no cost: an input adapter that meets an array of
    another library raises :class:`~posekit._checks.ForeignArray` (before converting
    anything), and the call goes to ``generic`` with that library's namespace, keyword
    arguments included. Dask arrays go to :func:`lazy`.
    """

    def decorate(f: _F) -> _F:
        @functools.wraps(f)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            try:
                return f(*args, **kwargs)
            except ForeignArray as exc:
                return _elsewhere(exc, wrapper, generic, args, kwargs)

        return wrapper  # type: ignore[return-value]

    return decorate
