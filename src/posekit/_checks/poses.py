"""The validity of poses: tolerances, the rotation test, and the validators built on it.

The rotation test is the closed form of ``max |RᵀR - I|`` and ``det R`` from the nine
entries of a matrix (:func:`gram_det`: a formula, run on floats, NumPy arrays or the
generic ops); every validator of rotations, transforms, se(3) matrices and unit
quaternions lives here, on NumPy arrays, with the messages the tests match.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from . import FloatArray, as_shaped, raise_where

#: The float64 validity tolerance. Rounding a rotation's entries to six decimals
#: (``np.round(R, 6)``, ``%.5e``, KITTI-style files) moves each by at most 5e-7 and so each
#: entry of ``RᵀR`` by at most ``2 * sqrt(3) * 5e-7 + 3 * (5e-7)² < 1.74e-6`` (a quarter of
#: random rotations reach 1e-6): 2e-6 accepts every such printout, and still refuses a
#: matrix whose ``|RᵀR - I|`` is 1e-5.
ATOL64 = 2e-6
#: Validity tolerances (``|RᵀR - I|`` elementwise, unit norms, bottom rows) by dtype.
_VALID_ATOL = {np.dtype(np.float64): ATOL64, np.dtype(np.float32): 1e-4}
#: Comparison tolerances (``isclose``) by dtype.
_CLOSE_ATOL = {np.dtype(np.float64): 1e-10, np.dtype(np.float32): 1e-5}


def atol_value(atol: object) -> float | None:
    """Validate the option ``atol``: None, or a finite non-negative real number, as a float.

    Raises
    ------
    TypeError
        For anything but a real number (a string, an array, a bool).
    ValueError
        For a negative, NaN, infinite or out-of-float-range number.
    """
    if atol is None:
        return None
    if isinstance(atol, bool) or not isinstance(atol, (int, float, np.integer, np.floating)):
        raise TypeError(f"atol: expected a non-negative number or None, got {atol!r}")
    try:
        v = float(atol)
    except OverflowError:
        v = math.inf
    if not 0.0 <= v < math.inf:
        what = "an integer too large for a float" if isinstance(atol, int) else repr(atol)
        raise ValueError(f"atol: expected a non-negative number (finite), got {what}")
    return v


def fast_tol(atol: object) -> float | None:
    """The tolerance a single-pose fast path tests with: :data:`ATOL64` for None, ``atol``
    for a float in [0, inf), else None (the validated path then checks ``atol`` and says
    what is wrong)."""
    if atol is None:
        return ATOL64
    if type(atol) is float and 0.0 <= atol < math.inf:
        return atol
    return None


def default_atol(a: FloatArray, atol: object) -> float:
    """The validity tolerance: ``atol``, else 2e-6 (float64, :data:`ATOL64`) or 1e-4
    (float32).

    Used by every validity test (classes, readers, predicates); see :func:`close_atol` for
    comparisons.
    """
    v = atol_value(atol)
    return _VALID_ATOL.get(a.dtype, ATOL64) if v is None else v


def close_atol(a: FloatArray, atol: object) -> float:
    """The comparison tolerance (``isclose``): ``atol``, else 1e-10 (float64) or 1e-5 (float32)."""
    v = atol_value(atol)
    return _CLOSE_ATOL.get(a.dtype, 1e-10) if v is None else v


def gram_det(r: Any, xp_max: Any, xp_abs: Any) -> tuple[Any, Any]:
    """``max |RᵀR - I|`` and ``det R`` from the nine entries of R, in closed form."""
    r11, r12, r13, r21, r22, r23, r31, r32, r33 = r
    g = (
        r11 * r11 + r21 * r21 + r31 * r31 - 1.0,
        r12 * r12 + r22 * r22 + r32 * r32 - 1.0,
        r13 * r13 + r23 * r23 + r33 * r33 - 1.0,
        r11 * r12 + r21 * r22 + r31 * r32,
        r11 * r13 + r21 * r23 + r31 * r33,
        r12 * r13 + r22 * r23 + r32 * r33,
    )
    if xp_max is max:
        err = max(map(abs, g))
    else:
        err = xp_abs(g[0])
        for x in g[1:]:
            err = xp_max(err, xp_abs(x))
    det = (
        r11 * (r22 * r33 - r23 * r32)
        - r12 * (r21 * r33 - r23 * r31)
        + r13 * (r21 * r32 - r22 * r31)
    )
    return err, det


def rotation_error(R: object, name: str = "R") -> tuple[Any, Any]:
    """``(max |RᵀR - I|, det R)`` of each matrix, shapes ``(...)`` (floats for one matrix).

    NaN where a matrix has NaN entries; no finiteness check.
    """
    if type(R) is np.ndarray and R.shape == (3, 3) and R.dtype == np.float64:
        r = R.ravel().tolist()
        if math.isfinite(sum(r)):
            return gram_det(r, max, abs)
    a = as_shaped(R, name, (3, 3), finite=False)
    with np.errstate(invalid="ignore", over="ignore"):
        return gram_det([a[..., i, j] for i in range(3) for j in range(3)], np.maximum, np.abs)


def rotation_block(e: list[float]) -> list[float]:
    """The nine entries of the upper-left 3x3 block of a 4x4 matrix's 16 entries ``e``
    (row-major). A list display: three slices joined cost about 2.5 times as much."""
    return [e[0], e[1], e[2], e[4], e[5], e[6], e[8], e[9], e[10]]


def single_rotation_ok(r: list[float], tol: float) -> bool:
    """Whether the nine entries of one matrix make a rotation: a handful of float operations
    that short-circuit at the first failed test (the fast paths' check)."""
    r11, r12, r13, r21, r22, r23, r31, r32, r33 = r
    return (
        abs(r11 * r11 + r21 * r21 + r31 * r31 - 1.0) <= tol
        and abs(r12 * r12 + r22 * r22 + r32 * r32 - 1.0) <= tol
        and abs(r13 * r13 + r23 * r23 + r33 * r33 - 1.0) <= tol
        and abs(r11 * r12 + r21 * r22 + r31 * r32) <= tol
        and abs(r11 * r13 + r21 * r23 + r31 * r33) <= tol
        and abs(r12 * r13 + r22 * r23 + r32 * r33) <= tol
        and r11 * (r22 * r33 - r23 * r32)
        - r12 * (r21 * r33 - r23 * r31)
        + r13 * (r21 * r32 - r22 * r31)
        > 0.0
    )


def first_bad(bad: Any) -> tuple[tuple[int, ...], str]:
    """Index of the first true element of ``bad`` and its text for a message."""
    b = np.asarray(bad)
    if b.ndim == 0:
        return (), ""
    i = tuple(int(k) for k in np.argwhere(b)[0])
    return i, f" (at batch index {i})"


def raise_not_rotations(
    err: Any, det: Any, tol: float, name: str, what: str = "a rotation matrix"
) -> None:
    """Raise ``ValueError`` unless every ``err <= tol`` and ``det > 0``, saying by how much.

    ``err`` and ``det`` are :func:`rotation_error`'s, floats or arrays of the batch shape;
    the message names ``name``, the tolerance, the first failing matrix's ``max |RᵀR - I|``
    and ``det R``, and its batch index.
    """
    with np.errstate(invalid="ignore"):
        bad = ~((err <= tol) & (det > 0.0))
    if not np.any(bad):
        return
    i = first_bad(bad)[0]
    e, d = float(np.asarray(err)[i]), float(np.asarray(det)[i])
    kind = " (a reflection, not a rotation)" if d < 0.0 and e <= tol else ""
    where = f" (at batch index {i})" if i else ""
    raise ValueError(
        f"{name}: expected {what} (|RᵀR - I| <= {tol:g} elementwise, det R > 0), "
        f"got max |RᵀR - I| = {e:.3g} and det R = {d:.6g}{kind}{where}"
    )


def check_rotations(
    R: FloatArray, name: str, atol: object = None, what: str = "a rotation matrix"
) -> None:
    """Raise ``ValueError``, saying by how much, unless every R ``(..., 3, 3)`` is a rotation.

    The one validator of posekit: the classes call it, and the readers (:func:`r2q`,
    :func:`tr2eul`, ...) run :func:`raise_not_rotations` on the same closed form
    (:func:`rotation_error`) from the entries they read.
    """
    tol = default_atol(R, atol)
    if R.ndim == 2:
        e1, d1 = rotation_error(R)
        if e1 <= tol and d1 > 0.0:
            return
    raise_not_rotations(*rotation_error(R, name), tol, name, what)


def rotations_ok(r: Any, tol: float) -> Any:
    """Whether each matrix is a rotation, from its nine entries (arrays of the batch shape):
    the test of :func:`single_rotation_ok` in the same arithmetic (so exactly
    ``max |RᵀR - I| <= tol`` and ``det R > 0`` of :func:`rotation_error`), without
    forming the maximum."""
    r11, r12, r13, r21, r22, r23, r31, r32, r33 = r
    abs_ = np.abs
    with np.errstate(invalid="ignore", over="ignore"):
        ok = abs_(r11 * r11 + r21 * r21 + r31 * r31 - 1.0) <= tol
        ok &= abs_(r12 * r12 + r22 * r22 + r32 * r32 - 1.0) <= tol
        ok &= abs_(r13 * r13 + r23 * r23 + r33 * r33 - 1.0) <= tol
        ok &= abs_(r11 * r12 + r21 * r22 + r31 * r32) <= tol
        ok &= abs_(r11 * r13 + r21 * r23 + r31 * r33) <= tol
        ok &= abs_(r12 * r13 + r22 * r23 + r32 * r33) <= tol
        det = (
            r11 * (r22 * r33 - r23 * r32)
            - r12 * (r21 * r33 - r23 * r31)
            + r13 * (r21 * r32 - r22 * r31)
        )
        ok &= det > 0.0
    return ok


def check_entries(r: Any, tol: float, name: str, what: str = "a rotation matrix") -> None:
    """:func:`raise_not_rotations` for the nine entries ``r`` (arrays of the batch shape)
    of a stack of matrices, as the readers hold them: :func:`rotations_ok` on them, and
    the sizes of the violation only when there is one."""
    if np.all(rotations_ok(r, tol)):
        return
    with np.errstate(invalid="ignore", over="ignore"):
        err, det = gram_det(r, np.maximum, np.abs)
    raise_not_rotations(err, det, tol, name, what)


def check_bottom_rows(T: FloatArray, tol: float, name: str) -> None:
    """Raise ``ValueError`` unless each bottom row of ``T`` ``(..., 4, 4)`` is
    ``(0, 0, 0, 1)`` to within ``tol`` (as :func:`~posekit.ishom` requires)."""
    row = T[..., 3, :]
    dev = np.abs(row - np.array((0.0, 0.0, 0.0, 1.0), dtype=T.dtype)).max(axis=-1)
    bad = ~(dev <= tol)
    if np.any(bad):
        i = first_bad(bad)[0]
        where = f" (at batch index {i})" if i else ""
        got = ", ".join(f"{v:.6g}" for v in row[i].tolist())
        raise ValueError(
            f"{name}: expected a rigid transform with bottom row (0, 0, 0, 1) (to within "
            f"{tol:g}), got ({got}){where}"
        )


def check_poses(a: FloatArray, name: str, atol: object = None) -> None:
    """:func:`check_rotations` for rotations ``(..., 3, 3)``; for transforms ``(..., 4, 4)``
    the rotation parts and the bottom rows (:func:`check_bottom_rows`), as
    :func:`~posekit.ishom`."""
    tol = default_atol(a, atol)
    if a.shape[-1] == 4:
        check_rotations(a[..., :3, :3], name, tol, "a rigid transform with a rotation part")
        check_bottom_rows(a, tol, name)
    else:
        check_rotations(a, name, tol)


def single_pose_ok(e: list[float], tol: float = ATOL64) -> bool:
    """Whether the 9 (3x3) or 16 (4x4) entries of one matrix are a rotation or a rigid
    transform to within ``tol`` (the fast paths' :func:`check_poses`, and
    :func:`~posekit.ishom`'s test): False for a NaN or infinite entry."""
    if len(e) == 9:
        return single_rotation_ok(e, tol)
    r = rotation_block(e)
    return (
        abs(e[12]) <= tol
        and abs(e[13]) <= tol
        and abs(e[14]) <= tol
        and abs(e[15] - 1.0) <= tol
        and math.isfinite(e[3])
        and math.isfinite(e[7])
        and math.isfinite(e[11])
        and single_rotation_ok(r, tol)
    )


def fast_check_bottom_rows(a: FloatArray, batch: tuple[int, ...] | None, atol: object) -> None:
    """:func:`check_bottom_rows`, on Python floats for a single float64 transform."""
    if batch is None and (atol is None or type(atol) is float):
        tol = ATOL64 if atol is None else atol
        b = a[3].tolist()
        if max(abs(b[0]), abs(b[1]), abs(b[2]), abs(b[3] - 1.0)) <= tol:
            return
    check_bottom_rows(a, default_atol(a, atol), "T")


def check_transforms(T: FloatArray, name: str, atol: float | None) -> None:
    """Raise ``ValueError``, saying by how much, unless every T is a rigid transform."""
    tol = default_atol(T, atol)
    if T.ndim == 2:
        b0, b1, b2, b3 = T[3].tolist()
        if max(abs(b0), abs(b1), abs(b2), abs(b3 - 1.0)) <= tol:
            check_rotations(T[:3, :3], name, atol, "a rigid transform with a rotation part")
            return
    last = np.abs(T[..., 3, :] - np.array([0.0, 0.0, 0.0, 1.0], dtype=T.dtype)).max(axis=-1)
    if np.any(last > tol):
        i, where = first_bad(last > tol)
        raise ValueError(
            f"{name}: expected a rigid transform with bottom row (0, 0, 0, 1), got bottom row "
            f"{T[i][3].tolist()} (max error {float(last[i]):.3g} > {tol:g}){where}"
        )
    check_rotations(T[..., :3, :3], name, atol, "a rigid transform with a rotation part")


def check_se3(X: FloatArray) -> None:
    """Raise ``ValueError`` unless every X is ``[[skew(ω), v], [0, 0]]``."""
    bottom = np.abs(X[..., 3, :]).max(axis=-1)
    last = " (a rigid transform: Twist3(SE3(T)) takes its logarithm)"
    raise_where(
        bottom > 0.0,
        "S: expected an se(3) matrix with bottom row (0, 0, 0, 0)"
        + (last if np.any(X[..., 3, 3] == 1.0) else ""),
    )
    W = X[..., :3, :3]
    tol = default_atol(X, None) * np.maximum(1.0, np.abs(W).max(axis=(-2, -1)))
    raise_where(
        np.abs(W + np.swapaxes(W, -1, -2)).max(axis=(-2, -1)) > tol,
        "S: expected an se(3) matrix whose upper-left 3x3 block is skew-symmetric",
    )


#: How far from skew-symmetric an so(3) matrix may be, relative to its largest entry (at
#: least 1): float64, float32.
SKEW_TOL64, SKEW_TOL32 = 1e-10, 1e-5


def single_skew_ok(s: list[float]) -> bool:
    """Whether the nine entries ``s`` (row-major, finite floats) of one matrix are those of
    a skew-symmetric one to within :data:`SKEW_TOL64`: :func:`check_skew`'s test,
    on floats (the fast paths' check)."""
    s11, s12, s13, s21, s22, s23, s31, s32, s33 = s
    asym = max(abs(s11 + s11), abs(s12 + s21), abs(s13 + s31))
    asym = max(asym, abs(s22 + s22), abs(s23 + s32), abs(s33 + s33))
    return asym <= SKEW_TOL64 * max(1.0, max(map(abs, s)))


def check_skew(S: FloatArray, name: str) -> None:
    tol = SKEW_TOL32 if S.dtype == np.float32 else SKEW_TOL64
    asym = np.abs(S + np.swapaxes(S, -1, -2)).max(axis=(-2, -1))
    raise_where(
        asym > tol * np.maximum(1.0, np.abs(S).max(axis=(-2, -1))),
        f"{name}: expected skew-symmetric matrices (S = -Sᵀ); for a batch of three "
        "rotation vectors pass shape (3, 1, 3) or use a (..., 3) array that is not 3x3",
    )


def check_unit(q: FloatArray, norms: Any, atol: float | None, name: str = "q") -> None:
    """Raise ``ValueError``, saying by how much, unless every ``| |q| - 1 | <= atol``
    (``norms``: ``|q|``, by :func:`~posekit.qnorm`)."""
    tol = default_atol(q, atol)
    if type(norms) is float or np.ndim(norms) == 0:  # one quaternion: the same tests on a float
        f = float(norms)
        if f == 0.0:
            raise _zero_quaternion(name, "")
        if abs(f - 1.0) > tol:
            raise _not_unit(name, tol, f, "")
        return
    n = np.asarray(norms)
    if np.any(n == 0.0):
        raise _zero_quaternion(name, first_bad(n == 0.0)[1])
    bad = np.abs(n - 1.0) > tol
    if np.any(bad):
        i, where = first_bad(bad)
        raise _not_unit(name, tol, float(n[i]), where)


def _zero_quaternion(name: str, where: str) -> ValueError:
    return ValueError(f"{name}: expected a unit quaternion, got a zero one{where}")


def _not_unit(name: str, tol: float, norm: float, where: str) -> ValueError:
    return ValueError(
        f"{name}: expected a unit quaternion (| |q| - 1 | <= {tol:g}), got |q| = "
        f"{norm:.6g}{where}; normalise explicitly with Quaternion(q).unit()"
    )
