"""Quaternions (``posekit.core.quaternions``) against the notes, ERRATA 7-11 and scipy.

The references here are written out by hand from the notes (the closed form ``R(q)`` and
Shepperd's equations (1)-(10), corrected as in ERRATA 10), or are scipy, whose quaternions
are scalar last ``[x, y, z, w]`` and are reached only through :func:`posekit.q2xyzw`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import posekit as pk
from strategies import any_rotations, half_turn, rodrigues, unit_quaternions, unit_vectors

#: q2r against a closed form: measured max 1.6e-15 (7 eps) over 3e5 random unit quaternions.
ATOL_R = 2e-15
#: One rounding of a few products of numbers of order 1 (the Hamilton product, qunit).
ATOL_Q = 1e-15

PI = math.pi
ONE = np.array([1.0, 0.0, 0.0, 0.0])
I_, J_, K_ = np.eye(4)[1], np.eye(4)[2], np.eye(4)[3]


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(8675309)


def random_quaternions(rng: np.random.Generator, n: int, unit: bool = True) -> np.ndarray:
    q = rng.normal(size=(n, 4))
    if unit:
        return q / np.linalg.norm(q, axis=-1, keepdims=True)
    return q * rng.uniform(0.1, 10.0, size=(n, 1))


def notes_q2r(q: object) -> np.ndarray:
    """The notes' ``R(q)`` for ``q = a<b, c, d>`` (normalised first)."""
    a, b, c, d = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array(
        [
            [2 * (a * a + b * b) - 1, 2 * (b * c - a * d), 2 * (b * d + a * c)],
            [2 * (b * c + a * d), 2 * (a * a + c * c) - 1, 2 * (c * d - a * b)],
            [2 * (b * d - a * c), 2 * (c * d + a * b), 2 * (a * a + d * d) - 1],
        ]
    )


def notes_shepperd(R: np.ndarray) -> tuple[np.ndarray, str]:
    """The notes' algorithm: eqs (1)-(10), ERRATA 10, then the sign with ``s >= 0``."""
    (r11, r12, r13), (r21, r22, r23), (r31, r32, r33) = np.asarray(R, dtype=float)[:3, :3]
    if r11 + r22 + r33 > 0:
        a = 0.5 * math.sqrt(1 + r11 + r22 + r33)  # (1)
        b, c, d = (r32 - r23) / (4 * a), (r13 - r31) / (4 * a), (r21 - r12) / (4 * a)  # (5-7)
        branch = "trace"
    elif r11 >= r22 and r11 >= r33:
        b = 0.5 * math.sqrt(1 + r11 - r22 - r33)  # (2)
        a, c, d = (r32 - r23) / (4 * b), (r12 + r21) / (4 * b), (r13 + r31) / (4 * b)  # (5,8,9)
        branch = "r11"
    elif r22 >= r33:
        c = 0.5 * math.sqrt(1 - r11 + r22 - r33)  # (3)
        a, b, d = (r13 - r31) / (4 * c), (r12 + r21) / (4 * c), (r23 + r32) / (4 * c)  # (6,8,10)
        branch = "r22"
    else:
        d = 0.5 * math.sqrt(1 - r11 - r22 + r33)  # (4)
        a, b, c = (r21 - r12) / (4 * d), (r13 + r31) / (4 * d), (r23 + r32) / (4 * d)  # (7,9,10)
        branch = "r33"
    q = np.array([a, b, c, d])
    return (-q if a < 0 else q), branch


def shepperd_branch(R: np.ndarray) -> str:
    """The branch Shepperd's method takes: the largest of 4s², 4x², 4y², 4z² (eqs 1-4)."""
    (r11, _, _), (_, r22, _), (_, _, r33) = np.asarray(R)[:3, :3]
    diag = (1 + r11 + r22 + r33, 1 + r11 - r22 - r33, 1 - r11 + r22 - r33, 1 - r11 - r22 + r33)
    return ("trace", "r11", "r22", "r33")[int(np.argmax(diag))]


