"""Batch == loop of single calls for every function, and float32 in -> float32 out.

A stacked input of batch shape (2, 3) must give exactly the stack of the single results:
the single calls take posekit's scalar fast paths, the stacked call the array path, so this
also checks that the two implementations agree.
"""

import numpy as np
import pytest

import posekit as pk
from strategies import PI, quat_matrix

BATCH = (2, 3)


def _angles(rng, shape):
    return rng.uniform(-PI, PI, size=shape)


def _rotations(rng, shape):
    n = int(np.prod(shape))
    return np.array([quat_matrix(q) for q in rng.normal(size=(n, 4))]).reshape(*shape, 3, 3)


def _transforms(rng, shape):
    T = np.zeros((*shape, 4, 4))
    T[..., :3, :3] = _rotations(rng, shape)
    T[..., :3, 3] = rng.uniform(-2.0, 2.0, size=(*shape, 3))
    T[..., 3, 3] = 1.0
    return T


def _vectors(n):
    return lambda rng, shape: rng.normal(size=(*shape, n))


def _matrices(n):
    return lambda rng, shape: rng.normal(size=(*shape, n, n))


def _near_rotations(rng, shape):
    return _rotations(rng, shape) + 1e-3 * rng.normal(size=(*shape, 3, 3))


def _mixed_rotations(rng, shape):
    R = _rotations(rng, shape)
    R[0, 0] *= 1.5
    R[1, 2] = R[1, 2] @ np.diag([1.0, 1.0, -1.0])
    return R


def _point(dtype):
    return np.array([0.5, -1.0, 2.0], dtype=dtype)


#: name -> (function of one array argument, maker of inputs of a given batch shape)
CASES = {
    "rotx": (pk.rotx, _angles),
    "roty": (pk.roty, _angles),
    "rotz": (pk.rotz, _angles),
    "trotx": (pk.trotx, _angles),
    "troty": (pk.troty, _angles),
    "trotz": (pk.trotz, _angles),
    "rotx-deg": (lambda a: pk.rotx(a, unit="deg"), _angles),
    "skew": (pk.skew, _vectors(3)),
    "vex": (pk.vex, _matrices(3)),
    "skewa": (pk.skewa, _vectors(6)),
    "vexa": (pk.vexa, _matrices(4)),
    "trnorm": (pk.trnorm, _near_rotations),
    "trnorm-4x4": (pk.trnorm, _transforms),
    "eul2r": (pk.eul2r, _vectors(3)),
    "eul2tr": (pk.eul2tr, _vectors(3)),
    "eul2r-deg": (lambda a: pk.eul2r(a, unit="deg"), _vectors(3)),
    "tr2eul": (pk.tr2eul, _rotations),
    "tr2eul-flip": (lambda R: pk.tr2eul(R, flip=True), _rotations),
    "tr2eul-4x4": (pk.tr2eul, _transforms),
    "tr2eul-deg": (lambda R: pk.tr2eul(R, unit="deg"), _rotations),
    "rpy2r-xyz": (pk.rpy2r, _vectors(3)),
    "rpy2r-zyx": (lambda a: pk.rpy2r(a, order="zyx"), _vectors(3)),
    "rpy2tr": (pk.rpy2tr, _vectors(3)),
    "tr2rpy-xyz": (pk.tr2rpy, _rotations),
    "tr2rpy-zyx": (lambda R: pk.tr2rpy(R, order="zyx"), _rotations),
    "euler2r-ZYX": (lambda a: pk.euler2r("ZYX", a), _vectors(3)),
    "euler2r-xyz": (lambda a: pk.euler2r("xyz", a), _vectors(3)),
    "euler2r-ZXZ": (lambda a: pk.euler2r("ZXZ", a), _vectors(3)),
    "euler2tr-yzy": (lambda a: pk.euler2tr("yzy", a), _vectors(3)),
    "tr2euler-ZYX": (lambda R: pk.tr2euler(R, "ZYX"), _rotations),
    "tr2euler-xyz": (lambda R: pk.tr2euler(R, "xyz"), _rotations),
    "tr2euler-ZXZ": (lambda R: pk.tr2euler(R, "ZXZ"), _rotations),
    "tr2euler-yzy": (lambda R: pk.tr2euler(R, "yzy"), _transforms),
    "trinv": (pk.trinv, _transforms),
    "transl-vector": (pk.transl, _vectors(3)),
    "transl-of-T": (pk.transl, _transforms),
    "r2t": (pk.r2t, _rotations),
    "t2r": (pk.t2r, _transforms),
    "homtrans-R": (lambda R: pk.homtrans(R, _point(R.dtype)), _rotations),
    "homtrans-T": (lambda T: pk.homtrans(T, _point(T.dtype)), _transforms),
}
NAMES = list(CASES)
#: Cases whose output is in degrees: a tolerance of 1e-15 rad is 5.7e-14 degrees.
DEGREES_OUT = {"tr2eul-deg"}


