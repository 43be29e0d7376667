"""SO3, and the rotation API that SO3, SE3 and UnitQuaternion share.

Every constructor agrees with its core function and round-trips with its conversion; every
documented error of the SO3 constructor is raised with its message.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from scipy.spatial.transform import Rotation

import posekit as pk
from posekit import SE3, SO3, UnitQuaternion
from strategies import EXTRINSIC, INTRINSIC, any_rotations

ROTATION_CLASSES = (SO3, SE3, UnitQuaternion)
each_rotation_class = pytest.mark.parametrize("cls", ROTATION_CLASSES, ids=lambda c: c.__name__)
RNG = np.random.default_rng(20240614)


def core_array(cls: type, R: np.ndarray) -> np.ndarray:
    """What ``cls`` should hold for the core's rotation matrices R."""
    if cls is SE3:
        return pk.r2t(R)
    if cls is UnitQuaternion:
        return pk.r2q(R)
    return R


def angles(n: int, middle: tuple[float, float]) -> np.ndarray:
    """``(n, 3)`` angles inside the canonical ranges, away from the singularities."""
    a = RNG.uniform(-3.1, 3.1, size=(n, 3))
    a[:, 1] = RNG.uniform(*middle, size=n)
    return a


# -- constructors agree with the core ----------------------------------------------------------


@each_rotation_class
@pytest.mark.parametrize(
    ("name", "core"), [("Rx", pk.rotx), ("Ry", pk.roty), ("Rz", pk.rotz)], ids=["x", "y", "z"]
)
def test_elementary_rotations_are_the_core_ones(cls: type, name: str, core: object) -> None:
    theta = np.array([0.0, 0.3, -2.0, math.pi])
    make = getattr(cls, name)
    np.testing.assert_array_equal(make(theta).A, core_array(cls, core(theta)))  # type: ignore[operator]
    np.testing.assert_array_equal(make(0.3).A, core_array(cls, core(0.3)))  # type: ignore[operator]
    deg = make(90, unit="deg")
    np.testing.assert_array_equal(deg.A, core_array(cls, core(90, unit="deg")))  # type: ignore[operator]


@each_rotation_class
def test_angle_constructors_are_the_core_ones(cls: type) -> None:
    a = angles(6, (0.1, 3.0)).reshape(2, 3, 3)
    np.testing.assert_array_equal(cls.Eul(a).A, core_array(cls, pk.eul2r(a)))
    np.testing.assert_array_equal(
        cls.Eul(0.1, 0.2, 0.3).A, core_array(cls, pk.eul2r(0.1, 0.2, 0.3))
    )
    for order in ("xyz", "zyx"):
        R = pk.rpy2r(a, order=order, unit="deg")
        np.testing.assert_array_equal(cls.RPY(a, order=order, unit="deg").A, core_array(cls, R))
    for seq in ("ZYX", "xzx"):
        np.testing.assert_array_equal(cls.Euler(seq, a).A, core_array(cls, pk.euler2r(seq, a)))


@each_rotation_class
def test_vector_constructors_are_the_core_ones(cls: type) -> None:
    o, a = RNG.normal(size=(4, 3)), RNG.normal(size=(4, 3))
    np.testing.assert_array_equal(cls.OA(o, a).A, core_array(cls, pk.oa2r(o, a)))
    theta = RNG.uniform(-3, 3, size=4)
    np.testing.assert_array_equal(cls.AngVec(theta, a).A, core_array(cls, pk.angvec2r(theta, a)))


@pytest.mark.parametrize("shape", [(), 7, (2, 3)])
def test_rand_is_the_core_sampler_and_is_seeded(shape: int | tuple[int, ...]) -> None:
    np.testing.assert_array_equal(SO3.Rand(shape, rng=5).A, pk.rand_r(5, shape))
    np.testing.assert_array_equal(UnitQuaternion.Rand(shape, rng=5).A, pk.rand_q(5, shape))
    np.testing.assert_array_equal(SE3.Rand(shape, rng=5).A, pk.rand_tr(5, shape))
    g1, g2 = np.random.default_rng(9), np.random.default_rng(9)
    assert np.all(SO3.Rand(shape, rng=g1) == SO3.Rand(shape, rng=g2))


