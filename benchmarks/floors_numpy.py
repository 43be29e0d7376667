"""The NumPy floor: the same maths written directly with NumPy, batched over leading axes.

What a competent engineer writes with plain NumPy in a few lines per operation, without
validation: elementwise formulas on strided views of the entries, one output array filled
in place. The same functions serve single calls (a batch of shape ``()``) and batches.
"""

from __future__ import annotations

from typing import Any

import numpy as np

_LOCK = 10.0 * 2.220446049250313e-16
Array = np.ndarray


def _pack(entries: tuple[Any, ...], batch: tuple[int, ...], shape: tuple[int, ...]) -> Array:
    out = np.empty((*batch, len(entries)))
    for k, e in enumerate(entries):
        out[..., k] = e
    return out.reshape(*batch, *shape)


def _entries(m: Array) -> list[Array]:
    return [m[..., i, j] for i in range(3) for j in range(3)]


def rotx(t: Array) -> Array:
    t = np.asarray(t, dtype=float)
    c, s = np.cos(t), np.sin(t)
    out = np.zeros((*t.shape, 3, 3))
    out[..., 0, 0] = 1.0
    out[..., 1, 1] = c
    out[..., 1, 2] = -s
    out[..., 2, 1] = s
    out[..., 2, 2] = c
    return out


def _cs(a: Array) -> tuple[Array, ...]:
    return tuple(f(a[..., k]) for k in range(3) for f in (np.cos, np.sin))


def eul2r(angles: Array) -> Array:
    c1, s1, c2, s2, c3, s3 = _cs(np.asarray(angles, dtype=float))
    cc, sc = c1 * c2, s1 * c2
    e = (
        *(cc * c3 - s1 * s3, -cc * s3 - s1 * c3, c1 * s2),
        *(sc * c3 + c1 * s3, -sc * s3 + c1 * c3, s1 * s2),
        *(-s2 * c3, s2 * s3, c2),
    )
    return _pack(e, c1.shape, (3, 3))


def rpy2r(angles: Array) -> Array:
    c1, s1, c2, s2, c3, s3 = _cs(np.asarray(angles, dtype=float))
    cs, ss = c1 * s2, s1 * s2
    e = (
        *(c2 * c3, -c2 * s3, s2),
        *(c1 * s3 + ss * c3, c1 * c3 - ss * s3, -s1 * c2),
        *(s1 * s3 - cs * c3, s1 * c3 + cs * s3, c1 * c2),
    )
    return _pack(e, c1.shape, (3, 3))


def tr2eul(R: Array) -> Array:
    _, _, r13, r21, r22, r23, r31, r32, r33 = _entries(R)
    st = np.hypot(r13, r23)
    lock = st <= _LOCK
    phi = np.where(lock, 0.0, np.arctan2(r23, r13))
    psi = np.where(lock, np.arctan2(r21, r22), np.arctan2(r32, -r31))
    return _pack((phi, np.arctan2(st, r33), psi), st.shape, (3,))


def tr2rpy(R: Array) -> Array:
    r11, r12, r13, r21, r22, r23, _, _, r33 = _entries(R)
    cp = np.hypot(r23, r33)
    lock = cp <= _LOCK
    roll = np.where(lock, 0.0, np.arctan2(-r23, r33))
    yaw = np.where(lock, np.arctan2(r21, r22), np.arctan2(-r12, r11))
    return _pack((roll, np.arctan2(r13, cp), yaw), cp.shape, (3,))


def _rodrigues(theta: Array, x: Array, y: Array, z: Array) -> tuple[Array, ...]:
    c, s = np.cos(theta), np.sin(theta)
    h = 1.0 - c
    hx, hy, hz = h * x, h * y, h * z
    xy, xz, yz = hx * y, hx * z, hy * z
    sx, sy, sz = s * x, s * y, s * z
    return (
        *(c + hx * x, xy - sz, xz + sy),
        *(xy + sz, c + hy * y, yz - sx),
        *(xz - sy, yz + sx, c + hz * z),
    )