def hamilton(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """``(s1 s2 - v1·v2, s1 v2 + s2 v1 + v1 × v2)`` (ERRATA 9), broadcasting."""
    s1, v1 = p[..., :1], p[..., 1:]
    s2, v2 = q[..., :1], q[..., 1:]
    s = s1 * s2 - np.sum(v1 * v2, axis=-1, keepdims=True)
    return np.concatenate([s, s1 * v2 + s2 * v1 + np.cross(v1, v2)], axis=-1)


def sign_free_err(p: np.ndarray, q: np.ndarray) -> float:
    """Distance between two quaternions up to the sign (q and -q are one rotation)."""
    return float(min(np.max(np.abs(p - q)), np.max(np.abs(p + q))))


def angle_axis_q(theta: float, n: object) -> np.ndarray:
    """ERRATA 7: ``s = cos(θ/2)``, ``v = sin(θ/2) n̂``."""
    u = np.asarray(n, dtype=float) / np.linalg.norm(n)
    return np.array([math.cos(theta / 2), *(math.sin(theta / 2) * u)])


def skew(v: np.ndarray) -> np.ndarray:
    x, y, z = v
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


# -- q2r -------------------------------------------------------------------------------


def test_q2r_notes_closed_form(rng: np.random.Generator) -> None:
    q = random_quaternions(rng, 500)
    ref = np.array([notes_q2r(x) for x in q])
    np.testing.assert_allclose(pk.q2r(q), ref, rtol=0, atol=ATOL_R)
    for x, r in zip(q[:50], ref[:50], strict=True):
        np.testing.assert_allclose(pk.q2r(x), r, rtol=0, atol=ATOL_R)


def test_q2r_docstring_form(rng: np.random.Generator) -> None:
    """``R(q) = I + 2 s [v]x + 2 [v]x²`` for a unit q."""
    for q in random_quaternions(rng, 50):
        S = skew(q[1:])
        np.testing.assert_allclose(
            pk.q2r(q), np.eye(3) + 2 * q[0] * S + 2 * S @ S, rtol=0, atol=ATOL_R
        )


def test_q2r_matches_scipy(rng: np.random.Generator) -> None:
    q = random_quaternions(rng, 500)
    ref = Rotation.from_quat(pk.q2xyzw(q)).as_matrix()
    np.testing.assert_allclose(pk.q2r(q), ref, rtol=0, atol=ATOL_R)


def test_q2r_reference_values() -> None:
    c, s = math.cos(0.15), math.sin(0.15)
    np.testing.assert_allclose(pk.q2r([c, s, 0, 0]), pk.rotx(0.3), rtol=0, atol=1e-16)
    np.testing.assert_allclose(pk.q2r([c, 0, s, 0]), pk.roty(0.3), rtol=0, atol=1e-16)
    np.testing.assert_allclose(pk.q2r([c, 0, 0, s]), pk.rotz(0.3), rtol=0, atol=1e-16)
    np.testing.assert_array_equal(pk.q2r([1, 0, 0, 0]), np.eye(3))
    np.testing.assert_array_equal(pk.q2r([0, 1, 0, 0]), np.diag([1.0, -1.0, -1.0]))
    np.testing.assert_array_equal(pk.q2r([0, 0, 1, 0]), np.diag([-1.0, 1.0, -1.0]))
    np.testing.assert_array_equal(pk.q2r([0, 0, 0, 1]), np.diag([-1.0, -1.0, 1.0]))


def test_q2r_of_non_unit_equals_q2r_of_normalised(rng: np.random.Generator) -> None:
    q = random_quaternions(rng, 200, unit=False)
    u = q / np.linalg.norm(q, axis=-1, keepdims=True)
    np.testing.assert_allclose(pk.q2r(q), pk.q2r(u), rtol=0, atol=ATOL_R)
    np.testing.assert_allclose(pk.q2r(-q), pk.q2r(u), rtol=0, atol=ATOL_R)
    for x, y in zip(q[:20], u[:20], strict=True):
        np.testing.assert_allclose(pk.q2r(x), pk.q2r(y), rtol=0, atol=ATOL_R)


def test_q2r_is_a_rotation(rng: np.random.Generator) -> None:
    R = pk.q2r(random_quaternions(rng, 500, unit=False))
    np.testing.assert_allclose(
        np.swapaxes(R, -1, -2) @ R, np.broadcast_to(np.eye(3), R.shape), rtol=0, atol=ATOL_R
    )
    np.testing.assert_allclose(np.linalg.det(R), 1.0, rtol=0, atol=ATOL_R)


def test_q2tr(rng: np.random.Generator) -> None:
    q = random_quaternions(rng, 7, unit=False)
    T = pk.q2tr(q)
    assert T.shape == (7, 4, 4)
    np.testing.assert_array_equal(T[:, :3, :3], pk.q2r(q))
    np.testing.assert_array_equal(T[:, :3, 3], 0.0)
    np.testing.assert_array_equal(T[:, 3], np.broadcast_to([0.0, 0.0, 0.0, 1.0], (7, 4)))
    single = pk.q2tr(q[0])
    assert single.shape == (4, 4)
    np.testing.assert_allclose(single, T[0], rtol=0, atol=1e-15)


SCALES = (1e-300, 1e-160, 1e-100, 1e-8, 1e8, 1e100, 1e200, 1e300)


@pytest.mark.parametrize("scale", SCALES)
def test_q2r_scale_invariant_over_the_float_range(scale: float) -> None:
    """``R(λq) = R(q)`` for every non-zero finite λq (the docstring: "always a rotation")."""
    q = np.array([0.5, -0.1, 0.7, 0.5])
    q /= np.linalg.norm(q)
    ref = notes_q2r(q)
    np.testing.assert_allclose(pk.q2r(scale * q), ref, rtol=0, atol=ATOL_R)
    np.testing.assert_allclose(pk.q2r(np.array([scale * q, q])), [ref, ref], rtol=0, atol=ATOL_R)


@given(unit_quaternions(), st.integers(min_value=-1000, max_value=1000))
def test_q2r_property_tiny_and_huge_norms(q: np.ndarray, k: int) -> None:
    np.testing.assert_allclose(pk.q2r(q * 2.0**k), notes_q2r(q), rtol=0, atol=ATOL_R)


# -- r2q -------------------------------------------------------------------------------


def _check_r2q(R: np.ndarray, atol: float = ATOL_R) -> np.ndarray:
    q = pk.r2q(R)
    assert q.shape == (*np.shape(R)[:-2], 4)
    assert q.dtype == np.float64
    assert np.all(q[..., 0] >= 0.0)
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(pk.q2r(q), R, rtol=0, atol=atol)
    return q


def test_r2q_random(rng: np.random.Generator) -> None:
    R = np.array([notes_q2r(q) for q in random_quaternions(rng, 1000)])
    q = _check_r2q(R)
    for r, x in zip(R[:100], q[:100], strict=True):
        np.testing.assert_allclose(_check_r2q(r), x, rtol=0, atol=1e-15)


def test_r2q_identity_is_exact() -> None:
    np.testing.assert_array_equal(pk.r2q(np.eye(3)), ONE)
    np.testing.assert_array_equal(pk.r2q(np.eye(4)), ONE)
    np.testing.assert_array_equal(pk.r2q(np.eye(3)[None]), ONE[None])


@pytest.mark.parametrize(
    ("axis", "branch"), [(0, "r11"), (1, "r22"), (2, "r33")], ids=["x", "y", "z"]
)
def test_r2q_half_turn_about_coordinate_axis_is_exact(axis: int, branch: str) -> None:
    R = -np.eye(3)
    R[axis, axis] = 1.0
    assert shepperd_branch(R) == branch
    expected = np.eye(4)[axis + 1]
    np.testing.assert_array_equal(pk.r2q(R), expected)
    np.testing.assert_array_equal(pk.r2q(R[None]), expected[None])
    np.testing.assert_array_equal(pk.q2r(pk.r2q(R)), R)


def test_r2q_half_turns_about_random_axes(rng: np.random.Generator) -> None:
    n = rng.normal(size=(300, 3))
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    R = np.array([half_turn(x) for x in n])
    q = _check_r2q(R)
    np.testing.assert_array_equal(q[:, 0], 0.0)
    s = np.sign(np.sum(q[:, 1:] * n, axis=-1, keepdims=True))
    np.testing.assert_allclose(q[:, 1:] * s, n, rtol=0, atol=1e-15)


ADVERSARIAL_ANGLES = (1e-12, 1e-9, PI / 2, PI - 1e-9, PI - 1e-12, PI)


@pytest.mark.parametrize("theta", ADVERSARIAL_ANGLES)
def test_r2q_adversarial_angles(theta: float, rng: np.random.Generator) -> None:
    axes = [*np.eye(3), *rng.normal(size=(20, 3))]
    R = np.array([rodrigues(theta, n) for n in axes])
    q = _check_r2q(R)
    ref = np.array([angle_axis_q(theta, n) for n in axes])
    for x, y in zip(q, ref, strict=True):
        assert sign_free_err(x, y) <= 1e-15


def test_r2q_every_branch_is_exercised_and_exact(rng: np.random.Generator) -> None:
    """Curated inputs take each of the four branches; each is exact to rounding."""
    cases = [np.eye(3), rodrigues(0.3, rng.normal(size=3)), rodrigues(1e-12, [1, 2, 3])]
    for k in range(3):
        cases.append(half_turn(np.eye(3)[k]))
        cases.append(rodrigues(PI - 1e-12, np.eye(3)[k] + 0.1 * rng.normal(size=3)))
        cases.append(rodrigues(2.5, np.eye(3)[k] + 0.2 * rng.normal(size=3)))
        cases.append(half_turn(np.eye(3)[k] + 0.3 * rng.normal(size=3)))
    seen: dict[str, int] = {}
    for R in cases:
        branch = shepperd_branch(R)
        seen[branch] = seen.get(branch, 0) + 1
        q = _check_r2q(R)
        np.testing.assert_allclose(q, notes_shepperd(R)[0], rtol=0, atol=1e-15)
        np.testing.assert_array_equal(pk.r2q(R[None])[0], q)
    assert set(seen) == {"trace", "r11", "r22", "r33"}
    assert min(seen.values()) >= 3


@pytest.mark.parametrize(
    ("name", "R"),
    [
        ("trace", rodrigues(1.0, [0.3, -0.5, 0.8])),
        ("r11", rodrigues(3.0, [0.9, 0.3, -0.2])),
        ("r22", rodrigues(3.0, [0.3, -0.9, 0.2])),
        ("r33", rodrigues(3.0, [-0.2, 0.3, 0.9])),
    ],
    ids=["trace", "r11", "r22", "r33"],
)
def test_r2q_against_notes_shepperd_per_branch(name: str, R: np.ndarray) -> None:
    ref, branch = notes_shepperd(R)
    assert branch == name == shepperd_branch(R)
    np.testing.assert_allclose(pk.r2q(R), ref, rtol=0, atol=1e-15)
    np.testing.assert_allclose(pk.r2q(R[None]), ref[None], rtol=0, atol=1e-15)


def test_r2q_matches_scipy_up_to_sign(rng: np.random.Generator) -> None:
    R = Rotation.random(300, random_state=11).as_matrix()
    q = pk.r2q(R)
    ref = pk.xyzw2q(Rotation.from_matrix(R).as_quat())
    for x, y in zip(q, ref, strict=True):
        assert sign_free_err(x, y) <= 1e-15


def test_r2q_of_a_4x4_reads_the_rotation_part(rng: np.random.Generator) -> None:
    R = np.array([notes_q2r(q) for q in random_quaternions(rng, 5)])
    T = np.zeros((5, 4, 4))
    T[:, :3, :3] = R
    T[:, :3, 3] = rng.normal(size=(5, 3))
    T[:, 3, 3] = 1.0
    np.testing.assert_array_equal(pk.r2q(T), pk.r2q(R))
    np.testing.assert_array_equal(pk.r2q(T[0]), pk.r2q(R[0]))


def test_r2q_of_nearly_orthonormal_matrix_is_unit(rng: np.random.Generator) -> None:
    """The docstring: a matrix orthonormal to within atol still gets a unit quaternion (and
    with check=False, any matrix does)."""
    R = np.array([notes_q2r(q) for q in random_quaternions(rng, 100)])
    near = R + 1e-7 * rng.normal(size=R.shape)
    assert np.all(pk.isrot(near))
    far = R + 1e-3 * rng.normal(size=R.shape)
    for q in (pk.r2q(near), pk.r2q(far, check=False), pk.r2q(far, atol=1e-2)):
        np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, rtol=0, atol=1e-15)
        assert np.all(q[:, 0] >= 0.0)


