"""Tests of posekit.core.rotations: elementary rotations, skew matrices, isrot, trnorm."""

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
    Rx,
    Ry,
    Rz,
    hand_skew,
    max_err,
    quat_matrix,
)

ANGLES = (0.0, 1e-12, 0.3, -0.3, PI / 2, -PI / 2, 2.5, PI, -PI, 7.0, -100.0)
AXES = (("x", pk.rotx, Rx), ("y", pk.roty, Ry), ("z", pk.rotz, Rz))
AXIS_IDS = [a[0] for a in AXES]

# One elementary rotation is cos and sin placed in a matrix: NumPy's and math's cos and sin
# differ by at most an ulp, so the entries agree to EPS.
ELEMENTARY_ATOL = EPS


def _random_rotations(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.array([quat_matrix(q) for q in rng.normal(size=(n, 4))])


# -- rotx, roty, rotz -------------------------------------------------------------------


@pytest.mark.parametrize(("axis", "f", "ref"), AXES, ids=AXIS_IDS)
@pytest.mark.parametrize("theta", ANGLES)
def test_elementary_closed_form(axis, f, ref, theta):
    R = f(theta)
    assert R.shape == (3, 3)
    assert R.dtype == np.float64
    np.testing.assert_allclose(R, ref(theta), atol=ELEMENTARY_ATOL, rtol=0)


def test_elementary_written_out():
    c, s = math.cos(0.4), math.sin(0.4)
    np.testing.assert_array_equal(pk.rotx(0.4), [[1, 0, 0], [0, c, -s], [0, s, c]])
    np.testing.assert_array_equal(pk.roty(0.4), [[c, 0, s], [0, 1, 0], [-s, 0, c]])
    np.testing.assert_array_equal(pk.rotz(0.4), [[c, -s, 0], [s, c, 0], [0, 0, 1]])


@pytest.mark.parametrize(("axis", "f", "ref"), AXES, ids=AXIS_IDS)
def test_elementary_against_scipy(axis, f, ref):
    thetas = np.random.default_rng(11).uniform(-2 * PI, 2 * PI, size=50)
    expected = Rotation.from_euler(axis, thetas[:, None]).as_matrix()
    np.testing.assert_allclose(f(thetas), expected, atol=4 * EPS, rtol=0)


@pytest.mark.parametrize(("axis", "f", "ref"), AXES, ids=AXIS_IDS)
def test_elementary_active_right_hand(axis, f, ref):
    # A quarter turn about x takes y to z, about y takes z to x, about z takes x to y.
    k = "xyz".index(axis)
    e = np.eye(3)
    np.testing.assert_allclose(f(PI / 2) @ e[(k + 1) % 3], e[(k + 2) % 3], atol=EPS, rtol=0)


@pytest.mark.parametrize(("axis", "f", "ref"), AXES, ids=AXIS_IDS)
@pytest.mark.parametrize("deg", [0.0, 30.0, -45.0, 90, 180, 270.0, 1e-10])
def test_elementary_degrees(axis, f, ref, deg):
    np.testing.assert_allclose(
        f(deg, unit="deg"), ref(math.radians(deg)), atol=ELEMENTARY_ATOL, rtol=0
    )


@pytest.mark.parametrize(("axis", "f", "ref"), AXES, ids=AXIS_IDS)
def test_elementary_degrees_batched(axis, f, ref):
    deg = np.array([[0.0, 30.0, 90.0], [-60.0, 180.0, 359.0]])
    np.testing.assert_allclose(f(deg, unit="deg"), f(np.deg2rad(deg)), atol=ELEMENTARY_ATOL, rtol=0)


def test_elementary_unit_rad_is_default():
    np.testing.assert_array_equal(pk.rotx(0.7, unit="rad"), pk.rotx(0.7))


@pytest.mark.parametrize(("axis", "f", "ref"), AXES, ids=AXIS_IDS)
@pytest.mark.parametrize("shape", [(), (3,), (2, 3), (1, 1, 2)])
def test_elementary_batch_shape_and_loop(axis, f, ref, shape):
    thetas = np.random.default_rng(12).uniform(-PI, PI, size=shape)
    R = f(thetas)
    assert R.shape == (*shape, 3, 3)
    assert R.dtype == np.float64
    for idx in np.ndindex(*shape):
        np.testing.assert_allclose(R[idx], f(float(thetas[idx])), atol=1e-15, rtol=0)
        np.testing.assert_allclose(R[idx], ref(thetas[idx]), atol=ELEMENTARY_ATOL, rtol=0)


@pytest.mark.parametrize(
    "theta", [1, 0.5, np.float64(0.5), np.float32(0.5), np.int64(1), np.array(0.5), [0.5]]
)
def test_elementary_accepts_scalar_types(theta):
    R = pk.rotx(theta)
    expected_shape = (1, 3, 3) if isinstance(theta, list) else (3, 3)
    assert R.shape == expected_shape
    tol = 1e-7 if isinstance(theta, np.float32) else ELEMENTARY_ATOL
    np.testing.assert_allclose(R.reshape(3, 3), Rx(float(np.ravel(theta)[0])), atol=tol, rtol=0)


def test_elementary_empty_batch():
    assert pk.rotz(np.zeros((0,))).shape == (0, 3, 3)


# -- skew and vex -----------------------------------------------------------------------


def test_skew_closed_form():
    np.testing.assert_array_equal(pk.skew([1.0, 2.0, 3.0]), [[0, -3, 2], [3, 0, -1], [-2, 1, 0]])


def test_skew_cross_product_and_vex_round_trip():
    rng = np.random.default_rng(13)
    v = rng.normal(size=(4, 5, 3))
    w = rng.normal(size=(4, 5, 3))
    S = pk.skew(v)
    assert S.shape == (4, 5, 3, 3)
    np.testing.assert_array_equal(S, -np.swapaxes(S, -1, -2))
    np.testing.assert_allclose((S @ w[..., None])[..., 0], np.cross(v, w), atol=4 * EPS * 9, rtol=0)
    np.testing.assert_array_equal(pk.vex(S), v)
    for idx in np.ndindex(4, 5):
        np.testing.assert_array_equal(S[idx], hand_skew(v[idx]))


def test_vex_closed_form_and_skew_of_vex():
    S = np.array([[0.0, -3.0, 2.0], [3.0, 0.0, -1.0], [-2.0, 1.0, 0.0]])
    np.testing.assert_array_equal(pk.vex(S), [1.0, 2.0, 3.0])
    np.testing.assert_array_equal(pk.skew(pk.vex(S)), S)


def test_vex_reads_the_skew_symmetric_part():
    rng = np.random.default_rng(14)
    M = rng.normal(size=(6, 3, 3))
    A = 0.5 * (M - np.swapaxes(M, -1, -2))
    np.testing.assert_allclose(pk.vex(M), pk.vex(A), atol=2 * EPS * 4, rtol=0)
    # a symmetric matrix has no skew-symmetric part
    np.testing.assert_array_equal(pk.vex(M + np.swapaxes(M, -1, -2)), np.zeros((6, 3)))


def test_skew_shapes():
    assert pk.skew(np.zeros(3)).shape == (3, 3)
    assert pk.skew(np.zeros((2, 3))).shape == (2, 3, 3)
    assert pk.vex(np.zeros((2, 1, 3, 3))).shape == (2, 1, 3)


def test_skewa_closed_form_translation_first():
    X = pk.skewa([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    expected = np.zeros((4, 4))
    expected[:3, :3] = hand_skew([4.0, 5.0, 6.0])
    expected[:3, 3] = [1.0, 2.0, 3.0]
    np.testing.assert_array_equal(X, expected)


def test_skewa_vexa_round_trip_batched():
    rng = np.random.default_rng(15)
    x = rng.normal(size=(3, 2, 6))
    X = pk.skewa(x)
    assert X.shape == (3, 2, 4, 4)
    np.testing.assert_array_equal(X[..., 3, :], np.zeros((3, 2, 4)))
    np.testing.assert_array_equal(X[..., :3, :3], pk.skew(x[..., 3:]))
    np.testing.assert_array_equal(X[..., :3, 3], x[..., :3])
    np.testing.assert_array_equal(pk.vexa(X), x)
    np.testing.assert_array_equal(pk.skewa(pk.vexa(X)), X)


# -- isrot ------------------------------------------------------------------------------


@pytest.mark.parametrize("name", CURATED_NAMES)
def test_isrot_true_for_curated(name):
    result = pk.isrot(CURATED[name])
    assert result is True


def test_isrot_batched_returns_bool_array():
    R = _random_rotations(12, 16).reshape(3, 4, 3, 3)
    ok = pk.isrot(R)
    assert isinstance(ok, np.ndarray)
    assert ok.dtype == np.bool_
    assert ok.shape == (3, 4)
    assert ok.all()


def test_isrot_single_returns_python_bool():
    assert pk.isrot(pk.rotx(0.3)) is True
    assert pk.isrot(2 * pk.rotx(0.3)) is False
    assert pk.isrot(np.eye(3).tolist()) is True
    assert pk.isrot(np.eye(3, dtype=int)) is True


def test_isrot_false_cases():
    R = pk.rotz(0.4) @ pk.rotx(1.1)
    nan = R.copy()
    nan[1, 2] = np.nan
    inf = R.copy()
    inf[0, 0] = np.inf
    bad = np.stack(
        [
            R,
            1.001 * R,  # scaled
            R @ np.diag([1.0, 1.0, -1.0]),  # reflection, det -1
            -R,  # det -1
            -np.eye(3),  # inversion
            nan,
            inf,
            np.zeros((3, 3)),
        ]
    )
    np.testing.assert_array_equal(pk.isrot(bad), [True] + [False] * 7)
    for M in bad[1:]:
        assert pk.isrot(M) is False


def test_isrot_atol():
    R = pk.rotx(0.3).copy()
    R[0, 1] += 1e-5  # |RᵀR - I| is then about 1e-5
    assert pk.isrot(R) is False
    assert pk.isrot(R, atol=1e-4) is True
    assert pk.isrot(R, atol=1e-6) is False
    assert pk.isrot(np.eye(3), atol=0.0) is True
    with pytest.raises(ValueError, match="atol"):
        pk.isrot(np.eye(3), atol=-1e-3)


def test_isrot_float32_default_tolerance():
    R = (pk.roty(0.7) @ pk.rotx(0.2)).astype(np.float32)
    assert pk.isrot(R) is True  # rounding to float32 is about 6e-8
    R64 = R.astype(np.float64)
    assert pk.isrot(R64) is True  # the same matrix in float64 is 1e-8 off orthonormal
    assert pk.isrot(R64, atol=1e-10) is False
    off = R + np.float32(5e-5)  # about 1e-4 off orthonormal
    assert pk.isrot(off) is False
    assert pk.isrot(off, atol=1e-3) is True


# -- trnorm -----------------------------------------------------------------------------

# Orthonormality and det of trnorm's output: each entry of RᵀR is a 3-term dot product of
# entries of size <= 1; after the Newton polish the output is orthonormal to ~3 ulp of 1,
# and the check itself rounds once more.
ORTH_ATOL = 2e-15
DET_ATOL = 1e-15


def _polar_inputs(n: int, seed: int, sv: tuple[float, float, float]):
    """``M = R0 Q diag(sv) Qᵀ``: its nearest proper rotation is R0 by construction.

    With all sv > 0 this is the polar decomposition; with ``sv[2] < 0`` and
    ``|sv[2]| < sv[1]``, flipping the smallest singular direction gives R0 again.
    """
    R0 = _random_rotations(n, seed)
    Q = _random_rotations(n, seed + 1)
    M = R0 @ Q @ np.diag(sv) @ np.swapaxes(Q, -1, -2)
    return R0, M


def _assert_proper(out):
    assert np.abs(np.swapaxes(out, -1, -2) @ out - np.eye(3)).max() <= ORTH_ATOL
    assert np.abs(np.linalg.det(out) - 1.0).max() <= DET_ATOL


def test_trnorm_perturbed_rotations():
    R0, M = _polar_inputs(200, 17, (1.1, 1.0, 0.9))
    out = pk.trnorm(M)
    _assert_proper(out)
    # The polar factor is well conditioned (2 / (σi + σj) < 1.2), but LAPACK's SVD carries
    # some ten ulp into the singular vectors; measured up to 5e-15.
    assert max_err(out, R0) <= 1e-14


def test_trnorm_nearest_proper_rotation_of_det_minus_one():
    R0, M = _polar_inputs(200, 18, (1.25, 1.0, -0.25))
    assert (np.linalg.det(M) < 0).all()
    out = pk.trnorm(M)
    _assert_proper(out)
    # Condition 2 / (σ2 - |σ3|) = 2.7 on top of the SVD's own error; measured up to 1.2e-14.
    assert max_err(out, R0) <= 2e-14


def test_trnorm_noisy_and_reflected():
    rng = np.random.default_rng(19)
    R0 = _random_rotations(100, 20)
    _assert_proper(pk.trnorm(R0 + 1e-3 * rng.normal(size=R0.shape)))
    _assert_proper(pk.trnorm(R0 @ np.diag([1.0, 1.0, -1.0])))
    _assert_proper(pk.trnorm(-R0))
    _assert_proper(pk.trnorm(10 * rng.normal(size=(100, 3, 3))))


def test_trnorm_fixes_rotations():
    R = np.concatenate([_random_rotations(200, 21), np.array(list(CURATED.values()))])
    out = pk.trnorm(R)
    _assert_proper(out)
    assert max_err(out, R) <= 1e-15
    np.testing.assert_allclose(pk.trnorm(np.eye(3)), np.eye(3), atol=EPS, rtol=0)


def test_trnorm_scaled_rotation():
    R = pk.rotx(0.3)
    np.testing.assert_allclose(pk.trnorm(1.01 * R), R, atol=1e-15, rtol=0)
    np.testing.assert_allclose(pk.trnorm(0.5 * R), R, atol=1e-15, rtol=0)


def test_trnorm_rank_two_is_unique():
    np.testing.assert_allclose(pk.trnorm(np.diag([1.0, 1.0, 0.0])), np.eye(3), atol=EPS, rtol=0)
    np.testing.assert_allclose(pk.trnorm(np.diag([2.0, 1.0, 0.0])), np.eye(3), atol=EPS, rtol=0)


def test_trnorm_homogeneous_keeps_translation():
    rng = np.random.default_rng(22)
    R0, M = _polar_inputs(5, 23, (1.1, 1.0, 0.9))
    T = np.zeros((5, 4, 4))
    T[:, :3, :3] = M
    T[:, :3, 3] = rng.normal(size=(5, 3))
    T[:, 3, :] = [0.1, 0.2, 0.3, 2.0]  # garbage bottom row
    out = pk.trnorm(T)
    assert out.shape == (5, 4, 4)
    np.testing.assert_array_equal(out[:, :3, 3], T[:, :3, 3])
    np.testing.assert_array_equal(out[:, 3, :], np.tile([0.0, 0.0, 0.0, 1.0], (5, 1)))
    np.testing.assert_array_equal(out[:, :3, :3], pk.trnorm(M))
    assert max_err(out[:, :3, :3], R0) <= 1e-14
    np.testing.assert_array_equal(T[:, 3, :], np.tile([0.1, 0.2, 0.3, 2.0], (5, 1)))


def test_trnorm_batch_equals_loop():
    _, M = _polar_inputs(6, 24, (1.2, 1.0, 0.8))
    M = M.reshape(2, 3, 3, 3)
    out = pk.trnorm(M)
    for idx in np.ndindex(2, 3):
        np.testing.assert_allclose(out[idx], pk.trnorm(M[idx]), atol=1e-15, rtol=0)


@pytest.mark.parametrize(
    "M",
    [
        np.zeros((3, 3)),
        np.diag([1.0, 0.0, 0.0]),
        np.outer([1.0, 2.0, 3.0], [0.5, -1.0, 2.0]),
        np.stack([np.eye(3), np.zeros((3, 3))]),
        np.zeros((4, 4)),
    ],
    ids=["zero", "rank1-diag", "rank1-outer", "batch-with-zero", "hom-zero"],
)
def test_trnorm_rank_below_two_raises(M):
    with pytest.raises(ValueError, match=r"R: .*rank below 2"):
        pk.trnorm(M)
