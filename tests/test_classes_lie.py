"""The Lie-group layer of the pose classes: Exp, log, interp, mean, angle and Ad.

Each method agrees with its core function exactly (the classes hold no maths), over the
batch shapes (), (1,), (5,), (2, 3); the round trips exp(log(X)) == X and log(exp(x)) == x
hold through the classes over random samples, near the identity (both sides of the
Taylor switch at θ = 0.1) and near and at π; and every documented error is raised with its
message. Tolerances were measured over the seeded samples of each test; the measured
maximum is in the comment.
"""

from __future__ import annotations

import math
import zlib
from typing import Any

import numpy as np
import pytest

import posekit as pk
from posekit import SE3, SO3, Twist3, UnitQuaternion

PI = math.pi
EPS = float(np.finfo(np.float64).eps)
SHAPES = ((), (1,), (5,), (2, 3))
MATRIX_CLASSES = (SO3, SE3)
GROUPS = (SO3, SE3, UnitQuaternion)
each_shape = pytest.mark.parametrize("shape", SHAPES, ids=str)
each_matrix_class = pytest.mark.parametrize("cls", MATRIX_CLASSES, ids=lambda c: c.__name__)
each_group = pytest.mark.parametrize("cls", GROUPS, ids=lambda c: c.__name__)

#: Angles near the identity, with both sides of the Taylor switch at θ = 0.1.
SMALL = (1e-12, 1e-9, 1e-6, 1e-3, 0.1 - 1e-9, 0.1, 0.1 + 1e-9)
MIDDLE = (0.3, 1.0, 2.0, 3.0)
NEAR_PI = (PI - 1e-3, PI - 1e-6, PI - 1e-9, PI - 1e-12)

#: Exp(log(R)) - R: measured 1.3e-15 (random, near 0, near and at π).
ATOL_EXPLOG_R = 2e-15
#: Exp(log(T)) - T with |t_i| <= 5: measured 4.4e-15.
ATOL_EXPLOG_T = 6e-15
#: |log(Exp(ω)) - ω| / |ω| for |ω| < π: measured 3.3e-16.
RTOL_LOGEXP_W = 8e-16
#: |log(Exp(ξ)) - ξ| / |ξ| with |v_i| <= 5: measured 6.1e-16.
RTOL_LOGEXP_XI = 1e-15
#: Means against the known one (rotations symmetric about it, or all the weight on it):
#: measured 1.6e-15.
ATOL_MEAN = 2.5e-15
#: Interpolation against R0 Exp(s log(R0ᵀ R1)): measured 1.0e-15.
ATOL_GEODESIC = 1.5e-15
#: Batch against a loop of single calls (the core's fast paths round differently):
#: angles and interpolation measured 8.9e-16; logs within 1 ulp of their largest entry.
ATOL_LOOP = 1.5e-15
#: T Exp(x) T⁻¹ against Exp(Ad(T) x), |t_i| <= 1 and |v_i| <= 5: measured 4.9e-15.
ATOL_ADJOINT = 7e-15


@pytest.fixture
def rng(request: pytest.FixtureRequest) -> np.random.Generator:
    return np.random.default_rng(zlib.crc32(request.node.name.encode()))


def sample(cls: type, shape: tuple[int, ...], rng: np.random.Generator) -> Any:
    if cls is SE3:
        return SE3.Rand(shape, rng=rng, trange=(-5.0, 5.0))
    return cls.Rand(shape, rng=rng)


def axes(rng: np.random.Generator, n: int) -> np.ndarray:
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def tangent(cls: type, shape: tuple[int, ...], rng: np.random.Generator) -> np.ndarray:
    """Rotation vectors (SO3) or twists (SE3) with angles in [0, π)."""
    w = rng.normal(size=(*shape, 3))
    w *= (rng.uniform(0.0, 3.0, shape) / np.linalg.norm(w, axis=-1))[..., None]
    if cls is SO3:
        return w
    return np.concatenate((rng.uniform(-5.0, 5.0, (*shape, 3)), w), axis=-1)


