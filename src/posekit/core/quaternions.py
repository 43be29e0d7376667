"""Quaternions, scalar first: ``q = [s, x, y, z]``, shape ``(..., 4)``.

Glossary
--------
Hamilton product
    ``(s1, v1) ⊗ (s2, v2) = (s1 s2 - v1·v2, s1 v2 + s2 v1 + v1 × v2)``, so that
    ``q2r(q1 ⊗ q2) = q2r(q1) @ q2r(q2)``; ``i² = j² = k² = ijk = -1``.
unit quaternion
    ``|q| = 1``; ``q`` and ``-q`` are the same rotation (double cover). For angle θ about
    the unit axis n, ``q = (cos(θ/2), sin(θ/2) n)``.
Shepperd's method
    :func:`r2q` reads the largest of ``4s², 4x², 4y², 4z²`` from the diagonal of R and the
    other three components from off-diagonal sums and differences divided by it, so it never
    divides by a small number and is exact to rounding at every rotation.
scalar-last layout
    ``[x, y, z, s]`` (scipy, ROS, Eigen storage) only through :func:`q2xyzw` and
    :func:`xyzw2q`; no function guesses the order.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .._checks import FloatArray, as_shaped, broadcast_shapes, raise_where
from . import _kernels
from ._ops import (
    LAZY,
    any_args,
    as_points,
    assemble,
    blockwise,
    cols,
    fast_entries,
    generic_in,
    lazy,
    other,
    same_batch,
    scaled,
    single_vector,
    stack_last,
)
from .euler import rotation_in
from .rotations import generic_rotation_in, hom_entries

if TYPE_CHECKING:
    from ._generic import GenericOps

__all__ = [
    "q2r",
    "q2tr",
    "q2xyzw",
    "qconj",
    "qinv",
    "qnorm",
    "qqmul",
    "qunit",
    "qvmul",
    "r2q",
    "xyzw2q",
]

_ZERO_Q = "q: expected a non-zero quaternion, got one of norm 0"
_HUGE_INV = (
    "q: expected a quaternion whose inverse fits a float (norm above 5.6e-309), got a smaller one"
)
#: |q|² within this of 1 is unit to rounding (the norm is within an ulp of 1).
_UNIT_TOL = 4.0 * 2.220446049250313e-16


def quat_in(q: object, name: str = "q") -> tuple[Any, tuple[int, ...] | None, Any]:
    """The four components of ``q`` (floats for a single quaternion), batch and dtype."""
    e = single_vector(q, 4)
    if e is not None:
        return e, None, np.float64
    a = as_shaped(q, name, (4,))
    return [a[..., k] for k in range(4)], a.shape[:-1], a.dtype


def _nonzero(n2: Any, batch: tuple[int, ...] | None, name: str) -> None:
    if batch is None:
        if n2 == 0.0:
            raise ValueError(_ZERO_Q.replace("q:", f"{name}:", 1))
    else:
        raise_where(n2 == 0.0, _ZERO_Q.replace("q:", f"{name}:", 1))


# -- rotation matrix <-> quaternion ------------------------------------------------


def r_entries(w: Any, x: Any, y: Any, z: Any, s: Any) -> tuple[Any, ...]:
    """Entries of R(q) for a quaternion scaled by ``s = 2 / |q|²``."""
    xs, ys, zs = x * s, y * s, z * s
    wx, wy, wz = w * xs, w * ys, w * zs
    xx, xy, xz = x * xs, x * ys, x * zs
    yy, yz, zz = y * ys, y * zs, z * zs
    return (
        *(1.0 - (yy + zz), xy - wz, xz + wy),
        *(xy + wz, 1.0 - (xx + zz), yz - wx),
        *(xz - wy, yz + wx, 1.0 - (xx + yy)),
    )


def x_quat(
    xp: Any, q: object, name: str = "q", carried: bool = False
) -> tuple[list[Any], Any, GenericOps]:
    """Components of ``q`` (namespace ``xp``), ``|q|²`` with zero refused, and the ops,
    for formulas that do not depend on ``|q|``: ``q`` is rescaled where ``|q|²`` is not a
    normal number (:meth:`GenericOps.scale_free`; ``carried`` as there: every output entry
    is divided by ``|q|²``)."""
    a, ops = generic_in(q, xp, name, (4,), finite=False)
    c = cols(a, 4)
    with ops.quiet(over="ignore", invalid="ignore"):
        n2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3]
    zero = _ZERO_Q.replace("q:", f"{name}:", 1)
    c, n2, _ = ops.scale_free(c, n2, a, 1, name, zero, carried=carried)
    return c, n2, ops


def _x_q2r(xp: Any, q: object, hom: bool) -> Any:
    # 3x3: each entry has a factor 2 / |q|² (a traced bad q is NaN by itself); 4x4: its
    # constant entries would not be, and the refusal mask makes them NaN
    (w, x, y, z), n2, ops = x_quat(xp, q, carried=not hom)
    e = r_entries(w, x, y, z, 2.0 / n2)
    if hom:
        return ops.out(ops.assemble(hom_entries(e, (0.0, 0.0, 0.0)), 4), 2)
    return ops.out(ops.assemble(e, 3), 2)


@blockwise((1, None), generic=_x_q2r, kernel=lambda q, hom: not hom)
def _q2r(q: object, hom: bool) -> FloatArray:
    if not hom:
        k = _kernels.q2r(q)
        if k is not None:
            return k
    c, batch, dtype = quat_in(q)
    (w, x, y, z), n2, _ = scaled(c, batch)
    _nonzero(n2, batch, "q")
    e = r_entries(w, x, y, z, 2.0 / n2)
    if hom:
        return assemble(hom_entries(e, (0.0, 0.0, 0.0)), batch, 4, dtype)
    return assemble(e, batch, 3, dtype)


def q2r(q: object) -> FloatArray:
    """Rotation matrix of a quaternion ``q = [s, x, y, z]``.

    ``R(q) = I + 2 s [v]x + 2 [v]x²`` for a unit q; any non-zero q is normalised first
    (``R(λq) = R(q)``), so ``q2r`` always returns a rotation.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        For a zero quaternion.

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> q = [np.cos(0.15), np.sin(0.15), 0.0, 0.0]  # 0.3 rad about x
    >>> bool(np.allclose(pk.q2r(q), pk.rotx(0.3), atol=1e-15))
    True
    """
    e = single_vector(q, 4)
    if e is not None:
        w, x, y, z = e
        n2 = w * w + x * x + y * y + z * z
        if 1e-280 <= n2 <= 1e280:
            return np.array(r_entries(w, x, y, z, 2.0 / n2)).reshape(3, 3)
    return _q2r(q, False)


def q2tr(q: object) -> FloatArray:
    """Homogeneous transform ``[[q2r(q), 0], [0, 1]]`` of a quaternion.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.q2tr([1, 0, 0, 0])[3]
    array([0., 0., 0., 1.])
    """
    return _q2r(q, True)


def _k_diagonal(r: Any) -> tuple[Any, Any, Any, Any]:
    """The diagonal ``4s², 4x², 4y², 4z²`` of the symmetric ``K = 4 q qᵀ`` of a rotation."""
    r11, _, _, _, r22, _, _, _, r33 = r
    return (
        1.0 + r11 + r22 + r33,
        1.0 + r11 - r22 - r33,
        1.0 - r11 + r22 - r33,
        1.0 - r11 - r22 + r33,
    )


def _k_column(i: int, r: Any) -> tuple[Any, Any, Any, Any]:
    """Column ``i`` of K, ``4 qᵢ q``."""
    r11, r12, r13, r21, r22, r23, r31, r32, r33 = r
    if i == 0:
        return 1.0 + r11 + r22 + r33, r32 - r23, r13 - r31, r21 - r12
    if i == 1:
        return r32 - r23, 1.0 + r11 - r22 - r33, r12 + r21, r13 + r31
    if i == 2:
        return r13 - r31, r12 + r21, 1.0 - r11 + r22 - r33, r23 + r32
    return r21 - r12, r13 + r31, r23 + r32, 1.0 - r11 - r22 + r33


def shepperd_single(r: list[float]) -> list[float]:
    # the largest diagonal entry of K, as argmax picks it (ties to the lower index)
    r11, r22, r33 = r[0], r[4], r[8]
    t = r11 + r22 + r33
    if t >= r11 and t >= r22 and t >= r33:
        i = 0
    elif r11 >= r22 and r11 >= r33:
        i = 1
    else:
        i = 2 if r22 >= r33 else 3
    s, x, y, z = _k_column(i, r)
    f = 1.0 / math.sqrt(s * s + x * x + y * y + z * z)
    if s < 0.0:
        f = -f
    return [s * f, x * f, y * f, z * f]


#: Column k of K as indices into :func:`_k_values`.
_K_COLUMNS = np.array(((0, 4, 5, 6), (4, 1, 7, 8), (5, 7, 2, 9), (6, 8, 9, 3)))


def _k_values(r: Any) -> tuple[Any, ...]:
    """The ten distinct entries of K: the diagonal, then ``K01 K02 K03 K12 K13 K23``."""
    c0, c1, c2 = (_k_column(i, r) for i in range(3))
    return (*_k_diagonal(r), *c0[1:], *c1[2:], c2[3])


def _shepperd_batch(r: Any, batch: tuple[int, ...], dtype: Any) -> FloatArray:
    k = stack_last(_k_values(r), batch, dtype)
    q = np.take_along_axis(k, _K_COLUMNS[np.argmax(k[..., :4], axis=-1)], axis=-1)
    n = np.sqrt(np.einsum("...i,...i->...", q, q))
    q *= (np.where(q[..., 0] >= 0.0, 1.0, -1.0) / n)[..., None]
    return q


def r2q(R: object, *, check: bool = True, atol: float | None = None) -> FloatArray:
    """Unit quaternion ``[s, x, y, z]`` of a rotation, with ``s >= 0`` (Shepperd's method).

    Column i of ``K = 4 q qᵀ`` (built from sums and differences of the entries of R) is
    ``4 qᵢ q``; the column with the largest diagonal entry is normalised. This never divides
    by a small number, so the result is exact to rounding at every rotation, 180 degrees
    included. A matrix orthonormal to within ``atol`` gets a unit quaternion all the same;
    one that is not a rotation is refused.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3) or (..., 4, 4)
    check : bool
        Refuse matrices that are not rotations (``False`` skips the test, for speed).
    atol : float, optional
        Tolerance of the test (:func:`isrot`); default 2e-6 (float64) or 1e-4 (float32).

    Returns
    -------
    ndarray, shape (..., 4)

    Raises
    ------
    ValueError
        For a matrix that is not a rotation (``check=True``): a reflection such as
        ``diag(1, 1, -1)``, or ``|RᵀR - I| > atol``.

    Notes
    -----
    Gradients (PyTorch, JAX): the sign rule s >= 0 makes r2q discontinuous at
    180 degrees (s = 0); there the gradient is that of the branch of the returned q,
    ``dq = q ⊗ (0, δ) / 2`` for ``R Exp(δ)``. Where Shepperd's method switches branch the
    map is smooth on rotations and every branch gives the same tangent gradient.

    Examples
    --------
    >>> import posekit as pk
    >>> pk.r2q(pk.rotz(90, unit="deg"))
    array([0.70710678, 0.        , 0.        , 0.70710678])
    """
    r = fast_entries(R, check, atol)
    if r is not None:
        return np.array(shepperd_single(r))
    return _r2q(R, check, atol)


def shepperd_select(r: Any, ops: GenericOps) -> list[Any]:
    """Shepperd's method as one formula: the column of K with the largest diagonal entry
    (ties to the lower index, as argmax), picked by ``where``, normalised, ``s >= 0``.
    Its squared norm is at least 1 for any matrix, so nothing divides by a small number."""
    d0, d1, d2, d3 = _k_diagonal(r)
    c0 = (d0 >= d1) & (d0 >= d2) & (d0 >= d3)
    c1 = (d1 >= d2) & (d1 >= d3)
    c2 = d2 >= d3
    k = [_k_column(i, r) for i in range(4)]
    where = ops.where
    q = [where(c0, k[0][j], where(c1, k[1][j], where(c2, k[2][j], k[3][j]))) for j in range(4)]
    f = where(q[0] >= 0.0, 1.0, -1.0) / ops.sqrt(
        q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]
    )
    return [e * f for e in q]


def generic_shepperd(r: Any, ops: GenericOps) -> list[Any]:
    """:func:`shepperd_select` on another library's arrays, as components."""
    if ops.torch:
        return shepperd_select(r, ops)
    q = generic_shepperd_array(r, ops)
    return [q[..., j] for j in range(4)]


