"""Exponential coordinates: the exponential and logarithm of SO(3) and SE(3), the adjoint
and the Jacobians.

Glossary
--------
rotation vector ω
    ``ω = θ n``, shape ``(..., 3)``; ``[ω]x = skew(ω)`` is its so(3) matrix.
twist ξ
    ``ξ = (v, ω)``, translation part first, shape ``(..., 6)``; ``skewa(ξ)`` is its se(3)
    matrix ``[[ [ω]x, v ], [0, 0]]``.
exponential
    ``exp([ω]x) = I + A [ω]x + B [ω]x²`` and ``exp(skewa(ξ)) = [[exp([ω]x), V v], [0, 1]]``
    with ``V = I + B [ω]x + C [ω]x²``, ``A = sin θ / θ``, ``B = (1 - cos θ) / θ²``,
    ``C = (θ - sin θ) / θ³``, ``θ = |ω|``.
logarithm
    ω is read from the unit quaternion of Shepperd's method, ``θ = 2 atan2(|q_v|, q_s)``,
    ``ω = θ q_v / |q_v|``: exact to rounding at every angle, 180 degrees included (the
    ``acos((trace - 1) / 2)`` formula loses 1e-3 rad at π - 1e-7). Then
    ``v = V⁻¹ t`` with ``V⁻¹ = I - [ω]x / 2 + D [ω]x²``, ``D = (1 - (θ/2) cot(θ/2)) / θ²``.
Jacobians
    ``exp(x + δ) ≈ exp(J_l(x) δ) exp(x) ≈ exp(x) exp(J_r(x) δ)``; ``J_l(ω) = V(ω)`` and
    ``J_r(x) = J_l(-x)``. For SE(3) (Barfoot's ordering, translation first)
    ``J_l = [[J, Q], [0, J]]``.
small angles
    A, B, C, D and the coefficients of Q use their Taylor series below θ = 0.1, where the
    closed forms divide small differences by small numbers.
huge and tiny vectors
    ω is rescaled, ``ω = m u`` with ``|u|`` near 1 (:func:`~posekit.core._ops.scaled`), and
    each coefficient is taken times the power of m it meets, ``X m^k = X θ^k / |u|^k``, so
    no square of a component overflows or underflows. Any ω whose norm θ is a finite float
    gives a finite rotation, ``angvec2r(θ, ω / θ)`` to rounding (sin θ and cos θ of the
    float θ, reduced exactly; beyond ~1e16 the angle means no more than that float). An ω
    whose norm exceeds the float range (components near 1e308) is a ``ValueError`` naming
    ``x``. The generic path (other array libraries) rescales the same way, by
    :meth:`~posekit.core._ops.GenericOps.scale_free` from NumPy's threshold, with a
    ``where`` (no branch on values under ``jax.jit``) and the scale cut from the gradient.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from .._checks import FloatArray, as_real, as_shaped, broadcast_shapes, raise_where
from .._checks.poses import (
    check_skew,
    fast_check_bottom_rows,
    rotation_block,
    single_skew_ok,
)
from . import _kernels
from ._ops import (
    F64,
    LAZY,
    ArrayOps,
    Ops,
    ScalarOps,
    any_args,
    assemble,
    blockwise,
    cols,
    generic_in,
    lazy,
    other,
    row_norms,
    scaled,
    single_entries,
    single_vector,
    stack_last,
    unit_rows,
)
from .angvec import rodrigues
from .euler import matrix_out
from .quaternions import generic_shepperd, shepperd
from .rotations import (
    generic_rotation_in,
    generic_tol,
    hom_entries,
    skew,
    skew_entries,
    skewa_entries,
    tol_text,
)

if TYPE_CHECKING:
    from ._generic import GenericOps

__all__ = ["screw2tw", "tr2adjoint", "trexp", "trjacl", "trjacr", "trlog", "tw2screw"]

#: Below this angle the coefficients are summed from their Taylor series in θ², whose
#: truncation error there is below 1e-20; above it the closed forms lose at most
#: ``eps / θ²`` relative, which the powers of θ they multiply bring back to rounding.
_SMALL = 0.1

#: Above this |φ|, Q is evaluated on the unit vector φ / |φ|: its terms are cubic in φ
#: and their coefficients carry one more power (|φ|⁴ stays below the float range).
_CUBE_SAFE = {np.dtype(np.float64): 1e60, np.dtype(np.float32): 1e7}

_SINGULAR = (
    "x: the inverse Jacobian is not finite: |ω| is a non-zero multiple of 2π, or so large "
    "that its entries overflow"
)
_HUGE = (
    "x: expected a rotation vector whose norm is a finite float (below 1.8e308 in float64, "
    "3.4e38 in float32), got a larger one"
)


def _taylor(term: Any) -> tuple[float, ...]:
    return tuple(term(k) for k in range(7))


_A = _taylor(lambda k: (-1) ** k / math.factorial(2 * k + 1))
_B = _taylor(lambda k: (-1) ** k / math.factorial(2 * k + 2))
_C = _taylor(lambda k: (-1) ** k / math.factorial(2 * k + 3))
_C3 = _taylor(lambda k: (-1) ** k / math.factorial(2 * k + 4))
_C4 = _taylor(lambda k: (-1) ** k * (k + 1) / math.factorial(2 * k + 5))
#: |B_2k| / (2k)! for k = 1..7, the series of D.
_D = tuple(
    b / math.factorial(2 * k)
    for k, b in enumerate((1 / 6, 1 / 30, 1 / 42, 1 / 30, 5 / 66, 691 / 2730, 7 / 6), start=1)
)


def _series(t2: Any, coeffs: tuple[float, ...]) -> Any:
    """``Σ coeffs[k] t2^k`` by Horner's rule."""
    if type(t2) is float and t2 == 0.0:
        return coeffs[0]  # the same value: a shortcut for the single-pose path's t2 = 0
    out = coeffs[-1]
    for c in coeffs[-2::-1]:
        out = out * t2 + c
    return out


