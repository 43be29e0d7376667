"""Tests of posekit.core.euler: ZYZ Euler angles and all 24 Euler/Cardan sequences."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import posekit as pk
from strategies import (
    CURATED,
    CURATED_NAMES,
    EPS,
    PI,
    SEQUENCES,
    Ry,
    Rz,
    euler_matrix,
    hom,
    is_proper,
    lock_middles,
    max_err,
    quat_matrix,
    roundtrip_bound,
    wrap,
    zyz,
)

# Building a matrix from three angles: posekit's expanded products against the product of
# three hand-written matrices differ by rounding of a few terms (measured 2.2e-16).
MATRIX_ATOL = 4 * EPS
# scipy goes through quaternions: a few more roundings (measured 6.7e-16).
SCIPY_ATOL = 1e-15

ALL_CURATED = np.array([CURATED[k] for k in CURATED_NAMES])


def _random_rotations(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.array([quat_matrix(q) for q in rng.normal(size=(n, 4))])


def _angle_err(a, b) -> float:
    """Largest difference of angles modulo 2π."""
    d = np.remainder(np.asarray(a) - np.asarray(b) + PI, 2 * PI) - PI
    return float(np.max(np.abs(d)))


def _canonical_angles(n: int, seed: int, seq: str, margin: float) -> np.ndarray:
    """Angles in posekit's ranges with the vanishing sine of the middle one above margin."""
    rng = np.random.default_rng(seed)
    a = rng.uniform(-PI, PI, size=(n, 3))
    if is_proper(seq):
        a[:, 1] = rng.uniform(margin, PI - margin, size=n)
    else:
        a[:, 1] = rng.uniform(-PI / 2 + margin, PI / 2 - margin, size=n)
    return a


def _middle_sine(seq: str, b):
    return np.abs(np.sin(b)) if is_proper(seq) else np.abs(np.cos(b))


def _assert_roundtrip(R: np.ndarray, R2: np.ndarray, seq: str) -> None:
    for idx in np.ndindex(*R.shape[:-2]):
        err = max_err(R2[idx], R[idx])
        assert err <= roundtrip_bound(R[idx], seq), (idx, err)


def _assert_ranges(out: np.ndarray, seq: str) -> None:
    first, middle, last = out[..., 0], out[..., 1], out[..., 2]
    for outer in (first, last):
        assert (outer > -np.pi).all()
        assert (outer <= np.pi).all()
    if is_proper(seq):
        assert (middle >= 0.0).all()
        assert (middle <= np.pi).all()
    else:
        assert (middle >= -np.pi / 2).all()
        assert (middle <= np.pi / 2).all()


# -- the notes' worked examples ---------------------------------------------------------


def test_notes_worked_example():
    np.testing.assert_allclose(
        pk.tr2eul(pk.eul2r(0.1, 0.2, 0.3)), [0.1, 0.2, 0.3], atol=1e-15, rtol=0
    )


def test_notes_worked_example_negative_theta():
    np.testing.assert_allclose(
        pk.tr2eul(pk.eul2r(0.1, -0.2, 0.3)), [-PI + 0.1, 0.2, -PI + 0.3], atol=1e-15, rtol=0
    )


def test_notes_example_is_the_matrix_product():
    # ERRATA 1: "rotz(0.1) + roty(0.2) + rotz(0.3)" is the product.
    np.testing.assert_allclose(
        pk.eul2r(0.1, 0.2, 0.3), Rz(0.1) @ Ry(0.2) @ Rz(0.3), atol=MATRIX_ATOL, rtol=0
    )


# -- eul2r ------------------------------------------------------------------------------

EUL_CASES = [
    (0.1, 0.2, 0.3),
    (0.0, 0.0, 0.0),
    (-2.5, 1.3, 3.0),
    (PI, PI, PI),
    (0.4, 0.0, -0.9),
    (0.4, PI, -0.9),
    (1.0, 1e-12, 2.0),
    (1.0, PI - 1e-12, 2.0),
    (-PI, -0.5, 7.0),
]


@pytest.mark.parametrize("angles", EUL_CASES)
def test_eul2r_closed_form_and_scipy(angles):
    R = pk.eul2r(*angles)
    assert R.shape == (3, 3)
    np.testing.assert_allclose(R, zyz(*angles), atol=MATRIX_ATOL, rtol=0)
    expected = Rotation.from_euler("ZYZ", angles).as_matrix()
    np.testing.assert_allclose(R, expected, atol=SCIPY_ATOL, rtol=0)


