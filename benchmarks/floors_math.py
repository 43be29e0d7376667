"""The single-call floor: compute the numbers with :mod:`math`, then build the NumPy result.

Each function takes what the benchmark passes to posekit (floats, or float64 arrays of one
pose) and returns the same array. Nothing is validated: this is the cost of the arithmetic
plus one ``tolist`` to read the input and one ``np.array`` to build the output, the least a
Python function returning a NumPy array can spend.
"""

from __future__ import annotations

import math
from math import atan2, cos, hypot, sin, sqrt
from typing import Any

import numpy as np

_LOCK = 10.0 * 2.220446049250313e-16


def _mat3(e: tuple[float, ...]) -> np.ndarray:
    return np.array(e).reshape(3, 3)


def rotx(t: float) -> np.ndarray:
    c, s = cos(t), sin(t)
    return _mat3((1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c))


def eul2r(phi: float, theta: float, psi: float) -> np.ndarray:
    c1, s1, c2, s2, c3, s3 = cos(phi), sin(phi), cos(theta), sin(theta), cos(psi), sin(psi)
    cc, sc = c1 * c2, s1 * c2
    return _mat3(
        (
            *(cc * c3 - s1 * s3, -cc * s3 - s1 * c3, c1 * s2),
            *(sc * c3 + c1 * s3, -sc * s3 + c1 * c3, s1 * s2),
            *(-s2 * c3, s2 * s3, c2),
        )
    )


def tr2eul(R: np.ndarray) -> np.ndarray:
    _, _, r13, r21, r22, r23, r31, r32, r33 = R.ravel().tolist()
    st = hypot(r13, r23)
    if st > _LOCK:
        phi, psi = atan2(r23, r13), atan2(r32, -r31)
    else:
        phi, psi = 0.0, atan2(r21, r22)
    return np.array((phi, atan2(st, r33), psi))


def rpy2r(roll: float, pitch: float, yaw: float) -> np.ndarray:
    c1, s1, c2, s2, c3, s3 = cos(roll), sin(roll), cos(pitch), sin(pitch), cos(yaw), sin(yaw)
    cs, ss = c1 * s2, s1 * s2
    return _mat3(
        (
            *(c2 * c3, -c2 * s3, s2),
            *(c1 * s3 + ss * c3, c1 * c3 - ss * s3, -s1 * c2),
            *(s1 * s3 - cs * c3, s1 * c3 + cs * s3, c1 * c2),
        )
    )


def tr2rpy(R: np.ndarray) -> np.ndarray:
    r11, r12, r13, r21, r22, r23, _, _, r33 = R.ravel().tolist()
    cp = hypot(r23, r33)
    if cp > _LOCK:
        roll, yaw = atan2(-r23, r33), atan2(-r12, r11)
    else:
        roll, yaw = 0.0, atan2(r21, r22)
    return np.array((roll, atan2(r13, cp), yaw))


def _rodrigues(theta: float, x: float, y: float, z: float) -> tuple[float, ...]:
    c, s = cos(theta), sin(theta)
    h = 1.0 - c
    hx, hy, hz = h * x, h * y, h * z
    xy, xz, yz = hx * y, hx * z, hy * z
    return (
        *(c + hx * x, xy - s * z, xz + s * y),
        *(xy + s * z, c + hy * y, yz - s * x),
        *(xz - s * y, yz + s * x, c + hz * z),
    )


def angvec2r(theta: float, v: np.ndarray) -> np.ndarray:
    x, y, z = v.tolist()
    k = 1.0 / sqrt(x * x + y * y + z * z)
    return _mat3(_rodrigues(theta, x * k, y * k, z * k))


def shepperd(r: list[float]) -> tuple[float, float, float, float]:
    """Unit quaternion (s >= 0) of nine row-major rotation entries, Shepperd's method."""
    r11, r12, r13, r21, r22, r23, r31, r32, r33 = r
    t = r11 + r22 + r33
    if t >= r11 and t >= r22 and t >= r33:
        k = 1.0 + t
        q = (k, r32 - r23, r13 - r31, r21 - r12)
    elif r11 >= r22 and r11 >= r33:
        k = 1.0 + r11 - r22 - r33
        q = (r32 - r23, k, r12 + r21, r13 + r31)
    elif r22 >= r33:
        k = 1.0 - r11 + r22 - r33
        q = (r13 - r31, r12 + r21, k, r23 + r32)
    else:
        k = 1.0 - r11 - r22 + r33
        q = (r21 - r12, r13 + r31, r23 + r32, k)
    f = 0.5 / sqrt(k)
    if q[0] < 0.0:
        f = -f
    return (q[0] * f, q[1] * f, q[2] * f, q[3] * f)


def r2q(R: np.ndarray) -> np.ndarray:
    return np.array(shepperd(R.ravel().tolist()))


def _q2r_entries(w: float, x: float, y: float, z: float) -> tuple[float, ...]:
    s = 2.0 / (w * w + x * x + y * y + z * z)
    xs, ys, zs = x * s, y * s, z * s
    wx, wy, wz = w * xs, w * ys, w * zs
    xx, xy, xz = x * xs, x * ys, x * zs
    yy, yz, zz = y * ys, y * zs, z * zs
    return (
        *(1.0 - (yy + zz), xy - wz, xz + wy),
        *(xy + wz, 1.0 - (xx + zz), yz - wx),
        *(xz - wy, yz + wx, 1.0 - (xx + yy)),
    )


