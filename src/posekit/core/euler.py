"""Three-angle representations: ZYZ Euler angles and every Euler/Cardan sequence.

Glossary
--------
ZYZ Euler angles (the toolbox's ``eul``)
    ``eul2r(φ, θ, ψ) = Rz(φ) Ry(θ) Rz(ψ)``; :func:`tr2eul` returns ``θ ∈ [0, π]`` (or
    ``[-π, 0]`` with ``flip=True``) and ``φ, ψ ∈ (-π, π]``.
sequence
    Three axis letters, scipy's rule: uppercase is intrinsic (``"ZYX"``:
    ``Rz(a) Ry(b) Rx(c)``), lowercase extrinsic (``"xyz"``: ``Rz(c) Ry(b) Rx(a)``). Proper
    Euler sequences repeat the first axis (``"ZYZ"``), Tait-Bryan (Cardan) ones use all three.
gimbal lock
    The middle angle at 0 or π (proper) or ±π/2 (Tait-Bryan), where only the sum or the
    difference of the outer angles is determined. posekit then sets the *first* angle to 0
    and gives the other the whole rotation, so that the matrix is reproduced exactly.

Method
------
Every sequence is reduced to one of two canonical ones, ZYZ or XYZ, by a signed permutation
of the axes (a proper rotation P with ``P R Pᵀ`` canonical). Angles are read by extracting
the outer angle that is kept, *undoing* it, and reading the last one from the remainder, so
that no angle is read from entries that vanish near gimbal lock; the middle angle comes
from ``atan2`` of two well-conditioned entries, never from ``acos`` or ``asin``.
"""

from __future__ import annotations

import math
from functools import cache
from typing import TYPE_CHECKING, Any

import numpy as np

from .._checks import (
    FAST_SCALARS,
    FloatArray,
    as_real,
    as_rotation_part,
    boolean,
    check_seq,
    choice,
    three,
    unit_factor,
)
from .._checks.poses import check_entries, default_atol
from . import _kernels
from ._ops import (
    F64,
    PI,
    ArrayOps,
    Ops,
    ScalarOps,
    any_args,
    assemble,
    blockwise,
    entries,
    fast_entries,
    generic_in,
    stack_last,
)
from .rotations import generic_rotation_in, hom_entries

if TYPE_CHECKING:
    from ._generic import GenericOps

__all__ = ["eul2r", "eul2tr", "euler2r", "euler2tr", "tr2eul", "tr2euler"]

_AXES = {"x": 0, "y": 1, "z": 2}
_ZERO3 = (0.0, 0.0, 0.0)


# -- the two canonical sequences, written once for floats and arrays ------------------


def _zyz_entries(c1: Any, s1: Any, c2: Any, s2: Any, c3: Any, s3: Any) -> tuple[Any, ...]:
    """Entries of ``Rz(a) Ry(b) Rz(c)``."""
    cc = c1 * c2
    sc = s1 * c2
    return (
        *(cc * c3 - s1 * s3, -cc * s3 - s1 * c3, c1 * s2),
        *(sc * c3 + c1 * s3, -sc * s3 + c1 * c3, s1 * s2),
        *(-s2 * c3, s2 * s3, c2),
    )


def xyz_entries(c1: Any, s1: Any, c2: Any, s2: Any, c3: Any, s3: Any) -> tuple[Any, ...]:
    """Entries of ``Rx(a) Ry(b) Rz(c)``."""
    cs = c1 * s2
    ss = s1 * s2
    return (
        *(c2 * c3, -c2 * s3, s2),
        *(c1 * s3 + ss * c3, c1 * c3 - ss * s3, -s1 * c2),
        *(s1 * s3 - cs * c3, s1 * c3 + cs * s3, c1 * c2),
    )


