"""The shared base of SO3 and SE3: a batch of matrices, ``(..., 3, 3)`` or ``(..., 4, 4)``.

:class:`MatrixPose` holds what the two classes share (construction from matrices, the
product and the action on points, the Lie group maps, interpolation, means, printing,
plotting); each class states its own layout and constructors.
"""

from __future__ import annotations

from typing import Any, ClassVar, TypeVar, overload

import numpy as np

from .._checks import FloatArray, as_shaped, describe, shape_str
from .._checks.poses import check_rotations, check_transforms, fast_tol, single_pose_ok
from .._rotations import (
    POINTS,
    Rotations,
    interp_ends,
    operand_error,
    other_array,
    overflow_error,
    points_error,
)
from ..core import _kernels
from ..core._ops import eager_foreign, eager_other, generic_in
from ..core.average import angdist, trmean
from ..core.interp import trinterp
from ..core.lie import tr2adjoint, trexp, trlog
from ..core.rotations import generic_rotation_in, generic_tol, trnorm
from ..core.transforms import homtrans
from ..printing import trprint
from . import (
    Batched,
    batch_broadcast,
    own,
    owned_copy,
)

#: Below this many entries (at least 9 per pose) a batch product cannot take a kernel.
_KERNEL_SIZE = 9 * _kernels.THRESHOLD

__all__ = ["MatrixPose", "matrix_data"]

_M = TypeVar("_M", bound="MatrixPose")
_new = object.__new__
_F64 = np.dtype(np.float64)
_ND = np.ndarray
_CONVERT = "SO3(q), SE3(R, t), SE3(q, t), T.SO3(), R.UnitQuaternion(), T.UnitQuaternion()"


#: The validation :func:`single_pose_ok` stands for, on floats, per matrix shape.
_SINGLE_CHECK = {(3, 3): check_rotations, (4, 4): check_transforms}


def _single_ok(x: FloatArray, atol: object) -> bool:
    """Whether one float64 rotation or transform passes its check to within ``atol`` (a
    False leaves it to the validation, which says why)."""
    tol = fast_tol(atol)
    return tol is not None and single_pose_ok(x.ravel().tolist(), tol)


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
    if type(x) is np.ndarray and x.dtype is _F64:
        if not check and x.shape[-2:] == trail:
            return x.copy()
        if x.shape == trail and validate is _SINGLE_CHECK.get(trail) and _single_ok(x, atol):
            return x.copy()
    if isinstance(x, Batched):
        raise TypeError(
            f"{name}: expected an array of shape (..., {trail[0]}, {trail[1]}), got a "
            f"{describe(x)}; convert between classes with {_CONVERT}"
        )
    if type(x) is not _ND and (xp := eager_other(x)) is not None:
        return foreign_matrices(x, xp, name, trail, check, atol)
    a = as_shaped(x, name, trail, finite=check)
    if check:
        validate(a, name, atol)
    return owned_copy(a, x)


def foreign_matrices(
    x: Any, xp: Any, name: str, trail: tuple[int, int], check: bool, atol: float | None
) -> Any:
    """:func:`matrix_data` for an array of another library (namespace ``xp``): the shape
    and dtype always checked; with ``check``, rotations (``trail`` (3, 3)) or rigid
    transforms ((4, 4)) refused as by the core (eager: ``ValueError``; traced: NaN)."""
    shape = tuple(getattr(x, "shape", ()))
    if len(shape) < 2 or shape[-2:] != trail:
        want = f"(..., {trail[0]}, {trail[1]})"
        raise ValueError(f"{name}: expected shape {want}, got shape {shape_str(shape)}")
    if not check:
        a, _ = generic_in(x, xp, name, trail, finite=False)
        return own(a)
    _, ops, a = generic_rotation_in(xp, x, name, True, atol)
    if trail == (4, 4):
        tol = generic_tol(ops, atol)
        b = [ops.abs(a[..., 3, k]) for k in range(3)] + [ops.abs(a[..., 3, 3] - 1.0)]
        worst = ops.maximum(ops.maximum(b[0], b[1]), ops.maximum(b[2], b[3]))
        ops.refuse(
            worst > tol,
            f"{name}: expected a rigid transform with bottom row (0, 0, 0, 1) to within {tol:g}",
        )
    return own(ops.out(a, 2))


def foreign_product(a: Any, b: Any, left: Batched, right: Batched) -> Any:
    """``a @ b`` for the arrays of another library (both of one library: else TypeError)."""
    eager_foreign((a, b))
    name = type(left).__name__
    batch_broadcast(a, b, 2, f"{name} * {name}", left.shape, right.shape)
    return a @ b


