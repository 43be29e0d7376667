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

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from .._checks import FloatArray, as_shaped, broadcast_shapes, raise_where
from ._ops import F64, blockwise, cols, generic_in, single_vector, unit_rows, unit_single
from .euler import matrix_out

if TYPE_CHECKING:
    from ._generic import GenericOps

__all__ = ["oa2r", "oa2tr"]

#: Below this sine of the angle between o and a the two are taken as parallel.
PARALLEL_TOL = 1e-10


def _cross(u: Any, v: Any) -> tuple[Any, Any, Any]:
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


def _normal(ou: Any, ah: Any) -> tuple[Any, Any, Any]:
    """``o × â`` made orthogonal to ``â`` (rounding removed), not yet normalised."""
    n = _cross(ou, ah)
    d = n[0] * ah[0] + n[1] * ah[1] + n[2] * ah[2]  # rounding; removed for orthogonality
    return (n[0] - d * ah[0], n[1] - d * ah[1], n[2] - d * ah[2])


def _frame(ah: Any, n: Any, nn: Any) -> tuple[Any, ...]:
    """The entries of ``R = [n o' â]``, from ``n`` before its normalisation by ``nn``."""
    n = (n[0] / nn, n[1] / nn, n[2] / nn)
    op = _cross(ah, n)
    return (n[0], op[0], ah[0], n[1], op[1], ah[1], n[2], op[2], ah[2])


_PARALLEL = (
    f"o and a: expected non-parallel vectors, got vectors parallel to within {PARALLEL_TOL:g} rad"
)


def _oa(o: object, a: object, hom: bool) -> FloatArray:
    so, sa = single_vector(o, 3), single_vector(a, 3)
    if so is not None and sa is not None:
        uo, ua = unit_single(so), unit_single(sa)
        if uo is not None and ua is not None:
            n = _normal(uo, ua)
            nn = math.sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2])
            if nn <= PARALLEL_TOL:
                raise ValueError(_PARALLEL)
            return matrix_out(_frame(ua, n, nn), None, F64, hom)
    ov = as_shaped(o, "o", (3,))
    av = as_shaped(a, "a", (3,))
    batch = broadcast_shapes(ov.shape[:-1], av.shape[:-1], ("o", "a"))
    ou, ah = unit_rows(ov, "o"), unit_rows(av, "a")
    n = _normal(ou, ah)
    nn = np.sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2])
    raise_where(nn <= PARALLEL_TOL, _PARALLEL)
    return matrix_out(_frame(ah, n, nn), batch, np.result_type(ov, av), hom)


def _x_unit(ops: GenericOps, c: list[Any], name: str) -> list[Any]:
    n2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2]
    n = ops.sqrt(ops.refuse_zero(n2, f"{name}: expected a non-zero vector, got a zero vector"))
    return [e / n for e in c]


def _x_oa(xp: Any, o: object, a: object, hom: bool = False) -> Any:
    ov, ops = generic_in(o, xp, "o", (3,))
    av, o2 = generic_in(a, xp, "a", (3,))
    ops.merge(o2)
    ou, ah = _x_unit(ops, cols(ov, 3), "o"), _x_unit(ops, cols(av, 3), "a")
    n = _normal(ou, ah)
    n2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2]
    parallel = n2 <= PARALLEL_TOL * PARALLEL_TOL
    ops.refuse(parallel, _PARALLEL)
    nn = ops.sqrt(ops.where(parallel, 1.0, n2))
    return ops.matrix(_frame(ah, n, nn), hom)


def _x_oa2r(xp: Any, o: object, a: object) -> Any:
    return _x_oa(xp, o, a, False)


def _x_oa2tr(xp: Any, o: object, a: object) -> Any:
    return _x_oa(xp, o, a, True)


@blockwise((1, 1), generic=_x_oa2r)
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


@blockwise((1, 1), generic=_x_oa2tr)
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
