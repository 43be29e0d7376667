"""Interpolation (``posekit.core.interp``): qslerp and trinterp.

References: scipy's ``Slerp`` (quaternions scalar last, reached through ``pk.q2xyzw`` and
``pk.xyzw2q``), the geodesic ``R0 exp(s log(R0ᵀ R1))`` built with scipy's ``Rotation``, and
closed forms (``rotz``, linear translation). Angles between unit quaternions are measured on
the 3-sphere by ``2 atan2(|a - b|, |a + b|)``, accurate at every angle.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

import posekit as pk
from strategies import half_turn

PI = math.pi
EPS = float(np.finfo(np.float64).eps)
ONE = np.array([1.0, 0.0, 0.0, 0.0])

#: Interpolated rotation against scipy / the geodesic: measured 9.7e-16.
ATOL_R = 1.5e-15
#: Interpolated quaternion against scipy, up to sign: measured 4.4e-16.
ATOL_Q = 1e-15


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(271828)


def max_err(a: object, b: object) -> float:
    return float(np.max(np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))))


def unit_q(rng: np.random.Generator, n: int) -> np.ndarray:
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def sphere_angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angle between unit quaternions on the 3-sphere (half the rotation angle for a·b > 0)."""
    return 2.0 * np.arctan2(np.linalg.norm(a - b, axis=-1), np.linalg.norm(a + b, axis=-1))


