"""Homogeneous transforms: SE(3) as 4x4 matrices.

Glossary
--------
T
    A homogeneous transform ``[[R, t], [0, 1]]``, shape ``(..., 4, 4)``: ``ᴬTʙ`` maps
    points of frame B to frame A, ``ᴬp̃ = ᴬTʙ ᴮp̃`` with ``p̃ = [p; 1]``.
composition
    The matrix product along the frame chain, ``ᴬTc = ᴬTʙ @ ᴮTc`` (NumPy's ``@`` already
    broadcasts over batches).
inverse
    ``T⁻¹ = [[Rᵀ, -Rᵀ t], [0, 1]]``, in closed form (:func:`trinv`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._checks import FAST_SCALARS, FloatArray, as_real, as_shaped, broadcast_shapes, three
from .._checks.poses import atol_value, default_atol, single_pose_ok
from . import _kernels
from ._ops import (
    LAZY,
    any_args,
    as_points,
    assemble,
    blockwise,
    cols,
    generic_in,
    lazy,
    other,
    single_vector,
)
from .rotations import elementary, generic_tol, hom_entries, isrot

__all__ = [
    "homtrans",
    "ishom",
    "r2t",
    "rt2tr",
    "t2r",
    "tr2rt",
    "transl",
    "trinv",
    "trotx",
    "troty",
    "trotz",
]


def trotx(theta: object, unit: str = "rad") -> FloatArray:
    """Homogeneous transform of a rotation about the x-axis: ``[[Rx(θ), 0], [0, 1]]``.

    Parameters
    ----------
    theta : float or array_like, shape (...)
    unit : {"rad", "deg"}

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.trotx(0.5).shape, pk.trotx([0.1, 0.2, 0.3]).shape
    ((4, 4), (3, 4, 4))
    """
    return elementary("x", theta, unit, True)


def troty(theta: object, unit: str = "rad") -> FloatArray:
    """Homogeneous transform of a rotation about the y-axis: ``[[Ry(θ), 0], [0, 1]]``.

    Parameters
    ----------
    theta : float or array_like, shape (...)
    unit : {"rad", "deg"}

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.troty(90, unit="deg")[0].round(12) + 0.0
    array([0., 0., 1., 0.])
    """
    return elementary("y", theta, unit, True)


def trotz(theta: object, unit: str = "rad") -> FloatArray:
    """Homogeneous transform of a rotation about the z-axis: ``[[Rz(θ), 0], [0, 1]]``.

    Parameters
    ----------
    theta : float or array_like, shape (...)
    unit : {"rad", "deg"}

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import posekit as pk
    >>> (pk.transl(1, 0, 0) @ pk.trotz(90, unit="deg"))[:3, 3]
    array([1., 0., 0.])
    """
    return elementary("z", theta, unit, True)


_EYE3 = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)


def _x_transl(xp: Any, *args: object) -> Any:
    if len(args) == 1:
        shape = tuple(args[0].shape)  # type: ignore[attr-defined]
        if shape[-2:] == (4, 4):
            a, ops = generic_in(args[0], xp, "t", (4, 4))
            return ops.out(ops.stack([a[..., k, 3] for k in range(3)]), 1)
        a, ops = generic_in(args[0], xp, "t", (3,))
        t = tuple(cols(a, 3))
    elif len(args) == 3:
        arrays = [a for a in args if not isinstance(a, (int, float))]
        ops = generic_in(arrays[0], xp, "x", ())[1]
        t = tuple(
            a if isinstance(a, (int, float)) else ops.const(generic_in(a, xp, n, ())[0])
            for a, n in zip(args, "xyz", strict=True)
        )
    else:
        raise TypeError(f"transl: expected 1 or 3 positional arguments, got {len(args)}")
    return ops.out(ops.assemble(hom_entries(_EYE3, t), 4), 2)


def transl(*args: object) -> FloatArray:
    """Pure translation ``[[I, t], [0, 1]]``, or the translation of a transform.

    ``transl(x, y, z)`` and ``transl(t)`` with ``t`` of shape ``(..., 3)`` build transforms;
    ``transl(T)`` with ``T`` of shape ``(..., 4, 4)`` returns its translation ``(..., 3)``.

    Parameters
    ----------
    *args : three floats or arrays (x, y, z), or one array of shape (..., 3) or (..., 4, 4)

    Returns
    -------
    ndarray, shape (..., 4, 4) or (..., 3)

    Examples
    --------
    >>> import posekit as pk
    >>> T = pk.transl(1, 2, 3)
    >>> T[:3, 3], pk.transl(T)
    (array([1., 2., 3.]), array([1., 2., 3.]))
    """
    if len(args) == 3 and all(type(a) in FAST_SCALARS for a in args):
        try:
            t: tuple[Any, ...] = tuple(float(a) for a in args)  # type: ignore[arg-type]
        except OverflowError:
            t = (math.inf,)
        if math.isfinite(sum(t)):
            return assemble(hom_entries(_EYE3, t), None, 4, np.float64)
    if (xp := other(*args)) is not None:
        if xp is LAZY:
            return lazy(transl, *args)
        return _x_transl(xp, *args)
    if len(args) == 1:
        a = as_real(args[0], "t")
        if a.ndim >= 2 and a.shape[-2:] == (4, 4):
            return a[..., :3, 3].copy()
        a = as_shaped(a, "t", (3,), alt="(..., 4, 4)")
        t = (a[..., 0], a[..., 1], a[..., 2])
        return assemble(hom_entries(_EYE3, t), a.shape[:-1], 4, a.dtype)
    x, y, z = three(args, ("x", "y", "z"), "coordinates")
    return assemble(hom_entries(_EYE3, (x, y, z)), x.shape, 4, x.dtype)


def _x_r2t(xp: Any, R: object) -> Any:
    a, ops = generic_in(R, xp, "R", (3, 3))
    return ops.matrix([a[..., i, j] for i in range(3) for j in range(3)], True)


def _x_t2r(xp: Any, T: object) -> Any:
    a, ops = generic_in(T, xp, "T", (4, 4))
    return ops.matrix([a[..., i, j] for i in range(3) for j in range(3)], False)


def _x_rt2tr(xp: Any, R: object, t: object) -> Any:
    a, ops = generic_in(R, xp, "R", (3, 3))
    v, o2 = generic_in(t, xp, "t", (3,))
    ops.merge(o2)
    e = [a[..., i, j] for i in range(3) for j in range(3)]
    return ops.out(ops.assemble(hom_entries(e, tuple(cols(v, 3))), 4), 2)


def _x_tr2rt(xp: Any, T: object) -> Any:
    a, ops = generic_in(T, xp, "T", (4, 4))
    e = [a[..., i, j] for i in range(3) for j in range(3)]
    return ops.matrix(e, False), ops.out(ops.stack([a[..., k, 3] for k in range(3)]), 1)


def _x_trinv(xp: Any, T: object) -> Any:
    a, ops = generic_in(T, xp, "T", (4, 4))
    return ops.out(
        ops.assemble(_inverse_entries([a[..., i, j] for i in range(4) for j in range(4)]), 4), 2
    )


def _x_homtrans(xp: Any, T: object, points: object) -> Any:
    shape = tuple(T.shape)  # type: ignore[attr-defined]
    if shape[-2:] not in ((3, 3), (4, 4)):
        raise ValueError(f"T: expected shape (..., 4, 4) or (..., 3, 3), got shape {shape}")
    a, ops = generic_in(T, xp, "T", shape[-2:])
    p, o2 = generic_in(points, xp, "points", (3,))
    ops.merge(o2)
    x, y, z = cols(p, 3)
    rows = []
    for i in range(3):
        v = a[..., i, 0] * x + a[..., i, 1] * y + a[..., i, 2] * z
        rows.append(v + a[..., i, 3] if shape[-1] == 4 else v)
    return ops.out(ops.stack(rows), 1)


def r2t(R: object) -> FloatArray:
    """Rotation matrix to homogeneous transform: ``[[R, 0], [0, 1]]``.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.r2t(pk.rotz(0.1))[3]
    array([0., 0., 0., 1.])
    """
    if (type(R) is not np.ndarray) and (xp := other(R)) is not None:
        if xp is LAZY:
            return lazy(r2t, R)
        return _x_r2t(xp, R)
    r = as_shaped(R, "R", (3, 3))
    out = np.zeros((*r.shape[:-2], 4, 4), dtype=r.dtype)
    out[..., :3, :3] = r
    out[..., 3, 3] = 1.0
    return out


def t2r(T: object) -> FloatArray:
    """The rotation part of homogeneous transforms: ``T[..., :3, :3]`` (a copy).

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> bool(np.array_equal(pk.t2r(pk.trotx(0.2)), pk.rotx(0.2)))
    True
    """
    if (type(T) is not np.ndarray) and (xp := other(T)) is not None:
        if xp is LAZY:
            return lazy(t2r, T)
        return _x_t2r(xp, T)
    return as_shaped(T, "T", (4, 4))[..., :3, :3].copy()


def rt2tr(R: object, t: object) -> FloatArray:
    """Homogeneous transforms from rotations and translations: ``[[R, t], [0, 1]]``.

    The batch shapes of ``R`` and ``t`` broadcast.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
    t : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.rt2tr(pk.rotx(0.3), [1, 2, 3])[:, 3]
    array([1., 2., 3., 1.])
    """
    if (type(R) is not np.ndarray or type(t) is not np.ndarray) and (xp := other(R, t)) is not None:
        if xp is LAZY:
            return lazy(rt2tr, R, t)
        return _x_rt2tr(xp, R, t)
    r = as_shaped(R, "R", (3, 3))
    v = as_shaped(t, "t", (3,))
    batch = broadcast_shapes(r.shape[:-2], v.shape[:-1], ("R", "t"))
    out = np.zeros((*batch, 4, 4), dtype=np.result_type(r, v))
    out[..., :3, :3] = r
    out[..., :3, 3] = v
    out[..., 3, 3] = 1.0
    return out


def tr2rt(T: object) -> tuple[FloatArray, FloatArray]:
    """Split homogeneous transforms into rotations and translations (copies).

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)

    Returns
    -------
    R : ndarray, shape (..., 3, 3)
    t : ndarray, shape (..., 3)

    Examples
    --------
    >>> import posekit as pk
    >>> R, t = pk.tr2rt(pk.transl(1, 2, 3))
    >>> t
    array([1., 2., 3.])
    """
    if (type(T) is not np.ndarray) and (xp := other(T)) is not None:
        if xp is LAZY:
            return lazy(tr2rt, T)
        return _x_tr2rt(xp, T)
    a = as_shaped(T, "T", (4, 4))
    return a[..., :3, :3].copy(), a[..., :3, 3].copy()


def _inverse_entries(e: list[Any]) -> tuple[Any, ...]:
    r11, r12, r13, x, r21, r22, r23, y, r31, r32, r33, z = e[:12]
    return (
        *(r11, r21, r31, -(r11 * x + r21 * y + r31 * z)),
        *(r12, r22, r32, -(r12 * x + r22 * y + r32 * z)),
        *(r13, r23, r33, -(r13 * x + r23 * y + r33 * z)),
        *(0.0, 0.0, 0.0, 1.0),
    )


def rotated_point(r: Any, x: Any, y: Any, z: Any) -> tuple[Any, Any, Any]:
    """``R p`` from the nine entries of R (row-major) and ``p = (x, y, z)``: the product the
    batched compiled kernel of :func:`homtrans` computes (the NumPy path is ``einsum``)."""
    return (
        r[0] * x + r[1] * y + r[2] * z,
        r[3] * x + r[4] * y + r[5] * z,
        r[6] * x + r[7] * y + r[8] * z,
    )


def rotation_product_entries(a: Any, b: Any) -> tuple[Any, ...]:
    """The nine entries of ``R1 R2`` from those of two rotations (row-major): the product
    the batched compiled kernel of ``SO3 * SO3`` computes (the NumPy path is ``a @ b``)."""
    a11, a12, a13, a21, a22, a23, a31, a32, a33 = a
    b11, b12, b13, b21, b22, b23, b31, b32, b33 = b
    return (
        a11 * b11 + a12 * b21 + a13 * b31,
        a11 * b12 + a12 * b22 + a13 * b32,
        a11 * b13 + a12 * b23 + a13 * b33,
        a21 * b11 + a22 * b21 + a23 * b31,
        a21 * b12 + a22 * b22 + a23 * b32,
        a21 * b13 + a22 * b23 + a23 * b33,
        a31 * b11 + a32 * b21 + a33 * b31,
        a31 * b12 + a32 * b22 + a33 * b32,
        a31 * b13 + a32 * b23 + a33 * b33,
    )


def product_entries(a: Any, b: Any) -> tuple[Any, ...]:
    """The top three rows of ``A B = [[R1 R2, R1 t2 + t1], [0, 1]]`` from those of two rigid
    transforms (twelve entries each, row-major): the product the batched compiled kernel
    of ``SE3 * SE3`` computes (the NumPy path is ``a @ b``), from
    :func:`rotation_product_entries` and :func:`rotated_point`."""
    ra = (a[0], a[1], a[2], a[4], a[5], a[6], a[8], a[9], a[10])
    rb = (b[0], b[1], b[2], b[4], b[5], b[6], b[8], b[9], b[10])
    r = rotation_product_entries(ra, rb)
    t = rotated_point(ra, b[3], b[7], b[11])
    return (*r[0:3], t[0] + a[3], *r[3:6], t[1] + a[7], *r[6:9], t[2] + a[11])


@blockwise((2,), generic=_x_trinv, kernel=any_args)
def trinv(T: object) -> FloatArray:
    """Inverse of homogeneous transforms, in closed form: ``[[Rᵀ, -Rᵀ t], [0, 1]]``.

    The rotation part is assumed orthonormal (as in any valid transform); no general
    matrix inverse is computed.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> T = pk.transl(1, 2, 3) @ pk.trotx(0.3)
    >>> bool(np.allclose(pk.trinv(T) @ T, np.eye(4), atol=1e-15))
    True
    """
    if type(T) is np.ndarray and T.shape == (4, 4) and T.dtype == np.float64:
        e = T.ravel().tolist()
        if math.isfinite(sum(e)):
            return assemble(_inverse_entries(e), None, 4, np.float64)
    k = _kernels.trinv(T)
    if k is not None:
        return k
    a = as_shaped(T, "T", (4, 4))
    Rt = np.swapaxes(a[..., :3, :3], -1, -2)
    out = np.empty_like(a)
    out[..., :3, :3] = Rt
    out[..., :3, 3] = np.einsum("...ij,...j->...i", Rt, a[..., :3, 3])
    np.negative(out[..., :3, 3], out=out[..., :3, 3])
    out[..., 3, :] = (0.0, 0.0, 0.0, 1.0)
    return out


def homtrans(T: object, points: object) -> FloatArray:
    """Apply transforms (or rotations) to points given as rows.

    ``p' = R p + t`` for each point: the rows of ``points`` are the column vectors ``p`` of
    ``p̃' = T p̃``. The batch shapes of ``T`` and ``points`` broadcast; one transform of
    shape ``(4, 4)`` applied to ``(N, 3)`` points is a single matrix product.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4) or (..., 3, 3)
    points : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 3)

    Raises
    ------
    ValueError
        For points given as columns, shape ``(3, N)``: pass ``points.T``.

    Examples
    --------
    >>> import posekit as pk
    >>> pk.homtrans(pk.transl(1, 0, 0) @ pk.trotz(90, unit="deg"), [1, 0, 0]).round(12)
    array([1., 1., 0.])
    """
    if type(T) is np.ndarray and T.shape == (4, 4) and T.dtype == np.float64:
        p1 = single_vector(points, 3)
        if p1 is not None:
            e = T.ravel().tolist()
            if math.isfinite(sum(e)):
                x, y, z = p1
                return np.array(
                    (
                        e[0] * x + e[1] * y + e[2] * z + e[3],
                        e[4] * x + e[5] * y + e[6] * z + e[7],
                        e[8] * x + e[9] * y + e[10] * z + e[11],
                    )
                )
    # after the fast path, which takes only a NumPy T and NumPy or Python points
    if (type(T) is not np.ndarray or type(points) is not np.ndarray) and (
        xp := other(T, points)
    ) is not None:
        if xp is LAZY:
            return lazy(homtrans, T, points)
        return _x_homtrans(xp, T, points)
    if (k := _kernels.homtrans(T, points)) is not None:
        return k
    a = as_real(T, "T")
    if a.ndim >= 2 and a.shape[-2:] == (4, 4):
        r, t = a[..., :3, :3], a[..., :3, 3]
    elif a.ndim >= 2 and a.shape[-2:] == (3, 3):
        r, t = a, None
    else:
        raise ValueError(f"T: expected shape (..., 4, 4) or (..., 3, 3), got shape {a.shape}")
    p = as_points(points, "points")
    if r.ndim == 2:
        out = p @ r.T
    else:
        broadcast_shapes(r.shape[:-2], p.shape[:-1], ("T", "points"))
        out = np.einsum("...ij,...j->...i", r, p)
    if t is not None:
        out += t
    return out


def _x_ishom(xp: Any, T: object, atol: float | None = None) -> Any:
    shape = tuple(T.shape)  # type: ignore[attr-defined]
    if len(shape) < 2 or shape[-2:] != (4, 4):
        return xp.zeros(shape[:-2] if len(shape) >= 2 else (), dtype=xp.bool)
    a, ops = generic_in(T, xp, "T", (4, 4), finite=False)
    tol = generic_tol(ops, atol)
    one = (0.0, 0.0, 0.0, 1.0)
    last = [ops.abs(a[..., 3, k] - one[k]) <= tol for k in range(4)]
    fin = xp.all(xp.isfinite(a[..., :3, 3]), axis=-1)
    return isrot(a[..., :3, :3], tol) & last[0] & last[1] & last[2] & last[3] & fin


def ishom(T: object, atol: float | None = None) -> Any:
    """Whether matrices are rigid transforms: a valid rotation part and bottom row (0, 0, 0, 1).

    A predicate: it answers False (never raises) for input that is not a stack of 4x4
    matrices of real numbers; only a bad ``atol`` raises.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)
    atol : float, optional
        Absolute tolerance on ``|RᵀR - I|`` and on the bottom row; default 2e-6 (float64)
        or 1e-4 (float32).

    Returns
    -------
    bool or ndarray of bool, shape (...)
        False for matrices with NaN or infinite entries; plain False for input of another
        shape or not made of real numbers.

    Raises
    ------
    TypeError, ValueError
        For a bad ``atol``.

    Examples
    --------
    >>> import posekit as pk
    >>> T = pk.transl(1, 2, 3)
    >>> bool(pk.ishom(T)), bool(pk.ishom(2 * T)), pk.ishom(pk.rotx(0.3))
    (True, False, False)
    """
    if type(T) is not np.ndarray and (xp := other(T, atol)) is not None:
        if xp is LAZY:
            return lazy(ishom, T, atol)
        return _x_ishom(xp, T, atol)
    if type(T) is np.ndarray and T.shape == (4, 4) and T.dtype == np.float64:
        return single_pose_ok(T.ravel().tolist(), default_atol(T, atol))
    tol_opt = atol_value(atol)
    try:
        a = as_shaped(T, "T", (4, 4), finite=False)
    except (TypeError, ValueError):
        return False
    tol = default_atol(a, tol_opt)
    last = np.abs(a[..., 3, :] - np.array([0.0, 0.0, 0.0, 1.0], dtype=a.dtype)).max(axis=-1)
    with np.errstate(invalid="ignore"):
        ok = (
            np.asarray(isrot(a[..., :3, :3], tol))
            & (last <= tol)
            & np.isfinite(a[..., :3, 3]).all(axis=-1)
        )
    return ok if ok.ndim else bool(ok)
