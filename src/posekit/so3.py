"""SO3: rotations in 3D, a batch of 3x3 rotation matrices behind the toolbox's object API.

Glossary
--------
SO3
    An immutable batch of rotation matrices, one array ``(..., 3, 3)``. ``SO3()`` is the
    identity, ``SO3(R)`` wraps (and by default validates) matrices, ``SO3(q)`` converts a
    :class:`~posekit.UnitQuaternion`, and the classmethods build rotations from angles.
composition
    ``R1 * R2`` (or ``R1 @ R2``) is the matrix product; batch shapes broadcast.
    ``R * points`` rotates points given as rows ``(..., 3)``.
conversions
    ``R.eul()``, ``R.rpy()``, ``R.euler(seq)``, ``R.angvec()``, ``R.UnitQuaternion()``;
    ``SE3(R, t)`` adds a translation.
"""

from __future__ import annotations

from typing import Any, TypeVar, overload

import numpy as np

from ._checks import FloatArray, _shape_str, as_shaped, describe
from ._pose import (
    POINTS,
    Batched,
    Rotations,
    check_rotations,
    operand_error,
    owned_copy,
    scipy_rotation,
)
from .core.quaternions import q2r, q2xyzw, r2q
from .core.random import rand_r
from .core.rotations import trnorm
from .core.transforms import homtrans
from .printing import trprint
from .quaternion import UnitQuaternion

__all__ = ["SO3"]

_M = TypeVar("_M", bound="MatrixPose")
_new = object.__new__
_F64 = np.dtype(np.float64)
_CONVERT = "SO3(q), SE3(R, t), SE3(q, t), T.SO3(), R.UnitQuaternion(), T.UnitQuaternion()"


def matrix_data(
    x: object,
    name: str,
    trail: tuple[int, int],
    check: bool,
    atol: float | None,
    validate: Any = check_rotations,
) -> FloatArray:
    """A private copy of matrices ``(..., *trail)``, validated if ``check``.

    Unchecked float64 arrays of the right shape take a fast path: one copy.
    """
    if not check and type(x) is np.ndarray and x.dtype is _F64 and x.shape[-2:] == trail:
        return x.copy()
    if isinstance(x, Batched):
        raise TypeError(
            f"{name}: expected an array of shape (..., {trail[0]}, {trail[1]}), got a "
            f"{describe(x)}; convert between classes with {_CONVERT}"
        )
    a = as_shaped(x, name, trail, finite=check)
    if check:
        validate(a, name, atol)
    return owned_copy(a, x)


