"""Quaternion and UnitQuaternion: batches of quaternions ``[s, x, y, z]``, scalar first.

Glossary
--------
Quaternion
    Any quaternion: ``+``, ``-``, the Hamilton product ``*`` and scaling by a number.
UnitQuaternion
    A rotation, ``|q| = 1`` by construction: ``UnitQuaternion(q)`` validates the norm
    (``Quaternion(q).unit()`` normalises), ``UnitQuaternion(R)`` converts rotation
    matrices. ``q1 * q2`` is the Hamilton product, ``q2r(q1 q2) = q2r(q1) q2r(q2)``, and
    ``q * v`` rotates vectors ``(..., 3)``. ``q`` and ``-q`` are the same rotation: ``==``
    and ``isclose`` say so, and ``canonical()`` picks ``s >= 0``.
a Quaternion
    ``UnitQuaternion`` subclasses :class:`~posekit.Quaternion` (in :mod:`posekit._quaternion`):
    ``q1 * q2``, ``-q``, ``conj``, ``inv`` stay unit quaternions; ``+``, ``-``, scaling
    and products with a plain Quaternion give a Quaternion.
scalar-last layout
    Only through ``to_xyzw()`` / ``from_xyzw()`` and the scipy converters.
"""

from __future__ import annotations

from typing import Any, overload

import numpy as np

from ._checks import FloatArray, as_shaped, check_flag, describe, unit_factor
from ._checks.poses import check_unit
from ._pose import Batched, made_like, scipy_rotation
from ._quaternion import Quaternion, foreign_unit, quaternion_data, real_number
from ._rotations import (
    POINTS,
    Rotations,
    interp_ends,
    operand_error,
    other_array,
    overflow_error,
    points_error,
)
from .core._ops import eager_other, foreign
from .core.average import qmean
from .core.interp import qslerp
from .core.quaternions import (
    q2r,
    q2tr,
    q2xyzw,
    qconj,
    qnorm,
    qqmul,
    qvmul,
    r2q,
    xyzw2q,
)
from .core.random import rand_q

__all__ = ["Quaternion", "UnitQuaternion"]


def angle_of(r: Any) -> Any:
    """``atan2(|v|, |s|)`` of quaternions of another library, with the norm taken from its
    square and a double where at ``v = 0`` (finite gradients at the identity)."""
    xp = foreign((r,))
    n2 = r[..., 1] * r[..., 1] + r[..., 2] * r[..., 2] + r[..., 3] * r[..., 3]
    zero = n2 == 0.0
    n = xp.where(zero, xp.zeros_like(n2), xp.sqrt(xp.where(zero, xp.ones_like(n2), n2)))
    return xp.atan2(n, xp.abs(r[..., 0]))


def _unit_data(x: object, v: object, check: bool, atol: float | None) -> FloatArray:
    """Unit quaternions from quaternions ``(..., 4)``, ``(s, v)``, rotations or objects."""
    if not check and type(x) is np.ndarray and x.dtype == np.float64 and x.shape[-1:] == (4,):
        return x.copy()
    if isinstance(x, UnitQuaternion):
        return x.A
    if isinstance(x, Rotations):
        raise TypeError(
            f"q: expected an array of shape (..., 4) or (..., 3, 3), got a {describe(x)}; "
            "convert with R.UnitQuaternion() or T.UnitQuaternion()"
        )
    data, unit = quaternion_data(x, v, check, atol)
    if check and not unit:
        if type(data) is not np.ndarray:
            return foreign_unit(data, atol)
        check_unit(data, qnorm(data), atol)
    return data