def _cross(a: Any, b: Any) -> tuple[Any, Any, Any]:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _parts(theta: Any, r: Any, xp: Ops) -> tuple[Any, ...]:
    """``(small, θs, rs, θ², sin θs, sin(θs/2))``: θ and r replaced by 1 where θ is small
    (the double where: the closed forms never see 0), θ² by 0 where θ is not small (no
    overflow for huge θ)."""
    small = theta < _SMALL
    ts = xp.where(small, 1.0, theta)
    tm = xp.where(small, theta, 0.0)
    return small, ts, xp.where(small, 1.0, r), tm * tm, xp.sin(ts), xp.sin(0.5 * ts)


def _abc(parts: tuple[Any, ...], m: Any, xp: Ops, twist: bool) -> tuple[Any, ...]:
    """``(A m, B m²)``, and with ``twist`` also ``(B m, C m²)``, for ``ω = m u``,
    ``|u| = r``, ``θ = m r`` (``parts`` is :func:`_parts` of θ and r).

    ``A = sin θ/θ``, ``B = (1 - cos θ)/θ²``, ``C = (θ - sin θ)/θ³``; times powers of m
    they act on u: ``exp([ω]x) = I + (A m) [u]x + (B m²) [u]x²`` and
    ``V = J_l = I + (B m) [u]x + (C m²) [u]x²``. Written through ``X m^k = X θ^k / r^k``
    they neither overflow nor underflow for any finite θ.
    """
    small, ts, rs, t2, s, h = parts
    hh = 2.0 * h * h
    sb = _series(t2, _B)
    mm = m * m if type(m) is float else m * xp.where(small, m, 1.0)  # no overflow warning
    a = xp.where(small, _series(t2, _A) * m, s / rs)
    b = xp.where(small, sb * mm, hh / (rs * rs))
    if not twist:
        return a, b
    b1 = xp.where(small, sb * m, hh / ts / rs)
    return a, b, b1, xp.where(small, _series(t2, _C) * mm, (ts - s) / ts / (rs * rs))


def _d(theta: Any, xp: Ops, r: Any = None, m: Any = 1.0) -> Any:
    """``D m²`` with ``D = (1 - (θ/2) cot(θ/2)) / θ²``, the coefficient of ``[ω]x²`` in
    ``V⁻¹`` (``r = θ / m`` as in :func:`_abc`; ``r`` None for ``m = 1``)."""
    small = theta < _SMALL
    ts = xp.where(small, 1.0, theta)
    rs = ts if r is None else xp.where(small, 1.0, r)
    half = 0.5 * ts
    direct = (1.0 - half * xp.cos(half) / xp.sin(half)) / (rs * rs)
    tm = xp.where(small, theta, 0.0)
    return xp.where(small, _series(tm * tm, _D) * m * xp.where(small, m, 1.0), direct)


def _rotvec(w: Any, batch: tuple[int, ...] | None) -> tuple[Any, Any, Any, Any]:
    """``(u, r, m, θ)``: the rotation vector ``ω = m u`` rescaled (:func:`scaled`), with
    ``r = |u|`` and ``θ = |ω| = m r``, computed without overflow or underflow.

    Raises ``ValueError`` naming ``x`` where ``|ω|`` itself exceeds the float range.
    """
    u, n2, m = scaled(w, batch)
    if batch is None:
        r = math.sqrt(n2)
        theta = m * r
        if theta == math.inf:
            raise ValueError(_HUGE)
        return u, r, m, theta
    r = np.sqrt(n2)
    with np.errstate(over="ignore"):
        theta = m * r
    raise_where(theta == np.inf, _HUGE)
    return u, r, m, theta


def _vmul(w: Any, u: Any, b: Any, c: Any) -> tuple[Any, Any, Any]:
    """``u + b (w × u) + c w × (w × u)``: ``V u``, ``V⁻¹ u`` and the Jacobians' action."""
    wu = _cross(w, u)
    wwu = _cross(w, wu)
    return (
        u[0] + b * wu[0] + c * wwu[0],
        u[1] + b * wu[1] + c * wwu[1],
        u[2] + b * wu[2] + c * wwu[2],
    )


# -- input forms ---------------------------------------------------------------------


