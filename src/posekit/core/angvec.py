"""Angle and axis: a rotation by θ about the unit vector n.

Glossary
--------
Rodrigues' formula
    ``R = I + sin θ [n]x + (1 - cos θ) [n]x²``, equal to the notes'
    ``I + sin θ S(n) + (1 - cos θ)(n nᵀ - I)`` for a unit n. posekit evaluates
    ``1 - cos θ`` as ``2 sin²(θ/2)``, which keeps its relative precision at small θ.
ranges
    :func:`tr2angvec` returns ``θ ∈ [0, π]`` and a unit axis, ``(0, [0, 0, 0])`` at the
    identity. At θ = π the axis sign is arbitrary: both signs are the same rotation.
method
    :func:`tr2angvec` goes through the unit quaternion of Shepperd's method,
    ``θ = 2 atan2(|v|, s)`` and ``n = v / |v|``; unlike ``acos((trace - 1) / 2)`` this is
    exact to rounding near 0 and near π.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._checks import (
    FloatArray,
    as_real,
    as_shaped,
    fast_float,
    raise_where,
    unit_factor,
)
from . import _kernels
from ._ops import (
    ArrayOps,
    ScalarOps,
    any_args,
    blockwise,
    cols,
    fast_entries,
    generic_in,
    scaled,
    single_vector,
    stack_last,
)
from .euler import matrix_out
from .quaternions import generic_shepperd, shepperd, shepperd_single
from .rotations import generic_rotation_in

__all__ = ["angvec2r", "angvec2tr", "tr2angvec"]

_ZERO_AXIS = "v: expected a non-zero axis for a non-zero angle, got a zero vector"


def rodrigues(a: Any, b: Any, x: Any, y: Any, z: Any) -> tuple[Any, ...]:
    """Entries of ``I + a [w]x + b [w]x²`` for ``w = (x, y, z)``, using
    ``[w]x² = w wᵀ - |w|² I``.

    Rodrigues' formula is ``a = sin θ``, ``b = 1 - cos θ`` with w the unit axis; the
    exponential map is ``a = sin θ / θ``, ``b = (1 - cos θ) / θ²`` with w the rotation
    vector.
    """
    bx, by, bz = b * x, b * y, b * z
    xx, yy, zz = bx * x, by * y, bz * z
    xy, xz, yz = bx * y, bx * z, by * z
    ax, ay, az = a * x, a * y, a * z
    return (
        *(1.0 - (yy + zz), xy - az, xz + ay),
        *(xy + az, 1.0 - (xx + zz), yz - ax),
        *(xz - ay, yz + ax, 1.0 - (xx + yy)),
    )


def rodrigues_axis(t: Any, x: Any, y: Any, z: Any, n2: Any, ops: Any) -> tuple[Any, ...]:
    """Entries of :func:`angvec2r` of the angle ``t`` and the axis ``(x, y, z)`` of squared
    norm ``n2 > 0``: Rodrigues' formula with ``1 - cos t = 2 sin²(t/2)``."""
    n = ops.sqrt(n2)
    sh = ops.sin(0.5 * t)
    return rodrigues(ops.sin(t), 2.0 * sh * sh, x / n, y / n, z / n)


def quaternion_angvec(w: Any, x: Any, y: Any, z: Any, n2: Any, m: Any, ops: Any) -> tuple[Any, ...]:
    """``(θ, n_x, n_y, n_z)`` of the unit quaternion ``(w, m x, m y, m z)``, ``w >= 0``,
    with ``n2 = x² + y² + z²``: ``θ = 2 atan2(m |v|, w)``, the axis 0 where ``v = 0``."""
    n = ops.sqrt(n2)
    d = ops.where(n > 0.0, n, 1.0)
    return 2.0 * ops.atan2(m * n, w), x / d, y / d, z / d