class UnitQuaternion(Quaternion, Rotations):
    """Rotations as unit quaternions ``[s, x, y, z]``: an immutable batch, shape ``(..., 4)``.

    A :class:`Quaternion` whose operations keep the unit norm: ``q1 * q2``, ``-q``,
    ``q.conj()``, ``q.inv()`` are UnitQuaternions; ``+``, ``-`` and scaling leave the
    sphere and give a plain Quaternion, as does a product with one.

    Parameters
    ----------
    q : array_like, shape (..., 4) or (..., 3, 3); or UnitQuaternion, Quaternion; optional
        Unit quaternions, scalar first, or rotation matrices to convert (:func:`~posekit.r2q`,
        ``s >= 0``), or a scipy Rotation, or with ``v`` the scalar parts; a list of
        UnitQuaternions is a batch; none gives the identity. SO3 and SE3 objects convert
        with ``R.UnitQuaternion()``.
    v : array_like, shape (..., 3), optional
        The vector parts, ``UnitQuaternion(s, v)`` as in the toolbox (validated, not
        normalised).
    check : bool
        Validate: ``| |q| - 1 | <= atol`` for quaternions (nothing is normalised silently;
        ``Quaternion(q).unit()`` does it on request), :func:`~posekit.isrot` for matrices.
        False skips this (and the finiteness check).
    atol : float, optional
        Tolerance of the check; default 2e-6 (float64) or 1e-4 (float32).

    Raises
    ------
    ValueError
        For a wrong shape, non-finite entries, a zero quaternion, a norm off 1 by more
        than ``atol``, or a matrix that is not a rotation.

    Examples
    --------
    >>> from posekit import SO3, UnitQuaternion
    >>> q = UnitQuaternion.Rz(90, unit="deg")
    >>> print(q)
    0.7071 << 0, 0, 0.7071 >>
    >>> (q * [1, 0, 0]).round(12) + 0.0
    array([0., 1., 0.])
    >>> q == UnitQuaternion(-q.vec), SO3(q).isclose(SO3.Rz(90, unit="deg"))
    (True, True)
    >>> type(q + q).__name__, type(q * q).__name__, round(float((2 * q).norm()), 12)
    ('Quaternion', 'UnitQuaternion', 2.0)
    """

    __slots__ = ()
    _double_cover = True
    _brackets = ("<<", ">>")
    _orient = "quat"

    def __init__(
        self,
        q: object = None,
        v: object = None,
        /,
        *,
        check: bool = True,
        atol: float | None = None,
    ) -> None:
        check = check_flag(check)
        data = self._unit.copy() if q is None and v is None else _unit_data(q, v, check, atol)
        self._hold(data)

    @classmethod
    def _from_rotation(cls, R: FloatArray) -> UnitQuaternion:
        return cls._wrap(r2q(R, check=False))

    def _rotation(self) -> FloatArray:
        return q2r(self._data)

    @classmethod
    def Rand(
        cls, shape: int | tuple[int, ...] = (), *, rng: object = None, like: object = None
    ) -> UnitQuaternion:
        """Uniformly distributed random rotations, ``s >= 0`` (:func:`~posekit.rand_q`).

        Parameters
        ----------
        shape : int or tuple of int
        rng : numpy.random.Generator, int or None
        like : array or pose object, optional
            Return the array in this array's library, dtype and device (drawn by NumPy
            from ``rng`` all the same); NumPy float64 by default.

        Returns
        -------
        UnitQuaternion, batch shape ``shape``

        Examples
        --------
        >>> from posekit import UnitQuaternion
        >>> UnitQuaternion.Rand((2, 3), rng=0).shape
        (2, 3)
        """
        return cls._wrap(made_like(rand_q(rng, shape), like))

    @classmethod
    def from_xyzw(
        cls, q: object, *, check: bool = True, atol: float | None = None
    ) -> UnitQuaternion:
        """From scalar-last unit quaternions ``[x, y, z, s]`` (scipy, ROS), validated.

        Parameters
        ----------
        q : array_like, shape (..., 4)
        check, atol
            As for the constructor.

        Returns
        -------
        UnitQuaternion

        Examples
        --------
        >>> from posekit import UnitQuaternion
        >>> UnitQuaternion.from_xyzw([0, 0, 0, 1]) == UnitQuaternion()
        True
        """
        if type(q) is not np.ndarray and eager_other(q) is not None:  # another library's
            return cls(xyzw2q(q), check=check, atol=atol)
        return cls(xyzw2q(as_shaped(q, "q", (4,), finite=check)), check=check, atol=atol)

    # -- the rotation ---------------------------------------------------------------------

    @property
    def R(self) -> FloatArray:
        """The rotation matrices, :func:`~posekit.q2r`, shape ``(..., 3, 3)``."""
        return q2r(self._data)

    def SO3(self) -> Any:
        """The rotations as an :class:`~posekit.SO3`, :func:`~posekit.q2r`.

        Returns
        -------
        SO3, same batch shape

        Examples
        --------
        >>> from posekit import SO3, UnitQuaternion
        >>> UnitQuaternion.Rx(0.3).SO3().isclose(SO3.Rx(0.3))
        True
        """
        from .so3 import SO3

        return SO3._wrap(q2r(self._data))

    def SE3(self) -> Any:
        """The rotations as pure-rotation :class:`~posekit.SE3` transforms, :func:`~posekit.q2tr`.

        Returns
        -------
        SE3, same batch shape

        Examples
        --------
        >>> from posekit import SE3, UnitQuaternion
        >>> UnitQuaternion.Rx(0.3).SE3().isclose(SE3.Rx(0.3))
        True
        """
        from .se3 import SE3

        return SE3._wrap(q2tr(self._data))

    def inv(self) -> UnitQuaternion:
        """The inverse rotations, the conjugates ``(s, -v)`` (:func:`~posekit.qconj`).

        Returns
        -------
        UnitQuaternion, same batch shape

        Examples
        --------
        >>> from posekit import UnitQuaternion
        >>> q = UnitQuaternion.Rx(0.3)
        >>> (q * q.inv()).isclose(UnitQuaternion())
        True
        """
        return UnitQuaternion._wrap(qconj(self._data))

    def conj(self) -> UnitQuaternion:
        """The conjugates ``(s, -v)``, the inverse rotations (:func:`~posekit.qconj`).

        Returns
        -------
        UnitQuaternion, same batch shape

        Examples
        --------
        >>> from posekit import UnitQuaternion
        >>> UnitQuaternion.Rx(0.3).conj() == UnitQuaternion.Rx(-0.3)
        True
        """
        return UnitQuaternion._wrap(qconj(self._data))

    def __neg__(self) -> UnitQuaternion:
        return UnitQuaternion._wrap(-self._data)

    @overload  # type: ignore[override]
    def __mul__(self, other: UnitQuaternion) -> UnitQuaternion: ...

    @overload
    def __mul__(self, other: Quaternion | float) -> Quaternion: ...

    @overload
    def __mul__(self, other: FloatArray | list[Any] | tuple[Any, ...]) -> FloatArray: ...

    def __mul__(self, other: Any) -> Any:
        """Hamilton product, scaling (a Quaternion), or rotate points ``(..., 3)``."""
        t = type(other)
        if t is UnitQuaternion or t is Quaternion:
            return t._wrap(self._combine(other, "*", qqmul))
        if isinstance(other, POINTS) or other_array(other):
            try:
                return qvmul(self._data, other)
            except ValueError as exc:
                raise points_error(exc, other, "v") from None
            except OverflowError:
                raise overflow_error("points") from None
        if isinstance(other, Batched) or not real_number(other):
            raise operand_error(self, "*", other)
        return self._scaled(other)

    def __matmul__(self, other: UnitQuaternion) -> UnitQuaternion:
        """Compose, the same as ``*`` between two unit quaternions."""
        if type(other) is UnitQuaternion:
            return UnitQuaternion._wrap(self._combine(other, "@", qqmul))
        raise operand_error(self, "@", other)

    def __rmatmul__(self, other: object) -> Any:
        raise operand_error(other, "@", self)

    def canonical(self) -> UnitQuaternion:
        """The same rotations with ``s >= 0`` (``-q`` where ``s < 0``; ``s = 0`` is kept).

        Returns
        -------
        UnitQuaternion, same batch shape

        Examples
        --------
        >>> from posekit import UnitQuaternion
        >>> UnitQuaternion([-1, 0, 0, 0]).canonical().vec
        array([ 1., -0., -0., -0.])
        """
        a = self._data
        if type(a) is not np.ndarray:
            return UnitQuaternion._wrap(foreign((a,)).where(a[..., :1] < 0.0, -a, a))
        return UnitQuaternion._wrap(np.where(a[..., :1] < 0.0, -a, a))

    def dot(self, other: UnitQuaternion) -> Any:
        """Inner products ``s1 s2 + v1·v2``, the scalar part of ``q1* q2``.

        Parameters
        ----------
        other : UnitQuaternion
            Batch shapes broadcast.

        Returns
        -------
        float or ndarray, shape (...)

        Examples
        --------
        >>> from posekit import UnitQuaternion
        >>> q = UnitQuaternion.Rx(0.3)
        >>> round(float(q.dot(q)), 15), round(float(q.dot(UnitQuaternion(-q.vec))), 15)
        (1.0, -1.0)
        """
        a, b = self._pair(other, "dot")
        return qqmul(qconj(a), b)[..., 0]

    def angle(self, other: UnitQuaternion, unit: str = "rad") -> Any:
        """The angle of the rotation between them, ``2 atan2(|v|, |s|)`` of ``q1* q2``.

        In ``[0, π]``, computed from the quaternions (no matrices): exact to rounding near 0
        and near π, blind to the sign of either quaternion.

        Parameters
        ----------
        other : UnitQuaternion
            Batch shapes broadcast.
        unit : {"rad", "deg"}

        Returns
        -------
        float or ndarray, shape (...)

        Examples
        --------
        >>> from posekit import UnitQuaternion
        >>> round(float(UnitQuaternion.Rx(0.1).angle(UnitQuaternion.Rx(0.4))), 15)
        0.3
        """
        f = unit_factor(unit)
        a, b = self._pair(other, "angle")
        r = qqmul(qconj(a), b)
        if type(r) is not np.ndarray:
            theta = 2.0 * angle_of(r)
            return theta / f if f != 1.0 else theta
        n = np.hypot(np.hypot(r[..., 1], r[..., 2]), r[..., 3])
        theta = 2.0 * np.arctan2(n, np.abs(r[..., 0]))
        return theta / f if f != 1.0 else theta

    def interp(
        self, other: object = None, s: object = None, *, n: int | None = None
    ) -> UnitQuaternion:
        """Spherical linear interpolation, the shorter way round (:func:`~posekit.qslerp`).

        ``q(s) = (sin((1 - s) Ω) q0 + sin(s Ω) q1) / sin Ω``; ``interp(s)`` with one
        argument goes from the identity to ``self``. ``s`` broadcasts against the batch
        shape, as for :meth:`SO3.interp <posekit.SO3.interp>`. The ends are ``self`` and
        ``other`` (or ``-other``) to within the 1 ulp of qslerp's normalisation. The
        toolbox's number of steps is ``n=`` (``s = linspace(0, 1, n)``); an integer
        ``s > 1`` is an error; a float ``s`` outside [0, 1] extrapolates.

        Parameters
        ----------
        other : UnitQuaternion
            The end; batch shapes broadcast.
        s : float or array_like, shape (...)
        n : int, optional
            Instead of ``s``: the number of rotations, ends included.

        Returns
        -------
        UnitQuaternion, batch shape broadcast(s, self, other)

        Raises
        ------
        TypeError
            For ``other`` of another class, a quaternion alone without ``s`` or ``n``, or
            both.
        ValueError
            For batch shapes that do not broadcast, non-finite ``s``, an integer ``s > 1``
            or an ``n`` that is not positive.

        Examples
        --------
        >>> from posekit import UnitQuaternion
        >>> UnitQuaternion().interp(UnitQuaternion.Rz(1.0), 0.25).isclose(UnitQuaternion.Rz(0.25))
        True
        """
        a, b, t = interp_ends(self, other, s, n)
        return UnitQuaternion._wrap(qslerp(a, b, t))

    def mean(self, weights: object = None, axis: int | None = None) -> UnitQuaternion:
        """The chordal L2 mean over the batch, blind to signs, ``s >= 0`` (:func:`~posekit.qmean`).

        Parameters
        ----------
        weights : array_like, optional
            Non-negative, broadcastable to the batch shape.
        axis : int, optional
            The batch axis to average over; None averages over all of them.

        Returns
        -------
        UnitQuaternion, batch shape () or the batch shape without ``axis``

        Raises
        ------
        ValueError
            For bad weights or axis, or a mean that is not unique (see :func:`~posekit.qmean`).
        TypeError
            For an axis that is not an int.

        Examples
        --------
        >>> from posekit import UnitQuaternion
        >>> UnitQuaternion.Rx([0.1, 0.3, 0.5]).mean().isclose(UnitQuaternion.Rx(0.3))
        True
        """
        return UnitQuaternion._wrap(qmean(self._data, weights, axis))

    # -- interop and plots ----------------------------------------------------------------

    def to_scipy(self) -> Any:
        """A ``scipy.spatial.transform.Rotation`` (scalar last inside scipy; imports scipy).

        Returns
        -------
        scipy.spatial.transform.Rotation

        Examples
        --------
        >>> from posekit import UnitQuaternion
        >>> UnitQuaternion.Rx([0.1, 0.2]).to_scipy().as_euler("xyz")[:, 0]
        array([0.1, 0.2])
        """
        Rotation = scipy_rotation()
        return Rotation.from_quat(q2xyzw(self._data))

    @classmethod
    def from_scipy(cls, rotation: Any) -> UnitQuaternion:
        """From a ``scipy.spatial.transform.Rotation`` (imports scipy).

        Parameters
        ----------
        rotation : scipy.spatial.transform.Rotation

        Returns
        -------
        UnitQuaternion, the rotation's batch shape

        Raises
        ------
        TypeError
            If ``rotation`` is not a scipy Rotation.

        Examples
        --------
        >>> from scipy.spatial.transform import Rotation
        >>> from posekit import UnitQuaternion
        >>> UnitQuaternion.from_scipy(Rotation.from_euler("z", 0.3)).isclose(UnitQuaternion.Rz(0.3))
        True
        """
        Rotation = scipy_rotation()
        if not isinstance(rotation, Rotation):
            raise TypeError(
                f"rotation: expected a scipy.spatial.transform.Rotation, got {describe(rotation)}"
            )
        return cls._wrap(xyzw2q(np.asarray(rotation.as_quat(), dtype=np.float64)))
