"""Rotation matrices: elementary rotations, skew-symmetric matrices, checks and repair.

Glossary
--------
R
    A rotation matrix, shape ``(..., 3, 3)``, orthonormal with ``det R = +1``. Its columns
    are the unit axes of the rotated frame expressed in the reference frame.
[v]x
    The skew-symmetric matrix of a 3-vector, ``[v]x w = v x w``.
se(3) matrix
    ``[[ [w]x, v ], [0, 0]]``, shape ``(..., 4, 4)``, for the 6-vector ``(v, w)``.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from .._checks import (
    FAST_SCALARS,
    FloatArray,
    as_real,
    as_shaped,
    unit_factor,
)
from .._checks.poses import (
    ATOL64,
    atol_value,
    default_atol,
    gram_det,
    rotation_block,
    rotations_ok,
    single_rotation_ok,
)
from . import _kernels
from ._ops import (
    F64,
    LAZY,
    ArrayOps,
    any_args,
    assemble,
    blockwise,
    cols,
    entries,
    generic_in,
    lazy,
    other,
    single_entries,
    single_vector,
    stack_last,
    tracing,
)

if TYPE_CHECKING:
    from ._generic import GenericOps

__all__ = ["isrot", "rotx", "roty", "rotz", "skew", "skewa", "trnorm", "vex", "vexa"]


def _rx(c: Any, s: Any) -> tuple[Any, ...]:
    return (1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)


def _ry(c: Any, s: Any) -> tuple[Any, ...]:
    return (c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)


def _rz(c: Any, s: Any) -> tuple[Any, ...]:
    return (c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)


ELEMENTARY = {"x": _rx, "y": _ry, "z": _rz}


def rx_entries(t: Any, ops: Any) -> tuple[Any, ...]:
    """The nine entries of ``Rx(t)`` (row-major), with ``ops``' cosine and sine."""
    return _rx(ops.cos(t), ops.sin(t))


def ry_entries(t: Any, ops: Any) -> tuple[Any, ...]:
    """The nine entries of ``Ry(t)`` (row-major), with ``ops``' cosine and sine."""
    return _ry(ops.cos(t), ops.sin(t))


def rz_entries(t: Any, ops: Any) -> tuple[Any, ...]:
    """The nine entries of ``Rz(t)`` (row-major), with ``ops``' cosine and sine."""
    return _rz(ops.cos(t), ops.sin(t))


#: The entries of the rotation about each axis by an angle (the batch paths' formulas,
#: which the compiled kernels copy).
ELEMENTARY_ANGLE = {"x": rx_entries, "y": ry_entries, "z": rz_entries}


def hom_entries(r: tuple[Any, ...] | list[Any], t: tuple[Any, ...]) -> tuple[Any, ...]:
    """The 16 entries of ``[[R, t], [0, 1]]`` from the 9 of R and the 3 of t."""
    return (*r[0:3], t[0], *r[3:6], t[1], *r[6:9], t[2], 0.0, 0.0, 0.0, 1.0)


def elementary(axis: str, theta: object, unit: str, hom: bool) -> FloatArray:
    """Rotation about a coordinate axis, 3x3 or (``hom``) 4x4, over a batch of angles."""
    if type(theta) not in FAST_SCALARS:
        return _elementary_batch(axis, theta, unit, hom)
    f = 1.0 if type(unit) is str and unit == "rad" else unit_factor(unit)
    try:
        t = float(theta) * f  # type: ignore[arg-type]
    except OverflowError:
        t = math.inf
    if not math.isfinite(t):
        what = "an integer too large for a float" if type(theta) is int else theta
        raise ValueError(f"theta: expected a finite number, got {what}")
    e = ELEMENTARY[axis](math.cos(t), math.sin(t))
    if hom:
        return assemble(hom_entries(e, (0.0, 0.0, 0.0)), None, 4, np.float64)
    return np.array(e).reshape(3, 3)


def _x_elementary(xp: Any, axis: str, theta: object, unit: str, hom: bool) -> Any:
    f = unit_factor(unit)
    ta, ops = generic_in(theta, xp, "theta", ())
    e = ELEMENTARY_ANGLE[axis](ta * f, ops)
    if hom:
        return ops.out(ops.assemble(hom_entries(e, (0.0, 0.0, 0.0)), 4), 2)
    return ops.out(ops.assemble(e, 3), 2)


