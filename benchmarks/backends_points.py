"""Points and exact references of the backends' accuracy and gradient tables.

Every point is built from its generator in 60-digit decimal (accuracy_points.py): the
matrix, the quaternion (half-angle sines and cosines, or the product of the three
elementary quaternions of roll, pitch and yaw), rounded once to float64. The rotation
vector is the generator's angle times its axis (for the roll-pitch-yaw points, it is
computed in float64 from the exact quaternion: one or two roundings).

Gradients are taken along the group: the input is ``R0 exp([δ]×)`` (or ``q0 ⊗ (1, δ/2)``,
or ``φ0 + δ``) and the Jacobian is with respect to ``δ`` at 0, so that every library is
differentiated along the same directions and the exact Jacobians are known in closed form,
independent of posekit and of every peer (see :func:`jacobian`).
"""

from __future__ import annotations

import decimal
import math
from dataclasses import dataclass
from decimal import Decimal

import numpy as np

from . import accuracy_points as ap

#: Points where the operation is not differentiable: the gradient is judged against the
#: one-sided Jacobian of the branch the library returned (quaternion sign at π) or, at
#: the gimbal lock, reported for finiteness and size only.
ONE_SIDED = {("m2q", "pi about x"), ("m2q", "pi about (1,2,3)")}
LOCK = "rpy pitch 90°"


@dataclass(frozen=True)
class Point:
    label: str
    R: np.ndarray  # (3, 3), rounded once from decimal
    q: np.ndarray  # (4,), s >= 0
    rv: np.ndarray  # (3,)
    rpy: np.ndarray | None = None  # (r, p, y) of the roll-pitch-yaw points
    at_pi: bool = False  # exactly π: the sign of the rotation vector is free


def _dec_quat(angle: Decimal, axis: tuple[Decimal, Decimal, Decimal]) -> list[Decimal]:
    s, c = ap.sin_cos(angle / 2)
    return [c, s * axis[0], s * axis[1], s * axis[2]]


def _dec_hamilton(a: list[Decimal], b: list[Decimal]) -> list[Decimal]:
    with decimal.localcontext(ap.CONTEXT):
        return [
            a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
            a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
            a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
        ]


def _floats(v: list[Decimal]) -> np.ndarray:
    out = np.array([float(x) for x in v])
    return -out if out[0] < 0 else out


def _angle_axis(label: str, angle: Decimal, axis: tuple[int, int, int]) -> Point:
    n = ap.unit(axis)
    with decimal.localcontext(ap.CONTEXT):
        rv = np.array([float(angle * c) for c in n])
    R = ap.to_float(ap.rodrigues(angle, n))
    return Point(label, R, _floats(_dec_quat(angle, n)), rv, at_pi=angle == ap.PI)


def _rpy(label: str, pitch: Decimal) -> Point:
    r, y = ap.CONTEXT.create_decimal("0.7"), ap.CONTEXT.create_decimal("-1.2")
    R = ap.to_float(ap.sequence((2, 1, 0), (y, pitch, r)))
    one, zero = Decimal(1), Decimal(0)
    q = _dec_hamilton(
        _dec_hamilton(_dec_quat(y, (zero, zero, one)), _dec_quat(pitch, (zero, one, zero))),
        _dec_quat(r, (one, zero, zero)),
    )
    qf = _floats(q)
    norm = math.hypot(*qf[1:])
    rv = 2 * math.atan2(norm, qf[0]) / norm * qf[1:]
    return Point(label, R, qf, rv, rpy=np.array([float(r), float(pitch), float(y)]))


def points() -> list[Point]:
    pi, tiny = ap.PI, ap.CONTEXT.create_decimal
    return [
        _angle_axis("identity", Decimal(0), ap.GENERIC),
        _angle_axis("1e-8 rad", tiny("1e-8"), ap.GENERIC),
        _angle_axis("pi - 1e-7", pi - tiny("1e-7"), ap.GENERIC),
        _angle_axis("pi about x", pi, (1, 0, 0)),
        _angle_axis("pi about (1,2,3)", pi, ap.GENERIC),
        _rpy("rpy pitch 0.4", tiny("0.4")),
        _rpy("rpy pitch 90° - 1e-7", ap.HALF_PI - tiny("1e-7")),
        _rpy(LOCK, ap.HALF_PI),
    ]


