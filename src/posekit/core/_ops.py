"""Elementwise operations shared by the single-pose and the batched paths.

Each formula in posekit is written once, as arithmetic on matrix or vector *entries*.
The entries are Python floats on the single-pose fast path and NumPy arrays on the batched
path; the few non-arithmetic operations (trigonometry, ``where``) come from one of the two
namespaces below, so that the same formula serves both without being kept in step by hand.
"""

from __future__ import annotations

import functools
import math
import sys
from collections.abc import Callable, Sequence
from operator import mul
from types import SimpleNamespace
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

from .._checks import FloatArray, ForeignArray, as_real, fast_floats, raise_where
from .._checks.poses import fast_tol, rotation_block, single_rotation_ok
from . import _kernels

if TYPE_CHECKING:
    from ._generic import GenericOps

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


def _polar_scalar(y: float, x: float, tol: float) -> tuple[float, float, float, float, float]:
    n = math.hypot(x, y)
    if n <= tol:
        return n, 1.0, 0.0, 0.0, 1.0
    return n, x / n, y / n, y, x


def _polar_array(y: Any, x: Any, tol: float) -> tuple[Any, Any, Any, Any, Any]:
    n = np.hypot(x, y)
    small = n <= tol
    safe = np.where(small, 1.0, n)
    c, s = np.where(small, 1.0, x / safe), np.where(small, 0.0, y / safe)
    return n, c, s, np.where(small, 0.0, y), np.where(small, 1.0, x)


def _where_scalar(cond: Any, a: Any, b: Any) -> Any:
    return a if cond else b


#: Operations on Python floats, for the single-pose fast path: a namespace of plain
#: functions (a class of static methods would cost about 60 ns more a call of a math
#: builtin, which the fast paths feel). Besides the elementary functions (``fmod`` exact,
#: ``rint`` rounding ties to even): ``wrap(a)`` maps an angle in (-3π, 3π] into (-π, π];
#: ``polar(y, x, tol)`` gives ``(r, cos θ, sin θ, y', x')`` of the point (x, y) at angle θ,
#: with ``θ = atan2(y', x')`` (the point itself: its angle is left to the caller, which may
#: compute it later, with other angles), and ``(r, 1, 0, 0, 1)`` where ``r <= tol``
#: (θ = 0); ``where(cond, a, b)`` is ``a if cond else b``.
ScalarOps = SimpleNamespace(
    atan2=math.atan2,
    hypot=math.hypot,
    sqrt=math.sqrt,
    cos=math.cos,
    sin=math.sin,
    fmod=math.fmod,
    rint=_rint_scalar,
    wrap=_wrap_scalar,
    polar=_polar_scalar,
    where=_where_scalar,
)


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


def fast_entries(m: object, check: object, atol: object) -> list[float] | None:
    """The nine rotation entries of a single float64 3x3 or 4x4 array, if the single-pose
    fast path may take them, else None.

    This is the gate of the fast path: the entries come back when they are finite and
    ``check`` is False, or ``check`` is True and they make a rotation to within ``atol``
    (default :data:`~posekit._checks.poses.ATOL64`). Anything it does not handle cheaply
    (other types, dtypes, shapes, non-finite entries, a failed test, a ``check`` that is
    not a bool, a bad ``atol``) gives None, and the caller takes the validated batched
    path, which says what is wrong. The rotation test needs no finiteness test of its own:
    a NaN or infinite entry fails the norm test of its column.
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
        r = rotation_block(t)
    else:
        return None
    tol = fast_tol(atol)
    if tol is None:
        return None
    if check is True:
        return r if single_rotation_ok(r, tol) else None
    if check is False and math.isfinite(sum(r)):
        return r
    return None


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


def single_entries(m: object, *sizes: int) -> list[float] | None:
    """The entries, row-major, of a single finite float64 ``(n, n)`` ndarray with ``n`` one
    of ``sizes``, else None (the gate of the matrix-input fast paths; anything else takes
    the validated path). The length of the list tells ``n``."""
    if type(m) is not np.ndarray or m.dtype is not F64:
        return None
    shape = m.shape
    if len(shape) != 2 or shape[0] != shape[1] or shape[0] not in sizes:
        return None
    e: list[float] = m.ravel().tolist()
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


def unit_single(c: list[float]) -> list[float] | None:
    """The components of ``c / |c|`` for one vector of floats, scale-safe (as
    :func:`unit_rows`, to the same bits), or None for a zero vector (the caller's validated
    path then says so)."""
    u, n2, _ = scaled(c, None)
    if n2 == 0.0:
        return None
    n = math.sqrt(n2)
    return [x / n for x in u]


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
    split = split_plan(args, trails, n, lambda a: type(a) is np.ndarray)
    if split is None:
        return f(*args, **kwargs)
    try:
        return _by_blocks(f, args, split, n, kwargs)
    except ForeignArray:
        raise
    except (ValueError, TypeError):
        return f(*args, **kwargs)


def split_plan(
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
    ``TypeError`` of :func:`foreign`. Plain PyTorch CPU tensors that need no gradient
    take the NumPy path (:mod:`posekit.core._torch_cpu`)."""
    xp = foreign((*args, *kwargs.values()))
    if xp is LAZY:
        return lazy(wrapper, *args, **kwargs)
    if xp is None:
        raise exc
    if xp.__name__.endswith("torch"):
        from . import _torch_cpu

        if _torch_cpu.takes(args, kwargs):
            return _torch_cpu.run(wrapper, args, kwargs)
    if trails is not None:
        from ._generic import generic_blocks

        return generic_blocks(generic, xp, args, kwargs, trails)
    return generic(xp, *args, **kwargs)