@blockwise((None, 0, None, None), generic=_x_elementary, kernel=any_args)
def _elementary_batch(axis: str, theta: object, unit: str, hom: bool) -> FloatArray:
    k = _kernels.elementary(axis, theta, unit, hom)
    if k is not None:
        return k
    ta = as_real(theta, "theta") * unit_factor(unit)
    e = ELEMENTARY_ANGLE[axis](ta, ArrayOps)
    if hom:
        return assemble(hom_entries(e, (0.0, 0.0, 0.0)), ta.shape, 4, ta.dtype)
    return assemble(e, ta.shape, 3, ta.dtype)


def rotx(theta: object, unit: str = "rad") -> FloatArray:
    """Rotation about the x-axis.

    ``Rx(θ) = [[1, 0, 0], [0, cθ, -sθ], [0, sθ, cθ]]``.

    Parameters
    ----------
    theta : float or array_like, shape (...)
        Angle of rotation.
    unit : {"rad", "deg"}
        Unit of ``theta``.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.rotx(90, unit="deg").round(12) + 0.0
    array([[ 1.,  0.,  0.],
           [ 0.,  0., -1.],
           [ 0.,  1.,  0.]])
    """
    return elementary("x", theta, unit, False)


def roty(theta: object, unit: str = "rad") -> FloatArray:
    """Rotation about the y-axis.

    ``Ry(θ) = [[cθ, 0, sθ], [0, 1, 0], [-sθ, 0, cθ]]``.

    Parameters
    ----------
    theta : float or array_like, shape (...)
        Angle of rotation.
    unit : {"rad", "deg"}
        Unit of ``theta``.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.roty([0.0, 0.5]).shape
    (2, 3, 3)
    """
    return elementary("y", theta, unit, False)


def rotz(theta: object, unit: str = "rad") -> FloatArray:
    """Rotation about the z-axis.

    ``Rz(θ) = [[cθ, -sθ, 0], [sθ, cθ, 0], [0, 0, 1]]``.

    Parameters
    ----------
    theta : float or array_like, shape (...)
        Angle of rotation.
    unit : {"rad", "deg"}
        Unit of ``theta``.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.rotz(30, unit="deg")[0]
    array([ 0.8660254, -0.5      ,  0.       ])
    """
    return elementary("z", theta, unit, False)


def skew_entries(x: Any, y: Any, z: Any) -> tuple[Any, ...]:
    """The nine entries of ``[v]x`` for ``v = (x, y, z)``."""
    return (0.0, -z, y, z, 0.0, -x, -y, x, 0.0)


def vex_entries(s: list[Any]) -> tuple[Any, Any, Any]:
    """The vector of the skew-symmetric part of the matrix of entries ``s`` (row-major)."""
    return 0.5 * (s[7] - s[5]), 0.5 * (s[2] - s[6]), 0.5 * (s[3] - s[1])


def skewa_entries(v1: Any, v2: Any, v3: Any, w1: Any, w2: Any, w3: Any) -> tuple[Any, ...]:
    """The sixteen entries of the se(3) matrix of the twist ``(v, ω)``."""
    return (0.0, -w3, w2, v1, w3, 0.0, -w1, v2, -w2, w1, 0.0, v3, 0.0, 0.0, 0.0, 0.0)


def _x_skew(xp: Any, v: object) -> Any:
    a, ops = generic_in(v, xp, "v", (3,))
    return ops.out(ops.assemble(skew_entries(*cols(a, 3)), 3), 2)


def _x_vex(xp: Any, S: object) -> Any:
    a, ops = generic_in(S, xp, "S", (3, 3))
    return ops.out(ops.stack(list(vex_entries(entries(a)))), 1)


