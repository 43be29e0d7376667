"""Twist3: twists of SE(3), the tangent vectors ``(v, ω)`` of rigid motions, as screws.

Glossary
--------
twist
    ``S = (v, ω)``, translation part first (the toolbox's ``Twist3``, Lynch & Park), one
    array ``(..., 6)``; its se(3) matrix is ``skewa(S) = [[ [ω]x, v ], [0, 0]]`` and its
    exponential the rigid motion ``exp(skewa(S))`` (:func:`~posekit.trexp`).
screw
    A unit revolute twist about the line through the point q along the unit direction ŵ,
    with pitch h (translation per radian along the line), is ``(q × ŵ + h ŵ, ŵ)``; a unit
    prismatic twist along v̂ is ``(v̂, 0)``. ``exp(θ S)`` turns by θ about the line and
    slides by ``h θ`` along it (or slides by θ along v̂).
screw parameters
    ``θ = |ω|`` (``|v|`` where ω = 0), ``pitch = ω·v / |ω|²`` (infinite where ω = 0) and
    the pole ``ω × v / |ω|²``, the point of the screw axis nearest the origin (the origin
    where ω = 0).
change of frame
    ``T exp(S) T⁻¹ = exp(Ad(T) S)``: :meth:`Twist3.transform` moves the screw by T.
not a group
    Twists form a vector space, not a group under composition: ``*`` and ``@`` are not
    defined. Compose their exponentials, ``tw1.exp() * tw2.exp()``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._checks import (
    FAST_SCALARS,
    FloatArray,
    as_real,
    as_shaped,
    broadcast_shapes,
    describe,
    raise_where,
    shape_str,
)
from ._checks.poses import check_se3
from ._pose import Batched, own, owned_copy, real_scalar
from .core._ops import eager_other, generic_in, tracing
from .core.lie import screw2tw, tr2adjoint, trexp, trjacl, trjacr, trlog, tw2screw
from .core.rotations import skewa, vexa
from .se3 import SE3

__all__ = ["Twist3"]


def _joined(v: FloatArray, w: FloatArray, names: tuple[str, str]) -> FloatArray:
    """Twists ``(v, ω)`` from the broadcast parts, shape ``(batch, 6)``."""
    batch = broadcast_shapes(v.shape[:-1], w.shape[:-1], names)
    out = np.empty((*batch, 6), dtype=np.result_type(v, w))
    out[..., :3] = v
    out[..., 3:] = w
    return out


def _foreign_twists(x: Any, xp: Any) -> Any:
    """:func:`_twist_data` for an array of another library (namespace ``xp``)."""
    shape = tuple(x.shape)
    if len(shape) >= 1 and shape[-1] == 6:
        a, ops = generic_in(x, xp, "S", (6,))
        return own(ops.out(a, 1))
    if len(shape) >= 2 and shape[-2:] == (4, 4):
        a, ops = generic_in(x, xp, "S", (4, 4))
        bottom = xp.max(xp.abs(a[..., 3, :]), axis=-1)
        ops.refuse(bottom > 0.0, "S: expected an se(3) matrix with bottom row (0, 0, 0, 0)")
        W = a[..., :3, :3]
        big = ops.maximum(xp.max(xp.abs(W), axis=(-2, -1)), 1.0)
        tol = (1e-4 if xp.finfo(a.dtype).bits == 32 else 2e-6) * big
        ops.refuse(
            xp.max(xp.abs(W + W.mT), axis=(-2, -1)) > tol,
            "S: expected an se(3) matrix whose upper-left 3x3 block is skew-symmetric",
        )
        return ops.out(vexa(a), 1)
    raise ValueError(
        "S: expected shape (..., 6) (twists) or (..., 4, 4) (se(3) matrices), got shape "
        f"{shape_str(shape)}"
    )


def _foreign_parts(xp: Any, v: object, w: object) -> Any:
    """Twists ``(v, ω)`` from parts of another library's arrays, shape ``(batch, 6)``."""
    a, ops = generic_in(v, xp, "v", (3,))
    b, ops_w = generic_in(w, xp, "w", (3,))
    ops.merge(ops_w)
    broadcast_shapes(tuple(a.shape[:-1]), tuple(b.shape[:-1]), ("v", "w"))
    return ops.out(ops.stack([a[..., k] for k in range(3)] + [b[..., k] for k in range(3)]), 1)


