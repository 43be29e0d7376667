"""SO3: rotations in 3D, a batch of 3x3 rotation matrices behind the toolbox's object API.

Glossary
--------
SO3
    An immutable batch of rotation matrices, one array ``(..., 3, 3)``. ``SO3()`` is the
    identity, ``SO3(R)`` copies (and by default validates) matrices, ``SO3([R1, R2])`` makes
    a batch of a list of SO3 objects, ``SO3(q)`` converts a :class:`~posekit.UnitQuaternion`
    and ``SO3(r)`` a scipy Rotation, and the classmethods build rotations from angles.
composition
    ``R1 * R2`` (or ``R1 @ R2``) is the matrix product; batch shapes broadcast.
    ``R * points`` rotates points given as rows ``(..., 3)``.
conversions
    ``R.eul()``, ``R.rpy()``, ``R.euler(seq)``, ``R.angvec()``, ``R.UnitQuaternion()``;
    ``SE3(R, t)`` adds a translation.
Lie group
    ``SO3.Exp(ω)`` and ``R.log()`` map to and from rotation vectors ``ω = θ n`` (SE3: twists
    ``(v, ω)``); ``R.interp(R2, s)`` follows the geodesic, ``R.mean()`` averages the batch,
    ``R.angle(R2)`` is the geodesic distance and ``R.Ad()`` the adjoint. Arrays in, arrays
    out for tangent vectors: the class of SE(3) twists is :class:`~posekit.Twist3`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._checks import FloatArray, check_flag, describe
from ._pose import (
    is_scipy_rotation,
    made_like,
    scipy_rotation,
    stacked,
)
from ._pose.matrices import MatrixPose, matrix_data
from .core.quaternions import q2r, q2xyzw, r2q
from .core.random import rand_r
from .quaternion import UnitQuaternion

__all__ = ["SO3"]

_ND = np.ndarray


class SO3(MatrixPose):
    """Rotations in 3D: an immutable batch of rotation matrices ``(..., 3, 3)``.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3), or SO3, UnitQuaternion or scipy Rotation, optional
        Rotation matrices, or unit quaternions or a scipy Rotation to convert; a list of
        SO3 objects (or of arrays) is a batch; none gives the identity.
    check : bool
        Validate the matrices: ``|RᵀR - I| <= atol`` elementwise and ``det R > 0``
        (:func:`~posekit.isrot`). False skips this (and the finiteness check): the
        constructor then costs one array copy.
    atol : float, optional
        Tolerance of the check; default 2e-6 (float64) or 1e-4 (float32).

    Raises
    ------
    ValueError
        For a wrong shape, non-finite entries, or (``check``) a matrix that is not a
        rotation: the message gives ``max |RᵀR - I|`` and ``det R``.
    TypeError
        For an SE3 or another object (convert with ``T.SO3()``), or a ``check`` that is
        not a bool.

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
    _dof = 3

    def __init__(
        self, R: object = None, /, *, check: bool = True, atol: float | None = None
    ) -> None:
        data: FloatArray
        check = check_flag(check)
        if type(R) is np.ndarray:
            data = matrix_data(R, "R", (3, 3), check, atol)
        elif R is None:
            data = self._unit.copy()
        elif isinstance(R, SO3):
            data = R.A
        elif isinstance(R, UnitQuaternion):
            data = q2r(R.A)
        elif is_scipy_rotation(R):
            data = np.array(R.as_matrix(), dtype=np.float64)  # type: ignore[attr-defined]
        else:
            data = matrix_data(stacked(R, SO3), "R", (3, 3), check, atol)
        self._hold(data)

    # -- constructors and operations ------------------------------------------------------

    @classmethod
    def Rand(
        cls, shape: int | tuple[int, ...] = (), *, rng: object = None, like: object = None
    ) -> SO3:
        """Uniformly distributed random rotations (:func:`~posekit.rand_r`).

        Parameters
        ----------
        shape : int or tuple of int
            Batch shape.
        rng : numpy.random.Generator, int or None
            Source of randomness; an integer seeds a new Generator, None draws fresh entropy.
        like : array or pose object, optional
            Return the array in this array's library, dtype and device (drawn by NumPy
            from ``rng`` all the same); NumPy float64 by default.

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
        return cls._wrap(made_like(rand_r(rng, shape), like))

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
        a = self._data
        return type(self)._wrap(a.swapaxes(-1, -2) if type(a) is _ND else a.mT)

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
        return UnitQuaternion._wrap(r2q(self._data, check=False))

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
        return Rotation.from_quat(q2xyzw(r2q(self._data, check=False)))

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