class MatrixPose(Rotations):
    """What SO3 and SE3 share: the rotation part, composition, points, text and plots."""

    __slots__ = ()

    # -- the rotation part ----------------------------------------------------------------

    @property
    def R(self) -> FloatArray:
        """The rotation matrices, shape ``(..., 3, 3)`` (read-only)."""
        return self._data[..., :3, :3]

    @property
    def n(self) -> FloatArray:
        """The first column of R (the frame's x-axis), shape ``(..., 3)``."""
        return self._data[..., :3, 0]

    @property
    def o(self) -> FloatArray:
        """The second column of R (the frame's y-axis), shape ``(..., 3)``."""
        return self._data[..., :3, 1]

    @property
    def a(self) -> FloatArray:
        """The third column of R (the frame's z-axis), shape ``(..., 3)``."""
        return self._data[..., :3, 2]

    def norm(self: _M) -> _M:
        """The nearest valid pose: rotation part re-orthonormalised (:func:`~posekit.trnorm`).

        An SE3 keeps its translation and gets the bottom row ``(0, 0, 0, 1)``.

        Returns
        -------
        SO3 or SE3, same batch shape

        Examples
        --------
        >>> from posekit import SO3
        >>> drifted = SO3(1.001 * SO3.Rx(0.3).A, check=False)
        >>> drifted.norm().isclose(SO3.Rx(0.3), atol=1e-15)
        True
        """
        return type(self)._wrap(trnorm(self._data))

    # -- composition and points -------------------------------------------------------------

    @overload
    def __mul__(self: _M, other: _M) -> _M: ...

    @overload
    def __mul__(self, other: FloatArray | list[Any] | tuple[Any, ...]) -> FloatArray: ...

    def __mul__(self, other: Any) -> Any:
        """Compose, ``self * other`` = ``A @ B``; or transform points ``(..., 3)``."""
        cls = type(self)
        if type(other) is cls:
            a, b = self._data, other._data
            if a.ndim == 2 and b.ndim == 2:
                out = a.dot(b)  # the BLAS product of a @ b, at half of matmul's overhead
            else:
                try:
                    out = a @ b
                except ValueError:
                    raise ValueError(
                        f"{cls.__name__} * {cls.__name__}: batch shapes {_shape_str(self.shape)} "
                        f"and {_shape_str(other.shape)} do not broadcast"
                    ) from None
            out.setflags(write=False)
            obj = _new(cls)
            obj._data = out
            return obj
        if isinstance(other, POINTS):
            return homtrans(self._data, other)
        raise operand_error(self, "*", other)

    def __matmul__(self: _M, other: _M) -> _M:
        """Compose, the same as ``*`` between two poses of the same class."""
        if type(other) is type(self):
            return self.__mul__(other)
        raise operand_error(self, "@", other)

    def __rmul__(self, other: object) -> Any:
        raise operand_error(other, "*", self)

    def __rmatmul__(self, other: object) -> Any:
        raise operand_error(other, "@", self)

    # -- text and plots -------------------------------------------------------------------

    def _str_lines(self, flat: FloatArray) -> list[str]:
        return trprint(flat).split("\n")

    def plot(self, **kwargs: Any) -> Any:
        """Draw the frame of each pose with :func:`posekit.plot.trplot` (needs matplotlib).

        Parameters
        ----------
        **kwargs
            Passed to :func:`~posekit.plot.trplot` (``frame``, ``color``, ``ax``, ...).

        Returns
        -------
        posekit.plot.FrameArtists

        Examples
        --------
        >>> from matplotlib.figure import Figure
        >>> from posekit import SE3
        >>> ax = Figure().add_subplot(projection="3d")
        >>> len(SE3.Tx([0.0, 1.0, 2.0]).plot(ax=ax, frame="A").frame_labels)
        3
        """
        from .plot import trplot

        return trplot(self._data, **kwargs)

    def animate(self, **kwargs: Any) -> Any:
        """Animate the frame with :func:`posekit.plot.tranimate` (needs matplotlib).

        Parameters
        ----------
        **kwargs
            Passed to :func:`~posekit.plot.tranimate` (``start``, ``nframes``, ``movie``, ...).

        Returns
        -------
        matplotlib.animation.FuncAnimation

        Examples
        --------
        >>> from matplotlib.figure import Figure
        >>> from posekit import SE3
        >>> ax = Figure(figsize=(1, 1)).add_subplot(projection="3d")
        >>> "<script" in SE3.Rx(1.0).animate(nframes=2, ax=ax).to_jshtml()
        True
        """
        from .plot import tranimate

        return tranimate(self._data, **kwargs)