def test_rand_is_uniform() -> None:
    R = SO3.Rand(4000, rng=np.random.default_rng(3)).A
    np.testing.assert_allclose(R.mean(axis=0), 0.0, atol=0.05)  # E[R] = 0 under Haar measure
    theta, _ = SO3(R).angvec()  # angle density (1 - cos θ) / π: mean π/2 + 2/π
    assert abs(theta.mean() - (math.pi / 2 + 2 / math.pi)) < 0.05


# -- constructors round-trip with their conversions --------------------------------------------


@each_rotation_class
def test_eul_round_trips(cls: type) -> None:
    a = angles(20, (0.05, math.pi - 0.05))
    x = cls.Eul(a)
    np.testing.assert_allclose(x.eul(), a, atol=1e-12)
    np.testing.assert_allclose(cls.Eul(x.eul(flip=True)).A, x.A, atol=1e-12)
    np.testing.assert_allclose(cls.Eul(a, unit="deg").eul(unit="deg"), a, atol=1e-12)


@each_rotation_class
@pytest.mark.parametrize("order", ["xyz", "zyx"])
def test_rpy_round_trips(cls: type, order: str) -> None:
    a = angles(20, (-1.5, 1.5))
    np.testing.assert_allclose(cls.RPY(a, order=order).rpy(order=order), a, atol=1e-12)


@each_rotation_class
@pytest.mark.parametrize("seq", INTRINSIC + EXTRINSIC)
def test_euler_round_trips(cls: type, seq: str) -> None:
    proper = seq[0].lower() == seq[2].lower()
    a = angles(8, (0.05, math.pi - 0.05) if proper else (-1.5, 1.5))
    np.testing.assert_allclose(cls.Euler(seq, a).euler(seq), a, atol=1e-12)


@each_rotation_class
def test_angvec_and_elementary_round_trip(cls: type) -> None:
    theta = RNG.uniform(0.01, math.pi - 0.01, size=10)
    axis = RNG.normal(size=(10, 3))
    axis /= np.linalg.norm(axis, axis=-1, keepdims=True)
    t, v = cls.AngVec(theta, 3.0 * axis).angvec()
    np.testing.assert_allclose(t, theta, atol=1e-12)
    np.testing.assert_allclose(v, axis, atol=1e-12)
    for name, e in (("Rx", [1, 0, 0]), ("Ry", [0, 1, 0]), ("Rz", [0, 0, 1])):
        t, v = getattr(cls, name)(theta).angvec(unit="rad")
        np.testing.assert_allclose(t, theta, atol=1e-12)
        np.testing.assert_allclose(v, np.broadcast_to(e, (10, 3)), atol=1e-12)
    t, v = cls.AngVec(30, [0, 0, 1], unit="deg").angvec(unit="deg")
    assert abs(float(t) - 30.0) < 1e-12


@pytest.mark.parametrize("cls", [SO3, SE3])
def test_oa_round_trips_through_the_columns(cls: type) -> None:
    x = cls.Rand(6, rng=4)
    assert np.all(cls.OA(x.o, x.a).isclose(cls(x.R) if cls is SO3 else cls(x.SO3())))
    np.testing.assert_array_equal(np.stack((x.n, x.o, x.a), axis=-1), x.R)


def test_oa_round_trips_for_unit_quaternions() -> None:
    q = UnitQuaternion.Rand(6, rng=4)
    R = q.R
    assert np.all(UnitQuaternion.OA(R[..., :, 1], R[..., :, 2]).isclose(q))


@given(any_rotations())
def test_every_rotation_passes_the_check_and_round_trips(R: np.ndarray) -> None:
    r = SO3(R)
    q = r.UnitQuaternion()
    assert SO3(q).isclose(r, atol=1e-14)
    assert SO3.from_scipy(r.to_scipy()).isclose(r, atol=1e-14)
    assert UnitQuaternion(R) == q
    assert SE3(r).SO3() == r


# -- the SO3 object --------------------------------------------------------------------------


def test_identity_and_parts() -> None:
    np.testing.assert_array_equal(SO3().A, np.eye(3))
    assert SO3() == SO3.identity()
    R = SO3.RPY(0.1, 0.2, 0.3)
    np.testing.assert_array_equal(R.R, R.A)
    assert np.shares_memory(R.R, R.A)  # a read-only view, no copy
    np.testing.assert_array_equal(R.n, R.A[:, 0])
    np.testing.assert_array_equal(R.o, R.A[:, 1])
    np.testing.assert_array_equal(R.a, R.A[:, 2])


