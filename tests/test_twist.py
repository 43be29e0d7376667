"""Twist3: construction, screws with known answers, exp/log, the adjoint, text, errors.

The screw parameters are checked against worked examples (a revolute about the z-axis
through (1, 0, 0) takes (2, 0, 0) to (1, 1, 0) in a quarter turn) and against the screw
they were built from; everything else against the core functions it calls.
"""

from __future__ import annotations

import copy
import math
import pickle
import zlib
from typing import Any

import numpy as np
import pytest

import posekit as pk
from posekit import SE3, SO3, Twist3, UnitQuaternion

PI = math.pi
EPS = float(np.finfo(np.float64).eps)
SHAPES = ((), (1,), (5,), (2, 3))
each_shape = pytest.mark.parametrize("shape", SHAPES, ids=str)

# Tolerances measured over 40 seeds of each test's samples; the maximum is in the comment.
#: Screw parameters of twists built from random screws (|q_i| <= 5, |h| <= 2), and read
#: back from their motions: measured 2.7e-15 (pole), 2.0e-15 (pitch), 1.3e-15 (angle).
ATOL_SCREW = 4e-15
#: Points moved along a screw, exp(θ S) * p against the closed form, and poles read back
#: from the motions: measured 6.2e-15.
ATOL_MOTION = 9e-15
#: Twist3(exp(S)) against S, relative to |S| (|ω| < π, |v_i| <= 5): measured 7.5e-16.
RTOL_LOGEXP = 1e-15
#: Twist3(T).exp() against T, |t_i| <= 5 (random, near 0, near and at π): measured 5.3e-15.
ATOL_EXPLOG = 7e-15
#: exp(Ad(T) S) against T exp(S) T⁻¹, |v_i| <= 5: measured 5.8e-15.
ATOL_ADJOINT = 8e-15


@pytest.fixture
def rng(request: pytest.FixtureRequest) -> np.random.Generator:
    return np.random.default_rng(zlib.crc32(request.node.name.encode()))


def twists(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    """Twists with |v_i| <= 5 and |ω| in [0, 3)."""
    w = rng.normal(size=(*shape, 3))
    w *= (rng.uniform(0.0, 3.0, shape) / np.linalg.norm(w, axis=-1))[..., None]
    return np.concatenate((rng.uniform(-5.0, 5.0, (*shape, 3)), w), axis=-1)


def unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def max_err(a: object, b: object) -> float:
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))))


# -- construction --------------------------------------------------------------------------


@each_shape
def test_constructors_agree(shape: tuple[int, ...], rng: np.random.Generator) -> None:
    xi = twists(rng, shape)
    tw = Twist3(xi)
    assert tw.shape == shape
    np.testing.assert_array_equal(tw.S, xi)
    np.testing.assert_array_equal(tw.A, xi)
    np.testing.assert_array_equal(tw.v, xi[..., :3])
    np.testing.assert_array_equal(tw.w, xi[..., 3:])
    np.testing.assert_array_equal(tw.se3(), pk.skewa(xi))
    assert np.all(Twist3(tw.se3()) == tw)
    assert np.all(Twist3(xi[..., :3], xi[..., 3:]) == tw)
    assert np.all(Twist3(xi.tolist()) == tw)
    assert Twist3(tw) is not tw
    assert np.all(Twist3(tw) == tw)
    T = SE3.Rand(shape, rng=rng)
    np.testing.assert_array_equal(Twist3(T).S, pk.trlog(T.A, twist=True))


def test_zero_twist_and_parts_broadcast() -> None:
    assert Twist3() == Twist3(np.zeros(6))
    assert Twist3.identity((2,)).shape == (2,)
    assert Twist3().exp() == SE3()
    both = Twist3([1, 2, 3], [[0, 0, 1], [0, 1, 0]])
    assert both.shape == (2,)
    np.testing.assert_array_equal(both.S, [[1, 2, 3, 0, 0, 1], [1, 2, 3, 0, 1, 0]])
    assert Twist3(np.zeros(6, dtype=np.float32)).A.dtype == np.float32
    assert Twist3(np.zeros(6, dtype=int)).A.dtype == np.float64


def test_the_object_owns_a_read_only_copy() -> None:
    xi = np.arange(6.0)
    tw = Twist3(xi)
    xi[0] = 7.0
    assert tw.S[0] == 0.0
    with pytest.raises(ValueError, match="read-only"):
        tw.S[0] = 1.0
    with pytest.raises(ValueError, match="read-only"):
        tw.v[0] = 1.0
    with pytest.raises(AttributeError):
        tw.extra = 1  # type: ignore[attr-defined]
    big = np.zeros((4, 6))
    assert not np.shares_memory(Twist3(big[1]).A, big)


