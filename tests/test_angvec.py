"""Angle and axis (``posekit.core.angvec``) against Rodrigues' formula (ERRATA 12) and scipy.

``tr2angvec`` is held to the precision the maths allows: the angle to a few ulps of π near
π and to a few ulps *relative* near 0, the axis to a few ulps everywhere.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import posekit as pk
from strategies import any_rotations, half_turn, rodrigues, unit_vectors

PI = math.pi
EPS = float(np.finfo(np.float64).eps)
#: angvec2r against a closed form: measured max 1.0e-15 over 2000 random angles in [-7, 7].
ATOL_R = 2e-15
#: tr2angvec: angle (absolute, or relative near 0) and axis, a few ulps.
ATOL_ANGLE = 1e-15
ATOL_AXIS = 1e-15


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(4242)


def random_axes(rng: np.random.Generator, n: int) -> np.ndarray:
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def S(n: np.ndarray) -> np.ndarray:
    """The notes' ``S(N)``."""
    x, y, z = n
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def rodrigues_notes(theta: float, n: np.ndarray) -> np.ndarray:
    """``I + sin θ S(N) + (1 - cos θ)(N Nᵀ - I)``, the notes' form."""
    return np.eye(3) + math.sin(theta) * S(n) + (1 - math.cos(theta)) * (np.outer(n, n) - np.eye(3))


def rodrigues_skew(theta: float, n: np.ndarray) -> np.ndarray:
    """``I + sin θ S(N) + (1 - cos θ) S(N)²``, the CONVENTIONS form."""
    K = S(n)
    return np.eye(3) + math.sin(theta) * K + (1 - math.cos(theta)) * (K @ K)


def axis_err(n: np.ndarray, ref: np.ndarray) -> float:
    """Distance between two axes up to the sign."""
    return float(min(np.max(np.abs(n - ref)), np.max(np.abs(n + ref))))


# -- angvec2r ------------------------------------------------------------------------------


@pytest.mark.parametrize("form", [rodrigues_notes, rodrigues_skew], ids=["notes", "skew2"])
def test_angvec2r_rodrigues(
    form: Callable[[float, np.ndarray], np.ndarray], rng: np.random.Generator
) -> None:
    thetas = rng.uniform(-7.0, 7.0, size=300)
    axes = random_axes(rng, 300)
    ref = np.array([form(t, n) for t, n in zip(thetas, axes, strict=True)])
    np.testing.assert_allclose(pk.angvec2r(thetas, axes), ref, rtol=0, atol=ATOL_R)
    for t, n, r in zip(thetas[:30], axes[:30], ref[:30], strict=True):
        np.testing.assert_allclose(pk.angvec2r(t, n), r, rtol=0, atol=ATOL_R)


def test_angvec2r_matches_scipy(rng: np.random.Generator) -> None:
    thetas = rng.uniform(-7.0, 7.0, size=300)
    axes = random_axes(rng, 300)
    ref = Rotation.from_rotvec(thetas[:, None] * axes).as_matrix()
    # scipy goes through a quaternion and adds its own rounding (measured max 1.6e-15)
    np.testing.assert_allclose(pk.angvec2r(thetas, axes), ref, rtol=0, atol=3e-15)


@pytest.mark.parametrize("theta", [0.3, -1.2, PI / 2, PI, 5.0])
def test_angvec2r_about_coordinate_axes(theta: float) -> None:
    c, s = math.cos(theta), math.sin(theta)
    refs = {
        (1, 0, 0): [[1, 0, 0], [0, c, -s], [0, s, c]],
        (0, 1, 0): [[c, 0, s], [0, 1, 0], [-s, 0, c]],
        (0, 0, 1): [[c, -s, 0], [s, c, 0], [0, 0, 1]],
    }
    for axis, ref in refs.items():
        np.testing.assert_allclose(pk.angvec2r(theta, axis), ref, rtol=0, atol=2 * EPS)


@pytest.mark.parametrize("scale", [1e-3, 0.5, 7.0, 1e3])
def test_angvec2r_normalises_the_axis(scale: float, rng: np.random.Generator) -> None:
    axes = random_axes(rng, 50)
    thetas = rng.uniform(-4, 4, size=50)
    ref = pk.angvec2r(thetas, axes)
    np.testing.assert_allclose(pk.angvec2r(thetas, scale * axes), ref, rtol=0, atol=1e-15)
    for t, n, r in zip(thetas[:10], axes[:10], ref[:10], strict=True):
        np.testing.assert_allclose(pk.angvec2r(t, scale * n), r, rtol=0, atol=1e-15)