def exp(cls: type, x: np.ndarray) -> Any:
    """``cls.Exp(x)``. A (2, 3) grid of rotation vectors, shape (2, 3, 3), would read as
    skew matrices (the core's rule: the trailing shape decides), so it goes in as
    (2, 3, 1, 3) and comes out indexed back to (2, 3)."""
    if cls is SO3 and x.shape[-2:] == (3, 3):
        return SO3.Exp(x[..., None, :])[..., 0]
    return cls.Exp(x)


def max_err(a: object, b: object) -> float:
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))))


# -- the classes are the core functions ----------------------------------------------------


@each_matrix_class
@each_shape
def test_exp_and_log_are_trexp_and_trlog(
    cls: type, shape: tuple[int, ...], rng: np.random.Generator
) -> None:
    x = tangent(cls, shape, rng)
    X = exp(cls, x)
    assert type(X) is cls
    assert X.shape == shape
    np.testing.assert_array_equal(X.A, pk.trexp(x[..., None, :])[..., 0, :, :])
    matrix = pk.skew(x) if cls is SO3 else pk.skewa(x)
    np.testing.assert_array_equal(cls.Exp(matrix).A, pk.trexp(matrix))
    np.testing.assert_array_equal(X.log(), pk.trlog(X.A))
    np.testing.assert_array_equal(X.log(twist=True), pk.trlog(X.A, twist=True))
    assert np.all(cls(X.A).isclose(X, atol=0))  # passes the constructor's check
    assert not X.A.flags.writeable


@each_matrix_class
@each_shape
def test_interp_mean_angle_ad_are_the_core_functions(
    cls: type, shape: tuple[int, ...], rng: np.random.Generator
) -> None:
    a, b = sample(cls, shape, rng), sample(cls, shape, rng)
    s = rng.uniform(-0.5, 1.5, shape)
    np.testing.assert_array_equal(a.interp(b, s).A, pk.trinterp(a.A, b.A, s))
    np.testing.assert_array_equal(a.interp(b, 0.3).A, pk.trinterp(a.A, b.A, 0.3))
    np.testing.assert_array_equal(a.interp(s).A, pk.trinterp(a.A, s))
    np.testing.assert_array_equal(a.angle(b), pk.angdist(a.A, b.A))
    np.testing.assert_array_equal(a.angle(b, unit="deg"), pk.angdist(a.A, b.A, unit="deg"))
    np.testing.assert_array_equal(a.Ad(), pk.tr2adjoint(a.A))
    weights = rng.uniform(0.5, 1.0, shape)
    np.testing.assert_array_equal(a.mean().A, pk.trmean(a.A))
    np.testing.assert_array_equal(a.mean(weights).A, pk.trmean(a.A, weights))
    if len(shape) == 2:
        m = a.mean(weights, axis=-1)
        assert m.shape == shape[:1]
        np.testing.assert_array_equal(m.A, pk.trmean(a.A, weights, axis=-1))


@each_shape
def test_unit_quaternion_interp_and_mean_are_qslerp_and_qmean(
    shape: tuple[int, ...], rng: np.random.Generator
) -> None:
    a, b = UnitQuaternion.Rand(shape, rng=rng), UnitQuaternion.Rand(shape, rng=rng)
    s = rng.uniform(-0.5, 1.5, shape)
    np.testing.assert_array_equal(a.interp(b, s).A, pk.qslerp(a.A, b.A, s))
    np.testing.assert_array_equal(a.interp(s).A, pk.qslerp([1, 0, 0, 0], a.A, s))
    np.testing.assert_array_equal(a.mean().A, pk.qmean(a.A))
    weights = rng.uniform(0.5, 1.0, shape)
    np.testing.assert_array_equal(a.mean(weights).A, pk.qmean(a.A, weights))
    assert type(a.interp(b, s)) is UnitQuaternion
    assert a.mean().shape == ()


