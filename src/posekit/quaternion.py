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

from ._checks import FloatArray, _shape_str, as_real, as_shaped, describe, unit_factor
from ._pose import (
    Batched,
    check_flag,
    check_rotations,
    first_bad,
    is_scipy_rotation,
    owned_copy,
    real_scalar,
    scipy_rotation,
    stacked,
)
from ._rotations import (
    NUMBERS,
    POINTS,
    Rotations,
    interp_ends,
    operand_error,
    overflow_error,
    points_error,
)
from .core.average import qmean
from .core.interp import qslerp
from .core.quaternions import (
    q2r,
    q2tr,
    q2xyzw,
    qconj,
    qinv,
    qnorm,
    qqmul,
    qunit,
    qvmul,
    r2q,
    xyzw2q,
)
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


def _joined(s: object, v: object, check: bool) -> FloatArray:
    """Quaternions ``(s, v)`` from scalar parts ``(...)`` and vector parts ``(..., 3)``."""
    a = as_real(s, "s", finite=check)
    b = as_shaped(v, "v", (3,), finite=check)
    try:
        batch = np.broadcast_shapes(a.shape, b.shape[:-1])
    except ValueError:
        raise ValueError(
            f"s and v: batch shapes {_shape_str(a.shape)} and {_shape_str(b.shape[:-1])} "
            "do not broadcast"
        ) from None
    out = np.empty((*batch, 4), dtype=np.result_type(a, b))
    out[..., 0] = a
    out[..., 1:] = b
    return out


def _quaternion_data(
    x: object, v: object, check: bool, atol: float | None
) -> tuple[FloatArray, bool]:
    """A private array ``(..., 4)`` from quaternions, ``(s, v)``, rotations or rotation objects,
    and whether it is unit by construction.

    Rotation matrices ``(..., 3, 3)``, SO3, SE3 and scipy Rotations give :func:`r2q` (``s >= 0``),
    validated as by :func:`~posekit.isrot` if ``check``.
    """
    if v is not None:
        return _joined(x, v, check), False
    if isinstance(x, _QuaternionBase):
        return x.A, isinstance(x, UnitQuaternion)
    if isinstance(x, Rotations):  # SO3, SE3: the rotation part
        return r2q(x._rotation()), True
    if isinstance(x, Batched):
        raise TypeError(
            f"q: expected an array of shape (..., 4) or (..., 3, 3), got a {describe(x)}"
        )
    if is_scipy_rotation(x):
        xyzw = x.as_quat(canonical=True)  # type: ignore[attr-defined]
        return xyzw2q(np.asarray(xyzw, dtype=np.float64)), True
    a = as_real(stacked(x, _QuaternionBase), "q", finite=False)
    if a.ndim >= 2 and a.shape[-2:] == (3, 3):
        if check:
            check_rotations(as_real(a, "R"), "R", atol)
        return r2q(a), True
    if check:
        as_real(a, "q")
    if a.ndim < 1 or a.shape[-1] != 4:
        raise ValueError(
            "q: expected shape (..., 4) (quaternions) or (..., 3, 3) (rotation matrices), "
            f"got shape {_shape_str(a.shape)}"
        )
    return owned_copy(a, x), False