def test_eul2r_batch_closed_form():
    a = np.random.default_rng(61).uniform(-PI, PI, size=(40, 3))
    R = pk.eul2r(a)
    assert R.shape == (40, 3, 3)
    expected = np.array([zyz(*x) for x in a])
    assert max_err(R, expected) <= MATRIX_ATOL
    assert max_err(R, Rotation.from_euler("ZYZ", a).as_matrix()) <= SCIPY_ATOL


def test_eul2tr():
    T = pk.eul2tr(0.1, 0.2, 0.3)
    np.testing.assert_array_equal(T, hom(pk.eul2r(0.1, 0.2, 0.3)))
    a = np.random.default_rng(62).uniform(-PI, PI, size=(2, 3, 3))
    T = pk.eul2tr(a)
    assert T.shape == (2, 3, 4, 4)
    np.testing.assert_array_equal(T[..., :3, :3], pk.eul2r(a))
    np.testing.assert_array_equal(T[..., :3, 3], np.zeros((2, 3, 3)))
    np.testing.assert_array_equal(T[..., 3, :], np.broadcast_to([0.0, 0.0, 0.0, 1.0], (2, 3, 4)))


# -- tr2eul -----------------------------------------------------------------------------


def test_tr2eul_round_trip_random():
    R = _random_rotations(500, 63)
    out = pk.tr2eul(R)
    assert out.shape == (500, 3)
    _assert_ranges(out, "ZYZ")
    _assert_roundtrip(R, pk.eul2r(out), "ZYZ")


@pytest.mark.parametrize("name", CURATED_NAMES)
def test_tr2eul_round_trip_curated(name):
    R = CURATED[name]
    for flip in (False, True):
        out = pk.tr2eul(R, flip=flip)
        assert out.shape == (3,)
        err = max_err(pk.eul2r(out), R)
        assert err <= roundtrip_bound(R, "ZYZ")
    _assert_ranges(pk.tr2eul(R), "ZYZ")


def test_tr2eul_round_trip_curated_batched():
    out = pk.tr2eul(ALL_CURATED)
    _assert_ranges(out, "ZYZ")
    _assert_roundtrip(ALL_CURATED, pk.eul2r(out), "ZYZ")
    for k in range(len(ALL_CURATED)):
        np.testing.assert_allclose(out[k], pk.tr2eul(ALL_CURATED[k]), atol=1e-15, rtol=0)


def test_tr2eul_angles_round_trip():
    a = _canonical_angles(2000, 64, "ZYZ", 1e-3)
    R = pk.eul2r(a)
    out = pk.tr2eul(R)
    s = _middle_sine("ZYZ", a[:, 1])
    # The angles are read with atan2 from entries that carry them with factor sin θ
    # (measured error <= 2 eps / sin θ).
    for k in range(len(a)):
        assert _angle_err(out[k], a[k]) <= 8 * EPS / s[k]
    _assert_roundtrip(R, pk.eul2r(out), "ZYZ")


def test_tr2eul_flip():
    R = np.concatenate([_random_rotations(300, 65), ALL_CURATED])
    out = pk.tr2eul(R)
    flipped = pk.tr2eul(R, flip=True)
    assert (flipped[:, 1] <= 0.0).all()
    assert (flipped[:, 1] >= -np.pi).all()
    for k in (0, 2):
        assert (flipped[:, k] > -np.pi).all()
        assert (flipped[:, k] <= np.pi).all()
    np.testing.assert_array_equal(flipped[:, 1], -out[:, 1])
    _assert_roundtrip(R, pk.eul2r(flipped), "ZYZ")
    # Away from gimbal lock the other solution is (φ + π, -θ, ψ + π).
    generic = np.abs(np.sin(out[:, 1])) > 1e-6
    assert generic.sum() > 300
    for k in np.flatnonzero(generic):
        assert _angle_err(flipped[k, 0], out[k, 0] + PI) <= 2 * EPS
        assert _angle_err(flipped[k, 2], out[k, 2] + PI) <= 2 * EPS
    for k in range(0, len(R), 17):
        np.testing.assert_allclose(flipped[k], pk.tr2eul(R[k], flip=True), atol=1e-15, rtol=0)


def test_tr2eul_flip_example():
    np.testing.assert_allclose(
        pk.tr2eul(pk.eul2r(0.1, 0.2, 0.3), flip=True),
        [-PI + 0.1, -0.2, -PI + 0.3],
        atol=1e-15,
        rtol=0,
    )