def generic_shepperd_array(r: Any, ops: GenericOps, fold: bool = False) -> Any:
    """:func:`shepperd_select` on another library's arrays, as an array ``(..., 4)``: the
    same selection and arithmetic, laid out for a compiler (XLA). The squared norm and the
    sign of the chosen column are picked entry by entry, the column itself as an array,
    and nothing is reduced over the last axis: laid out otherwise, ``jax.jit`` runs it
    two to four times slower. With ``fold``, the poses a traced check refused are made
    NaN here (:meth:`GenericOps.fold`), for a caller that returns this array as it is."""
    if ops.torch:
        return ops.stack(shepperd_select(r, ops))
    d0, d1, d2, d3 = _k_diagonal(r)
    c0 = (d0 >= d1) & (d0 >= d2) & (d0 >= d3)
    c1 = (d1 >= d2) & (d1 >= d3)
    c2 = d2 >= d3
    xp, where = ops.xp, ops.where
    k = [_k_column(i, r) for i in range(4)]

    def pick(a: Sequence[Any]) -> Any:
        return where(c0, a[0], where(c1, a[1], where(c2, a[2], a[3])))

    n2 = pick([e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3] for e in k])
    if fold:
        n2 = ops.fold(n2)
    f = where(pick([e[0] for e in k]) >= 0.0, 1.0, -1.0) / ops.sqrt(n2)
    c = [xp.expand_dims(x, axis=-1) for x in (c0, c1, c2)]
    cols = [ops.stack(e) for e in k]
    q = where(c[0], cols[0], where(c[1], cols[1], where(c[2], cols[2], cols[3])))
    return q * xp.expand_dims(f, axis=-1)


