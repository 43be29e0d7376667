"""Hypothesis properties over random and adversarial rotations and transforms."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

import posekit as pk
from strategies import (
    EPS,
    SEQUENCES,
    angles,
    any_rotations,
    euler_matrix,
    is_proper,
    max_err,
    orthonormality,
    roundtrip_bound,
    rpy_xyz,
    rpy_zyx,
    transforms,
    translations,
    unit_vectors,
)

MATRIX_ATOL = 4 * EPS


def _angle_err(a, b) -> float:
    d = np.remainder(np.asarray(a) - np.asarray(b) + np.pi, 2 * np.pi) - np.pi
    return float(np.max(np.abs(d)))


def _in_ranges(out, proper: bool) -> bool:
    outer = all(-np.pi < out[k] <= np.pi for k in (0, 2))
    if proper:
        return outer and 0.0 <= out[1] <= np.pi
    return outer and -np.pi / 2 <= out[1] <= np.pi / 2


# -- R -> angles -> R ---------------------------------------------------------------------


@given(any_rotations())
def test_eul_round_trip(R):
    out = pk.tr2eul(R)
    assert _in_ranges(out, True)
    assert max_err(pk.eul2r(out), R) <= roundtrip_bound(R, "ZYZ")
    flipped = pk.tr2eul(R, flip=True)
    assert -np.pi <= flipped[1] <= 0.0
    assert max_err(pk.eul2r(flipped), R) <= roundtrip_bound(R, "ZYZ")


@given(any_rotations(), st.sampled_from(["xyz", "zyx"]))
def test_rpy_round_trip(R, order):
    out = pk.tr2rpy(R, order=order)
    assert _in_ranges(out, False)
    seq = "XYZ" if order == "xyz" else "ZYX"
    assert max_err(pk.rpy2r(out, order=order), R) <= roundtrip_bound(R, seq)


@given(any_rotations(), st.sampled_from(SEQUENCES))
def test_euler_round_trip(R, seq):
    out = pk.tr2euler(R, seq)
    assert _in_ranges(out, is_proper(seq))
    assert max_err(pk.euler2r(seq, out), R) <= roundtrip_bound(R, seq)


@given(any_rotations(), st.sampled_from(SEQUENCES))
def test_euler_round_trip_batched_equals_single(R, seq):
    stack = np.stack([R, R.T])
    out = pk.tr2euler(stack, seq)
    np.testing.assert_allclose(out[0], pk.tr2euler(R, seq), atol=1e-15, rtol=0)
    np.testing.assert_allclose(out[1], pk.tr2euler(R.T, seq), atol=1e-15, rtol=0)


# -- angles -> R -> angles -> R -----------------------------------------------------------


@given(angles(), angles(), angles(), st.sampled_from(SEQUENCES))
def test_euler_angles_round_trip(a, b, c, seq):
    R = pk.euler2r(seq, a, b, c)
    assert max_err(R, euler_matrix(seq, a, b, c)) <= MATRIX_ATOL
    out = pk.tr2euler(R, seq)
    assert max_err(pk.euler2r(seq, out), R) <= roundtrip_bound(R, seq)
    # Angles already in posekit's ranges come back, to the conditioning 1 / s of the
    # vanishing sine s of the middle angle.
    s = abs(np.sin(b)) if is_proper(seq) else abs(np.cos(b))
    if _in_ranges((a, b, c), is_proper(seq)) and s > 1e-6:
        assert _angle_err(out, (a, b, c)) <= 8 * EPS / s


@given(angles(), angles(), angles(), st.sampled_from(["xyz", "zyx"]))
def test_rpy_angles_round_trip(r, p, y, order):
    ref = rpy_xyz if order == "xyz" else rpy_zyx
    R = pk.rpy2r(r, p, y, order=order)
    assert max_err(R, ref(r, p, y)) <= MATRIX_ATOL
    out = pk.tr2rpy(R, order=order)
    seq = "XYZ" if order == "xyz" else "ZYX"
    assert max_err(pk.rpy2r(out, order=order), R) <= roundtrip_bound(R, seq)


@given(angles(), angles(), angles())
def test_eul_angles_round_trip(phi, theta, psi):
    R = pk.eul2r(phi, theta, psi)
    out = pk.tr2eul(R)
    assert max_err(pk.eul2r(out), R) <= roundtrip_bound(R, "ZYZ")
    assert max_err(pk.eul2r(pk.tr2eul(R, flip=True)), R) <= roundtrip_bound(R, "ZYZ")


# -- groups -------------------------------------------------------------------------------


@given(angles(), angles(), st.sampled_from([pk.rotx, pk.roty, pk.rotz]))
def test_elementary_composition(a, b, f):
    # cos and sin of fl(a + b) (rounded by <= 4.4e-16 for |a + b| < 2π) against the sum
    # formulas of two products: <= 1e-15.
    assert max_err(f(a) @ f(b), f(a + b)) <= 1e-15


@given(transforms())
def test_trinv_involution(T):
    # trinv(trinv(T)) = [R, R Rᵀ t]: off from t by |RRᵀ - I| |t| and two roundings of
    # 3-term dot products.
    t = T[:3, 3]
    bound = (orthonormality(T[:3, :3]) + 8 * EPS) * (1.0 + np.abs(t).sum())
    assert max_err(pk.trinv(pk.trinv(T)), T) <= bound
    np.testing.assert_array_equal(pk.trinv(pk.trinv(T))[:3, :3], T[:3, :3])


@given(transforms(), transforms(), translations())
def test_homtrans_composition(T1, T2, p):
    # Both sides compute R1 R2 p + R1 t2 + t1, associated differently: a few roundings of
    # 3-term sums, each of the size of the largest vector involved.
    scale = 1.0 + np.abs(T1[:3, 3]).max() + np.abs(T2[:3, 3]).max() + np.abs(p).max()
    lhs = pk.homtrans(T1 @ T2, p)
    rhs = pk.homtrans(T1, pk.homtrans(T2, p))
    assert max_err(lhs, rhs) <= 8 * EPS * scale


@given(unit_vectors(), translations())
def test_skew_properties(v, w):
    S = pk.skew(v)
    np.testing.assert_array_equal(pk.vex(S), v)
    np.testing.assert_array_equal(S, -S.T)
    assert max_err(S @ w, np.cross(v, w)) <= 4 * EPS * np.abs(w).max()