def _angvec(theta: object, v: object, unit: str, hom: bool) -> FloatArray:
    f = 1.0 if type(unit) is str and unit == "rad" else unit_factor(unit)
    tf = fast_float(theta)
    e = single_vector(v, 3) if tf is not None else None
    if e is not None and tf is not None:
        t = tf * f
        if math.isfinite(t):
            e, n2, _ = scaled(e, None)
            if n2 == 0.0:
                if t != 0.0:
                    raise ValueError(_ZERO_AXIS)
                n2 = 1.0
            n = math.sqrt(n2)
            sh = math.sin(0.5 * t)
            r = rodrigues(math.sin(t), 2.0 * sh * sh, e[0] / n, e[1] / n, e[2] / n)
            return matrix_out(r, None, np.float64, True) if hom else np.array(r).reshape(3, 3)
    if (k := _kernels.angvec(theta, v, unit, hom)) is not None:
        return k
    ta = as_real(theta, "theta") * f
    va = as_shaped(v, "v", (3,))
    try:
        batch = np.broadcast_shapes(ta.shape, va.shape[:-1])
    except ValueError:
        raise ValueError(
            f"theta and v: batch shapes {ta.shape} and {va.shape[:-1]} do not broadcast"
        ) from None
    c, n2, _ = scaled([va[..., k] for k in range(3)], va.shape[:-1])
    raise_where((n2 == 0.0) & (ta != 0.0), _ZERO_AXIS)
    r = rodrigues_axis(ta, c[0], c[1], c[2], np.where(n2 == 0.0, 1.0, n2), ArrayOps)
    return matrix_out(r, batch, np.result_type(ta, va), hom)


def _x_angvec(xp: Any, theta: object, v: object, unit: str = "rad", hom: bool = False) -> Any:
    f = unit_factor(unit)
    va, o2 = generic_in(v, xp, "v", (3,))
    if isinstance(theta, (int, float)):  # a Python angle takes v's dtype, not the default
        t, ops = o2.const(float(theta)), o2
    else:
        t, ops = generic_in(theta, xp, "theta", ())
        ops.merge(o2)
    t = t * f
    c = cols(va, 3)
    n2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2]
    zero = n2 == 0.0
    ops.refuse(zero & (t != 0.0), _ZERO_AXIS)
    n = ops.sqrt(ops.where(zero, 1.0, n2))  # the double where: no 0/0 at a zero axis
    sh = ops.sin(0.5 * t)
    return ops.matrix(rodrigues(ops.sin(t), 2.0 * sh * sh, *(e / n for e in c)), hom)


def _x_angvec2r(xp: Any, theta: object, v: object, unit: str = "rad") -> Any:
    return _x_angvec(xp, theta, v, unit, False)


def _x_angvec2tr(xp: Any, theta: object, v: object, unit: str = "rad") -> Any:
    return _x_angvec(xp, theta, v, unit, True)


@blockwise((0, 1), generic=_x_angvec2r, kernel=_kernels.angvec_args)
def angvec2r(theta: object, v: object, unit: str = "rad") -> FloatArray:
    """Rotation by ``theta`` about the axis ``v`` (Rodrigues' formula).

    ``R = I + sin θ [n]x + (1 - cos θ) [n]x²`` with ``n = v / |v|``. θ = 0 gives the
    identity for any v, the zero vector included. The batch shapes of ``theta`` and ``v``
    broadcast.

    Parameters
    ----------
    theta : float or array_like, shape (...)
    v : array_like, shape (..., 3)
        Axis, any non-zero length.
    unit : {"rad", "deg"}

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        For a zero axis with a non-zero angle.

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> bool(np.allclose(pk.angvec2r(0.3, [0, 0, 2]), pk.rotz(0.3), atol=1e-15))
    True
    """
    return _angvec(theta, v, unit, False)