def _x_r2q(xp: Any, R: object, check: object, atol: object) -> Any:
    r, ops, _ = generic_rotation_in(xp, R, "R", check, atol)
    return ops.out(generic_shepperd_array(r, ops, fold=True), 1)


@blockwise((2, None, None), generic=_x_r2q, kernel=any_args)
def _r2q(R: object, check: object, atol: object) -> FloatArray:
    k = _kernels.r2q(R, check, atol)
    if k is not None:
        return k
    r, batch, dtype, _ = rotation_in(R, "R", check, atol)
    return _shepperd_batch(r, batch or (), dtype)


def shepperd(
    R: object, name: str = "R", check: object = True, atol: object = None
) -> tuple[Any, tuple[int, ...] | None, Any]:
    """Quaternion components of ``R`` as floats (single) or arrays (batch), batch, dtype;
    ``check`` and ``atol`` as for :func:`r2q`."""
    r = fast_entries(R, check, atol)
    if r is not None:
        return shepperd_single(r), None, np.float64
    r, batch, dtype, _ = rotation_in(R, name, check, atol)
    q = _shepperd_batch(r, batch or (), dtype)
    return [q[..., k] for k in range(4)], batch, dtype


# -- quaternion algebra --------------------------------------------------------------


def _hamilton(p: Any, q: Any) -> tuple[Any, ...]:
    s1, x1, y1, z1 = p
    s2, x2, y2, z2 = q
    return (
        s1 * s2 - x1 * x2 - y1 * y2 - z1 * z2,
        s1 * x2 + x1 * s2 + y1 * z2 - z1 * y2,
        s1 * y2 + y1 * s2 + z1 * x2 - x1 * z2,
        s1 * z2 + z1 * s2 + x1 * y2 - y1 * x2,
    )