@given(any_rotations())
def test_r2q_property_round_trip(R: np.ndarray) -> None:
    _check_r2q(R)
    ref, _ = notes_shepperd(R)
    np.testing.assert_allclose(pk.r2q(R), ref, rtol=0, atol=1e-15)


@given(unit_quaternions())
def test_q2r_r2q_property_double_cover(q: np.ndarray) -> None:
    """``r2q(q2r(q))`` is q or -q, whichever has ``s >= 0``."""
    p = pk.r2q(pk.q2r(q))
    assert sign_free_err(p, q) <= 1e-15
    assert p[0] >= 0.0


# -- angle and axis (ERRATA 7) ---------------------------------------------------------


@pytest.mark.parametrize("theta", [0.0, 1e-12, 1e-6, 0.4, PI / 2, 3.0, PI - 1e-12])
def test_unit_quaternion_from_angle_axis(theta: float, rng: np.random.Generator) -> None:
    for n in [*np.eye(3), *rng.normal(size=(10, 3))]:
        q = pk.r2q(pk.angvec2r(theta, n))
        ref = angle_axis_q(theta, n)
        np.testing.assert_allclose(q, ref, rtol=0, atol=ATOL_Q)
        np.testing.assert_allclose(q[1:], ref[1:], rtol=4 * np.finfo(float).eps, atol=0)