@blockwise((0, 1), generic=_x_angvec2tr, kernel=_kernels.angvec_args)
def angvec2tr(theta: object, v: object, unit: str = "rad") -> FloatArray:
    """Homogeneous transform ``[[angvec2r(θ, v), 0], [0, 1]]``.

    Parameters
    ----------
    theta : float or array_like, shape (...)
    v : array_like, shape (..., 3)
    unit : {"rad", "deg"}

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.angvec2tr(90, [1, 0, 0], unit="deg").shape
    (4, 4)
    """
    return _angvec(theta, v, unit, True)


def tr2angvec(
    R: object, unit: str = "rad", *, check: bool = True, atol: float | None = None
) -> tuple[Any, FloatArray]:
    """Angle and unit axis ``(θ, n)`` of a rotation, ``R = angvec2r(θ, n)``.

    ``θ ∈ [0, π]``; the identity gives ``(0, [0, 0, 0])``; at θ = π the axis sign is
    arbitrary.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3) or (..., 4, 4)
    unit : {"rad", "deg"}
        Unit of the returned angle.
    check : bool
        Refuse matrices that are not rotations (``False`` skips the test, for speed).
    atol : float, optional
        Tolerance of the test (:func:`isrot`); default 2e-6 (float64) or 1e-4 (float32).

    Returns
    -------
    theta : float or ndarray, shape (...)
    n : ndarray, shape (..., 3)

    Raises
    ------
    ValueError
        For a matrix that is not a rotation (``check=True``).

    Notes
    -----
    Gradients (PyTorch, JAX): at the identity ``θ = |ω|`` and the axis are not
    differentiable; both gradients are 0 there (finite). At θ = π the axis sign is
    arbitrary and the gradient is that of the returned axis's branch.

    Examples
    --------
    >>> import posekit as pk
    >>> theta, n = pk.tr2angvec(pk.roty(0.5))
    >>> float(theta), n
    (0.5, array([0., 1., 0.]))
    """
    r = fast_entries(R, check, atol) if type(unit) is str and unit == "rad" else None
    if r is not None:
        w, x, y, z = shepperd_single(r)
        n2 = x * x + y * y + z * z
        if n2 >= 1e-280:
            n = math.sqrt(n2)
            return np.float64(2.0 * math.atan2(n, w)), np.array((x / n, y / n, z / n))
    return _tr2angvec(R, unit, check, atol)


def _x_tr2angvec(
    xp: Any, R: object, unit: str = "rad", check: object = True, atol: object = None
) -> tuple[Any, Any]:
    f = unit_factor(unit)
    r, ops, _ = generic_rotation_in(xp, R, "R", check, atol)
    w, x, y, z = generic_shepperd(r, ops)
    n2 = x * x + y * y + z * z
    pos = n2 > 0.0  # the double where: the axis of the identity is 0, with no 0/0
    n = ops.sqrt(ops.where(pos, n2, 1.0))
    theta = 2.0 * ops.atan2(ops.where(pos, n, 0.0), w)
    axis = ops.stack([ops.where(pos, e / n, 0.0) for e in (x, y, z)])
    return ops.out(theta / f, 0), ops.out(axis, 1)


@blockwise((2, None, None, None), generic=_x_tr2angvec, kernel=any_args)
def _tr2angvec(R: object, unit: str, check: object, atol: object) -> tuple[Any, FloatArray]:
    if (k := _kernels.tr2angvec(R, unit, check, atol)) is not None:
        return k
    f = 1.0 if type(unit) is str and unit == "rad" else unit_factor(unit)
    q, batch, dtype = shepperd(R, "R", check, atol)
    (x, y, z), n2, m = scaled(q[1:], batch)
    if batch is None:
        angle, *n = quaternion_angvec(q[0], x, y, z, n2, m, ScalarOps)
        return np.float64(angle / f), np.array(n)
    theta, *axis = quaternion_angvec(q[0], x, y, z, n2, m, ArrayOps)
    return (theta / f if f != 1.0 else theta), stack_last(axis, batch, dtype)
