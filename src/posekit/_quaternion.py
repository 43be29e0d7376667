"""Quaternion: batches of quaternions ``[s, x, y, z]``, scalar first, and their algebra.

Glossary
--------
Quaternion
    Any quaternion: ``+``, ``-``, the Hamilton product ``*`` (:func:`~posekit.qqmul`) and
    scaling by a number; ``conj``, ``inv``, ``norm``, ``unit``. One of unit norm (as
    ``Quaternion(R)`` of rotation matrices gives) also has ``R`` and ``plot()``.
UnitQuaternion
    The subclass of rotations, in :mod:`posekit.quaternion`: whatever leaves the unit
    sphere (``+``, ``-``, scaling, a product with a plain Quaternion) is a Quaternion.
comparison
    ``==`` and ``isclose`` between the two classes compare entries (``q`` and ``-q``
    differ); between two unit quaternions ``q`` and ``-q`` are one rotation.
"""

from __future__ import annotations

from operator import add, sub
from typing import Any, ClassVar

import numpy as np

from ._checks import FloatArray, as_real, as_shaped, check_flag, describe, shape_str
from ._checks.poses import check_unit
from ._pose import Batched, is_scipy_rotation, own, owned_copy, real_scalar, stacked
from ._rotations import NUMBERS, POINTS, Rotations
from .core._ops import eager_foreign, eager_other, generic_in, tracing
from .core.quaternions import q2r, q2xyzw, qconj, qinv, qnorm, qqmul, qunit, r2q, xyzw2q
from .core.rotations import generic_tol

__all__ = ["Quaternion"]


def real_number(k: object) -> bool:
    """Whether ``k`` is a real number that scales a quaternion (not a bool or complex)."""
    return isinstance(k, NUMBERS) and not isinstance(
        k, (bool, complex, np.bool_, np.complexfloating)
    )


def _foreign_joined(xp: Any, s: object, v: object, check: bool) -> Any:
    """:func:`_joined` for the arrays of another library (namespace ``xp``)."""
    b, ops = generic_in(v, xp, "v", (3,), finite=check)
    if isinstance(s, (int, float)) and not isinstance(s, bool):
        a: Any = float(s)
    else:
        a, ops_s = generic_in(s, xp, "s", (), finite=check)
        ops.merge(ops_s)
        try:
            np.broadcast_shapes(tuple(a.shape), tuple(b.shape[:-1]))
        except ValueError:
            raise ValueError(
                f"s and v: batch shapes {shape_str(tuple(a.shape))} and "
                f"{shape_str(tuple(b.shape[:-1]))} do not broadcast"
            ) from None
    return ops.out(ops.stack([a, b[..., 0], b[..., 1], b[..., 2]]), 1)


def foreign_quaternions(x: Any, xp: Any, check: bool, atol: float | None) -> tuple[Any, bool]:
    """:func:`quaternion_data` for an array of another library: quaternions ``(..., 4)``
    (finite if ``check``) or rotation matrices ``(..., 3, 3)`` (:func:`r2q`)."""
    shape = tuple(x.shape)
    if len(shape) >= 2 and shape[-2:] == (3, 3):
        return r2q(x, check=check, atol=atol), True
    if not shape or shape[-1] != 4:
        raise ValueError(
            "q: expected shape (..., 4) (quaternions) or (..., 3, 3) (rotation matrices), "
            f"got shape {shape_str(shape)}"
        )
    a, ops = generic_in(x, xp, "q", (4,), finite=check)
    return own(ops.out(a, 1)), False


def foreign_unit(q: Any, atol: float | None, name: str = "q") -> Any:
    """:func:`check_unit` for an array of another library: refuses (eager) or makes NaN
    (traced) the quaternions whose norm is off 1 by more than the tolerance."""
    from array_api_compat import device

    from .core._generic import GenericOps

    ops = GenericOps(eager_foreign((q,)), q.dtype, device(q), tracing(q))
    tol = generic_tol(ops, atol)
    n2 = q[..., 0] * q[..., 0] + q[..., 1] * q[..., 1] + q[..., 2] * q[..., 2]
    n2 = n2 + q[..., 3] * q[..., 3]
    ops.refuse(n2 == 0.0, f"{name}: expected a unit quaternion, got a zero one")
    ops.refuse(
        ops.abs(ops.sqrt(n2) - 1.0) > tol,
        f"{name}: expected a unit quaternion (| |q| - 1 | <= {tol:g}); normalise "
        "explicitly with Quaternion(q).unit()",
    )
    return ops.out(q, 1)


def _joined(s: object, v: object, check: bool) -> FloatArray:
    """Quaternions ``(s, v)`` from scalar parts ``(...)`` and vector parts ``(..., 3)``."""
    if (xp := eager_other(s, v)) is not None:
        return _foreign_joined(xp, s, v, check)
    a = as_real(s, "s", finite=check)
    b = as_shaped(v, "v", (3,), finite=check)
    try:
        batch = np.broadcast_shapes(a.shape, b.shape[:-1])
    except ValueError:
        raise ValueError(
            f"s and v: batch shapes {shape_str(a.shape)} and {shape_str(b.shape[:-1])} "
            "do not broadcast"
        ) from None
    out = np.empty((*batch, 4), dtype=np.result_type(a, b))
    out[..., 0] = a
    out[..., 1:] = b
    return out