def applies(op: str, p: Point) -> bool:
    """Matrix → roll-pitch-yaw is measured at the roll-pitch-yaw points only."""
    return op != "rpy" or p.rpy is not None


# -- exact values and Jacobians (float64, closed forms) --------------------------------


def skew(v: np.ndarray) -> np.ndarray:
    x, y, z = v
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def hamilton(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    s1, v1, s2, v2 = a[0], a[1:], b[0], b[1:]
    return np.concatenate(([s1 * s2 - v1 @ v2], s1 * v2 + s2 * v1 + np.cross(v1, v2)))


def _rx(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def _ry(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1.0, 0], [-s, 0, c]])


def _rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def rpy_matrix(a: np.ndarray) -> np.ndarray:
    """``Rz(y) Ry(p) Rx(r)`` in float64, for rebuilding a library's angles."""
    r, p, y = (float(v) for v in a)
    return _rz(y) @ _ry(p) @ _rx(r)


def jr(phi: np.ndarray) -> np.ndarray:
    """Right Jacobian of SO(3), ``I - (1 - cos θ)/θ² [φ]× + (θ - sin θ)/θ³ [φ]×²``."""
    t = float(np.linalg.norm(phi))
    a = 0.5 - t * t / 24 if t < 1e-3 else 2 * math.sin(t / 2) ** 2 / t**2
    b = 1 / 6 - t * t / 120 if t < 1e-3 else (t - math.sin(t)) / t**3
    S = skew(phi)
    return np.eye(3) - a * S + b * S @ S


def jr_inv(phi: np.ndarray) -> np.ndarray:
    """``I + ½[φ]× + (1 - (θ/2) cot(θ/2))/θ² [φ]×²``, finite up to and at θ = π."""
    t = float(np.linalg.norm(phi))
    if t < 1e-3:
        c = 1 / 12 + t * t / 720
    else:
        c = (1 - (t / 2) * math.cos(t / 2) / math.sin(t / 2)) / t**2
    S = skew(phi)
    return np.eye(3) + 0.5 * S + c * S @ S


def _rpy_jacobian(a: np.ndarray) -> np.ndarray:
    r, p, _ = (float(v) for v in a)
    e = np.eye(3)
    M = np.stack([e[0], _rx(r).T @ e[1], _rx(r).T @ _ry(p).T @ e[2]], axis=1)
    return np.linalg.inv(M)


def jacobian(op: str, p: Point, got: np.ndarray) -> np.ndarray | None:
    """The exact Jacobian ``d out / d δ`` (rows: the output's entries, flattened), on the
    branch the library returned (``got``, float64); None at the gimbal lock."""
    e = np.eye(3)
    if op == "m2q":
        q0 = -p.q if got @ p.q < 0 else p.q
        return np.stack([hamilton(q0, np.concatenate(([0.0], e[k] / 2))) for k in range(3)], 1)
    if op == "q2m":
        return np.stack([(p.R @ skew(e[k])).ravel() for k in range(3)], 1)
    if op == "exp":
        J = jr(p.rv)
        return np.stack([(p.R @ skew(J[:, k])).ravel() for k in range(3)], 1)
    if op == "log":
        return jr_inv(-p.rv if got @ p.rv < 0 else p.rv)
    if p.rpy is None or p.label == LOCK:
        return None
    return _rpy_jacobian(p.rpy)


def value_error(op: str, p: Point, got: np.ndarray) -> float:
    """Largest absolute error of a result (posekit's layout, float64) at ``p``."""
    if op == "m2q":
        return float(min(np.abs(got - p.q).max(), np.abs(got + p.q).max()))
    if op in ("q2m", "exp"):
        return float(np.abs(got.reshape(3, 3) - p.R).max())
    if op == "log":
        err = np.abs(got - p.rv).max()
        return float(min(err, np.abs(got + p.rv).max()) if p.at_pi else err)
    return float(np.abs(rpy_matrix(got) - p.R).max())


def angle_error(p: Point, got: np.ndarray) -> float | None:
    """Roll-pitch-yaw against the generator's angles (wrapped), away from the lock only."""
    if p.rpy is None or p.label == LOCK:
        return None
    d = np.abs(np.angle(np.exp(1j * (got - p.rpy))))
    return float(d.max())
