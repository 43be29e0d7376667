"""Random rotations, quaternions and poses (``posekit.core.random``).

Uniformity is tested against the Haar measure of SO(3): the rotation angle θ has density
``(1 - cos θ) / π`` on [0, π], i.e. the CDF ``(θ - sin θ) / π``, and the axis is uniform on
the sphere, so each of its components is uniform on [-1, 1] (Archimedes). The angles and
axes are read with scipy, independently of posekit. Seeds are fixed, so the p-values are
deterministic; the threshold 1e-3 leaves a margin should a change of sampler reshuffle them,
while a wrong distribution gives p < 1e-10 at this sample size (tested below).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats
from scipy.spatial.transform import Rotation

import posekit as pk

PI = math.pi
EPS = float(np.finfo(np.float64).eps)
N_UNIFORM = 200_000
P_MIN = 1e-3


def angle_cdf(theta: np.ndarray) -> np.ndarray:
    """CDF of the rotation angle of a uniform rotation: ``(θ - sin θ) / π``."""
    return (theta - np.sin(theta)) / PI


@pytest.fixture(scope="module")
def uniform_rotations() -> Rotation:
    return Rotation.from_matrix(pk.rand_r(np.random.default_rng(20240611), N_UNIFORM))


# -- shapes, determinism, arguments -----------------------------------------------------


@pytest.mark.parametrize(
    ("shape", "batch"), [((), ()), (5, (5,)), ((2, 3), (2, 3)), ([4], (4,)), (0, (0,))]
)
def test_shapes(shape, batch):
    assert pk.rand_q(1, shape).shape == (*batch, 4)
    assert pk.rand_r(1, shape).shape == (*batch, 3, 3)
    assert pk.rand_tr(1, shape).shape == (*batch, 4, 4)
    assert pk.rand_q(1, np.int64(3)).shape == (3, 4)


def test_default_arguments():
    assert pk.rand_q().shape == (4,)
    assert pk.rand_r().shape == (3, 3)
    assert pk.rand_tr().shape == (4, 4)
    # fresh entropy: two draws differ (with probability 1)
    assert not np.array_equal(pk.rand_q(None, 4), pk.rand_q(None, 4))


@pytest.mark.parametrize("f", [pk.rand_q, pk.rand_r, pk.rand_tr])
def test_determinism(f):
    a = f(np.random.default_rng(7), (3, 2))
    np.testing.assert_array_equal(a, f(np.random.default_rng(7), (3, 2)))
    np.testing.assert_array_equal(a, f(7, (3, 2)))
    np.testing.assert_array_equal(a, f(np.int32(7), (3, 2)))
    assert not np.array_equal(a, f(8, (3, 2)))
    g = np.random.default_rng(7)
    first, second = f(g, (3, 2)), f(g, (3, 2))  # the generator's state advances
    np.testing.assert_array_equal(first, a)
    assert not np.array_equal(first, second)


def test_the_three_agree():
    """rand_r is q2r of rand_q, and rand_tr's rotation is rand_r, from the same stream."""
    q = pk.rand_q(11, 50)
    np.testing.assert_array_equal(pk.rand_r(11, 50), pk.q2r(q))
    T = pk.rand_tr(11, 50)
    np.testing.assert_array_equal(T[:, :3, :3], pk.rand_r(11, 50))


@pytest.mark.parametrize("f", [pk.rand_q, pk.rand_r, pk.rand_tr])
@pytest.mark.parametrize("rng", ["seed", 1.5, True, [1, 2], np.random.RandomState(0)])
def test_bad_rng_is_a_type_error(f, rng):
    with pytest.raises(TypeError, match=r"rng: expected a numpy\.random\.Generator"):
        f(rng, 3)


@pytest.mark.parametrize("f", [pk.rand_q, pk.rand_r, pk.rand_tr])
@pytest.mark.parametrize("shape", [2.5, "3", None, (2, 1.0), True, (2, False)])
def test_bad_shape_is_a_type_error(f, shape):
    with pytest.raises(TypeError, match=r"shape: expected an int or a tuple of ints"):
        f(0, shape)


@pytest.mark.parametrize("f", [pk.rand_q, pk.rand_r, pk.rand_tr])
@pytest.mark.parametrize("shape", [-1, (2, -3)])
def test_negative_shape_is_a_value_error(f, shape):
    with pytest.raises(ValueError, match=r"shape: expected non-negative ints"):
        f(0, shape)


