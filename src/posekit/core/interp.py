"""Interpolation of rotations and poses along geodesics.

Glossary
--------
slerp
    Spherical linear interpolation of unit quaternions,
    ``q(s) = (sin((1 - s) Ω) q0 + sin(s Ω) q1) / sin Ω`` with ``Ω`` the angle between q0
    and q1 on the 3-sphere; the rotation turns about one fixed axis at a constant rate,
    ``q(s) = q0 ⊗ (q0⁻¹ ⊗ q1)^s``.
shortest
    q and -q are the same rotation; with ``shortest=True`` q1 is negated when
    ``q0 · q1 < 0`` so that the path turns by at most 180 degrees.
pose interpolation
    ``T(s) = [[R(s), (1 - s) t0 + s t1], [0, 1]]``: rotation by slerp, translation linear.
broadcasting
    ``s`` broadcasts against the batch shape of the poses: one pair and ``s`` of shape
    ``(50,)`` gives 50 poses; N pairs and a scalar ``s`` give N. For every ``s`` against
    every pair, pass ``s[..., None]``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from operator import mul
from typing import TYPE_CHECKING, Any

import numpy as np

from .._checks import FloatArray, as_real, broadcast_shapes, fast_float, raise_where
from .._checks.poses import check_poses, rotation_block, single_pose_ok
from ._ops import (
    F64,
    LAZY,
    PI,
    ArrayOps,
    Ops,
    ScalarOps,
    assemble,
    cols,
    generic_in,
    lazy,
    other,
    single_entries,
    single_vector,
    stack_last,
)
from .quaternions import (
    generic_shepperd,
    q2r,
    r2q,
    r_entries,
    shepperd_single,
    unit_components,
    unit_quaternion,
    x_quat,
)
from .rotations import generic_rotation_in, generic_tol, hom_entries, tol_text

if TYPE_CHECKING:
    from ._generic import GenericOps

__all__ = ["qslerp", "trinterp"]

#: Below this angle between q0 and q1 the slerp weights are (1 - s, s) to rounding.
_LINEAR = 1e-8


def _weights(omega: Any, t: Any, xp: Ops) -> tuple[Any, Any]:
    """The slerp weights ``sin((1 - t) Ω) / sin Ω`` and ``sin(t Ω) / sin Ω``."""
    small = omega < _LINEAR
    so = xp.where(small, 1.0, xp.sin(omega))
    w0 = xp.where(small, 1.0 - t, xp.sin((1.0 - t) * omega) / so)
    w1 = xp.where(small, t, xp.sin(t * omega) / so)
    return w0, w1


def _single(e0: list[float] | None, e1: list[float], n: int, t: float) -> FloatArray:
    """trinterp of one pair of float64 matrices (flat entries, ``n`` = 3 or 4; ``e0`` None
    for the identity) at one fraction, on Python floats."""
    q0 = (
        [1.0, 0.0, 0.0, 0.0]
        if e0 is None
        else shepperd_single(rotation_block(e0) if n == 4 else e0)
    )
    q1 = shepperd_single(rotation_block(e1) if n == 4 else e1)
    q = slerp_components(q0, q1, t, ScalarOps, True)
    r = r_entries(q[0], q[1], q[2], q[3], 2.0 / sum(map(mul, q, q)))
    if n == 3:
        return assemble(r, None, 3, np.float64)
    p0 = (e0[3], e0[7], e0[11]) if e0 is not None else (0.0, 0.0, 0.0)
    p = tuple((1.0 - t) * a + t * b for a, b in zip(p0, (e1[3], e1[7], e1[11]), strict=True))
    return assemble(hom_entries(r, p), None, 4, np.float64)


def _x_unit(xp: Any, q: object, name: str) -> tuple[list[Any], GenericOps]:
    c, n2, ops = x_quat(xp, q, name)
    f = ops.inv_norm(n2)
    return [e * f for e in c], ops


def _safe_norm(ops: GenericOps, n2: Any) -> Any:
    """``sqrt(n2)`` with the double where at 0 (a finite gradient there)."""
    pos = n2 > 0.0
    return ops.where(pos, ops.sqrt(ops.where(pos, n2, 1.0)), 0.0)


def slerp_components(
    a: list[Any],
    b: list[Any],
    t: Any,
    ops: Ops,
    shortest: bool,
    refuse: Callable[[Any, str], None] | None = None,
) -> list[Any]:
    """:func:`qslerp` on quaternion components, the one formula of its NumPy, generic and
    single-pose paths and of :func:`trinterp`'s single pose. ``shortest=False`` needs
    ``refuse(bad, message)`` (default ``ops.refuse``, :class:`GenericOps`')."""
    if shortest:
        sign = ops.where(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] < 0.0, -1.0, 1.0)
        b = [sign * e for e in b]
    dm = _safe_norm(ops, sum((x - y) * (x - y) for x, y in zip(a, b, strict=True)))
    dp = _safe_norm(ops, sum((x + y) * (x + y) for x, y in zip(a, b, strict=True)))
    omega = 2.0 * ops.atan2(dm, dp)
    if not shortest:
        (refuse or ops.refuse)(
            omega >= PI, "q0 and q1: antipodal with shortest=False, the path is undetermined"
        )
    w0, w1 = _weights(omega, t, ops)
    return [w0 * x + w1 * y for x, y in zip(a, b, strict=True)]