def _zyz_pairs(r: Any, zero_last: bool, tol: float, xp: Ops) -> tuple[Any, ...]:
    """The pairs ``(y, x)`` whose ``atan2`` are the angles ``a, b, c`` of
    ``Rz(a) Ry(b) Rz(c)`` (flat: ``ya, xa, yb, xb, yc, xc``), b in [0, pi]; at lock a = 0
    (or c = 0)."""
    r11, r12, r13, r21, r22, r23, r31, r32, r33 = r
    if not zero_last:
        sb, ca, sa, y, x = xp.polar(r23, r13, tol)
        return y, x, sb, r33, ca * r21 - sa * r11, ca * r22 - sa * r12
    sb, cc, sc, y, x = xp.polar(r32, -r31, tol)
    return -(sc * r11 + cc * r12), sc * r21 + cc * r22, sb, r33, y, x


def xyz_pairs(r: Any, zero_last: bool, tol: float, xp: Ops) -> tuple[Any, ...]:
    """The pairs ``(y, x)`` whose ``atan2`` are the angles ``a, b, c`` of
    ``Rx(a) Ry(b) Rz(c)`` (flat, as :func:`_zyz_pairs`), b in [-pi/2, pi/2]; at lock a = 0
    (or c = 0)."""
    r11, r12, r13, r21, r22, r23, r31, r32, r33 = r
    if not zero_last:
        cb, ca, sa, y, x = xp.polar(-r23, r33, tol)
        return y, x, r13, cb, ca * r21 + sa * r31, ca * r22 + sa * r32
    cb, cc, sc, y, x = xp.polar(-r12, r11, tol)
    return sc * r31 + cc * r32, sc * r21 + cc * r22, r13, cb, y, x


def atan2s(p: tuple[Any, ...], xp: Ops) -> tuple[Any, Any, Any]:
    """The ``atan2`` of the three pairs ``p`` (flat: ``y0, x0, y1, x1, y2, x2``)."""
    return xp.atan2(p[0], p[1]), xp.atan2(p[2], p[3]), xp.atan2(p[4], p[5])


def wrapped(t: tuple[Any, Any, Any], xp: Ops) -> tuple[Any, Any, Any]:
    """The angles from the ``atan2`` ``t`` of their pairs: the outer two in (-pi, pi] (an
    ``atan2`` of -pi becomes pi), the middle one as it is."""
    return xp.wrap(t[0]), t[1], xp.wrap(t[2])


def _zyz_angles(r: Any, zero_last: bool, tol: float, xp: Ops) -> tuple[Any, Any, Any]:
    """Angles of ``Rz(a) Ry(b) Rz(c)``, b in [0, pi]; at lock a = 0 (or c = 0)."""
    ya, xa, yb, xb, yc, xc = _zyz_pairs(r, zero_last, tol, xp)
    return xp.wrap(xp.atan2(ya, xa)), xp.atan2(yb, xb), xp.wrap(xp.atan2(yc, xc))


def xyz_angles(r: Any, zero_last: bool, tol: float, xp: Ops) -> tuple[Any, Any, Any]:
    """Angles of ``Rx(a) Ry(b) Rz(c)``, b in [-pi/2, pi/2]; at lock a = 0 (or c = 0)."""
    ya, xa, yb, xb, yc, xc = xyz_pairs(r, zero_last, tol, xp)
    return xp.wrap(xp.atan2(ya, xa)), xp.atan2(yb, xb), xp.wrap(xp.atan2(yc, xc))


# -- reduction of any sequence to a canonical one -------------------------------------