@each_group
def test_the_classes_agree_with_each_other(cls: type, rng: np.random.Generator) -> None:
    R0, R1 = SO3.Rand(5, rng=rng), SO3.Rand(5, rng=rng)
    s = rng.uniform(0.0, 1.0, 5)
    a, b = {
        SO3: (R0, R1),
        SE3: (SE3(R0), SE3(R1)),
        UnitQuaternion: (R0.UnitQuaternion(), R1.UnitQuaternion()),
    }[cls]
    np.testing.assert_array_equal(a.interp(b, s).R, R0.interp(R1, s).A)
    np.testing.assert_array_equal(a.mean().R, R0.mean().A)
    np.testing.assert_allclose(a.angle(b), R0.angle(R1), atol=1e-15, rtol=0)


@each_group
def test_batch_is_a_loop_of_single_calls(cls: type, rng: np.random.Generator) -> None:
    """Up to the rounding by which the core's single-pose fast paths differ (a few ulp)."""
    X, Y = sample(cls, (4, 5), rng), sample(cls, (4, 5), rng)
    s = rng.uniform(0.0, 1.0, (4, 5))
    angle, mid, one = X.angle(Y), X.interp(Y, s), X.interp(s)
    for i in np.ndindex(4, 5):
        assert abs(angle[i] - X[i].angle(Y[i])) <= ATOL_LOOP
        assert mid[i].isclose(X[i].interp(Y[i], s[i]), atol=ATOL_LOOP)
        assert one[i].isclose(X[i].interp(s[i]), atol=ATOL_LOOP)
    if cls is UnitQuaternion:
        return
    x = tangent(cls, (4, 5), rng)
    E, L, Ad = cls.Exp(x), X.log(twist=True), X.Ad()
    for i in np.ndindex(4, 5):
        assert E[i].isclose(cls.Exp(x[i]), atol=EPS)  # measured 0
        assert max_err(L[i], X[i].log(twist=True)) <= 2 * EPS * max(1.0, np.abs(L[i]).max())
        np.testing.assert_array_equal(Ad[i], X[i].Ad())


# -- round trips ---------------------------------------------------------------------------


@pytest.mark.parametrize("angle", [*SMALL, *MIDDLE, *NEAR_PI])
def test_log_of_exp_is_identity(angle: float, rng: np.random.Generator) -> None:
    w = angle * axes(rng, 100)
    err = np.abs(SO3.Exp(w).log(twist=True) - w).max(-1)
    assert (err <= RTOL_LOGEXP_W * angle).all()
    assert max_err(pk.vex(SO3.Exp(w).log()), w) <= RTOL_LOGEXP_W * angle
    xi = np.concatenate((rng.uniform(-5.0, 5.0, w.shape), w), axis=-1)
    err = np.abs(SE3.Exp(xi).log(twist=True) - xi).max(-1)
    assert (err <= RTOL_LOGEXP_XI * np.linalg.norm(xi, axis=-1)).all()


@pytest.mark.parametrize("angle", [0.0, *SMALL, *MIDDLE, *NEAR_PI, PI])
def test_exp_of_log_is_identity(angle: float, rng: np.random.Generator) -> None:
    R = SO3.AngVec(angle, np.concatenate((axes(rng, 50), np.eye(3))))
    assert max_err(SO3.Exp(R.log()).A, R.A) <= ATOL_EXPLOG_R
    assert max_err(SO3.Exp(R.log(twist=True)).A, R.A) <= ATOL_EXPLOG_R
    T = SE3(R, rng.uniform(-5.0, 5.0, (len(R), 3)))
    assert max_err(SE3.Exp(T.log()).A, T.A) <= ATOL_EXPLOG_T
    assert max_err(SE3.Exp(T.log(twist=True)).A, T.A) <= ATOL_EXPLOG_T


def test_exp_of_log_random() -> None:
    R = SO3.Rand(2000, rng=1)
    assert max_err(SO3.Exp(R.log()).A, R.A) <= ATOL_EXPLOG_R
    T = SE3.Rand(2000, rng=2, trange=(-5.0, 5.0))
    assert max_err(SE3.Exp(T.log(twist=True)).A, T.A) <= ATOL_EXPLOG_T