# -- screws with known answers -------------------------------------------------------------


def test_revolute_about_z_through_1_0_0() -> None:
    tw = Twist3.UnitRevolute([0, 0, 1], [1, 0, 0])
    np.testing.assert_array_equal(tw.S, [0, -1, 0, 0, 0, 1])
    assert tw.theta == 1.0
    assert tw.pitch == 0.0
    np.testing.assert_array_equal(tw.pole, [1, 0, 0])
    np.testing.assert_allclose(tw.exp(PI / 2) * [2, 0, 0], [1, 1, 0], atol=EPS, rtol=0)
    np.testing.assert_allclose(tw.exp(PI) * [2, 0, 0], [0, 0, 0], atol=2 * EPS, rtol=0)
    np.testing.assert_allclose(tw.exp(PI / 2) * [1, 0, 5], [1, 0, 5], atol=EPS, rtol=0)
    expected = SE3.Trans(1, 0, 0) * SE3.Rz(PI / 2) * SE3.Trans(-1, 0, 0)
    assert tw.exp(PI / 2).isclose(expected, atol=EPS)


def test_revolute_with_pitch_advances_along_the_axis() -> None:
    tw = Twist3.UnitRevolute([0, 0, 2], [1, 0, 0], pitch=0.5)
    np.testing.assert_array_equal(tw.S, [0, -1, 0.5, 0, 0, 1])
    assert tw.pitch == 0.5
    np.testing.assert_array_equal(tw.pole, [1, 0, 0])
    np.testing.assert_allclose(tw.exp(PI) * [2, 0, 0], [0, 0, PI / 2], atol=2 * EPS, rtol=0)
    np.testing.assert_allclose(tw.exp(2 * PI) * [2, 0, 0], [2, 0, PI], atol=4 * EPS, rtol=0)


def test_prismatic() -> None:
    tw = Twist3.UnitPrismatic([0, 2, 0])
    np.testing.assert_array_equal(tw.S, [0, 1, 0, 0, 0, 0])
    assert tw.theta == 1.0
    assert tw.pitch == math.inf
    np.testing.assert_array_equal(tw.pole, [0, 0, 0])
    assert tw.exp(3.0) == SE3.Trans(0, 3, 0)
    assert Twist3([0, 0, 4, 0, 0, 0]).theta == 4.0
    assert Twist3([0, 0, 4, 0, 0, 0]).unit() == Twist3([0, 0, 1, 0, 0, 0])


def test_scaled_twists_keep_their_screw() -> None:
    tw = Twist3.UnitRevolute([1, 2, 3], [4, 5, 6], pitch=-0.3)
    big = Twist3(2.5 * tw.S)
    assert abs(big.theta - 2.5) <= EPS
    assert abs(big.pitch - tw.pitch) <= EPS
    np.testing.assert_allclose(big.pole, tw.pole, atol=4 * EPS, rtol=0)
    assert big.unit().isclose(tw, atol=EPS)
    assert big.exp().isclose(tw.exp(2.5), atol=4 * EPS)


@pytest.mark.parametrize("shape", [(5,), (2, 3)], ids=str)
def test_random_screws_round_trip(shape: tuple[int, ...], rng: np.random.Generator) -> None:
    a = rng.normal(size=(*shape, 3))
    q = rng.uniform(-5.0, 5.0, (*shape, 3))
    h = rng.uniform(-2.0, 2.0, shape)
    tw = Twist3.UnitRevolute(a, q, h)
    n = unit(a)
    foot = q - np.einsum("...i,...i->...", q, n)[..., None] * n  # nearest the origin
    np.testing.assert_allclose(tw.w, n, atol=EPS, rtol=0)
    np.testing.assert_allclose(tw.theta, 1.0, atol=EPS, rtol=0)
    np.testing.assert_allclose(tw.pitch, h, atol=ATOL_SCREW, rtol=0)
    np.testing.assert_allclose(tw.pole, foot, atol=ATOL_SCREW, rtol=0)
    theta = rng.uniform(0.1, 3.0, shape)
    moved = tw.exp(theta) * tw.pole  # a point on the axis slides along it by h θ
    np.testing.assert_allclose(moved, foot + (h * theta)[..., None] * n, atol=ATOL_MOTION, rtol=0)
    back = Twist3(tw.exp(theta))
    np.testing.assert_allclose(back.theta, theta, atol=ATOL_SCREW, rtol=0)
    np.testing.assert_allclose(back.pitch, h, atol=ATOL_SCREW, rtol=0)
    np.testing.assert_allclose(back.pole, foot, atol=ATOL_MOTION, rtol=0)