def rotation_angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Geodesic angle between the rotations of unit quaternions, in [0, π]."""
    return 2.0 * np.minimum(sphere_angle(a, b), sphere_angle(a, -b))


def random_transforms(rng: np.random.Generator, n: int) -> np.ndarray:
    T = np.zeros((n, 4, 4))
    T[:, :3, :3] = Rotation.from_quat(unit_q(rng, n)).as_matrix()
    T[:, :3, 3] = rng.uniform(-5.0, 5.0, (n, 3))
    T[:, 3, 3] = 1.0
    return T


def geodesic(R0: np.ndarray, R1: np.ndarray, s: np.ndarray) -> np.ndarray:
    """``R0 exp(s log(R0ᵀ R1))`` by scipy, for one pair and a 1-D s."""
    r0 = Rotation.from_matrix(R0)
    rel = (r0.inv() * Rotation.from_matrix(R1)).as_rotvec()
    return (r0 * Rotation.from_rotvec(np.outer(s, rel))).as_matrix()


# -- qslerp -----------------------------------------------------------------------------


def test_qslerp_matches_scipy_slerp(rng):
    q0, q1 = unit_q(rng, 100), unit_q(rng, 100)
    s = np.linspace(0.0, 1.0, 11)
    for a, b in zip(q0, q1, strict=True):
        ref = Slerp([0.0, 1.0], Rotation.from_quat(pk.q2xyzw(np.stack((a, b)))))(s)
        got = pk.qslerp(a, b, s)
        assert got.shape == (11, 4)
        assert max_err(pk.q2r(got), ref.as_matrix()) <= ATOL_R
        qref = pk.xyzw2q(ref.as_quat())
        err = np.minimum(np.abs(got - qref).max(-1), np.abs(got + qref).max(-1))
        assert err.max() <= ATOL_Q


def test_qslerp_endpoints_are_the_normalised_inputs(rng):
    q0 = rng.normal(size=(200, 4)) * rng.uniform(0.1, 10.0, (200, 1))
    q1 = rng.normal(size=(200, 4)) * rng.uniform(0.1, 10.0, (200, 1))
    u0, u1 = pk.qunit(q0), pk.qunit(q1)
    sign = np.where(np.einsum("ij,ij->i", q0, q1) < 0.0, -1.0, 1.0)[:, None]
    np.testing.assert_array_equal(pk.qslerp(q0, q1, 0.0), u0)
    np.testing.assert_array_equal(pk.qslerp(q0, q1, 1.0), sign * u1)
    np.testing.assert_array_equal(pk.qslerp(q0, q1, 0.0, shortest=False), u0)
    np.testing.assert_array_equal(pk.qslerp(q0, q1, 1.0, shortest=False), u1)
    for k in range(5):
        ends = pk.qslerp(q0[k], q1[k], [0.0, 1.0])
        np.testing.assert_array_equal(ends, [u0[k], sign[k] * u1[k]])


def test_qslerp_unit_norm_and_constant_rate(rng):
    q0, q1 = unit_q(rng, 50), unit_q(rng, 50)
    s = np.linspace(0.0, 1.0, 41)[:, None]
    q = pk.qslerp(q0, q1, s)
    assert q.shape == (41, 50, 4)
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=3 * EPS, rtol=0)
    steps = sphere_angle(q[1:], q[:-1])
    total = sphere_angle(q0, np.where(np.einsum("ij,ij->i", q0, q1)[:, None] < 0, -q1, q1))
    np.testing.assert_allclose(steps, np.broadcast_to(total / 40, steps.shape), atol=6e-16, rtol=0)
    # q(s) = q0 ⊗ (q0⁻¹ ⊗ q1)^s: the distance from q0 grows linearly
    np.testing.assert_allclose(sphere_angle(q, q0), s * total, atol=1e-15, rtol=0)


def test_qslerp_known_values():
    qz = np.array([0.0, 0.0, 0.0, 1.0])  # half a turn about z, q0 · q1 = 0
    np.testing.assert_allclose(
        pk.qslerp(ONE, qz, [0.0, 0.5, 1.0]),
        [ONE, [math.sqrt(0.5), 0, 0, math.sqrt(0.5)], qz],
        atol=EPS,
        rtol=0,
    )
    np.testing.assert_allclose(pk.qslerp([2, 0, 0, 0], [0, 0, 0, 3], 0.5)[0], math.sqrt(0.5))
    q0, q1 = pk.r2q(np.eye(3)), pk.r2q(pk.rotz(1.0))
    np.testing.assert_allclose(pk.q2r(pk.qslerp(q0, q1, 0.25)), pk.rotz(0.25), atol=EPS, rtol=0)
    # extrapolation beyond [0, 1] continues along the same great circle
    np.testing.assert_allclose(pk.q2r(pk.qslerp(q0, q1, 2.5)), pk.rotz(2.5), atol=3 * EPS, rtol=0)
    np.testing.assert_allclose(pk.q2r(pk.qslerp(q0, q1, -0.5)), pk.rotz(-0.5), atol=EPS, rtol=0)


def test_qslerp_equal_and_antipodal_inputs(rng):
    s = np.linspace(-0.5, 1.5, 9)
    for q in unit_q(rng, 20):
        np.testing.assert_allclose(
            pk.qslerp(q, q, s), np.broadcast_to(q, (9, 4)), atol=2 * EPS, rtol=0
        )
        # q and -q are the same rotation: the shortest path stays put
        np.testing.assert_allclose(
            pk.qslerp(q, -q, s), np.broadcast_to(q, (9, 4)), atol=2 * EPS, rtol=0
        )
        with pytest.raises(ValueError, match=r"q0 and q1: antipodal with shortest=False"):
            pk.qslerp(q, -q, 0.5, shortest=False)
    q = unit_q(rng, 4)
    q1 = q.copy()
    q1[2] = -q[2]
    with pytest.raises(ValueError, match=r"antipodal.*batch index \(2,\)"):
        pk.qslerp(q, q1, 0.5, shortest=False)


def test_qslerp_nearly_equal_inputs(rng):
    """Below Ω = 1e-8 the weights are (1 - s, s); the result stays unit and on the geodesic."""
    for omega in (1e-14, 1e-10, 1e-8 - 1e-16, 1e-8, 1e-8 + 1e-16, 1e-6):
        q0 = unit_q(rng, 20)
        n = rng.normal(size=(20, 3))
        n /= np.linalg.norm(n, axis=-1, keepdims=True)
        dq = np.concatenate((np.full((20, 1), math.cos(omega)), math.sin(omega) * n), axis=-1)
        q1 = pk.qqmul(q0, dq)
        s = np.array([0.0, 0.25, 0.5, 1.0])[:, None]
        q = pk.qslerp(q0, q1, s)
        np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=2 * EPS, rtol=0)
        # q0⁻¹ ⊗ q(s) = (cos(sΩ), sin(sΩ) n) to rounding
        rel = pk.qqmul(pk.qconj(q0), q)
        np.testing.assert_allclose(rel[..., 1:], np.sin(s * omega)[..., None] * n, atol=4e-16)


def test_qslerp_half_turn_apart(rng):
    """Rotations 180 degrees apart (q0 · q1 = 0): any of the two ways, at a constant rate."""
    q0 = unit_q(rng, 30)
    v = rng.normal(size=(30, 3))
    q1 = pk.qqmul(
        q0, np.concatenate((np.zeros((30, 1)), v / np.linalg.norm(v, axis=1)[:, None]), 1)
    )
    np.testing.assert_allclose(np.einsum("ij,ij->i", q0, q1), 0.0, atol=1e-15)
    s = np.linspace(0.0, 1.0, 9)[:, None]
    q = pk.qslerp(q0, q1, s)
    shape = q.shape[:-1]
    np.testing.assert_allclose(rotation_angle(q, q0), np.broadcast_to(s * PI, shape), atol=1.5e-15)
    np.testing.assert_allclose(
        rotation_angle(q, q1), np.broadcast_to((1 - s) * PI, shape), atol=1.5e-15
    )


def test_qslerp_long_way(rng):
    """shortest=False with q0 · q1 < 0 turns by more than π."""
    q0, q1 = pk.r2q(pk.rotz(-2.0)), pk.r2q(pk.rotz(2.0))  # both s > 0, q0 · q1 = cos 2 < 0
    s = np.array([0.0, 0.25, 0.5, 0.75, 1.0])
    long = pk.q2r(pk.qslerp(q0, q1, s, shortest=False))
    np.testing.assert_allclose(long, pk.rotz(-2.0 + 4.0 * s), atol=2 * EPS, rtol=0)
    short = pk.q2r(pk.qslerp(q0, q1, s))
    np.testing.assert_allclose(short, pk.rotz(-2.0 - (2 * PI - 4.0) * s), atol=3 * EPS, rtol=0)
    a, b = unit_q(rng, 200), unit_q(rng, 200)
    b = np.where(np.einsum("ij,ij->i", a, b)[:, None] < 0, b, -b)  # every pair with a · b < 0
    t = np.linspace(0.0, 1.0, 21)[:, None]
    q = pk.qslerp(a, b, t, shortest=False)
    travelled = 2.0 * sphere_angle(q[1:], q[:-1]).sum(axis=0)
    assert (travelled > PI).all()
    np.testing.assert_allclose(travelled, 2.0 * sphere_angle(a, b), atol=4e-15, rtol=0)
    # with a · b > 0 the two options agree
    np.testing.assert_array_equal(pk.qslerp(a, -b, t, shortest=False), pk.qslerp(a, -b, t))


def test_qslerp_shapes_and_broadcasting(rng):
    q0, q1 = unit_q(rng, 5), unit_q(rng, 5)
    assert pk.qslerp(q0[0], q1[0], 0.5).shape == (4,)
    assert pk.qslerp(q0[0], q1[0], np.zeros((2, 3))).shape == (2, 3, 4)
    assert pk.qslerp(q0, q1, 0.5).shape == (5, 4)
    assert pk.qslerp(q0, q1[0], 0.5).shape == (5, 4)
    s = rng.uniform(0.0, 1.0, (7, 1))
    q = pk.qslerp(q0, q1, s)
    assert q.shape == (7, 5, 4)
    for i, j in np.ndindex(7, 5):
        np.testing.assert_allclose(q[i, j], pk.qslerp(q0[j], q1[j], float(s[i, 0])), atol=EPS)


def test_qslerp_errors():
    with pytest.raises(ValueError, match=r"q0: expected shape \(\.\.\., 4\), got shape \(3,\)"):
        pk.qslerp([1, 0, 0], ONE, 0.5)
    with pytest.raises(ValueError, match=r"q1: expected shape \(\.\.\., 4\)"):
        pk.qslerp(ONE, np.eye(3), 0.5)
    with pytest.raises(ValueError, match=r"non-zero quaternion"):
        pk.qslerp(np.zeros(4), ONE, 0.5)
    with pytest.raises(ValueError, match=r"q0 and q1: batch shapes \(5,\) and \(3,\)"):
        pk.qslerp(np.tile(ONE, (5, 1)), np.tile(ONE, (3, 1)), 0.5)
    with pytest.raises(ValueError, match=r"s and the poses: batch shapes \(3,\) and \(5,\)"):
        pk.qslerp(np.tile(ONE, (5, 1)), ONE, np.zeros(3))
    with pytest.raises(ValueError, match=r"s: expected finite numbers"):
        pk.qslerp(ONE, ONE, math.nan)
    with pytest.raises(TypeError, match=r"s: expected real numbers"):
        pk.qslerp(ONE, ONE, "half")


# -- trinterp ---------------------------------------------------------------------------


def test_trinterp_endpoints_are_bitwise_exact(rng):
    T0, T1 = random_transforms(rng, 50), random_transforms(rng, 50)
    np.testing.assert_array_equal(pk.trinterp(T0, T1, 0.0), T0)
    np.testing.assert_array_equal(pk.trinterp(T0, T1, 1.0), T1)
    np.testing.assert_array_equal(pk.trinterp(T0, T1, 0), T0)
    np.testing.assert_array_equal(pk.trinterp(T0, T1, 1), T1)
    R0, R1 = T0[:, :3, :3], T1[:, :3, :3]
    np.testing.assert_array_equal(pk.trinterp(R0, R1, 0.0), R0)
    np.testing.assert_array_equal(pk.trinterp(R0, R1, 1.0), R1)
    for k in range(5):
        Ts = pk.trinterp(T0[k], T1[k], np.array([0.0, 0.5, 1.0]))
        np.testing.assert_array_equal(Ts[0], T0[k])
        np.testing.assert_array_equal(Ts[2], T1[k])
        np.testing.assert_array_equal(pk.trinterp(T1[k], 0.0), np.eye(4))
        np.testing.assert_array_equal(pk.trinterp(T1[k], 1.0), T1[k])
    s = np.where(rng.uniform(size=50) < 0.5, 0.0, 1.0)
    np.testing.assert_array_equal(pk.trinterp(T0, T1, s), np.where(s[:, None, None] == 0.0, T0, T1))


@pytest.mark.parametrize("a", [1e-9, 0.1, 1.0, 2.0, 3.0, PI - 1e-6])
def test_trinterp_midpoint_of_rotz(a):
    mid = pk.trinterp(pk.rotz(0.0), pk.rotz(a), 0.5)
    np.testing.assert_allclose(mid, pk.rotz(a / 2), atol=EPS, rtol=0)
    np.testing.assert_allclose(pk.trinterp(pk.rotz(a), 0.5), pk.rotz(a / 2), atol=EPS, rtol=0)
    T = pk.transl(2.0, -4.0, 6.0) @ pk.trotz(a)
    np.testing.assert_allclose(
        pk.trinterp(T, 0.5), pk.transl(1.0, -2.0, 3.0) @ pk.trotz(a / 2), atol=EPS, rtol=0
    )
    # rotz(-a) to rotz(a) is 2a the direct way: through I below π/2, else through rotz(π)
    through = np.eye(3) if a < PI / 2 else pk.rotz(PI)
    np.testing.assert_allclose(
        pk.trinterp(pk.rotz(-a), pk.rotz(a), 0.5), through, atol=2 * EPS, rtol=0
    )


@pytest.mark.parametrize("a", [3.5, 5.0, 2 * PI - 0.1])
def test_trinterp_rotz_beyond_pi_takes_the_short_way(a):
    """rotz(a) = rotz(a - 2π): the shortest path's midpoint is rotz(a/2 - π)."""
    mid = pk.trinterp(pk.rotz(0.0), pk.rotz(a), 0.5)
    np.testing.assert_allclose(mid, pk.rotz(a / 2 - PI), atol=2 * EPS, rtol=0)