class _Plan:
    """How an intrinsic sequence maps onto ZYZ or XYZ by a signed axis permutation."""

    def __init__(self, seq: str) -> None:
        i, j, k = (_AXES[ch] for ch in seq.lower())
        self.proper = i == k
        perm = (3 - i - j, j, i) if self.proper else (i, j, k)
        parity = 1 if perm in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1
        signs = (parity, 1, 1) if self.proper else (1, 1, parity)
        self.third = 1 if self.proper else parity
        self.identity = perm == (0, 1, 2)
        self.read = tuple(
            (3 * perm[r] + perm[s], signs[r] * signs[s]) for r in range(3) for s in range(3)
        )
        write: list[tuple[int, int]] = [(0, 1)] * 9
        for idx, (src, sign) in enumerate(self.read):
            write[src] = (idx, sign)
        self.write = tuple(write)
        self.entries = _zyz_entries if self.proper else xyz_entries
        self.pairs_of = _zyz_pairs if self.proper else xyz_pairs

    def matrix(self, a: Any, b: Any, c: Any, xp: Ops) -> tuple[Any, ...]:
        if self.third < 0:
            c = -c
        e = self.entries(xp.cos(a), xp.sin(a), xp.cos(b), xp.sin(b), xp.cos(c), xp.sin(c))
        if self.identity:
            return e
        return tuple(e[i] if s > 0 else -e[i] for i, s in self.write)

    def pairs(self, r: Any, zero_last: bool, tol: float, xp: Ops) -> tuple[Any, ...]:
        """The pairs whose ``atan2`` give the angles (:meth:`finish`), flat."""
        if not self.identity:
            r = [r[i] if s > 0 else -r[i] for i, s in self.read]
        return self.pairs_of(r, zero_last, tol, xp)

    def finish(self, t: tuple[Any, Any, Any], xp: Ops) -> tuple[Any, Any, Any]:
        """The angles from the ``atan2`` ``t`` of the :meth:`pairs`."""
        a, b, c = wrapped(t, xp)
        if self.third < 0:
            c = xp.wrap(0.0 - c)
        return a, b, c

    def extract(self, r: Any, zero_last: bool, tol: float, xp: Ops) -> tuple[Any, Any, Any]:
        """The angles of the rotation with entries ``r``; at lock the first (or, with
        ``zero_last``, the last) is 0."""
        return self.finish(atan2s(self.pairs(r, zero_last, tol, xp), xp), xp)


@cache
def plan(seq: str) -> tuple[_Plan, bool]:
    """The plan of a sequence string and whether its angle order is reversed (extrinsic).

    ``seq`` is a string (:func:`~posekit._checks.check_seq` says so for anything else).
    """
    ok = (
        len(seq) == 3
        and (seq.isupper() or seq.islower())
        and all(ch in "xyz" for ch in seq.lower())
        and seq[0] != seq[1]
        and seq[1] != seq[2]
    )
    if not ok:
        raise ValueError(
            "seq: expected three axis letters from 'xyz', all uppercase (intrinsic) or all "
            f"lowercase (extrinsic), no axis twice in a row, got {seq!r}"
        )
    if seq.isupper():
        return _Plan(seq), False
    return _Plan(seq[::-1].upper()), True


ZYZ = plan("ZYZ")[0]
XYZ = plan("XYZ")[0]


# -- argument handling shared by all three-angle functions ----------------------------


def angles_in(
    args: tuple[object, ...], unit: str, names: tuple[str, str, str]
) -> tuple[Any, Any, Any, tuple[int, ...] | None, Any, Ops]:
    """Three angles in radians from ``f(a, b, c)`` or ``f(angles)``, with batch and dtype.

    Single angles come back as Python floats (batch None) for the fast path.
    """
    f = 1.0 if type(unit) is str and unit == "rad" else unit_factor(unit)
    if len(args) == 3:
        a, b, c = args
        fast = type(a) in FAST_SCALARS and type(b) in FAST_SCALARS and type(c) in FAST_SCALARS
    elif len(args) == 1 and type(args[0]) is np.ndarray and args[0].shape == (3,):
        a, b, c = args[0].tolist()
        fast = args[0].dtype is F64
    else:
        fast = False
    if fast:
        try:
            a, b, c = float(a) * f, float(b) * f, float(c) * f  # type: ignore[arg-type]
            fast = math.isfinite(a + b + c)
        except OverflowError:  # an int beyond float range: the validated path says so
            fast = False
        if fast:
            return a, b, c, None, np.float64, ScalarOps
    x, y, z = three(args, names)
    if f != 1.0:
        x, y, z = x * f, y * f, z * f
    return x, y, z, x.shape, x.dtype, ArrayOps


def angles_out(
    a: Any, b: Any, c: Any, batch: tuple[int, ...] | None, dtype: Any, unit: str
) -> FloatArray:
    """Stack three angles into ``(..., 3)``, converted from radians to ``unit``."""
    if batch is None and unit == "rad":
        return np.array((a, b, c))
    if unit != "rad":
        g = 1.0 / unit_factor(unit)
        a, b, c = a * g, b * g, c * g
    return stack_last((a, b, c), batch, dtype)


