"""Averages and distances (``posekit.core.average``): qmean, trmean, angdist, angdiff.

References: scipy's ``Rotation.mean`` (the same chordal L2 mean, quaternions scalar last,
reached through ``pk.q2xyzw``/``pk.xyzw2q``) and ``Rotation.magnitude``; sets of rotations
placed symmetrically about a known one, ``R0 exp(±dᵢ)``, whose mean is R0 exactly (for
``|dᵢ| < π/2``: the quaternion cross terms cancel in pairs and ``cos²(|dᵢ|/2) > sin²``);
``math.remainder`` for the wrapping of angles.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import posekit as pk
from strategies import half_turn, rodrigues

PI = math.pi
EPS = float(np.finfo(np.float64).eps)

#: Means against scipy's Rotation.mean for clustered sets: measured 7.8e-16 (quaternions),
#: 1.7e-15 (matrices).
ATOL_SCIPY = 2.5e-15
#: ... and for sets of uniformly random rotations, where the gap between the two largest
#: eigenvalues can be small: measured 5.0e-15.
ATOL_SCIPY_UNIFORM = 8e-15
#: Mean of a symmetric set against its centre: measured 1.3e-15 (2.3e-15 on the compiled
#: kernels, POSEKIT_KERNELS=always, whose r2q sums |q|² in another order).
ATOL_SYMMETRIC = 3e-15


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(1618033)


def max_err(a: object, b: object) -> float:
    return float(np.max(np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))))


def unit_q(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    q = rng.normal(size=(*shape, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def positive(q: np.ndarray) -> np.ndarray:
    return q * np.where(q[..., :1] < 0.0, -1.0, 1.0)


def clustered(rng: np.random.Generator, n: int, spread: float) -> np.ndarray:
    """Rotations R0 exp(δᵢ) with δᵢ normal of scale ``spread``, as matrices."""
    R0 = Rotation.from_quat(unit_q(rng, ()))
    return (R0 * Rotation.from_rotvec(spread * rng.normal(size=(n, 3)))).as_matrix()


def symmetric_set(rng: np.random.Generator, R0: np.ndarray, n: int, size: float) -> np.ndarray:
    """``R0 exp(+dᵢ)`` and ``R0 exp(-dᵢ)`` for n random dᵢ of length ``size``."""
    d = rng.normal(size=(n, 3))
    d *= size / np.linalg.norm(d, axis=-1, keepdims=True)
    return np.concatenate((R0 @ pk.trexp(d), R0 @ pk.trexp(-d)))


def scipy_mean(q: np.ndarray, weights: np.ndarray | None = None) -> np.ndarray:
    m = Rotation.from_quat(pk.q2xyzw(q)).mean(weights=weights).as_quat()
    return positive(pk.xyzw2q(m))


# -- qmean ------------------------------------------------------------------------------


@pytest.mark.parametrize("spread", [1e-6, 0.1, 0.5, None])
def test_qmean_matches_scipy_mean(rng, spread):
    for _ in range(30):
        q = unit_q(rng, (20,)) if spread is None else pk.r2q(clustered(rng, 20, spread))
        w = rng.uniform(0.0, 1.0, 20)
        flips = rng.choice([-1.0, 1.0], (20, 1))
        atol = ATOL_SCIPY_UNIFORM if spread is None else ATOL_SCIPY
        assert max_err(pk.qmean(q * flips), scipy_mean(q)) <= atol
        assert max_err(pk.qmean(q * flips, w), scipy_mean(q, w)) <= atol


def test_qmean_is_blind_to_signs_and_scale(rng):
    q = unit_q(rng, (30,))
    m = pk.qmean(q)
    np.testing.assert_array_equal(pk.qmean(-q), m)
    np.testing.assert_array_equal(pk.qmean(q * rng.choice([-1.0, 1.0], (30, 1))), m)
    np.testing.assert_allclose(pk.qmean(q * rng.uniform(0.1, 10, (30, 1))), m, atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(m), 1.0, atol=EPS, rtol=0)
    assert m[0] >= 0.0
    assert m.shape == (4,)


def test_qmean_of_one_rotation_is_itself(rng):
    for q in unit_q(rng, (20,)):
        np.testing.assert_allclose(pk.qmean(q[None]), positive(q), atol=2 * EPS, rtol=0)
        np.testing.assert_allclose(pk.qmean([q, -q, q]), positive(q), atol=2 * EPS, rtol=0)


@pytest.mark.parametrize("size", [1e-9, 1e-3, 0.3, 1.0, 1.5])
def test_mean_of_a_symmetric_set_is_its_centre(rng, size):
    for R0 in (*pk.rand_r(rng, 20), np.eye(3), half_turn([1.0, 2.0, 3.0])):
        Rs = symmetric_set(rng, R0, 10, size)
        assert max_err(pk.trmean(Rs), R0) <= ATOL_SYMMETRIC
        assert max_err(pk.q2r(pk.qmean(pk.r2q(Rs))), R0) <= ATOL_SYMMETRIC
        # weights equal within each symmetric pair keep the centre
        w = np.tile(rng.uniform(0.1, 1.0, 10), 2)
        assert max_err(pk.trmean(Rs, w), R0) <= ATOL_SYMMETRIC
        # and translations placed symmetrically about t0 average to t0
        t0 = rng.uniform(-5.0, 5.0, 3)
        dt = rng.normal(size=(10, 3))
        T = np.zeros((20, 4, 4))
        T[:, :3, :3] = Rs
        T[:, :3, 3] = t0 + np.concatenate((dt, -dt))
        T[:, 3, 3] = 1.0
        Tm = pk.trmean(T, w)
        assert max_err(Tm[:3, :3], R0) <= ATOL_SYMMETRIC
        np.testing.assert_allclose(Tm[:3, 3], t0, atol=1.5e-15, rtol=0)
        np.testing.assert_array_equal(Tm[3], [0.0, 0.0, 0.0, 1.0])


def test_qmean_weights(rng):
    q = pk.r2q(clustered(rng, 6, 0.4))
    w = rng.uniform(0.5, 2.0, 6)
    # a zero weight drops a rotation, even one that would spoil the mean
    bad = np.concatenate((q, pk.r2q(half_turn([0.0, 0.0, 1.0]))[None]))
    np.testing.assert_allclose(pk.qmean(bad, [*w, 0.0]), pk.qmean(q, w), atol=2 * EPS, rtol=0)
    w0 = w.copy()
    w0[2] = 0.0
    np.testing.assert_allclose(
        pk.qmean(q, w0), pk.qmean(np.delete(q, 2, 0), np.delete(w, 2)), atol=2 * EPS, rtol=0
    )
    # only the ratios of the weights matter; integer weights act as repetitions
    np.testing.assert_allclose(pk.qmean(q, 1e3 * w), pk.qmean(q, w), atol=2 * EPS, rtol=0)
    np.testing.assert_allclose(
        pk.qmean(q, [2, 1, 1, 1, 1, 3]), pk.qmean(q[[0, 0, 1, 2, 3, 4, 5, 5, 5]]), atol=3 * EPS
    )
    # a scalar weight broadcasts
    np.testing.assert_allclose(pk.qmean(q, 2.0), pk.qmean(q), atol=2 * EPS, rtol=0)
    # all the weight on one rotation gives that rotation
    one = np.zeros(6)
    one[4] = 1.0
    np.testing.assert_allclose(pk.qmean(q, one), positive(q[4]), atol=2 * EPS, rtol=0)


def test_weight_errors(rng):
    q = unit_q(rng, (5,))
    with pytest.raises(ValueError, match=r"weights: expected weights that are not all zero"):
        pk.qmean(q, np.zeros(5))
    with pytest.raises(ValueError, match=r"weights: expected non-negative weights.*\(3,\)"):
        pk.qmean(q, [1.0, 1.0, 1.0, -0.1, 1.0])
    with pytest.raises(ValueError, match=r"weights: expected a shape that broadcasts to .*\(5,\)"):
        pk.qmean(q, np.ones(3))
    with pytest.raises(ValueError, match=r"weights: expected finite numbers"):
        pk.qmean(q, [1.0, math.nan, 1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match=r"weights: expected weights that are not all zero"):
        pk.trmean(pk.q2r(q), np.zeros(5))
    with pytest.raises(ValueError, match=r"weights: expected non-negative weights"):
        pk.trmean(pk.q2tr(q), -np.ones(5))


def test_qmean_non_unique_raises():
    q = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]])  # I and rotx(π)
    with pytest.raises(ValueError, match=r"q: the mean is not unique"):
        pk.qmean(q)
    with pytest.raises(ValueError, match=r"the mean is not unique"):
        pk.trmean(np.stack((np.eye(3), pk.rotz(PI))))
    with pytest.raises(ValueError, match=r"the mean is not unique"):
        pk.trmean(np.stack((pk.transl(1, 0, 0), pk.transl(0, 1, 0) @ pk.troty(PI))))
    # uneven weights make it unique again
    np.testing.assert_allclose(pk.qmean(q, [2.0, 1.0]), [1.0, 0.0, 0.0, 0.0], atol=EPS)


def test_qmean_bad_input():
    with pytest.raises(ValueError, match=r"q: expected a non-zero quaternion"):
        pk.qmean([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]])
    with pytest.raises(ValueError, match=r"q: expected shape \(\.\.\., 4\)"):
        pk.qmean(np.ones((5, 3)))
    with pytest.raises(ValueError, match=r"T: expected shape \(\.\.\., 3, 3\) or \(\.\.\., 4, 4\)"):
        pk.trmean(np.ones((5, 4)))


def test_axis_semantics(rng):
    q = pk.r2q(clustered(rng, 100, 0.3).reshape(2, 50, 3, 3))
    w = rng.uniform(0.1, 1.0, (2, 50))
    m0 = pk.qmean(q, w, axis=0)
    assert m0.shape == (50, 4)
    for j in range(50):
        np.testing.assert_allclose(m0[j], pk.qmean(q[:, j], w[:, j]), atol=EPS, rtol=0)
    m1 = pk.qmean(q, w, axis=1)
    assert m1.shape == (2, 4)
    np.testing.assert_allclose(pk.qmean(q, w, axis=-1), m1, atol=0, rtol=0)
    for i in range(2):
        np.testing.assert_allclose(m1[i], pk.qmean(q[i], w[i]), atol=2 * EPS, rtol=0)
    mall = pk.qmean(q, w)
    assert mall.shape == (4,)
    np.testing.assert_allclose(mall, pk.qmean(q.reshape(100, 4), w.ravel()), atol=2 * EPS)
    # weights broadcast against the batch: one weight per column
    np.testing.assert_allclose(
        pk.qmean(q, w[0], axis=0), pk.qmean(q, np.broadcast_to(w[0], (2, 50)), axis=0), atol=0
    )
    # trmean follows the same rules
    T = pk.q2tr(q)
    T[..., :3, 3] = rng.normal(size=(2, 50, 3))
    Tm = pk.trmean(T, w, axis=0)
    assert Tm.shape == (50, 4, 4)
    np.testing.assert_array_equal(Tm[:, :3, :3], pk.trmean(T[..., :3, :3], w, axis=0))
    t = (w[..., None] * T[..., :3, 3]).sum(0) / w.sum(0)[:, None]
    np.testing.assert_allclose(Tm[:, :3, 3], t, atol=4 * EPS, rtol=0)
    assert pk.trmean(T).shape == (4, 4)
    assert pk.trmean(T[..., :3, :3], axis=1).shape == (2, 3, 3)


@pytest.mark.parametrize(
    ("axis", "err", "match"),
    [
        (2, ValueError, r"axis: expected a batch axis in \[-2, 2\), got 2"),
        (-3, ValueError, r"axis: expected a batch axis"),
        (1.0, TypeError, r"axis: expected an int or None, got 1\.0"),
        (True, TypeError, r"axis: expected an int or None"),
        ((0, 1), TypeError, r"axis: expected an int or None"),
    ],
)
def test_axis_errors(rng, axis, err, match):
    q = unit_q(rng, (2, 5))
    with pytest.raises(err, match=match):
        pk.qmean(q, axis=axis)
    with pytest.raises(err, match=match):
        pk.trmean(pk.q2r(q), axis=axis)


def test_zero_weight_column_with_axis(rng):
    q = unit_q(rng, (2, 5))
    w = np.ones((2, 5))
    w[:, 3] = 0.0
    with pytest.raises(ValueError, match=r"not all zero.*batch index \(3,\)"):
        pk.qmean(q, w, axis=0)


# -- trmean -----------------------------------------------------------------------------


def test_trmean_matches_scipy_and_averages_translations(rng):
    for _ in range(20):
        R = clustered(rng, 15, 0.5)
        t = rng.uniform(-5.0, 5.0, (15, 3))
        w = rng.uniform(0.0, 1.0, 15)
        T = np.zeros((15, 4, 4))
        T[:, :3, :3], T[:, :3, 3], T[:, 3, 3] = R, t, 1.0
        Tm = pk.trmean(T, w)
        assert Tm.shape == (4, 4)
        ref = Rotation.from_matrix(R).mean(weights=w).as_matrix()
        assert max_err(Tm[:3, :3], ref) <= ATOL_SCIPY
        np.testing.assert_array_equal(Tm[:3, :3], pk.trmean(R, w))
        np.testing.assert_allclose(Tm[:3, 3], w @ t / w.sum(), atol=1e-15, rtol=0)
        np.testing.assert_array_equal(Tm[3], [0.0, 0.0, 0.0, 1.0])
        np.testing.assert_allclose(pk.trmean(T)[:3, 3], t.mean(0), atol=1e-15, rtol=0)
    assert pk.trmean(pk.rand_r(rng, 5)).shape == (3, 3)


def test_trmean_of_pure_translations():
    T = pk.transl([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, 3.0, 0.0]])
    np.testing.assert_allclose(pk.trmean(T), pk.transl(1.0, 1.0, 0.0), atol=EPS, rtol=0)
    np.testing.assert_allclose(
        pk.trmean(T, [1.0, 1.0, 0.0]), pk.transl(1.0, 0.0, 0.0), atol=EPS, rtol=0
    )


# -- angdist ----------------------------------------------------------------------------


def test_angdist_is_the_angle_of_the_relative_rotation(rng):
    A, B = pk.rand_r(rng, 5000), pk.rand_r(rng, 5000)
    d = pk.angdist(A, B)
    assert d.shape == (5000,)
    ref = (Rotation.from_matrix(A).inv() * Rotation.from_matrix(B)).magnitude()
    np.testing.assert_allclose(d, ref, atol=1.5e-15, rtol=0)  # measured 8.9e-16
    assert (d >= 0.0).all()
    assert (d <= PI).all()
    np.testing.assert_allclose(pk.angdist(B, A), d, atol=EPS, rtol=0)
    np.testing.assert_allclose(pk.angdist(A, B, unit="deg"), np.degrees(d), atol=5e-14, rtol=0)
    for k in range(10):
        assert abs(pk.angdist(A[k], B[k]) - d[k]) <= EPS
    # transforms: only the rotation parts count
    TA, TB = pk.rt2tr(A[:10], rng.normal(size=(10, 3))), pk.rt2tr(B[:10], rng.normal(size=(10, 3)))
    np.testing.assert_array_equal(pk.angdist(TA, TB), pk.angdist(A[:10], B[:10]))
    # batches broadcast
    assert pk.angdist(A[:7], B[0]).shape == (7,)
    assert pk.angdist(A[:2].reshape(2, 1, 3, 3), B[:3]).shape == (2, 3)


def test_angdist_known_values():
    assert pk.angdist(pk.rotx(0.1), pk.rotx(0.4)) == pytest.approx(0.3, abs=EPS)
    assert pk.angdist(np.eye(3), pk.rotz(PI)) == PI
    assert pk.angdist(np.eye(3), pk.roty(-2.0)) == pytest.approx(2.0, abs=EPS)
    assert pk.angdist(np.eye(3), pk.rotz(4.0)) == pytest.approx(2 * PI - 4.0, abs=2 * EPS)
    assert pk.angdist(np.eye(3), pk.rotz(PI / 2), unit="deg") == pytest.approx(90.0, abs=1e-13)
    assert pk.angdist(np.eye(4), np.eye(4)) == 0.0


@pytest.mark.parametrize("angle", [1e-15, 1e-12, 1e-9])
def test_angdist_exact_near_zero(rng, angle):
    for n in (*np.eye(3), *rng.normal(size=(20, 3))):
        B = rodrigues(angle, n)
        assert abs(pk.angdist(np.eye(3), B) - angle) <= 1e-15 * angle  # relative: m. 2.1e-16
        assert abs(pk.angdist(B, np.eye(3)) - angle) <= 1e-15 * angle
        A = pk.rand_r(rng)
        # A and A B are computed with rounding ~1e-16, so here the error is absolute
        assert abs(pk.angdist(A, A @ B) - angle) <= 3e-16  # measured 6.3e-17
    R = pk.rand_r(rng, 100)
    assert pk.angdist(R, R).max() <= 1e-15


@pytest.mark.parametrize("gap", [0.0, 1e-15, 1e-12, 1e-9])
def test_angdist_exact_near_pi(rng, gap):
    for n in (*np.eye(3), *rng.normal(size=(20, 3))):
        B = rodrigues(PI - gap, n)
        assert abs(pk.angdist(np.eye(3), B) - (PI - gap)) <= 2 * EPS
        A = pk.rand_r(rng)
        assert abs(pk.angdist(A, A @ B) - (PI - gap)) <= 2 * EPS  # measured 0


def test_angdist_errors():
    with pytest.raises(ValueError, match=r"A: expected shape \(\.\.\., 3, 3\) or \(\.\.\., 4, 4\)"):
        pk.angdist(np.eye(2), np.eye(3))
    with pytest.raises(ValueError, match=r"B: expected shape"):
        pk.angdist(np.eye(3), np.zeros(3))
    with pytest.raises(ValueError, match=r"A and B: batch shapes \(5,\) and \(4,\) do not"):
        pk.angdist(np.tile(np.eye(3), (5, 1, 1)), np.tile(np.eye(3), (4, 1, 1)))
    with pytest.raises(ValueError, match=r"unit: expected 'rad' or 'deg', got 'grad'"):
        pk.angdist(np.eye(3), np.eye(3), unit="grad")


# -- angdiff ----------------------------------------------------------------------------


def wrap(d: float, half: float = PI) -> float:
    """``d`` wrapped into (-half, half] by math.remainder."""
    r = math.remainder(d, 2 * half)
    return half if r <= -half else r


@pytest.mark.parametrize(
    ("a", "b", "expected"),
    [
        (0.0, 0.0, 0.0),
        (PI, 0.0, PI),
        (-PI, 0.0, PI),
        (3 * PI, 0.0, PI),
        (-3 * PI, 0.0, PI),
        (0.0, PI, PI),
        (2 * PI, 0.0, 0.0),
        (0.5, 2 * PI, 0.5),
        (PI + 0.5, 0.0, -PI + 0.5),
        (0.1, -0.2, 0.3),
    ],
)
def test_angdiff_known_values_rad(a, b, expected):
    d = pk.angdiff(a, b)
    assert isinstance(d, np.float64)
    assert d == pytest.approx(expected, abs=4 * EPS)


@pytest.mark.parametrize(
    ("a", "b", "expected"),
    [
        (180.0, 0.0, 180.0),
        (-180.0, 0.0, 180.0),
        (540.0, 0.0, 180.0),
        (-540.0, 0.0, 180.0),
        (350.0, 10.0, -20.0),
        (10.0, 350.0, 20.0),
        (190.0, 0.0, -170.0),
        (360.0, 0.0, 0.0),
        (-90.0, 90.0, 180.0),
    ],
)
def test_angdiff_known_values_deg(a, b, expected):
    assert pk.angdiff(a, b, unit="deg") == expected


def test_angdiff_pi_maps_to_pi():
    assert pk.angdiff(PI) == PI
    assert pk.angdiff(-PI) == PI
    assert pk.angdiff(180, unit="deg") == 180.0
    assert pk.angdiff(-180, unit="deg") == 180.0
    np.testing.assert_array_equal(pk.angdiff(np.array([PI, -PI, 3 * PI])), [PI, PI, PI])


def test_angdiff_range_and_congruence(rng):
    d = np.concatenate(
        (rng.uniform(-100.0, 100.0, 100_000), np.arange(-20, 21) * PI, np.arange(-9, 10) * PI / 2)
    )
    r = pk.angdiff(d)
    assert r.shape == d.shape
    assert (r > -PI).all()
    assert (r <= PI).all()
    # congruent to d modulo 2π, to the rounding of d (|d| <= 100); at an odd multiple of π
    # the rounding may land on either end of the interval
    err = np.array([abs(math.remainder(x - y, 2 * PI)) for x, y in zip(r, d, strict=True)])
    assert err.max() <= 1.2e-14  # measured 7.1e-15
    away = np.abs(np.abs(r) - PI) > 1e-12
    np.testing.assert_allclose(r[away], [wrap(x) for x in d[away]], atol=2e-14, rtol=0)
    dd = np.degrees(d)
    rd = pk.angdiff(dd, unit="deg")
    assert (rd > -180.0).all()
    assert (rd <= 180.0).all()
    err = np.array([abs(math.remainder(x - y, 360.0)) for x, y in zip(rd, dd, strict=True)])
    assert err.max() <= 8e-13  # measured 4.6e-13


@pytest.mark.parametrize("unit", ["rad", "deg"])
def test_angdiff_never_returns_minus_half_turn(unit):
    """Just past ±π (±180°) the result is still in (-π, π]: never exactly -π."""
    half = PI if unit == "rad" else 180.0
    d = []
    for k in range(-3, 4):
        c = (2 * k + 1) * half
        d += [np.nextafter(c, -np.inf), c, np.nextafter(c, np.inf)]
    r = pk.angdiff(np.array(d), unit=unit)
    bad = [(float(x), y) for x, y in zip(d, r.tolist(), strict=True) if not -half < y <= half]
    assert not bad, f"(input, output) outside (-{half}, {half}]: {bad}"
    for x in d:  # the scalar form too
        assert -half < pk.angdiff(x, unit=unit) <= half, repr(x)


def test_angdiff_broadcasting_and_errors():
    a = np.linspace(-10.0, 10.0, 12).reshape(3, 4)
    assert pk.angdiff(a, np.zeros((2, 1, 4))).shape == (2, 3, 4)
    np.testing.assert_array_equal(pk.angdiff(a, 0.5), pk.angdiff(a - 0.5))
    assert pk.angdiff(a).shape == (3, 4)
    with pytest.raises(ValueError, match=r"unit: expected 'rad' or 'deg', got 'turns'"):
        pk.angdiff(1.0, unit="turns")
    with pytest.raises(ValueError, match=r"a: expected finite numbers"):
        pk.angdiff(math.nan)
    with pytest.raises(TypeError, match=r"b: expected real numbers"):
        pk.angdiff(1.0, "x")
    with pytest.raises(ValueError, match=r"broadcast"):
        pk.angdiff(np.zeros(3), np.zeros(4))