def test_unit_quaternion_from_angle_axis_beyond_pi(rng: np.random.Generator) -> None:
    """For θ in (π, 2π), cos(θ/2) < 0: r2q returns the other sign, -q."""
    for theta in (PI + 1e-9, 4.0, 2 * PI - 1e-3):
        for n in rng.normal(size=(5, 3)):
            q = pk.r2q(pk.angvec2r(theta, n))
            np.testing.assert_allclose(q, -angle_axis_q(theta, n), rtol=0, atol=ATOL_Q)


@given(unit_vectors(), st.floats(min_value=0.0, max_value=PI))
def test_angle_axis_property(n: np.ndarray, theta: float) -> None:
    q = pk.r2q(pk.angvec2r(theta, n))
    assert sign_free_err(q, angle_axis_q(theta, n)) <= ATOL_Q


# -- Hamilton product ------------------------------------------------------------------


@pytest.mark.parametrize(
    ("a", "b", "c"),
    [
        (I_, I_, -ONE),
        (J_, J_, -ONE),
        (K_, K_, -ONE),
        (I_, J_, K_),
        (J_, K_, I_),
        (K_, I_, J_),
        (J_, I_, -K_),
        (K_, J_, -I_),
        (I_, K_, -J_),
        (ONE, I_, I_),
        (J_, ONE, J_),
    ],
    ids=["ii", "jj", "kk", "ij", "jk", "ki", "ji", "kj", "ik", "1i", "j1"],
)
def test_hamilton_units(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> None:
    """ERRATA 8: i² = j² = k² = -1, ij = k, jk = i, ki = j (and the reversed products)."""
    np.testing.assert_array_equal(pk.qqmul(a, b), c)
    np.testing.assert_array_equal(pk.qqmul(a[None], b), c[None])


def test_hamilton_ijk_is_minus_one() -> None:
    np.testing.assert_array_equal(pk.qqmul(pk.qqmul(I_, J_), K_), -ONE)
    np.testing.assert_array_equal(pk.qqmul(I_, pk.qqmul(J_, K_)), -ONE)


def test_qqmul_against_hamilton_formula(rng: np.random.Generator) -> None:
    p = random_quaternions(rng, 300, unit=False)
    q = random_quaternions(rng, 300, unit=False)
    scale = np.linalg.norm(p, axis=-1) * np.linalg.norm(q, axis=-1)
    err = np.max(np.abs(pk.qqmul(p, q) - hamilton(p, q)), axis=-1)
    assert np.all(err <= ATOL_Q * scale)


def test_qqmul_as_left_multiplication_matrix(rng: np.random.Generator) -> None:
    """``p ⊗ q = L(p) q`` with the corrected 4x4 matrix of ERRATA 9."""
    for p, q in zip(random_quaternions(rng, 20), random_quaternions(rng, 20), strict=True):
        s, x, y, z = p
        L = np.array([[s, -x, -y, -z], [x, s, -z, y], [y, z, s, -x], [z, -y, x, s]])
        np.testing.assert_allclose(pk.qqmul(p, q), L @ q, rtol=0, atol=ATOL_Q)


def test_qqmul_composes_rotations(rng: np.random.Generator) -> None:
    """``q2r(q1 ⊗ q2) = q2r(q1) q2r(q2)``, unit or not."""
    for unit in (True, False):
        p = random_quaternions(rng, 300, unit)
        q = random_quaternions(rng, 300, unit)
        np.testing.assert_allclose(
            pk.q2r(pk.qqmul(p, q)), pk.q2r(p) @ pk.q2r(q), rtol=0, atol=ATOL_R
        )


@given(unit_quaternions(), unit_quaternions(), unit_quaternions())
def test_qqmul_property_group_axioms(p: np.ndarray, q: np.ndarray, r: np.ndarray) -> None:
    np.testing.assert_allclose(
        pk.qqmul(pk.qqmul(p, q), r), pk.qqmul(p, pk.qqmul(q, r)), rtol=0, atol=ATOL_Q
    )
    np.testing.assert_allclose(pk.qnorm(pk.qqmul(p, q)), 1.0, rtol=0, atol=ATOL_Q)
    np.testing.assert_allclose(
        pk.qconj(pk.qqmul(p, q)), pk.qqmul(pk.qconj(q), pk.qconj(p)), rtol=0, atol=ATOL_Q
    )
    np.testing.assert_allclose(pk.q2r(pk.qqmul(p, q)), pk.q2r(p) @ pk.q2r(q), rtol=0, atol=ATOL_R)


def test_qqmul_broadcasts(rng: np.random.Generator) -> None:
    p = random_quaternions(rng, 5).reshape(5, 1, 4)
    q = random_quaternions(rng, 3)
    out = pk.qqmul(p, q)
    assert out.shape == (5, 3, 4)
    for i in range(5):
        for j in range(3):
            np.testing.assert_allclose(out[i, j], pk.qqmul(p[i, 0], q[j]), rtol=0, atol=1e-15)
    assert pk.qqmul(q[0], q).shape == (3, 4)
    assert pk.qqmul(q, q[0]).shape == (3, 4)


# -- conjugate, inverse, norm, unit ------------------------------------------------------


def test_qconj(rng: np.random.Generator) -> None:
    q = random_quaternions(rng, 10, unit=False)
    c = pk.qconj(q)
    np.testing.assert_array_equal(c, q * [1.0, -1.0, -1.0, -1.0])
    np.testing.assert_array_equal(pk.qconj(c), q)
    np.testing.assert_array_equal(pk.qconj([1, 2, 3, 4]), [1.0, -2.0, -3.0, -4.0])
    np.testing.assert_array_equal(pk.qconj(q[0]), c[0])
    np.testing.assert_allclose(
        pk.q2r(pk.qconj(q)), np.swapaxes(pk.q2r(q), -1, -2), rtol=0, atol=ATOL_R
    )


def test_qinv(rng: np.random.Generator) -> None:
    q = random_quaternions(rng, 300, unit=False)
    one = np.broadcast_to(ONE, q.shape)
    np.testing.assert_allclose(pk.qqmul(q, pk.qinv(q)), one, rtol=0, atol=ATOL_Q)
    np.testing.assert_allclose(pk.qqmul(pk.qinv(q), q), one, rtol=0, atol=ATOL_Q)
    n2 = np.sum(q * q, axis=-1, keepdims=True)
    np.testing.assert_allclose(pk.qinv(q), pk.qconj(q) / n2, rtol=1e-15, atol=0)
    for x in q[:10]:
        np.testing.assert_allclose(pk.qqmul(x, pk.qinv(x)), ONE, rtol=0, atol=ATOL_Q)
    np.testing.assert_array_equal(pk.qinv([0, 0, 2, 0]), [0.0, 0.0, -0.5, 0.0])
    u = random_quaternions(rng, 20)
    np.testing.assert_allclose(pk.qinv(u), pk.qconj(u), rtol=0, atol=ATOL_Q)


def test_qnorm(rng: np.random.Generator) -> None:
    q = random_quaternions(rng, 50, unit=False)
    np.testing.assert_allclose(pk.qnorm(q), np.linalg.norm(q, axis=-1), rtol=5e-16, atol=0)
    assert pk.qnorm(q).shape == (50,)
    assert pk.qnorm(q.reshape(5, 10, 4)).shape == (5, 10)
    single = pk.qnorm([1, 1, 1, 1])
    assert isinstance(single, np.float64)
    assert single == 2.0
    assert pk.qnorm((0, 0, 0, 0)) == 0.0
    assert pk.qnorm(np.array([3.0, 0.0, 4.0, 0.0])) == 5.0


def test_qunit(rng: np.random.Generator) -> None:
    q = random_quaternions(rng, 300, unit=False)
    u = pk.qunit(q)
    np.testing.assert_allclose(np.linalg.norm(u, axis=-1), 1.0, rtol=0, atol=ATOL_Q)
    np.testing.assert_allclose(u * np.linalg.norm(q, axis=-1, keepdims=True), q, rtol=1e-15)
    np.testing.assert_array_equal(pk.qunit([0, 0, 0, 2]), [0.0, 0.0, 0.0, 1.0])
    np.testing.assert_allclose(pk.qunit([-3, 0, 4, 0]), [-0.6, 0.0, 0.8, 0.0], rtol=0, atol=2e-16)
    for x, y in zip(q[:10], u[:10], strict=True):
        np.testing.assert_allclose(pk.qunit(x), y, rtol=0, atol=1e-16)


@pytest.mark.parametrize("scale", SCALES)
def test_norm_inverse_unit_over_the_float_range(scale: float) -> None:
    """|λq| = λ|q|, (λq)⁻¹ = q*/λ and unit(λq) = q for a unit q and any λ in range."""
    q = np.array([0.5, -0.5, 0.1, 0.7])
    q /= np.linalg.norm(q)
    np.testing.assert_allclose(pk.qnorm(scale * q), scale, rtol=1e-15, atol=0)
    np.testing.assert_allclose(pk.qunit(scale * q), q, rtol=0, atol=ATOL_Q)
    np.testing.assert_allclose(pk.qinv(scale * q) * scale, pk.qconj(q), rtol=0, atol=ATOL_Q)
    batch = np.array([scale * q, q])
    np.testing.assert_allclose(pk.qnorm(batch), [scale, 1.0], rtol=1e-15, atol=0)
    np.testing.assert_allclose(pk.qunit(batch), [q, q], rtol=0, atol=ATOL_Q)


@given(unit_quaternions(), st.integers(min_value=-1000, max_value=1000))
def test_qnorm_qunit_property_tiny_and_huge_norms(q: np.ndarray, k: int) -> None:
    lam = 2.0**k
    np.testing.assert_allclose(pk.qnorm(lam * q), lam * np.linalg.norm(q), rtol=1e-15)
    np.testing.assert_allclose(pk.qunit(lam * q), pk.qunit(q), rtol=0, atol=ATOL_Q)


# -- rotating vectors ---------------------------------------------------------------------


def test_qvmul_equals_matrix_product(rng: np.random.Generator) -> None:
    q = random_quaternions(rng, 300, unit=False)
    v = rng.uniform(-1, 1, size=(300, 3))
    ref = np.einsum("nij,nj->ni", pk.q2r(q), v)
    np.testing.assert_allclose(pk.qvmul(q, v), ref, rtol=0, atol=ATOL_R)


def test_qvmul_equals_sandwich_product(rng: np.random.Generator) -> None:
    """``v' = q ⊗ (0, v) ⊗ q⁻¹``."""
    q = random_quaternions(rng, 300, unit=False)
    v = rng.uniform(-1, 1, size=(300, 3))
    p = pk.qqmul(pk.qqmul(q, np.concatenate([np.zeros((300, 1)), v], axis=-1)), pk.qinv(q))
    np.testing.assert_allclose(p[:, 0], 0.0, rtol=0, atol=ATOL_R)
    np.testing.assert_allclose(pk.qvmul(q, v), p[:, 1:], rtol=0, atol=ATOL_R)


def test_qvmul_reference_values() -> None:
    c = math.cos(PI / 4)
    np.testing.assert_allclose(pk.qvmul([c, 0, 0, c], [1, 0, 0]), [0, 1, 0], atol=1e-16)
    np.testing.assert_allclose(pk.qvmul([c, c, 0, 0], [0, 1, 0]), [0, 0, 1], atol=1e-16)
    np.testing.assert_array_equal(pk.qvmul([0, 0, 1, 0], [1, 2, 3]), [-1.0, 2.0, -3.0])
    np.testing.assert_array_equal(pk.qvmul([2, 0, 0, 0], [1, 2, 3]), [1.0, 2.0, 3.0])


@pytest.mark.parametrize(
    ("qshape", "vshape", "out"),
    [
        ((5, 4), (3,), (5, 3)),
        ((4,), (5, 3), (5, 3)),
        ((2, 1, 4), (1, 3, 3), (2, 3, 3)),
        ((5, 4), (5, 3), (5, 3)),
        ((1, 4), (3,), (1, 3)),
    ],
)
def test_qvmul_broadcasts(
    qshape: tuple[int, ...],
    vshape: tuple[int, ...],
    out: tuple[int, ...],
    rng: np.random.Generator,
) -> None:
    q = rng.normal(size=qshape)
    v = rng.normal(size=vshape)
    w = pk.qvmul(q, v)
    assert w.shape == out
    qb = np.broadcast_to(q, (*out[:-1], 4))
    vb = np.broadcast_to(v, out)
    for idx in np.ndindex(*out[:-1]):
        np.testing.assert_allclose(w[idx], pk.qvmul(qb[idx], vb[idx]), rtol=0, atol=1e-15)
        np.testing.assert_allclose(w[idx], pk.q2r(qb[idx]) @ vb[idx], rtol=0, atol=4e-15)


@pytest.mark.parametrize("scale", SCALES)
def test_qvmul_scale_invariant_over_the_float_range(scale: float) -> None:
    q = np.array([0.5, 0.5, -0.5, 0.5])
    v = np.array([1.0, 2.0, 3.0])
    ref = notes_q2r(q) @ v
    np.testing.assert_allclose(pk.qvmul(scale * q, v), ref, rtol=0, atol=4 * ATOL_R)
    np.testing.assert_allclose(
        pk.qvmul(np.array([scale * q, q]), v), [ref, ref], rtol=0, atol=4 * ATOL_R
    )


@given(unit_quaternions(), unit_vectors())
def test_qvmul_property(q: np.ndarray, v: np.ndarray) -> None:
    w = pk.qvmul(q, v)
    np.testing.assert_allclose(np.linalg.norm(w), 1.0, rtol=0, atol=ATOL_R)
    np.testing.assert_allclose(w, notes_q2r(q) @ v, rtol=0, atol=ATOL_R)
    np.testing.assert_allclose(pk.qvmul(pk.qconj(q), w), v, rtol=0, atol=2 * ATOL_R)


# -- scalar-last converters --------------------------------------------------------------


def test_xyzw_layout() -> None:
    np.testing.assert_array_equal(pk.q2xyzw([1, 2, 3, 4]), [2.0, 3.0, 4.0, 1.0])
    np.testing.assert_array_equal(pk.xyzw2q([2, 3, 4, 1]), [1.0, 2.0, 3.0, 4.0])
    assert pk.q2xyzw((1, 2, 3, 4)).dtype == np.float64


def test_xyzw_round_trips(rng: np.random.Generator) -> None:
    q = rng.normal(size=(2, 3, 4))
    np.testing.assert_array_equal(pk.xyzw2q(pk.q2xyzw(q)), q)
    np.testing.assert_array_equal(pk.q2xyzw(pk.xyzw2q(q)), q)
    assert pk.q2xyzw(q).shape == (2, 3, 4)
    np.testing.assert_array_equal(pk.q2xyzw(q)[..., 3], q[..., 0])


def test_xyzw_agrees_with_scipy(rng: np.random.Generator) -> None:
    q = random_quaternions(rng, 100)
    r = Rotation.from_quat(pk.q2xyzw(q))
    np.testing.assert_allclose(r.as_matrix(), pk.q2r(q), rtol=0, atol=ATOL_R)
    back = pk.xyzw2q(r.as_quat())
    for x, y in zip(back, q, strict=True):
        assert sign_free_err(x, y) <= 1e-15


# -- batch == loop, input types, dtype ----------------------------------------------------


def _loop(f: Callable[..., Any], *arrays: np.ndarray, core: int) -> np.ndarray:
    """Apply ``f`` to each pose: the batch is ``arrays[0]`` without its last ``core`` axes."""
    batch = arrays[0].shape[: arrays[0].ndim - core]
    out = [f(*(a[idx] for a in arrays)) for idx in np.ndindex(*batch)]
    return np.array(out).reshape(*batch, *np.shape(out[0]))


@pytest.mark.parametrize("batch", [(17,), (2, 3), (1,)])
def test_batch_equals_loop(batch: tuple[int, ...], rng: np.random.Generator) -> None:
    q = rng.normal(size=(*batch, 4))
    p = rng.normal(size=(*batch, 4))
    v = rng.normal(size=(*batch, 3))
    R = pk.q2r(rng.normal(size=(*batch, 4)))
    cases = [
        (pk.q2r(q), _loop(pk.q2r, q, core=1)),
        (pk.q2tr(q), _loop(pk.q2tr, q, core=1)),
        (pk.r2q(R), _loop(pk.r2q, R, core=2)),
        (pk.qqmul(q, p), _loop(pk.qqmul, q, p, core=1)),
        (pk.qconj(q), _loop(pk.qconj, q, core=1)),
        (pk.qinv(q), _loop(pk.qinv, q, core=1)),
        (pk.qnorm(q), _loop(pk.qnorm, q, core=1)),
        (pk.qunit(q), _loop(pk.qunit, q, core=1)),
        (pk.qvmul(q, v), _loop(pk.qvmul, q, v, core=1)),
        (pk.q2xyzw(q), _loop(pk.q2xyzw, q, core=1)),
        (pk.xyzw2q(q), _loop(pk.xyzw2q, q, core=1)),
    ]
    for got, ref in cases:
        assert got.shape == ref.shape
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-15)


