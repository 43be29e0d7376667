"""Compiled kernels (numba) for the NumPy batch paths: when a batch takes them, and the
calls (:mod:`posekit.core._kernel_source` generates and compiles them from the formulas).

Kernels run only on a NumPy array of float64 or float32 with at least :data:`THRESHOLD` poses,
and only if numba is installed (``pip install "posekit[fast]"``); numba is imported
at the first such call. Environment: ``POSEKIT_KERNELS=off`` disables them,
``POSEKIT_KERNELS=always`` uses them from one pose on and requires numba (the test suite's
second run). Value checks: a kernel reports whether any pose fails (not finite, not a
rotation, a quaternion of unsafe norm: a count of such poses, or of the blocks holding
one); if any does, the caller runs the NumPy path, which
raises the error it always raises (or handles the rare case, such as a rescaled norm).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

#: Poses from which a batch takes a compiled kernel. A kernel beats the NumPy path from
#: about 100 poses on, but the first one in a process costs numba's import and the cache's
#: load (about 0.8 s; when it compiles, once per kernel and machine: 1-2 s for most,
#: up to 5-8 s for a threaded Euler-angle loop): only batches this large pay that.
THRESHOLD = 2048
#: Poses from which the kernel's loop runs on numba's threads (``numba.set_num_threads``);
#: measured on 2 shared cores, threads paid nowhere below this and little above.
PARALLEL = 1_000_000

_STATE: dict[str, Any] = {}


def mode() -> str:
    """``POSEKIT_KERNELS``: ``"auto"`` (default), ``"always"`` or ``"off"``."""
    import os

    m = os.environ.get("POSEKIT_KERNELS", "auto").strip().lower()
    return m if m in ("always", "off") else "auto"


def available() -> bool:
    """Whether numba can be imported (looked up once, without importing it)."""
    found = _STATE.get("found")
    if found is None:
        import importlib.util

        found = _STATE["found"] = importlib.util.find_spec("numba") is not None
    return bool(found)


def wanted(n: int) -> bool:
    """Whether a batch of ``n`` poses takes the compiled kernels."""
    m = mode()
    if m == "off":
        return False
    if m == "always":
        if not available():
            raise ImportError(
                "POSEKIT_KERNELS=always needs numba: pip install 'posekit[fast]' "
                "(or unset POSEKIT_KERNELS)"
            )
        return n >= 1
    return n >= THRESHOLD and available()


#: The dtypes the kernels are compiled for.
DTYPES = (np.dtype(np.float64), np.dtype(np.float32))


def takes(x: object) -> bool:
    """Whether the batch ``x`` (the first array argument of a blocked batch function,
    flat: ``(N, ...)``) goes whole to a kernel rather than in blocks."""
    return type(x) is np.ndarray and x.dtype in DTYPES and wanted(len(x))


def _flat(x: object, trailing: tuple[int, ...]) -> Any:
    """``x`` as ``(N, *trailing)`` if it is an ndarray of a kernel dtype and N takes the
    kernels, else None."""
    if type(x) is not np.ndarray or x.dtype not in DTYPES:
        return None
    k = len(trailing)
    if x.ndim <= k or x.shape[x.ndim - k :] != trailing:
        return None
    n = math.prod(x.shape[: x.ndim - k])
    return x.reshape(n, *trailing) if wanted(n) else None


def _flat_c(a: Any) -> Any:
    """The batch ``a`` as one flat C-order array (a view where it can be): the blocked
    kernels read it with constant strides."""
    return np.ascontiguousarray(a).reshape(-1)


def _rotations(R: object, check: object, atol: object) -> Any:
    """A batch of rotations or transforms for a kernel that reads rotations: ``R`` flat as
    ``(N, 3, 3)`` or ``(N, 4, 4)`` and the tolerance of the check, or None (a form, an
    option or a value the NumPy path handles, or raises for)."""
    a = _flat(R, (3, 3))
    if a is None:
        a = _flat(R, (4, 4))
    if a is None or type(check) is not bool:
        return None
    from .._checks.poses import default_atol

    try:
        return a, default_atol(a, atol)
    except (TypeError, ValueError):
        return None


def r2q(R: object, check: object, atol: object) -> Any:
    """:func:`~posekit.r2q` of a batch by the kernel, or None (then the NumPy path runs)."""
    at = _rotations(R, check, atol)
    if at is None:
        return None
    a, tol = at
    out = np.empty(len(a) * 4, a.dtype)
    if run("r2q", len(a), _flat_c(a), len(a), out, tol, check):
        return None
    return out.reshape(*R.shape[:-2], 4)  # type: ignore[attr-defined]


#: The range of ``|q|²`` the kernels take as it is (the NumPy path rescales outside it).
_SAFE = {np.dtype(np.float64): (1e-280, 1e280), np.dtype(np.float32): (1e-30, 1e30)}


def q2r(q: object) -> Any:
    """:func:`~posekit.q2r` of a batch by the kernel, or None."""
    a = _flat(q, (4,))
    if a is None:
        return None
    out = np.empty(len(a) * 9, a.dtype)
    if run("q2r", len(a), _flat_c(a), len(a), out, *_SAFE[a.dtype]):
        return None
    return out.reshape(*q.shape[:-1], 3, 3)  # type: ignore[attr-defined]


def _pair(x: object, y: object, tx: tuple[int, ...], ty: tuple[int, ...]) -> Any:
    """Two arrays with the same batch shape and dtype, flat, or None."""
    if type(x) is not np.ndarray or type(y) is not np.ndarray or x.dtype != y.dtype:
        return None
    if x.shape[: x.ndim - len(tx)] != y.shape[: y.ndim - len(ty)]:
        return None
    a, b = _flat(x, tx), _flat(y, ty)
    return None if a is None or b is None else (a, b)


def qqmul(q1: object, q2: object) -> Any:
    """:func:`~posekit.qqmul` of two batches of one shape by the kernel, or None."""
    ab = _pair(q1, q2, (4,), (4,))
    if ab is None:
        return None
    n = len(ab[0])
    out = np.empty(n * 4, ab[0].dtype)
    if run("qqmul", n, _flat_c(ab[0]), n, _flat_c(ab[1]), out):
        return None
    return out.reshape(q1.shape)  # type: ignore[attr-defined]


def qvmul(q: object, v: object) -> Any:
    """:func:`~posekit.qvmul` of two batches of one shape by the kernel, or None."""
    ab = _pair(q, v, (4,), (3,))
    if ab is None:
        return None
    n = len(ab[0])
    out = np.empty(n * 3, ab[0].dtype)
    if run("qvmul", n, _flat_c(ab[0]), n, _flat_c(ab[1]), out, *_SAFE[ab[0].dtype]):
        return None
    return out.reshape(v.shape)  # type: ignore[attr-defined]


def _seq(p: Any) -> str:
    """The intrinsic sequence of the Euler plan ``p`` (an extrinsic one's is reversed)."""
    names = _STATE.get("plans")
    if names is None:
        from ._kernel_source import plans

        names = _STATE["plans"] = {(v.read, v.third, v.proper): k for k, v in plans().items()}
    return str(names[p.read, p.third, p.proper])


def euler_matrix(
    p: Any, args: tuple[object, ...], unit: object, order: tuple[int, ...], hom: bool = False
) -> Any:
    """``p.matrix`` of the angles ``args`` (one ``(..., 3)`` array, taken in ``order``) in
    ``unit`` by the kernel, as ``(..., 3, 3)`` (``hom``: ``(..., 4, 4)``), or None."""
    a = _flat(args[0], (3,)) if len(args) == 1 else None
    if a is None:
        return None
    from .._checks import unit_factor

    try:
        f = unit_factor(unit)
    except ValueError:
        return None
    n = 4 if hom else 3
    out = np.empty((len(a), n, n), a.dtype)
    if run(f"mat_{_seq(p)}", len(a), a, out, f, *order):
        return None
    return out.reshape(*args[0].shape[:-1], n, n)  # type: ignore[attr-defined]


def elementary(axis: str, theta: object, unit: object, hom: bool) -> Any:
    """The rotation about the coordinate axis ``axis`` by the angles ``theta`` ``(...)`` in
    ``unit`` by the kernel, as ``(..., 3, 3)`` (``hom``: ``(..., 4, 4)``), or None."""
    if type(theta) is not np.ndarray or theta.ndim == 0 or theta.dtype not in DTYPES:
        return None
    if not wanted(theta.size):
        return None
    from .._checks import unit_factor

    try:
        f = unit_factor(unit)
    except (TypeError, ValueError):
        return None
    n = 4 if hom else 3
    out = np.empty((theta.size, n, n), theta.dtype)
    if run(f"elem_{axis}", theta.size, theta.reshape(-1), out, f):
        return None
    return out.reshape(*theta.shape, n, n)


def euler_angles(
    p: Any,
    R: object,
    zero_last: bool,
    order: tuple[int, ...],
    unit: object,
    checks: Any,
    flip: bool = False,
) -> Any:
    """``p.extract`` of the rotations ``R`` by the kernel, angles in ``order`` and ``unit``
    as ``(..., 3)``, or None; ``checks`` is ``(check, atol)``; ``flip`` (ZYZ only) gives
    the other solution (:func:`~posekit.core.euler.zyz_flip`)."""
    check, atol = checks
    at = _rotations(R, check, atol)
    if at is None or type(flip) is not bool or (flip and _seq(p) != "ZYZ"):
        return None
    a, tol = at
    from .._checks import unit_factor
    from .euler import lock_tol

    try:
        g = 1.0 / unit_factor(unit)
    except (TypeError, ValueError):
        return None
    out = np.empty(len(a) * 3, a.dtype)
    args = (_flat_c(a), len(a), out, tol, check, lock_tol(a.dtype), zero_last, flip, *order, g)
    if run(f"ang_{_seq(p)}", len(a), *args):
        return None
    return out.reshape(*R.shape[:-2], 3)  # type: ignore[attr-defined]


def trinv(T: object) -> Any:
    """:func:`~posekit.trinv` of a batch by the kernel, or None."""
    a = _flat(T, (4, 4))
    if a is None:
        return None
    out = np.empty(a.size, a.dtype)
    if run("trinv", len(a), _flat_c(a), len(a), out):
        return None
    return out.reshape(T.shape)  # type: ignore[attr-defined]


def compose(a: Any, b: Any) -> Any:
    """``a @ b`` of two batches of rigid transforms ``(..., 4, 4)`` or of rotations
    ``(..., 3, 3)`` of one shape and dtype (the classes' ``SE3 * SE3`` and ``SO3 * SO3``)
    by the kernel, or None. The values are not checked (the classes hold valid poses).
    Only from :data:`THRESHOLD` poses, also under ``POSEKIT_KERNELS=always``: the product
    then differs from NumPy's ``a @ b`` by rounding (a few ulp), and smaller batches stay
    equal to it."""
    if type(a) is not np.ndarray or a.ndim < 3 or math.prod(a.shape[:-2]) < THRESHOLD:
        return None
    k = a.shape[-1]
    ab = _pair(a, b, (k, k), (k, k)) if a.shape[-2:] in ((4, 4), (3, 3)) else None
    if ab is None or a.shape != b.shape:
        return None
    n = len(ab[0])
    out = np.empty(n * k * k, a.dtype)
    run("compose" if k == 4 else "compose_r", n, _flat_c(ab[0]), n, _flat_c(ab[1]), out)
    return out.reshape(a.shape)


def angvec_args(theta: object, v: object, *args: Any, **kwargs: Any) -> bool:
    """The ``kernel`` test of :func:`blockwise` for ``angvec2r(θ, v)``: θ ``(N,)`` and v
    ``(N, 3)`` of one dtype (the kernel does not broadcast)."""
    return type(v) is np.ndarray and v.dtype == getattr(theta, "dtype", None)


def angvec(theta: object, v: object, unit: object, hom: bool) -> Any:
    """:func:`~posekit.angvec2r` (``hom``: ``angvec2tr``) of a batch by the kernel, or None."""
    if type(theta) is not np.ndarray or type(v) is not np.ndarray or theta.dtype != v.dtype:
        return None
    if theta.shape != v.shape[:-1]:
        return None
    a = _flat(v, (3,))
    if a is None:
        return None
    from .._checks import unit_factor

    try:
        f = unit_factor(unit)
    except ValueError:
        return None
    out = np.empty((len(a), 4, 4) if hom else (len(a), 3, 3), a.dtype)
    if run("angvec", len(a), theta.reshape(-1), a, out, f, *_SAFE[a.dtype]):
        return None
    return out.reshape(*theta.shape, *out.shape[1:])


def tr2angvec(R: object, unit: object, check: object, atol: object) -> Any:
    """:func:`~posekit.tr2angvec` of a batch by the kernel, ``(θ, n)``, or None."""
    at = _rotations(R, check, atol)
    if at is None:
        return None
    a, tol = at
    from .._checks import unit_factor

    try:
        f = unit_factor(unit)
    except (TypeError, ValueError):
        return None
    theta, axis = np.empty(len(a), a.dtype), np.empty(len(a) * 3, a.dtype)
    args = (_flat_c(a), len(a), theta, axis, tol, check, f, _SAFE[a.dtype][0])
    if run("tr2angvec", len(a), *args):
        return None
    batch = R.shape[:-2]  # type: ignore[attr-defined]
    return theta.reshape(batch), axis.reshape(*batch, 3)


def homtrans(T: object, points: object) -> Any:
    """:func:`~posekit.homtrans` of N transforms (or rotations) and N points of one dtype by
    the kernel, or None. One transform and N points: a loop that reads the transform
    once."""
    if type(T) is not np.ndarray or T.ndim < 2 or T.shape[-2:] not in ((4, 4), (3, 3)):
        return None
    if T.ndim == 2:
        if type(points) is not np.ndarray or points.ndim < 2 or points.dtype != T.dtype:
            return None
        p = _flat(points, (3,))
        if p is None:
            return None
        o1 = np.empty((len(p), 3), T.dtype)
        run("homtrans1", len(p), T, np.ascontiguousarray(p), o1)
        return o1.reshape(points.shape)
    ab = _pair(T, points, T.shape[-2:], (3,))
    if ab is None:
        return None
    n = len(ab[1])
    out = np.empty(n * 3, T.dtype)
    name = "homtrans" if T.shape[-1] == 4 else "homtrans_r"
    run(name, n, _flat_c(ab[0]), n, _flat_c(ab[1]), out)
    return out.reshape(points.shape)  # type: ignore[attr-defined]


def trexp(x: object) -> Any:
    """:func:`~posekit.trexp` of a batch of rotation vectors ``(..., 3)`` or twists
    ``(..., 6)`` by the kernel, or None (the matrix forms take the NumPy path)."""
    if type(x) is not np.ndarray or x.ndim < 2 or x.shape[-2:] == (3, 3):
        return None  # one vector (the single-pose path pays this test only), or skew
    a = _flat(x, (3,))
    if a is None:
        a = _flat(x, (6,))
    if a is None:
        return None
    n = 3 if a.shape[1] == 3 else 4
    out = np.empty((len(a), n, n), a.dtype)
    if run("trexp", len(a), a, out, *_SAFE[a.dtype]):
        return None
    return out.reshape(*x.shape[:-1], n, n)


def trlog(T: object, twist: object, check: object, atol: object) -> Any:
    """:func:`~posekit.trlog` of a batch by the kernel, or None."""
    if type(T) is not np.ndarray or T.ndim < 3:
        return None  # one matrix: the single-pose path pays this test only
    at = _rotations(T, check, atol)
    if at is None or type(twist) is not bool:
        return None
    a, tol = at
    n = a.shape[-1]
    shape = ((3,) if n == 3 else (6,)) if twist else (n, n)
    out = np.empty(len(a) * math.prod(shape), a.dtype)
    if run("trlog_v" if twist else "trlog_m", len(a), _flat_c(a), len(a), out, tol, check):
        return None
    return out.reshape(*T.shape[:-2], *shape)


def run(name: str, n: int, *args: Any) -> int:
    """Run kernel ``name`` over ``n`` poses (serial or threaded); nonzero if a pose is bad
    (the count of bad poses, or of blocks holding one)."""
    module = _module(args[0].dtype.itemsize == 4)
    loop = getattr(module, f"{name}_{'p' if n >= PARALLEL else 's'}")
    return int(loop(*args))


def _module(f32: bool) -> Any:
    key = "f32" if f32 else "f64"
    mod = _STATE.get(key)
    if mod is None:
        from . import _kernel_source as ks

        mod = _STATE[key] = ks.load(ks.source("np.float32" if f32 else "float"))
    return mod