class MatrixPose(Rotations):
    """What SO3 and SE3 share: the rotation part, composition, points, the Lie group
    (exponential coordinates, interpolation, means), text and plots.

    ``_dof`` is the dimension of the tangent space: rotation vectors (3) or twists (6).
    """

    __slots__ = ()
    _dof: ClassVar[int]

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
            if type(a) is not _ND or type(b) is not _ND:
                return cls._wrap(foreign_product(a, b, self, other))
            if a.ndim == 2 and b.ndim == 2:
                out = a.dot(b)  # the BLAS product of a @ b, at half of matmul's overhead
            elif a.size >= _KERNEL_SIZE and (k := _kernels.compose(a, b)) is not None:
                # SO3 and SE3 batches of THRESHOLD poses or more, compiled (posekit[fast])
                out = k
            else:
                try:
                    out = a @ b
                except ValueError:
                    raise ValueError(
                        f"{cls.__name__} * {cls.__name__}: batch shapes {shape_str(self.shape)} "
                        f"and {shape_str(other.shape)} do not broadcast"
                    ) from None
            out.setflags(write=False)
            obj = _new(cls)
            obj._data = out
            return obj
        if isinstance(other, POINTS) or other_array(other):
            try:
                return homtrans(self._data, other)
            except ValueError as exc:
                raise points_error(exc, other) from None
            except OverflowError:
                raise overflow_error("points") from None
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

    # -- the Lie group ------------------------------------------------------------------------

    @classmethod
    def _tangent_error(cls, x: object) -> Exception:
        """The error for an ``x`` that is not a tangent vector of the group or its matrix."""
        n = cls._trail[-1]
        shapes = f"(..., {cls._dof}) or (..., {n}, {n})"
        if isinstance(x, Batched):
            return TypeError(
                f"x: expected an array of shape {shapes}, got a {describe(x)} "
                "(a Twist3 maps to SE3 with tw.exp())"
            )
        shape = getattr(x, "shape", None)
        got = shape_str(tuple(shape) if shape is not None else np.shape(x))  # type: ignore[call-overload]
        return ValueError(f"x: expected shape {shapes} for {cls.__name__}, got shape {got}")

    @classmethod
    def Exp(cls: type[_M], x: object) -> _M:
        """The exponential map: from exponential coordinates (:func:`~posekit.trexp`).

        SO3: ``exp([ω]x) = I + A [ω]x + B [ω]x²`` for rotation vectors ``ω = θ n``. SE3:
        ``exp(skewa(ξ)) = [[exp([ω]x), V v], [0, 1]]`` for twists ``ξ = (v, ω)``,
        translation part first.

        Parameters
        ----------
        x : array_like
            SO3: rotation vectors, shape (..., 3), or their skew matrices (..., 3, 3).
            SE3: twists, shape (..., 6), or their se(3) matrices (..., 4, 4). As for
            :func:`~posekit.trexp`, the trailing shape decides: an (N, 3, 3) array reads
            as N skew matrices, so an (N, 3) grid of rotation vectors goes in as
            ``w[..., None, :]`` and comes out with ``[..., 0]``.

        Returns
        -------
        SO3 or SE3, batch shape (...)

        Raises
        ------
        ValueError
            For a shape of the other group, a matrix that is not skew-symmetric, an se(3)
            matrix whose bottom row is not zero, or non-finite entries.
        TypeError
            For a pose or twist object (a Twist3 maps to SE3 with ``tw.exp()``).

        Examples
        --------
        >>> from posekit import SE3, SO3
        >>> SO3.Exp([0, 0, 0.3]).isclose(SO3.Rz(0.3))
        True
        >>> SE3.Exp([1, 2, 3, 0, 0, 0]) == SE3.Trans(1, 2, 3)
        True
        """
        if isinstance(x, Batched):
            raise cls._tangent_error(x)
        out = trexp(x)
        if out.shape[-1] != cls._trail[-1]:
            raise cls._tangent_error(x)
        return cls._wrap(out)

    def log(self, twist: bool = False) -> FloatArray:
        """The logarithm, the inverse of :meth:`Exp` (:func:`~posekit.trlog`).

        As the core: the matrix form by default, ``[ω]x`` (SO3) or ``skewa(ξ)`` (SE3), and
        the vectors ω or ``ξ = (v, ω)`` with ``twist=True``; ``|ω| = θ ∈ [0, π]``, exact to
        rounding near 0 and π. ``Twist3(T)`` wraps the twists of an SE3.

        Parameters
        ----------
        twist : bool
            Return the vector form instead of the matrix.

        Returns
        -------
        ndarray, shape (..., 3, 3) or (..., 4, 4); with ``twist``, (..., 3) or (..., 6)

        Examples
        --------
        >>> from posekit import SE3, SO3
        >>> SO3.Rx(0.3).log(twist=True)
        array([0.3, 0. , 0. ])
        >>> SE3.Trans(1, 2, 3).log(twist=True)
        array([1., 2., 3., 0., 0., 0.])
        """
        return trlog(self._data, twist, check=False)

    def interp(self: _M, other: object = None, s: object = None, *, n: int | None = None) -> _M:
        """Interpolate along the geodesic: rotation by slerp, translation linearly.

        ``T(s) = [[R0 (R0ᵀ R1)^s, (1 - s) t0 + s t1], [0, 1]]`` (:func:`~posekit.trinterp`),
        exactly ``self`` at ``s = 0`` and ``other`` at ``s = 1``. ``interp(s)`` with one
        argument goes from the identity to ``self``. The toolbox's number of steps is
        ``n=``: ``interp(other, n=5)`` gives 5 poses from ``self`` to ``other`` inclusive,
        ``s = linspace(0, 1, n)``; an integer ``s > 1`` is an error, not a fraction.

        Parameters
        ----------
        other : SO3 or SE3, the class of ``self``
            The end; batch shapes broadcast.
        s : float or array_like, shape (...)
            Fraction of the way; broadcasts against the batch shape (one pose and ``s`` of
            shape (50,) give 50 poses; for every ``s`` against every pose pass
            ``s[..., None]``). Float values outside [0, 1] extrapolate along the geodesic.
        n : int, optional
            Instead of ``s``: the number of poses, ``s = linspace(0, 1, n)``.

        Returns
        -------
        SO3 or SE3, batch shape broadcast(s, self, other)

        Raises
        ------
        TypeError
            For ``other`` of another class, a pose alone without ``s`` or ``n``, or both.
        ValueError
            For batch shapes that do not broadcast, non-finite ``s``, an integer ``s > 1``
            (pass ``n=`` or ``np.linspace(0, 1, n)``) or an ``n`` that is not positive.

        Examples
        --------
        >>> import numpy as np
        >>> from posekit import SE3
        >>> T = SE3.Trans(2, 0, 0) * SE3.Rz(1.0)
        >>> SE3().interp(T, 0.5).isclose(SE3.Trans(1, 0, 0) * SE3.Rz(0.5))
        True
        >>> T.interp(np.linspace(0, 1, 5)).shape
        (5,)
        >>> bool(all(SE3().interp(T, n=5) == SE3().interp(T, np.linspace(0, 1, 5))))
        True
        """
        a, b, t = interp_ends(self, other, s, n)
        return type(self)._wrap(trinterp(a, b, t))

    def mean(self: _M, weights: object = None, axis: int | None = None) -> _M:
        """The mean over the batch: chordal L2 for the rotation, arithmetic for translation.

        ``R̄ = argmin Σ wᵢ |R - Rᵢ|²_F``, ``t̄ = Σ wᵢ tᵢ / Σ wᵢ`` (:func:`~posekit.trmean`).

        Parameters
        ----------
        weights : array_like, optional
            Non-negative, broadcastable to the batch shape.
        axis : int, optional
            The batch axis to average over; None averages over all of them.

        Returns
        -------
        SO3 or SE3, batch shape () or the batch shape without ``axis``

        Raises
        ------
        ValueError
            For bad weights or axis, or a mean that is not unique (rotations spread
            symmetrically, e.g. two half turns apart).
        TypeError
            For an axis that is not an int.

        Examples
        --------
        >>> from posekit import SO3
        >>> SO3.Rz([0.1, 0.3, 0.5]).mean().isclose(SO3.Rz(0.3))
        True
        """
        return type(self)._wrap(trmean(self._data, weights, axis))

    def angle(self, other: object, unit: str = "rad") -> Any:
        """The angle of the rotation between them, in ``[0, π]`` (:func:`~posekit.angdist`).

        The angle of ``R1ᵀ R2``; an SE3 compares its rotation parts only.

        Parameters
        ----------
        other : SO3 or SE3, the class of ``self``
            Batch shapes broadcast.
        unit : {"rad", "deg"}

        Returns
        -------
        float or ndarray, shape (...)

        Examples
        --------
        >>> from posekit import SE3
        >>> round(float(SE3.Rx(0.1).angle(SE3.Trans(1, 2, 3) * SE3.Rx(0.4))), 15)
        0.3
        """
        a, b = self._pair(other, "angle")
        return angdist(a, b, unit)

    def Ad(self) -> FloatArray:
        """The adjoint, for twists ordered ``(v, ω)`` (:func:`~posekit.tr2adjoint`).

        SE3: ``Ad(T) = [[R, [t]x R], [0, R]]``, so that ``T exp(ξ) T⁻¹ = exp(Ad(T) ξ)``;
        SO3: R itself.

        Returns
        -------
        ndarray, shape (..., 6, 6) (SE3) or (..., 3, 3) (SO3)

        Examples
        --------
        >>> import numpy as np
        >>> from posekit import SE3
        >>> T, xi = SE3.Rand(rng=0), np.array([0.1, 0.2, 0.3, 0.3, 0.2, 0.1])
        >>> (T * SE3.Exp(xi) * T.inv()).isclose(SE3.Exp(T.Ad() @ xi))
        True
        """
        return tr2adjoint(self._data)

    # -- text and plots -------------------------------------------------------------------

    def _str_lines(self, flat: FloatArray) -> list[str]:
        return trprint(flat, file=None, check=False).split("\n")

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
        from ..plot import trplot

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
        from ..plot import tranimate

        return tranimate(self._data, **kwargs)