def _x_qslerp(xp: Any, q0: object, q1: object, s: object, shortest: bool = True) -> Any:
    a, ops = _x_unit(xp, q0, "q0")
    b, o1 = _x_unit(xp, q1, "q1")
    ops.merge(o1)
    t = _x_fraction(xp, s, ops)
    return ops.out(ops.stack(slerp_components(a, b, t, ops, bool(shortest))), 1)


def _x_fraction(xp: Any, s: object, ops: GenericOps) -> Any:
    if isinstance(s, (int, float)):
        return ops.const(float(s))
    t, o = generic_in(s, xp, "s", ())
    ops.merge(o)
    return t


def qslerp(q0: object, q1: object, s: object, shortest: bool = True) -> FloatArray:
    """Spherical linear interpolation between unit quaternions.

    ``q(s) = (sin((1 - s) Ω) q0 + sin(s Ω) q1) / sin Ω``, ``Ω = 2 atan2(|q0 - q1|,
    |q0 + q1|)`` (accurate at every angle, unlike ``acos(q0 · q1)``). ``q(0) = q0`` and
    ``q(1) = q1`` exactly; the rotation rate is constant. Inputs are normalised first.

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
    s : float or array_like, shape (...)
        Fraction of the way from q0 to q1; values outside [0, 1] extrapolate.
    shortest : bool
        Negate q1 where ``q0 · q1 < 0``, so the path turns by at most 180 degrees.

    Returns
    -------
    ndarray, shape (broadcast(s, q0, q1 batch), 4)

    Raises
    ------
    ValueError
        For zero quaternions, or for ``q1 = -q0`` with ``shortest=False`` (a full turn
        about an undetermined axis).

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> q0, q1 = pk.r2q(np.eye(3)), pk.r2q(pk.rotz(1.0))
    >>> bool(np.allclose(pk.q2r(pk.qslerp(q0, q1, 0.25)), pk.rotz(0.25), atol=1e-15))
    True
    """
    if (type(q0) is not np.ndarray or type(q1) is not np.ndarray or type(s) is not float) and (
        xp := other(q0, q1, s, shortest)
    ) is not None:
        if xp is LAZY:
            return lazy(qslerp, q0, q1, s, shortest)
        return _x_qslerp(xp, q0, q1, s, shortest)
    e0, e1, f = single_vector(q0, 4), single_vector(q1, 4), fast_float(s)
    if e0 is not None and e1 is not None and f is not None and math.isfinite(f) and shortest:
        a1, b1 = unit_components(e0, None, F64, "q0"), unit_components(e1, None, F64, "q1")
        return np.array(slerp_components(a1, b1, f, ScalarOps, True))
    a = unit_quaternion(q0, "q0")
    b = unit_quaternion(q1, "q1")
    t = as_real(s, "s")
    batch = broadcast_shapes(a.shape[:-1], b.shape[:-1], ("q0", "q1"))
    batch = broadcast_shapes(t.shape, batch, ("s", "the poses"))
    c = slerp_components(cols(a, 4), cols(b, 4), t, ArrayOps, bool(shortest), raise_where)
    return np.broadcast_to(stack_last(c, batch, np.result_type(a, b, t)), (*batch, 4)).copy()


def _x_pose(xp: Any, T: object, name: str) -> tuple[list[Any], GenericOps, Any]:
    r, ops, a = generic_rotation_in(xp, T, name, True, None)
    if a.shape[-1] == 4:
        dev = [ops.abs(a[..., 3, k] - (0.0, 0.0, 0.0, 1.0)[k]) for k in range(4)]
        worst = ops.maximum(ops.maximum(dev[0], dev[1]), ops.maximum(dev[2], dev[3]))
        tol = generic_tol(ops, None)
        ops.refuse(
            worst > tol,
            f"{name}: expected a bottom row (0, 0, 0, 1) to within {tol_text(ops, tol)}",
        )
    return r, ops, a