def quaternion_data(
    x: object, v: object, check: bool, atol: float | None
) -> tuple[FloatArray, bool]:
    """A private array ``(..., 4)`` from quaternions, ``(s, v)``, rotations or rotation objects,
    and whether it is unit by construction.

    Rotation matrices ``(..., 3, 3)``, SO3, SE3 and scipy Rotations give :func:`r2q` (``s >= 0``),
    validated as by :func:`~posekit.isrot` if ``check``.
    """
    if v is not None:
        return _joined(x, v, check), False
    if isinstance(x, Quaternion):
        return x.A, x._double_cover
    if isinstance(x, Rotations):  # SO3, SE3: the rotation part
        return r2q(x._rotation(), check=False), True
    if isinstance(x, Batched):
        raise TypeError(
            f"q: expected an array of shape (..., 4) or (..., 3, 3), got a {describe(x)}"
        )
    if is_scipy_rotation(x):
        xyzw = x.as_quat(canonical=True)  # type: ignore[attr-defined]
        return xyzw2q(np.asarray(xyzw, dtype=np.float64)), True
    x1 = stacked(x, Quaternion)
    if (xp := eager_other(x1)) is not None:
        return foreign_quaternions(x1, xp, check, atol)
    a = as_real(x1, "q", finite=False)
    if a.ndim >= 2 and a.shape[-2:] == (3, 3):
        return r2q(a, check=check, atol=atol), True
    if check:
        as_real(a, "q")
    if a.ndim < 1 or a.shape[-1] != 4:
        raise ValueError(
            "q: expected shape (..., 4) (quaternions) or (..., 3, 3) (rotation matrices), "
            f"got shape {shape_str(a.shape)}"
        )
    return owned_copy(a, x), False


class Quaternion(Batched):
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
    _trail = (4,)
    _unit = np.array([1.0, 0.0, 0.0, 0.0])
    _brackets: ClassVar[tuple[str, str]] = ("<", ">")

    @property
    def s(self) -> Any:
        """The scalar part, shape ``(...)`` (a scalar for one quaternion)."""
        a = self._data[..., 0]
        return a[()] if type(a) is np.ndarray else a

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

    def _combine(self, other: Quaternion, op: str, f: Any) -> FloatArray:
        a, b = self._data, other._data
        if f is not qqmul and (type(a) is not np.ndarray or type(b) is not np.ndarray):
            eager_foreign((a, b))  # one library, else TypeError (qqmul says so itself)
        try:
            out: FloatArray = f(a, b)
        except (ValueError, RuntimeError):  # RuntimeError: torch's broadcasting error
            raise ValueError(
                f"{describe(self)} {op} {describe(other)}: batch shapes "
                f"{shape_str(self.shape)} and {shape_str(other.shape)} do not broadcast"
            ) from None
        return out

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
            data = quaternion_data(q, v, check, atol)[0]
        self._hold(data)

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
        if isinstance(other, Quaternion) and type(other) is not type(self):
            return Batched.__eq__(Quaternion._wrap(self._data), Quaternion._wrap(other._data))
        return Batched.__eq__(self, other)

    def isclose(self, other: object, atol: float | None = None) -> Any:
        """Whether each quaternion is within ``atol`` of ``other``'s: ``max |q1 - q2| <= atol``.

        Between a Quaternion and a UnitQuaternion the entries are compared (``q`` and
        ``-q`` differ); between two unit quaternions ``q`` and ``-q`` are one rotation.

        Parameters
        ----------
        other : Quaternion or UnitQuaternion
            Batch shapes broadcast.
        atol : float, optional
            Default 1e-10 (float64) or 1e-5 (float32), as for :meth:`posekit.SO3.isclose`.

        Returns
        -------
        bool or ndarray of bool, shape (...)

        Examples
        --------
        >>> from posekit import Quaternion, UnitQuaternion
        >>> q = UnitQuaternion.Rx(0.3)
        >>> Quaternion(q).isclose(q), Quaternion(-q).isclose(q), (-q).isclose(q)
        (True, False, True)
        """
        if isinstance(other, Quaternion) and type(other) is not type(self):
            plain = Quaternion._wrap(self._data)
            return Batched.isclose(plain, Quaternion._wrap(other._data), atol)
        return Batched.isclose(self, other, atol)

    # -- ring operations --------------------------------------------------------------------

    def __add__(self, other: object) -> Quaternion:
        if not isinstance(other, Quaternion):
            return NotImplemented
        return Quaternion._wrap(self._combine(other, "+", add))

    def __sub__(self, other: object) -> Quaternion:
        if not isinstance(other, Quaternion):
            return NotImplemented
        return Quaternion._wrap(self._combine(other, "-", sub))

    def __neg__(self) -> Quaternion:
        return Quaternion._wrap(-self._data)

    def _scaled(self, k: object) -> Quaternion:
        return Quaternion._wrap(self._data * real_scalar(k, "scale"))

    def __mul__(self, other: Quaternion | float) -> Quaternion:
        """Hamilton product with a (unit) quaternion, or scaling by a real number."""
        if isinstance(other, Quaternion):
            return Quaternion._wrap(self._combine(other, "*", qqmul))
        if real_number(other):
            return self._scaled(other)
        raise TypeError(
            f"{describe(self)} * {describe(other)}: expected a Quaternion, a UnitQuaternion, "
            "a real number" + (" or points (..., 3)" if isinstance(self, Rotations) else "")
        )

    def __rmul__(self, other: object) -> Quaternion:
        if real_number(other):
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

    def unit(self) -> Any:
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
        from .quaternion import UnitQuaternion

        return UnitQuaternion._wrap(qunit(self._data))

    # -- as rotations (unit norm required) --------------------------------------------------

    @property
    def R(self) -> FloatArray:
        """The rotation matrices :func:`~posekit.q2r`, shape ``(..., 3, 3)``, of quaternions of
        unit norm (to within the default tolerance; else a ``ValueError``: use ``q.unit().R``)."""
        check_unit(self._data, qnorm(self._data), None, "q.R")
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