def test_trinterp_follows_the_geodesic(rng):
    T0, T1 = random_transforms(rng, 40), random_transforms(rng, 40)
    s = np.linspace(0.0, 1.0, 21)
    for A, B in zip(T0, T1, strict=True):
        Ts = pk.trinterp(A, B, s)
        assert max_err(Ts[:, :3, :3], geodesic(A[:3, :3], B[:3, :3], s)) <= ATOL_R
        # constant angular rate: equal steps of angdist between successive samples
        steps = pk.angdist(Ts[:-1], Ts[1:])
        total = pk.angdist(A, B)
        np.testing.assert_allclose(steps, total / 20, atol=1e-15, rtol=0)
        # one fixed axis: every step is the same relative rotation
        rel = np.swapaxes(Ts[:-1, :3, :3], -1, -2) @ Ts[1:, :3, :3]
        assert max_err(rel, np.broadcast_to(rel[0], rel.shape)) <= 1.5e-15


def test_trinterp_half_turn_apart(rng):
    s = np.linspace(0.0, 1.0, 11)
    for n in (*np.eye(3), *rng.normal(size=(10, 3))):
        R0 = Rotation.from_quat(unit_q(rng, 1)[0]).as_matrix()
        R1 = R0 @ half_turn(n)
        Rs = pk.trinterp(R0, R1, s)
        np.testing.assert_allclose(pk.angdist(R0, Rs), s * PI, atol=1.5e-15, rtol=0)
        np.testing.assert_allclose(pk.angdist(Rs, R1), (1 - s) * PI, atol=1.5e-15, rtol=0)
        np.testing.assert_array_equal(Rs[-1], R1)
        # about the half turn's axis, one way or the other
        axis = pk.trlog(R0.T @ Rs[5], twist=True)
        u = n / np.linalg.norm(n)
        assert min(max_err(axis, PI / 2 * u), max_err(axis, -PI / 2 * u)) <= 1e-15