def qqmul(q1: object, q2: object) -> FloatArray:
    """Hamilton product ``q1 ⊗ q2 = (s1 s2 - v1·v2, s1 v2 + s2 v1 + v1 × v2)``.

    ``q2r(qqmul(q1, q2)) = q2r(q1) @ q2r(q2)``; the batch shapes broadcast.

    Parameters
    ----------
    q1, q2 : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.qqmul([0, 1, 0, 0], [0, 0, 1, 0])  # i j = k
    array([0., 0., 0., 1.])
    """
    p1 = single_vector(q1, 4)
    if p1 is not None:
        p2 = single_vector(q2, 4)
        if p2 is not None:
            return np.array(_hamilton(p1, p2))
    return _qqmul(q1, q2)


def _x_qqmul(xp: Any, q1: object, q2: object) -> Any:
    a, o1 = generic_in(q1, xp, "q1", (4,), finite=False)
    b, o2 = generic_in(q2, xp, "q2", (4,), finite=False)
    o1.merge(o2)
    out = o1.stack(_hamilton(cols(a, 4), cols(b, 4)))
    return o1.finite_out(out, 1, ((a, 1, "q1"), (b, 1, "q2")))


@blockwise((1, 1), generic=_x_qqmul, kernel=same_batch)
def _qqmul(q1: object, q2: object) -> FloatArray:
    k = _kernels.qqmul(q1, q2)
    if k is not None:
        return k
    p, bp, dp = quat_in(q1, "q1")
    q, bq, dq = quat_in(q2, "q2")
    if bp is None and bq is None:
        return np.array(_hamilton(p, q))
    batch = broadcast_shapes(bp or (), bq or (), ("q1", "q2"))
    return stack_last(_hamilton(p, q), batch, np.result_type(dp, dq))