def test_log_at_pi_is_plus_or_minus_the_rotation_vector(rng: np.random.Generator) -> None:
    w = PI * np.concatenate((axes(rng, 50), np.eye(3), -np.eye(3)))
    L = SO3.Exp(w).log(twist=True)
    err = np.minimum(np.abs(L - w).max(-1), np.abs(L + w).max(-1))
    assert err.max() <= 1e-15  # measured 4.4e-16
    np.testing.assert_allclose(np.linalg.norm(L, axis=-1), PI, atol=1.2e-15, rtol=0)  # 2 ulp


def test_known_values() -> None:
    assert SO3.Exp([0.0, 0.0, 0.3]).isclose(SO3.Rz(0.3), atol=EPS)
    assert SE3.Exp([1, 2, 3, 0, 0, 0]) == SE3.Trans(1, 2, 3)
    assert SE3.Exp(np.zeros(6)) == SE3()
    assert SO3.Exp(np.zeros(3)) == SO3()
    np.testing.assert_allclose(SO3.Rx(0.3).log(twist=True), [0.3, 0, 0], atol=EPS, rtol=0)
    np.testing.assert_array_equal(SE3().log(), np.zeros((4, 4)))
    half = SE3.Trans(0, 0, 2) * SE3.Rz(PI)
    np.testing.assert_allclose(np.abs(half.log(twist=True)), [0, 0, 2, 0, 0, PI], atol=2 * EPS)


# -- interpolation -------------------------------------------------------------------------


@each_group
@each_shape
def test_interp_endpoints(cls: type, shape: tuple[int, ...], rng: np.random.Generator) -> None:
    a, b = sample(cls, shape, rng), sample(cls, shape, rng)
    e = cls.identity(shape)
    assert np.all(a.interp(b, 0.0) == a)
    assert np.all(a.interp(b, 1.0) == b)
    assert np.all(a.interp(0.0) == e)
    assert np.all(a.interp(1.0) == a)
    ends = a.interp(b, np.reshape([0.0, 1.0], (2,) + (1,) * len(shape)))
    assert ends.shape == (2, *shape)
    assert np.all(ends[0] == a)
    assert np.all(ends[1] == b)


@each_group
def test_interp_broadcasts_s_against_the_batch(cls: type, rng: np.random.Generator) -> None:
    one, five = sample(cls, (), rng), sample(cls, (5,), rng)
    grid = sample(cls, (2, 3), rng)
    s = np.linspace(0.0, 1.0, 5)
    assert one.interp(s).shape == (5,)
    assert one.interp(one, s).shape == (5,)
    assert five.interp(one, 0.5).shape == (5,)
    assert five.interp(five, s).shape == (5,)
    assert five.interp(s[:, None]).shape == (5, 5)  # every s against every pose
    assert grid.interp(grid, s[:3]).shape == (2, 3)
    assert grid.interp(one, np.zeros((4, 1, 1))).shape == (4, 2, 3)
    for i in range(5):
        assert five.interp(five, s)[i] == five[i].interp(five[i], s[i])
        assert one.interp(s)[i] == one.interp(s[i])


@each_matrix_class
def test_interp_follows_the_geodesic(cls: type, rng: np.random.Generator) -> None:
    a, b = SO3.Rand(50, rng=rng), SO3.Rand(50, rng=rng)
    s = rng.uniform(0.0, 1.0, 50)
    expected = a * SO3.Exp(s[:, None] * (a.inv() * b).log(twist=True))
    got = a.interp(b, s) if cls is SO3 else SE3(a).interp(SE3(b), s).SO3()
    assert max_err(got.A, expected.A) <= ATOL_GEODESIC
    T0, T1 = SE3.Trans(1, 2, 3), SE3.Trans(3, 2, 1) * SE3.Rz(1.0)
    mid = T0.interp(T1, 0.5)
    np.testing.assert_allclose(mid.t, [2, 2, 2], atol=EPS, rtol=0)
    assert mid.SO3().isclose(SO3.Rz(0.5), atol=EPS)
    assert UnitQuaternion.Rz(1.0).interp(0.25).isclose(UnitQuaternion.Rz(0.25), atol=EPS)