def _tangent(x: object) -> tuple[Any, tuple[int, ...] | None, Any, Ops]:
    """Components of a rotation vector (3) or twist (6), from a vector or a matrix form."""
    e = single_vector(x, 3) or single_vector(x, 6)
    if e is not None:
        return e, None, np.float64, ScalarOps
    s = single_entries(x, 3, 4)
    if s is not None and len(s) == 9 and single_skew_ok(s):
        return [s[7], s[2], s[3]], None, np.float64, ScalarOps
    if s is not None and len(s) == 16 and s[12:] == [0.0] * 4 and single_skew_ok(rotation_block(s)):
        return [s[3], s[7], s[11], s[9], s[2], s[4]], None, np.float64, ScalarOps
    a = as_real(x, "x")
    if a.ndim >= 2 and a.shape[-2:] == (3, 3):
        check_skew(a, "x")
        c = [a[..., 2, 1], a[..., 0, 2], a[..., 1, 0]]
        return c, a.shape[:-2], a.dtype, ArrayOps
    if a.ndim >= 2 and a.shape[-2:] == (4, 4):
        check_skew(a[..., :3, :3], "x")
        raise_where(
            np.abs(a[..., 3, :]).max(axis=-1) > 0.0,
            "x: expected an se(3) matrix with bottom row (0, 0, 0, 0)",
        )
        c = [a[..., 0, 3], a[..., 1, 3], a[..., 2, 3], a[..., 2, 1], a[..., 0, 2], a[..., 1, 0]]
        return c, a.shape[:-2], a.dtype, ArrayOps
    if a.ndim >= 1 and a.shape[-1] in (3, 6):
        return [a[..., k] for k in range(a.shape[-1])], a.shape[:-1], a.dtype, ArrayOps
    raise ValueError(
        f"x: expected shape (..., 3), (..., 6), (..., 3, 3) or (..., 4, 4), got shape {a.shape}"
    )


# -- exponential and logarithm -----------------------------------------------------


def _x_tangent(xp: Any, x: object) -> tuple[list[Any], GenericOps, Any]:
    """:func:`_tangent` for the arrays of namespace ``xp``, and the array read."""
    shape = tuple(x.shape)  # type: ignore[attr-defined]
    if len(shape) >= 2 and shape[-2:] in ((3, 3), (4, 4)):
        a, ops = generic_in(x, xp, "x", shape[-2:])
        s = a[..., :3, :3]
        asym = xp.max(ops.abs(s + xp.matrix_transpose(s)), axis=(-2, -1))
        tol = 1e-5 if xp.finfo(ops.dtype).bits == 32 else 1e-10
        big = ops.maximum(ops.const(1.0), xp.max(ops.abs(s), axis=(-2, -1)))
        ops.refuse(asym > tol * big, "x: expected skew-symmetric matrices (S = -Sᵀ)")
        c = [a[..., 2, 1], a[..., 0, 2], a[..., 1, 0]]
        if shape[-1] == 4:
            ops.refuse(
                xp.max(ops.abs(a[..., 3, :]), axis=-1) > 0.0,
                "x: expected an se(3) matrix with bottom row (0, 0, 0, 0)",
            )
            c = [a[..., 0, 3], a[..., 1, 3], a[..., 2, 3], *c]
        return c, ops, a
    if len(shape) >= 1 and shape[-1] in (3, 6):
        a, ops = generic_in(x, xp, "x", shape[-1:])
        return cols(a, shape[-1]), ops, a
    raise ValueError(
        f"x: expected shape (..., 3), (..., 6), (..., 3, 3) or (..., 4, 4), got shape {shape}"
    )


def _x_rotvec(ops: GenericOps, w: list[Any], a: Any, k: int = 1) -> tuple[Any, Any, Any, Any]:
    """:func:`_rotvec` on the generic path: ``(u, r, m, θ)`` with ``ω = m u`` rescaled
    where ``|ω|²`` is not a normal number (:meth:`GenericOps.scale_free`; ``a`` the
    array read, ``k`` trailing dimensions), ``r = |u|`` and ``θ = m r``; r by the double
    where and θ = 0 at ω = 0, so that gradients stay finite there. Refuses NaN and
    infinity in ``a``, and ``|ω|`` beyond the float range (``_HUGE``)."""
    with ops.quiet(over="ignore", under="ignore"):  # rescaled just below
        n2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2]
    # rescaled from NumPy's threshold (scaled's), so that θ is the same float: beyond
    # 1e16 its last bit decides the rotation
    hi = 1e280 if ops.xp.finfo(ops.dtype).bits == 64 else 1e30
    u, n2, m = ops.scale_free(w, ops.where(n2 > hi, math.inf, n2), a, k, "x", None)
    pos = n2 > 0.0
    r = ops.sqrt(ops.where(pos, n2, 1.0))
    with ops.quiet(over="ignore"):  # refused just below
        theta = ops.where(pos, m * r, 0.0)
    ops.refuse(theta == math.inf, _HUGE)
    if type(m) is not float:  # rescaled somewhere (always under tracing)
        # near the top of the range u becomes a unit vector: r = 1, so that no product of
        # θ and powers of r overflows (XLA turns a / θ / r into a / (θ r))
        g = ops.stop(ops.where(theta > 0.25 * float(ops.xp.finfo(ops.dtype).max), r, 1.0))
        u, r, m = [e / g for e in u], r / g, m * g
    return u, r, m, theta


def _x_trexp(xp: Any, x: object) -> Any:
    shape = tuple(x.shape)  # type: ignore[attr-defined]
    if shape[-1:] == (3,) and shape[-2:] != (3, 3):  # a rotation vector: read once
        v, ops = generic_in(x, xp, "x", (3,), finite=False)
        c = cols(v, 3)
    else:
        c, ops, v = _x_tangent(xp, x)
    u, n, m, theta = _x_rotvec(ops, c[-3:], v, v.ndim - len(c[0].shape))
    a, b, *bc = _abc(_parts(theta, n, ops), m, ops, len(c) == 6)
    r = rodrigues(a, b, *u)
    if not bc:
        return ops.out(ops.assemble(r, 3), 2)
    t = _vmul(u, c[:3], *bc)
    return ops.out(ops.assemble(hom_entries(r, t), 4), 2)