_WHAT = {3: "a rotation matrix", 4: "a rigid transform with a rotation part"}


def rotation_in(
    R: object, name: str = "R", check: object = True, atol: object = None
) -> tuple[Any, tuple[int, ...] | None, Any, Ops]:
    """The nine rotation entries of ``R`` (3x3 or 4x4, batched), with batch and dtype.

    With ``check`` (validated as a bool) the entries must be those of rotations to within
    ``atol`` (:func:`~posekit._checks.poses.check_entries`, computed from the entries
    read here, so on a blocked batch inside the same block); a ``ValueError`` names
    ``name`` and the batch index otherwise.
    """
    r = fast_entries(R, check, atol)
    if r is not None:
        return r, None, np.float64, ScalarOps
    checked = boolean(check, "check")
    full = as_real(R, name)
    a = as_rotation_part(full, name)
    e = entries(a)
    tol = default_atol(a, atol)
    if checked:
        check_entries(e, tol, name, _WHAT[full.shape[-1]])
    return e, a.shape[:-2], a.dtype, ArrayOps


_LOCK_TOL: dict[Any, float] = {}
for _t in (np.float32, np.float64):
    _LOCK_TOL[_t] = _LOCK_TOL[np.dtype(_t)] = 4.0 * float(np.finfo(_t).eps)


TOL64 = _LOCK_TOL[np.float64]


def x_angles_in(
    xp: Any, args: tuple[object, ...], unit: str, names: tuple[str, str, str]
) -> tuple[Any, Any, Any, GenericOps]:
    """:func:`angles_in` for the arrays of namespace ``xp``: ``f(a, b, c)`` or ``f(angles)``."""
    f = unit_factor(unit)
    if len(args) == 1:
        a, ops = generic_in(args[0], xp, "angles", (3,))
        x, y, z = a[..., 0], a[..., 1], a[..., 2]
    elif len(args) == 3:
        first = next(a for a in args if not isinstance(a, (int, float)))
        ops = generic_in(first, xp, names[0], ())[1]
        x, y, z = (
            ops.const(float(a)) if isinstance(a, (int, float)) else _x_angle(xp, a, n, ops)
            for a, n in zip(args, names, strict=True)
        )
        x, y, z = xp.broadcast_arrays(x, y, z)
    else:
        raise TypeError(f"expected 1 or 3 positional arguments (angles), got {len(args)}")
    return x * f, y * f, z * f, ops


def _x_angle(xp: Any, a: object, name: str, ops: GenericOps) -> Any:
    v, o = generic_in(a, xp, name, ())
    ops.merge(o)
    return v


def x_angles_out(ops: GenericOps, a: Any, b: Any, c: Any, unit: str) -> Any:
    """:func:`angles_out` on the generic path."""
    g = 1.0 / unit_factor(unit)
    return ops.out(ops.stack((a * g, b * g, c * g) if g != 1.0 else (a, b, c)), 1)


def x_lock_tol(ops: GenericOps) -> float:
    """:func:`lock_tol` for the dtype of ``ops``: 4 machine epsilons."""
    return 4.0 * float(ops.xp.finfo(ops.dtype).eps)


def lock_tol(dtype: Any) -> float:
    """Below this sine (cosine) of the middle angle a sequence is at gimbal lock."""
    return _LOCK_TOL[dtype]


def matrix_out(
    e: tuple[Any, ...], batch: tuple[int, ...] | None, dtype: Any, hom: bool
) -> FloatArray:
    """Assemble 9 rotation entries as ``(..., 3, 3)`` or, with ``hom``, ``(..., 4, 4)``."""
    if hom:
        return assemble(hom_entries(e, _ZERO3), batch, 4, dtype)
    return assemble(e, batch, 3, dtype)


# -- ZYZ Euler angles ------------------------------------------------------------------


