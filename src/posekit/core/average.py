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

from typing import Any

import numpy as np

from .._checks import FloatArray, as_real, as_rotation_part, as_shaped, raise_where, unit_factor
from .angvec import tr2angvec
from .quaternions import q2r, qunit, r2q
from .rotations import check_poses, check_rotations

__all__ = ["angdiff", "angdist", "qmean", "trmean"]


def _weights(weights: object, batch: tuple[int, ...], axes: tuple[int, ...]) -> FloatArray:
    if weights is None:
        return np.ones(batch)
    w = as_real(weights, "weights")
    try:
        w = np.broadcast_to(w, batch)
    except ValueError:
        raise ValueError(
            f"weights: expected a shape that broadcasts to the batch shape {batch}, got {w.shape}"
        ) from None
    raise_where(w < 0.0, "weights: expected non-negative weights, got a negative one")
    raise_where(w.sum(axis=axes) == 0.0, "weights: expected weights that are not all zero")
    return w


def _axes(axis: object, ndim: int) -> tuple[int, ...]:
    if axis is None:
        return tuple(range(ndim))
    if not isinstance(axis, (int, np.integer)) or isinstance(axis, bool):
        raise TypeError(f"axis: expected an int or None, got {axis!r}")
    if not -ndim <= axis < ndim:
        raise ValueError(f"axis: expected a batch axis in [{-ndim}, {ndim}), got {axis}")
    return (int(axis) % ndim,)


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
        rotations 180 degrees apart), or for bad weights.

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> q = pk.r2q(pk.rotz([-0.2, 0.2, 0.0]))
    >>> bool(np.allclose(pk.qmean(q), [1, 0, 0, 0], atol=1e-15))
    True
    """
    a = as_shaped(q, "q", (4,))
    axes = _axes(axis, a.ndim - 1)
    w = _weights(weights, a.shape[:-1], axes)
    u = qunit(a)
    M = np.einsum("...,...i,...j->...ij", w, u, u).sum(axis=axes)
    vals, vecs = np.linalg.eigh(M)
    raise_where(
        vals[..., 3] - vals[..., 2] <= 1e-12 * np.abs(vals[..., 3]),
        "q: the mean is not unique (the rotations are spread symmetrically, e.g. two "
        "rotations 180 degrees apart)",
    )
    m = vecs[..., :, 3]
    return m * np.where(m[..., :1] < 0.0, -1.0, 1.0)


def trmean(T: object, weights: object = None, axis: object = None) -> FloatArray:
    """Mean of rotations (chordal L2) or of poses (and translations averaged).

    ``R̄ = argmin Σ wᵢ |R - Rᵢ|²_F`` (through :func:`qmean`); for 4x4 transforms
    ``t̄ = Σ wᵢ tᵢ / Σ wᵢ``.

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

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> T = pk.transl([[0, 0, 0], [2, 0, 0]]) @ pk.trotx([0.1, 0.3])
    >>> bool(np.allclose(pk.trmean(T), pk.transl(1, 0, 0) @ pk.trotx(0.2), atol=1e-15))
    True
    """
    R = as_rotation_part(T, "T")
    axes = _axes(axis, R.ndim - 2)
    w = _weights(weights, R.shape[:-2], axes)
    a = as_real(T, "T")
    check_poses(a, "T")
    Rm = q2r(qmean(r2q(R, check=False), w, axis))
    if a.shape[-1] == 3:
        return Rm
    t = (w[..., None] * a[..., :3, 3]).sum(axis=axes) / w.sum(axis=axes)[..., None]
    out = np.zeros((*Rm.shape[:-2], 4, 4), dtype=Rm.dtype)
    out[..., :3, :3] = Rm
    out[..., :3, 3] = t
    out[..., 3, 3] = 1.0
    return out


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

    Examples
    --------
    >>> import posekit as pk
    >>> float(pk.angdiff(350, 10, unit="deg"))
    -20.0
    """
    half = np.pi / unit_factor(unit)
    d = as_real(a, "a") - as_real(b, "b")
    out = half - np.mod(half - d, 2.0 * half)
    out = np.where(out <= -half, out + 2.0 * half, out)  # mod may round up to 2 half
    return out if out.ndim else np.float64(out)
