"""Exponential coordinates (``posekit.core.lie``): trexp, trlog, tr2adjoint, the Jacobians.

References, all independent of posekit's formulas:

- ``scipy.linalg.expm`` / ``logm`` of ``skew(ω)`` and ``skewa((v, ω))``, and scipy's
  ``Rotation.from_rotvec`` / ``as_rotvec``;
- the exponential series ``Σ Xᵏ/k!`` and the Jacobian series ``J_l(x) = Σ ad(x)ᵏ/(k+1)!``
  summed exactly enough in 40-digit decimal arithmetic (:func:`series`), where
  ``ad((v, ω)) = [[ [ω]x, [v]x ], [0, [ω]x]]`` (Barfoot, translation first), ``ad(ω) = [ω]x``
  and ``J_r(x) = J_l(-x)``;
- central differences of the definitions ``exp(x + δ) ≈ exp(J_l(x) δ) exp(x)`` and
  ``exp(x + δ) ≈ exp(x) exp(J_r(x) δ)``.

Sample sets: random, near the identity (1e-12 ... 1e-3, 0.01 and both sides of the Taylor
switch at θ = 0.1), near π (π - 1e-3 ... π - 1e-12) and exactly π (half turns about arbitrary
axes).
"""

from __future__ import annotations

import math
from decimal import Decimal, localcontext

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import posekit as pk
from strategies import any_rotations, half_turn, rodrigues, transforms, unit_vectors

PI = math.pi
EPS = float(np.finfo(np.float64).eps)

#: Angles near the identity, including both sides of the Taylor switch at θ = 0.1.
SMALL = (1e-12, 1e-9, 1e-6, 1e-3, 0.01, 0.1 - 1e-9, 0.1, 0.1 + 1e-9)
#: Angles near π (the acos-of-trace formula loses 1e-3 rad at π - 1e-7).
NEAR_PI = (PI - 1e-3, PI - 1e-6, PI - 1e-7, PI - 1e-9, PI - 1e-12)
MIDDLE = (0.3, 1.0, 2.0, 3.0)
#: Every angle class at once; batches built from these mix all the np.where branches.
ALL_ANGLES = (0.0, *SMALL, *MIDDLE, *NEAR_PI, PI)

# Tolerances. Each was measured over the samples of its test (seeded), then given a small
# margin; the measured maximum is in the comment.
#: trexp(log(X)) - X for rotations: measured 1.3e-15 (random, near 0, near and at π).
ATOL_EXPLOG_R = 2e-15
#: trexp(log(T)) - T for transforms with |t_i| <= 5: measured 4.4e-15 (5 ulp of 5).
ATOL_EXPLOG_T = 6e-15
#: |trlog(trexp(ω)) - ω| / |ω| for |ω| < π: measured 5.5e-16.
RTOL_LOGEXP_W = 8e-16
#: |trlog(trexp(ξ)) - ξ| / |ξ| for twists with |v_i| <= 5: measured 6.6e-16.
RTOL_LOGEXP_XI = 1e-15
#: trexp against the exact series (|v_i| <= 1 for twists): measured 7.8e-16.
ATOL_EXP_SERIES = 1.2e-15
#: SO(3) Jacobians and their inverses against the exact series: measured 2.5e-16.
ATOL_JAC3_SERIES = 5e-16
#: SE(3) Jacobians against the exact series, per unit of (1 + |v|), at every angle
#: (the series of Q's coefficients serve up to θ = 0.1): measured 2.1e-16.
ATOL_JAC6_SERIES = 5e-16
#: Central differences with step 1e-6: truncation ~h² and rounding ~eps/h; measured 6.8e-10.
ATOL_JAC_FD = 3e-9
#: J @ J⁻¹ - I over batches of every angle class: measured 1.1e-15.
ATOL_JAC_INV = 1.5e-15


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(31415)


# -- helpers ----------------------------------------------------------------------------


def max_err(a: object, b: object) -> float:
    return float(np.max(np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))))


def axes(rng: np.random.Generator, n: int) -> np.ndarray:
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def rotvecs(rng: np.random.Generator, n: int, angle: float) -> np.ndarray:
    """``n`` rotation vectors of length ``angle`` about random axes."""
    return angle * axes(rng, n)


def twists(rng: np.random.Generator, n: int, angle: float, vmax: float = 5.0) -> np.ndarray:
    return np.concatenate((rng.uniform(-vmax, vmax, (n, 3)), rotvecs(rng, n, angle)), axis=-1)


