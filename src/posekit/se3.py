"""SE3: rigid motions in 3D, a batch of 4x4 homogeneous transforms behind the toolbox's API.

Glossary
--------
SE3
    An immutable batch of transforms ``T = [[R, t], [0, 1]]``, one array ``(..., 4, 4)``.
    ``SE3()`` is the identity, ``SE3(T)`` copies (and by default validates) matrices,
    ``SE3([T1, T2])`` makes a batch of a list of SE3 objects, ``SE3(R, t)`` composes a
    rotation (SO3, UnitQuaternion or ``(..., 3, 3)`` array) with a translation and
    ``SE3(R)`` is the pure rotation; the classmethods build transforms from parameters.
composition
    ``T1 * T2`` (or ``T1 @ T2``) is the matrix product, ``[[R1 R2, t1 + R1 t2], [0, 1]]``;
    batch shapes broadcast. ``T * points`` maps points given as rows ``(..., 3)``:
    ``p' = R p + t``. SE3 does not compose with SO3: convert with ``SE3(R)`` or ``T.SO3()``.
layouts
    ``to_tq()`` / ``from_tq(t, q)``: translation and scalar-first unit quaternion;
    ``to_3x4()`` / ``from_3x4(M)``: the top three rows ``[R | t]``.
Lie group
    ``SE3.Exp(ξ)``, ``T.log()``, ``T.interp(T2, s)``, ``T.mean()``, ``T.angle(T2)`` and
    ``T.Ad()`` are shared with SO3 (:class:`~posekit._pose.matrices.MatrixPose`); twists
    ``ξ = (v, ω)`` are arrays here, and :class:`~posekit.Twist3` objects with ``Twist3(T)``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._checks import FloatArray, as_shaped, check_flag, describe
from ._checks.poses import check_rotations, check_transforms
from ._pose import Batched, made_like, own, stacked
from ._pose.matrices import MatrixPose, matrix_data
from .core._ops import eager_other, generic_in
from .core.quaternions import q2r, r2q
from .core.random import rand_tr
from .core.transforms import r2t, rt2tr, t2r, transl, trinv
from .quaternion import UnitQuaternion
from .so3 import SO3

__all__ = ["SE3"]


def _item(a: Any) -> Any:
    """``a[()]`` (a NumPy scalar for one pose); other libraries' arrays as they are."""
    return a[()] if type(a) is np.ndarray else a


def _rotation_in(R: object, check: bool, atol: float | None) -> FloatArray:
    """The rotation matrices of an SO3, a UnitQuaternion or an array ``(..., 3, 3)``."""
    if isinstance(R, SO3):
        return R.A
    if isinstance(R, UnitQuaternion):
        return q2r(R.A)
    return matrix_data(stacked(R, SO3), "R", (3, 3), check, atol)


def _rotation_shaped(x: object) -> bool:
    """Whether ``x`` (not a pose object) has the shape ``(..., 3, 3)`` of rotation matrices."""
    if isinstance(x, Batched) or (isinstance(x, (list, tuple)) and not x):
        return False
    try:
        shape = np.shape(stacked(x, SE3))  # type: ignore[call-overload]
    except (ValueError, TypeError):
        return False
    return len(shape) >= 2 and shape[-2:] == (3, 3)


def _scipy_rigid_transform() -> Any:
    from scipy.spatial import transform  # type: ignore[import-untyped]

    cls = getattr(transform, "RigidTransform", None)
    if cls is None:
        import scipy  # type: ignore[import-untyped]

        raise ImportError(
            "SE3: the scipy interop needs scipy.spatial.transform.RigidTransform "
            f"(scipy >= 1.16); the installed scipy {scipy.__version__} has none"
        )
    return cls