def any_args(*args: Any, **kwargs: Any) -> bool:
    """The ``kernel`` test of :func:`blockwise` for functions whose kernel takes any call."""
    return True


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


# -- other array libraries -------------------------------------------------------------
#
# Arrays that are not NumPy's (torch, JAX, CuPy, array-api-strict, ...) take the generic
# path: :func:`foreign` finds their namespace (array-api-compat, imported only then), a
# :class:`~posekit.core._generic.GenericOps` built from it (that module too is imported
# only then) computes the same formulas, and the input adapters read and assemble arrays
# without in-place writes, fancy indexing or a Python branch on array values. NumPy
# arrays, Python numbers and sequences never come here. A Dask branch belongs in
# :func:`dispatch`, where the namespace is known.

#: Types that always take today's NumPy paths (checked before anything else).
_NATIVE = frozenset(
    {np.ndarray, float, int, bool, list, tuple, str, type(None), np.float64, np.float32}
)


def library(x: object) -> str:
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
    if any(type(a) not in _NATIVE and library(a) == "dask" for a in args):
        return _lazy_or_mix(args)
    arrays = [
        a
        for a in args
        if type(a) not in _NATIVE
        and not isinstance(a, (np.ndarray, np.generic))
        and hasattr(a, "__array_namespace__") | (library(a) in ("torch", "cupy"))
    ]
    if not arrays:
        return None
    libs = {library(a) for a in arrays}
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


#: What :func:`foreign` gives for dask arrays: map the NumPy function over blocks (and
#: :func:`other` for plain PyTorch CPU tensors: run the NumPy function on them).
LAZY = "dask"


def _lazy_or_mix(args: Sequence[Any]) -> str:
    libs = {library(a) for a in args if type(a) not in _NATIVE and hasattr(a, "shape")}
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
    blocks are ``f`` of NumPy blocks (see :mod:`posekit.core._dask`, imported only now).
    With plain PyTorch CPU tensors instead (:func:`other`): ``f`` on them as NumPy arrays,
    at once (:func:`posekit.core._torch_cpu.run`)."""
    torch = sys.modules.get("torch")
    if torch is not None and any(isinstance(a, torch.Tensor) for a in (*args, *kwargs.values())):
        from . import _torch_cpu

        return _torch_cpu.run(f, args, kwargs)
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


def generic_in(
    x: Any, xp: Any, name: str, trailing: tuple[int, ...], finite: bool = True
) -> tuple[Any, GenericOps]:
    """``x`` (an array of namespace ``xp``) read by :func:`posekit.core._generic.generic_in`
    (the same arguments), which this imports with the first call: the NumPy path never
    loads the generic one."""
    from ._generic import generic_in as read

    return read(x, xp, name, trailing, finite)


def cols(a: Any, n: int) -> list[Any]:
    """The ``n`` components along the last axis of ``a``."""
    return [a[..., k] for k in range(n)]


def other(*args: Any) -> Any:
    """:func:`foreign` of ``args`` when one of them is not of a NumPy-path type, else None:
    the test a public function makes, inline, after its single-pose fast path. Plain
    PyTorch CPU tensors that need no gradient give :data:`LAZY` too: :func:`lazy` then
    runs the NumPy function on them (:mod:`posekit.core._torch_cpu`)."""
    for a in args:
        if type(a) not in _NATIVE:
            xp = foreign(args)
            if xp is not None and xp is not LAZY and xp.__name__.endswith("torch"):
                from . import _torch_cpu

                return LAZY if _torch_cpu.takes(args, {}) else xp
            return xp
    return None


def eager_other(*args: Any) -> Any:
    """:func:`other` for callers with no lazy path (the classes): the namespace (PyTorch
    tensors too), None for Dask arrays, which then meet the NumPy path's refusal
    ("compute first")."""
    for a in args:
        if type(a) not in _NATIVE:
            return eager_foreign(args)
    return None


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
