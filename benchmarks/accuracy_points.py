"""Adversarial rotations with references independent of posekit, built in ``decimal``.

Every point is a rotation given by its *generator*: an angle and an axis (Rodrigues), or
three Euler or roll-pitch-yaw angles. The matrix is computed from the generator with
60-digit decimal arithmetic (sine and cosine by their Taylor series, π from its digits)
and rounded once to float64: that rounded matrix is both the input every library reads
and the reference its round trips are judged by. Angle and axis references are the
generator's own, exact (``π - 1e-12`` is the real π minus 10⁻¹²).
"""

from __future__ import annotations

import decimal
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from decimal import Decimal

import numpy as np

CONTEXT = decimal.Context(prec=60)
PI = CONTEXT.create_decimal("3.14159265358979323846264338327950288419716939937510582097494459")
HALF_PI = PI / 2
#: The generic axis of the adversarial points, (1, 2, 3) / √14 (exact in decimal).
GENERIC = (1, 2, 3)

DMatrix = tuple[tuple[Decimal, Decimal, Decimal], ...]


@dataclass(frozen=True)
class Point:
    """One adversarial rotation: its label, the float64 matrix and the exact generator.

    ``angle`` and ``axis`` (a unit vector, decimal) are set when the point is built from
    an angle and an axis; ``axis`` is None at the identity (any axis is correct).
    """

    label: str
    R: np.ndarray
    angle: Decimal | None = None
    axis: tuple[Decimal, Decimal, Decimal] | None = None


def sin_cos(x: Decimal) -> tuple[Decimal, Decimal]:
    """sin x and cos x by their Taylor series (|x| < 8), to the context's precision."""
    with decimal.localcontext(CONTEXT):
        x = +x
        s, c = Decimal(0), Decimal(0)
        term, k = Decimal(1), 0  # x^k / k!
        eps = Decimal(10) ** (-CONTEXT.prec - 5)
        while k < 4 or abs(term) > eps:
            if k % 2 == 0:
                c += term if k % 4 == 0 else -term
            else:
                s += term if k % 4 == 1 else -term
            k += 1
            term = term * x / k
        return s, c


def unit(v: Sequence[float | int | Decimal]) -> tuple[Decimal, Decimal, Decimal]:
    with decimal.localcontext(CONTEXT):
        d = [Decimal(x) for x in v]
        n = sum(x * x for x in d).sqrt()
        return (d[0] / n, d[1] / n, d[2] / n)


def rodrigues(angle: Decimal, n: tuple[Decimal, Decimal, Decimal]) -> DMatrix:
    """``R = cos θ I + sin θ [n]× + (1 - cos θ) n nᵀ`` in decimal."""
    with decimal.localcontext(CONTEXT):
        s, c = sin_cos(angle)
        k = 1 - c
        x, y, z = n
        return (
            (c + k * x * x, k * x * y - s * z, k * x * z + s * y),
            (k * x * y + s * z, c + k * y * y, k * y * z - s * x),
            (k * x * z - s * y, k * y * z + s * x, c + k * z * z),
        )


def _elementary(axis: int, angle: Decimal) -> DMatrix:
    s, c = sin_cos(angle)
    one, zero = Decimal(1), Decimal(0)
    if axis == 0:
        return ((one, zero, zero), (zero, c, -s), (zero, s, c))
    if axis == 1:
        return ((c, zero, s), (zero, one, zero), (-s, zero, c))
    return ((c, -s, zero), (s, c, zero), (zero, zero, one))


def _product(a: DMatrix, b: DMatrix) -> DMatrix:
    with decimal.localcontext(CONTEXT):
        rows = tuple(
            tuple(sum((a[i][k] * b[k][j] for k in range(3)), Decimal(0)) for j in range(3))
            for i in range(3)
        )
    return rows  # type: ignore[return-value]


def sequence(axes: Sequence[int], angles: Sequence[Decimal]) -> DMatrix:
    """``R_axes[0](angles[0]) R_axes[1](angles[1]) R_axes[2](angles[2])`` in decimal."""
    out = _elementary(axes[0], angles[0])
    for axis, angle in zip(axes[1:], angles[1:], strict=True):
        out = _product(out, _elementary(axis, angle))
    return out


def to_float(m: DMatrix) -> np.ndarray:
    """The decimal matrix rounded once to float64."""
    return np.array([[float(v) for v in row] for row in m])


def _d(x: float | str | Decimal) -> Decimal:
    return x if isinstance(x, Decimal) else CONTEXT.create_decimal(x)


def angle_axis_point(label: str, angle: Decimal, axis: Sequence[float | int]) -> Point:
    n = unit(axis)
    zero = angle == 0
    return Point(label, to_float(rodrigues(angle, n)), angle, None if zero else n)


def _angle_axis_points() -> Iterator[Point]:
    yield angle_axis_point("identity", Decimal(0), (1, 0, 0))
    near = [
        ("1e-12 rad", _d("1e-12")),
        ("1e-8 rad", _d("1e-8")),
        ("π − 1e-7", PI - _d("1e-7")),
        ("π − 1e-12", PI - _d("1e-12")),
        ("π exactly", PI),
    ]
    for text, angle in near:
        for name, axis in (("x", (1, 0, 0)), ("generic axis", GENERIC)):
            yield angle_axis_point(f"{text} about {name}", angle, axis)


#: Generic outer angles of the Euler and roll-pitch-yaw points.
OUTER = (_d("0.7"), _d("-1.2"))


def _euler_points() -> Iterator[Point]:
    tiny = _d("1e-12")
    for text, theta in (
        ("0", Decimal(0)),
        ("+1e-12", tiny),
        ("−1e-12", -tiny),
        ("π", PI),
        ("π − 1e-12", PI - tiny),
        ("π + 1e-12", PI + tiny),
    ):
        m = sequence((2, 1, 2), (OUTER[0], theta, OUTER[1]))
        yield Point(f"ZYZ θ = {text}", to_float(m))


def _rpy_points() -> Iterator[Point]:
    tiny = _d("1e-12")
    pitches = (
        ("π/2", HALF_PI),
        ("π/2 − 1e-12", HALF_PI - tiny),
        ("π/2 + 1e-12", HALF_PI + tiny),
        ("−π/2", -HALF_PI),
        ("−π/2 + 1e-12", -HALF_PI + tiny),
        ("−π/2 − 1e-12", -HALF_PI - tiny),
    )
    roll, yaw = OUTER
    for order, axes in (("xyz", (0, 1, 2)), ("zyx", (2, 1, 0))):
        for text, pitch in pitches:
            angles = (roll, pitch, yaw) if order == "xyz" else (yaw, pitch, roll)
            yield Point(f"RPY {order} pitch = {text}", to_float(sequence(axes, angles)))


def adversarial() -> list[Point]:
    """The fixed points, in table order."""
    return [*_angle_axis_points(), *_euler_points(), *_rpy_points()]


def random_points(n: int, seed: int = 20240601) -> list[Point]:
    """``n`` random rotations (seeded): axis uniform on the sphere, angle uniform in [0, π)."""
    rng = np.random.default_rng(seed)
    axes = rng.normal(size=(n, 3))
    angles = rng.uniform(0.0, float(PI), size=n)
    return [
        angle_axis_point(f"random {i}", Decimal(float(a)), tuple(float(v) for v in ax))
        for i, (a, ax) in enumerate(zip(angles, axes, strict=True))
    ]