def test_conversions_are_the_core_functions() -> None:
    R = SO3.Rand((2, 3), rng=8)
    np.testing.assert_array_equal(R.eul(), pk.tr2eul(R.A))
    np.testing.assert_array_equal(R.eul(flip=True, unit="deg"), pk.tr2eul(R.A, True, "deg"))
    np.testing.assert_array_equal(R.rpy("zyx", "deg"), pk.tr2rpy(R.A, "zyx", "deg"))
    np.testing.assert_array_equal(R.euler("YXZ"), pk.tr2euler(R.A, "YXZ"))
    for got, want in zip(R.angvec(), pk.tr2angvec(R.A), strict=True):
        np.testing.assert_array_equal(got, want)
    np.testing.assert_array_equal(R.UnitQuaternion().A, pk.r2q(R.A))
    np.testing.assert_array_equal(SO3(R.UnitQuaternion()).A, pk.q2r(pk.r2q(R.A)))


def test_norm_reorthonormalises_like_trnorm() -> None:
    R = SO3.Rand(4, rng=2)
    drifted = SO3(R.A + 1e-6 * RNG.normal(size=(4, 3, 3)), check=False)
    with pytest.raises(ValueError, match="expected a rotation matrix"):
        SO3(drifted.A)
    fixed = drifted.norm()
    np.testing.assert_array_equal(fixed.A, pk.trnorm(drifted.A))
    assert np.all(fixed.isclose(R, atol=1e-5))
    assert np.all(pk.isrot(SO3(fixed.A).A))


def test_constructing_from_an_object_of_the_same_class() -> None:
    R = SO3.Rand(4, rng=1)
    assert np.all(SO3(R) == R)
    T = SE3.Rand(4, rng=1)
    assert np.all(SE3(T) == T)


def test_check_false_takes_the_array_as_it_is() -> None:
    M = 2.0 * np.eye(3)
    R = SO3(M, check=False)
    np.testing.assert_array_equal(R.A, M)
    assert not np.shares_memory(R.A, M)


def test_float32_keeps_its_precision_and_tolerance() -> None:
    R32 = pk.rotx(0.3).astype(np.float32)
    R = SO3(R32)
    assert R.A.dtype == np.float32
    assert (R * R).A.dtype == np.float32
    SO3(R32 + np.float32(1e-5))  # within the float32 tolerance 1e-4
    with pytest.raises(ValueError, match=r"\|RᵀR - I\| <= 0\.0001"):
        SO3(R32 + np.float32(1e-3))


def test_inputs_are_converted_like_the_core() -> None:
    assert SO3([[1, 0, 0], [0, 1, 0], [0, 0, 1]]) == SO3()
    assert SO3(np.eye(3, dtype=int)) == SO3()


def test_atol() -> None:
    M = pk.rotx(0.3) + 1e-5
    with pytest.raises(ValueError, match=r"max \|RᵀR - I\| = 2\.\d*e-05"):
        SO3(M)
    assert SO3(M, atol=1e-4).isclose(SO3.Rx(0.3), atol=1e-4)


def test_isclose_and_equality() -> None:
    a = SO3.Rx([0.1, 0.2])
    b = SO3.Rx([0.1, 0.2 + 1e-9])
    np.testing.assert_array_equal(a == b, [True, False])
    np.testing.assert_array_equal(a != b, [False, True])
    np.testing.assert_array_equal(a.isclose(b), [True, False])
    np.testing.assert_array_equal(a.isclose(b, atol=1e-8), [True, True])
    assert (SO3() == SE3()) is False
    assert SO3() != SE3()


# -- interop ---------------------------------------------------------------------------------


@pytest.mark.parametrize("shape", [(), (4,), (2, 3)])
def test_scipy_interop(shape: tuple[int, ...]) -> None:
    R = SO3.Rand(shape, rng=6)
    r = R.to_scipy()
    assert isinstance(r, Rotation)
    np.testing.assert_allclose(r.as_matrix(), R.A, atol=1e-15)
    assert np.all(SO3.from_scipy(r).isclose(R, atol=1e-15))
    single = SO3.from_scipy(Rotation.from_rotvec([0.0, 0.0, 0.3]))
    assert single.shape == ()
    assert single.isclose(SO3.Rz(0.3), atol=1e-15)