@blockwise((1,), generic=_x_skew)
def skew(v: object) -> FloatArray:
    """Skew-symmetric matrix of a 3-vector.

    ``skew(v) @ w == np.cross(v, w)``; ``skew(v) = [[0, -z, y], [z, 0, -x], [-y, x, 0]]``.

    Parameters
    ----------
    v : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.skew([1, 2, 3])
    array([[ 0., -3.,  2.],
           [ 3.,  0., -1.],
           [-2.,  1.,  0.]])
    """
    e = single_vector(v, 3)
    if e is not None:
        return assemble(skew_entries(*e), None, 3, F64)
    a = as_shaped(v, "v", (3,))
    return assemble(skew_entries(*cols(a, 3)), a.shape[:-1], 3, a.dtype)


@blockwise((2,), generic=_x_vex)
def vex(S: object) -> FloatArray:
    """The 3-vector of a skew-symmetric matrix, the inverse of :func:`skew`.

    ``vex(S) = ((S32 - S23) / 2, (S13 - S31) / 2, (S21 - S12) / 2)``: the vector of the
    skew-symmetric part of S, so a matrix that is skew-symmetric only to rounding is read
    in the least-squares sense.

    Parameters
    ----------
    S : array_like, shape (..., 3, 3)

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.vex(pk.skew([1, 2, 3]))
    array([1., 2., 3.])
    """
    e = single_entries(S, 3)
    if e is not None:
        return stack_last(vex_entries(e), None, F64)
    a = as_shaped(S, "S", (3, 3))
    return stack_last(vex_entries(entries(a)), a.shape[:-2], a.dtype)


def _x_skewa(xp: Any, x: object) -> Any:
    a, ops = generic_in(x, xp, "x", (6,))
    return ops.out(ops.assemble(skewa_entries(*cols(a, 6)), 4), 2)


def _x_vexa(xp: Any, X: object) -> Any:
    a, ops = generic_in(X, xp, "X", (4, 4))
    w = (a[..., 2, 1] - a[..., 1, 2], a[..., 0, 2] - a[..., 2, 0], a[..., 1, 0] - a[..., 0, 1])
    return ops.out(ops.stack([*(a[..., k, 3] for k in range(3)), *(0.5 * e for e in w)]), 1)


def skewa(x: object) -> FloatArray:
    """The se(3) matrix of a 6-vector (twist) ``(v, ω)``.

    ``skewa((v, ω)) = [[skew(ω), v], [0, 0]]``, translation part first.

    Parameters
    ----------
    x : array_like, shape (..., 6)

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.skewa([1, 2, 3, 0, 0, 1])[:3]
    array([[ 0., -1.,  0.,  1.],
           [ 1.,  0., -0.,  2.],
           [-0.,  0.,  0.,  3.]])
    """
    if (type(x) is not np.ndarray) and (xp := other(x)) is not None:
        if xp is LAZY:
            return lazy(skewa, x)
        return _x_skewa(xp, x)
    e = single_vector(x, 6)
    if e is not None:
        return assemble(skewa_entries(*e), None, 4, F64)
    a = as_shaped(x, "x", (6,))
    return assemble(skewa_entries(*cols(a, 6)), a.shape[:-1], 4, a.dtype)


def vexa(X: object) -> FloatArray:
    """The 6-vector ``(v, ω)`` of an se(3) matrix, the inverse of :func:`skewa`.

    Parameters
    ----------
    X : array_like, shape (..., 4, 4)

    Returns
    -------
    ndarray, shape (..., 6)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.vexa(pk.skewa([1, 2, 3, 4, 5, 6]))
    array([1., 2., 3., 4., 5., 6.])
    """
    if (type(X) is not np.ndarray) and (xp := other(X)) is not None:
        if xp is LAZY:
            return lazy(vexa, X)
        return _x_vexa(xp, X)
    e = single_entries(X, 4)
    if e is not None:
        return stack_last((e[3], e[7], e[11], *vex_entries(rotation_block(e))), None, F64)
    a = as_shaped(X, "X", (4, 4))
    return np.concatenate((a[..., :3, 3], vex(a[..., :3, :3])), axis=-1)


def generic_tol(ops: GenericOps, atol: object) -> float:
    """:func:`default_atol` for the dtype of ``ops``."""
    v = atol_value(atol)
    if v is not None:
        return v
    return 1e-4 if ops.xp.finfo(ops.dtype).bits == 32 else ATOL64


