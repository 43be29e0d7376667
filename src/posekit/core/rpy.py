"""Roll-pitch-yaw angles: roll about x, pitch about y, yaw about z, in either order.

Glossary
--------
order="xyz" (default, the notes' convention)
    ``rpy2r(r, p, y) = Rx(r) Ry(p) Rz(y)``; scipy ``from_euler("XYZ", [r, p, y])``.
order="zyx" (vehicles, aerospace)
    ``rpy2r(r, p, y) = Rz(y) Ry(p) Rx(r)``; scipy ``from_euler("ZYX", [y, p, r])``.
ranges
    :func:`tr2rpy` returns pitch in ``[-π/2, π/2]``, roll and yaw in ``(-π, π]``; at
    ``|pitch| = π/2`` (gimbal lock) roll is 0 and yaw carries the combination.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._checks import FloatArray, unit_factor
from . import _kernels
from ._ops import ScalarOps, any_args, blockwise, fast_entries
from .euler import (
    TOL64,
    XYZ,
    angles_in,
    angles_out,
    lock_tol,
    matrix_out,
    order_choice,
    plan,
    rotation_in,
    single_matrix,
    three_floats,
    x_angles_in,
    x_angles_out,
    x_lock_tol,
    xyz_angles,
    xyz_entries,
)
from .rotations import generic_rotation_in

__all__ = ["rpy2r", "rpy2tr", "tr2rpy"]

_ZYX = plan("ZYX")[0]


def _rpy(args: tuple[object, ...], order: str, unit: str, hom: bool) -> FloatArray:
    xyz = order_choice(order)
    k = _kernels.euler_matrix(
        XYZ if xyz else _ZYX, args, unit, (0, 1, 2) if xyz else (2, 1, 0), hom
    )
    if k is not None:
        return k
    r, p, y, batch, dtype, xp = angles_in(args, unit, ("roll", "pitch", "yaw"))
    e = XYZ.matrix(r, p, y, xp) if xyz else _ZYX.matrix(y, p, r, xp)
    return matrix_out(e, batch, dtype, hom)


def _x_rpy2r(
    xp: Any, *angles: object, order: str = "xyz", unit: str = "rad", hom: bool = False
) -> Any:
    xyz = order_choice(order)
    r, p, y, ops = x_angles_in(xp, angles, unit, ("roll", "pitch", "yaw"))
    return ops.matrix(XYZ.matrix(r, p, y, ops) if xyz else _ZYX.matrix(y, p, r, ops), hom)


def _x_rpy2tr(xp: Any, *angles: object, order: str = "xyz", unit: str = "rad") -> Any:
    return _x_rpy2r(xp, *angles, order=order, unit=unit, hom=True)


def _x_tr2rpy(xp: Any, R: object, xyz: bool, unit: str, check: object, atol: object) -> Any:
    unit_factor(unit)
    r, ops, _ = generic_rotation_in(xp, R, "R", check, atol)
    tol = x_lock_tol(ops)
    if xyz:
        roll, pitch, yaw = XYZ.extract(r, False, tol, ops)
    else:
        yaw, pitch, roll = _ZYX.extract(r, True, tol, ops)
    return x_angles_out(ops, roll, pitch, yaw, unit)


@blockwise((1,), generic=_x_rpy2r, kernel=any_args)
def rpy2r(*angles: object, order: str = "xyz", unit: str = "rad") -> FloatArray:
    """Rotation matrix from roll, pitch and yaw.

    ``order="xyz"``: ``R = Rx(roll) Ry(pitch) Rz(yaw)``;
    ``order="zyx"``: ``R = Rz(yaw) Ry(pitch) Rx(roll)``.

    Parameters
    ----------
    *angles : roll, pitch, yaw (floats or broadcastable arrays), or one array (..., 3)
    order : {"xyz", "zyx"}
    unit : {"rad", "deg"}

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> R = pk.rpy2r(0.1, 0.2, 0.3, order="zyx")
    >>> bool(np.allclose(R, pk.rotz(0.3) @ pk.roty(0.2) @ pk.rotx(0.1), atol=1e-15))
    True
    """
    if (
        type(order) is str
        and order == "xyz"
        and type(unit) is str
        and unit == "rad"
        and three_floats(angles)
    ):
        return single_matrix(xyz_entries, *angles)
    return _rpy(angles, order, unit, False)


@blockwise((1,), generic=_x_rpy2tr, kernel=any_args)
def rpy2tr(*angles: object, order: str = "xyz", unit: str = "rad") -> FloatArray:
    """Homogeneous transform ``[[rpy2r(roll, pitch, yaw, order), 0], [0, 1]]``.

    Parameters
    ----------
    *angles : roll, pitch, yaw (floats or broadcastable arrays), or one array (..., 3)
    order : {"xyz", "zyx"}
    unit : {"rad", "deg"}

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.rpy2tr(10, 20, 30, unit="deg").shape
    (4, 4)
    """
    return _rpy(angles, order, unit, True)


def tr2rpy(
    R: object,
    order: str = "xyz",
    unit: str = "rad",
    *,
    check: bool = True,
    atol: float | None = None,
) -> FloatArray:
    """Roll, pitch and yaw ``(r, p, y)`` of a rotation, the inverse of :func:`rpy2r`.

    Pitch in ``[-π/2, π/2]``, roll and yaw in ``(-π, π]``. At gimbal lock
    (``cos pitch = 0`` to rounding) roll is 0 and yaw carries the rest, so that
    ``rpy2r(tr2rpy(R))`` reproduces R.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3) or (..., 4, 4)
    order : {"xyz", "zyx"}
    unit : {"rad", "deg"}
    check : bool
        Refuse matrices that are not rotations (``False`` skips the test, for speed).
    atol : float, optional
        Tolerance of the test (:func:`isrot`); default 2e-6 (float64) or 1e-4 (float32).

    Returns
    -------
    ndarray, shape (..., 3)

    Raises
    ------
    ValueError
        For a bad ``order`` or ``unit``, or a matrix that is not a rotation
        (``check=True``).

    Notes
    -----
    Gradients (PyTorch, JAX): as :func:`tr2euler`; at gimbal lock (pitch ±π/2)
    the gradients of roll and pitch are 0 and that of yaw a unit vector. Where an angle
    is at the wrap ±π the map jumps; the gradient is that of the returned value's branch.

    Examples
    --------
    >>> import posekit as pk
    >>> pk.tr2rpy(pk.rpy2r(0.1, 0.2, 0.3))
    array([0.1, 0.2, 0.3])
    >>> pk.tr2rpy(pk.rpy2r(0.1, 0.2, 0.3, order="zyx"), order="zyx")
    array([0.1, 0.2, 0.3])
    """
    xyz = order_choice(order)
    if xyz and type(unit) is str and unit == "rad":
        r = fast_entries(R, check, atol)
        if r is not None:
            return np.array(xyz_angles(r, False, TOL64, ScalarOps))
    return _tr2rpy(R, xyz, unit, check, atol)


@blockwise((2, None, None, None, None), generic=_x_tr2rpy, kernel=any_args)
def _tr2rpy(R: object, xyz: bool, unit: str, check: object, atol: object) -> FloatArray:
    p, zero_last, order = (XYZ, False, (0, 1, 2)) if xyz else (_ZYX, True, (2, 1, 0))
    k = _kernels.euler_angles(p, R, zero_last, order, unit, (check, atol))
    if k is not None:
        return k
    unit_factor(unit)
    r, batch, dtype, xp = rotation_in(R, "R", check, atol)
    tol = lock_tol(dtype)
    if xyz:
        roll, pitch, yaw = XYZ.extract(r, False, tol, xp)
    else:
        yaw, pitch, roll = _ZYX.extract(r, True, tol, xp)
    return angles_out(roll, pitch, yaw, batch, dtype, unit)