def angvec2r(theta: Array, v: Array) -> Array:
    theta = np.asarray(theta, dtype=float)
    k = 1.0 / np.sqrt(np.einsum("...i,...i->...", v, v))
    e = _rodrigues(theta, v[..., 0] * k, v[..., 1] * k, v[..., 2] * k)
    return _pack(e, theta.shape, (3, 3))


def _shepperd(R: Array) -> tuple[Array, ...]:
    r11, r12, r13, r21, r22, r23, r31, r32, r33 = _entries(R)
    t = r11 + r22 + r33
    i = np.argmax(np.stack((t, r11, r22, r33), axis=-1), axis=-1)
    k0, k1, k2, k3 = 1.0 + t, 1.0 + 2.0 * r11 - t, 1.0 + 2.0 * r22 - t, 1.0 + 2.0 * r33 - t
    a, b, c = r32 - r23, r13 - r31, r21 - r12
    d, e, f = r12 + r21, r13 + r31, r23 + r32
    cols = ((k0, a, b, c), (a, k1, d, e), (b, d, k2, f), (c, e, f, k3))
    q = [np.choose(i, [col[m] for col in cols]) for m in range(4)]
    scale = 0.5 / np.sqrt(np.choose(i, (k0, k1, k2, k3)))
    scale = np.where(q[0] < 0.0, -scale, scale)
    return tuple(qm * scale for qm in q)


def r2q(R: Array) -> Array:
    q = _shepperd(R)
    return _pack(q, q[0].shape, (4,))


def q2r(q: Array) -> Array:
    w, x, y, z = (q[..., k] for k in range(4))
    s = 2.0 / (w * w + x * x + y * y + z * z)
    xs, ys, zs = x * s, y * s, z * s
    wx, wy, wz = w * xs, w * ys, w * zs
    xx, xy, xz = x * xs, x * ys, x * zs
    yy, yz, zz = y * ys, y * zs, z * zs
    e = (
        *(1.0 - (yy + zz), xy - wz, xz + wy),
        *(xy + wz, 1.0 - (xx + zz), yz - wx),
        *(xz - wy, yz + wx, 1.0 - (xx + yy)),
    )
    return _pack(e, w.shape, (3, 3))


def qqmul(p: Array, q: Array) -> Array:
    s1, x1, y1, z1 = (p[..., k] for k in range(4))
    s2, x2, y2, z2 = (q[..., k] for k in range(4))
    e = (
        s1 * s2 - x1 * x2 - y1 * y2 - z1 * z2,
        s1 * x2 + x1 * s2 + y1 * z2 - z1 * y2,
        s1 * y2 + y1 * s2 + z1 * x2 - x1 * z2,
        s1 * z2 + z1 * s2 + x1 * y2 - y1 * x2,
    )
    return _pack(e, np.broadcast_shapes(s1.shape, s2.shape), (4,))


def tr2angvec(R: Array) -> tuple[Array, Array]:
    w, x, y, z = _shepperd(R)
    n = np.sqrt(x * x + y * y + z * z)
    k = np.where(n > 0.0, 1.0, 0.0) / np.where(n > 0.0, n, 1.0)
    return 2.0 * np.arctan2(n, w), _pack((x * k, y * k, z * k), n.shape, (3,))


def compose(A: Array, B: Array) -> Array:
    return A @ B


def trinv(T: Array) -> Array:
    R, t = T[..., :3, :3], T[..., :3, 3]
    out = np.empty(T.shape)
    out[..., :3, :3] = np.swapaxes(R, -1, -2)
    out[..., :3, 3] = -np.einsum("...ji,...j->...i", R, t)
    out[..., 3, :] = (0.0, 0.0, 0.0, 1.0)
    return out


def homtrans(T: Array, p: Array) -> Array:
    R = T[..., :3, :3]
    out = p @ R.T if T.ndim == 2 else np.einsum("...ij,...j->...i", R, p)
    out += T[..., :3, 3]
    return out