def test_tr2eul_minus_pi_is_returned_as_pi():
    # Ry(-0.5) = Rz(π) Ry(0.5) Rz(π); with r23 = -0.0, atan2 would give -π for φ.
    R = Ry(-0.5)
    R[1, 2] = -0.0
    for out in (pk.tr2eul(R), pk.tr2eul(R[None])[0], pk.tr2eul(R.tolist())):
        assert out[0] == np.pi
        assert out[2] == np.pi
        assert abs(out[1] - 0.5) <= EPS


@pytest.mark.parametrize(("phi", "psi"), [(0.3, 0.5), (-3.0, 2.9), (2.0, 2.0), (PI, PI)])
def test_tr2eul_singular_theta_zero(phi, psi):
    R = zyz(phi, 0.0, psi)
    for out in (pk.tr2eul(R), pk.tr2eul(R[None])[0]):
        assert out[0] == 0.0
        assert out[1] == 0.0
        assert _angle_err(out[2], wrap(phi + psi)) <= 1e-15
        assert -np.pi < out[2] <= np.pi
        assert max_err(pk.eul2r(out), R) <= roundtrip_bound(R, "ZYZ")


@pytest.mark.parametrize(("phi", "psi"), [(0.3, 0.5), (-3.0, 2.9), (2.0, -2.0), (PI, 0.0)])
def test_tr2eul_singular_theta_pi(phi, psi):
    R = zyz(phi, PI, psi)
    # ERRATA 3: the upper-left block is [[-cos(φ-ψ), -sin(φ-ψ)], [-sin(φ-ψ), cos(φ-ψ)]].
    d = phi - psi
    block = [[-math.cos(d), -math.sin(d)], [-math.sin(d), math.cos(d)]]
    np.testing.assert_allclose(pk.eul2r(phi, PI, psi)[:2, :2], block, atol=MATRIX_ATOL, rtol=0)
    assert pk.eul2r(phi, PI, psi)[2, 2] == -1.0
    for out in (pk.tr2eul(R), pk.tr2eul(R[None])[0]):
        assert out[0] == 0.0
        assert out[1] == np.pi
        # φ = 0 leaves -ψ' = φ - ψ
        assert _angle_err(out[2], wrap(psi - phi)) <= 1e-15
        assert -np.pi < out[2] <= np.pi
        assert max_err(pk.eul2r(out), R) <= roundtrip_bound(R, "ZYZ")


@pytest.mark.parametrize("theta", [1e-12, PI - 1e-12, 1e-9, PI - 1e-9])
def test_tr2eul_near_singular(theta):
    R = zyz(0.7, theta, -2.1)
    out = pk.tr2eul(R)
    # θ = atan2(sin θ, cos θ) from entries of size sin θ and 1: accurate in absolute terms.
    assert abs(out[1] - theta) <= 2 * EPS
    assert max_err(pk.eul2r(out), R) <= roundtrip_bound(R, "ZYZ")
    flipped = pk.tr2eul(R, flip=True)
    assert abs(flipped[1] + theta) <= 2 * EPS
    assert max_err(pk.eul2r(flipped), R) <= roundtrip_bound(R, "ZYZ")


def test_tr2eul_degrees():
    R = _random_rotations(20, 66)
    out = pk.tr2eul(R, unit="deg")
    np.testing.assert_allclose(out, np.rad2deg(pk.tr2eul(R)), rtol=4 * EPS, atol=0)
    np.testing.assert_allclose(
        pk.tr2eul(R, flip=True, unit="deg"),
        np.rad2deg(pk.tr2eul(R, flip=True)),
        rtol=4 * EPS,
        atol=0,
    )
    np.testing.assert_allclose(
        pk.tr2eul(pk.eul2r(10.0, 20.0, 30.0, unit="deg"), unit="deg"),
        [10.0, 20.0, 30.0],
        atol=1e-13,
        rtol=0,
    )
    np.testing.assert_allclose(
        pk.eul2r(10.0, 20.0, 30.0, unit="deg"),
        zyz(*np.deg2rad([10.0, 20.0, 30.0])),
        atol=MATRIX_ATOL,
        rtol=0,
    )
    deg = np.random.default_rng(67).uniform(-180, 180, size=(5, 3))
    np.testing.assert_allclose(
        pk.eul2r(deg, unit="deg"), pk.eul2r(np.deg2rad(deg)), atol=MATRIX_ATOL, rtol=0
    )


def test_tr2eul_accepts_4x4():
    R = _random_rotations(4, 68)
    T = np.stack([hom(r, [1.0, 2.0, 3.0]) for r in R])
    np.testing.assert_array_equal(pk.tr2eul(T), pk.tr2eul(R))
    np.testing.assert_array_equal(pk.tr2eul(T[0]), pk.tr2eul(R[0]))
    np.testing.assert_array_equal(pk.tr2eul(T[1], flip=True), pk.tr2eul(R[1], flip=True))