def test_screw_properties_of_batches_are_loops(rng: np.random.Generator) -> None:
    xi = twists(rng, (2, 3))
    xi[0, 1, 3:] = 0.0  # a pure translation among them
    tw = Twist3(xi)
    theta, pitch, pole = tw.theta, tw.pitch, tw.pole
    assert theta.shape == pitch.shape == (2, 3)
    assert pole.shape == (2, 3, 3)
    for i in np.ndindex(2, 3):
        assert theta[i] == tw[i].theta
        assert pitch[i] == tw[i].pitch
        np.testing.assert_array_equal(pole[i], tw[i].pole)
    assert pitch[0, 1] == math.inf
    np.testing.assert_array_equal(pole[0, 1], 0.0)
    assert isinstance(tw[0, 0].theta, np.floating)


@pytest.mark.parametrize("theta", [1e-6, 0.5, 2.0, PI - 1e-6])
def test_log_of_a_rotation_about_an_offset_axis(theta: float) -> None:
    """The axis of a small turn is ill-conditioned: t = (I - R) p is of size θ |p|, so its
    rounding moves the pole by about eps |p| / θ (measured 1.3e-11 at θ = 1e-6)."""
    p = np.array([1.0, -2.0, 0.5])
    T = SE3.Trans(p) * SE3.Rz(theta) * SE3.Trans(-p)
    tw = Twist3(T)
    tol = 2e-15 / min(theta, 1.0)
    assert abs(tw.theta - theta) <= 4 * EPS
    assert abs(tw.pitch) <= tol
    np.testing.assert_allclose(tw.pole, [1.0, -2.0, 0.0], atol=tol, rtol=0)
    np.testing.assert_allclose(tw.unit().w, [0, 0, 1], atol=EPS, rtol=0)


# -- maps ----------------------------------------------------------------------------------


@each_shape
def test_exp_is_trexp(shape: tuple[int, ...], rng: np.random.Generator) -> None:
    xi = twists(rng, shape)
    tw = Twist3(xi)
    T = tw.exp()
    assert type(T) is SE3
    np.testing.assert_array_equal(T.A, pk.trexp(xi))
    theta = rng.uniform(-2.0, 2.0, shape)
    np.testing.assert_array_equal(tw.exp(theta).A, pk.trexp(theta[..., None] * xi))
    np.testing.assert_array_equal(tw.exp(0.5).A, pk.trexp(0.5 * xi))
    np.testing.assert_array_equal(tw.exp(2).A, pk.trexp(2.0 * xi))
    np.testing.assert_array_equal(tw.exp(np.float64(0.5)).A, tw.exp(np.array(0.5)).A)
    np.testing.assert_array_equal(tw.jacl(), pk.trjacl(xi))
    np.testing.assert_array_equal(tw.jacl(inv=True), pk.trjacl(xi, inv=True))
    np.testing.assert_array_equal(tw.jacr(), pk.trjacr(xi))
    np.testing.assert_array_equal(tw.jacr(inv=True), pk.trjacr(xi, inv=True))
    assert np.all(tw.exp() == SE3.Exp(xi))


def test_exp_broadcasts_theta_against_the_batch(rng: np.random.Generator) -> None:
    one, grid = Twist3(twists(rng, ())), Twist3(twists(rng, (2, 3)))
    theta = np.linspace(0.0, 1.0, 5)
    path = one.exp(theta)
    assert path.shape == (5,)
    assert path[0] == SE3()
    for k in range(5):
        assert path[k] == one.exp(theta[k])
    assert grid.exp(theta[:3]).shape == (2, 3)
    assert grid.exp(theta[:, None, None]).shape == (5, 2, 3)
    assert one.exp(theta[:, None]).shape == (5, 1)