def _x_qconj(xp: Any, q: object) -> Any:
    a, ops = generic_in(q, xp, "q", (4,))
    w, x, y, z = cols(a, 4)
    return ops.out(ops.stack((w, -x, -y, -z)), 1)


@blockwise((1,), generic=_x_qconj)
def qconj(q: object) -> FloatArray:
    """Conjugate ``q* = (s, -v)``; the inverse rotation of a unit quaternion.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.qconj([1, 2, 3, 4])
    array([ 1., -2., -3., -4.])
    """
    (w, x, y, z), batch, dtype = quat_in(q)
    return stack_last((w, -x, -y, -z), batch, dtype)


def _x_qnorm(xp: Any, q: object) -> Any:
    a, ops = generic_in(q, xp, "q", (4,))
    c = cols(a, 4)
    n2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3]
    pos = n2 > 0.0
    return ops.out(ops.where(pos, ops.sqrt(ops.where(pos, n2, 1.0)), 0.0), 0)


@blockwise((1,), generic=_x_qnorm)
def qnorm(q: object) -> Any:
    """Norm ``|q| = sqrt(s² + x² + y² + z²)``.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    float or ndarray, shape (...)

    Notes
    -----
    The components are rescaled first, so no norm underflows or overflows on the way:
    subnormal components give their exact norm, and only a norm that itself exceeds the
    float range (components near 1e308) is ``inf``.

    Examples
    --------
    >>> import posekit as pk
    >>> float(pk.qnorm([1, 1, 1, 1]))
    2.0
    """
    c, batch, _ = quat_in(q)
    _, n2, m = scaled(c, batch)
    if batch is None:
        return np.float64(m * math.sqrt(n2))
    with np.errstate(over="ignore"):
        return m * np.sqrt(n2)


def _x_qunit(xp: Any, q: object) -> Any:
    (w, x, y, z), n2, ops = x_quat(xp, q)
    s = ops.inv_norm(n2)
    return ops.out(ops.stack((w * s, x * s, y * s, z * s)), 1)


