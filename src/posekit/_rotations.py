"""The rotation mixin of the pose classes: constructors from every representation and the
conversions back, shared by SO3, SE3 and UnitQuaternion (each states its own layout).

Glossary
--------
constructors
    ``Rx Ry Rz``, ``Eul``, ``RPY``, ``Euler``, ``AngVec``, ``OA``: classmethods that call the
    core function of the representation and wrap its result.
conversions
    ``eul``, ``rpy``, ``euler``, ``angvec``: methods that call the core's inverse function.
"""

from __future__ import annotations

from typing import Any, ClassVar, TypeVar

import numpy as np

from ._checks import FloatArray, describe, shape_str
from ._pose import Batched, like
from .core._ops import eager_other
from .core.angvec import angvec2r, angvec2tr, tr2angvec
from .core.euler import eul2r, eul2tr, euler2r, euler2tr, tr2eul, tr2euler
from .core.rotations import rotx, roty, rotz
from .core.rpy import rpy2r, rpy2tr, tr2rpy
from .core.transforms import trotx, troty, trotz
from .core.twovec import oa2r, oa2tr
from .printing import STDOUT, trprint

NUMBERS = (int, float, complex, np.number)
POINTS = (np.ndarray, list, tuple)


def other_array(x: object) -> bool:
    """Whether ``x`` is an array of another library (torch, JAX, ...): points too."""
    return not isinstance(x, Batched) and eager_other(x) is not None


def operand_error(left: object, op: str, right: object) -> TypeError:
    """The TypeError of a pose operator with an operand it does not take."""
    a, b = describe(left), describe(right)
    if isinstance(left, NUMBERS) or isinstance(right, NUMBERS):
        return TypeError(f"{a} {op} {b}: poses do not scale by numbers")
    if isinstance(left, Batched) and isinstance(right, Batched):
        return TypeError(
            f"{a} {op} {b}: only poses of the same class compose; convert one first "
            "(SE3(R), SE3(q), SO3(q), T.SO3(), R.UnitQuaternion())"
        )
    if isinstance(left, POINTS):
        return TypeError(f"{a} {op} {b}: points go on the right, pose * points")
    if op == "@" and isinstance(right, POINTS):
        return TypeError(f"{a} @ {b}: @ composes poses; transform points with pose * points")
    return TypeError(f"{a} {op} {b}: expected a {a} or points of shape (..., 3)")


def points_error(exc: ValueError, points: object, name: str = "points") -> ValueError:
    """The error of ``pose * points`` for points that do not read as rows ``(..., 3)``.

    ``name`` is the core function's name for the points; the message says ``points``.
    """
    shape = getattr(points, "shape", None)
    if shape is None and isinstance(points, (list, tuple)):
        try:
            shape = np.shape(points)
        except ValueError:
            shape = None
    if shape is not None and len(shape) == 2 and shape[0] == 3 and shape[1] != 3:
        return ValueError(
            f"points: expected shape (..., 3), got shape {shape_str(tuple(shape))}; "
            "points are rows: pass P.T"
        )
    text = str(exc)
    if name != "points" and text.startswith(name + ": "):
        return ValueError("points: " + text[len(name) + 2 :])
    return exc


def overflow_error(name: str) -> ValueError:
    """The error for an integer too large for a float, as :func:`posekit._checks.as_real`."""
    return ValueError(f"{name}: expected finite numbers, got an integer too large for a float")


def _fractions(s: object, n: object) -> object:
    """``s``, or the ``n`` fractions ``linspace(0, 1, n)``; an integer ``s > 1`` is an error."""
    if n is not None:
        if s is not None:
            raise TypeError("n: expected s or n, got both")
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise ValueError(f"n: expected a positive integer (the number of poses), got {n!r}")
        return np.linspace(0.0, 1.0, int(n))
    if isinstance(s, (int, np.integer)) and not isinstance(s, bool) and s > 1:
        raise ValueError(
            f"s: expected a fraction (0 is the start, 1 the end), got the integer {s}; for "
            f"{s} poses from start to end pass n={s} or s=np.linspace(0, 1, {s})"
        )
    return s