@pytest.mark.parametrize("trange", [(1.0, 0.0), (0.0, 1.0, 2.0), 3.0, [[0.0, 1.0]]])
def test_bad_trange(trange):
    with pytest.raises(ValueError, match=r"trange: expected \(low, high\) with low <= high"):
        pk.rand_tr(0, 3, trange=trange)


def test_non_finite_trange():
    with pytest.raises(ValueError, match=r"trange: expected finite numbers"):
        pk.rand_tr(0, 3, trange=(0.0, math.inf))


# -- validity ---------------------------------------------------------------------------


def test_rand_q_unit_norm_and_positive_scalar():
    q = pk.rand_q(3, 100_000)
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=2 * EPS, rtol=0)
    assert (q[:, 0] >= 0.0).all()


def test_rand_r_are_rotations():
    R = pk.rand_r(4, 20_000)
    err = np.abs(np.swapaxes(R, -1, -2) @ R - np.eye(3)).max()
    assert err <= 2e-15  # measured 1.1e-15
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=2e-15, rtol=0)
    assert pk.isrot(R).all()


def test_rand_tr_rotations_and_translations():
    T = pk.rand_tr(5, 20_000, trange=(-2.0, 3.0))
    assert pk.ishom(T).all()
    np.testing.assert_array_equal(T[:, 3], np.broadcast_to([0.0, 0.0, 0.0, 1.0], (20_000, 4)))
    t = T[:, :3, 3]
    assert (t >= -2.0).all()
    assert (t < 3.0).all()
    for k in range(3):  # each component uniform on [-2, 3)
        assert stats.kstest(t[:, k], stats.uniform(loc=-2.0, scale=5.0).cdf).pvalue > P_MIN
    default = pk.rand_tr(6, 1000)[:, :3, 3]
    assert (default >= -1.0).all()
    assert (default < 1.0).all()
    fixed = pk.rand_tr(6, 10, trange=(2.5, 2.5))
    np.testing.assert_array_equal(fixed[:, :3, 3], np.full((10, 3), 2.5))


# -- uniformity (Haar measure) ----------------------------------------------------------


def test_rotation_angle_density_ks(uniform_rotations):
    theta = uniform_rotations.magnitude()
    assert theta.min() >= 0.0
    assert theta.max() <= PI
    assert stats.kstest(theta, angle_cdf).pvalue > P_MIN


def test_rotation_angle_density_chi_square(uniform_rotations):
    theta = uniform_rotations.magnitude()
    edges = np.linspace(0.0, PI, 41)
    observed, _ = np.histogram(theta, edges)
    expected = N_UNIFORM * np.diff(angle_cdf(edges))
    assert stats.chisquare(observed, expected).pvalue > P_MIN


def test_rotation_axis_uniform_on_sphere(uniform_rotations):
    v = uniform_rotations.as_rotvec()
    n = v / np.linalg.norm(v, axis=-1, keepdims=True)
    u = stats.uniform(loc=-1.0, scale=2.0).cdf
    for k in range(3):
        assert stats.kstest(n[:, k], u).pvalue > P_MIN
    azimuth = np.arctan2(n[:, 1], n[:, 0])
    assert stats.kstest(azimuth, stats.uniform(loc=-PI, scale=2 * PI).cdf).pvalue > P_MIN


def test_angle_and_axis_are_independent(uniform_rotations):
    """The axis distribution is the same for small and for large angles."""
    v = uniform_rotations.as_rotvec()
    theta = np.linalg.norm(v, axis=-1)
    z = v[:, 2] / theta
    small, large = z[theta < PI / 2], z[theta >= PI / 2]
    assert stats.ks_2samp(small, large).pvalue > P_MIN


def test_quaternions_uniform_on_the_half_sphere():
    """|s| = cos(θ/2), so s has the density (4/π) sqrt(1 - s²) on [0, 1]."""
    s = pk.rand_q(np.random.default_rng(99), N_UNIFORM)[:, 0]

    def cdf(x: np.ndarray) -> np.ndarray:
        return (2.0 / PI) * (x * np.sqrt(1.0 - x * x) + np.arcsin(x))

    assert stats.kstest(s, cdf).pvalue > P_MIN


def test_the_uniformity_test_rejects_a_wrong_sampler():
    """Rotation vectors uniform in the ball of radius π are not Haar-uniform."""
    rng = np.random.default_rng(1)
    v = rng.normal(size=(N_UNIFORM, 3))
    r = PI * rng.uniform(size=(N_UNIFORM, 1)) ** (1 / 3)
    theta = Rotation.from_rotvec(v / np.linalg.norm(v, axis=-1, keepdims=True) * r).magnitude()
    assert stats.kstest(theta, angle_cdf).pvalue < 1e-10
