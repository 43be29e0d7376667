"""Tests of posekit.core.transforms: homogeneous transforms of SE(3)."""

import numpy as np
import pytest

import posekit as pk
from strategies import EPS, PI, Rx, Ry, Rz, hom, max_err, rpy_zyx

# Rotations built as products of hand-written elementary rotations are orthonormal to
# ~2 ulp; with |t| <= 1 every entry of the products below is a short sum of such terms.
ATOL = 1e-15


def _rotations(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.array([rpy_zyx(*a) for a in rng.uniform(-PI, PI, size=(n, 3))])


def _transforms(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    T = np.zeros((n, 4, 4))
    T[:, :3, :3] = _rotations(n, seed + 1000)
    T[:, :3, 3] = rng.uniform(-1.0, 1.0, size=(n, 3))
    T[:, 3, 3] = 1.0
    return T


# -- trotx, troty, trotz ----------------------------------------------------------------


@pytest.mark.parametrize(
    ("f", "ref"), [(pk.trotx, Rx), (pk.troty, Ry), (pk.trotz, Rz)], ids=["x", "y", "z"]
)
@pytest.mark.parametrize("theta", [0.0, 0.3, -2.0, PI / 2, PI])
def test_trot_closed_form(f, ref, theta):
    T = f(theta)
    assert T.shape == (4, 4)
    np.testing.assert_allclose(T, hom(ref(theta)), atol=EPS, rtol=0)
    np.testing.assert_array_equal(T[3], [0.0, 0.0, 0.0, 1.0])
    np.testing.assert_array_equal(T[:3, 3], [0.0, 0.0, 0.0])


@pytest.mark.parametrize(
    ("f", "g"), [(pk.trotx, pk.rotx), (pk.troty, pk.roty), (pk.trotz, pk.rotz)]
)
def test_trot_batched_and_degrees(f, g):
    thetas = np.random.default_rng(31).uniform(-PI, PI, size=(2, 3))
    T = f(thetas)
    assert T.shape == (2, 3, 4, 4)
    np.testing.assert_array_equal(T[..., :3, :3], g(thetas))
    np.testing.assert_array_equal(T[..., 3, :], np.broadcast_to([0.0, 0.0, 0.0, 1.0], (2, 3, 4)))
    np.testing.assert_array_equal(T[..., :3, 3], np.zeros((2, 3, 3)))
    for idx in np.ndindex(2, 3):
        np.testing.assert_allclose(T[idx], f(float(thetas[idx])), atol=1e-15, rtol=0)
    np.testing.assert_allclose(f(90, unit="deg"), f(PI / 2), atol=EPS, rtol=0)


# -- transl -----------------------------------------------------------------------------


def test_transl_three_scalars():
    T = pk.transl(1.0, -2.0, 3.5)
    expected = np.eye(4)
    expected[:3, 3] = [1.0, -2.0, 3.5]
    np.testing.assert_array_equal(T, expected)
    np.testing.assert_array_equal(pk.transl(1, 2, 3)[:3, 3], [1.0, 2.0, 3.0])
    assert pk.transl(1, 2, 3).dtype == np.float64


def test_transl_vector_and_batch():
    np.testing.assert_array_equal(pk.transl([1.0, 2.0, 3.0]), pk.transl(1.0, 2.0, 3.0))
    t = np.random.default_rng(32).normal(size=(5, 3))
    T = pk.transl(t)
    assert T.shape == (5, 4, 4)
    for k in range(5):
        np.testing.assert_array_equal(T[k], hom(np.eye(3), t[k]))


def test_transl_three_arrays_broadcast():
    x = np.array([1.0, 2.0])
    T = pk.transl(x, 0.5, np.array([[3.0], [4.0], [5.0]]))
    assert T.shape == (3, 2, 4, 4)
    np.testing.assert_array_equal(T[2, 1], pk.transl(2.0, 0.5, 5.0))
    np.testing.assert_array_equal(T[..., :3, :3], np.broadcast_to(np.eye(3), (3, 2, 3, 3)))


def test_transl_of_transform_is_its_translation():
    T = _transforms(4, 33)
    np.testing.assert_array_equal(pk.transl(T), T[:, :3, 3])
    np.testing.assert_array_equal(pk.transl(T[0]), T[0, :3, 3])
    np.testing.assert_array_equal(pk.transl(pk.transl(0.1, 0.2, 0.3)), [0.1, 0.2, 0.3])
    t = pk.transl(T)
    t[0] = 99.0
    assert T[0, 0, 3] != 99.0  # a copy, not a view


# -- r2t, t2r, rt2tr, tr2rt --------------------------------------------------------------


def test_r2t_t2r_round_trip():
    R = _rotations(6, 34).reshape(2, 3, 3, 3)
    T = pk.r2t(R)
    assert T.shape == (2, 3, 4, 4)
    np.testing.assert_array_equal(T[..., :3, :3], R)
    np.testing.assert_array_equal(T[..., :3, 3], np.zeros((2, 3, 3)))
    np.testing.assert_array_equal(T[..., 3, :], np.broadcast_to([0.0, 0.0, 0.0, 1.0], (2, 3, 4)))
    np.testing.assert_array_equal(pk.t2r(T), R)
    np.testing.assert_array_equal(pk.r2t(R[0, 0]), hom(R[0, 0]))


def test_rt2tr_tr2rt_round_trip():
    T = _transforms(5, 35)
    R, t = pk.tr2rt(T)
    assert R.shape == (5, 3, 3)
    assert t.shape == (5, 3)
    np.testing.assert_array_equal(R, T[:, :3, :3])
    np.testing.assert_array_equal(t, T[:, :3, 3])
    np.testing.assert_array_equal(pk.rt2tr(R, t), T)
    R[0, 0, 0] = 99.0
    t[0, 0] = 99.0
    assert T[0, 0, 0] != 99.0
    assert T[0, 0, 3] != 99.0


@pytest.mark.parametrize(
    ("r_shape", "t_shape", "out_shape"),
    [
        ((5,), (), (5,)),
        ((), (5,), (5,)),
        ((5,), (5,), (5,)),
        ((2, 1), (3,), (2, 3)),
        ((1, 4), (2, 1), (2, 4)),
        ((), (), ()),
    ],
)
def test_rt2tr_broadcasting(r_shape, t_shape, out_shape):
    rng = np.random.default_rng(36)
    n_r = int(np.prod(r_shape))
    R = _rotations(n_r, 37).reshape(*r_shape, 3, 3)
    t = rng.normal(size=(*t_shape, 3))
    T = pk.rt2tr(R, t)
    assert T.shape == (*out_shape, 4, 4)
    Rb = np.broadcast_to(R, (*out_shape, 3, 3))
    tb = np.broadcast_to(t, (*out_shape, 3))
    for idx in np.ndindex(*out_shape):
        np.testing.assert_array_equal(T[idx], hom(Rb[idx], tb[idx]))


def test_t2r_is_copy():
    T = pk.transl(1.0, 2.0, 3.0)
    R = pk.t2r(T)
    R[0, 0] = 5.0
    assert T[0, 0] == 1.0


# -- trinv ------------------------------------------------------------------------------


def test_trinv_closed_form_single():
    T = pk.transl(1.0, 2.0, 3.0) @ pk.trotx(0.3) @ pk.troty(-1.2)
    Ti = pk.trinv(T)
    R, t = T[:3, :3], T[:3, 3]
    np.testing.assert_allclose(Ti[:3, :3], R.T, atol=0, rtol=0)
    np.testing.assert_allclose(Ti[:3, 3], -R.T @ t, atol=4 * EPS * 3, rtol=0)
    np.testing.assert_array_equal(Ti[3], [0.0, 0.0, 0.0, 1.0])


def test_trinv_against_inverse_and_identity():
    T = _transforms(300, 38)
    Ti = pk.trinv(T)
    assert Ti.shape == (300, 4, 4)
    assert max_err(Ti, np.linalg.inv(T)) <= ATOL
    assert max_err(T @ Ti, np.eye(4)) <= ATOL
    assert max_err(Ti @ T, np.eye(4)) <= ATOL
    for k in range(0, 300, 37):
        np.testing.assert_allclose(Ti[k], pk.trinv(T[k]), atol=1e-15, rtol=0)
        assert max_err(T[k] @ pk.trinv(T[k]), np.eye(4)) <= ATOL


def test_trinv_batch_shape_and_list_input():
    T = _transforms(6, 39).reshape(2, 3, 4, 4)
    Ti = pk.trinv(T)
    assert Ti.shape == (2, 3, 4, 4)
    for idx in np.ndindex(2, 3):
        np.testing.assert_allclose(Ti[idx], pk.trinv(T[idx]), atol=1e-15, rtol=0)
    np.testing.assert_array_equal(pk.trinv(T[0, 0].tolist()), pk.trinv(T[0, 0]))


def test_trinv_pure_translation_and_rotation():
    np.testing.assert_array_equal(pk.trinv(pk.transl(1.0, -2.0, 3.0)), pk.transl(-1.0, 2.0, -3.0))
    np.testing.assert_array_equal(pk.trinv(pk.trotz(0.4)), pk.r2t(pk.rotz(0.4).T))


# -- composition ------------------------------------------------------------------------


def test_product_formula():
    # ᴬTc = ᴬTʙ ᴮTc = [ᴬRʙ ᴮRc, ᴬtʙ + ᴬRʙ ᴮtc; 0 1]
    T_ab = _transforms(200, 40)
    T_bc = _transforms(200, 41)
    R_ab, t_ab = T_ab[:, :3, :3], T_ab[:, :3, 3]
    R_bc, t_bc = T_bc[:, :3, :3], T_bc[:, :3, 3]
    expected = pk.rt2tr(R_ab @ R_bc, t_ab + np.einsum("nij,nj->ni", R_ab, t_bc))
    assert max_err(T_ab @ T_bc, expected) <= ATOL


def test_frames_chain_example():
    # A point at x = 1 in C; C is B turned by 90 degrees about z; B is A shifted by (1, 0, 0).
    T_ab = pk.transl(1.0, 0.0, 0.0)
    T_bc = pk.trotz(90, unit="deg")
    np.testing.assert_allclose(
        pk.homtrans(T_ab @ T_bc, [1.0, 0.0, 0.0]), [1.0, 1.0, 0.0], atol=EPS, rtol=0
    )
    np.testing.assert_allclose(
        pk.homtrans(T_bc @ T_ab, [1.0, 0.0, 0.0]), [0.0, 2.0, 0.0], atol=2 * EPS, rtol=0
    )


# -- homtrans ---------------------------------------------------------------------------


def _reference_points(T: np.ndarray, p: np.ndarray) -> np.ndarray:
    """``T p̃`` with ``p̃ = [p; 1]`` for single T and p, by the 4x4 product."""
    return (T @ np.append(p, 1.0))[:3]


def test_homtrans_one_transform_many_points():
    T = _transforms(1, 42)[0]
    p = np.random.default_rng(43).uniform(-1.0, 1.0, size=(7, 3))
    out = pk.homtrans(T, p)
    assert out.shape == (7, 3)
    for k in range(7):
        np.testing.assert_allclose(out[k], _reference_points(T, p[k]), atol=ATOL, rtol=0)
    single = pk.homtrans(T, p[0])
    assert single.shape == (3,)
    np.testing.assert_allclose(single, out[0], atol=ATOL, rtol=0)


def test_homtrans_paired_transforms_and_points():
    T = _transforms(7, 44)
    p = np.random.default_rng(45).uniform(-1.0, 1.0, size=(7, 3))
    out = pk.homtrans(T, p)
    assert out.shape == (7, 3)
    for k in range(7):
        np.testing.assert_allclose(out[k], _reference_points(T[k], p[k]), atol=ATOL, rtol=0)


def test_homtrans_rotation_matrix():
    R = _rotations(1, 46)[0]
    p = np.random.default_rng(47).uniform(-1.0, 1.0, size=(5, 3))
    out = pk.homtrans(R, p)
    np.testing.assert_allclose(out, p @ R.T, atol=ATOL, rtol=0)
    np.testing.assert_allclose(pk.homtrans(R, p), pk.homtrans(pk.r2t(R), p), atol=ATOL, rtol=0)
    Rs = _rotations(5, 48)
    out = pk.homtrans(Rs, p)
    for k in range(5):
        np.testing.assert_allclose(out[k], Rs[k] @ p[k], atol=ATOL, rtol=0)


@pytest.mark.parametrize(
    ("t_shape", "p_shape", "out_shape"),
    [
        ((3, 1), (4,), (3, 4)),
        ((3,), (2, 1), (2, 3)),
        ((1,), (6,), (6,)),
        ((2, 1), (1, 5), (2, 5)),
        ((4,), (), (4,)),
    ],
)
def test_homtrans_broadcasting(t_shape, p_shape, out_shape):
    n = int(np.prod(t_shape))
    T = _transforms(n, 49).reshape(*t_shape, 4, 4)
    p = np.random.default_rng(50).uniform(-1.0, 1.0, size=(*p_shape, 3))
    out = pk.homtrans(T, p)
    assert out.shape == (*out_shape, 3)
    Tb = np.broadcast_to(T, (*out_shape, 4, 4))
    pb = np.broadcast_to(p, (*out_shape, 3))
    for idx in np.ndindex(*out_shape):
        np.testing.assert_allclose(out[idx], _reference_points(Tb[idx], pb[idx]), atol=ATOL, rtol=0)


def test_homtrans_points_are_rows():
    T = pk.transl(1.0, 2.0, 3.0) @ pk.trotz(PI / 2)
    np.testing.assert_allclose(
        pk.homtrans(T, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
        [[1.0, 3.0, 3.0], [0.0, 2.0, 3.0]],
        atol=2 * EPS,
        rtol=0,
    )


# -- ishom ------------------------------------------------------------------------------


def test_ishom_true_and_false():
    T = _transforms(1, 51)[0]
    assert pk.ishom(T) is True
    assert pk.ishom(pk.transl(1.0, 2.0, 3.0)) is True
    assert pk.ishom(2 * T) is False
    bottom = T.copy()
    bottom[3, 0] = 1e-3
    assert pk.ishom(bottom) is False
    scale = T.copy()
    scale[3, 3] = 2.0
    assert pk.ishom(scale) is False
    refl = T.copy()
    refl[:3, :3] = refl[:3, :3] @ np.diag([1.0, 1.0, -1.0])
    assert pk.ishom(refl) is False
    nan = T.copy()
    nan[0, 3] = np.nan
    assert pk.ishom(nan) is False
    inf = T.copy()
    inf[1, 3] = np.inf
    assert pk.ishom(inf) is False


def test_ishom_batched_and_atol():
    T = _transforms(4, 52)
    T[1, 3, 2] = 1e-5
    T[2, :3, :3] *= 1.0 + 1e-5
    T[3, 0, 3] = np.nan
    ok = pk.ishom(T)
    assert isinstance(ok, np.ndarray)
    np.testing.assert_array_equal(ok, [True, False, False, False])
    np.testing.assert_array_equal(pk.ishom(T, atol=1e-4), [True, True, True, False])
    np.testing.assert_array_equal(pk.ishom(T.reshape(2, 2, 4, 4)), [[True, False], [False, False]])