@blockwise((1,), generic=_x_trexp, kernel=any_args)
def trexp(x: object) -> FloatArray:
    """Exponential map of so(3) or se(3): rotation vector or twist to rotation or transform.

    ``trexp(ω) = I + A [ω]x + B [ω]x²`` (Rodrigues) for ``ω`` of shape ``(..., 3)`` or its
    skew matrix ``(..., 3, 3)``; ``trexp(ξ) = [[trexp(ω), V v], [0, 1]]`` for the twist
    ``ξ = (v, ω)`` of shape ``(..., 6)`` or its se(3) matrix ``(..., 4, 4)``. The trailing
    shape decides; a ``(..., 3, 3)`` input must be skew-symmetric.

    Parameters
    ----------
    x : array_like, shape (..., 3), (..., 6), (..., 3, 3) or (..., 4, 4)

    Returns
    -------
    ndarray, shape (..., 3, 3) or (..., 4, 4)

    Raises
    ------
    ValueError
        For a ``(..., 3, 3)`` or ``(..., 4, 4)`` input that is not in so(3) or se(3), or a
        rotation vector whose norm exceeds the float range. Any other finite ω, however
        large (1e200) or small (subnormal), gives a finite result: for a huge θ the
        rotation ``angvec2r(θ, ω / θ)`` of the float θ.

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> bool(np.allclose(pk.trexp([0, 0, 0.3]), pk.rotz(0.3), atol=1e-15))
    True
    >>> pk.trexp([1, 2, 3, 0, 0, 0])[:3, 3]
    array([1., 2., 3.])
    """
    if (k := _kernels.trexp(x)) is not None:
        return k
    c, batch, dtype, xp = _tangent(x)
    u, n, m, theta = _rotvec(c[-3:], batch)
    a, b, *bc = _abc(_parts(theta, n, xp), m, xp, len(c) == 6)
    r = rodrigues(a, b, *u)
    if not bc:
        return matrix_out(r, batch, dtype, False)
    t = _vmul(u, c[:3], *bc)
    return assemble(hom_entries(r, t), batch, 4, dtype)


def _so3_log(q: Any, xp: Ops) -> tuple[Any, Any]:
    """Rotation vector of a unit quaternion with ``s >= 0``, and its angle."""
    w, x, y, z = q
    n2 = x * x + y * y + z * z
    pos = n2 > 0.0  # the double where: neither sqrt nor the division ever sees 0
    ns = xp.sqrt(xp.where(pos, n2, 1.0))
    theta = 2.0 * xp.atan2(xp.where(pos, ns, 0.0), w)
    k = xp.where(pos, theta / ns, 2.0)
    return (k * x, k * y, k * z), theta


def _x_trlog(
    xp: Any, T: object, twist: bool = False, *, check: bool = True, atol: float | None = None
) -> Any:
    r, ops, a = generic_rotation_in(xp, T, "T", check, atol)
    w, theta = _so3_log(generic_shepperd(r, ops), ops)
    if a.shape[-1] == 4:
        if check:
            one = (0.0, 0.0, 0.0, 1.0)
            dev = [ops.abs(a[..., 3, k] - one[k]) for k in range(4)]
            worst = ops.maximum(ops.maximum(dev[0], dev[1]), ops.maximum(dev[2], dev[3]))
            tol = generic_tol(ops, atol)
            ops.refuse(
                worst > tol, f"T: expected a bottom row (0, 0, 0, 1) to within {tol_text(ops, tol)}"
            )
        v = _vmul(w, [a[..., k, 3] for k in range(3)], -0.5, _d(theta, ops))
        x, y, z = w
        if twist:
            return ops.out(ops.stack((*v, *w)), 1)
        e = skew_entries(x, y, z)
        return ops.out(
            ops.assemble((*e[0:3], v[0], *e[3:6], v[1], *e[6:9], v[2], *(0.0,) * 4), 4), 2
        )
    if twist:
        return ops.out(ops.stack(w), 1)
    return ops.out(ops.assemble(skew_entries(*w), 3), 2)