@pytest.mark.parametrize("scale", [1e-300, 1e-160, 1e160, 1e300])
def test_angvec2r_axis_of_any_representable_length(scale: float) -> None:
    """CONVENTIONS: any non-zero v is normalised, however short or long."""
    n = np.array([0.6, 0.0, 0.8])
    ref = rodrigues_skew(0.7, n)
    np.testing.assert_allclose(pk.angvec2r(0.7, scale * n), ref, rtol=0, atol=ATOL_R)
    np.testing.assert_allclose(
        pk.angvec2r([0.7, 0.7], [scale * n, n]), [ref, ref], rtol=0, atol=ATOL_R
    )


def test_angvec2r_zero_angle_is_identity() -> None:
    I3 = np.eye(3)
    np.testing.assert_array_equal(pk.angvec2r(0, [0, 0, 0]), I3)
    np.testing.assert_array_equal(pk.angvec2r(0.0, np.zeros(3)), I3)
    np.testing.assert_array_equal(pk.angvec2r(0.0, [1.0, 2.0, 3.0]), I3)
    np.testing.assert_array_equal(pk.angvec2r(0, [0, 0, 0], unit="deg"), I3)
    np.testing.assert_array_equal(pk.angvec2tr(0, [0, 0, 0]), np.eye(4))
    np.testing.assert_array_equal(pk.angvec2r(np.zeros(2), np.zeros((2, 3))), [I3, I3])
    mixed = pk.angvec2r([0.0, 0.5], [[0, 0, 0], [0, 0, 1]])
    np.testing.assert_array_equal(mixed[0], I3)
    np.testing.assert_allclose(mixed[1], rodrigues_skew(0.5, np.eye(3)[2]), atol=ATOL_R)


def test_angvec2r_symmetries(rng: np.random.Generator) -> None:
    """R(-θ, n) = R(θ, -n) = R(θ, n)ᵀ, R(θ + 2π, n) = R(θ, n), R n = n."""
    thetas = rng.uniform(-4, 4, size=100)
    axes = random_axes(rng, 100)
    R = pk.angvec2r(thetas, axes)
    Rt = np.swapaxes(R, -1, -2)
    np.testing.assert_allclose(pk.angvec2r(-thetas, axes), Rt, rtol=0, atol=1e-15)
    np.testing.assert_allclose(pk.angvec2r(thetas, -axes), Rt, rtol=0, atol=1e-15)
    np.testing.assert_allclose(pk.angvec2r(thetas + 2 * PI, axes), R, rtol=0, atol=4e-15)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", R, axes), axes, rtol=0, atol=1e-15)


@given(st.floats(min_value=-10.0, max_value=10.0), unit_vectors())
def test_angvec2r_property_is_rotation(theta: float, n: np.ndarray) -> None:
    R = pk.angvec2r(theta, n)
    np.testing.assert_allclose(R.T @ R, np.eye(3), rtol=0, atol=ATOL_R)
    np.testing.assert_allclose(np.linalg.det(R), 1.0, rtol=0, atol=ATOL_R)
    np.testing.assert_allclose(R, rodrigues_skew(theta, n), rtol=0, atol=ATOL_R)