def tol_text(ops: GenericOps, tol: float) -> str:
    """``tol`` for an error message; under tracing (where the message is never shown, and
    ``torch.compile`` with dynamic shapes may hold ``tol`` as a symbol it cannot format)
    just ``"atol"``."""
    return "atol" if ops.traced else f"{tol:g}"


def generic_rotation_in(
    xp: Any, R: object, name: str, check: object, atol: object
) -> tuple[list[Any], GenericOps, Any]:
    """:func:`~posekit.core.euler.rotation_in` for the arrays of namespace ``xp``: the nine
    rotation entries, the ops, and the full array; ``check`` refuses non-rotations through
    :meth:`GenericOps.refuse`."""
    from .._checks import boolean

    checked = boolean(check, "check")
    shape = tuple(R.shape)  # type: ignore[attr-defined]
    if len(shape) < 2 or shape[-2:] not in ((3, 3), (4, 4)):
        raise ValueError(f"{name}: expected shape (..., 3, 3) or (..., 4, 4), got shape {shape}")
    # a 3x3 matrix with NaN or infinity fails the rotation test: the finiteness test is
    # then made only to say which of the two refused it
    # check=False under tracing skips every value test (NaN and infinity go through the
    # arithmetic into the outputs): one pass over the input less
    finite = (not checked or shape[-1] == 4) and (checked or not tracing(R))
    a, ops = generic_in(R, xp, name, shape[-2:], finite=finite)
    tol = generic_tol(ops, atol)
    e = [a[..., i, j] for i in range(3) for j in range(3)]
    if checked:
        err, det = gram_det(e, ops.maximum, ops.abs)
        bad = ~((err <= tol) & (det > 0.0))
        if shape[-1] == 3 and not (ops.traced or tracing(bad)) and bool(xp.any(bad)):
            ops.refuse_nonfinite(a, 2, name)
        what = "a rotation matrix" if shape[-1] == 3 else "a rigid transform with a rotation part"
        ops.refuse(
            bad,
            f"{name}: expected {what} (|RᵀR - I| <= {tol_text(ops, tol)} elementwise, det R > 0)",
        )
    return e, ops, a


def _x_isrot(xp: Any, R: object, atol: float | None = None) -> Any:
    shape = tuple(R.shape)  # type: ignore[attr-defined]
    if len(shape) < 2 or shape[-2:] != (3, 3):
        return xp.zeros(shape[:-2] if len(shape) >= 2 else (), dtype=xp.bool)
    a, ops = generic_in(R, xp, "R", (3, 3), finite=False)
    tol = generic_tol(ops, atol)
    err, det = gram_det([a[..., i, j] for i in range(3) for j in range(3)], ops.maximum, ops.abs)
    return (err <= tol) & (det > 0.0)


def isrot(R: object, atol: float | None = None) -> Any:
    """Whether matrices are rotations: ``|RᵀR - I| <= atol`` elementwise and ``det R > 0``.

    A predicate: it answers False (never raises) for input that is not a stack of 3x3
    matrices of finite real numbers; only a bad ``atol`` raises.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
    atol : float, optional
        Absolute tolerance; default 2e-6 for float64 and 1e-4 for float32.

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
    >>> bool(pk.isrot(pk.rotx(0.3))), bool(pk.isrot(2 * pk.rotx(0.3)))
    (True, False)
    >>> pk.isrot([1, 2, 3]), pk.isrot("R")
    (False, False)
    """
    if (type(R) is not np.ndarray) and (xp := other(R, atol)) is not None:
        if xp is LAZY:
            return lazy(isrot, R, atol)
        return _x_isrot(xp, R, atol)
    if type(R) is np.ndarray and R.shape == (3, 3) and R.dtype == np.float64:
        r = R.ravel().tolist()
        tol = default_atol(R, atol)
        return single_rotation_ok(r, tol)
    tol_opt = atol_value(atol)
    try:
        a = as_shaped(R, "R", (3, 3), finite=False)
    except (TypeError, ValueError):
        return False
    ok = np.asarray(rotations_ok(entries(a), default_atol(a, tol_opt)))
    return ok if ok.ndim else bool(ok)