def three_floats(args: tuple[object, ...]) -> bool:
    """Whether ``args`` are three finite Python (or NumPy float64) numbers."""
    if len(args) != 3:
        return False
    a, b, c = args
    t = FAST_SCALARS
    if not (type(a) in t and type(b) in t and type(c) in t):
        return False
    try:
        return math.isfinite(float(a) + float(b) + float(c))  # type: ignore[arg-type]
    except OverflowError:
        return False


def single_matrix(entries_of: Any, a: Any, b: Any, c: Any) -> FloatArray:
    """A canonical sequence's 3x3 matrix at three Python-float angles."""
    cos, sin = math.cos, math.sin
    e = entries_of(cos(a), sin(a), cos(b), sin(b), cos(c), sin(c))
    return np.array(e).reshape(3, 3)


def _eul(args: tuple[object, ...], unit: str, hom: bool) -> FloatArray:
    k = _kernels.euler_matrix(ZYZ, args, unit, (0, 1, 2), hom)
    if k is not None:
        return k
    a, b, c, batch, dtype, xp = angles_in(args, unit, ("phi", "theta", "psi"))
    return matrix_out(ZYZ.matrix(a, b, c, xp), batch, dtype, hom)


def _x_eul2r(xp: Any, *angles: object, unit: str = "rad", hom: bool = False) -> Any:
    a, b, c, ops = x_angles_in(xp, angles, unit, ("phi", "theta", "psi"))
    return ops.matrix(ZYZ.matrix(a, b, c, ops), hom)


def _x_eul2tr(xp: Any, *angles: object, unit: str = "rad") -> Any:
    return _x_eul2r(xp, *angles, unit=unit, hom=True)


@blockwise((1,), generic=_x_eul2r, kernel=any_args)
def eul2r(*angles: object, unit: str = "rad") -> FloatArray:
    """Rotation matrix from ZYZ Euler angles: ``R = Rz(φ) Ry(θ) Rz(ψ)``.

    Parameters
    ----------
    *angles : phi, theta, psi (floats or broadcastable arrays), or one array (..., 3)
    unit : {"rad", "deg"}

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> R = pk.eul2r(0.1, 0.2, 0.3)
    >>> bool(np.allclose(R, pk.rotz(0.1) @ pk.roty(0.2) @ pk.rotz(0.3), atol=1e-15))
    True
    """
    if type(unit) is str and unit == "rad" and three_floats(angles):
        return single_matrix(_zyz_entries, *angles)
    return _eul(angles, unit, False)


@blockwise((1,), generic=_x_eul2tr, kernel=any_args)
def eul2tr(*angles: object, unit: str = "rad") -> FloatArray:
    """Homogeneous transform from ZYZ Euler angles: ``[[Rz(φ) Ry(θ) Rz(ψ), 0], [0, 1]]``.

    Parameters
    ----------
    *angles : phi, theta, psi (floats or broadcastable arrays), or one array (..., 3)
    unit : {"rad", "deg"}

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.eul2tr([[0.1, 0.2, 0.3], [0.0, 0.0, 0.0]]).shape
    (2, 4, 4)
    """
    return _eul(angles, unit, True)


def tr2eul(
    R: object,
    flip: bool = False,
    unit: str = "rad",
    *,
    check: bool = True,
    atol: float | None = None,
) -> FloatArray:
    """ZYZ Euler angles ``(φ, θ, ψ)`` of a rotation, ``R = Rz(φ) Ry(θ) Rz(ψ)``.

    Returns ``θ ∈ [0, π]``, or with ``flip=True`` the other solution ``θ ∈ [-π, 0]``;
    ``φ, ψ ∈ (-π, π]``. At gimbal lock (``sin θ = 0`` to rounding) ``φ = 0`` and ψ carries
    the rest, so that ``eul2r(tr2eul(R))`` reproduces R.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3) or (..., 4, 4)
    flip : bool
        Return the solution with ``θ ≤ 0``.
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
        For a matrix that is not a rotation (``check=True``): a reflection, or
        ``|RᵀR - I| > atol``.

    Notes
    -----
    Gradients (PyTorch, JAX): as :func:`tr2euler`; at gimbal lock (θ = 0 or π)
    the gradients of φ and θ are 0 and that of ψ a unit vector.

    Examples
    --------
    >>> import posekit as pk
    >>> pk.tr2eul(pk.eul2r(0.1, 0.2, 0.3))
    array([0.1, 0.2, 0.3])
    >>> pk.tr2eul(pk.eul2r(0.1, -0.2, 0.3))  # (-π + 0.1, 0.2, -π + 0.3)
    array([-3.04159265,  0.2       , -2.84159265])
    """
    if flip is False and type(unit) is str and unit == "rad":
        r = fast_entries(R, check, atol)
        if r is not None:
            return np.array(_zyz_angles(r, False, TOL64, ScalarOps))
    return _tr2eul(R, boolean(flip, "flip"), unit, check, atol)