@blockwise((2,), generic=_x_trlog, kernel=any_args)
def trlog(
    T: object, twist: bool = False, *, check: bool = True, atol: float | None = None
) -> FloatArray:
    """Logarithm of SO(3) or SE(3): the inverse of :func:`trexp`.

    For a rotation: ``[ω]x`` with ``|ω| = θ ∈ [0, π]`` (or ω with ``twist=True``). For a
    transform: ``skewa(ξ)``, ``ξ = (v, ω)``, ``v = V⁻¹ t`` (or ξ with ``twist=True``).
    Exact to rounding near 0 and near π.

    Parameters
    ----------
    T : array_like, shape (..., 3, 3) or (..., 4, 4)
    twist : bool
        Return the vector form, ``(..., 3)`` or ``(..., 6)``, instead of the matrix.
    check : bool
        Refuse matrices that are not rotations or rigid transforms (rotation part as
        :func:`isrot`, bottom row ``(0, 0, 0, 1)`` as :func:`ishom`); ``False`` skips the
        test, for speed.
    atol : float, optional
        Tolerance of the test; default 2e-6 (float64) or 1e-4 (float32).

    Returns
    -------
    ndarray, shape (..., 3, 3), (..., 4, 4), (..., 3) or (..., 6)

    Raises
    ------
    ValueError
        For a matrix that is not a rotation or a rigid transform (``check=True``).

    Notes
    -----
    Gradients (PyTorch, JAX): exact everywhere, ``d log(R Exp(δ)) / dδ = trjacr(ω)⁻¹``
    (the Taylor branches near 0 and π have exact derivatives). At θ = π, where log jumps
    from ω to -ω, the gradient is that of the branch of the returned ω: ``trjacr(ω, inv=True)``,
    finite.

    Examples
    --------
    >>> import posekit as pk
    >>> pk.trlog(pk.rotx(0.3), twist=True)
    array([0.3, 0. , 0. ])
    >>> pk.trlog(pk.transl(1, 2, 3), twist=True)
    array([1., 2., 3., 0., 0., 0.])
    """
    if (k := _kernels.trlog(T, twist, check, atol)) is not None:
        return k
    q, batch, dtype = shepperd(T, "T", check, atol)
    xp = ScalarOps if batch is None else ArrayOps
    w, theta = _so3_log(q, xp)
    a: Any = T if batch is None else as_real(T, "T")  # validated by shepperd
    if a.shape[-1] == 4:
        if check:  # a bool: shepperd has validated it
            fast_check_bottom_rows(a, batch, atol)
        t = a[:3, 3].tolist() if batch is None else [a[..., k, 3] for k in range(3)]
        v = _vmul(w, t, -0.5, _d(theta, xp))
        if twist:
            return stack_last((*v, *w), batch, dtype)
        return assemble(skewa_entries(*v, *w), batch, 4, dtype)
    if twist:
        return stack_last(w, batch, dtype)
    return assemble(skew_entries(*w), batch, 3, dtype)


# -- adjoint and Jacobians ---------------------------------------------------------