class Quaternion(_QuaternionBase):
    """Quaternions ``[s, x, y, z]``: an immutable batch, shape ``(..., 4)``.

    ``Quaternion(R)`` (the notes' ``q = Quaternion(R)``) holds the unit quaternions
    ``r2q(R)`` of rotation matrices or rotation objects; such a Quaternion (any of norm 1
    to within the tolerance) offers ``q.R`` and ``q.plot()``, and ``q.unit()`` makes it a
    :class:`UnitQuaternion`. The notes' ``q.norm`` is the method ``q.norm()``.

    Parameters
    ----------
    q : array_like, shape (..., 4) or (..., 3, 3); or Quaternion, SO3, SE3; optional
        Quaternions scalar first; or rotation matrices, an SO3 or an SE3 (its rotation
        part), a scipy Rotation, to convert with :func:`~posekit.r2q`; or, with ``v``, the
        scalar parts. A list of quaternion objects is a batch. None gives ``[1, 0, 0, 0]``.
        An array ``(..., 4, 4)`` reads as quaternions (an SE3 object converts).
    v : array_like, shape (..., 3), optional
        The vector parts, ``Quaternion(s, v)`` as in the toolbox; batch shapes broadcast.
    check : bool
        Require finite entries, and (for matrices) rotations as :func:`~posekit.isrot`.
    atol : float, optional
        Tolerance of the rotation check; default as :func:`~posekit.isrot`.

    Raises
    ------
    ValueError
        For a wrong shape, non-finite entries, or a matrix that is not a rotation.
    TypeError
        For another object, or a ``check`` that is not a bool.

    Examples
    --------
    >>> import posekit as pk
    >>> from posekit import Quaternion
    >>> i, j = Quaternion([0, 1, 0, 0]), Quaternion([0, 0, 1, 0])
    >>> print(i * j, i * i, 2 * i + j, sep="\\n")
    0 < 0, 0, 1 >
    -1 < 0, 0, 0 >
    0 < 2, 1, 0 >
    >>> q = Quaternion(pk.rotz(0.3))
    >>> print(q, round(float(q.norm()), 12), q.inv().isclose(q.conj()), sep="; ")
    0.9888 < 0, 0, 0.1494 >; 1.0; True
    >>> bool(abs(q.R - pk.rotz(0.3)).max() < 1e-15)
    True
    """

    __slots__ = ()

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
        if q is None and v is None:
            data = self._unit.copy()
        else:
            data = _quaternion_data(q, v, check, atol)[0]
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
        return Quaternion._wrap(xyzw2q(q))

    # -- comparison across the two classes ------------------------------------------------

    def __eq__(self, other: object) -> Any:
        """Exact equality per quaternion; ``q == -q`` only between two unit quaternions."""
        if isinstance(other, _QuaternionBase) and type(other) is not type(self):
            return Batched.__eq__(Quaternion._wrap(self._data), Quaternion._wrap(other._data))
        return Batched.__eq__(self, other)

    def isclose(self, other: object, atol: float | None = None) -> Any:
        """Whether each quaternion is within ``atol`` of ``other``'s (:meth:`Batched.isclose`).

        Between a Quaternion and a UnitQuaternion the entries are compared (``q`` and
        ``-q`` differ); between two unit quaternions ``q`` and ``-q`` are one rotation.

        Examples
        --------
        >>> from posekit import Quaternion, UnitQuaternion
        >>> q = UnitQuaternion.Rx(0.3)
        >>> Quaternion(q).isclose(q), Quaternion(-q).isclose(q), (-q).isclose(q)
        (True, False, True)
        """
        if isinstance(other, _QuaternionBase) and type(other) is not type(self):
            plain = Quaternion._wrap(self._data)
            return Batched.isclose(plain, Quaternion._wrap(other._data), atol)
        return Batched.isclose(self, other, atol)

    # -- ring operations --------------------------------------------------------------------

    def __add__(self, other: object) -> Quaternion:
        if not isinstance(other, _QuaternionBase):
            return NotImplemented
        return Quaternion._wrap(self._combine(other, "+", np.add))

    def __sub__(self, other: object) -> Quaternion:
        if not isinstance(other, _QuaternionBase):
            return NotImplemented
        return Quaternion._wrap(self._combine(other, "-", np.subtract))

    def __neg__(self) -> Quaternion:
        return Quaternion._wrap(-self._data)

    def _scaled(self, k: object) -> Quaternion:
        return Quaternion._wrap(self._data * real_scalar(k, "scale"))

    def __mul__(self, other: Quaternion | float) -> Quaternion:
        """Hamilton product with a (unit) quaternion, or scaling by a real number."""
        if isinstance(other, _QuaternionBase):
            return Quaternion._wrap(self._combine(other, "*", qqmul))
        if _real_number(other):
            return self._scaled(other)
        raise TypeError(
            f"{describe(self)} * {describe(other)}: expected a Quaternion, a UnitQuaternion, "
            "a real number" + (" or points (..., 3)" if isinstance(self, Rotations) else "")
        )

    def __rmul__(self, other: object) -> Quaternion:
        if _real_number(other):
            return self._scaled(other)
        hint = "; points go on the right, pose * points" if isinstance(other, POINTS) else ""
        raise TypeError(f"{describe(other)} * {describe(self)}: expected a real number{hint}")

    def conj(self) -> Quaternion:
        """The conjugates ``q* = (s, -v)``, :func:`~posekit.qconj` (unit ones stay unit).

        Returns
        -------
        Quaternion (UnitQuaternion for a UnitQuaternion), same batch shape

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
        """The norms ``|q|``, :func:`~posekit.qnorm` (the notes' ``q.norm``).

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

    # -- as rotations (unit norm required) --------------------------------------------------

    @property
    def R(self) -> FloatArray:
        """The rotation matrices :func:`~posekit.q2r`, shape ``(..., 3, 3)``, of quaternions of
        unit norm (to within the default tolerance; else a ``ValueError``: use ``q.unit().R``)."""
        _check_unit(self._data, None, "q.R")
        return q2r(self._data)

    def plot(self, **kwargs: Any) -> Any:
        """Draw the rotated frames with :func:`posekit.plot.trplot` (needs matplotlib).

        A plain Quaternion must have unit norm (as for :attr:`R`).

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

        return trplot(self.R, **kwargs)


def _check_unit(q: FloatArray, atol: float | None, name: str = "q") -> None:
    """Raise ``ValueError``, saying by how much, unless every ``| |q| - 1 | <= atol``."""
    tol = default_atol(q, atol)
    n = np.asarray(qnorm(q))
    if np.any(n == 0.0):
        raise ValueError(
            f"{name}: expected a unit quaternion, got a zero one{first_bad(n == 0.0)[1]}"
        )
    bad = np.abs(n - 1.0) > tol
    if np.any(bad):
        i, where = first_bad(bad)
        raise ValueError(
            f"{name}: expected a unit quaternion (| |q| - 1 | <= {tol:g}), got |q| = "
            f"{float(n[i]):.6g}{where}; normalise explicitly with Quaternion(q).unit()"
        )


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
    data, unit = _quaternion_data(x, v, check, atol)
    if check and not unit:
        _check_unit(data, atol)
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
        Tolerance of the check; default as :func:`~posekit.isrot`.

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
        data.setflags(write=False)
        self._data = data

    @classmethod
    def _from_rotation(cls, R: FloatArray) -> UnitQuaternion:
        return cls._wrap(r2q(R))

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
        if isinstance(other, POINTS):
            try:
                return qvmul(self._data, other)
            except ValueError as exc:
                raise points_error(exc, other) from None
            except OverflowError:
                raise overflow_error("points") from None
        if isinstance(other, Batched) or not _real_number(other):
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