def _x_tr2eul(xp: Any, R: object, flip: bool, unit: str, check: object, atol: object) -> Any:
    unit_factor(unit)
    r, ops, _ = generic_rotation_in(xp, R, "R", check, atol)
    tol = x_lock_tol(ops)
    a, b, c = _zyz_angles(r, False, tol, ops)
    if flip:
        moved = ops.hypot(r[2], r[5]) > tol
        a = ops.where(moved, ops.wrap(a + PI), a)
        c = ops.where(moved, ops.wrap(c + PI), c)
        b = -b
    return x_angles_out(ops, a, b, c, unit)


@blockwise((2, None, None, None, None), generic=_x_tr2eul, kernel=any_args)
def _tr2eul(R: object, flip: bool, unit: str, check: object, atol: object) -> FloatArray:
    k = _kernels.euler_angles(ZYZ, R, False, (0, 1, 2), unit, (check, atol), flip)
    if k is not None:
        return k
    unit_factor(unit)
    r, batch, dtype, xp = rotation_in(R, "R", check, atol)
    tol = lock_tol(dtype)
    a, b, c = _zyz_angles(r, False, tol, xp)
    if flip:
        a, b, c = zyz_flip(r, (a, b, c), tol, xp)
    return angles_out(a, b, c, batch, dtype, unit)


def zyz_flip(r: Any, abc: tuple[Any, Any, Any], tol: float, xp: Ops) -> tuple[Any, Any, Any]:
    """The other ZYZ solution of the rotation with entries ``r``, ``θ ≤ 0``: ``φ`` and
    ``ψ`` moved by π (unless at lock, where ``|r13, r23|`` <= ``tol``), ``θ`` negated."""
    a, b, c = abc
    moved = xp.hypot(r[2], r[5]) > tol
    return xp.where(moved, xp.wrap(a + PI), a), -b, xp.where(moved, xp.wrap(c + PI), c)


# -- every other sequence --------------------------------------------------------------


def _euler(seq: str, args: tuple[object, ...], unit: str, hom: bool) -> FloatArray:
    p, reverse = plan(check_seq(seq))
    k = _kernels.euler_matrix(p, args, unit, (2, 1, 0) if reverse else (0, 1, 2), hom)
    if k is not None:
        return k
    a, b, c, batch, dtype, xp = angles_in(args, unit, ("a", "b", "c"))
    if reverse:
        a, c = c, a
    return matrix_out(p.matrix(a, b, c, xp), batch, dtype, hom)


def _x_euler2r(xp: Any, seq: str, *angles: object, unit: str = "rad", hom: bool = False) -> Any:
    p, reverse = plan(check_seq(seq))
    a, b, c, ops = x_angles_in(xp, angles, unit, ("a", "b", "c"))
    if reverse:
        a, c = c, a
    return ops.matrix(p.matrix(a, b, c, ops), hom)


def _x_euler2tr(xp: Any, seq: str, *angles: object, unit: str = "rad") -> Any:
    return _x_euler2r(xp, seq, *angles, unit=unit, hom=True)