def q2r(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q.tolist()
    return _mat3(_q2r_entries(w, x, y, z))


def qqmul(q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    s1, x1, y1, z1 = q1.tolist()
    s2, x2, y2, z2 = q2.tolist()
    return np.array(
        (
            s1 * s2 - x1 * x2 - y1 * y2 - z1 * z2,
            s1 * x2 + x1 * s2 + y1 * z2 - z1 * y2,
            s1 * y2 + y1 * s2 + z1 * x2 - x1 * z2,
            s1 * z2 + z1 * s2 + x1 * y2 - y1 * x2,
        )
    )


def tr2angvec(R: np.ndarray) -> tuple[float, np.ndarray]:
    w, x, y, z = shepperd(R.ravel().tolist())
    n = sqrt(x * x + y * y + z * z)
    if n == 0.0:
        return 0.0, np.zeros(3)
    return 2.0 * atan2(n, w), np.array((x / n, y / n, z / n))


def _hom(r: tuple[float, ...] | list[float], t: tuple[float, ...]) -> np.ndarray:
    return np.array((*r[0:3], t[0], *r[3:6], t[1], *r[6:9], t[2], 0.0, 0.0, 0.0, 1.0)).reshape(4, 4)


def compose(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    a = A.ravel().tolist()
    b = B.ravel().tolist()
    out = [0.0] * 12
    for i in range(3):
        a0, a1, a2, a3 = a[4 * i : 4 * i + 4]
        for j in range(4):
            out[4 * i + j] = a0 * b[j] + a1 * b[4 + j] + a2 * b[8 + j]
        out[4 * i + 3] += a3
    return np.array((*out, 0.0, 0.0, 0.0, 1.0)).reshape(4, 4)


def trinv(T: np.ndarray) -> np.ndarray:
    r11, r12, r13, x, r21, r22, r23, y, r31, r32, r33, z = T.ravel().tolist()[:12]
    t = (-(r11 * x + r21 * y + r31 * z), -(r12 * x + r22 * y + r32 * z))
    return _hom(
        (r11, r21, r31, r12, r22, r32, r13, r23, r33),
        (*t, -(r13 * x + r23 * y + r33 * z)),
    )


def homtrans(T: np.ndarray, p: np.ndarray) -> np.ndarray:
    r11, r12, r13, x, r21, r22, r23, y, r31, r32, r33, z = T.ravel().tolist()[:12]
    a, b, c = p.tolist()
    return np.array(
        (
            r11 * a + r12 * b + r13 * c + x,
            r21 * a + r22 * b + r23 * c + y,
            r31 * a + r32 * b + r33 * c + z,
        )
    )


def _cross(a: tuple[float, ...], b: tuple[float, ...]) -> tuple[float, float, float]:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def trlog(T: np.ndarray) -> np.ndarray:
    e = T.ravel().tolist()
    t = (e[3], e[7], e[11])
    w, x, y, z = shepperd([*e[0:3], *e[4:7], *e[8:11]])
    n = sqrt(x * x + y * y + z * z)
    theta = 2.0 * atan2(n, w)
    k = theta / n if n > 1e-300 else 2.0 / w
    om = (x * k, y * k, z * k)
    if theta < 1e-4:
        c = 1.0 / 12.0 + theta * theta / 720.0
    else:
        c = (1.0 - 0.5 * theta * sin(theta) / (1.0 - cos(theta))) / (theta * theta)
    wt = _cross(om, t)
    d = om[0] * t[0] + om[1] * t[1] + om[2] * t[2]
    th2 = theta * theta
    v = [t[i] - 0.5 * wt[i] + c * (om[i] * d - th2 * t[i]) for i in range(3)]
    return np.array((*v, *om))


def _exp_coefficients(theta: float) -> tuple[float, float, float]:
    if theta < 1e-4:
        t2 = theta * theta
        return 1.0 - t2 / 6.0, 0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0
    s, c = sin(theta), cos(theta)
    return s / theta, (1.0 - c) / (theta * theta), (theta - s) / (theta * theta * theta)


def trexp(xi: np.ndarray) -> np.ndarray:
    v1, v2, v3, w1, w2, w3 = xi.tolist()
    a, b, c = _exp_coefficients(sqrt(w1 * w1 + w2 * w2 + w3 * w3))
    om, v = (w1, w2, w3), (v1, v2, v3)
    ww = (w1 * w1, w2 * w2, w3 * w3)
    r = (
        *(1.0 - b * (ww[1] + ww[2]), b * w1 * w2 - a * w3, b * w1 * w3 + a * w2),
        *(b * w1 * w2 + a * w3, 1.0 - b * (ww[0] + ww[2]), b * w2 * w3 - a * w1),
        *(b * w1 * w3 - a * w2, b * w2 * w3 + a * w1, 1.0 - b * (ww[0] + ww[1])),
    )
    wv = _cross(om, v)
    wwv = _cross(om, wv)
    t = tuple(v[i] + b * wv[i] + c * wwv[i] for i in range(3))
    return _hom(r, t)


def trinterp(T0: np.ndarray, T1: np.ndarray, s: float) -> np.ndarray:
    a, b = T0.ravel().tolist(), T1.ravel().tolist()
    p = shepperd([*a[0:3], *a[4:7], *a[8:11]])
    q = list(shepperd([*b[0:3], *b[4:7], *b[8:11]]))
    d = p[0] * q[0] + p[1] * q[1] + p[2] * q[2] + p[3] * q[3]
    if d < 0.0:
        q, d = [-v for v in q], -d
    omega = math.acos(min(d, 1.0))
    if omega < 1e-8:
        w0, w1 = 1.0 - s, s
    else:
        so = sin(omega)
        w0, w1 = sin((1.0 - s) * omega) / so, sin(s * omega) / so
    qs = [w0 * p[i] + w1 * q[i] for i in range(4)]
    t: Any = tuple((1.0 - s) * a[k] + s * b[k] for k in (3, 7, 11))
    return _hom(_q2r_entries(*qs), t)