def _x_trinterp(xp: Any, T0: object, T1: object, s: object = None) -> Any:
    if s is None:
        T0, T1, s = None, T0, T1
    r1, ops, a1 = _x_pose(xp, T1, "T" if T0 is None else "T1")
    n = a1.shape[-1]
    if T0 is None:
        a0 = xp.eye(n, dtype=ops.dtype, device=ops.device)
        r0 = [a0[i, j] for i in range(3) for j in range(3)]
    else:
        r0, o0, a0 = _x_pose(xp, T0, "T0")
        ops.merge(o0)
        if a0.shape[-1] != n:
            raise ValueError(
                "T0, T1: expected both of shape (..., 4, 4) or both (..., 3, 3), got shapes "
                f"{tuple(a0.shape)} and {tuple(a1.shape)}"
            )
    t = _x_fraction(xp, s, ops)
    q = slerp_components(generic_shepperd(r0, ops), generic_shepperd(r1, ops), t, ops, True)
    w, x, y, z = q
    e = r_entries(w, x, y, z, 2.0 / (w * w + x * x + y * y + z * z))
    if n == 4:
        p = tuple((1.0 - t) * a0[..., k, 3] + t * a1[..., k, 3] for k in range(3))
        e = hom_entries(e, p)
    out = ops.assemble(e, n)
    mask = xp.reshape(t, (*t.shape, 1, 1))
    out = ops.where(mask == 0.0, a0, out)  # the end points exactly
    return ops.out(ops.where(mask == 1.0, a1, out), 2)


def trinterp(T0: object, T1: object, s: object = None) -> FloatArray:
    """Interpolate poses: rotation by slerp, translation linearly.

    ``T(s) = [[R(s), (1 - s) t0 + s t1], [0, 1]]`` with ``R(s) = R0 (R0ᵀ R1)^s``; ``T(0)``
    and ``T(1)`` are T0 and T1 exactly. ``trinterp(T, s)`` (two arguments) interpolates
    from the identity to T. 3x3 rotations interpolate to 3x3 rotations.

    Parameters
    ----------
    T0, T1 : array_like, shape (..., 4, 4) or (..., 3, 3)
    s : float or array_like, shape (...)
        Fraction of the way from T0 to T1; broadcasts against the batch shape.

    Returns
    -------
    ndarray, shape (broadcast(s, T0, T1 batch), 4, 4) or (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> T = pk.transl(2, 0, 0) @ pk.trotz(1.0)
    >>> Ts = pk.trinterp(T, np.linspace(0, 1, 5))
    >>> Ts.shape, Ts[2, :3, 3]
    ((5, 4, 4), array([1., 0., 0.]))
    """
    if (type(T0) is not np.ndarray or type(T1) is not np.ndarray or type(s) is not float) and (
        xp := other(T0, T1, s)
    ) is not None:
        if xp is LAZY:
            return lazy(trinterp, T0, T1, s)
        return _x_trinterp(xp, T0, T1, s)
    frac = fast_float(s if s is not None else T1)
    if frac is not None:
        one = s is None
        e1 = single_entries(T0 if one else T1, 3, 4)
        e0 = None if one else single_entries(T0, 3, 4)
        if (
            e1 is not None
            and (one or (e0 is not None and len(e0) == len(e1)))
            and (math.isfinite(frac))
            and single_pose_ok(e1)
            and (e0 is None or single_pose_ok(e0))
        ):
            n = 4 if len(e1) == 16 else 3
            if frac == 0.0:
                return np.eye(n) if one else np.array(T0)
            if frac == 1.0:
                return np.array(T0 if one else T1)
            return _single(e0, e1, n, frac)
    a0: FloatArray
    if s is None:
        s, T1 = T1, T0
        a1 = as_real(T1, "T")
        sa = np.asarray(s)
        if sa.ndim >= 2 and sa.shape[-2:] == a1.shape[-2:]:
            raise TypeError("trinterp: s is missing (trinterp(T0, T1, s) or trinterp(T, s))")
        n = a1.shape[-1] if a1.ndim >= 2 else 0
        a0 = np.eye(n if n in (3, 4) else 4)
        names = ("T0", "T")
    else:
        a0, a1 = as_real(T0, "T0"), as_real(T1, "T1")
        names = ("T0", "T1")
    if a0.ndim < 2 or a0.shape[-2:] not in ((3, 3), (4, 4)) or a1.shape[-2:] != a0.shape[-2:]:
        raise ValueError(
            "T0, T1: expected both of shape (..., 4, 4) or both (..., 3, 3), got shapes "
            f"{a0.shape} and {a1.shape}"
        )
    check_poses(a0, names[0])
    check_poses(a1, names[1])
    t = as_real(s, "s")
    q = qslerp(r2q(a0, check=False), r2q(a1, check=False), t)
    R = q2r(q)
    batch = R.shape[:-2]
    if a0.shape[-1] == 3:
        out = R
    else:
        tt = t[..., None]
        out = np.zeros((*batch, 4, 4), dtype=R.dtype)
        out[..., :3, :3] = R
        out[..., :3, 3] = (1.0 - tt) * a0[..., :3, 3] + tt * a1[..., :3, 3]
        out[..., 3, 3] = 1.0
    mask = np.broadcast_to(t, batch)[..., None, None]
    out = np.where(mask == 0.0, a0, out)
    return np.where(mask == 1.0, a1, out)