def _scale(name):
    return 180.0 / PI if name in DEGREES_OUT else 1.0


@pytest.mark.parametrize("name", NAMES)
def test_batch_equals_loop(name):
    f, make = CASES[name]
    x = make(np.random.default_rng(90), BATCH)
    out = f(x)
    single = f(x[0, 0])
    assert out.shape == (*BATCH, *single.shape)
    assert out.dtype == np.float64
    for idx in np.ndindex(*BATCH):
        np.testing.assert_allclose(out[idx], f(x[idx]), atol=1e-15 * _scale(name), rtol=0)


@pytest.mark.parametrize("name", NAMES)
def test_float32_in_float32_out(name):
    f, make = CASES[name]
    x = make(np.random.default_rng(91), BATCH)
    x32 = x.astype(np.float32)
    out = f(x32)
    assert out.dtype == np.float32, f"{name}: float32 input gave {out.dtype}"
    single = f(x32[1, 2])
    assert single.dtype == np.float32, f"{name}: float32 input gave {single.dtype}"
    # the float32 result is the float64 one to float32 precision (inputs rounded to 6e-8)
    np.testing.assert_allclose(out, f(x32.astype(np.float64)), atol=2e-6 * _scale(name), rtol=0)


def test_isrot_ishom_batch_equals_loop():
    rng = np.random.default_rng(92)
    R = _mixed_rotations(rng, BATCH)
    T = _transforms(rng, BATCH)
    T[0, 1, 3, 0] = 1e-3
    ok_r, ok_t = pk.isrot(R), pk.ishom(T)
    assert ok_r.shape == BATCH
    assert ok_t.shape == BATCH
    assert not ok_r.all()
    assert not ok_t.all()
    for idx in np.ndindex(*BATCH):
        assert ok_r[idx] == pk.isrot(R[idx])
        assert ok_t[idx] == pk.ishom(T[idx])
    assert pk.isrot(R.astype(np.float32)).tolist() == ok_r.tolist()


def test_tr2rt_rt2tr_batch_and_float32():
    rng = np.random.default_rng(93)
    T = _transforms(rng, BATCH)
    R, t = pk.tr2rt(T)
    for idx in np.ndindex(*BATCH):
        Ri, ti = pk.tr2rt(T[idx])
        np.testing.assert_array_equal(R[idx], Ri)
        np.testing.assert_array_equal(t[idx], ti)
        np.testing.assert_array_equal(pk.rt2tr(R, t)[idx], pk.rt2tr(Ri, ti))
    R32, t32 = pk.tr2rt(T.astype(np.float32))
    assert R32.dtype == np.float32
    assert t32.dtype == np.float32
    assert pk.rt2tr(R32, t32).dtype == np.float32


def test_three_argument_forms_batch_and_float32():
    rng = np.random.default_rng(94)
    a, b, c = (rng.uniform(-PI, PI, size=BATCH) for _ in range(3))
    for f in (pk.eul2r, pk.rpy2r, lambda *v: pk.euler2r("YXZ", *v), pk.transl):
        out = f(a, b, c)
        for idx in np.ndindex(*BATCH):
            np.testing.assert_allclose(out[idx], f(a[idx], b[idx], c[idx]), atol=1e-15, rtol=0)
        a32, b32, c32 = (v.astype(np.float32) for v in (a, b, c))
        assert f(a32, b32, c32).dtype == np.float32


def test_homtrans_batch_equals_loop_and_float32():
    rng = np.random.default_rng(95)
    T = _transforms(rng, BATCH)
    p = rng.normal(size=(*BATCH, 3))
    out = pk.homtrans(T, p)
    for idx in np.ndindex(*BATCH):
        np.testing.assert_allclose(out[idx], pk.homtrans(T[idx], p[idx]), atol=1e-15, rtol=0)
    assert pk.homtrans(T.astype(np.float32), p.astype(np.float32)).dtype == np.float32