def _twist_data(x: object) -> FloatArray:
    """A private copy of twists from vectors ``(..., 6)`` or se(3) matrices ``(..., 4, 4)``."""
    if (xp := eager_other(x)) is not None:
        return _foreign_twists(x, xp)
    a = as_real(x, "S")
    if a.ndim >= 1 and a.shape[-1] == 6:
        return owned_copy(a, x)
    if a.ndim >= 2 and a.shape[-2:] == (4, 4):
        check_se3(a)
        return vexa(a)
    raise ValueError(
        "S: expected shape (..., 6) (twists) or (..., 4, 4) (se(3) matrices), got shape "
        f"{shape_str(a.shape)}"
    )


class Twist3(Batched):
    """Twists of SE(3), ``S = (v, ω)``: an immutable batch of 6-vectors ``(..., 6)``.

    Parameters
    ----------
    S : array_like, shape (..., 6) or (..., 4, 4), or Twist3 or SE3, optional
        Twists ``(v, ω)``, their se(3) matrices ``skewa(S)``, or rigid motions whose
        logarithm to take (:func:`~posekit.trlog`); none gives the zero twist.
    w : array_like, shape (..., 3), optional
        With it, ``Twist3(v, w)`` joins the translation and rotation parts; their batch
        shapes broadcast.

    Raises
    ------
    ValueError
        For a wrong shape, non-finite entries, or a matrix that is not in se(3).
    TypeError
        For another pose class (an SO3 has no twist; use ``SE3(R)``).

    Examples
    --------
    >>> from posekit import SE3, Twist3
    >>> tw = Twist3.UnitRevolute([0, 0, 1], [1, 0, 0])
    >>> print(tw)
    (0, -1, 0; 0, 0, 1)
    >>> tw.pole + 0.0, float(tw.pitch)
    (array([1., 0., 0.]), 0.0)
    >>> (tw.exp(1.5708) * [2, 0, 0]).round(4) + 0.0
    array([1., 1., 0.])
    >>> T = SE3.Trans(1, 2, 3) * SE3.Rx(0.3)
    >>> Twist3(T).exp().isclose(T)
    True
    """

    __slots__ = ()
    _trail = (6,)
    _unit = np.zeros(6)

    def __init__(self, S: object = None, w: object = None, /) -> None:
        data: FloatArray
        if w is not None and (xp := eager_other(S, w)) is not None:
            data = _foreign_parts(xp, S, w)
        elif w is not None:
            data = _joined(as_shaped(S, "v", (3,)), as_shaped(w, "w", (3,)), ("v", "w"))
        elif S is None:
            data = self._unit.copy()
        elif isinstance(S, Twist3):
            data = S.A
        elif isinstance(S, SE3):
            data = trlog(S.A, twist=True, check=False)
        elif isinstance(S, Batched):
            raise TypeError(
                f"S: expected an array of shape (..., 6) or (..., 4, 4), a Twist3 or an SE3, "
                f"got a {describe(S)}"
            )
        else:
            data = _twist_data(S)
        self._hold(data)

    # -- screws ---------------------------------------------------------------------------

    @classmethod
    def UnitRevolute(cls, a: object, q: object, pitch: object = 0.0) -> Twist3:
        """The unit twist of a screw along ``a`` through the point ``q``: ``(q × â + h â, â)``.

        Parameters
        ----------
        a : array_like, shape (..., 3)
            Direction of the screw axis, any non-zero length.
        q : array_like, shape (..., 3)
            A point on the axis.
        pitch : float or array_like, shape (...)
            Translation along the axis per radian of rotation; 0 for a pure rotation.

        Returns
        -------
        Twist3, the broadcast batch shape of a, q and pitch

        Raises
        ------
        ValueError
            For a zero direction, wrong shapes or batch shapes that do not broadcast.

        Examples
        --------
        >>> from posekit import SE3, Twist3
        >>> tw = Twist3.UnitRevolute([0, 0, 1], [0, 0, 0], pitch=0.5)
        >>> tw.S
        array([0. , 0. , 0.5, 0. , 0. , 1. ])
        >>> tw.exp(2.0).isclose(SE3.Trans(0, 0, 1) * SE3.Rz(2.0))
        True
        """
        # finite here: a prismatic twist is UnitPrismatic (a check only: any library)
        as_real(pitch, "pitch", convert_foreign=True)
        return cls._wrap(screw2tw(a, q, pitch))

    @classmethod
    def UnitPrismatic(cls, a: object) -> Twist3:
        """The unit twist of a translation along ``a``: ``(â, 0)``.

        Parameters
        ----------
        a : array_like, shape (..., 3)
            Direction of motion, any non-zero length.

        Returns
        -------
        Twist3, batch shape (...)

        Raises
        ------
        ValueError
            For a zero direction or a wrong shape.

        Examples
        --------
        >>> from posekit import SE3, Twist3
        >>> Twist3.UnitPrismatic([0, 2, 0]).exp(3.0) == SE3.Trans(0, 3, 0)
        True
        """
        return cls._wrap(screw2tw(a, pitch=np.inf))

    # -- parts and screw parameters -------------------------------------------------------

    @property
    def S(self) -> FloatArray:
        """The twists ``(v, ω)``, shape ``(..., 6)`` (read-only)."""
        return self._data

    @property
    def v(self) -> FloatArray:
        """The translation parts, shape ``(..., 3)``."""
        return self._data[..., :3]

    @property
    def w(self) -> FloatArray:
        """The rotation parts ω, shape ``(..., 3)``."""
        return self._data[..., 3:]

    @property
    def theta(self) -> Any:
        """The magnitudes: ``|ω|``, or ``|v|`` where ω = 0; shape ``(...)``."""
        return tw2screw(self._data)[0]

    @property
    def pitch(self) -> Any:
        """The pitches ``ω·v / |ω|²``, infinite where ω = 0 (a translation); shape ``(...)``."""
        return tw2screw(self._data)[1]

    @property
    def pole(self) -> FloatArray:
        """The points ``ω × v / |ω|²`` of the axes nearest the origin (0 where ω = 0), (..., 3)."""
        return tw2screw(self._data)[2]

    def unit(self) -> Twist3:
        """The unit twists ``S / θ`` (:attr:`theta`), so that ``S = θ unit(S)``.

        Returns
        -------
        Twist3, same batch shape

        Raises
        ------
        ValueError
            For a zero twist.

        Examples
        --------
        >>> from posekit import Twist3
        >>> Twist3([0, 0, 2, 0, 0, 4]).unit().S
        array([0. , 0. , 0.5, 0. , 0. , 1. ])
        """
        theta = self.theta
        if (xp := eager_other(theta)) is not None:  # another library: eager refusal, NaN if traced
            if not tracing(theta) and bool(xp.any(theta == 0.0)):
                raise ValueError("S: the zero twist has no unit twist")
            return Twist3._wrap(self._data / theta[..., None])
        theta = np.asarray(theta)
        raise_where(theta == 0.0, "S: the zero twist has no unit twist")
        return Twist3._wrap(self._data / theta[..., None])

    # -- maps -----------------------------------------------------------------------------

    def se3(self) -> FloatArray:
        """The se(3) matrices ``[[ [ω]x, v ], [0, 0]]`` (:func:`~posekit.skewa`).

        Returns
        -------
        ndarray, shape (..., 4, 4)

        Examples
        --------
        >>> from posekit import Twist3
        >>> Twist3([1, 2, 3, 0, 0, 0]).se3()[:3, 3]
        array([1., 2., 3.])
        """
        return skewa(self._data)

    def exp(self, theta: object = None) -> SE3:
        """The rigid motions ``exp(skewa(θ S))`` (:func:`~posekit.trexp`); ``θ = 1`` if omitted.

        Parameters
        ----------
        theta : float or array_like, shape (...), optional
            Multiplies the twists; broadcasts against the batch shape (one twist and θ of
            shape (50,) give 50 motions along the screw).

        Returns
        -------
        SE3, batch shape broadcast(theta, self)

        Raises
        ------
        ValueError
            For non-finite theta or batch shapes that do not broadcast.

        Examples
        --------
        >>> import numpy as np
        >>> from posekit import SE3, Twist3
        >>> Twist3.UnitRevolute([1, 0, 0], [0, 0, 0]).exp(np.linspace(0, 1, 3)).isclose(
        ...     SE3.Rx([0, 0.5, 1]))
        array([ True,  True,  True])
        """
        if theta is None:
            return SE3._wrap(trexp(self._data))
        if type(theta) in FAST_SCALARS:
            return SE3._wrap(trexp(real_scalar(theta, "theta") * self._data))
        if eager_other(theta, self._data) is not None:  # another library's (mixing: TypeError)
            return SE3._wrap(trexp(theta[..., None] * self._data))  # type: ignore[index]
        t = as_real(theta, "theta")
        broadcast_shapes(t.shape, self.shape, ("theta", "the twists"))
        return SE3._wrap(trexp(t[..., None] * self._data))

    def transform(self, T: SE3) -> Twist3:
        """The twists moved by the rigid motions T: ``Ad(T) S``, ``exp(Ad(T) S) = T exp(S) T⁻¹``.

        A twist expressed in frame B becomes the same screw expressed in frame A for
        ``T = ᴬTʙ`` (:func:`~posekit.tr2adjoint`).

        Parameters
        ----------
        T : SE3
            Batch shapes broadcast.

        Returns
        -------
        Twist3, batch shape broadcast(T, self)

        Raises
        ------
        TypeError
            For a T that is not an SE3.
        ValueError
            For batch shapes that do not broadcast.

        Examples
        --------
        >>> from posekit import SE3, Twist3
        >>> tw = Twist3.UnitRevolute([0, 0, 1], [0, 0, 0]).transform(SE3.Trans(1, 0, 0))
        >>> tw.pole + 0.0
        array([1., 0., 0.])
        """
        if not isinstance(T, SE3):
            raise TypeError(f"T: expected an SE3, got {describe(T)}")
        broadcast_shapes(T.shape, self.shape, ("T", "the twists"))
        return Twist3._wrap((tr2adjoint(T.A) @ self._data[..., None])[..., 0])

    def jacl(self, inv: bool = False) -> FloatArray:
        """The left Jacobians of SE(3) at the twists, or their inverses (:func:`~posekit.trjacl`).

        ``exp(S + δ) ≈ exp(J_l(S) δ) exp(S)``, ``J_l = [[J_l(ω), Q(v, ω)], [0, J_l(ω)]]``.

        Parameters
        ----------
        inv : bool
            Return the inverse Jacobians.

        Returns
        -------
        ndarray, shape (..., 6, 6)

        Examples
        --------
        >>> import numpy as np
        >>> from posekit import Twist3
        >>> tw = Twist3([0.1, 0.2, 0.3, 0.3, -0.2, 0.1])
        >>> bool(np.allclose(tw.jacl() @ tw.jacl(inv=True), np.eye(6), atol=1e-15))
        True
        """
        return trjacl(self._data, inv)

    def jacr(self, inv: bool = False) -> FloatArray:
        """The right Jacobians at the twists, or their inverses (:func:`~posekit.trjacr`).

        ``exp(S + δ) ≈ exp(S) exp(J_r(S) δ)``, ``J_r(S) = J_l(-S)``.

        Parameters
        ----------
        inv : bool
            Return the inverse Jacobians.

        Returns
        -------
        ndarray, shape (..., 6, 6)

        Examples
        --------
        >>> import numpy as np
        >>> from posekit import Twist3
        >>> tw = Twist3([0.1, 0.2, 0.3, 0.3, -0.2, 0.1])
        >>> bool(np.allclose(tw.jacr(), Twist3(-tw.S).jacl(), atol=1e-16))
        True
        """
        return trjacr(self._data, inv)

    # -- text -----------------------------------------------------------------------------

    def _line(self, x: list[float]) -> str:
        v, w = (", ".join(f"{c + 0.0:.4g}" for c in part) for part in (x[:3], x[3:]))
        return f"({v}; {w})"

    def _str_single(self) -> str:
        return self._line(self._data.tolist())

    def _str_lines(self, flat: FloatArray) -> list[str]:
        return [self._line(x) for x in flat.tolist()]