@blockwise((None, 1), generic=_x_euler2r, kernel=any_args)
def euler2r(seq: str, *angles: object, unit: str = "rad") -> FloatArray:
    """Rotation matrix from the angles of any Euler/Cardan sequence (scipy's rule).

    Intrinsic ``"ABC"`` (uppercase): ``R = R_A(a) R_B(b) R_C(c)``; extrinsic ``"abc"``
    (lowercase): ``R = R_C(c) R_B(b) R_A(a)``.

    Parameters
    ----------
    seq : str
        Three axis letters, e.g. ``"ZYX"``, ``"XYZ"``, ``"zxz"``.
    *angles : a, b, c (floats or broadcastable arrays), or one array (..., 3)
    unit : {"rad", "deg"}

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> R = pk.euler2r("ZYX", 0.1, 0.2, 0.3)
    >>> bool(np.allclose(R, pk.rotz(0.1) @ pk.roty(0.2) @ pk.rotx(0.3), atol=1e-15))
    True
    """
    return _euler(seq, angles, unit, False)


@blockwise((None, 1), generic=_x_euler2tr, kernel=any_args)
def euler2tr(seq: str, *angles: object, unit: str = "rad") -> FloatArray:
    """Homogeneous transform ``[[euler2r(seq, a, b, c), 0], [0, 1]]``.

    Parameters
    ----------
    seq : str
        Three axis letters, e.g. ``"ZYX"``, ``"XYZ"``, ``"zxz"``.
    *angles : a, b, c (floats or broadcastable arrays), or one array (..., 3)
    unit : {"rad", "deg"}

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.euler2tr("xyz", [0.1, 0.2, 0.3]).shape
    (4, 4)
    """
    return _euler(seq, angles, unit, True)


def _x_tr2euler(
    xp: Any, R: object, seq: str, unit: str = "rad", *, check: bool = True, atol: object = None
) -> Any:
    p, reverse = plan(check_seq(seq))
    unit_factor(unit)
    r, ops, _ = generic_rotation_in(xp, R, "R", check, atol)
    a, b, c = p.extract(r, reverse, x_lock_tol(ops), ops)
    if reverse:
        a, c = c, a
    return x_angles_out(ops, a, b, c, unit)


@blockwise((2, None), generic=_x_tr2euler, kernel=any_args)
def tr2euler(
    R: object, seq: str, unit: str = "rad", *, check: bool = True, atol: float | None = None
) -> FloatArray:
    """Angles ``(a, b, c)`` of a rotation in any Euler/Cardan sequence (scipy's rule).

    The inverse of :func:`euler2r`. Outer angles in ``(-π, π]``; the middle one in
    ``[0, π]`` (proper Euler, e.g. ``"ZYZ"``) or ``[-π/2, π/2]`` (Tait-Bryan, e.g.
    ``"ZYX"``). At gimbal lock the first angle ``a`` is 0.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3) or (..., 4, 4)
    seq : str
        Three axis letters, e.g. ``"ZYX"``, ``"XYZ"``, ``"zxz"``.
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
        For a bad ``seq``, or a matrix that is not a rotation (``check=True``).

    Notes
    -----
    Gradients (PyTorch, JAX): exact away from gimbal lock (large, ~1/sin b, just
    beside it, as the map is). At the lock the angles are not differentiable; the
    gradient is that of the lock branch: 0 for ``a`` (held at 0) and for the middle
    angle ``b``, and for ``c`` a unit vector (c is the free angle about the locked axis),
    so ``|J| = 1``.

    Examples
    --------
    >>> import posekit as pk
    >>> pk.tr2euler(pk.euler2r("zxy", 0.1, 0.2, 0.3), "zxy")
    array([0.1, 0.2, 0.3])
    """
    p, reverse = plan(check_seq(seq))
    order = (2, 1, 0) if reverse else (0, 1, 2)
    k = _kernels.euler_angles(p, R, reverse, order, unit, (check, atol))
    if k is not None:
        return k
    unit_factor(unit)
    r, batch, dtype, xp = rotation_in(R, "R", check, atol)
    a, b, c = p.extract(r, reverse, lock_tol(dtype), xp)
    if reverse:
        a, c = c, a
    return angles_out(a, b, c, batch, dtype, unit)


def order_choice(order: object) -> bool:
    """Validate a roll-pitch-yaw ``order``: True for ``"xyz"``, False for ``"zyx"``."""
    if type(order) is str and order == "xyz":
        return True
    return choice(order, "order", ("xyz", "zyx")) == "xyz"