def interp_ends(
    pose: Batched, other: object, s: object, n: object = None
) -> tuple[FloatArray, FloatArray, object]:
    """Start, end and fraction of ``pose.interp(other, s)``, or of ``pose.interp(s)``.

    One argument interpolates from the identity to ``pose``, as ``trinterp(T, s)`` does.
    ``n`` gives ``s = linspace(0, 1, n)``; an integer ``s > 1`` (the toolbox's number of
    steps) is a ``ValueError``.
    """
    if s is None and not isinstance(other, Batched):
        other, s = None, other
        a, b = pose._unit, pose._data
    else:
        a, b = pose._pair(other, "interp")
    if s is None and n is None:
        got = "" if other is None else describe(other)
        raise TypeError(
            f"s: missing; expected interp(other, s), interp(s) or n=, got interp({got})"
        )
    t = _fractions(s, n)
    if type(b) is not np.ndarray:  # another library's arrays: the identity and n= in it
        return like(a, b), b, like(t, b)
    return a, b, t


_R = TypeVar("_R", bound="Rotations")


class Rotations(Batched):
    """What SO3, SE3 and UnitQuaternion share: construction from and conversion to angles.

    Two hooks adapt it to a class: ``_from_rotation`` wraps the core's rotation matrices
    (``_hom``: the core's 4x4 functions are called instead), ``_rotation`` gives the
    matrices (3x3, or 4x4 whose rotation part the core reads) to convert.
    """

    __slots__ = ()
    _hom: ClassVar[bool] = False
    _orient: ClassVar[str] = "rpy/xyz"

    @classmethod
    def _from_rotation(cls: type[_R], R: FloatArray) -> _R:
        return cls._wrap(R)

    def _rotation(self) -> FloatArray:
        return self._data

    # -- constructors from rotation parameters ------------------------------------------

    @classmethod
    def Rx(cls: type[_R], theta: object, unit: str = "rad") -> _R:
        """Rotation about the x-axis, ``Rx(θ)`` (:func:`~posekit.rotx`, :func:`~posekit.trotx`).

        Parameters
        ----------
        theta : float or array_like, shape (...)
            One angle per pose.
        unit : {"rad", "deg"}

        Returns
        -------
        SO3, SE3 or UnitQuaternion, batch shape (...)

        Examples
        --------
        >>> from posekit import SE3, SO3
        >>> SO3.Rx([0.1, 0.2, 0.3]).shape, SE3.Rx(90, unit="deg").t
        ((3,), array([0., 0., 0.]))
        """
        return cls._from_rotation((trotx if cls._hom else rotx)(theta, unit))

    @classmethod
    def Ry(cls: type[_R], theta: object, unit: str = "rad") -> _R:
        """Rotation about the y-axis, ``Ry(θ)`` (:func:`~posekit.roty`, :func:`~posekit.troty`).

        Parameters
        ----------
        theta : float or array_like, shape (...)
        unit : {"rad", "deg"}

        Returns
        -------
        SO3, SE3 or UnitQuaternion, batch shape (...)

        Examples
        --------
        >>> from posekit import SO3
        >>> (SO3.Ry(0.3) * SO3.Ry(0.2)).isclose(SO3.Ry(0.5))
        True
        """
        return cls._from_rotation((troty if cls._hom else roty)(theta, unit))

    @classmethod
    def Rz(cls: type[_R], theta: object, unit: str = "rad") -> _R:
        """Rotation about the z-axis, ``Rz(θ)`` (:func:`~posekit.rotz`, :func:`~posekit.trotz`).

        Parameters
        ----------
        theta : float or array_like, shape (...)
        unit : {"rad", "deg"}

        Returns
        -------
        SO3, SE3 or UnitQuaternion, batch shape (...)

        Examples
        --------
        >>> from posekit import UnitQuaternion
        >>> print(UnitQuaternion.Rz(90, unit="deg"))
        0.7071 << 0, 0, 0.7071 >>
        """
        return cls._from_rotation((trotz if cls._hom else rotz)(theta, unit))

    @classmethod
    def Eul(cls: type[_R], *angles: object, unit: str = "rad") -> _R:
        """From ZYZ Euler angles, ``Rz(φ) Ry(θ) Rz(ψ)`` (:func:`~posekit.eul2r`).

        Parameters
        ----------
        *angles : phi, theta, psi (floats or broadcastable arrays), or one array (..., 3)
        unit : {"rad", "deg"}

        Returns
        -------
        SO3, SE3 or UnitQuaternion, batch shape (...)

        Examples
        --------
        >>> from posekit import SE3
        >>> SE3.Eul([[0.1, 0.2, 0.3], [0.0, 0.5, 0.0]]).eul()
        array([[0.1, 0.2, 0.3],
               [0. , 0.5, 0. ]])
        """
        return cls._from_rotation((eul2tr if cls._hom else eul2r)(*angles, unit=unit))

    @classmethod
    def RPY(cls: type[_R], *angles: object, order: str = "xyz", unit: str = "rad") -> _R:
        """From roll, pitch and yaw (:func:`~posekit.rpy2r`).

        ``order="xyz"``: ``Rx(roll) Ry(pitch) Rz(yaw)``; ``order="zyx"``:
        ``Rz(yaw) Ry(pitch) Rx(roll)``.

        Parameters
        ----------
        *angles : roll, pitch, yaw (floats or broadcastable arrays), or one array (..., 3)
        order : {"xyz", "zyx"}
        unit : {"rad", "deg"}

        Returns
        -------
        SO3, SE3 or UnitQuaternion, batch shape (...)

        Examples
        --------
        >>> from posekit import UnitQuaternion
        >>> UnitQuaternion.RPY(10, 20, 30, order="zyx", unit="deg").rpy(order="zyx", unit="deg")
        array([10., 20., 30.])
        """
        f = rpy2tr if cls._hom else rpy2r
        return cls._from_rotation(f(*angles, order=order, unit=unit))

    @classmethod
    def Euler(cls: type[_R], seq: str, *angles: object, unit: str = "rad") -> _R:
        """From the angles of any Euler/Cardan sequence (:func:`~posekit.euler2r`).

        ``"ABC"`` (intrinsic) is ``R_A(a) R_B(b) R_C(c)``; ``"abc"`` (extrinsic) is
        ``R_C(c) R_B(b) R_A(a)``.

        Parameters
        ----------
        seq : str
            Three axis letters, e.g. ``"ZYX"``, ``"xyz"``, ``"ZXZ"``.
        *angles : a, b, c (floats or broadcastable arrays), or one array (..., 3)
        unit : {"rad", "deg"}

        Returns
        -------
        SO3, SE3 or UnitQuaternion, batch shape (...)

        Examples
        --------
        >>> from posekit import SO3
        >>> SO3.Euler("ZYX", 0.1, 0.2, 0.3).isclose(SO3.Rz(0.1) * SO3.Ry(0.2) * SO3.Rx(0.3))
        True
        """
        return cls._from_rotation((euler2tr if cls._hom else euler2r)(seq, *angles, unit=unit))

    @classmethod
    def OA(cls: type[_R], o: object, a: object) -> _R:
        """From orientation and approach vectors, ``R = [n o' â]`` (:func:`~posekit.oa2r`).

        Parameters
        ----------
        o : array_like, shape (..., 3)
            Orientation vector, the frame's y direction (need not be perpendicular to a).
        a : array_like, shape (..., 3)
            Approach vector, the frame's z direction.

        Returns
        -------
        SO3, SE3 or UnitQuaternion, batch shape (...)

        Examples
        --------
        >>> from posekit import SO3
        >>> SO3.OA([0, 1, 0], [0, 0, 1]) == SO3()
        True
        """
        return cls._from_rotation((oa2tr if cls._hom else oa2r)(o, a))

    @classmethod
    def AngVec(cls: type[_R], theta: object, v: object, unit: str = "rad") -> _R:
        """Rotation by ``theta`` about the axis ``v``, Rodrigues (:func:`~posekit.angvec2r`).

        Parameters
        ----------
        theta : float or array_like, shape (...)
        v : array_like, shape (..., 3)
            Axis, any non-zero length.
        unit : {"rad", "deg"}

        Returns
        -------
        SO3, SE3 or UnitQuaternion, batch shape (...)

        Examples
        --------
        >>> from posekit import SO3
        >>> SO3.AngVec(0.3, [0, 0, 2]).isclose(SO3.Rz(0.3))
        True
        """
        return cls._from_rotation((angvec2tr if cls._hom else angvec2r)(theta, v, unit))

    # -- conversions to angles ------------------------------------------------------------

    def eul(self, flip: bool = False, unit: str = "rad") -> FloatArray:
        """ZYZ Euler angles ``(φ, θ, ψ)`` of the rotation (:func:`~posekit.tr2eul`).

        Parameters
        ----------
        flip : bool
            Return the solution with ``θ <= 0``.
        unit : {"rad", "deg"}

        Returns
        -------
        ndarray, shape (..., 3)

        Examples
        --------
        >>> from posekit import UnitQuaternion
        >>> UnitQuaternion.Eul(0.1, -0.2, 0.3).eul()  # (-π + 0.1, 0.2, -π + 0.3)
        array([-3.04159265,  0.2       , -2.84159265])
        """
        return tr2eul(self._rotation(), flip, unit, check=False)

    def rpy(self, order: str = "xyz", unit: str = "rad") -> FloatArray:
        """Roll, pitch, yaw of the rotation (:func:`~posekit.tr2rpy`).

        Parameters
        ----------
        order : {"xyz", "zyx"}
        unit : {"rad", "deg"}

        Returns
        -------
        ndarray, shape (..., 3)

        Examples
        --------
        >>> from posekit import SO3
        >>> SO3.RPY(0.1, 0.2, 0.3, order="zyx").rpy(order="zyx")
        array([0.1, 0.2, 0.3])
        """
        return tr2rpy(self._rotation(), order, unit, check=False)

    def euler(self, seq: str, unit: str = "rad") -> FloatArray:
        """Angles of the rotation in any Euler/Cardan sequence (:func:`~posekit.tr2euler`).

        Parameters
        ----------
        seq : str
            Three axis letters, e.g. ``"ZYX"``, ``"xyz"``.
        unit : {"rad", "deg"}

        Returns
        -------
        ndarray, shape (..., 3)

        Examples
        --------
        >>> from posekit import SE3
        >>> SE3.Euler("zxy", 0.1, 0.2, 0.3).euler("zxy")
        array([0.1, 0.2, 0.3])
        """
        return tr2euler(self._rotation(), seq, unit, check=False)

    def angvec(self, unit: str = "rad") -> tuple[Any, FloatArray]:
        """Angle ``θ ∈ [0, π]`` and unit axis of the rotation (:func:`~posekit.tr2angvec`).

        Parameters
        ----------
        unit : {"rad", "deg"}

        Returns
        -------
        theta : float or ndarray, shape (...)
        v : ndarray, shape (..., 3)

        Examples
        --------
        >>> from posekit import SO3
        >>> theta, v = SO3.Ry(0.5).angvec()
        >>> float(theta), v
        (0.5, array([0., 1., 0.]))
        """
        return tr2angvec(self._rotation(), unit, check=False)

    # -- one-line text ------------------------------------------------------------------

    def strline(
        self, orient: str | None = None, unit: str = "rad", fmt: str = "{:.4g}", label: str = ""
    ) -> str:
        """One line of text per pose, :func:`~posekit.trprint` with ``file=None``.

        Parameters
        ----------
        orient : {"rpy/xyz", "rpy/zyx", "eul", "angvec", "quat"}, optional
            Default ``"rpy/xyz"``; ``"quat"`` for a UnitQuaternion (written with ``s >= 0``).
        unit, fmt, label
            As for :func:`~posekit.trprint`.

        Returns
        -------
        str
            One line per pose (C order), joined by newlines.

        Examples
        --------
        >>> from posekit import SE3, UnitQuaternion
        >>> (SE3.Trans(1, 2, 3) * SE3.Rx(90, unit="deg")).strline(unit="deg")
        't = (1, 2, 3); rpy/xyz = (90, 0, 0) deg'
        >>> UnitQuaternion.Rx(90, unit="deg").strline()
        'quat = (0.7071, 0.7071, 0, 0)'
        """
        return trprint(
            self._rotation(), orient or self._orient, unit, fmt, label, file=None, check=False
        )

    def printline(
        self,
        orient: str | None = None,
        unit: str = "rad",
        fmt: str = "{:.4g}",
        label: str = "",
        file: Any = STDOUT,
    ) -> str | None:
        """Print :meth:`strline`'s text, :func:`~posekit.trprint` of the pose.

        Parameters
        ----------
        orient, unit, fmt, label
            As for :meth:`strline`.
        file : file-like or None
            As for :func:`~posekit.trprint`: standard output by default, None returns the
            text instead.

        Returns
        -------
        str or None

        Examples
        --------
        >>> from posekit import SO3
        >>> SO3.Rz([0.0, 0.5]).printline(label="R")
        R: rpy/xyz = (0, 0, 0) rad
        R: rpy/xyz = (0, 0, 0.5) rad
        """
        return trprint(
            self._rotation(), orient or self._orient, unit, fmt, label, file=file, check=False
        )