def _x_trnorm(xp: Any, R: object) -> Any:
    shape = tuple(R.shape)  # type: ignore[attr-defined]
    if len(shape) < 2 or shape[-2:] not in ((3, 3), (4, 4)):
        raise ValueError(f"R: expected shape (..., 3, 3) or (..., 4, 4), got shape {shape}")
    a, ops = generic_in(R, xp, "R", shape[-2:])
    mm, tr = xp.matmul, xp.matrix_transpose
    m = a[..., :3, :3]
    u, sv, vt = xp.linalg.svd(ops.stop(m))
    ops.refuse(
        sv[..., 1] <= 1e-12 * sv[..., 0],
        "R: a matrix has rank below 2; it has no unique nearest rotation",
    )
    d = ops.where(xp.linalg.det(mm(u, vt)) < 0.0, -1.0, 1.0)  # ±1 (xp.sign breaks torch.compile)
    u = xp.concat([u[..., :, :2], u[..., :, 2:] * d[..., None, None]], axis=-1)
    sv = xp.concat([sv[..., :2], sv[..., 2:] * d[..., None]], axis=-1)
    q = mm(u, vt)
    # The gradient of the projection without the SVD's 1/(σi² - σj²) (NaN at a rotation):
    # dQ = U K Vᵀ with K = (M - Mᵀ) / (σi + σj), M = Uᵀ dR V (U, σ signed by det).
    den = sv[..., :, None] + sv[..., None, :]
    den = xp.where(den == 0.0, xp.ones_like(den), den)
    mk = mm(tr(u), mm(m, tr(vt)))
    lin = mm(u, mm((mk - tr(mk)) / den, vt))
    q = q + (lin - ops.stop(lin))
    q = 1.5 * q - 0.5 * mm(q, mm(tr(q), q))
    if shape[-1] == 3:
        return ops.out(q, 2)
    e = [q[..., i, j] for i in range(3) for j in range(3)]
    return ops.out(ops.assemble(hom_entries(e, tuple(a[..., k, 3] for k in range(3))), 4), 2)


def trnorm(R: object) -> FloatArray:
    """The nearest proper rotation (Frobenius norm) to each matrix.

    ``trnorm(R) = U diag(1, 1, det(U Vᵀ)) Vᵀ`` for the SVD ``R = U Σ Vᵀ``, polished by one
    Newton step so that the result is orthonormal with ``det = +1`` to rounding. A 4x4
    transform keeps its translation and gets the bottom row ``(0, 0, 0, 1)``.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3) or (..., 4, 4)

    Returns
    -------
    ndarray, same shape as ``R``

    Raises
    ------
    ValueError
        If a matrix has rank below 2, where no unique nearest rotation exists.

    Notes
    -----
    Gradients (PyTorch, JAX): the projection's own derivative
    ``dQ = U [(M - Mᵀ) / (σᵢ + σⱼ)] Vᵀ``, ``M = Uᵀ dR V`` (U and σ signed by det),
    not the SVD's, whose ``1 / (σᵢ² - σⱼ²)`` is NaN at a rotation (equal σ); finite and
    exact at an orthonormal matrix.

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> bool(np.allclose(pk.trnorm(1.01 * pk.rotx(0.3)), pk.rotx(0.3), atol=1e-15))
    True
    """
    if type(R) is not np.ndarray and (xp := other(R)) is not None:
        if xp is LAZY:
            return lazy(trnorm, R)
        return _x_trnorm(xp, R)
    a = as_real(R, "R")
    if a.ndim >= 2 and a.shape[-2:] == (4, 4):
        out = a.copy()
        out[..., :3, :3] = trnorm(a[..., :3, :3])
        out[..., 3, :] = (0.0, 0.0, 0.0, 1.0)
        return out
    a = as_shaped(a, "R", (3, 3), alt="(..., 4, 4)")
    u, sv, vt = np.linalg.svd(a)
    if np.any(sv[..., 1] <= 1e-12 * sv[..., 0]):
        raise ValueError("R: a matrix has rank below 2; it has no unique nearest rotation")
    d = np.sign(np.linalg.det(np.matmul(u, vt)))
    u[..., :, 2] *= d[..., None]
    q = np.matmul(u, vt)
    q = 1.5 * q - 0.5 * np.matmul(q, np.matmul(np.swapaxes(q, -1, -2), q))
    return q
