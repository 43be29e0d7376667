"""Text forms of poses, shared by :func:`trprint`, the classes and the command line."""

from __future__ import annotations

import sys
from collections.abc import Iterable
from typing import Protocol, overload

import numpy as np

from ._checks import as_real, boolean, check_fmt, choice, unit_factor
from ._checks.poses import check_poses, default_atol
from .core.angvec import tr2angvec
from .core.euler import tr2eul
from .core.quaternions import r2q
from .core.rpy import tr2rpy

__all__ = ["trprint"]

ORIENTS = ("rpy/xyz", "rpy/zyx", "eul", "angvec", "quat")


class SupportsWrite(Protocol):
    """What ``file=`` takes: an object with ``write(str)``, as for :func:`print`."""

    def write(self, s: str, /) -> object: ...


class _Stdout:
    """The default of ``file=``: ``sys.stdout`` as it is at the time of the call."""

    def __repr__(self) -> str:
        return "sys.stdout"


STDOUT = _Stdout()


def _fmt(values: Iterable[float], fmt: str) -> str:
    return ", ".join(fmt.format(float(v) + 0.0) for v in values)


def _orientations(R: np.ndarray, orient: str, unit: str, fmt: str) -> list[str]:
    """The orientation text of each of a stack of rotations ``(N, 3, 3)``."""
    u = "deg" if unit == "deg" else "rad"
    if orient == "quat":
        return [f"quat = ({_fmt(q, fmt)})" for q in r2q(R, check=False)]
    if orient == "angvec":
        theta, n = tr2angvec(R, unit=unit, check=False)
        return [
            f"angvec = ({_fmt([t], fmt)} {u} | {_fmt(v, fmt)})"
            for t, v in zip(theta, n, strict=True)
        ]
    if orient == "eul":
        return [f"eul = ({_fmt(x, fmt)}) {u}" for x in tr2eul(R, unit=unit, check=False)]
    angles = tr2rpy(R, order=orient[4:], unit=unit, check=False)
    return [f"{orient} = ({_fmt(x, fmt)}) {u}" for x in angles]


@overload
def trprint(
    T: object,
    orient: str = ...,
    unit: str = ...,
    fmt: str = ...,
    label: str = ...,
    *,
    file: None,
    check: bool = ...,
    atol: float | None = ...,
) -> str: ...


@overload
def trprint(
    T: object,
    orient: str = ...,
    unit: str = ...,
    fmt: str = ...,
    label: str = ...,
    file: SupportsWrite | _Stdout = ...,
    *,
    check: bool = ...,
    atol: float | None = ...,
) -> None: ...


def trprint(
    T: object,
    orient: str = "rpy/xyz",
    unit: str = "rad",
    fmt: str = "{:.4g}",
    label: str = "",
    file: SupportsWrite | _Stdout | None = STDOUT,
    *,
    check: bool = True,
    atol: float | None = None,
) -> str | None:
    """Print a one-line human-readable form of each pose, ``t = (1, 2, 3); rpy/xyz = (...)``.

    As the toolbox's ``trprint``: the text goes to ``file`` (standard output by default),
    and ``file=None`` returns it instead. A 4x4 transform prints its translation and
    orientation, a 3x3 rotation its orientation; a batch gives one line per pose, in C
    order.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4) or (..., 3, 3)
    orient : {"rpy/xyz", "rpy/zyx", "eul", "angvec", "quat"}
        How to write the orientation: roll-pitch-yaw in either order (:func:`tr2rpy`), ZYZ
        Euler angles (:func:`tr2eul`), angle and axis (:func:`tr2angvec`) or the unit
        quaternion ``(s, x, y, z)`` (:func:`r2q`).
    unit : {"rad", "deg"}
        Unit of the angles.
    fmt : str
        Format of each number, for ``str.format``.
    label : str
        Written before each line, followed by a colon and a space; empty for none.
    file : file-like or None
        Where to print (anything with ``write``); ``None`` returns the text instead.
    check : bool
        Refuse matrices that are not rotations or rigid transforms (as :func:`isrot` and
        :func:`ishom`); ``False`` skips the test.
    atol : float, optional
        Tolerance of the test; default 2e-6 (float64) or 1e-4 (float32).

    Returns
    -------
    str or None
        The text (lines joined by newlines) when ``file`` is None, else None.

    Raises
    ------
    ValueError
        For an unknown ``orient`` or ``unit``, a ``fmt`` that does not format a number,
        ``T`` of another shape, or (``check=True``) not a rotation or rigid transform.
    TypeError
        For a ``label`` that is not a string or a ``file`` without ``write``.

    Examples
    --------
    >>> import posekit as pk
    >>> T = pk.transl(1, 2, 3) @ pk.rpy2tr(10, 20, 30, unit="deg")
    >>> pk.trprint(T, unit="deg")
    t = (1, 2, 3); rpy/xyz = (10, 20, 30) deg
    >>> pk.trprint(T, orient="angvec", unit="deg", fmt="{:.3f}", label="T")
    T: t = (1.000, 2.000, 3.000); angvec = (38.630 deg | 0.386, 0.438, 0.812)
    >>> pk.trprint(pk.rotx(90, unit="deg"), orient="quat", file=None)
    'quat = (0.7071, 0.7071, 0, 0)'
    """
    if not isinstance(label, str):
        raise TypeError(f"label: expected a string, got {label!r}")
    if (
        file is not None
        and not isinstance(file, _Stdout)
        and not callable(getattr(file, "write", None))
    ):
        raise TypeError(f"file: expected a file-like object with write() or None, got {file!r}")
    orient = choice(orient, "orient", ORIENTS)
    unit_factor(unit)
    fmt = check_fmt(fmt)
    a = as_real(T, "T", convert_foreign=True)
    if a.ndim < 2 or a.shape[-2:] not in ((3, 3), (4, 4)):
        raise ValueError(f"T: expected shape (..., 4, 4) or (..., 3, 3), got shape {a.shape}")
    tol = default_atol(a, atol)
    if boolean(check, "check"):
        check_poses(a, "T", tol)
    flat = a.reshape(-1, *a.shape[-2:])
    lines = _orientations(flat[:, :3, :3], orient, unit, fmt)
    if a.shape[-1] == 4:
        lines = [f"t = ({_fmt(t, fmt)}); {o}" for t, o in zip(flat[:, :3, 3], lines, strict=True)]
    if label:
        lines = [f"{label}: {line}" for line in lines]
    text = "\n".join(lines)
    if file is None:
        return text
    out = sys.stdout if isinstance(file, _Stdout) else file
    if text:
        out.write(text + "\n")
    return None
