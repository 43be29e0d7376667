"""Averages and distances of rotations and poses.

Glossary
--------
chordal L2 mean
    ``R̄ = argmin Σ wᵢ |R - Rᵢ|²_F`` over SO(3). For unit quaternions it is the eigenvector
    of the largest eigenvalue of ``M = Σ wᵢ qᵢ qᵢᵀ`` (Markley et al. 2007), which is blind
    to the sign of each qᵢ, as it must be.
pose mean
    Rotation by the chordal L2 mean, translation by the weighted arithmetic mean.
geodesic distance
    The angle of ``R1ᵀ R2``, in ``[0, π]``.
angle difference
    ``a - b`` wrapped into ``(-π, π]``.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from .._checks import (
    FloatArray,
    as_real,
    as_rotation_part,
    as_shaped,
    batch_axes,
    check_nonempty,
    fast_float,
    raise_where,
    unit_factor,
)
from .._checks.poses import check_poses, check_rotations
from ._ops import LAZY, ArrayOps, Ops, ScalarOps, generic_in, lazy, other
from .angvec import tr2angvec
from .quaternions import (
    generic_shepperd,
    generic_shepperd_array,
    q2r,
    qunit,
    r2q,
    r_entries,
    x_quat,
)
from .rotations import generic_rotation_in, hom_entries

if TYPE_CHECKING:
    from ._generic import GenericOps

__all__ = ["angdiff", "angdist", "qmean", "trmean"]


def _weights(
    weights: object, batch: tuple[int, ...], axes: tuple[int, ...], dtype: Any
) -> FloatArray:
    """The weights broadcast to ``batch``, in ``dtype``, scaled so that the largest along
    ``axes`` is in [0.5, 1): a positive factor on all the weights (1e308, 5e-324) changes
    nothing (a power of two not even the rounding)."""
    if weights is None:
        return np.ones(batch, dtype=dtype)
    w = as_real(weights, "weights")
    try:
        w = np.broadcast_to(w, batch)
    except ValueError:
        raise ValueError(
            f"weights: expected a shape that broadcasts to the batch shape {batch}, got {w.shape}"
        ) from None
    raise_where(w < 0.0, "weights: expected non-negative weights, got a negative one")
    top = w.max(axis=axes)
    raise_where(top == 0.0, "weights: expected weights that are not all zero")
    # scaled by a power of two, exactly: the largest weight along axes lands in [0.5, 1)
    _, e = np.frexp(np.expand_dims(top, axes))
    return np.ldexp(w, -e).astype(dtype, copy=False)


def _x_weights(ops: GenericOps, weights: object, shape: tuple[int, ...], axes: Any) -> Any:
    xp = ops.xp
    if weights is None:
        return xp.ones(shape, dtype=ops.dtype, device=ops.device)
    w, o = generic_in(weights, xp, "weights", ())
    ops.merge(o)
    w = xp.broadcast_to(xp.astype(w, ops.dtype), shape)
    ops.refuse(w < 0.0, "weights: expected non-negative weights, got a negative one")
    top = xp.max(w, axis=axes, keepdims=True)
    ops.refuse(top == 0.0, "weights: expected weights that are not all zero")
    return w / ops.where(top == 0.0, 1.0, top)  # a positive factor changes nothing


def _x_qmean_of(ops: GenericOps, u: Any, weights: object, axis: object) -> tuple[Any, ...]:
    """The chordal mean of the unit quaternions ``u`` (..., 4) on the generic path, with
    the weights and the axes it reduced."""
    xp = ops.xp
    axes = batch_axes(axis, u.ndim - 1)
    check_nonempty(tuple(u.shape[:-1]), axes, "q", "quaternion")
    w = _x_weights(ops, weights, tuple(u.shape[:-1]), axes)
    ops.reduce(tuple(u.shape[:-1]), axes)
    M = xp.sum(w[..., None, None] * u[..., :, None] * u[..., None, :], axis=axes)
    vals, vecs = xp.linalg.eigh(M)
    tol = 1e-12 if xp.finfo(ops.dtype).bits == 64 else 1e-5
    ops.refuse(
        vals[..., 3] - vals[..., 2] <= tol * ops.abs(vals[..., 3]),
        "q: the mean is not unique (the rotations are spread symmetrically, e.g. two "
        "rotations 180 degrees apart)",
    )
    # the power step of _markley: M m / |M m| (eigh leaves a few eps; its gradient is the
    # eigenvector's, m being a fixed point of the step)
    m = xp.sum(M * vecs[..., None, :, 3], axis=-1)
    m = m / xp.sqrt(xp.sum(m * m, axis=-1, keepdims=True))
    return ops.where(m[..., :1] < 0.0, -m, m), w, axes


def _x_qmean(xp: Any, q: object, weights: object = None, axis: object = None) -> Any:
    c, n2, ops = x_quat(xp, q)
    f = ops.inv_norm(n2)
    return ops.out(_x_qmean_of(ops, ops.stack([e * f for e in c]), weights, axis)[0], 1)


def _x_trmean(xp: Any, T: object, weights: object = None, axis: object = None) -> Any:
    r, ops, a = generic_rotation_in(xp, T, "T", True, None)
    q = generic_shepperd_array(r, ops)
    m, w, axes = _x_qmean_of(ops, q, weights, axis)
    w0, x0, y0, z0 = (m[..., k] for k in range(4))
    e = r_entries(w0, x0, y0, z0, 2.0 / (w0 * w0 + x0 * x0 + y0 * y0 + z0 * z0))
    if a.shape[-1] == 3:
        return ops.out(ops.assemble(e, 3), 2)
    t = [xp.sum(w * a[..., k, 3], axis=axes) / xp.sum(w, axis=axes) for k in range(3)]
    return ops.out(ops.assemble(hom_entries(e, tuple(t)), 4), 2)


def qmean(q: object, weights: object = None, axis: object = None) -> FloatArray:
    """Chordal L2 mean of unit quaternions, blind to their signs, with ``s >= 0``.

    ``q̄ = argmax_{|x| = 1} xᵀ M x`` with ``M = Σ wᵢ qᵢ qᵢᵀ``: the eigenvector of the
    largest eigenvalue.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    weights : array_like, optional
        Non-negative, broadcastable to the batch shape of ``q``.
    axis : int or None
        The batch axis to average over; None averages over all of them.

    Returns
    -------
    ndarray, shape (4,) or the batch shape without ``axis``, then 4

    Raises
    ------
    ValueError
        If the mean is not unique (the two largest eigenvalues of M are equal, as for two
        rotations 180 degrees apart), for an empty batch, or for bad weights (negative,
        all zero, NaN or infinite, or of a shape that does not broadcast).
    TypeError
        For weights that are not real numbers.

    Notes
    -----
    The weights are divided by their largest value first, so scaling all of them by a
    positive factor (1e308, or a subnormal 5e-324) gives the same mean. A dask batch
    (or dask weights) gives a lazy dask array: partial sums per block, then one small
    eigenproblem per output, equal to NumPy's to rounding.

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> q = pk.r2q(pk.rotz([-0.2, 0.2, 0.0]))
    >>> bool(np.allclose(pk.qmean(q), [1, 0, 0, 0], atol=1e-15))
    True
    """
    if (type(q) is not np.ndarray or weights is not None) and (xp := other(q, weights)) is not None:
        if xp is LAZY:
            return lazy(qmean, q, weights, axis)
        return _x_qmean(xp, q, weights, axis)
    a = as_shaped(q, "q", (4,))
    axes = batch_axes(axis, a.ndim - 1)
    check_nonempty(a.shape[:-1], axes, "q", "quaternion")
    w = _weights(weights, a.shape[:-1], axes, a.dtype)
    u = qunit(a)
    return _markley(np.einsum("...,...i,...j->...ij", w, u, u).sum(axis=axes))


def _markley(M: FloatArray) -> FloatArray:
    """The unit eigenvector (``s >= 0``) of the largest eigenvalue of each ``M`` (..., 4, 4),
    refused where that eigenvalue is not simple."""
    vals, vecs = np.linalg.eigh(M)
    tol = 1e-12 if M.dtype == np.float64 else 1e-5
    raise_where(
        vals[..., 3] - vals[..., 2] <= tol * np.abs(vals[..., 3]),
        "q: the mean is not unique (the rotations are spread symmetrically, e.g. two "
        "rotations 180 degrees apart)",
    )
    # one power step, M m / |M m|: eigh leaves a few eps in the eigenvector (4.3 eps
    # measured, OpenBLAS on AMD Zen 3); the step shrinks the error by the ratio of the two
    # largest eigenvalues (< 1) and rounds to about 1 eps (1.5 measured)
    m = np.einsum("...ij,...j->...i", M, vecs[..., :, 3])
    m = m / np.linalg.norm(m, axis=-1, keepdims=True)
    return np.where(m[..., :1] < 0.0, -m, m)


def _pose(Rm: FloatArray, t: FloatArray) -> FloatArray:
    """Transforms ``(..., 4, 4)`` from rotations and translations."""
    out = np.zeros((*Rm.shape[:-2], 4, 4), dtype=Rm.dtype)
    out[..., :3, :3] = Rm
    out[..., :3, 3] = t
    out[..., 3, 3] = 1.0
    return out


def trmean(T: object, weights: object = None, axis: object = None) -> FloatArray:
    """Mean of rotations (chordal L2) or of poses (and translations averaged).

    ``R̄ = argmin Σ wᵢ |R - Rᵢ|²_F`` (through :func:`qmean`); for 4x4 transforms
    ``t̄ = Σ wᵢ tᵢ / Σ wᵢ``, without overflow for weights or translations near 1e308.

    Parameters
    ----------
    T : array_like, shape (..., 3, 3) or (..., 4, 4)
    weights : array_like, optional
        Non-negative, broadcastable to the batch shape.
    axis : int or None
        The batch axis to average over; None averages over all of them.

    Returns
    -------
    ndarray, shape (3, 3) or (4, 4), or the batch shape without ``axis`` then the matrix

    Raises
    ------
    ValueError
        As :func:`qmean`: a mean that is not unique, an empty batch, bad weights.
    TypeError
        For weights that are not real numbers.

    Notes
    -----
    Dask batches and weights are averaged lazily, as by :func:`qmean`.

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> T = pk.transl([[0, 0, 0], [2, 0, 0]]) @ pk.trotx([0.1, 0.3])
    >>> bool(np.allclose(pk.trmean(T), pk.transl(1, 0, 0) @ pk.trotx(0.2), atol=1e-15))
    True
    """
    if (type(T) is not np.ndarray or weights is not None) and (xp := other(T, weights)) is not None:
        if xp is LAZY:
            return lazy(trmean, T, weights, axis)
        return _x_trmean(xp, T, weights, axis)
    R = as_rotation_part(T, "T")
    axes = batch_axes(axis, R.ndim - 2)
    check_nonempty(R.shape[:-2], axes, "T", "pose")
    w = _weights(weights, R.shape[:-2], axes, R.dtype)
    a = as_real(T, "T")
    check_poses(a, "T")
    Rm = q2r(qmean(r2q(R, check=False), w, axis))
    if a.shape[-1] == 3:
        return Rm
    t = a[..., :3, 3]
    big = float(np.abs(t).max()) if t.size else 0.0
    # huge translations (a sum could overflow): average 2^-e t, scaled exactly
    e = math.frexp(big)[1] if big > math.sqrt(float(np.finfo(t.dtype).max)) else 0
    t = (w[..., None] * np.ldexp(t, -e)).sum(axis=axes) / w.sum(axis=axes)[..., None]
    return _pose(Rm, np.ldexp(t, e) if e else t)


# -- the two stages of a mean over a dask batch (see posekit.core._dask.mean) ----------
#
# Each block of the batch gives its partial sums, packed along a last axis (reduced axes
# kept with length 1): the exponent e and presence of its largest weight (its weights
# are scaled by 2^-e, as _weights does), the 16 entries of Σ w q qᵀ and, for transforms,
# the exponent f of its largest translation (scaled by 2^-f when a sum could overflow),
# Σ w t and Σ w. The finish brings the blocks to their common exponents (powers of two:
# exact) and sums them, then solves the 4x4 eigenproblems.


def parts_length(n: int) -> int:
    """The length of :func:`mean_parts`' packing for poses of ``n`` x ``n`` matrices (0 for
    quaternions): the weights' exponent, whether any weight is positive, the 16 sums of
    Markley's matrix; for transforms also the translations' exponent, ``Σ w t``, ``Σ w``."""
    return 2 + 16 + (5 if n == 4 else 0)


def mean_parts(name: str, x: FloatArray, w: FloatArray | None, axes: tuple[int, ...]) -> Any:
    """The packed partial sums of one block ``x`` of poses (``q`` or ``T``), with its
    block of weights ``w`` (None for equal weights), over the batch ``axes``."""
    if name == "qmean":
        u, t = qunit(as_shaped(x, "q", (4,))), None
    else:
        a = as_real(x, "T")
        R = as_rotation_part(a, "T")
        check_poses(a, "T")
        u, t = r2q(R, check=False), (a[..., :3, 3] if a.shape[-1] == 4 else None)
    batch, dtype = u.shape[:-1], u.dtype
    if w is None:
        top = np.ones(tuple(1 if k in axes else n for k, n in enumerate(batch)))
        ws = np.ones(batch, dtype=dtype)
    else:
        w = as_real(w, "weights")
        raise_where(w < 0.0, "weights: expected non-negative weights, got a negative one")
        top = np.max(w, axis=axes, keepdims=True, initial=0.0)
    e = np.frexp(top)[1]
    ws = ws if w is None else np.ldexp(w, -e).astype(dtype, copy=False)
    M = np.einsum("...,...i,...j->...ij", ws, u, u).sum(axis=axes, keepdims=True)
    parts = [e.astype(dtype)[..., None], (top > 0.0).astype(dtype)[..., None]]
    parts.append(M.reshape((*M.shape[:-2], 16)))
    if t is not None:
        big = np.max(np.abs(t), axis=(*axes, -1), keepdims=True, initial=0.0)
        f = np.where(big > math.sqrt(float(np.finfo(dtype).max)), np.frexp(big)[1], 0)
        parts.append(f.astype(dtype))
        parts.append((ws[..., None] * np.ldexp(t, -f)).sum(axis=axes, keepdims=True))
        parts.append(ws.sum(axis=axes, keepdims=True)[..., None])
    return np.concatenate(parts, axis=-1)


def mean_finish(name: str, P: FloatArray, axes: tuple[int, ...], n: int) -> FloatArray:
    """The means from the packed partial sums ``P`` of all the blocks along ``axes``
    (:func:`mean_parts`): quaternions (``n`` = 0), rotations (3) or transforms (4)."""
    has = P[..., 1] > 0.0
    raise_where(~np.any(has, axis=axes), "weights: expected weights that are not all zero")
    e = np.where(has, P[..., 0], -np.inf)
    e = e - np.max(e, axis=axes, keepdims=True)
    scale = np.where(has, np.ldexp(np.ones_like(P[..., 0]), np.where(has, e, 0).astype(int)), 0.0)

    def total(k: slice) -> FloatArray:
        return (scale[..., None] * P[..., k]).sum(axis=axes)

    M = total(slice(2, 18))
    m = _markley(M.reshape((*M.shape[:-1], 4, 4)))
    if n == 0:
        return m
    Rm = q2r(m)
    if n == 3:
        return Rm
    f = P[..., 18:19].astype(int)
    top = np.max(f, axis=axes, keepdims=True)
    s = (np.ldexp(scale[..., None] * P[..., 19:22], f - top)).sum(axis=axes)
    t = np.ldexp(s / total(slice(22, 23)), np.squeeze(top, axis=axes))
    return _pose(Rm, t)


def _x_angdist(xp: Any, A: object, B: object, unit: str = "rad") -> Any:
    f = unit_factor(unit)
    a, ops, _ = generic_rotation_in(xp, A, "A", True, None)
    b, o2, _ = generic_rotation_in(xp, B, "B", True, None)
    ops.merge(o2)
    # the entries of Aᵀ B, then the angle of its quaternion (exact near 0 and near π)
    rel = [sum(a[3 * k + i] * b[3 * k + j] for k in range(3)) for i in range(3) for j in range(3)]
    w, x, y, z = generic_shepperd(rel, ops)
    n2 = x * x + y * y + z * z
    pos = n2 > 0.0
    n = ops.where(pos, ops.sqrt(ops.where(pos, n2, 1.0)), 0.0)
    return ops.out(2.0 * ops.atan2(n, w) / f, 0)


def _x_angdiff(xp: Any, a: object, b: object = 0.0, unit: str = "rad") -> Any:
    half = math.pi if unit == "rad" else math.pi / unit_factor(unit)
    arrays = [x for x in (a, b) if not isinstance(x, (int, float))]
    ops = generic_in(arrays[0], xp, "a" if arrays[0] is a else "b", ())[1]
    ta = ops.const(float(a)) if isinstance(a, (int, float)) else generic_in(a, xp, "a", ())[0]
    tb = ops.const(float(b)) if isinstance(b, (int, float)) else generic_in(b, xp, "b", ())[0]
    period = 2.0 * half
    d = xp.remainder(ta, period) - xp.remainder(tb, period)  # exact reductions
    d = ops.where(d <= -half, d + period, d)
    return ops.out(ops.where(d > half, d - period, d), 0)


def angdist(A: object, B: object, unit: str = "rad") -> Any:
    """Geodesic distance between rotations: the angle of ``Aᵀ B``, in ``[0, π]``.

    Parameters
    ----------
    A, B : array_like, shape (..., 3, 3) or (..., 4, 4)
        Rotations, or transforms whose rotation parts are compared; batches broadcast.
    unit : {"rad", "deg"}

    Returns
    -------
    float or ndarray, shape (...)

    Examples
    --------
    >>> import posekit as pk
    >>> round(float(pk.angdist(pk.rotx(0.1), pk.rotx(0.4))), 15)
    0.3
    """
    if (type(A) is not np.ndarray or type(B) is not np.ndarray) and (
        xp := other(A, B, unit)
    ) is not None:
        if xp is LAZY:
            return lazy(angdist, A, B, unit)
        return _x_angdist(xp, A, B, unit)
    ra, rb = as_rotation_part(A, "A"), as_rotation_part(B, "B")
    check_rotations(ra, "A")
    check_rotations(rb, "B")
    try:
        rel = np.matmul(np.swapaxes(ra, -1, -2), rb)
    except ValueError:
        raise ValueError(
            f"A and B: batch shapes {ra.shape[:-2]} and {rb.shape[:-2]} do not broadcast"
        ) from None
    return tr2angvec(rel, unit=unit, check=False)[0]


def angdiff(a: object, b: object = 0.0, unit: str = "rad") -> Any:
    """Angle difference ``a - b`` wrapped into ``(-π, π]`` (or ``(-180, 180]`` degrees).

    Parameters
    ----------
    a, b : float or array_like
        Angles; the shapes broadcast.
    unit : {"rad", "deg"}

    Returns
    -------
    float or ndarray
        float32 for float32 input. Each angle is reduced modulo the period (2π as a float,
        or 360) exactly before the difference, so huge angles (1e308) give their exact
        wrapped difference instead of an overflow; ``a - b`` itself, when already in range,
        is returned to rounding.

    Examples
    --------
    >>> import posekit as pk
    >>> float(pk.angdiff(350, 10, unit="deg"))
    -20.0
    """
    half = math.pi
    if type(unit) is not str or unit != "rad":
        unit_factor(unit)  # raises for anything but "deg"
        half = 180.0
    fa, fb = fast_float(a), fast_float(b)
    if fa is not None and fb is not None and math.isfinite(fa) and math.isfinite(fb):
        return np.float64(_wrapped_difference(fa, fb, half, ScalarOps))
    if (xp := other(a, b)) is not None:
        if xp is LAZY:
            return lazy(angdiff, a, b, unit)
        return _x_angdiff(xp, a, b, unit)
    ta, tb = as_real(a, "a"), as_real(b, "b")
    # Python numbers do not promote a float32 array (NumPy's rule for scalars)
    weak: list[Any] = [x if type(x) in (float, int) else y for x, y in ((a, ta), (b, tb))]
    dtype = np.result_type(*weak)
    d = _wrapped_difference(
        ta.astype(dtype, copy=False), tb.astype(dtype, copy=False), half, ArrayOps
    )
    return d if d.ndim else d[()]


def _wrapped_difference(a: Any, b: Any, half: float, xp: Ops) -> Any:
    """``a - b`` wrapped into ``(-half, half]``, each angle first reduced exactly (fmod
    is exact) so that the difference never overflows."""
    period = 2.0 * half
    d = xp.fmod(a, period) - xp.fmod(b, period)
    d = d - period * xp.rint(d / period)
    d = xp.where(d <= -half, d + period, d)
    return xp.where(d > half, d - period, d)