@blockwise((1,), generic=_x_qunit)
def qunit(q: object) -> FloatArray:
    """The unit quaternion ``q / |q|``; a quaternion already unit to rounding is returned as is.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 4)

    Raises
    ------
    ValueError
        For a zero quaternion.

    Notes
    -----
    Gradients (PyTorch, JAX): the derivative of ``q / |q|`` everywhere, also where a
    unit quaternion is returned as is.

    Examples
    --------
    >>> import posekit as pk
    >>> pk.qunit([0, 0, 0, 2])
    array([0., 0., 0., 1.])
    """
    return unit_quaternion(q, "q")


def unit_components(
    c: list[Any], batch: tuple[int, ...] | None, dtype: Any, name: str
) -> list[Any]:
    """The components of :func:`unit_quaternion` from those of ``q`` (floats for ``batch``
    None, else arrays)."""
    (w, x, y, z), n2, _ = scaled(c, batch)
    _nonzero(n2, batch, name)
    # a quaternion already unit to rounding is returned as it is: qunit is idempotent
    s: Any
    if batch is None:
        s = 1.0 if abs(n2 - 1.0) <= _UNIT_TOL else 1.0 / math.sqrt(n2)
    else:
        tol = 4.0 * float(np.finfo(dtype).eps)
        s = np.where(np.abs(n2 - 1.0) <= tol, 1.0, 1.0 / np.sqrt(n2))
    return [w * s, x * s, y * s, z * s]


def unit_quaternion(q: object, name: str) -> FloatArray:
    """:func:`qunit` with errors that name the argument ``name``."""
    c, batch, dtype = quat_in(q, name)
    return stack_last(unit_components(c, batch, dtype, name), batch, dtype)


def _x_qinv(xp: Any, q: object) -> Any:
    a, ops = generic_in(q, xp, "q", (4,))
    c = cols(a, 4)
    with ops.quiet(over="ignore"):
        n2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3]
    # Where |q|² or 1/|q|⁴ (the gradient's) would overflow or underflow, rescale by
    # m = max |q_i| first; m is cut from the gradient, exact since q*/|q|² does not
    # depend on it. A zero quaternion is one with m = 0 (|q|² = 0 may be an underflow).
    lim = float(xp.finfo(ops.dtype).max) ** -0.5
    big = ops.maximum(
        ops.maximum(ops.abs(c[0]), ops.abs(c[1])), ops.maximum(ops.abs(c[2]), ops.abs(c[3]))
    )
    big = ops.refuse_zero(big, _ZERO_Q)
    m = ops.stop(ops.where((n2 < lim) | (n2 > 1.0 / lim), big, 1.0))
    w, x, y, z = (e / m for e in c)
    s = 1.0 / (w * w + x * x + y * y + z * z) / m
    return ops.out(ops.stack((w * s, -x * s, -y * s, -z * s)), 1)


@blockwise((1,), generic=_x_qinv)
def qinv(q: object) -> FloatArray:
    """Inverse ``q⁻¹ = q* / |q|²``, so that ``q ⊗ q⁻¹ = (1, 0, 0, 0)``.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 4)

    Raises
    ------
    ValueError
        For a zero quaternion, or one so small (norm below 5.6e-309, subnormal) that its
        inverse exceeds the float range. q is rescaled first, so zero components stay zero
        and every representable inverse is exact to rounding.

    Examples
    --------
    >>> import posekit as pk
    >>> pk.qinv([0, 0, 2, 0])
    array([ 0. , -0. , -0.5, -0. ])
    """
    c, batch, dtype = quat_in(q)
    (w, x, y, z), n2, m = scaled(c, batch)
    _nonzero(n2, batch, "q")
    if type(m) is float and m == 1.0:  # |q|² in range: the inverse cannot overflow
        s = 1.0 / n2
        return stack_last((w * s, -x * s, -y * s, -z * s), batch, dtype)
    # (c' / |c'|²) / m: scaled first, so zero components stay zero and a representable
    # inverse is exact to rounding even for subnormal q
    with np.errstate(over="ignore"):
        out = [e / n2 / m for e in (w, -x, -y, -z)]
    raise_where(np.isinf(np.stack(out, axis=-1)).any(axis=-1), _HUGE_INV)
    return stack_last(out, batch, dtype)