def test_trinterp_translation_is_linear(rng):
    T0, T1 = random_transforms(rng, 30), random_transforms(rng, 30)
    s = np.array([-0.5, 0.0, 0.1, 0.5, 0.9, 1.0, 1.5])[:, None]
    Ts = pk.trinterp(T0, T1, s)
    assert Ts.shape == (7, 30, 4, 4)
    ref = T0[:, :3, 3] + s[..., None] * (T1[:, :3, 3] - T0[:, :3, 3])
    np.testing.assert_allclose(Ts[..., :3, 3], ref, atol=4e-15, rtol=0)  # meas. 1.8e-15
    np.testing.assert_array_equal(Ts[..., 3, :], np.broadcast_to([0, 0, 0, 1.0], (7, 30, 4)))
    # pure translations interpolate to pure translations
    P = pk.trinterp(pk.transl(1, 2, 3), pk.transl(3, 2, 1), 0.25)
    np.testing.assert_array_equal(P[:3, :3], np.eye(3))
    np.testing.assert_allclose(P[:3, 3], [1.5, 2.0, 2.5], atol=EPS, rtol=0)


def test_trinterp_extrapolates(rng):
    np.testing.assert_allclose(
        pk.trinterp(pk.rotz(0.0), pk.rotz(0.5), 2.0), pk.rotz(1.0), atol=EPS, rtol=0
    )
    np.testing.assert_allclose(
        pk.trinterp(pk.rotx(0.2), pk.rotx(0.6), -1.0), pk.rotx(-0.2), atol=2 * EPS, rtol=0
    )


