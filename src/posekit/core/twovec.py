"""Two vectors: an orientation from an orientation vector o and an approach vector a.

Glossary
--------
approach a
    The z-axis of the frame: ``â = a / |a|``.
orientation o
    Any vector in the frame's y-z plane, not parallel to a; it need not be perpendicular.
construction
    ``n = (o × â) / |o × â|``, ``o' = â × n``, ``R = [n o' â]`` (columns): the frame's x-,
    y- and z-axes.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._checks import FloatArray, as_shaped, broadcast_shapes, raise_where
from .euler import matrix_out

__all__ = ["oa2r", "oa2tr"]

#: Below this sine of the angle between o and a the two are taken as parallel.
PARALLEL_TOL = 1e-10


def _cross(u: Any, v: Any) -> Any:
    return np.stack(
        (
            u[..., 1] * v[..., 2] - u[..., 2] * v[..., 1],
            u[..., 2] * v[..., 0] - u[..., 0] * v[..., 2],
            u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0],
        ),
        axis=-1,
    )


def _norm(u: Any) -> Any:
    return np.sqrt(np.einsum("...i,...i->...", u, u))


def _oa(o: object, a: object, hom: bool) -> FloatArray:
    ov = as_shaped(o, "o", (3,))
    av = as_shaped(a, "a", (3,))
    batch = broadcast_shapes(ov.shape[:-1], av.shape[:-1], ("o", "a"))
    no, na = _norm(ov), _norm(av)
    raise_where(no == 0.0, "o: expected a non-zero vector, got a zero vector")
    raise_where(na == 0.0, "a: expected a non-zero vector, got a zero vector")
    ah = av / na[..., None]
    n = _cross(ov, ah)
    nn = _norm(n)
    raise_where(
        nn <= PARALLEL_TOL * no,
        f"o and a: expected non-parallel vectors, got vectors parallel to within "
        f"{PARALLEL_TOL:g} rad",
    )
    n = n / nn[..., None]
    ah, n = np.broadcast_arrays(ah, n)
    op = _cross(ah, n)
    cols = (n, op, ah)
    e = tuple(cols[j][..., i] for i in range(3) for j in range(3))
    return matrix_out(e, batch, np.result_type(ov, av), hom)


def oa2r(o: object, a: object) -> FloatArray:
    """Rotation matrix from an orientation and an approach vector: ``R = [n o' â]``.

    ``â = a / |a|``, ``n = (o × â) / |o × â|``, ``o' = â × n``. The batch shapes of o and
    a broadcast.

    Parameters
    ----------
    o : array_like, shape (..., 3)
        Orientation vector (the frame's y direction, up to its component along a).
    a : array_like, shape (..., 3)
        Approach vector (the frame's z direction).

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        For a zero vector, or o and a parallel (sine of their angle below 1e-10).

    Examples
    --------
    >>> import posekit as pk
    >>> pk.oa2r([0, 1, 0], [0, 0, 1])
    array([[1., 0., 0.],
           [0., 1., 0.],
           [0., 0., 1.]])
    """
    return _oa(o, a, False)


def oa2tr(o: object, a: object) -> FloatArray:
    """Homogeneous transform ``[[oa2r(o, a), 0], [0, 1]]``.

    Parameters
    ----------
    o : array_like, shape (..., 3)
    a : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import posekit as pk
    >>> pk.oa2tr([0, 1, 0], [1, 0, 0])[:3, :3] + 0.0
    array([[ 0.,  0.,  1.],
           [ 0.,  1.,  0.],
           [-1.,  0.,  0.]])
    """
    return _oa(o, a, True)