def _x_tr2adjoint(xp: Any, T: object) -> Any:
    shape = tuple(T.shape)  # type: ignore[attr-defined]
    if shape[-2:] == (3, 3):
        a, ops = generic_in(T, xp, "T", (3, 3))
        return ops.matrix([a[..., i, j] for i in range(3) for j in range(3)], False)
    a, ops = generic_in(T, xp, "T", (4, 4))
    r = [[a[..., i, j] for j in range(3)] for i in range(3)]
    s = skew_entries(a[..., 0, 3], a[..., 1, 3], a[..., 2, 3])
    tr = [[sum(s[3 * i + k] * r[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    e = [
        *(x for i in range(3) for x in (*r[i], *tr[i])),
        *(x for i in range(3) for x in (0.0, 0.0, 0.0, *r[i])),
    ]
    return ops.out(ops.assemble(e, 6), 2)


def tr2adjoint(T: object) -> FloatArray:
    """Adjoint of SE(3) (6x6) or SO(3) (3x3), for twists ordered ``(v, ω)``.

    ``Ad(T) = [[R, [t]x R], [0, R]]``, so that ``T skewa(ξ) T⁻¹ = skewa(Ad(T) ξ)``; the
    adjoint of a rotation is R itself.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4) or (..., 3, 3)

    Returns
    -------
    ndarray, shape (..., 6, 6) or (..., 3, 3)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.tr2adjoint(pk.transl(1, 0, 0))[1]
    array([ 0.,  1.,  0.,  0.,  0., -1.])
    """
    if (type(T) is not np.ndarray) and (xp := other(T)) is not None:
        if xp is LAZY:
            return lazy(tr2adjoint, T)
        return _x_tr2adjoint(xp, T)
    a = as_real(T, "T")
    if a.ndim >= 2 and a.shape[-2:] == (3, 3):
        return a.copy()
    a = as_shaped(a, "T", (4, 4), alt="(..., 3, 3)")
    R, t = a[..., :3, :3], a[..., :3, 3]
    out = np.zeros((*a.shape[:-2], 6, 6), dtype=a.dtype)
    out[..., :3, :3] = R
    out[..., 3:, 3:] = R
    out[..., :3, 3:] = np.matmul(skew(t), R)
    return out


def _so3_jac(
    w: list[Any], batch: tuple[int, ...] | None, dtype: Any, xp: Ops, left: bool, inv: bool
) -> FloatArray:
    u, r, m, theta = _rotvec(w, batch)
    if inv:
        a, b = (-0.5 if left else 0.5) * m, _d(theta, xp, r, m)
    else:
        b1, b = _abc(_parts(theta, r, xp), m, xp, True)[2:]
        a = b1 if left else -b1
    return assemble(rodrigues(a, b, *u), batch, 3, dtype)


def _q_matrix(
    rho: list[Any], phi: list[Any], batch: tuple[int, ...] | None, dtype: Any, xp: Ops
) -> FloatArray:
    """Barfoot's Q(ρ, φ), the upper-right block of the SE(3) left Jacobian.

    ``Q = ρx/2 + C (φxρx + ρxφx + φxρxφx) + C3 (φxφxρx + ρxφxφx - 3 φxρxφx)
    + C4 (φxρxφxφx + φxφxρxφx)`` with ``C3 = (1/2 - B)/θ²`` and ``C4 = (3C - B)/(2θ²)``,
    evaluated for ``φ = m u`` with each coefficient times the power of m it meets.
    """
    u, r, m, theta = _rotvec(phi, batch)
    # Q has cubes of φ: make u a unit vector wherever |φ|³ times its coefficient could
    # overflow (beyond the range of scaled's squares)
    f = xp.where(theta > _CUBE_SAFE.get(dtype, 1e60), r, 1.0)
    u, m, r = [x / f for x in u], m * f, r / f
    small, ts, rs, t2, s, h = _parts(theta, r, xp)
    hh = 2.0 * h * h
    one_s = (ts - s) / ts  # C θ²
    c1 = xp.where(small, _series(t2, _C) * m, one_s / ts / rs)
    ms = xp.where(small, m, 1.0)  # m where its powers are used; no overflow elsewhere
    c2 = xp.where(small, _series(t2, _C) * (ms * ms), one_s / (rs * rs))
    c3 = xp.where(small, _series(t2, _C3) * (ms * ms), (0.5 - hh / ts / ts) / (rs * rs))
    c4 = xp.where(
        small, _series(t2, _C4) * (ms * ms * ms), (3.0 * one_s - hh) / ts / (2.0 * rs * rs * rs)
    )
    if batch is not None:  # the coefficients act on the batch's matrices
        c1, c2, c3, c4 = (c[..., None, None] for c in (c1, c2, c3, c4))
    P = assemble(skew_entries(*u), batch, 3, dtype)
    Rh = assemble(skew_entries(*rho), batch, 3, dtype)
    PR, RP = P @ Rh, Rh @ P
    PRP = P @ RP
    return (
        0.5 * Rh
        + c1 * (PR + RP)
        + c2 * PRP
        + c3 * (P @ PR + RP @ P - 3.0 * PRP)
        + c4 * (PRP @ P + P @ PRP)
    )


def _jac_of(
    c: list[Any], batch: tuple[int, ...] | None, dtype: Any, xp: Ops, left: bool, inv: bool
) -> FloatArray:
    """The Jacobian of the rotation vector or twist of components ``c``."""
    if len(c) == 3:
        return _so3_jac(c, batch, dtype, xp, left, inv)
    rho, phi = (c[:3], c[3:]) if left else ([-e for e in c[:3]], [-e for e in c[3:]])
    J = _so3_jac(phi, batch, dtype, xp, True, inv)
    Q = _q_matrix(rho, phi, batch, dtype, xp)
    out = np.zeros((*(batch or ()), 6, 6), dtype=dtype)
    out[..., :3, :3] = J
    out[..., 3:, 3:] = J
    out[..., :3, 3:] = -(J @ Q @ J) if inv else Q
    return out


def _jac(x: object, left: bool, inv: bool) -> FloatArray:
    c = single_vector(x, 3) or single_vector(x, 6)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        # on floats no division meets a zero and no operation overflows into an exception
        # (every divisor is a where-guarded radius or sin θ/2 ≠ 0, as on the array path)
        if c is not None:
            out = _jac_of(c, None, F64, ScalarOps, left, inv)
        else:
            a = as_real(x, "x")
            if a.ndim < 1 or a.shape[-1] not in (3, 6):
                raise ValueError(f"x: expected shape (..., 3) or (..., 6), got shape {a.shape}")
            comps = [a[..., k] for k in range(a.shape[-1])]
            out = _jac_of(comps, a.shape[:-1], a.dtype, ArrayOps, left, inv)
    if inv:
        raise_where(~np.isfinite(out).all(axis=(-2, -1)), _SINGULAR)
    return out


def _x_so3_jac(ops: GenericOps, w: list[Any], left: bool, inv: bool, x: Any) -> Any:
    u, r, m, theta = _x_rotvec(ops, w, x)
    if inv:
        a, b = (-0.5 if left else 0.5) * m, _d(theta, ops, r, m)
    else:
        b1, b = _abc(_parts(theta, r, ops), m, ops, True)[2:]
        a = b1 if left else -b1
    return ops.assemble(rodrigues(a, b, *u), 3)


def _x_q_matrix(ops: GenericOps, rho: list[Any], phi: list[Any], x: Any) -> Any:
    """:func:`_q_matrix` on the generic path (``x`` the array read)."""
    xp = ops.xp
    u, r, m, theta = _x_rotvec(ops, phi, x)
    safe = 1e60 if xp.finfo(ops.dtype).bits == 64 else 1e7  # as _CUBE_SAFE
    f = ops.stop(ops.where(theta > safe, r, 1.0))
    u, m, r = [e / f for e in u], m * f, r / f
    small, ts, rs, t2, s, h = _parts(theta, r, ops)
    hh = 2.0 * h * h
    one_s = (ts - s) / ts
    ms = ops.where(small, m, 1.0)  # m where its powers are used; no overflow elsewhere
    m2 = ms * ms
    c1 = ops.where(small, _series(t2, _C) * m, one_s / ts / rs)
    c2 = ops.where(small, _series(t2, _C) * m2, one_s / (rs * rs))
    c3 = ops.where(small, _series(t2, _C3) * m2, (0.5 - hh / ts / ts) / (rs * rs))
    c4 = ops.where(
        small, _series(t2, _C4) * (m2 * ms), (3.0 * one_s - hh) / ts / (2.0 * rs * rs * rs)
    )
    P, Rh = ops.assemble(skew_entries(*u), 3), ops.assemble(skew_entries(*rho), 3)
    mm = xp.matmul
    PR, RP = mm(P, Rh), mm(Rh, P)
    PRP = mm(P, RP)
    c1, c2, c3, c4 = (c[..., None, None] for c in (c1, c2, c3, c4))
    return (
        0.5 * Rh
        + c1 * (PR + RP)
        + c2 * PRP
        + c3 * (mm(P, PR) + mm(RP, P) - 3.0 * PRP)
        + c4 * (mm(PRP, P) + mm(P, PRP))
    )


def _x_jac(xp: Any, x: object, left: bool, inv: bool) -> Any:
    shape = tuple(x.shape)  # type: ignore[attr-defined]
    if len(shape) < 1 or shape[-1] not in (3, 6):
        raise ValueError(f"x: expected shape (..., 3) or (..., 6), got shape {shape}")
    a, ops = generic_in(x, xp, "x", shape[-1:])
    c = cols(a, shape[-1])
    if len(c) == 3:
        out = _x_so3_jac(ops, c, left, inv, a)
    else:
        rho, phi = (c[:3], c[3:]) if left else ([-e for e in c[:3]], [-e for e in c[3:]])
        J = _x_so3_jac(ops, phi, True, inv, a)
        Q = _x_q_matrix(ops, rho, phi, a)
        upper = -xp.matmul(xp.matmul(J, Q), J) if inv else Q
        zero = xp.zeros(J.shape, dtype=ops.dtype, device=ops.device)
        out = xp.concat([xp.concat([J, upper], axis=-1), xp.concat([zero, J], axis=-1)], axis=-2)
    if inv:
        ops.refuse(~xp.all(xp.isfinite(out), axis=(-2, -1)), _SINGULAR)
    return ops.out(out, 2)


def _x_trjacl(xp: Any, x: object, inv: bool = False) -> Any:
    return _x_jac(xp, x, True, bool(inv))


def _x_trjacr(xp: Any, x: object, inv: bool = False) -> Any:
    return _x_jac(xp, x, False, bool(inv))


@blockwise((1,), generic=_x_trjacl)
def trjacl(x: object, inv: bool = False) -> FloatArray:
    """Left Jacobian of SO(3) or SE(3), or its inverse: ``exp(x + δ) ≈ exp(J_l(x) δ) exp(x)``.

    SO(3), ``x = ω``: ``J_l = I + B [ω]x + C [ω]x²`` and
    ``J_l⁻¹ = I - [ω]x / 2 + D [ω]x²``. SE(3), ``x = ξ = (v, ω)``:
    ``J_l = [[J_l(ω), Q(v, ω)], [0, J_l(ω)]]`` (Barfoot's Q) and
    ``J_l⁻¹ = [[J⁻¹, -J⁻¹ Q J⁻¹], [0, J⁻¹]]``.

    Parameters
    ----------
    x : array_like, shape (..., 3) or (..., 6)
        Rotation vector or twist.
    inv : bool
        Return the inverse Jacobian.

    Returns
    -------
    ndarray, shape (..., 3, 3) or (..., 6, 6)

    Raises
    ------
    ValueError
        For a rotation vector whose norm exceeds the float range, or an inverse Jacobian
        that is not finite: at ``|ω| = 2πk`` (k ≠ 0), where ``J`` is singular, or for a
        ``|ω|`` so large that the entries overflow (the SE(3) inverse grows as ``|ω|³``).
        Any other finite x, however large or small, gives a finite Jacobian.

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> w = np.array([0.1, -0.2, 0.3])
    >>> bool(np.allclose(pk.trjacl(w) @ pk.trjacl(w, inv=True), np.eye(3), atol=1e-15))
    True
    """
    return _jac(x, True, inv)


@blockwise((1,), generic=_x_trjacr)
def trjacr(x: object, inv: bool = False) -> FloatArray:
    """Right Jacobian of SO(3) or SE(3), or its inverse: ``exp(x + δ) ≈ exp(x) exp(J_r(x) δ)``.

    ``J_r(x) = J_l(-x)``; see :func:`trjacl`.

    Parameters
    ----------
    x : array_like, shape (..., 3) or (..., 6)
        Rotation vector or twist.
    inv : bool
        Return the inverse Jacobian.

    Returns
    -------
    ndarray, shape (..., 3, 3) or (..., 6, 6)

    Raises
    ------
    ValueError
        For a rotation vector whose norm exceeds the float range, or an inverse Jacobian
        that is not finite: at ``|ω| = 2πk`` (k ≠ 0), where ``J`` is singular, or for a
        ``|ω|`` so large that the entries overflow (the SE(3) inverse grows as ``|ω|³``).
        Any other finite x, however large or small, gives a finite Jacobian.

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> w = np.array([0.1, -0.2, 0.3])
    >>> bool(np.allclose(pk.trjacr(w), pk.trjacl(-w), atol=1e-16))
    True
    """
    return _jac(x, False, inv)


def _x_screw2tw(xp: Any, a: object, q: object = (0.0, 0.0, 0.0), pitch: object = 0.0) -> Any:
    av, ops = generic_in(a, xp, "a", (3,))
    c = cols(av, 3)
    n2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2]
    n = ops.sqrt(ops.refuse_zero(n2, "a: expected a non-zero direction, got a zero vector"))
    w = [e / n for e in c]
    p = [ops.const(float(e)) for e in q] if isinstance(q, (tuple, list)) else None
    if p is None:
        pv, o = generic_in(q, xp, "q", (3,))
        ops.merge(o)
        p = cols(pv, 3)
    if isinstance(pitch, (int, float)):
        h = ops.const(float(pitch))
    else:
        h, o = generic_in(pitch, xp, "pitch", (), finite=False)
        ops.merge(o)
    ops.refuse(xp.isnan(h) | (h == -math.inf), "pitch: expected a number or +inf")
    prismatic = h == math.inf
    hs = ops.where(prismatic, 0.0, h)
    helical = [x + hs * y for x, y in zip(_cross(p, w), w, strict=True)]
    v = [ops.where(prismatic, y, x) for x, y in zip(helical, w, strict=True)]
    return ops.out(ops.stack([*v, *(ops.where(prismatic, 0.0, y) for y in w)]), 1)


def _x_tw2screw(xp: Any, S: object) -> tuple[Any, Any, Any]:
    x, ops = generic_in(S, xp, "S", (6,))
    c = cols(x, 6)
    v, w = c[:3], c[3:]
    nw2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2]
    rot = nw2 > 0.0
    safe = ops.sqrt(ops.where(rot, nw2, 1.0))  # the double where: no 0/0 for ω = 0
    nv2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2]
    nv = ops.where(nv2 > 0.0, ops.sqrt(ops.where(nv2 > 0.0, nv2, 1.0)), 0.0)
    u = [e / safe for e in w]
    theta = ops.where(rot, safe, nv)
    pitch = ops.where(rot, (u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) / safe, math.inf)
    pole = ops.stack([ops.where(rot, e / safe, 0.0) for e in _cross(u, v)])
    return ops.out(theta, 0), ops.out(pitch, 0), ops.out(pole, 1)


def screw2tw(a: object, q: object = (0.0, 0.0, 0.0), pitch: object = 0.0) -> FloatArray:
    """The unit twist ``(v, ω)`` of a screw: axis direction a through the point q.

    ``ω = â``, ``v = q × â + h â`` for the pitch h; an infinite pitch is a pure
    translation along the axis, ``(â, 0)``. The batch shapes of a, q and pitch broadcast.

    Parameters
    ----------
    a : array_like, shape (..., 3)
        Axis direction, any non-zero length.
    q : array_like, shape (..., 3)
        A point on the axis.
    pitch : float or array_like, shape (...)
        Translation per radian of rotation; ``np.inf`` for a prismatic joint.

    Returns
    -------
    ndarray, shape (..., 6)

    Raises
    ------
    ValueError
        For a zero direction, or batch shapes that do not broadcast.

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> pk.screw2tw([0, 0, 1], [1, 0, 0])  # revolute about z through (1, 0, 0)
    array([ 0., -1.,  0.,  0.,  0.,  1.])
    >>> pk.screw2tw([0, 0, 2], pitch=np.inf)  # prismatic along z
    array([0., 0., 1., 0., 0., 0.])
    """
    if type(a) is not np.ndarray and (xp := other(a, q, pitch)) is not None:
        if xp is LAZY:
            return lazy(screw2tw, a, q, pitch)
        return _x_screw2tw(xp, a, q, pitch)
    w = np.stack(unit_rows(as_shaped(a, "a", (3,)), "a", "direction"), axis=-1)
    p = as_shaped(q, "q", (3,))
    h = as_real(pitch, "pitch", finite=False)
    raise_where(np.isnan(h) | (h == -np.inf), "pitch: expected a number or +inf")
    batch = broadcast_shapes(w.shape[:-1], p.shape[:-1], ("a", "q"))
    batch = broadcast_shapes(h.shape, batch, ("pitch", "a and q"))
    prismatic = np.isinf(h)[..., None]
    out = np.empty((*batch, 6), dtype=np.result_type(w, p))
    helical = np.cross(p, w) + np.where(prismatic, 0.0, h[..., None]) * w
    out[..., :3] = np.where(prismatic, w, helical)
    out[..., 3:] = np.where(prismatic, 0.0, w)
    return out


def tw2screw(S: object) -> tuple[Any, Any, FloatArray]:
    """Screw parameters of twists ``(v, ω)``: magnitude, pitch and pole.

    ``θ = |ω|`` (``|v|`` for a pure translation), pitch ``h = ω·v / |ω|²`` (infinite for a
    pure translation) and pole ``ω × v / |ω|²``, the point of the axis nearest the origin
    (the origin for a pure translation).

    Parameters
    ----------
    S : array_like, shape (..., 6)

    Returns
    -------
    theta : float or ndarray, shape (...)
    pitch : float or ndarray, shape (...)
    pole : ndarray, shape (..., 3)

    Examples
    --------
    >>> import posekit as pk
    >>> theta, pitch, pole = pk.tw2screw(pk.screw2tw([0, 0, 1], [1, 0, 0], pitch=0.5))
    >>> float(theta), float(pitch), pole + 0.0
    (1.0, 0.5, array([1., 0., 0.]))
    """
    if type(S) is not np.ndarray and (xp := other(S)) is not None:
        if xp is LAZY:
            return lazy(tw2screw, S)
        return _x_tw2screw(xp, S)
    x = as_shaped(S, "S", (6,))
    v, w = x[..., :3], x[..., 3:]
    nw = row_norms(w)
    rot = nw > 0.0
    safe = np.where(rot, nw, 1.0)
    u = w / safe[..., None]
    theta = np.where(rot, nw, row_norms(v))
    pitch = np.where(rot, np.einsum("...i,...i->...", u, v) / safe, np.inf)
    pole = np.where(rot[..., None], np.cross(u, v) / safe[..., None], 0.0)
    return theta[()], pitch[()], pole
