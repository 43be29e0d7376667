"""The report of ``posekit show``: every representation of a pose, as text or JSON.

Values go into a JSON-ready dict (:func:`report`); :func:`text` lays it out in aligned
columns, :func:`as_json` one key per line. The matrix and the translation are printed with
``DIGITS`` significant digits, so that the printed matrix read back (``posekit show matrix
-``) is a rotation to ~1e-9, well within the default tolerance ``ATOL``; angles with six.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ._checks import FloatArray, unit_factor
from ._checks.poses import ATOL64, rotation_error
from .core.angvec import tr2angvec
from .core.euler import lock_tol, tr2eul
from .core.lie import trlog
from .core.quaternions import q2xyzw, r2q
from .core.rotations import isrot, trnorm
from .core.rpy import tr2rpy
from .core.transforms import t2r

__all__ = ["ATOL", "DIGITS", "NEAR", "as_json", "num", "report", "text"]

#: A representation is reported "near" a singularity within this many radians of it.
NEAR = 1e-6
#: Default of ``--atol``: a ``matrix`` is a rotation when ``|RᵀR - I| <= ATOL`` elementwise
#: and ``det R > 0``: the library's default validity tolerance for float64.
ATOL = ATOL64
#: Significant digits of the printed matrix and translation (six can miss 1e-6 in RᵀR).
DIGITS = 9

_AT = lock_tol(np.float64)


def num(x: float, digits: int = 6, noise: float = 1e-14) -> str:
    """``x`` to ``digits`` significant digits; rounding noise below ``noise`` prints as 0."""
    v = float(x) + 0.0
    return "0" if abs(v) < noise else f"{v:.{digits}g}"


def _angle(d: float, unit: str) -> str:
    return f"{num(d / unit_factor(unit))} {unit}"


def _lock_note(label: str, d: float, at: str, what: str, unit: str) -> list[str]:
    """The note for ``label`` at distance ``d`` (rad) from gimbal lock at ``at``."""
    outer = "phi and psi" if label == "eul" else "roll and yaw"
    if d <= _AT:
        return [f"{label}: at gimbal lock ({at}): {what}; {outer.split()[0]} = 0"]
    if d <= NEAR:
        return [
            f"{label}: near gimbal lock, {_angle(d, unit)} from {at}: {outer} are ill-conditioned"
        ]
    return []


def _notes(T: FloatArray, unit: str) -> list[str]:
    """Where the pose is at or near a singularity of a representation."""
    theta = abs(float(tr2eul(T)[1]))
    at = "theta = 0" if theta <= math.pi / 2 else "theta = 180 deg"
    what = "only phi + psi" if theta <= math.pi / 2 else "only phi - psi"
    notes = _lock_note("eul", min(theta, math.pi - theta), at, f"{what} is determined", unit)
    for order in ("xyz", "zyx"):
        pitch = float(tr2rpy(T, order=order)[1])
        at = f"pitch = {'+' if pitch > 0 else '-'}90 deg"
        what = "only a combination of roll and yaw is determined"
        notes += _lock_note(f"rpy {order}", math.pi / 2 - abs(pitch), at, what, unit)
    angle = float(tr2angvec(T)[0])
    if angle == 0.0:
        notes.append("angvec: the identity: the axis is undetermined (given as 0 0 0)")
    elif angle <= NEAR:
        notes.append(
            f"angvec: near the identity (angle {_angle(angle, unit)}): the axis is ill-conditioned"
        )
    if math.pi - angle <= _AT:
        notes.append(
            "angvec: at 180 deg: the axis sign is arbitrary (n and -n give the same rotation), "
            "and so is the quaternion's (s = 0)"
        )
    elif math.pi - angle <= NEAR:
        notes.append(
            f"angvec: near 180 deg ({_angle(math.pi - angle, unit)} from it): nearby poses "
            "have the opposite axis"
        )
    return notes


def _readable(T: FloatArray, atol: float, notes: list[str]) -> FloatArray:
    """T, or its nearest pose when --atol let in a rotation the readers would refuse."""
    if isrot(T[:3, :3], ATOL):
        return T
    err = float(rotation_error(T[:3, :3])[0])
    notes.append(
        f"matrix: max |R^T R - I| = {err:.2g} is within --atol {atol:g} but not {ATOL:g}: "
        "the angles and the quaternion are those of the nearest rotation"
    )
    return trnorm(T)


def report(T: FloatArray, pose: str, unit: str, atol: float, notes: list[str]) -> dict[str, Any]:
    """Every representation of T, as JSON-ready values.

    Parameters
    ----------
    T : ndarray, shape (4, 4)
        The pose.
    pose : str
        The chain as the user wrote it.
    unit : {"rad", "deg"}
        Unit of the angles.
    atol : float
        The tolerance T's rotation was accepted with; beyond ``ATOL`` the angles are those
        of the nearest rotation, with a note.
    notes : list of str
        Notes of the terms; the singularities of T are added after them.

    Returns
    -------
    dict
        ``pose``, ``units``, ``matrix``, ``translation``, ``eul``, ``eul_flip``,
        ``rpy_xyz``, ``rpy_zyx``, ``angvec``, ``rotvec``, ``quat_sxyz``, ``quat_xyzw``,
        ``notes``.

    Examples
    --------
    >>> import posekit as pk
    >>> r = report(pk.transl(1e6, 0, 0) @ pk.trotz(30, unit="deg"), "...", "deg", ATOL, [])
    >>> r["notes"][0]
    'eul: at gimbal lock (theta = 0): only phi + psi is determined; phi = 0'
    >>> print(text(r).splitlines()[2])
    matrix      0.866025404        -0.5           0     1000000
    """
    matrix, T = T, _readable(T, atol, notes)
    angle, axis = tr2angvec(T, unit=unit)
    q = r2q(T)

    def floats(a: Any) -> Any:
        return (np.asarray(a, dtype=float) + 0.0).tolist()

    return {
        "pose": pose,
        "units": {"angle": unit},
        "matrix": floats(matrix),
        "translation": floats(matrix[:3, 3]),
        "eul": floats(tr2eul(T, unit=unit)),
        "eul_flip": floats(tr2eul(T, flip=True, unit=unit)),
        "rpy_xyz": floats(tr2rpy(T, order="xyz", unit=unit)),
        "rpy_zyx": floats(tr2rpy(T, order="zyx", unit=unit)),
        "angvec": {"angle": floats(angle), "axis": floats(axis)},
        "rotvec": floats(trlog(t2r(T), twist=True) / unit_factor(unit)),
        "quat_sxyz": floats(q),
        "quat_xyzw": floats(q2xyzw(q)),
        "notes": notes + _notes(T, unit),
    }


_ROWS = (
    ("eul", "eul", "phi theta psi: Rz(phi) Ry(theta) Rz(psi)"),
    ("eul_flip", "eul (flip)", "the other solution, theta <= 0"),
    ("rpy_xyz", "rpy xyz", "roll pitch yaw: Rx(roll) Ry(pitch) Rz(yaw)"),
    ("rpy_zyx", "rpy zyx", "roll pitch yaw: Rz(yaw) Ry(pitch) Rx(roll)"),
    ("rotvec", "rotvec", "theta * axis"),
    ("quat_sxyz", "quat sxyz", "s x y z"),
    ("quat_xyzw", "quat xyzw", "x y z s"),
)


def text(r: dict[str, Any]) -> str:
    """The report as aligned columns: every number right-aligned in one width, a space apart."""
    unit = r["units"]["angle"]
    av = r["angvec"]
    rows: list[tuple[str, list[str], str]] = [
        ("matrix" if k == 0 else "", [num(v, DIGITS) for v in row], "")
        for k, row in enumerate(r["matrix"])
    ]
    rows.append(("translation", [num(v, DIGITS) for v in r["translation"]], "x y z"))
    for key, label, legend in _ROWS:
        rows.append((label, [num(v) for v in r[key]], legend))
        if key == "rpy_zyx":
            cells = [num(v) for v in (av["angle"], *av["axis"])]
            rows.append(("angvec", cells, "theta, unit axis x y z"))
    width = max(11, *(len(c) for _, cells, _ in rows for c in cells))
    lines = [
        f"{'pose':<11} {r['pose']}",
        f"{'angles':<11} {'degrees' if unit == 'deg' else 'radians'}",
    ]
    for label, cells, legend in rows:
        line = f"{label:<11} " + " ".join(c.rjust(width) for c in cells)
        lines.append(f"{line}    ({legend})" if legend else line)
    lines += [f"{'note' if k == 0 else '':<11} {n}" for k, n in enumerate(r["notes"])]
    return "\n".join(lines)


def as_json(r: dict[str, Any]) -> str:
    """JSON with one key per line and each value on its line."""
    import json

    return "{\n" + ",\n".join(f"  {json.dumps(k)}: {json.dumps(v)}" for k, v in r.items()) + "\n}"