@pytest.mark.parametrize("angle", [1e-12, 1e-6, 0.1 - 1e-9, 0.1 + 1e-9, 1.0, 3.0, PI - 1e-9])
def test_log_of_exp(angle: float, rng: np.random.Generator) -> None:
    xi = twists(rng, (50,))
    xi[:, 3:] *= (angle / np.linalg.norm(xi[:, 3:], axis=-1))[:, None]
    back = Twist3(Twist3(xi).exp()).S
    err = np.abs(back - xi).max(-1)
    assert (err <= RTOL_LOGEXP * np.linalg.norm(xi, axis=-1)).all()


@pytest.mark.parametrize("angle", [0.0, 1e-12, 1e-6, 0.1, 1.0, 3.0, PI - 1e-12, PI])
def test_exp_of_log(angle: float, rng: np.random.Generator) -> None:
    R = SO3.AngVec(angle, unit(rng.normal(size=(50, 3))))
    T = SE3(R, rng.uniform(-5.0, 5.0, (50, 3)))
    assert max_err(Twist3(T).exp().A, T.A) <= ATOL_EXPLOG
    T = SE3.Rand(1000, rng=rng, trange=(-5.0, 5.0))
    assert max_err(Twist3(T).exp().A, T.A) <= ATOL_EXPLOG


@each_shape
def test_transform_is_the_adjoint(shape: tuple[int, ...], rng: np.random.Generator) -> None:
    tw, T = Twist3(twists(rng, shape)), SE3.Rand(shape, rng=rng)
    moved = tw.transform(T)
    assert moved.shape == shape
    np.testing.assert_array_equal(moved.S, np.matmul(T.Ad(), tw.S[..., None])[..., 0])
    assert np.all(moved.exp().isclose(T * tw.exp() * T.inv(), atol=ATOL_ADJOINT))
    assert tw.transform(SE3.Rand(rng=rng)).shape == shape
    assert Twist3(twists(rng, ())).transform(SE3.Rand((4,), rng=rng)).shape == (4,)


def test_transform_moves_the_screw_axis() -> None:
    tw = Twist3.UnitRevolute([0, 0, 1], [0, 0, 0], pitch=0.2)
    moved = tw.transform(SE3.Trans(1, 2, 3) * SE3.Rx(PI / 2))
    np.testing.assert_allclose(moved.w, [0, -1, 0], atol=EPS, rtol=0)
    np.testing.assert_allclose(moved.pole, [1, 0, 3], atol=2 * EPS, rtol=0)
    assert abs(moved.pitch - 0.2) <= EPS


# -- the container and text ----------------------------------------------------------------


def test_container_equality_pickle() -> None:
    tw = Twist3(np.arange(12.0).reshape(2, 6))
    assert len(tw) == 2
    assert [x.shape for x in tw] == [(), ()]
    assert tw[1] == Twist3(np.arange(6.0, 12.0))
    assert tw[-1:].shape == (1,)
    assert np.all(Twist3.concatenate([tw, tw[0]]).S[2] == tw.S[0])
    np.testing.assert_array_equal(tw == tw, [True, True])
    assert tw[0] != tw[1]
    assert (Twist3() == SE3()) is False  # a twist is never equal to a pose
    assert tw[0].isclose(Twist3(tw.S[0] + 1e-12))
    assert not tw[0].isclose(Twist3(tw.S[0] + 1e-9))
    back = pickle.loads(pickle.dumps(tw))
    assert type(back) is Twist3
    assert np.all(back == tw)
    assert copy.deepcopy(tw) is tw


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@each_shape
def test_repr_round_trips(shape: tuple[int, ...], dtype: type, rng: np.random.Generator) -> None:
    tw = Twist3(twists(rng, shape).astype(dtype))
    back = eval(repr(tw), {"array": np.array, "float32": np.float32, "Twist3": Twist3})
    assert type(back) is Twist3
    assert back.A.dtype == dtype
    np.testing.assert_array_equal(back.A, tw.A)
    assert repr(Twist3.identity(0)) == "Twist3.identity((0,))"


def test_str() -> None:
    assert str(Twist3([1, 2, 3, 0, 0, 0.5])) == "(1, 2, 3; 0, 0, 0.5)"
    assert str(Twist3([-0.0, 1e-20, 1 / 3, 0, 0, 1])) == "(0, 1e-20, 0.3333; 0, 0, 1)"
    batch = Twist3([[0, 0, 0, 0, 0, 1], [1, 0, 0, 0, 0, 0]])
    assert str(batch) == "[0]: (0, 0, 0; 0, 0, 1)\n[1]: (1, 0, 0; 0, 0, 0)"
    assert batch._repr_html_().startswith("<pre>Twist3, batch shape (2,)")