# -- documented errors -------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("arg", "error", "match"),
    [
        (np.eye(4), ValueError, r"R: expected shape \(\.\.\., 3, 3\), got shape \(4, 4\)"),
        ([1, 2, 3], ValueError, r"R: expected shape \(\.\.\., 3, 3\), got shape \(3,\)"),
        (1.01 * np.eye(3), ValueError, r"got max \|RᵀR - I\| = 0\.0201 and det R = 1\.0303"),
        (np.diag([1.0, -1.0, 1.0]), ValueError, r"det R = -1 \(a reflection, not a rotation\)"),
        (np.zeros((3, 3)), ValueError, r"max \|RᵀR - I\| = 1 and det R = 0"),
        (np.full((3, 3), np.nan), ValueError, "R: expected finite numbers"),
        ("abc", TypeError, "R: expected real numbers, got strings"),
        (SE3(), TypeError, r"R: expected an array .* got a SE3; convert .* T\.SO3\(\)"),
    ],
)
def test_constructor_errors(arg: object, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        SO3(arg)


def test_the_error_names_the_bad_pose_of_a_batch() -> None:
    M = np.stack([np.eye(3)] * 4)
    M[2, 0, 0] = 1.5
    with pytest.raises(ValueError, match=r"\(at batch index \(2,\)\)"):
        SO3(M)


def test_bad_atol_and_units() -> None:
    with pytest.raises(ValueError, match="atol: expected a non-negative number"):
        SO3(np.eye(3), atol=-1.0)
    with pytest.raises(ValueError, match="unit: expected 'rad' or 'deg'"):
        SO3.Rx(0.3, unit="grad")
    with pytest.raises(ValueError, match="seq: expected three axis letters"):
        SO3.Euler("XXY", 0.1, 0.2, 0.3)
    with pytest.raises(ValueError, match="order: expected one of 'xyz', 'zyx'"):
        SO3.RPY(0.1, 0.2, 0.3, order="yxz")
    with pytest.raises(ValueError, match="o and a: expected non-parallel vectors"):
        SO3.OA([0, 0, 1], [0, 0, 2])


@pytest.mark.parametrize(
    ("op", "match"),
    [
        (lambda: SO3() * SE3(), r"SO3 \* SE3: only poses of the same class compose"),
        (lambda: SO3() @ SE3(), r"SO3 @ SE3: only poses of the same class compose"),
        (lambda: SO3() * UnitQuaternion(), r"SO3 \* UnitQuaternion: only poses of the same"),
        (lambda: SO3() * 2.0, r"SO3 \* float: poses do not scale by numbers"),
        (lambda: 2 * SO3(), r"int \* SO3: poses do not scale by numbers"),
        (lambda: np.ones(3) * SO3(), r"ndarray \* SO3: points go on the right"),
        (lambda: np.ones(3) @ SO3(), r"ndarray @ SO3: points go on the right"),
        (lambda: SO3() @ np.ones(3), r"SO3 @ ndarray: @ composes poses"),
        (lambda: SO3() * "x", r"SO3 \* str: expected a SO3 or points of shape \(\.\.\., 3\)"),
        (lambda: SO3().isclose(SE3()), "other: expected SO3, got SE3"),
        (lambda: SO3.from_scipy(np.eye(3)), "rotation: expected a scipy.spatial.transform"),
    ],
)
def test_operator_errors(op: object, match: str) -> None:
    with pytest.raises(TypeError, match=match):
        op()  # type: ignore[operator]


def test_points_errors() -> None:
    with pytest.raises(ValueError, match=r"points: expected shape \(\.\.\., 3\), got shape \(2,\)"):
        SO3() * [1.0, 2.0]
    with pytest.raises(ValueError, match=r"T and points: batch shapes \(4,\) and \(3,\)"):
        SO3.Rx(np.zeros(4)) * np.ones((3, 3))


def test_concatenate_errors() -> None:
    with pytest.raises(ValueError, match="items: expected at least one SO3, got none"):
        SO3.concatenate([])
    with pytest.raises(TypeError, match=r"items\[1\]: expected SO3, got SE3"):
        SO3.concatenate([SO3(), SE3()])
    with pytest.raises(ValueError, match=r"batch shapes \(2, 3\), \(2, 4\) do not join"):
        SO3.concatenate([SO3.identity((2, 3)), SO3.identity((2, 4))])


def test_identity_shape_errors() -> None:
    with pytest.raises(ValueError, match="shape: expected non-negative ints"):
        SO3.identity(-1)
    with pytest.raises(TypeError, match="shape: expected an int or a tuple of ints"):
        SO3.identity(2.5)  # type: ignore[arg-type]