class SO3(MatrixPose):
    """Rotations in 3D: an immutable batch of rotation matrices ``(..., 3, 3)``.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3), or SO3 or UnitQuaternion, optional
        Rotation matrices, or unit quaternions to convert; none gives the identity.
    check : bool
        Validate the matrices: ``|RᵀR - I| <= atol`` elementwise and ``det R > 0``
        (:func:`~posekit.isrot`). False skips this (and the finiteness check): the
        constructor then costs one array copy.
    atol : float, optional
        Tolerance of the check; default 1e-10 (float64) or 1e-5 (float32).

    Raises
    ------
    ValueError
        For a wrong shape, non-finite entries, or (``check``) a matrix that is not a
        rotation: the message gives ``max |RᵀR - I|`` and ``det R``.
    TypeError
        For an SE3 or another object (convert with ``T.SO3()``).

    Examples
    --------
    >>> import numpy as np
    >>> from posekit import SO3
    >>> R = SO3.Rz(0.3) * SO3.Rx([0.1, 0.2])  # one times two: a batch of two
    >>> R.shape, len(R), R[0].shape
    ((2,), 2, ())
    >>> (R.inv() * R).isclose(SO3())
    array([ True,  True])
    >>> SO3(np.diag([1.0, 1.0, -1.0]))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: R: expected a rotation matrix (...), got ... det R = -1 (a reflection, ...)
    """

    __slots__ = ()
    _trail = (3, 3)
    _unit = np.eye(3)

    def __init__(
        self, R: object = None, /, *, check: bool = True, atol: float | None = None
    ) -> None:
        data: FloatArray
        if type(R) is np.ndarray:
            data = matrix_data(R, "R", (3, 3), check, atol)
        elif R is None:
            data = self._unit.copy()
        elif isinstance(R, SO3):
            data = R.A
        elif isinstance(R, UnitQuaternion):
            data = q2r(R.A)
        else:
            data = matrix_data(R, "R", (3, 3), check, atol)
        data.setflags(write=False)
        self._data = data

    # -- constructors and operations ------------------------------------------------------

    @classmethod
    def Rand(cls, shape: int | tuple[int, ...] = (), *, rng: object = None) -> SO3:
        """Uniformly distributed random rotations (:func:`~posekit.rand_r`).

        Parameters
        ----------
        shape : int or tuple of int
            Batch shape.
        rng : numpy.random.Generator, int or None
            Source of randomness; an integer seeds a new Generator, None draws fresh entropy.

        Returns
        -------
        SO3, batch shape ``shape``

        Examples
        --------
        >>> import numpy as np
        >>> from posekit import SO3
        >>> SO3.Rand(1000, rng=np.random.default_rng(0)).shape
        (1000,)
        """
        return cls._wrap(rand_r(rng, shape))

    def inv(self) -> SO3:
        """The inverse rotations, ``R⁻¹ = Rᵀ``.

        Returns
        -------
        SO3, same batch shape

        Examples
        --------
        >>> from posekit import SO3
        >>> SO3.Rx(0.3).inv().isclose(SO3.Rx(-0.3))
        True
        """
        return type(self)._wrap(np.swapaxes(self._data, -1, -2))

    def UnitQuaternion(self) -> UnitQuaternion:
        """The unit quaternions of the rotations, with ``s >= 0`` (:func:`~posekit.r2q`).

        Returns
        -------
        UnitQuaternion, same batch shape

        Examples
        --------
        >>> from posekit import SO3
        >>> print(SO3.Rz(90, unit="deg").UnitQuaternion())
        0.7071 << 0, 0, 0.7071 >>
        """
        return UnitQuaternion._wrap(r2q(self._data))

    def to_scipy(self) -> Any:
        """A ``scipy.spatial.transform.Rotation`` of the same batch shape (imports scipy).

        scipy stores quaternions scalar last; the conversion goes through
        :func:`~posekit.q2xyzw`.

        Returns
        -------
        scipy.spatial.transform.Rotation

        Examples
        --------
        >>> from posekit import SO3
        >>> r = SO3.Rx(0.3).to_scipy()
        >>> bool(abs(r.magnitude() - 0.3) < 1e-15)
        True
        """
        Rotation = scipy_rotation()
        return Rotation.from_quat(q2xyzw(r2q(self._data)))

    @classmethod
    def from_scipy(cls, rotation: Any) -> SO3:
        """From a ``scipy.spatial.transform.Rotation`` (imports scipy).

        Parameters
        ----------
        rotation : scipy.spatial.transform.Rotation
            A single rotation or a batch.

        Returns
        -------
        SO3, the rotation's batch shape

        Raises
        ------
        TypeError
            If ``rotation`` is not a scipy Rotation.

        Examples
        --------
        >>> from scipy.spatial.transform import Rotation
        >>> from posekit import SO3
        >>> r = Rotation.from_rotvec([[0.1, 0.0, 0.0], [0.2, 0.0, 0.0]])
        >>> SO3.from_scipy(r).isclose(SO3.Rx([0.1, 0.2]))
        array([ True,  True])
        """
        Rotation = scipy_rotation()
        if not isinstance(rotation, Rotation):
            raise TypeError(
                f"rotation: expected a scipy.spatial.transform.Rotation, got {describe(rotation)}"
            )
        data: FloatArray = np.array(rotation.as_matrix(), dtype=np.float64)
        return cls._wrap(data)