# -- documented errors ---------------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "error", "match"),
    [
        (
            lambda: Twist3([1, 2, 3]),
            ValueError,
            r"S: expected shape \(\.\.\., 6\) .* got shape \(3,",
        ),
        (lambda: Twist3(np.eye(3)), ValueError, r"\(\.\.\., 4, 4\) \(se\(3\) matrices\)"),
        (lambda: Twist3(np.full(6, np.nan)), ValueError, "S: expected finite numbers"),
        (lambda: Twist3("twist"), TypeError, "S: expected real numbers"),
        (lambda: Twist3(np.eye(4)), ValueError, r"bottom row .* Twist3\(SE3\(T\)\) takes its"),
        (
            lambda: Twist3(pk.skewa(np.ones(6)) + np.diag([0, 0, 0, 0.5])),
            ValueError,
            r"bottom row \(0, 0, 0, 0\)$",
        ),
        (
            lambda: Twist3(pk.skewa(np.ones((2, 6))) + np.diag([1e-5, 0, 0, 0])),
            ValueError,
            r"upper-left 3x3 block is skew-symmetric \(at batch index \(0,\)\)",
        ),
        (lambda: Twist3(SO3()), TypeError, r"S: expected .* a Twist3 or an SE3, got a SO3"),
        (lambda: Twist3(UnitQuaternion()), TypeError, "got a UnitQuaternion"),
        (lambda: Twist3([1, 2], [0, 0, 1]), ValueError, r"v: expected shape \(\.\.\., 3\)"),
        (lambda: Twist3([1, 2, 3], [0, 1]), ValueError, r"w: expected shape \(\.\.\., 3\)"),
        (
            lambda: Twist3(np.zeros((2, 3)), np.zeros((3, 3))),
            ValueError,
            r"v and w: batch shapes \(2,\) and \(3,\) do not broadcast",
        ),
        (lambda: Twist3.UnitRevolute([0, 0, 0], [1, 2, 3]), ValueError, "a: expected a non-zero"),
        (lambda: Twist3.UnitRevolute([0, 0, 1], [1, 2]), ValueError, r"q: expected shape"),
        (lambda: Twist3.UnitRevolute([0, 0, 1], [0, 0, 0], "h"), TypeError, "pitch: expected"),
        (
            lambda: Twist3.UnitRevolute(np.ones((2, 3)), np.ones((3, 3))),
            ValueError,
            r"a and q: batch shapes \(2,\) and \(3,\)",
        ),
        (
            lambda: Twist3.UnitRevolute([0, 0, 1], np.ones((2, 3)), [1.0, 2.0, 3.0]),
            ValueError,
            r"pitch and a and q: batch shapes \(3,\) and \(2,\)",
        ),
        (
            lambda: Twist3.UnitPrismatic(np.zeros((2, 3))),
            ValueError,
            r"a: expected a non-zero direction, got a zero vector \(at batch index \(0,\)\)",
        ),
        (lambda: Twist3.UnitPrismatic([1, 0]), ValueError, r"a: expected shape \(\.\.\., 3\)"),
        (lambda: Twist3().unit(), ValueError, "S: the zero twist has no unit twist"),
        (lambda: Twist3().exp("a"), TypeError, "theta: expected real numbers"),
        (lambda: Twist3().exp(math.inf), ValueError, "theta: expected a finite number"),
        (lambda: Twist3().exp([1.0, np.nan]), ValueError, "theta: expected finite numbers"),
        (
            lambda: Twist3(np.zeros((2, 6))).exp([1.0, 2.0, 3.0]),
            ValueError,
            r"theta and the twists: batch shapes \(3,\) and \(2,\) do not broadcast",
        ),
        (lambda: Twist3().transform(SO3()), TypeError, "T: expected an SE3, got SO3"),
        (lambda: Twist3().transform(np.eye(4)), TypeError, "T: expected an SE3, got ndarray"),
        (
            lambda: Twist3(np.zeros((2, 6))).transform(SE3.identity(3)),
            ValueError,
            r"T and the twists: batch shapes \(3,\) and \(2,\) do not broadcast",
        ),
        (lambda: Twist3() * Twist3(), TypeError, "unsupported operand"),
        (lambda: Twist3() @ Twist3(), TypeError, "unsupported operand"),
        (lambda: 2.0 * Twist3(), TypeError, "unsupported operand"),
    ],
)
def test_errors(call: Any, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        call()
