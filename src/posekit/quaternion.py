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
mixing
    ``UnitQuaternion * Quaternion`` and ``Quaternion * UnitQuaternion`` give a Quaternion.
scalar-last layout
    Only through ``to_xyzw()`` / ``from_xyzw()`` and the scipy converters.
"""

from __future__ import annotations

from typing import Any, ClassVar, overload

import numpy as np

from ._checks import FloatArray, _shape_str, as_real, as_shaped, describe, finite_scalar
from ._pose import (
    Batched,
    first_bad,
    owned_copy,
    scipy_rotation,
)
from ._rotations import (
    NUMBERS,
    POINTS,
    Rotations,
    interp_ends,
    operand_error,
)
from .core.average import angdist, qmean
from .core.interp import qslerp
from .core.quaternions import q2r, q2xyzw, qconj, qinv, qnorm, qqmul, qunit, qvmul, r2q, xyzw2q
from .core.random import rand_q
from .core.rotations import default_atol

__all__ = ["Quaternion", "UnitQuaternion"]


def _real_number(k: object) -> bool:
    return isinstance(k, NUMBERS) and not isinstance(
        k, (bool, complex, np.bool_, np.complexfloating)
    )


class _QuaternionBase(Batched):
    """The storage, parts and text shared by both quaternion classes (no operations)."""

    __slots__ = ()
    _trail = (4,)
    _unit = np.array([1.0, 0.0, 0.0, 0.0])
    _brackets: ClassVar[tuple[str, str]] = ("<", ">")

    @property
    def s(self) -> Any:
        """The scalar part, shape ``(...)`` (a scalar for one quaternion)."""
        return self._data[..., 0][()]

    @property
    def v(self) -> FloatArray:
        """The vector part ``(x, y, z)``, shape ``(..., 3)``."""
        return self._data[..., 1:]

    @property
    def vec(self) -> FloatArray:
        """The quaternions as ``[s, x, y, z]``, shape ``(..., 4)`` (read-only)."""
        return self._data

    def to_xyzw(self) -> FloatArray:
        """The quaternions scalar last, ``[x, y, z, s]`` (scipy, ROS), :func:`~posekit.q2xyzw`.

        Returns
        -------
        ndarray, shape (..., 4)

        Examples
        --------
        >>> from posekit import Quaternion
        >>> Quaternion([1, 2, 3, 4]).to_xyzw()
        array([2., 3., 4., 1.])
        """
        return q2xyzw(self._data)

    def _line(self, q: list[float]) -> str:
        left, right = self._brackets
        s, x, y, z = (f"{c + 0.0:.4g}" for c in q)
        return f"{s} {left} {x}, {y}, {z} {right}"

    def _str_single(self) -> str:
        return self._line(self._data.tolist())

    def _str_lines(self, flat: FloatArray) -> list[str]:
        return [self._line(q) for q in flat.tolist()]

    def _combine(self, other: _QuaternionBase, op: str, f: Any) -> FloatArray:
        try:
            out: FloatArray = f(self._data, other._data)
        except ValueError:
            raise ValueError(
                f"{describe(self)} {op} {describe(other)}: batch shapes "
                f"{_shape_str(self.shape)} and {_shape_str(other.shape)} do not broadcast"
            ) from None
        return out


class Quaternion(_QuaternionBase):
    """Quaternions ``[s, x, y, z]``: an immutable batch, shape ``(..., 4)``.

    Parameters
    ----------
    q : array_like, shape (..., 4), or Quaternion or UnitQuaternion, optional
        Scalar first; none gives the identity ``[1, 0, 0, 0]``.

    Raises
    ------
    ValueError
        For a wrong shape or non-finite entries.

    Examples
    --------
    >>> from posekit import Quaternion
    >>> i, j = Quaternion([0, 1, 0, 0]), Quaternion([0, 0, 1, 0])
    >>> print(i * j, i * i, 2 * i + j, sep="\\n")
    0 < 0, 0, 1 >
    -1 < 0, 0, 0 >
    0 < 2, 1, 0 >
    """

    __slots__ = ()

    def __init__(self, q: object = None, /) -> None:
        if q is None:
            data = self._unit.copy()
        elif isinstance(q, _QuaternionBase):
            data = q.A
        elif isinstance(q, Batched):
            raise TypeError(f"q: expected an array of shape (..., 4), got a {describe(q)}")
        else:
            data = owned_copy(as_shaped(q, "q", (4,)), q)
        data.setflags(write=False)
        self._data = data

    @classmethod
    def from_xyzw(cls, q: object) -> Quaternion:
        """From scalar-last quaternions ``[x, y, z, s]``, :func:`~posekit.xyzw2q`.

        Parameters
        ----------
        q : array_like, shape (..., 4)

        Returns
        -------
        Quaternion

        Examples
        --------
        >>> from posekit import Quaternion
        >>> Quaternion.from_xyzw([2, 3, 4, 1]).vec
        array([1., 2., 3., 4.])
        """
        return cls._wrap(xyzw2q(q))

    def __add__(self, other: object) -> Quaternion:
        if type(other) is not Quaternion:
            return NotImplemented
        return Quaternion._wrap(self._combine(other, "+", np.add))

    def __sub__(self, other: object) -> Quaternion:
        if type(other) is not Quaternion:
            return NotImplemented
        return Quaternion._wrap(self._combine(other, "-", np.subtract))

    def __neg__(self) -> Quaternion:
        return Quaternion._wrap(-self._data)

    def __mul__(self, other: object) -> Quaternion:
        """Hamilton product with a (unit) quaternion, or scaling by a real number."""
        if isinstance(other, _QuaternionBase):
            return Quaternion._wrap(self._combine(other, "*", qqmul))
        if _real_number(other):
            return Quaternion._wrap(self._data * finite_scalar(other, "scale"))  # type: ignore[arg-type]
        raise TypeError(
            f"Quaternion * {describe(other)}: expected a Quaternion, a UnitQuaternion or a "
            "real number"
        )

    def __rmul__(self, other: object) -> Quaternion:
        if _real_number(other):
            return self.__mul__(other)
        raise TypeError(f"{describe(other)} * Quaternion: expected a real number")

    def conj(self) -> Quaternion:
        """The conjugates ``q* = (s, -v)``, :func:`~posekit.qconj`.

        Returns
        -------
        Quaternion, same batch shape

        Examples
        --------
        >>> from posekit import Quaternion
        >>> Quaternion([1, 2, 3, 4]).conj().vec
        array([ 1., -2., -3., -4.])
        """
        return Quaternion._wrap(qconj(self._data))

    def inv(self) -> Quaternion:
        """The inverses ``q⁻¹ = q* / |q|²``, :func:`~posekit.qinv`.

        Returns
        -------
        Quaternion, same batch shape

        Raises
        ------
        ValueError
            For a zero quaternion.

        Examples
        --------
        >>> from posekit import Quaternion
        >>> q = Quaternion([1, 2, 3, 4])
        >>> (q * q.inv()).isclose(Quaternion())
        True
        """
        return Quaternion._wrap(qinv(self._data))

    def norm(self) -> Any:
        """The norms ``|q|``, :func:`~posekit.qnorm`.

        Returns
        -------
        float or ndarray, shape (...)

        Examples
        --------
        >>> from posekit import Quaternion
        >>> float(Quaternion([1, 1, 1, 1]).norm())
        2.0
        """
        return qnorm(self._data)

    def unit(self) -> UnitQuaternion:
        """The unit quaternions ``q / |q|``, :func:`~posekit.qunit`.

        Returns
        -------
        UnitQuaternion, same batch shape

        Raises
        ------
        ValueError
            For a zero quaternion.

        Examples
        --------
        >>> from posekit import Quaternion
        >>> Quaternion([0, 0, 0, 2]).unit()
        UnitQuaternion(array([0.0, 0.0, 0.0, 1.0]))
        """
        return UnitQuaternion._wrap(qunit(self._data))


def _unit_data(x: object, check: bool, atol: float | None) -> FloatArray:
    """Unit quaternions from quaternions ``(..., 4)`` or rotation matrices ``(..., 3, 3)``."""
    if not check and type(x) is np.ndarray and x.dtype == np.float64 and x.shape[-1:] == (4,):
        return x.copy()
    if isinstance(x, UnitQuaternion):
        return x.A
    if isinstance(x, Batched):
        raise TypeError(
            f"q: expected an array of shape (..., 4) or (..., 3, 3), got a {describe(x)}; "
            "convert with R.UnitQuaternion(), T.UnitQuaternion() or q.unit()"
        )
    a = as_real(x, "q", finite=check)
    if a.ndim >= 2 and a.shape[-2:] == (3, 3):
        return r2q(a, check=check, atol=atol)
    if a.ndim < 1 or a.shape[-1] != 4:
        raise ValueError(
            "q: expected shape (..., 4) (quaternions) or (..., 3, 3) (rotation matrices), "
            f"got shape {_shape_str(a.shape)}"
        )
    if check:
        _check_unit(a, atol)
    return owned_copy(a, x)


def _check_unit(q: FloatArray, atol: float | None) -> None:
    """Raise ``ValueError``, saying by how much, unless every ``| |q| - 1 | <= atol``."""
    tol = default_atol(q, atol)
    n = np.asarray(qnorm(q))
    if np.any(n == 0.0):
        raise ValueError(f"q: expected a unit quaternion, got a zero one{first_bad(n == 0.0)[1]}")
    bad = np.abs(n - 1.0) > tol
    if np.any(bad):
        i, where = first_bad(bad)
        raise ValueError(
            f"q: expected a unit quaternion (| |q| - 1 | <= {tol:g}), got |q| = "
            f"{float(n[i]):.6g}{where}; normalise explicitly with Quaternion(q).unit()"
        )


class UnitQuaternion(_QuaternionBase, Rotations):
    """Rotations as unit quaternions ``[s, x, y, z]``: an immutable batch, shape ``(..., 4)``.

    Parameters
    ----------
    q : array_like, shape (..., 4) or (..., 3, 3), or UnitQuaternion, optional
        Unit quaternions, scalar first, or rotation matrices to convert (:func:`~posekit.r2q`,
        ``s >= 0``); none gives the identity. SO3 and SE3 objects convert with
        ``R.UnitQuaternion()``, a Quaternion with ``q.unit()``.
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
    """

    __slots__ = ()
    _double_cover = True
    _brackets = ("<<", ">>")

    def __init__(
        self, q: object = None, /, *, check: bool = True, atol: float | None = None
    ) -> None:
        data = self._unit.copy() if q is None else _unit_data(q, check, atol)
        data.setflags(write=False)
        self._data = data

    @classmethod
    def _from_rotation(cls, R: FloatArray) -> UnitQuaternion:
        return cls._wrap(r2q(R, check=False))

    def _rotation(self) -> FloatArray:
        return q2r(self._data)

    @classmethod
    def Rand(cls, shape: int | tuple[int, ...] = (), *, rng: object = None) -> UnitQuaternion:
        """Uniformly distributed random rotations, ``s >= 0`` (:func:`~posekit.rand_q`).

        Parameters
        ----------
        shape : int or tuple of int
        rng : numpy.random.Generator, int or None

        Returns
        -------
        UnitQuaternion, batch shape ``shape``

        Examples
        --------
        >>> from posekit import UnitQuaternion
        >>> UnitQuaternion.Rand((2, 3), rng=0).shape
        (2, 3)
        """
        return cls._wrap(rand_q(rng, shape))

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
        return cls(xyzw2q(as_shaped(q, "q", (4,), finite=check)), check=check, atol=atol)

    # -- the rotation ---------------------------------------------------------------------

    @property
    def R(self) -> FloatArray:
        """The rotation matrices, :func:`~posekit.q2r`, shape ``(..., 3, 3)``."""
        return q2r(self._data)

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

    @overload
    def __mul__(self, other: UnitQuaternion) -> UnitQuaternion: ...

    @overload
    def __mul__(self, other: Quaternion) -> Quaternion: ...

    @overload
    def __mul__(self, other: FloatArray | list[Any] | tuple[Any, ...]) -> FloatArray: ...

    def __mul__(self, other: Any) -> Any:
        """Hamilton product, or rotate vectors ``(..., 3)`` (:func:`~posekit.qvmul`)."""
        t = type(other)
        if t is UnitQuaternion or t is Quaternion:
            return t._wrap(self._combine(other, "*", qqmul))
        if isinstance(other, POINTS):
            return qvmul(self._data, other)
        raise operand_error(self, "*", other)

    def __matmul__(self, other: UnitQuaternion) -> UnitQuaternion:
        """Compose, the same as ``*`` between two unit quaternions."""
        if type(other) is UnitQuaternion:
            return UnitQuaternion._wrap(self._combine(other, "@", qqmul))
        raise operand_error(self, "@", other)

    def __rmul__(self, other: object) -> Any:
        raise operand_error(other, "*", self)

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
        """The angle of the rotation between them, in ``[0, π]`` (:func:`~posekit.angdist`).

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
        a, b = self._pair(other, "angle")
        return angdist(q2r(a), q2r(b), unit)

    def interp(self, other: object, s: object = None) -> UnitQuaternion:
        """Spherical linear interpolation, the shorter way round (:func:`~posekit.qslerp`).

        ``q(s) = (sin((1 - s) Ω) q0 + sin(s Ω) q1) / sin Ω``; ``interp(s)`` with one
        argument goes from the identity to ``self``. ``s`` broadcasts against the batch
        shape, as for :meth:`SO3.interp <posekit.SO3.interp>`. The ends are ``self`` and
        ``other`` (or ``-other``) to within the 1 ulp of qslerp's normalisation.

        Parameters
        ----------
        other : UnitQuaternion
            The end; batch shapes broadcast.
        s : float or array_like, shape (...)

        Returns
        -------
        UnitQuaternion, batch shape broadcast(s, self, other)

        Raises
        ------
        TypeError
            For ``other`` of another class, or a quaternion alone without ``s``.
        ValueError
            For batch shapes that do not broadcast, or non-finite ``s``.

        Examples
        --------
        >>> from posekit import UnitQuaternion
        >>> UnitQuaternion().interp(UnitQuaternion.Rz(1.0), 0.25).isclose(UnitQuaternion.Rz(0.25))
        True
        """
        a, b, t = interp_ends(self, other, s)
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

    def plot(self, **kwargs: Any) -> Any:
        """Draw the rotated frames with :func:`posekit.plot.trplot` (needs matplotlib).

        Parameters
        ----------
        **kwargs
            Passed to :func:`~posekit.plot.trplot`.

        Returns
        -------
        posekit.plot.FrameArtists

        Examples
        --------
        >>> from matplotlib.figure import Figure
        >>> from posekit import UnitQuaternion
        >>> ax = Figure().add_subplot(projection="3d")
        >>> len(UnitQuaternion.Rz([0.0, 0.5]).plot(ax=ax, frame="B").frame_labels)
        2
        """
        from .plot import trplot

        return trplot(q2r(self._data), **kwargs)