def test_unit_quaternion_interp_takes_the_short_way() -> None:
    a, b = UnitQuaternion.Rz(0.1), UnitQuaternion(-UnitQuaternion.Rz(0.3).A)
    assert a.interp(b, 0.5).isclose(UnitQuaternion.Rz(0.2), atol=EPS)


# -- means, angles, the adjoint ------------------------------------------------------------


@each_group
def test_mean_of_rotations_symmetric_about_one(cls: type, rng: np.random.Generator) -> None:
    for _ in range(20):
        R0 = SO3.Rand(rng=rng)
        d = 0.4 * rng.normal(size=(4, 3))
        R = R0 * SO3.Exp(np.concatenate((d, -d)))
        t0 = rng.uniform(-5.0, 5.0, 3)
        dt = rng.uniform(-1.0, 1.0, (4, 3))
        if cls is SO3:
            poses, expected = R, R0
        elif cls is SE3:
            poses, expected = SE3(R, t0 + np.concatenate((dt, -dt))), SE3(R0, t0)
        else:
            signs = np.where(rng.random(8) < 0.5, -1.0, 1.0)[:, None]
            poses, expected = UnitQuaternion(signs * R.UnitQuaternion().A), R0.UnitQuaternion()
        assert poses.mean().isclose(expected, atol=ATOL_MEAN)


@each_group
def test_mean_with_weights_and_axis(cls: type, rng: np.random.Generator) -> None:
    a = sample(cls, (2, 3), rng)
    w = np.zeros((2, 3))
    w[1, 2] = 2.0
    assert a.mean(w).isclose(a[1, 2], atol=ATOL_MEAN)
    assert a[0, 0].mean().isclose(a[0, 0], atol=ATOL_MEAN)
    assert a[0, 0].mean().shape == ()
    rows = a.mean(axis=1)
    assert rows.shape == (2,)
    for i in range(2):
        assert rows[i].isclose(a[i].mean(), atol=0)


@each_matrix_class
@each_shape
def test_adjoint_conjugates(cls: type, shape: tuple[int, ...], rng: np.random.Generator) -> None:
    T = SE3.Rand(shape, rng=rng) if cls is SE3 else SO3.Rand(shape, rng=rng)
    x = tangent(cls, shape, rng)
    Adx = np.einsum("...ij,...j->...i", T.Ad(), x)
    assert np.all((T * exp(cls, x) * T.inv()).isclose(exp(cls, Adx), atol=ATOL_ADJOINT))


def test_angle_is_the_geodesic_distance(rng: np.random.Generator) -> None:
    R = SO3.Rand(6, rng=rng)
    theta = rng.uniform(0.0, PI, 6)
    n = axes(rng, 6)
    other = R * SO3.AngVec(theta, n)
    np.testing.assert_allclose(R.angle(other), theta, atol=1e-15, rtol=0)  # measured 6.7e-16
    T = SE3(R, rng.normal(size=(6, 3)))
    np.testing.assert_array_equal(T.angle(SE3(other)), R.angle(other))
    assert isinstance(R[0].angle(other[0]), float | np.floating)
    assert R.angle(other[0]).shape == (6,)