def test_empty_batch() -> None:
    assert pk.q2r(np.zeros((0, 4))).shape == (0, 3, 3)
    assert pk.r2q(np.zeros((0, 3, 3))).shape == (0, 4)
    assert pk.qqmul(np.zeros((0, 4)), [1, 0, 0, 0]).shape == (0, 4)
    assert pk.qvmul(np.zeros((0, 4)), [1, 0, 0]).shape == (0, 3)


Q_FORMS = [
    [0, 1, 0, 0],
    (0, 1, 0, 0),
    [0.0, 1, 0, 0.0],
    (np.float64(0), 1.0, 0, 0),
    np.array([0, 1, 0, 0]),
    np.array([0.0, 1.0, 0.0, 0.0]),
]


@pytest.mark.parametrize(
    "q",
    Q_FORMS,
    ids=["list-int", "tuple-int", "list-mixed", "tuple-np", "array-int", "array-float"],
)
def test_single_input_forms_give_float64(q: object) -> None:
    ref_R = np.diag([1.0, -1.0, -1.0])
    v = [1, 2, 3]
    results = {
        "q2r": (pk.q2r(q), ref_R),
        "q2tr": (pk.q2tr(q)[:3, :3], ref_R),
        "qqmul": (pk.qqmul(q, q), -ONE),
        "qconj": (pk.qconj(q), -I_),
        "qinv": (pk.qinv(q), -I_),
        "qunit": (pk.qunit(q), I_),
        "qvmul": (pk.qvmul(q, v), np.array([1.0, -2.0, -3.0])),
        "q2xyzw": (pk.q2xyzw(q), np.array([1.0, 0.0, 0.0, 0.0])),
        "xyzw2q": (pk.xyzw2q(q), np.array([0.0, 0.0, 1.0, 0.0])),
    }
    for name, (got, ref) in results.items():
        assert isinstance(got, np.ndarray), name
        assert got.dtype == np.float64, name
        assert got.shape == ref.shape, name
        np.testing.assert_array_equal(got, ref, err_msg=name)
    assert pk.qnorm(q) == 1.0