def _cross(a: tuple[Array, ...], b: tuple[Array, ...]) -> tuple[Array, Array, Array]:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def trlog(T: Array) -> Array:
    w, x, y, z = _shepperd(T[..., :3, :3])
    t = (T[..., 0, 3], T[..., 1, 3], T[..., 2, 3])
    n = np.sqrt(x * x + y * y + z * z)
    theta = 2.0 * np.arctan2(n, w)
    tiny = n < 1e-300
    k = np.where(tiny, 2.0 / np.where(tiny, w, 1.0), theta / np.where(tiny, 1.0, n))
    om = (x * k, y * k, z * k)
    small = theta < 1e-4
    ts = np.where(small, 1.0, theta)
    c = np.where(
        small,
        1.0 / 12.0 + theta * theta / 720.0,
        (1.0 - 0.5 * ts * np.sin(ts) / (1.0 - np.cos(ts))) / (ts * ts),
    )
    wt = _cross(om, t)
    d = om[0] * t[0] + om[1] * t[1] + om[2] * t[2]
    th2 = theta * theta
    v = tuple(t[i] - 0.5 * wt[i] + c * (om[i] * d - th2 * t[i]) for i in range(3))
    return _pack((*v, *om), theta.shape, (6,))


def trexp(xi: Array) -> Array:
    v = tuple(xi[..., k] for k in range(3))
    w1, w2, w3 = om = tuple(xi[..., k] for k in range(3, 6))
    theta = np.sqrt(w1 * w1 + w2 * w2 + w3 * w3)
    small = theta < 1e-4
    ts = np.where(small, 1.0, theta)
    t2 = theta * theta
    a = np.where(small, 1.0 - t2 / 6.0, np.sin(ts) / ts)
    b = np.where(small, 0.5 - t2 / 24.0, (1.0 - np.cos(ts)) / (ts * ts))
    c = np.where(small, 1.0 / 6.0 - t2 / 120.0, (ts - np.sin(ts)) / (ts * ts * ts))
    ww = (w1 * w1, w2 * w2, w3 * w3)
    bxy, bxz, byz = b * w1 * w2, b * w1 * w3, b * w2 * w3
    ax, ay, az = a * w1, a * w2, a * w3
    wv = _cross(om, v)
    wwv = _cross(om, wv)
    tr = tuple(v[i] + b * wv[i] + c * wwv[i] for i in range(3))
    e = (
        *(1.0 - b * (ww[1] + ww[2]), bxy - az, bxz + ay, tr[0]),
        *(bxy + az, 1.0 - b * (ww[0] + ww[2]), byz - ax, tr[1]),
        *(bxz - ay, byz + ax, 1.0 - b * (ww[0] + ww[1]), tr[2]),
        *(0.0, 0.0, 0.0, 1.0),
    )
    return _pack(e, theta.shape, (4, 4))


def trinterp(T0: Array, T1: Array, s: float) -> Array:
    p = np.stack(_shepperd(T0[..., :3, :3]), axis=-1)
    q = np.stack(_shepperd(T1[..., :3, :3]), axis=-1)
    d = np.einsum("...i,...i->...", p, q)
    q = np.where((d < 0.0)[..., None], -q, q)
    omega = np.arccos(np.minimum(np.abs(d), 1.0))
    small = omega < 1e-8
    so = np.where(small, 1.0, np.sin(omega))
    w0 = np.where(small, 1.0 - s, np.sin((1.0 - s) * omega) / so)
    w1 = np.where(small, s, np.sin(s * omega) / so)
    out = np.zeros(np.broadcast_shapes(T0.shape, T1.shape))
    out[..., :3, :3] = q2r(w0[..., None] * p + w1[..., None] * q)
    out[..., :3, 3] = (1.0 - s) * T0[..., :3, 3] + s * T1[..., :3, 3]
    out[..., 3, 3] = 1.0
    return out


def check_se3(T: Array) -> Array:
    """Validate one transform as a checked constructor must, then return it."""
    R = T[:3, :3]
    err = np.abs(R.T @ R - np.eye(3)).max()
    if not (err <= 1e-10 and np.linalg.det(R) > 0 and np.array_equal(T[3], (0, 0, 0, 1))):
        raise ValueError("T: not a rigid transform")
    return T