# -- documented errors ---------------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "error", "match"),
    [
        (
            lambda: SO3.Exp(np.zeros(6)),
            ValueError,
            r"x: expected shape \(\.\.\., 3\) or \(\.\.\., ",
        ),
        (lambda: SO3.Exp(np.zeros((2, 4, 4))), ValueError, r"for SO3, got shape \(2, 4, 4\)"),
        (lambda: SE3.Exp([1, 2, 3]), ValueError, r"\(\.\.\., 6\) or \(\.\.\., 4, 4\) for SE3"),
        (lambda: SE3.Exp(np.eye(3) * 0), ValueError, r"for SE3, got shape \(3, 3\)"),
        (
            lambda: SE3.Exp(np.zeros(5)),
            ValueError,
            r"x: expected shape \(\.\.\., 3\), \(\.\.\., 6\)",
        ),
        (lambda: SO3.Exp(np.eye(3)), ValueError, "x: expected skew-symmetric matrices"),
        (lambda: SO3.Exp(np.ones((2, 3, 3))), ValueError, r"pass shape \(3, 1, 3\)"),
        (lambda: SE3.Exp(np.eye(4)), ValueError, "x: expected skew-symmetric"),
        (lambda: SE3.Exp(pk.skewa([1, 2, 3, 0, 0, 0]) + np.eye(4)[3]), ValueError, "bottom row"),
        (lambda: SO3.Exp([np.nan, 0, 0]), ValueError, "x: expected finite numbers"),
        (lambda: SO3.Exp("abc"), TypeError, "x: expected real numbers"),
        (lambda: SE3.Exp(Twist3()), TypeError, r"x: expected an array .* got a Twist3 .*tw\.exp"),
        (lambda: SO3.Exp(SO3()), TypeError, r"x: expected an array of shape \(\.\.\., 3\)"),
        (lambda: SO3().interp(SO3()), TypeError, r"s: missing; expected interp\(other, s\)"),
        (lambda: UnitQuaternion().interp(UnitQuaternion()), TypeError, "s: missing"),
        (lambda: SO3().interp(SE3(), 0.5), TypeError, "other: expected SO3, got SE3"),
        (lambda: SE3().interp(np.eye(4), 0.5), TypeError, "other: expected SE3, got ndarray"),
        (lambda: UnitQuaternion().interp(SO3(), 0.5), TypeError, "other: expected UnitQuat"),
        (
            lambda: SO3.Rx([1.0, 2.0]).interp(SO3.Rx([1.0, 2.0, 3.0]), 0.5),
            ValueError,
            r"interp: batch shapes \(2,\) and \(3,\) do not broadcast",
        ),
        (
            lambda: SE3.Tx([1.0, 2.0]).interp(SE3(), [0.1, 0.2, 0.3]),
            ValueError,
            r"s and the poses: batch shapes \(3,\) and \(2,\) do not broadcast",
        ),
        (lambda: SO3().interp(SO3(), np.inf), ValueError, "s: expected finite numbers"),
        (lambda: SO3().interp("half"), TypeError, "s: expected real numbers"),
        (lambda: SO3.Rx([0.0, PI]).mean(), ValueError, "the mean is not unique"),
        (lambda: SE3.Tx([1.0, 2.0]).mean([1, 2, 3]), ValueError, "weights: expected a shape"),
        (lambda: SO3.Rx([1.0, 2.0]).mean([-1, 2]), ValueError, "weights: expected non-negative"),
        (lambda: SO3.Rx([1.0, 2.0]).mean([0, 0]), ValueError, "weights: expected weights that"),
        (lambda: SO3.Rx([1.0, 2.0]).mean(axis=1), ValueError, r"axis: expected a batch axis"),
        (lambda: UnitQuaternion.Rx([1.0, 2.0]).mean(axis=1.0), TypeError, "axis: expected an"),
        (lambda: SO3().angle(SE3()), TypeError, "other: expected SO3, got SE3"),
        (lambda: SE3().angle(SO3.Rx([1.0])), TypeError, "other: expected SE3"),
        (
            lambda: SO3.Rx([1.0, 2.0]).angle(SO3.Rx([1.0, 2.0, 3.0])),
            ValueError,
            r"angle: batch shapes \(2,\) and \(3,\) do not broadcast",
        ),
        (lambda: SO3().angle(SO3(), unit="grad"), ValueError, "unit: expected 'rad' or 'deg'"),
    ],
)
def test_errors(call: Any, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        call()