@pytest.mark.parametrize("s_shape", [(), (7,), (2, 3)])
def test_trinterp_s_shapes_with_a_single_pair(rng, s_shape):
    T0, T1 = random_transforms(rng, 2)
    s = rng.uniform(-0.2, 1.2, s_shape)
    Ts = pk.trinterp(T0, T1, s)
    assert Ts.shape == (*s_shape, 4, 4)
    Rs = pk.trinterp(T0[:3, :3], T1[:3, :3], s)
    assert Rs.shape == (*s_shape, 3, 3)
    for idx in np.ndindex(s_shape):
        np.testing.assert_allclose(Ts[idx], pk.trinterp(T0, T1, float(s[idx])), atol=EPS, rtol=0)
        np.testing.assert_allclose(Rs[idx], Ts[idx][:3, :3], atol=EPS, rtol=0)
        np.testing.assert_array_equal(pk.trinterp(T1, s)[idx], pk.trinterp(np.eye(4), T1, s)[idx])


@pytest.mark.parametrize(
    ("s_shape", "out_batch"), [((), (5,)), ((5,), (5,)), ((7, 1), (7, 5)), ((2, 3, 1), (2, 3, 5))]
)
def test_trinterp_s_shapes_with_batched_pairs(rng, s_shape, out_batch):
    T0, T1 = random_transforms(rng, 5), random_transforms(rng, 5)
    s = rng.uniform(-0.2, 1.2, s_shape)
    Ts = pk.trinterp(T0, T1, s)
    assert Ts.shape == (*out_batch, 4, 4)
    sb = np.broadcast_to(s, out_batch)
    for idx in np.ndindex(out_batch):
        k = idx[-1]
        single = pk.trinterp(T0[k], T1[k], float(sb[idx]))
        # the single-pose path uses libm's sin/atan2, NumPy its own: a few ulp apart
        np.testing.assert_allclose(Ts[idx], single, atol=4 * EPS, rtol=0)
    # one pose against a batch of the other
    assert pk.trinterp(T0[0], T1, 0.3).shape == (5, 4, 4)
    np.testing.assert_allclose(
        pk.trinterp(T0[0], T1, 0.3)[2], pk.trinterp(T0[0], T1[2], 0.3), atol=4 * EPS, rtol=0
    )