class SE3(MatrixPose):
    """Rigid motions in 3D: an immutable batch of homogeneous transforms ``(..., 4, 4)``.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4) or SE3; or SO3, UnitQuaternion or array (..., 3, 3)
        Transforms (a list of SE3 objects or of arrays is a batch); or, with ``t`` (or
        alone, for a pure rotation ``[[R, 0], [0, 1]]``), the rotation part. None (and no
        ``t``) gives the identity.
    t : array_like, shape (..., 3), optional
        Translation; its batch shape broadcasts with the rotation's.
    check : bool
        Validate the matrices: rotation part as :func:`~posekit.isrot`, bottom row
        ``(0, 0, 0, 1)`` (:func:`~posekit.ishom`). False skips this (and the finiteness
        check): the constructor then costs one array copy.
    atol : float, optional
        Tolerance of the check; default 2e-6 (float64) or 1e-4 (float32).

    Raises
    ------
    ValueError
        For a wrong shape, non-finite entries, batch shapes that do not broadcast, or
        (``check``) a matrix that is not a rigid transform: the message says by how much.
    TypeError
        For an SE3 or another object as the rotation, or a ``check`` that is not a bool.

    Examples
    --------
    >>> from posekit import SE3, SO3
    >>> T = SE3.Rx(0.3) * SE3.Trans(1, 2, 3)
    >>> print(T)
    [[ 1.      0.      0.      1.    ]
     [ 0.      0.9553 -0.2955  1.0241]
     [ 0.      0.2955  0.9553  3.457 ]
     [ 0.      0.      0.      1.    ]]
    >>> T.isclose(SE3(SO3.Rx(0.3), T.t)), T * [0, 0, 0]
    (True, array([1.        , 1.02411236, 3.45704988]))
    >>> SE3(SO3.Rx(0.3)) == SE3(SO3.Rx(0.3).A) == SE3.Rx(0.3), SE3([SE3.Tx(1), SE3.Ty(2)]).shape
    (True, (2,))
    >>> print(SE3.Tx([1, 2]))
    [0]: t = (1, 0, 0); rpy/xyz = (0, 0, 0) rad
    [1]: t = (2, 0, 0); rpy/xyz = (0, 0, 0) rad
    """

    __slots__ = ()
    _trail = (4, 4)
    _unit = np.eye(4)
    _dof = 6
    _hom = True

    def __init__(
        self,
        T: object = None,
        t: object = None,
        /,
        *,
        check: bool = True,
        atol: float | None = None,
    ) -> None:
        check = check_flag(check)
        if t is None and type(T) is np.ndarray and T.shape[-2:] != (3, 3):
            data = matrix_data(T, "T", (4, 4), check, atol, check_transforms)
        elif t is not None:
            data = rt2tr(_rotation_in(T, check, atol), t)
        elif T is None:
            data = self._unit.copy()
        elif isinstance(T, SE3):
            data = T.A
        elif isinstance(T, (SO3, UnitQuaternion)) or _rotation_shaped(T):
            data = r2t(_rotation_in(T, check, atol))
        else:
            data = matrix_data(stacked(T, SE3), "T", (4, 4), check, atol, check_transforms)
        self._hold(data)

    # -- constructors ---------------------------------------------------------------------

    @classmethod
    def Tx(cls, x: object) -> SE3:
        """Pure translation along the x-axis, ``transl(x, 0, 0)``.

        Parameters
        ----------
        x : float or array_like, shape (...)

        Returns
        -------
        SE3, batch shape (...)

        Examples
        --------
        >>> from posekit import SE3
        >>> SE3.Tx([1.0, 2.0]).t
        array([[1., 0., 0.],
               [2., 0., 0.]])
        """
        return cls._wrap(transl(x, 0.0, 0.0))

    @classmethod
    def Ty(cls, y: object) -> SE3:
        """Pure translation along the y-axis, ``transl(0, y, 0)``.

        Parameters
        ----------
        y : float or array_like, shape (...)

        Returns
        -------
        SE3, batch shape (...)

        Examples
        --------
        >>> from posekit import SE3
        >>> SE3.Ty(2.0).t
        array([0., 2., 0.])
        """
        return cls._wrap(transl(0.0, y, 0.0))

    @classmethod
    def Tz(cls, z: object) -> SE3:
        """Pure translation along the z-axis, ``transl(0, 0, z)``.

        Parameters
        ----------
        z : float or array_like, shape (...)

        Returns
        -------
        SE3, batch shape (...)

        Examples
        --------
        >>> from posekit import SE3
        >>> SE3.Tz(3.0).z
        np.float64(3.0)
        """
        return cls._wrap(transl(0.0, 0.0, z))

    @classmethod
    def Trans(cls, *args: object) -> SE3:
        """Pure translation ``[[I, t], [0, 1]]``: ``Trans(x, y, z)`` or ``Trans(t)``.

        Parameters
        ----------
        *args : x, y, z (floats or broadcastable arrays), or one array t (..., 3)

        Returns
        -------
        SE3, batch shape (...)

        Examples
        --------
        >>> from posekit import SE3
        >>> SE3.Trans(1, 2, 3) == SE3.Trans([1, 2, 3])
        True
        """
        if len(args) == 1:
            t = args[0]
            if eager_other(t) is None:
                t = as_shaped(t, "t", (3,))
            elif tuple(t.shape[-1:]) != (3,):  # type: ignore[attr-defined]
                shape = tuple(t.shape)  # type: ignore[attr-defined]
                raise ValueError(f"t: expected shape (..., 3), got shape {shape}")
            return cls._wrap(transl(t))
        return cls._wrap(transl(*args))

    @classmethod
    def Rand(
        cls,
        shape: int | tuple[int, ...] = (),
        *,
        rng: object = None,
        like: object = None,
        trange: Any = (-1.0, 1.0),
    ) -> SE3:
        """Random transforms: uniform rotations, translations in a box (:func:`~posekit.rand_tr`).

        Parameters
        ----------
        shape : int or tuple of int
            Batch shape.
        rng : numpy.random.Generator, int or None
            Source of randomness; an integer seeds a new Generator, None draws fresh entropy.
        trange : (float, float)
            Bounds of each translation component.
        like : array or pose object, optional
            Return the array in this array's library, dtype and device (drawn by NumPy
            from ``rng`` all the same); NumPy float64 by default.

        Returns
        -------
        SE3, batch shape ``shape``

        Examples
        --------
        >>> from posekit import SE3
        >>> T = SE3.Rand((2, 3), rng=0, trange=(0, 5))
        >>> T.shape, bool(((T.t >= 0) & (T.t < 5)).all())
        ((2, 3), True)
        """
        return cls._wrap(made_like(rand_tr(rng, shape, trange), like))

    # -- parts and operations -------------------------------------------------------------

    @property
    def t(self) -> FloatArray:
        """The translations, shape ``(..., 3)`` (read-only)."""
        return self._data[..., :3, 3]

    @property
    def x(self) -> Any:
        """The x components of the translations, shape ``(...)`` (a scalar for one pose)."""
        return _item(self._data[..., 0, 3])

    @property
    def y(self) -> Any:
        """The y components of the translations, shape ``(...)``."""
        return _item(self._data[..., 1, 3])

    @property
    def z(self) -> Any:
        """The z components of the translations, shape ``(...)``."""
        return _item(self._data[..., 2, 3])

    def inv(self) -> SE3:
        """The inverses in closed form, ``[[Rᵀ, -Rᵀ t], [0, 1]]`` (:func:`~posekit.trinv`).

        Returns
        -------
        SE3, same batch shape

        Examples
        --------
        >>> from posekit import SE3
        >>> T = SE3.Trans(1, 2, 3) * SE3.Rz(0.3)
        >>> (T.inv() * T).isclose(SE3())
        True
        """
        return SE3._wrap(trinv(self._data))

    def SO3(self) -> SO3:
        """The rotation parts, :func:`~posekit.t2r`.

        Returns
        -------
        SO3, same batch shape

        Examples
        --------
        >>> from posekit import SE3, SO3
        >>> (SE3.Trans(1, 2, 3) * SE3.Rx(0.3)).SO3() == SO3.Rx(0.3)
        True
        """
        return SO3._wrap(t2r(self._data))

    def UnitQuaternion(self) -> UnitQuaternion:
        """The unit quaternions of the rotation parts, ``s >= 0`` (:func:`~posekit.r2q`).

        Returns
        -------
        UnitQuaternion, same batch shape

        Examples
        --------
        >>> from posekit import SE3, UnitQuaternion
        >>> SE3.Rx(0.3).UnitQuaternion() == UnitQuaternion.Rx(0.3)
        True
        """
        return UnitQuaternion._wrap(r2q(self._data, check=False))

    # -- layouts and interop --------------------------------------------------------------

    def to_tq(self) -> tuple[FloatArray, FloatArray]:
        """Translations and scalar-first unit quaternions ``(t, q)``, ``s >= 0``.

        Returns
        -------
        t : ndarray, shape (..., 3)
        q : ndarray, shape (..., 4)

        Examples
        --------
        >>> from posekit import SE3
        >>> t, q = SE3.Trans(1, 2, 3).to_tq()
        >>> t, q
        (array([1., 2., 3.]), array([1., 0., 0., 0.]))
        """
        return transl(self._data), r2q(self._data, check=False)

    @classmethod
    def from_tq(cls, t: object, q: object, *, check: bool = True, atol: float | None = None) -> SE3:
        """From translations and scalar-first unit quaternions (validated as by UnitQuaternion).

        Parameters
        ----------
        t : array_like, shape (..., 3)
        q : array_like, shape (..., 4)
            Batch shapes of t and q broadcast.
        check, atol
            As for :class:`UnitQuaternion`: ``| |q| - 1 | <= atol``.

        Returns
        -------
        SE3

        Examples
        --------
        >>> from posekit import SE3
        >>> T = SE3.Rand(4, rng=0)
        >>> SE3.from_tq(*T.to_tq()).isclose(T)
        array([ True,  True,  True,  True])
        """
        check = check_flag(check)
        if eager_other(q) is None:
            q = as_shaped(q, "q", (4,), finite=check)
        quat = UnitQuaternion(q, check=check, atol=atol)
        return cls._wrap(rt2tr(q2r(quat.A), t))

    def to_3x4(self) -> FloatArray:
        """The top three rows ``[R | t]`` (KITTI, OpenCV), shape ``(..., 3, 4)``.

        Returns
        -------
        ndarray, shape (..., 3, 4)

        Examples
        --------
        >>> from posekit import SE3
        >>> SE3.Trans(1, 2, 3).to_3x4()[:, 3]
        array([1., 2., 3.])
        """
        a = self._data[..., :3, :]
        return a.copy() if type(a) is np.ndarray else own(a)

    @classmethod
    def from_3x4(cls, M: object, *, check: bool = True, atol: float | None = None) -> SE3:
        """From the top three rows ``[R | t]``, shape ``(..., 3, 4)``, validated as R.

        Parameters
        ----------
        M : array_like, shape (..., 3, 4)
        check, atol
            As for the constructor (the rotation part).

        Returns
        -------
        SE3

        Examples
        --------
        >>> from posekit import SE3
        >>> T = SE3.Rand(rng=1)
        >>> SE3.from_3x4(T.to_3x4()) == T
        True
        """
        check = check_flag(check)
        if (xp := eager_other(M)) is not None:  # another library: validated as T by SE3(T)
            m, ops = generic_in(M, xp, "M", (3, 4), finite=check)
            bottom = ops.stack([0.0, 0.0, 0.0, xp.ones_like(m[..., 0, 0])])
            return cls(xp.concat([m, bottom[..., None, :]], axis=-2), check=check, atol=atol)
        m = as_shaped(M, "M", (3, 4), finite=check)
        if check:
            check_rotations(m[..., :3], "M", atol, "rows [R | t] with a rotation R")
        out = np.zeros((*m.shape[:-2], 4, 4), dtype=m.dtype)
        out[..., :3, :] = m
        out[..., 3, 3] = 1.0
        return cls._wrap(out)

    def to_scipy(self) -> Any:
        """A ``scipy.spatial.transform.RigidTransform`` (scipy >= 1.16; imports scipy).

        Returns
        -------
        scipy.spatial.transform.RigidTransform

        Raises
        ------
        ImportError
            For a scipy without RigidTransform.

        Examples
        --------
        >>> from posekit import SE3
        >>> SE3.Trans(1, 2, 3).to_scipy().translation
        array([1., 2., 3.])
        """
        return _scipy_rigid_transform().from_matrix(self._data)

    @classmethod
    def from_scipy(cls, transform: Any) -> SE3:
        """From a ``scipy.spatial.transform.RigidTransform`` (scipy >= 1.16; imports scipy).

        Parameters
        ----------
        transform : scipy.spatial.transform.RigidTransform

        Returns
        -------
        SE3, the transform's batch shape

        Raises
        ------
        TypeError
            If ``transform`` is not a RigidTransform.
        ImportError
            For a scipy without RigidTransform.

        Examples
        --------
        >>> from scipy.spatial.transform import RigidTransform
        >>> from posekit import SE3
        >>> SE3.from_scipy(RigidTransform.from_translation([1, 2, 3])) == SE3.Trans(1, 2, 3)
        True
        """
        rigid = _scipy_rigid_transform()
        if not isinstance(transform, rigid):
            raise TypeError(
                "transform: expected a scipy.spatial.transform.RigidTransform, got "
                f"{describe(transform)}"
            )
        data: FloatArray = np.array(transform.as_matrix(), dtype=np.float64)
        return cls._wrap(data)
