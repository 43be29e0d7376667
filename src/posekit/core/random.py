"""Uniformly distributed random rotations, quaternions and poses.

Glossary
--------
uniform
    Distributed by the Haar measure of SO(3): the rotation angle θ has density
    ``(1 - cos θ) / π`` on ``[0, π]`` and the axis is uniform on the sphere. A unit
    quaternion with four independent standard normal components, normalised, is uniform on
    the 3-sphere and so gives uniform rotations.
rng
    A ``numpy.random.Generator``, an integer seed, or None for fresh entropy.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._checks import FloatArray, as_real
from .quaternions import q2r
from .transforms import rt2tr

__all__ = ["rand_q", "rand_r", "rand_tr"]


def generator(rng: object) -> np.random.Generator:
    """A ``numpy.random.Generator`` from a Generator, an integer seed or None."""
    if isinstance(rng, np.random.Generator):
        return rng
    if rng is None:
        return np.random.default_rng()
    if isinstance(rng, (int, np.integer)) and not isinstance(rng, bool):
        if rng < 0:
            raise ValueError(f"rng: expected a non-negative integer seed, got {rng}")
        return np.random.default_rng(rng)
    raise TypeError(
        f"rng: expected a numpy.random.Generator, an integer seed or None, got {type(rng).__name__}"
    )


def batch_shape(shape: object) -> tuple[int, ...]:
    """A batch shape from an int or a tuple of non-negative ints."""
    dims: Any = (shape,) if isinstance(shape, (int, np.integer)) else shape
    try:
        ok = all(isinstance(d, (int, np.integer)) and not isinstance(d, bool) for d in dims)
    except TypeError:
        ok = False
    if not ok:
        raise TypeError(f"shape: expected an int or a tuple of ints, got {shape!r}")
    out = tuple(int(d) for d in dims)
    if any(d < 0 for d in out):
        raise ValueError(f"shape: expected non-negative ints, got {shape!r}")
    limit = np.iinfo(np.intp).max
    if any(d > limit for d in out) or math.prod(out) > limit:
        raise ValueError(f"shape: expected at most {limit} poses in all, got {shape!r}")
    return out


def rand_q(rng: object = None, shape: object = ()) -> FloatArray:
    """Uniformly distributed unit quaternions ``[s, x, y, z]`` with ``s >= 0``.

    Parameters
    ----------
    rng : numpy.random.Generator, int or None
    shape : int or tuple of int
        Batch shape.

    Returns
    -------
    ndarray, shape ``(*shape, 4)``

    Examples
    --------
    >>> import numpy as np, posekit as pk
    >>> q = pk.rand_q(np.random.default_rng(0), (1000,))
    >>> q.shape, bool(np.allclose(np.linalg.norm(q, axis=-1), 1.0, atol=1e-15))
    ((1000, 4), True)
    """
    g = generator(rng)
    q = g.standard_normal((*batch_shape(shape), 4))
    n = np.sqrt(np.einsum("...i,...i->...", q, q))
    while np.any(n < 1e-100):  # probability zero in practice; redraw rather than divide
        bad = n < 1e-100
        q[bad] = g.standard_normal((int(bad.sum()), 4))
        n = np.sqrt(np.einsum("...i,...i->...", q, q))
    q *= (np.where(q[..., 0] < 0.0, -1.0, 1.0) / n)[..., None]
    return q


def rand_r(rng: object = None, shape: object = ()) -> FloatArray:
    """Uniformly distributed rotation matrices, ``q2r(rand_q(rng, shape))``.

    Parameters
    ----------
    rng : numpy.random.Generator, int or None
    shape : int or tuple of int

    Returns
    -------
    ndarray, shape ``(*shape, 3, 3)``

    Examples
    --------
    >>> import posekit as pk
    >>> bool(pk.isrot(pk.rand_r(1, (5,))).all())
    True
    """
    return q2r(rand_q(rng, shape))


def rand_tr(rng: object = None, shape: object = (), trange: Any = (-1.0, 1.0)) -> FloatArray:
    """Random rigid transforms: uniform rotation, translation uniform in a box.

    ``T = [[R, t], [0, 1]]`` with R uniform on SO(3) and each component of t uniform in
    ``[trange[0], trange[1])``.

    Parameters
    ----------
    rng : numpy.random.Generator, int or None
    shape : int or tuple of int
    trange : (float, float)
        Bounds of each translation component: any finite pair with low <= high, however
        far apart (``(-1e308, 1e308)`` included).

    Returns
    -------
    ndarray, shape ``(*shape, 4, 4)``

    Raises
    ------
    ValueError
        For a ``trange`` that is not a finite (low, high) pair with low <= high, or a
        negative integer seed ``rng``.
    TypeError
        For an ``rng`` that is not a Generator, an integer or None.

    Examples
    --------
    >>> import posekit as pk
    >>> T = pk.rand_tr(2, (3,), trange=(0, 5))
    >>> T.shape, bool(((T[:, :3, 3] >= 0) & (T[:, :3, 3] < 5)).all())
    ((3, 4, 4), True)
    """
    g = generator(rng)
    lo_hi = as_real(trange, "trange")
    if lo_hi.shape != (2,) or not lo_hi[0] <= lo_hi[1]:
        raise ValueError(f"trange: expected (low, high) with low <= high, got {trange!r}")
    dims = batch_shape(shape)
    R = rand_r(g, dims)
    lo, hi = float(lo_hi[0]), float(lo_hi[1])
    if math.isfinite(hi - lo):
        t = g.uniform(lo, hi, (*dims, 3))
    else:  # the width overflows (trange near ±1.8e308): draw in the halved box, exactly x2
        t = 2.0 * g.uniform(0.5 * lo, 0.5 * hi, (*dims, 3))
    return rt2tr(R, t)