def _rotate(q: Any, v: Any, s: Any) -> tuple[Any, ...]:
    """``v' = v + w t + u × t`` with ``t = s (u × v)`` and ``s = 2 / |q|²``."""
    w, x, y, z = q
    a, b, c = v
    tx, ty, tz = s * (y * c - z * b), s * (z * a - x * c), s * (x * b - y * a)
    return (
        a + w * tx + (y * tz - z * ty),
        b + w * ty + (z * tx - x * tz),
        c + w * tz + (x * ty - y * tx),
    )


def _x_qvmul(xp: Any, q: object, v: object) -> Any:
    qe, n2, ops = x_quat(xp, q)
    b, o2 = generic_in(v, xp, "v", (3,))
    ops.merge(o2)
    return ops.out(ops.stack(_rotate(qe, cols(b, 3), 2.0 / n2)), 1)


@blockwise((1, 1), generic=_x_qvmul, kernel=same_batch)
def qvmul(q: object, v: object) -> FloatArray:
    """Rotate vectors by quaternions: ``v' = q ⊗ (0, v) ⊗ q⁻¹``, i.e. ``q2r(q) @ v``.

    Any non-zero q rotates by its normalised self; the batch shapes broadcast.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    v : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 3)

    Raises
    ------
    ValueError
        For a zero quaternion, or v given as columns, shape ``(3, N)`` (pass ``v.T``).

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> q = [np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)]  # 90 degrees about z
    >>> pk.qvmul(q, [1, 0, 0]).round(12) + 0.0
    array([0., 1., 0.])
    """
    k = _kernels.qvmul(q, v)
    if k is not None:
        return k
    qe, bq, dq = quat_in(q)
    ve: Any = single_vector(v, 3)
    bv: tuple[int, ...] | None = None
    dv: Any = np.float64
    if ve is None:
        a = as_points(v, "v")
        ve, bv, dv = [a[..., k] for k in range(3)], a.shape[:-1], a.dtype
    batch = None
    if bq is not None or bv is not None:
        batch = broadcast_shapes(bq or (), bv or (), ("q", "v"))
    qe, n2, _ = scaled(qe, bq)
    _nonzero(n2, bq, "q")
    out = _rotate(qe, ve, 2.0 / n2)
    if batch is None:
        return np.array(out)
    return stack_last(out, batch, np.result_type(dq, dv))


def _x_perm(xp: Any, q: object, order: tuple[int, ...]) -> Any:
    a, ops = generic_in(q, xp, "q", (4,))
    c = cols(a, 4)
    return ops.out(ops.stack([c[k] for k in order]), 1)


def _x_q2xyzw(xp: Any, q: object) -> Any:
    return _x_perm(xp, q, (1, 2, 3, 0))


def _x_xyzw2q(xp: Any, q: object) -> Any:
    return _x_perm(xp, q, (3, 0, 1, 2))


def q2xyzw(q: object) -> FloatArray:
    """Scalar-first ``[s, x, y, z]`` to scalar-last ``[x, y, z, s]`` (scipy, ROS, Eigen).

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.q2xyzw([1, 2, 3, 4])
    array([2., 3., 4., 1.])
    """
    if (type(q) is not np.ndarray) and (xp := other(q)) is not None:
        if xp is LAZY:
            return lazy(q2xyzw, q)
        return _x_q2xyzw(xp, q)
    return as_shaped(q, "q", (4,))[..., [1, 2, 3, 0]]


def xyzw2q(q: object) -> FloatArray:
    """Scalar-last ``[x, y, z, s]`` (scipy, ROS, Eigen) to scalar-first ``[s, x, y, z]``.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.xyzw2q([2, 3, 4, 1])
    array([1., 2., 3., 4.])
    """
    if (type(q) is not np.ndarray) and (xp := other(q)) is not None:
        if xp is LAZY:
            return lazy(xyzw2q, q)
        return _x_xyzw2q(xp, q)
    return as_shaped(q, "q", (4,))[..., [3, 0, 1, 2]]