def test_angvec2r_degrees(rng: np.random.Generator) -> None:
    axes = random_axes(rng, 20)
    deg = rng.uniform(-360, 360, size=20)
    np.testing.assert_allclose(
        pk.angvec2r(deg, axes, unit="deg"), pk.angvec2r(np.radians(deg), axes), atol=ATOL_R
    )
    np.testing.assert_allclose(
        pk.angvec2r(90, [0, 0, 1], unit="deg"), [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=3e-16
    )
    np.testing.assert_allclose(
        pk.angvec2tr(180, [1, 0, 0], unit="deg")[:3, :3], np.diag([1, -1, -1]), atol=3e-16
    )


def test_angvec2tr(rng: np.random.Generator) -> None:
    thetas = rng.uniform(-4, 4, size=6)
    axes = rng.normal(size=(6, 3))
    T = pk.angvec2tr(thetas, axes)
    assert T.shape == (6, 4, 4)
    np.testing.assert_array_equal(T[:, :3, :3], pk.angvec2r(thetas, axes))
    np.testing.assert_array_equal(T[:, :3, 3], 0.0)
    np.testing.assert_array_equal(T[:, 3], np.broadcast_to([0.0, 0.0, 0.0, 1.0], (6, 4)))
    single = pk.angvec2tr(thetas[0], axes[0])
    assert single.shape == (4, 4)
    np.testing.assert_allclose(single, T[0], rtol=0, atol=1e-15)


@pytest.mark.parametrize(
    ("tshape", "vshape", "out"),
    [
        ((5,), (3,), (5,)),
        ((), (5, 3), (5,)),
        ((2, 1), (4, 3), (2, 4)),
        ((5,), (5, 3), (5,)),
        ((1,), (3,), (1,)),
    ],
)
def test_angvec2r_broadcasts(
    tshape: tuple[int, ...],
    vshape: tuple[int, ...],
    out: tuple[int, ...],
    rng: np.random.Generator,
) -> None:
    theta = rng.uniform(-4, 4, size=tshape)
    v = rng.normal(size=vshape)
    R = pk.angvec2r(theta, v)
    assert R.shape == (*out, 3, 3)
    tb = np.broadcast_to(theta, out)
    vb = np.broadcast_to(v, (*out, 3))
    for idx in np.ndindex(*out):
        np.testing.assert_allclose(R[idx], pk.angvec2r(float(tb[idx]), vb[idx]), atol=1e-15)
    assert pk.angvec2tr(theta, v).shape == (*out, 4, 4)


def test_angvec2r_single_input_forms() -> None:
    ref = pk.angvec2r(0.5, np.array([0.0, 0.0, 1.0]))
    for theta, v in [
        (0.5, [0, 0, 1]),
        (0.5, (0, 0, 1)),
        (0.5, (0.0, 0, 2)),
        (np.float64(0.5), [0, 0, 1]),
        (np.array(0.5), np.array([0, 0, 1])),
        ([0.5], [0, 0, 1]),
    ]:
        R = pk.angvec2r(theta, v)
        assert R.dtype == np.float64
        np.testing.assert_allclose(R.reshape(3, 3), ref, rtol=0, atol=1e-16)
    assert pk.angvec2r(1, [1, 0, 0]).dtype == np.float64


# -- tr2angvec -----------------------------------------------------------------------------


def test_tr2angvec_identity() -> None:
    for R in (np.eye(3), np.eye(4), [[1, 0, 0], [0, 1, 0], [0, 0, 1]]):
        theta, n = pk.tr2angvec(R)
        assert theta == 0.0
        assert isinstance(theta, np.float64)
        np.testing.assert_array_equal(n, [0.0, 0.0, 0.0])
    theta, n = pk.tr2angvec(np.stack([np.eye(3), pk.rotx(0.5)]))
    np.testing.assert_array_equal(theta[0], 0.0)
    np.testing.assert_array_equal(n[0], [0.0, 0.0, 0.0])
    np.testing.assert_allclose(theta[1], 0.5, rtol=1e-15)
    np.testing.assert_allclose(n[1], [1.0, 0.0, 0.0], rtol=0, atol=1e-16)


def test_tr2angvec_reference_values() -> None:
    theta, n = pk.tr2angvec(pk.roty(0.5))
    assert theta == 0.5
    np.testing.assert_array_equal(n, [0.0, 1.0, 0.0])
    theta, n = pk.tr2angvec(np.diag([1.0, -1.0, -1.0]))
    assert theta == PI
    np.testing.assert_array_equal(n, [1.0, 0.0, 0.0])
    theta, n = pk.tr2angvec(pk.rotz(90, unit="deg"), unit="deg")
    np.testing.assert_allclose(theta, 90.0, rtol=1e-15)
    np.testing.assert_allclose(n, [0.0, 0.0, 1.0], rtol=0, atol=1e-16)


@pytest.mark.parametrize("theta", [PI - 1e-6, PI - 1e-9, PI - 1e-12, PI])
def test_tr2angvec_near_pi(theta: float, rng: np.random.Generator) -> None:
    axes = [*np.eye(3), *random_axes(rng, 30), np.ones(3) / math.sqrt(3)]
    R = np.array([rodrigues(theta, n) for n in axes])
    t, n = pk.tr2angvec(R)
    np.testing.assert_allclose(t, theta, rtol=0, atol=ATOL_ANGLE)
    for k, ref in enumerate(axes):
        assert axis_err(n[k], ref) <= ATOL_AXIS
        ts, ns = pk.tr2angvec(R[k])
        assert abs(ts - theta) <= ATOL_ANGLE
        assert axis_err(ns, ref) <= ATOL_AXIS


def test_tr2angvec_exact_half_turn(rng: np.random.Generator) -> None:
    """``2 n nᵀ - I`` is exactly a half turn: θ is π to the last bit."""
    axes = [*np.eye(3), *random_axes(rng, 30)]
    t, n = pk.tr2angvec(np.array([half_turn(a) for a in axes]))
    np.testing.assert_array_equal(t, PI)
    for k, ref in enumerate(axes):
        assert axis_err(n[k], ref) <= ATOL_AXIS


@pytest.mark.parametrize("theta", [1e-12, 1e-9, 1e-6, 1e-3])
def test_tr2angvec_near_zero_relative_precision(theta: float, rng: np.random.Generator) -> None:
    """The angle to a few ulps *relative* (measured max 4.4e-16), the axis to a few ulps."""
    axes = [*np.eye(3), *random_axes(rng, 30)]
    R = np.array([rodrigues(theta, n) for n in axes])
    t, n = pk.tr2angvec(R)
    np.testing.assert_allclose(t, theta, rtol=ATOL_ANGLE, atol=0)
    np.testing.assert_allclose(n, axes, rtol=0, atol=ATOL_AXIS)
    for k in range(5):
        ts, ns = pk.tr2angvec(R[k])
        np.testing.assert_allclose(ts, theta, rtol=ATOL_ANGLE, atol=0)
        np.testing.assert_allclose(ns, axes[k], rtol=0, atol=ATOL_AXIS)


def test_tr2angvec_below_the_square_root_of_the_smallest_normal() -> None:
    """Relative precision holds down to tiny angles, where ``x² + y² + z²`` underflows."""
    n = np.array([0.6, 0.0, 0.8])
    R = rodrigues(1e-200, n)
    assert np.any(np.eye(3) != R)
    t, axis = pk.tr2angvec(R)
    np.testing.assert_allclose(t, 1e-200, rtol=ATOL_ANGLE, atol=0)
    np.testing.assert_allclose(axis, n, rtol=0, atol=ATOL_AXIS)


@given(any_rotations())
def test_tr2angvec_property_range_and_round_trip(R: np.ndarray) -> None:
    theta, n = pk.tr2angvec(R)
    assert 0.0 <= theta <= PI
    if theta == 0.0:
        np.testing.assert_array_equal(n, 0.0)
    else:
        np.testing.assert_allclose(np.linalg.norm(n), 1.0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(pk.angvec2r(theta, n), R, rtol=0, atol=ATOL_R)
    theta_b, n_b = pk.tr2angvec(R[None])
    np.testing.assert_allclose(theta_b[0], theta, rtol=0, atol=1e-15)
    np.testing.assert_allclose(n_b[0], n, rtol=0, atol=1e-15)


@given(st.floats(min_value=1e-300, max_value=PI), unit_vectors())
def test_angvec_property_inverse_pair(theta: float, n: np.ndarray) -> None:
    """tr2angvec(angvec2r(θ, n)) = (θ, n) for θ in (0, π), axis up to sign at π."""
    t, axis = pk.tr2angvec(pk.angvec2r(theta, n))
    np.testing.assert_allclose(t, theta, rtol=2e-15, atol=ATOL_ANGLE)
    if theta < PI - 1e-6:
        np.testing.assert_allclose(axis, n, rtol=0, atol=ATOL_AXIS)
    else:
        assert axis_err(axis, n) <= ATOL_AXIS


def test_tr2angvec_beyond_pi_and_negative(rng: np.random.Generator) -> None:
    """θ in (π, 2π) comes back as 2π - θ about -n; -θ as θ about -n."""
    axes = random_axes(rng, 20)
    t, n = pk.tr2angvec(pk.angvec2r(np.full(20, 4.0), axes))
    np.testing.assert_allclose(t, 2 * PI - 4.0, rtol=0, atol=2e-15)
    np.testing.assert_allclose(n, -axes, rtol=0, atol=ATOL_AXIS)
    t, n = pk.tr2angvec(pk.angvec2r(np.full(20, -1.0), axes))
    np.testing.assert_allclose(t, 1.0, rtol=0, atol=2e-15)
    np.testing.assert_allclose(n, -axes, rtol=0, atol=ATOL_AXIS)


def test_tr2angvec_matches_scipy(rng: np.random.Generator) -> None:
    R = Rotation.random(300, random_state=5)
    rotvec = R.as_rotvec()
    keep = np.linalg.norm(rotvec, axis=-1) < PI - 1e-3
    theta, n = pk.tr2angvec(R.as_matrix())
    np.testing.assert_allclose((theta[:, None] * n)[keep], rotvec[keep], rtol=0, atol=3e-15)


def test_tr2angvec_degrees(rng: np.random.Generator) -> None:
    R = Rotation.random(50, random_state=6).as_matrix()
    t_rad, n_rad = pk.tr2angvec(R)
    t_deg, n_deg = pk.tr2angvec(R, unit="deg")
    np.testing.assert_allclose(t_deg, np.degrees(t_rad), rtol=1e-15, atol=0)
    np.testing.assert_array_equal(n_deg, n_rad)
    assert np.all((t_deg >= 0) & (t_deg <= 180))
    ts, _ = pk.tr2angvec(R[0], unit="deg")
    np.testing.assert_allclose(ts, t_deg[0], rtol=1e-15)
    np.testing.assert_allclose(pk.angvec2r(t_deg, n_deg, unit="deg"), R, rtol=0, atol=ATOL_R)


def test_tr2angvec_4x4(rng: np.random.Generator) -> None:
    R = Rotation.random(8, random_state=7).as_matrix()
    T = np.zeros((8, 4, 4))
    T[:, :3, :3] = R
    T[:, :3, 3] = rng.normal(size=(8, 3))
    T[:, 3, 3] = 1.0
    for got, ref in zip(pk.tr2angvec(T), pk.tr2angvec(R), strict=True):
        np.testing.assert_array_equal(got, ref)
    for got, ref in zip(pk.tr2angvec(T[0]), pk.tr2angvec(R[0]), strict=True):
        np.testing.assert_array_equal(got, ref)


@pytest.mark.parametrize("batch", [(17,), (2, 3), (1,)])
def test_batch_equals_loop(batch: tuple[int, ...], rng: np.random.Generator) -> None:
    thetas = rng.uniform(-4, 4, size=batch)
    axes = rng.normal(size=(*batch, 3))
    R = pk.angvec2r(thetas, axes)
    T = pk.angvec2tr(thetas, axes)
    theta_b, n_b = pk.tr2angvec(R)
    assert theta_b.shape == batch
    assert n_b.shape == (*batch, 3)
    for idx in np.ndindex(*batch):
        np.testing.assert_allclose(R[idx], pk.angvec2r(thetas[idx], axes[idx]), atol=1e-15)
        np.testing.assert_allclose(T[idx], pk.angvec2tr(thetas[idx], axes[idx]), atol=1e-15)
        t, n = pk.tr2angvec(R[idx])
        np.testing.assert_allclose(theta_b[idx], t, rtol=0, atol=1e-15)
        np.testing.assert_allclose(n_b[idx], n, rtol=0, atol=1e-15)


def test_empty_batch() -> None:
    assert pk.angvec2r(np.zeros(0), [0, 0, 1]).shape == (0, 3, 3)
    theta, n = pk.tr2angvec(np.zeros((0, 3, 3)))
    assert theta.shape == (0,)
    assert n.shape == (0, 3)


def test_float32_keeps_its_precision() -> None:
    v = np.array([[0.0, 0.6, 0.8]], dtype=np.float32)
    R = pk.angvec2r(np.array([0.3], dtype=np.float32), v)
    assert R.dtype == np.float32
    theta, n = pk.tr2angvec(R)
    assert theta.dtype == np.float32
    assert n.dtype == np.float32
    np.testing.assert_allclose(theta, 0.3, rtol=1e-6)
    np.testing.assert_allclose(n, v, rtol=0, atol=1e-6)