def test_tr2eul_batch_equals_loop():
    R = _random_rotations(6, 69).reshape(2, 3, 3, 3)
    out = pk.tr2eul(R)
    assert out.shape == (2, 3, 3)
    for idx in np.ndindex(2, 3):
        np.testing.assert_allclose(out[idx], pk.tr2eul(R[idx]), atol=1e-15, rtol=0)


# -- argument forms ---------------------------------------------------------------------


@pytest.mark.parametrize(
    "f",
    [
        pk.eul2r,
        pk.eul2tr,
        pk.rpy2r,
        pk.rpy2tr,
        lambda *a: pk.rpy2r(*a, order="zyx"),
        lambda *a: pk.euler2r("xzy", *a),
        lambda *a: pk.euler2tr("YXY", *a),
    ],
    ids=["eul2r", "eul2tr", "rpy2r", "rpy2tr", "rpy2r-zyx", "euler2r", "euler2tr"],
)
def test_three_scalars_and_array_agree(f):
    a = (0.3, -1.2, 2.4)
    single = f(*a)
    for other in (f(np.array(a)), f(list(a)), f(*np.array(a)), f(np.float64(0.3), -1.2, 2.4)):
        assert other.shape == single.shape
        np.testing.assert_allclose(other, single, atol=1e-15, rtol=0)
    np.testing.assert_allclose(f(np.array([a, a])), np.stack([single, single]), atol=1e-15, rtol=0)
    np.testing.assert_array_equal(f(1, 0, 2), f(1.0, 0.0, 2.0))


@pytest.mark.parametrize(
    "f",
    [pk.eul2r, pk.rpy2r, lambda *a: pk.euler2r("ZXY", *a), lambda *a: pk.euler2r("zxz", *a)],
    ids=["eul2r", "rpy2r", "euler2r-ZXY", "euler2r-zxz"],
)
def test_three_arrays_broadcast(f):
    rng = np.random.default_rng(70)
    a = rng.uniform(-PI, PI, size=(4, 1))
    b = rng.uniform(-PI, PI, size=(1, 5))
    c = 0.25
    R = f(a, b, c)
    assert R.shape == (4, 5, 3, 3)
    for i, j in np.ndindex(4, 5):
        np.testing.assert_allclose(R[i, j], f(a[i, 0], b[0, j], c), atol=1e-15, rtol=0)
    np.testing.assert_allclose(
        f(np.stack(np.broadcast_arrays(a, b, c), axis=-1)), R, atol=1e-15, rtol=0
    )


# -- every sequence ---------------------------------------------------------------------


@pytest.mark.parametrize("seq", SEQUENCES)
def test_euler2r_closed_form_and_scipy(seq):
    rng = np.random.default_rng(71)
    a = rng.uniform(-PI, PI, size=(30, 3))
    lock = [(0.4, m, -1.1) for m in lock_middles(seq)]
    a = np.concatenate(
        [a, lock, [(0.4, m + d, -1.1) for m in lock_middles(seq) for d in (-1e-12, 1e-12)]]
    )
    R = pk.euler2r(seq, a)
    assert R.shape == (len(a), 3, 3)
    expected = np.array([euler_matrix(seq, *x) for x in a])
    assert max_err(R, expected) <= MATRIX_ATOL
    assert max_err(R, Rotation.from_euler(seq, a).as_matrix()) <= SCIPY_ATOL
    np.testing.assert_array_equal(pk.euler2tr(seq, a)[:, :3, :3], R)
    np.testing.assert_array_equal(pk.euler2tr(seq, a[0]), hom(R[0]))


@pytest.mark.parametrize("seq", [s for s in SEQUENCES if s.islower()])
def test_extrinsic_is_reversed_intrinsic(seq):
    a, b, c = 0.3, -0.7, 2.2
    np.testing.assert_allclose(
        pk.euler2r(seq, a, b, c), pk.euler2r(seq[::-1].upper(), c, b, a), atol=EPS, rtol=0
    )
    np.testing.assert_allclose(
        pk.tr2euler(pk.euler2r(seq, a, b, c), seq)[::-1],
        pk.tr2euler(pk.euler2r(seq, a, b, c), seq[::-1].upper()),
        atol=4 * EPS,
        rtol=0,
    )