@pytest.mark.parametrize(
    "R",
    [
        [[0, -1, 0], [1, 0, 0], [0, 0, 1]],
        ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
        np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1]]),
        np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]]),
        [[0, -1, 0, 5], [1, 0, 0, 6], [0, 0, 1, 7], [0, 0, 0, 1]],
    ],
    ids=["list", "tuple", "array-int", "array-float", "list-4x4"],
)
def test_r2q_single_input_forms(R: object) -> None:
    q = pk.r2q(R)
    assert q.dtype == np.float64
    assert q.shape == (4,)
    h = math.sqrt(0.5)
    np.testing.assert_allclose(q, [h, 0.0, 0.0, h], rtol=0, atol=2e-16)


def test_float32_keeps_its_precision(rng: np.random.Generator) -> None:
    q = random_quaternions(rng, 4).astype(np.float32)
    v = rng.normal(size=(4, 3)).astype(np.float32)
    R = pk.q2r(q.astype(np.float64)).astype(np.float32)
    for name, got in {
        "q2r": pk.q2r(q),
        "q2tr": pk.q2tr(q),
        "r2q": pk.r2q(R),
        "qqmul": pk.qqmul(q, q),
        "qconj": pk.qconj(q),
        "qinv": pk.qinv(q),
        "qunit": pk.qunit(q),
        "qnorm": pk.qnorm(q),
        "qvmul": pk.qvmul(q, v),
        "q2xyzw": pk.q2xyzw(q),
        "q2r-single": pk.q2r(q[0]),
    }.items():
        assert got.dtype == np.float32, name
    np.testing.assert_allclose(pk.q2r(q), pk.q2r(q.astype(np.float64)), rtol=0, atol=1e-6)
    np.testing.assert_allclose(pk.r2q(R), pk.r2q(R.astype(np.float64)), rtol=0, atol=1e-6)


def test_qunit_is_idempotent_and_keeps_unit_quaternions() -> None:
    q = pk.rand_q(7, (1000,))
    np.testing.assert_array_equal(pk.qunit(q), q)
    u = pk.qunit(3.0 * q)
    np.testing.assert_array_equal(pk.qunit(u), u)
    np.testing.assert_array_equal(pk.qunit(q[0]), q[0])
    np.testing.assert_array_equal(pk.qslerp(q[:500], q[500:], 0.0), q[:500])