def test_trinterp_one_argument_form(rng):
    T = random_transforms(rng, 6)
    s = np.linspace(0.0, 1.0, 5)[:, None]
    np.testing.assert_array_equal(pk.trinterp(T, s), pk.trinterp(np.eye(4), T, s))
    R = T[:, :3, :3]
    Rs = pk.trinterp(R, s)
    assert Rs.shape == (5, 6, 3, 3)
    np.testing.assert_array_equal(Rs, pk.trinterp(np.eye(3), R, s))
    np.testing.assert_array_equal(Rs[0], np.broadcast_to(np.eye(3), (6, 3, 3)))
    np.testing.assert_array_equal(Rs[-1], R)


def test_trinterp_errors():
    T = pk.transl(1, 2, 3)
    with pytest.raises(TypeError, match=r"trinterp: s is missing"):
        pk.trinterp(T, T)
    with pytest.raises(TypeError, match=r"trinterp: s is missing"):
        pk.trinterp(pk.rotx(1.0), pk.rotx(2.0))
    with pytest.raises(
        ValueError, match=r"T0, T1: expected both of shape .* \(4, 4\) and \(3, 3\)"
    ):
        pk.trinterp(T, pk.rotx(1.0), 0.5)
    with pytest.raises(ValueError, match=r"T0, T1: expected both of shape"):
        pk.trinterp(np.zeros(3), T, 0.5)
    with pytest.raises(ValueError, match=r"T0, T1: expected both of shape"):
        pk.trinterp(np.zeros(4), 0.5)
    with pytest.raises(ValueError, match=r"batch shapes \(7,\) and \(5,\) do not broadcast"):
        pk.trinterp(np.tile(T, (5, 1, 1)), T, np.zeros(7))
    with pytest.raises(ValueError, match=r"batch shapes \(5,\) and \(3,\) do not broadcast"):
        pk.trinterp(np.tile(T, (5, 1, 1)), np.tile(T, (3, 1, 1)), 0.5)
    with pytest.raises(ValueError, match=r"s: expected finite numbers"):
        pk.trinterp(T, T, math.inf)
    with pytest.raises(TypeError, match=r"s: expected real numbers"):
        pk.trinterp(T, T, "half")


@pytest.mark.parametrize("s", [0.25, 0.5, 0.9, 1.5])
def test_single_pose_path_equals_the_batched_one(s: float) -> None:
    rng = np.random.default_rng(11)
    T0, T1 = pk.rand_tr(rng, (20,)), pk.rand_tr(rng, (20,))
    T1[0] = T0[0]  # the same pose
    T1[1, :3, :3] = T0[1, :3, :3] @ pk.rotx(np.pi)  # 180 degrees apart
    T1[2, :3, :3] = T0[2, :3, :3] @ pk.roty(1e-9)  # almost the same rotation
    for k, (a, b) in enumerate(zip(T0, T1, strict=True)):
        batched = pk.trinterp(a[None], b[None], s)[0]
        if k == 1:  # 180 degrees: both turning directions are geodesics; rounding picks one
            for T in (pk.trinterp(a, b, s), batched):
                assert abs(pk.angdist(a, T) - min(s, 2 - s) * np.pi) <= 1e-14
                assert abs(pk.angdist(T, b) - abs(1 - s) * np.pi) <= 1e-14
            continue
        np.testing.assert_allclose(pk.trinterp(a, b, s), batched, atol=4 * EPS, rtol=0)
        R = pk.trinterp(a[:3, :3], b[:3, :3], s)
        np.testing.assert_allclose(R, batched[:3, :3], atol=4 * EPS, rtol=0)
    np.testing.assert_allclose(pk.trinterp(T1[3], s), pk.trinterp(np.eye(4), T1[3], s), atol=0)
