"""Tests of posekit.core.rpy: roll-pitch-yaw angles in the orders "xyz" and "zyx"."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import posekit as pk
from strategies import (
    CURATED,
    CURATED_NAMES,
    EPS,
    LOCK_PITCHES,
    NEAR_LOCK_PITCHES,
    PI,
    Rx,
    Ry,
    Rz,
    hom,
    max_err,
    quat_matrix,
    roundtrip_bound,
    rpy_xyz,
    rpy_zyx,
    wrap,
)

MATRIX_ATOL = 4 * EPS
SCIPY_ATOL = 1e-15

#: order -> (closed form, the equivalent intrinsic sequence, scipy angles from (r, p, y))
ORDERS = {
    "xyz": (rpy_xyz, "XYZ", lambda r, p, y: [r, p, y]),
    "zyx": (rpy_zyx, "ZYX", lambda r, p, y: [y, p, r]),
}
ALL_CURATED = np.array([CURATED[k] for k in CURATED_NAMES])

RPY_CASES = [
    (0.1, 0.2, 0.3),
    (0.0, 0.0, 0.0),
    (-2.5, 1.3, 3.0),
    (PI, PI / 2, PI),
    (0.4, -PI / 2, -0.9),
    (1.0, PI / 2 - 1e-12, 2.0),
    (-PI, -0.5, 7.0),
]


def _random_rotations(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.array([quat_matrix(q) for q in rng.normal(size=(n, 4))])


def _angle_err(a, b) -> float:
    d = np.remainder(np.asarray(a) - np.asarray(b) + PI, 2 * PI) - PI
    return float(np.max(np.abs(d)))


def _assert_ranges(out):
    for k in (0, 2):
        assert (out[..., k] > -np.pi).all()
        assert (out[..., k] <= np.pi).all()
    assert (out[..., 1] >= -np.pi / 2).all()
    assert (out[..., 1] <= np.pi / 2).all()


def test_default_order_is_xyz():
    np.testing.assert_array_equal(pk.rpy2r(0.1, 0.2, 0.3), pk.rpy2r(0.1, 0.2, 0.3, order="xyz"))
    np.testing.assert_allclose(
        pk.rpy2r(0.1, 0.2, 0.3), Rx(0.1) @ Ry(0.2) @ Rz(0.3), atol=MATRIX_ATOL, rtol=0
    )
    np.testing.assert_allclose(
        pk.rpy2r(0.1, 0.2, 0.3, order="zyx"), Rz(0.3) @ Ry(0.2) @ Rx(0.1), atol=MATRIX_ATOL, rtol=0
    )


@pytest.mark.parametrize("order", list(ORDERS))
@pytest.mark.parametrize("angles", RPY_CASES)
def test_rpy2r_closed_form_and_scipy(order, angles):
    ref, seq, scipy_angles = ORDERS[order]
    R = pk.rpy2r(*angles, order=order)
    assert R.shape == (3, 3)
    np.testing.assert_allclose(R, ref(*angles), atol=MATRIX_ATOL, rtol=0)
    expected = Rotation.from_euler(seq, scipy_angles(*angles)).as_matrix()
    np.testing.assert_allclose(R, expected, atol=SCIPY_ATOL, rtol=0)


@pytest.mark.parametrize("order", list(ORDERS))
def test_rpy2r_batched(order):
    ref, _, _ = ORDERS[order]
    a = np.random.default_rng(81).uniform(-PI, PI, size=(2, 3, 3))
    R = pk.rpy2r(a, order=order)
    assert R.shape == (2, 3, 3, 3)
    for idx in np.ndindex(2, 3):
        np.testing.assert_allclose(R[idx], ref(*a[idx]), atol=MATRIX_ATOL, rtol=0)
        np.testing.assert_allclose(
            R[idx], pk.rpy2r(*a[idx].tolist(), order=order), atol=1e-15, rtol=0
        )


@pytest.mark.parametrize("order", list(ORDERS))
def test_rpy2tr(order):
    a = np.random.default_rng(82).uniform(-PI, PI, size=(4, 3))
    T = pk.rpy2tr(a, order=order)
    assert T.shape == (4, 4, 4)
    for k in range(4):
        np.testing.assert_array_equal(T[k], hom(pk.rpy2r(a[k], order=order)))
    np.testing.assert_array_equal(pk.rpy2tr(0.1, 0.2, 0.3, order=order)[3], [0.0, 0.0, 0.0, 1.0])


def test_rpy2r_degrees():
    np.testing.assert_allclose(
        pk.rpy2r(10.0, 20.0, 30.0, unit="deg"),
        rpy_xyz(*np.deg2rad([10.0, 20.0, 30.0])),
        atol=MATRIX_ATOL,
        rtol=0,
    )
    np.testing.assert_allclose(
        pk.tr2rpy(pk.rpy2r(10.0, 20.0, 30.0, order="zyx", unit="deg"), order="zyx", unit="deg"),
        [10.0, 20.0, 30.0],
        atol=1e-13,
        rtol=0,
    )
    R = _random_rotations(10, 83)
    np.testing.assert_allclose(
        pk.tr2rpy(R, unit="deg"), np.rad2deg(pk.tr2rpy(R)), rtol=4 * EPS, atol=0
    )


def test_notes_example():
    np.testing.assert_allclose(
        pk.tr2rpy(pk.rpy2r(0.1, 0.2, 0.3)), [0.1, 0.2, 0.3], atol=1e-15, rtol=0
    )
    np.testing.assert_allclose(
        pk.tr2rpy(pk.rpy2r(0.1, 0.2, 0.3, order="zyx"), order="zyx"),
        [0.1, 0.2, 0.3],
        atol=1e-15,
        rtol=0,
    )


@pytest.mark.parametrize("order", list(ORDERS))
def test_tr2rpy_angles_round_trip(order):
    rng = np.random.default_rng(84)
    a = rng.uniform(-PI, PI, size=(1000, 3))
    a[:, 1] = rng.uniform(-PI / 2 + 1e-3, PI / 2 - 1e-3, size=1000)
    R = pk.rpy2r(a, order=order)
    out = pk.tr2rpy(R, order=order)
    _assert_ranges(out)
    c = np.cos(a[:, 1])
    for k in range(len(a)):
        assert _angle_err(out[k], a[k]) <= 8 * EPS / c[k]
    _, seq, scipy_angles = ORDERS[order]
    theirs = Rotation.from_matrix(R).as_euler(seq)
    mine = np.array([scipy_angles(*x) for x in out])
    for k in range(len(a)):
        assert _angle_err(mine[k], theirs[k]) <= 16 * EPS / c[k]


@pytest.mark.parametrize("order", list(ORDERS))
def test_tr2rpy_round_trip_random_and_curated(order):
    _, seq, _ = ORDERS[order]
    R = np.concatenate([_random_rotations(300, 85), ALL_CURATED])
    out = pk.tr2rpy(R, order=order)
    assert out.shape == (len(R), 3)
    _assert_ranges(out)
    R2 = pk.rpy2r(out, order=order)
    for k in range(len(R)):
        assert max_err(R2[k], R[k]) <= roundtrip_bound(R[k], seq), k
        if k % 13 == 0:
            np.testing.assert_allclose(out[k], pk.tr2rpy(R[k], order=order), atol=1e-15, rtol=0)


# At lock, Rx(r) Ry(±π/2) Rz(y) = Ry(±π/2) Rz(y ± r) and Rz(y) Ry(±π/2) Rx(r) =
# Rz(y ∓ r) Ry(±π/2): with roll = 0 the yaw carries y ± r (xyz) or y ∓ r (zyx).
LOCK_YAW = {
    ("xyz", 1): lambda r, y: y + r,
    ("xyz", -1): lambda r, y: y - r,
    ("zyx", 1): lambda r, y: y - r,
    ("zyx", -1): lambda r, y: y + r,
}


@pytest.mark.parametrize("order", list(ORDERS))
@pytest.mark.parametrize("pitch", LOCK_PITCHES)
@pytest.mark.parametrize(("roll", "yaw"), [(0.3, 0.5), (-3.0, 2.9), (PI, PI), (0.0, -1.0)])
def test_tr2rpy_gimbal_lock(order, pitch, roll, yaw):
    ref, seq, _ = ORDERS[order]
    R = ref(roll, pitch, yaw)
    for out in (pk.tr2rpy(R, order=order), pk.tr2rpy(R[None], order=order)[0]):
        assert out[0] == 0.0
        assert abs(out[1] - pitch) <= EPS
        expected_yaw = wrap(LOCK_YAW[order, int(np.sign(pitch))](roll, yaw))
        assert _angle_err(out[2], expected_yaw) <= 1e-15
        _assert_ranges(out)
        assert max_err(pk.rpy2r(out, order=order), R) <= roundtrip_bound(R, seq)
        assert max_err(pk.rpy2r(out, order=order), R) <= 1e-15


@pytest.mark.parametrize("order", list(ORDERS))
@pytest.mark.parametrize("pitch", NEAR_LOCK_PITCHES)
def test_tr2rpy_near_lock(order, pitch):
    ref, seq, _ = ORDERS[order]
    for roll, yaw in [(0.3, 0.5), (-3.0, 2.9), (PI, -PI)]:
        R = ref(roll, pitch, yaw)
        out = pk.tr2rpy(R, order=order)
        _assert_ranges(out)
        # pitch beyond ±π/2 is reflected back into [-π/2, π/2]
        expected_pitch = np.sign(pitch) * PI - pitch if abs(pitch) > PI / 2 else pitch
        assert abs(out[1] - expected_pitch) <= 2 * EPS
        assert max_err(pk.rpy2r(out, order=order), R) <= roundtrip_bound(R, seq)
        assert max_err(pk.rpy2r(out, order=order), R) <= 1e-15


@pytest.mark.parametrize("order", list(ORDERS))
def test_tr2rpy_accepts_4x4_and_batch_equals_loop(order):
    R = _random_rotations(6, 86).reshape(3, 2, 3, 3)
    T = np.zeros((3, 2, 4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = 5.0
    T[..., 3, 3] = 1.0
    out = pk.tr2rpy(R, order=order)
    assert out.shape == (3, 2, 3)
    np.testing.assert_array_equal(pk.tr2rpy(T, order=order), out)
    for idx in np.ndindex(3, 2):
        np.testing.assert_allclose(out[idx], pk.tr2rpy(R[idx], order=order), atol=1e-15, rtol=0)
        np.testing.assert_array_equal(
            pk.tr2rpy(T[idx], order=order), pk.tr2rpy(R[idx], order=order)
        )


@pytest.mark.parametrize("order", list(ORDERS))
def test_rpy_is_the_euler_sequence(order):
    _, seq, _ = ORDERS[order]
    a = np.random.default_rng(87).uniform(-PI, PI, size=(20, 3))
    R = pk.rpy2r(a, order=order)
    if order == "xyz":
        np.testing.assert_allclose(R, pk.euler2r(seq, a), atol=1e-15, rtol=0)
        np.testing.assert_allclose(pk.tr2rpy(R), pk.tr2euler(R, seq), atol=1e-15, rtol=0)
    else:
        np.testing.assert_allclose(R, pk.euler2r(seq, a[:, ::-1]), atol=1e-15, rtol=0)
        np.testing.assert_allclose(
            pk.tr2rpy(R, order="zyx")[:, ::-1], pk.tr2euler(R, seq), atol=1e-15, rtol=0
        )