def hom(R: np.ndarray, t: np.ndarray) -> np.ndarray:
    T = np.zeros((*R.shape[:-2], 4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = t
    T[..., 3, 3] = 1.0
    return T


def hinv(X: np.ndarray) -> np.ndarray:
    """Closed-form inverse of a rotation or a single transform."""
    if X.shape == (3, 3):
        return X.T
    R, t = X[:3, :3], X[:3, 3]
    return hom(R.T, -R.T @ t)


def ad(x: np.ndarray) -> np.ndarray:
    """``ad(ω) = [ω]x``; ``ad((v, ω)) = [[ [ω]x, [v]x ], [0, [ω]x]]``."""
    if x.shape == (3,):
        return pk.skew(x)
    out = np.zeros((6, 6))
    out[:3, :3] = out[3:, 3:] = pk.skew(x[3:])
    out[:3, 3:] = pk.skew(x[:3])
    return out


def series(A: np.ndarray, m: int) -> np.ndarray:
    """``Σ_k Aᵏ / (k + m)!`` in 40-digit decimal arithmetic, rounded to float64.

    ``m = 0`` is the exponential, ``m = 1`` the function ``(e^A - I) A⁻¹`` of the Jacobians.
    The inputs are read exactly; the sum stops when a term is below 1e-36.
    """
    n = A.shape[0]
    with localcontext() as ctx:
        ctx.prec = 40
        a = [[Decimal(float(x)) for x in row] for row in A]
        first = Decimal(1) / math.factorial(m)
        term = [[first if i == j else Decimal(0) for j in range(n)] for i in range(n)]
        total = [row[:] for row in term]
        k = 0
        while max(abs(x) for row in term for x in row) > Decimal("1e-36"):
            k += 1
            term = [
                [
                    sum((term[i][p] * a[p][j] for p in range(n)), Decimal(0)) / (k + m)
                    for j in range(n)
                ]
                for i in range(n)
            ]
            total = [[total[i][j] + term[i][j] for j in range(n)] for i in range(n)]
        return np.array([[float(x) for x in row] for row in total])


def numeric_jacobian(x: np.ndarray, side: str, inv: bool, h: float = 1e-6) -> np.ndarray:
    """Central differences of the definitions of J_l, J_r (inv=False) and their inverses.

    J_l: ``log(exp(x + δ) exp(x)⁻¹) ≈ J_l δ``; J_r: ``log(exp(x)⁻¹ exp(x + δ)) ≈ J_r δ``;
    J_l⁻¹: ``log(exp(δ) exp(x)) ≈ x + J_l⁻¹ δ``; J_r⁻¹: ``log(exp(x) exp(δ)) ≈ x + J_r⁻¹ δ``.
    """
    n = x.shape[0]
    X = pk.trexp(x)
    Xi = hinv(X)
    cols = []
    for d in h * np.eye(n):
        if inv:
            plus, minus = (
                (pk.trexp(d) @ X, pk.trexp(-d) @ X)
                if side == "left"
                else (X @ pk.trexp(d), X @ pk.trexp(-d))
            )
        else:
            plus, minus = (
                (pk.trexp(x + d) @ Xi, pk.trexp(x - d) @ Xi)
                if side == "left"
                else (Xi @ pk.trexp(x + d), Xi @ pk.trexp(x - d))
            )
        cols.append((pk.trlog(plus, twist=True) - pk.trlog(minus, twist=True)) / (2 * h))
    return np.stack(cols, axis=-1)


def mixed_rotvecs(rng: np.random.Generator, per_angle: int = 3) -> np.ndarray:
    """Rotation vectors of every angle class, shuffled together: shape (n, 3)."""
    w = np.concatenate([rotvecs(rng, per_angle, a) for a in ALL_ANGLES])
    return w[rng.permutation(len(w))]


def mixed_twists(rng: np.random.Generator) -> np.ndarray:
    w = mixed_rotvecs(rng)
    return np.concatenate((rng.uniform(-5.0, 5.0, w.shape), w), axis=-1)


# -- trexp against scipy ----------------------------------------------------------------


def test_trexp_so3_matches_expm_and_rotvec(rng):
    # expm itself loses accuracy beyond |ω| = π (5e-14 at 2π, measured against the exact
    # series); from_rotvec and the series cover the larger angles.
    w = rotvecs(rng, 50, 1.0) * rng.uniform(0.0, PI, (50, 1))
    R = pk.trexp(w)
    assert R.shape == (50, 3, 3)
    for wi, Ri in zip(w, R, strict=True):
        assert max_err(Ri, scipy.linalg.expm(pk.skew(wi))) <= 4e-15  # measured 2.4e-15
    w = rotvecs(rng, 3000, 1.0) * rng.uniform(0.0, 3 * PI, (3000, 1))
    assert max_err(pk.trexp(w), Rotation.from_rotvec(w).as_matrix()) <= 1.5e-15  # m. 1.1e-15


def test_trexp_se3_matches_expm(rng):
    xi = np.concatenate(
        (rng.uniform(-5.0, 5.0, (50, 3)), rotvecs(rng, 50, 1.0) * rng.uniform(0, PI, (50, 1))),
        axis=-1,
    )
    T = pk.trexp(xi)
    assert T.shape == (50, 4, 4)
    np.testing.assert_array_equal(T[:, 3], np.broadcast_to([0.0, 0.0, 0.0, 1.0], (50, 4)))
    for x, Ti in zip(xi, T, strict=True):
        assert max_err(Ti, scipy.linalg.expm(pk.skewa(x))) <= 1.5e-14  # measured 7.1e-15


@pytest.mark.parametrize("angle", [*ALL_ANGLES, 4.0, 2 * PI, 9.0])
def test_trexp_matches_exact_series(rng, angle):
    for w in rotvecs(rng, 3, angle):
        assert max_err(pk.trexp(w), series(pk.skew(w), 0)) <= ATOL_EXP_SERIES
    for x in twists(rng, 2, angle, vmax=1.0):
        assert max_err(pk.trexp(x), series(pk.skewa(x), 0)) <= ATOL_EXP_SERIES


def test_trexp_known_values():
    np.testing.assert_allclose(pk.trexp([0.0, 0.0, 0.3]), pk.rotz(0.3), atol=EPS, rtol=0)
    np.testing.assert_allclose(pk.trexp([-0.7, 0.0, 0.0]), pk.rotx(-0.7), atol=EPS, rtol=0)
    np.testing.assert_array_equal(pk.trexp([0.0, 0.0, 0.0]), np.eye(3))
    np.testing.assert_array_equal(pk.trexp([1.0, 2.0, 3.0, 0.0, 0.0, 0.0]), pk.transl(1, 2, 3))
    np.testing.assert_allclose(pk.trexp([0.0, 0.0, PI]), np.diag([-1.0, -1.0, 1.0]), atol=EPS)
    # A screw about z through the origin: half a turn while advancing 2 along z.
    T = pk.trexp([0.0, 0.0, 2.0, 0.0, 0.0, PI])
    np.testing.assert_allclose(T, pk.transl(0, 0, 2) @ pk.trotz(PI), atol=EPS, rtol=0)


# -- trlog against scipy ----------------------------------------------------------------


def test_trlog_matches_logm_away_from_pi(rng):
    # logm and expm take ~0.1 s and ~0.02 s a call: few samples; from_rotvec/as_rotvec and
    # the exact series cover many more.
    w = rotvecs(rng, 10, 1.0) * rng.uniform(0.0, 3.0, (10, 1))
    t = rng.uniform(-5.0, 5.0, (10, 3))
    R = Rotation.from_rotvec(w).as_matrix()
    T = hom(R, t)
    for Ri, Ti in zip(R, T, strict=True):
        assert max_err(pk.trlog(Ri), scipy.linalg.logm(Ri)) <= 1e-14  # measured 5.8e-15
        assert max_err(pk.trlog(Ti), scipy.linalg.logm(Ti)) <= 3e-14  # measured 1.8e-14


@pytest.mark.parametrize("angle", [*SMALL, *MIDDLE, *NEAR_PI])
def test_trlog_matches_scipy_as_rotvec(rng, angle):
    R = Rotation.from_rotvec(rotvecs(rng, 50, angle))
    np.testing.assert_allclose(
        pk.trlog(R.as_matrix(), twist=True), R.as_rotvec(), atol=1.5e-15, rtol=0
    )  # measured 8.9e-16


def test_trlog_matches_scipy_at_pi_up_to_sign(rng):
    n = np.concatenate((axes(rng, 50), np.eye(3), [[1.0, 1.0, 0.0], [1.0, 1.0, 1.0]]))
    R = np.array([half_turn(v) for v in n])
    w = pk.trlog(R, twist=True)
    ref = Rotation.from_matrix(R).as_rotvec()
    err = np.minimum(np.abs(w - ref).max(-1), np.abs(w + ref).max(-1))
    assert err.max() <= 1e-15
    np.testing.assert_allclose(np.linalg.norm(w, axis=-1), PI, atol=3 * EPS, rtol=0)  # 2 ulp


def test_trlog_known_values():
    np.testing.assert_allclose(pk.trlog(pk.rotx(0.3), twist=True), [0.3, 0, 0], atol=EPS)
    np.testing.assert_array_equal(pk.trlog(np.eye(3), twist=True), np.zeros(3))
    np.testing.assert_array_equal(pk.trlog(np.eye(3)), np.zeros((3, 3)))
    np.testing.assert_array_equal(pk.trlog(np.eye(4), twist=True), np.zeros(6))
    np.testing.assert_array_equal(pk.trlog(pk.transl(1, 2, 3), twist=True), [1, 2, 3, 0, 0, 0])
    xi = pk.trlog(pk.transl(0, 0, 2) @ pk.trotz(PI), twist=True)
    np.testing.assert_allclose(np.abs(xi), [0, 0, 2, 0, 0, PI], atol=2 * EPS, rtol=0)


# -- log(exp(x)) == x and exp(log(X)) == X ----------------------------------------------


@pytest.mark.parametrize("angle", [*SMALL, *MIDDLE, *NEAR_PI])
def test_log_of_exp_is_identity(rng, angle):
    w = rotvecs(rng, 100, angle)
    err = np.abs(pk.trlog(pk.trexp(w), twist=True) - w).max(-1)
    assert (err <= RTOL_LOGEXP_W * angle).all()
    xi = twists(rng, 100, angle)
    err = np.abs(pk.trlog(pk.trexp(xi), twist=True) - xi).max(-1)
    assert (err <= RTOL_LOGEXP_XI * np.linalg.norm(xi, axis=-1)).all()


def test_log_of_exp_random(rng):
    w = rotvecs(rng, 5000, 1.0) * rng.uniform(0.0, PI, (5000, 1))
    err = np.abs(pk.trlog(pk.trexp(w), twist=True) - w).max(-1)
    assert (err <= RTOL_LOGEXP_W * np.linalg.norm(w, axis=-1)).all()


def test_log_of_exp_at_pi_up_to_sign(rng):
    """At |ω| = π the log is ±ω; both have the same exponential."""
    n = np.concatenate((axes(rng, 100), np.eye(3), -np.eye(3), [[1.0, -1.0, 0.0]] / np.sqrt(2)))
    w = PI * n
    L = pk.trlog(pk.trexp(w), twist=True)
    np.testing.assert_allclose(np.linalg.norm(L, axis=-1), PI, atol=1.2e-15, rtol=0)  # 2 ulp
    err = np.minimum(np.abs(L - w).max(-1), np.abs(L + w).max(-1))
    assert err.max() <= 1e-15  # measured 4.4e-16
    assert max_err(pk.trexp(L), pk.trexp(w)) <= ATOL_EXPLOG_R
    xi = np.concatenate((rng.uniform(-5.0, 5.0, w.shape), w), axis=-1)
    Lx = pk.trlog(pk.trexp(xi), twist=True)
    assert max_err(pk.trexp(Lx), pk.trexp(xi)) <= ATOL_EXPLOG_T


@pytest.mark.parametrize("angle", [PI + 1e-9, 4.0, 5.0, 2 * PI - 1e-6])
def test_log_wraps_angles_beyond_pi(rng, angle):
    """A turn by θ ∈ (π, 2π) about n is a turn by 2π - θ about -n: ``log = (θ - 2π) n``."""
    n = axes(rng, 50)
    L = pk.trlog(pk.trexp(angle * n), twist=True)
    np.testing.assert_allclose(L, (angle - 2 * PI) * n, atol=3e-15, rtol=0)  # meas. 1.8e-15


@pytest.mark.parametrize("angle", ALL_ANGLES)
def test_exp_of_log_is_identity(rng, angle):
    R = np.array([rodrigues(angle, n) for n in np.concatenate((axes(rng, 50), np.eye(3)))])
    assert max_err(pk.trexp(pk.trlog(R, twist=True)), R) <= ATOL_EXPLOG_R
    assert max_err(pk.trexp(pk.trlog(R)), R) <= ATOL_EXPLOG_R
    T = hom(R, rng.uniform(-5.0, 5.0, (len(R), 3)))
    assert max_err(pk.trexp(pk.trlog(T, twist=True)), T) <= ATOL_EXPLOG_T
    assert max_err(pk.trexp(pk.trlog(T)), T) <= ATOL_EXPLOG_T


def test_exp_of_log_half_turns(rng):
    n = np.concatenate(
        (axes(rng, 200), np.eye(3), [[1.0, 1.0, 0.0], [1.0, 1.0, 1.0], [0.0, 1.0, -1.0]])
    )
    R = np.array([half_turn(v) for v in n])
    assert max_err(pk.trexp(pk.trlog(R, twist=True)), R) <= ATOL_EXPLOG_R
    T = hom(R, rng.uniform(-5.0, 5.0, (len(R), 3)))
    assert max_err(pk.trexp(pk.trlog(T, twist=True)), T) <= ATOL_EXPLOG_T


def test_exp_of_log_random(rng):
    R = pk.rand_r(rng, 5000)
    assert max_err(pk.trexp(pk.trlog(R, twist=True)), R) <= ATOL_EXPLOG_R
    T = pk.rand_tr(rng, 5000, trange=(-5.0, 5.0))
    assert max_err(pk.trexp(pk.trlog(T, twist=True)), T) <= ATOL_EXPLOG_T


@given(any_rotations())
def test_exp_of_log_adversarial_rotations(R):
    assert max_err(pk.trexp(pk.trlog(R)), R) <= ATOL_EXPLOG_R


@given(transforms())
def test_exp_of_log_transforms(T):
    # translations up to 10 here: the error scales with |t|
    assert max_err(pk.trexp(pk.trlog(T, twist=True)), T) <= 2 * ATOL_EXPLOG_T


@given(unit_vectors(), st.floats(min_value=0.0, max_value=PI - 1e-9))
def test_log_of_exp_property(n, angle):
    w = angle * n
    assert max_err(pk.trlog(pk.trexp(w), twist=True), w) <= RTOL_LOGEXP_W * max(angle, 1e-300)


@pytest.mark.parametrize("angle", [1e-15, 1e-12, 1e-9, 1e-6])
def test_log_relative_accuracy_near_identity(rng, angle):
    """The log of a tiny rotation keeps full relative precision (no 1 - cos θ cancellation)."""
    n = np.concatenate((axes(rng, 50), np.eye(3)))
    R = np.array([rodrigues(angle, v) for v in n])
    w = pk.trlog(R, twist=True)
    rel = np.abs(np.linalg.norm(w, axis=-1) - angle) / angle
    assert rel.max() <= 1e-15  # measured 4.2e-16
    assert (np.abs(w - angle * n).max(-1) <= 1e-15 * angle).all()
    for Ri, v in zip(R, n, strict=True):  # the single-pose path
        assert abs(np.linalg.norm(pk.trlog(Ri, twist=True)) - angle) <= 1e-15 * angle
        assert max_err(pk.trlog(Ri, twist=True), angle * v) <= 1e-15 * angle


def test_log_exact_where_acos_fails(rng):
    """At π - 1e-7 the acos-of-trace formula is off by ~1e-3 rad; trlog is exact."""
    for angle in (PI - 1e-7, PI - 1e-10, PI - 1e-13):
        for n in axes(rng, 20):
            R = rodrigues(angle, n)
            w = pk.trlog(R, twist=True)
            assert abs(np.linalg.norm(w) - angle) <= 2 * EPS
            assert max_err(w, angle * n) <= 1.5e-15  # measured 8.9e-16


# -- matrix and vector forms ------------------------------------------------------------


def test_matrix_and_vector_forms_agree(rng):
    w = mixed_rotvecs(rng)
    R = pk.trexp(w)
    np.testing.assert_array_equal(pk.trlog(R), pk.skew(pk.trlog(R, twist=True)))
    for Ri in R:
        np.testing.assert_array_equal(pk.trlog(Ri), pk.skew(pk.trlog(Ri, twist=True)))
    assert max_err(pk.trexp(pk.skew(w)), R) <= EPS / 2  # measured 0
    xi = mixed_twists(rng)
    T = pk.trexp(xi)
    np.testing.assert_array_equal(pk.trlog(T), pk.skewa(pk.trlog(T, twist=True)))
    for Ti in T:
        np.testing.assert_array_equal(pk.trlog(Ti), pk.skewa(pk.trlog(Ti, twist=True)))
    assert max_err(pk.trexp(pk.skewa(xi)), T) <= EPS  # measured 0
    for wi, xii in zip(w, xi, strict=True):
        assert max_err(pk.trexp(pk.skew(wi)), pk.trexp(wi)) <= EPS / 2
        assert max_err(pk.trexp(pk.skewa(xii)), pk.trexp(xii)) <= EPS


def test_shapes_and_dtypes(rng):
    assert pk.trexp([0.1, 0.2, 0.3]).shape == (3, 3)
    assert pk.trexp((1, 2, 3, 0.1, 0.2, 0.3)).shape == (4, 4)
    assert pk.trexp(np.zeros((2, 5, 3))).shape == (2, 5, 3, 3)
    assert pk.trexp(np.zeros((2, 5, 6))).shape == (2, 5, 4, 4)
    assert pk.trexp(np.zeros((0, 3))).shape == (0, 3, 3)
    assert pk.trexp(pk.skew(np.zeros((2, 3)))).shape == (2, 3, 3)
    assert pk.trlog(np.zeros((0, 3, 3))).shape == (0, 3, 3)
    assert pk.trlog(np.eye(4)[None].repeat(2, 0), twist=True).shape == (2, 6)
    # a batch of three rotation vectors as (3, 1, 3), not the ambiguous (3, 3)
    w = rotvecs(rng, 3, 1.0)
    R = pk.trexp(w[:, None, :])
    assert R.shape == (3, 1, 3, 3)
    for k in range(3):
        assert max_err(R[k, 0], pk.trexp(w[k])) <= EPS / 2
    w = rotvecs(rng, 5, 1.0)
    w32 = w.astype(np.float32)
    assert pk.trexp(w32).dtype == np.float32
    np.testing.assert_allclose(pk.trexp(w32), pk.trexp(w), atol=1e-6, rtol=0)
    assert pk.trlog(pk.trexp(w).astype(np.float32), twist=True).dtype == np.float32
    assert pk.trexp([1, 2, 3]).dtype == np.float64


# -- documented errors ------------------------------------------------------------------


def test_trexp_rejects_non_skew_matrices(rng):
    with pytest.raises(ValueError, match=r"x: expected skew-symmetric matrices"):
        pk.trexp(rotvecs(rng, 3, 1.0))  # three rotation vectors stacked as (3, 3)
    S = pk.skew(rotvecs(rng, 4, 1.0))
    S[2, 0, 1] += 1e-6
    with pytest.raises(ValueError, match=r"skew-symmetric.*batch index \(2,\)"):
        pk.trexp(S)
    with pytest.raises(ValueError, match=r"x: expected skew-symmetric"):
        pk.trexp(np.eye(4))
    X = pk.skewa([1.0, 2.0, 3.0, 0.1, 0.2, 0.3])
    X[3, 0] = 1.0
    with pytest.raises(ValueError, match=r"x: expected an se\(3\) matrix with bottom row"):
        pk.trexp(X)
    # skew-symmetric to rounding is accepted
    S = pk.skew([0.1, 0.2, 0.3])
    S[0, 1] += 1e-13
    np.testing.assert_allclose(pk.trexp(S), pk.trexp([0.1, 0.2, 0.3]), atol=1e-13, rtol=0)


@pytest.mark.parametrize("shape", [(), (1,), (2,), (4,), (5,), (7,), (2, 2), (3, 4), (5, 5)])
def test_trexp_rejects_wrong_shapes(shape):
    with pytest.raises(ValueError, match=r"x: expected shape \(\.\.\., 3\), \(\.\.\., 6\)"):
        pk.trexp(np.zeros(shape))


def test_trexp_rejects_bad_values():
    with pytest.raises(ValueError, match=r"x: expected finite numbers"):
        pk.trexp([0.0, math.nan, 0.0])
    with pytest.raises(ValueError, match=r"x: expected finite numbers"):
        pk.trexp(np.full((2, 3), math.inf))
    with pytest.raises(TypeError, match=r"x: expected real numbers"):
        pk.trexp(["a", "b", "c"])


@pytest.mark.parametrize("shape", [(3,), (2, 2), (3, 4), (4, 3), (6,)])
def test_trlog_rejects_wrong_shapes(shape):
    with pytest.raises(ValueError, match=r"expected shape \(\.\.\., 3, 3\) or \(\.\.\., 4, 4\)"):
        pk.trlog(np.zeros(shape))


def test_trlog_rejects_bad_values():
    with pytest.raises(ValueError, match=r"expected finite numbers"):
        pk.trlog(np.full((3, 3), math.nan))
    with pytest.raises(TypeError, match=r"expected real numbers"):
        pk.trlog("abc")


@pytest.mark.parametrize("f", [pk.trjacl, pk.trjacr])
@pytest.mark.parametrize("shape", [(), (2,), (4,), (5,)])
def test_jacobians_reject_wrong_shapes(f, shape):
    with pytest.raises(ValueError, match=r"x: expected shape \(\.\.\., 3\) or \(\.\.\., 6\)"):
        f(np.zeros(shape))


@pytest.mark.parametrize("shape", [(4,), (4, 3), (2, 2), (5, 5)])
def test_adjoint_rejects_wrong_shapes(shape):
    with pytest.raises(ValueError, match=r"T: expected shape \(\.\.\., 4, 4\) or \(\.\.\., 3, 3\)"):
        pk.tr2adjoint(np.zeros(shape))


# -- adjoint ----------------------------------------------------------------------------


def test_adjoint_conjugates_twists(rng):
    T = pk.rand_tr(rng, 200, trange=(-5.0, 5.0))
    x = rng.normal(size=(200, 6))
    Ad = pk.tr2adjoint(T)
    assert Ad.shape == (200, 6, 6)
    lhs = T @ pk.skewa(x) @ np.array([hinv(Ti) for Ti in T])
    assert max_err(lhs, pk.skewa(np.einsum("...ij,...j->...i", Ad, x))) <= 1.2e-14  # 7.1e-15
    # the same identity through the group: exp(Ad(T) x) = T exp(x) T⁻¹
    for Ti, xi in zip(T[:20], x[:20], strict=True):
        lhs, rhs = pk.trexp(pk.tr2adjoint(Ti) @ xi), Ti @ pk.trexp(xi) @ hinv(Ti)
        assert max_err(lhs, rhs) <= 1e-14  # measured 5.3e-15


def test_adjoint_is_a_homomorphism(rng):
    T1 = pk.rand_tr(rng, 200, trange=(-5.0, 5.0))
    T2 = pk.rand_tr(rng, 200, trange=(-5.0, 5.0))
    lhs = pk.tr2adjoint(T1 @ T2)
    assert max_err(lhs, pk.tr2adjoint(T1) @ pk.tr2adjoint(T2)) <= 6e-15  # measured 3.6e-15
    Tinv = np.array([hinv(T) for T in T1])
    assert max_err(pk.tr2adjoint(Tinv) @ pk.tr2adjoint(T1), np.eye(6)) <= 7e-15  # m. 4.1e-15


def test_adjoint_closed_form_and_so3(rng):
    np.testing.assert_array_equal(pk.tr2adjoint(np.eye(4)), np.eye(6))
    R, t = pk.rand_r(rng), np.array([1.0, -2.0, 3.0])
    Ad = pk.tr2adjoint(hom(R, t))
    np.testing.assert_array_equal(Ad[:3, :3], R)
    np.testing.assert_array_equal(Ad[3:, 3:], R)
    np.testing.assert_array_equal(Ad[3:, :3], np.zeros((3, 3)))
    np.testing.assert_allclose(Ad[:3, 3:], np.cross(t, R.T).T, atol=1e-15, rtol=0)
    Rs = pk.rand_r(rng, (4, 2))
    A3 = pk.tr2adjoint(Rs)
    np.testing.assert_array_equal(A3, Rs)
    assert not np.shares_memory(A3, Rs)
    w = rng.normal(size=(4, 2, 3))  # R [ω]x Rᵀ = [R ω]x
    lhs = Rs @ pk.skew(w) @ np.swapaxes(Rs, -1, -2)
    assert max_err(lhs, pk.skew(np.einsum("...ij,...j->...i", A3, w))) <= 1e-15


# -- Jacobians --------------------------------------------------------------------------

JAC = {"left": pk.trjacl, "right": pk.trjacr}


@pytest.mark.parametrize("side", ["left", "right"])
@pytest.mark.parametrize("angle", ALL_ANGLES)
def test_jacobians_against_central_differences(rng, side, angle):
    f = JAC[side]
    for w in rotvecs(rng, 3, angle):
        assert max_err(f(w), numeric_jacobian(w, side, False)) <= ATOL_JAC_FD
    for x in twists(rng, 3, angle, vmax=2.0):
        assert max_err(f(x), numeric_jacobian(x, side, False)) <= ATOL_JAC_FD


@pytest.mark.parametrize("side", ["left", "right"])
@pytest.mark.parametrize("angle", [0.0, *SMALL, *MIDDLE, PI - 1e-3])
def test_inverse_jacobians_against_central_differences(rng, side, angle):
    """The inverses by their own definitions (needs |ω| < π so the log does not wrap)."""
    f = JAC[side]
    for w in rotvecs(rng, 3, angle):
        assert max_err(f(w, inv=True), numeric_jacobian(w, side, True)) <= ATOL_JAC_FD
    for x in twists(rng, 3, angle, vmax=2.0):
        assert max_err(f(x, inv=True), numeric_jacobian(x, side, True)) <= ATOL_JAC_FD


@pytest.mark.parametrize("angle", ALL_ANGLES)
def test_jacobians_against_exact_series(rng, angle):
    for w in rotvecs(rng, 2, angle):
        Jl, Jr = series(ad(w), 1), series(-ad(w), 1)
        assert max_err(pk.trjacl(w), Jl) <= ATOL_JAC3_SERIES
        assert max_err(pk.trjacr(w), Jr) <= ATOL_JAC3_SERIES
        assert max_err(Jl @ pk.trjacl(w, inv=True), np.eye(3)) <= 2 * ATOL_JAC3_SERIES
        assert max_err(Jr @ pk.trjacr(w, inv=True), np.eye(3)) <= 2 * ATOL_JAC3_SERIES
    atol = ATOL_JAC6_SERIES
    for x in twists(rng, 2, angle, vmax=2.0):
        bound = atol * (1.0 + np.linalg.norm(x[:3]))
        Jl, Jr = series(ad(x), 1), series(-ad(x), 1)
        assert max_err(pk.trjacl(x), Jl) <= bound
        assert max_err(pk.trjacr(x), Jr) <= bound
        assert max_err(Jl @ pk.trjacl(x, inv=True), np.eye(6)) <= bound
        assert max_err(Jr @ pk.trjacr(x, inv=True), np.eye(6)) <= bound


def test_jacobian_identities(rng):
    for x in (mixed_rotvecs(rng), mixed_twists(rng)):
        n = x.shape[-1]
        Jl, Jr = pk.trjacl(x), pk.trjacr(x)
        assert Jl.shape == Jr.shape == (len(x), n, n)
        assert max_err(Jl @ pk.trjacl(x, inv=True), np.eye(n)) <= ATOL_JAC_INV
        assert max_err(Jr @ pk.trjacr(x, inv=True), np.eye(n)) <= ATOL_JAC_INV
        assert max_err(pk.trjacl(x, inv=True) @ Jl, np.eye(n)) <= ATOL_JAC_INV
        np.testing.assert_array_equal(Jr, pk.trjacl(-x))
        np.testing.assert_array_equal(pk.trjacr(x, inv=True), pk.trjacl(-x, inv=True))
        # J_l(x) = Ad(exp(x)) J_r(x)
        assert max_err(Jl, pk.tr2adjoint(pk.trexp(x)) @ Jr) <= 4e-15  # measured 2.5e-15


def test_jacobians_at_zero_are_identity():
    np.testing.assert_array_equal(pk.trjacl(np.zeros(3)), np.eye(3))
    np.testing.assert_array_equal(pk.trjacr(np.zeros(6), inv=True), np.eye(6))
    # pure translation: J_l = [[I, [v]x / 2], [0, I]]
    v = np.array([1.0, -2.0, 0.5])
    J = pk.trjacl(np.concatenate((v, np.zeros(3))))
    np.testing.assert_array_equal(J[:3, 3:], 0.5 * pk.skew(v))
    np.testing.assert_array_equal(J[:3, :3], np.eye(3))


# -- batch == loop of singles -----------------------------------------------------------


def test_batch_equals_loop_trexp_trlog(rng):
    w = mixed_rotvecs(rng)
    xi = mixed_twists(rng)
    R, T = pk.trexp(w), pk.trexp(xi)
    Lw, Lx = pk.trlog(R, twist=True), pk.trlog(T, twist=True)
    for k in range(len(w)):
        assert max_err(R[k], pk.trexp(w[k])) <= EPS / 2  # measured 0
        assert max_err(T[k], pk.trexp(xi[k])) <= EPS
        # libm's atan2 and NumPy's differ by an ulp: relative to the size of the result
        assert max_err(Lw[k], pk.trlog(R[k], twist=True)) <= 2 * EPS * max(1, abs(Lw[k]).max())
        assert max_err(Lx[k], pk.trlog(T[k], twist=True)) <= 2 * EPS * max(1, abs(Lx[k]).max())
    # multi-dimensional batches are the flat batch reshaped
    np.testing.assert_array_equal(pk.trexp(w.reshape(3, -1, 3)), R.reshape(3, -1, 3, 3))
    np.testing.assert_array_equal(pk.trexp(xi.reshape(-1, 3, 6)), T.reshape(-1, 3, 4, 4))
    np.testing.assert_array_equal(
        pk.trlog(R.reshape(3, -1, 3, 3)), pk.trlog(R).reshape(3, -1, 3, 3)
    )
    np.testing.assert_array_equal(
        pk.trlog(T.reshape(-1, 3, 4, 4), twist=True), Lx.reshape(-1, 3, 6)
    )


@pytest.mark.parametrize("inv", [False, True])
@pytest.mark.parametrize("side", ["left", "right"])
def test_batch_equals_loop_jacobians(rng, side, inv):
    f = JAC[side]
    for x in (mixed_rotvecs(rng), mixed_twists(rng)):
        J = f(x, inv=inv)
        for k in range(len(x)):
            np.testing.assert_array_equal(J[k], f(x[k], inv=inv))
        np.testing.assert_array_equal(
            f(x.reshape(3, -1, x.shape[-1]), inv=inv), J.reshape(3, -1, *J.shape[1:])
        )


def test_batch_equals_loop_adjoint(rng):
    T = pk.rand_tr(rng, (3, 4))
    Ad = pk.tr2adjoint(T)
    assert Ad.shape == (3, 4, 6, 6)
    for idx in np.ndindex(3, 4):
        np.testing.assert_array_equal(Ad[idx], pk.tr2adjoint(T[idx]))


def test_screw_twists_and_their_parameters():
    S = pk.screw2tw([0, 0, 2], [1, 0, 0], pitch=0.5)
    np.testing.assert_allclose(S, [0, -1, 0.5, 0, 0, 1], atol=1e-16, rtol=0)
    theta, pitch, pole = pk.tw2screw(S)
    assert (theta, pitch) == (1.0, 0.5)
    np.testing.assert_allclose(pole, [1, 0, 0], atol=1e-16, rtol=0)
    # exp of the revolute twist turns (2, 0, 0) about the axis through (1, 0, 0)
    T = pk.trexp(np.pi / 2 * pk.screw2tw([0, 0, 1], [1, 0, 0]))
    np.testing.assert_allclose(pk.homtrans(T, [2, 0, 0]), [1, 1, 0], atol=1e-15, rtol=0)
    P = pk.screw2tw([0, 3, 0], pitch=np.inf)
    np.testing.assert_array_equal(P, [0, 1, 0, 0, 0, 0])
    assert pk.tw2screw(3.0 * P)[:2] == (3.0, np.inf)
    np.testing.assert_array_equal(pk.tw2screw(P)[2], [0, 0, 0])


def test_screw_twists_broadcast_and_round_trip(rng):
    a, q, h = rng.normal(size=(4, 1, 3)), rng.normal(size=(5, 3)), rng.uniform(-2, 2, (5,))
    S = pk.screw2tw(a, q, h)
    assert S.shape == (4, 5, 6)
    theta, pitch, pole = pk.tw2screw(2.5 * S)
    np.testing.assert_allclose(theta, 2.5, atol=4e-15, rtol=0)
    np.testing.assert_allclose(pitch, np.broadcast_to(h, (4, 5)), atol=2e-15, rtol=0)
    n = a / np.linalg.norm(a, axis=-1, keepdims=True)
    foot = q - np.sum(q * n, axis=-1, keepdims=True) * n
    np.testing.assert_allclose(pole, foot, atol=1e-14, rtol=0)


@pytest.mark.parametrize(
    ("args", "match"),
    [
        (([0, 0, 0], [1, 0, 0]), "a: expected a non-zero direction"),
        (([0, 0, 1], [1, 0, 0], np.nan), "pitch: expected a number or \\+inf"),
        (([0, 0, 1], [1, 0, 0], -np.inf), "pitch: expected a number or \\+inf"),
        (([[0, 0, 1]] * 2, [[1, 0, 0]] * 3), "a and q: batch shapes"),
    ],
)
def test_screw2tw_errors(args, match):
    with pytest.raises(ValueError, match=match):
        pk.screw2tw(*args)