@pytest.mark.parametrize("seq", SEQUENCES)
def test_tr2euler_against_scipy_away_from_lock(seq):
    a = _canonical_angles(300, 72, seq, 1e-3)
    R = pk.euler2r(seq, a)
    out = pk.tr2euler(R, seq)
    theirs = Rotation.from_matrix(R).as_euler(seq)
    s = _middle_sine(seq, a[:, 1])
    # Both read the angles with a conditioning of 1 / s (measured error <= 6 eps / s).
    for k in range(len(a)):
        assert _angle_err(out[k], theirs[k]) <= 16 * EPS / s[k]
        assert _angle_err(out[k], a[k]) <= 8 * EPS / s[k]
    _assert_ranges(out, seq)


@pytest.mark.parametrize("seq", SEQUENCES)
def test_tr2euler_round_trip_and_ranges(seq):
    R = np.concatenate([_random_rotations(200, 73), ALL_CURATED])
    out = pk.tr2euler(R, seq)
    assert out.shape == (len(R), 3)
    _assert_ranges(out, seq)
    _assert_roundtrip(R, pk.euler2r(seq, out), seq)
    for k in range(0, len(R), 23):
        np.testing.assert_allclose(out[k], pk.tr2euler(R[k], seq), atol=1e-15, rtol=0)


@pytest.mark.parametrize("seq", SEQUENCES)
@pytest.mark.parametrize(("a", "c"), [(0.4, -1.1), (-3.0, 2.9), (PI, PI), (0.0, 0.0)])
def test_tr2euler_gimbal_lock_first_angle_zero(seq, a, c):
    for middle in lock_middles(seq):
        R = euler_matrix(seq, a, middle, c)
        for out in (pk.tr2euler(R, seq), pk.tr2euler(R[None], seq)[0]):
            assert out[0] == 0.0
            assert abs(out[1] - middle) <= 2 * EPS
            _assert_ranges(out, seq)
            assert max_err(pk.euler2r(seq, out), R) <= roundtrip_bound(R, seq)
            # the same angles are a valid answer in scipy's convention
            np.testing.assert_allclose(
                Rotation.from_euler(seq, out).as_matrix(), R, atol=2 * SCIPY_ATOL, rtol=0
            )


@pytest.mark.parametrize("seq", SEQUENCES)
def test_tr2euler_near_lock(seq):
    for middle in lock_middles(seq):
        for d in (-1e-12, 1e-12, -1e-9, 1e-9):
            R = euler_matrix(seq, 0.4, middle + d, -1.1)
            out = pk.tr2euler(R, seq)
            _assert_ranges(out, seq)
            assert max_err(pk.euler2r(seq, out), R) <= roundtrip_bound(R, seq)


@pytest.mark.parametrize("seq", ["ZYZ", "XYZ", "zyx", "yxy"])
def test_euler_batch_equals_loop(seq):
    a = np.random.default_rng(74).uniform(-PI, PI, size=(2, 3, 3))
    R = pk.euler2r(seq, a)
    assert R.shape == (2, 3, 3, 3)
    out = pk.tr2euler(R, seq)
    assert out.shape == (2, 3, 3)
    for idx in np.ndindex(2, 3):
        np.testing.assert_allclose(R[idx], pk.euler2r(seq, *a[idx].tolist()), atol=1e-15, rtol=0)
        np.testing.assert_allclose(out[idx], pk.tr2euler(R[idx], seq), atol=1e-15, rtol=0)


@pytest.mark.parametrize("seq", ["ZYX", "xzx"])
def test_euler_degrees_and_4x4(seq):
    deg = np.random.default_rng(75).uniform(-180.0, 180.0, size=(6, 3))
    R = pk.euler2r(seq, deg, unit="deg")
    np.testing.assert_allclose(R, pk.euler2r(seq, np.deg2rad(deg)), atol=MATRIX_ATOL, rtol=0)
    out = pk.tr2euler(R, seq, unit="deg")
    np.testing.assert_allclose(out, np.rad2deg(pk.tr2euler(R, seq)), rtol=4 * EPS, atol=0)
    T = pk.euler2tr(seq, deg, unit="deg")
    np.testing.assert_array_equal(pk.tr2euler(T, seq), pk.tr2euler(R, seq))
    np.testing.assert_array_equal(pk.tr2euler(T[0], seq), pk.tr2euler(R[0], seq))


def test_zyz_sequence_is_eul():
    R = _random_rotations(50, 76)
    np.testing.assert_allclose(pk.tr2euler(R, "ZYZ"), pk.tr2eul(R), atol=1e-15, rtol=0)
    a = np.random.default_rng(77).uniform(-PI, PI, size=(50, 3))
    np.testing.assert_allclose(pk.euler2r("ZYZ", a), pk.eul2r(a), atol=1e-15, rtol=0)
