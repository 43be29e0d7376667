"""The compiled kernels (numba) agree with the NumPy batch paths, and are optional.

Each kernel runs against the NumPy path (``POSEKIT_KERNELS=off``) on random and
adversarial inputs (identity, angles 1e-12 and pi - 1e-12, half turns about arbitrary
axes, gimbal lock +- eps), float64 and float32; validation gives the NumPy path's errors;
the threaded loop is bit-identical to the serial one.
"""

from __future__ import annotations

import platform
import re
import subprocess
import sys

import numpy as np
import pytest

import posekit as pk
from posekit.core import _kernel_loops, _kernel_math, _kernel_source, _kernels
from strategies import SEQUENCES, SPECIAL_ANGLES, half_turn, lock_middles, rodrigues

numba = pytest.importorskip("numba")

N = 3000  # above the threshold, below the threaded loop's


def _unit(rng: np.random.Generator, n: int) -> np.ndarray:
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def adversarial_rotations(rng: np.random.Generator) -> np.ndarray:
    """Random rotations, and every special angle about random axes, half turns included."""
    axes = rng.normal(size=(40, 3))
    special = [rodrigues(t, a) for t in SPECIAL_ANGLES for a in axes[:8]]
    special += [half_turn(a) for a in axes]
    special += [np.eye(3), -np.diag([1.0, 1.0, -1.0]), np.diag([1.0, -1.0, -1.0])]
    random = pk.q2r(_unit(rng, N))
    return np.concatenate([np.array(special), random])


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12)


def both(monkeypatch: pytest.MonkeyPatch, f, *args, **kwargs):
    """``f`` on the kernels (forced) and on the NumPy path."""
    monkeypatch.setenv("POSEKIT_KERNELS", "always")
    got = f(*args, **kwargs)
    monkeypatch.setenv("POSEKIT_KERNELS", "off")
    want = f(*args, **kwargs)
    monkeypatch.delenv("POSEKIT_KERNELS")
    return got, want


def assert_ulps(got: np.ndarray, want: np.ndarray, ulps: float) -> None:
    assert got.dtype == want.dtype
    assert got.shape == want.shape
    eps = float(np.finfo(want.dtype).eps)
    np.testing.assert_allclose(got, want, rtol=0, atol=ulps * eps * max(1.0, np.abs(want).max()))


DTYPES = [np.float64, np.float32]


@pytest.mark.parametrize("dtype", DTYPES)
def test_r2q(rng, monkeypatch, dtype) -> None:
    R = adversarial_rotations(rng).astype(dtype)
    got, want = both(monkeypatch, pk.r2q, R)
    assert_ulps(got, want, 4)
    T = np.tile(np.eye(4, dtype=dtype), (len(R), 1, 1))
    T[:, :3, :3] = R
    T[:, :3, 3] = rng.normal(size=(len(R), 3))
    got, want = both(monkeypatch, pk.r2q, T[: len(T) // 2 * 2].reshape(2, -1, 4, 4), check=False)
    assert_ulps(got, want, 4)


@pytest.mark.parametrize("dtype", DTYPES)
def test_q2r_qqmul_qvmul(rng, monkeypatch, dtype) -> None:
    q = np.concatenate([_unit(rng, N), rng.normal(size=(N, 4)), np.eye(4)]).astype(dtype)
    q2 = np.roll(q, 5, axis=0)
    v = rng.normal(size=(len(q), 3)).astype(dtype)
    assert_ulps(*both(monkeypatch, pk.q2r, q), 4)
    assert_ulps(*both(monkeypatch, pk.qqmul, q, q2), 4)
    assert_ulps(*both(monkeypatch, pk.qvmul, q, v), 8)


def lock_angles(rng: np.random.Generator, seq: str) -> np.ndarray:
    """Random angles, and angles at gimbal lock of ``seq`` and 1e-12 either side."""
    a = rng.uniform(-np.pi, np.pi, (N, 3))
    m = rng.choice([b + d for b in lock_middles(seq) for d in (-1e-12, 0.0, 1e-12)], N // 2)
    a[: N // 2, 1] = m
    return a


def assert_angles(got: np.ndarray, want: np.ndarray, ulps: float) -> None:
    """Angles equal to ``ulps`` (radians), a wrap at +-pi counted as no difference."""
    assert got.dtype == want.dtype
    d = np.abs(np.angle(np.exp(1j * (got.astype(float) - want.astype(float)))))
    assert d.max() <= ulps * float(np.finfo(want.dtype).eps) * np.pi


@pytest.mark.parametrize("dtype", DTYPES)
def test_angle_loops_at_chunk_and_block_edges(rng, monkeypatch, dtype) -> None:
    """The angle loops work in chunks of SOA_BLOCK poses inside blocks of BLOCK (their
    buffers hold a chunk's last values after a short one): every length around the
    edges agrees with the NumPy path, 3x3 and 4x4, and a bad pose on an edge is the
    one the error names."""
    chunk, block = _kernel_loops.SOA_BLOCK, _kernel_loops.BLOCK
    R = adversarial_rotations(rng)[: block + chunk + 3].astype(dtype)
    R = R[rng.permutation(len(R))]
    T = np.tile(np.eye(4, dtype=dtype), (len(R), 1, 1))
    T[:, :3, :3] = R
    for n in (1, chunk - 1, chunk, chunk + 1, block - 1, block + 1, block + chunk + 3):
        for x in (R[:n], T[:n]):
            assert_angles(*both(monkeypatch, pk.tr2eul, x, flip=True), 8)
            assert_angles(*both(monkeypatch, pk.tr2rpy, x, order="xyz"), 8)
            assert_angles(*both(monkeypatch, pk.tr2euler, x, "zxz"), 8)
    monkeypatch.setenv("POSEKIT_KERNELS", "always")
    for k in (chunk - 1, chunk, block - 1, block, block + chunk + 2):
        bad = R.copy()
        bad[k] *= 1.01
        with pytest.raises(ValueError, match=rf"\(at batch index \({k},\)\)"):
            pk.tr2eul(bad)


@pytest.mark.parametrize("seq", SEQUENCES)
def test_euler_sequences(rng, monkeypatch, seq) -> None:
    a = lock_angles(rng, seq)
    R, want = both(monkeypatch, pk.euler2r, seq, a)
    assert_ulps(R, want, 4)
    got, want = both(monkeypatch, pk.tr2euler, R, seq, unit="deg")
    assert_angles(np.radians(got), np.radians(want), 8)
    R32 = R.astype(np.float32)
    got, want = both(monkeypatch, pk.tr2euler, R32, seq)
    assert_angles(got, want, 8)


def block_rotations(rng: np.random.Generator, n: int, seq: str) -> np.ndarray:
    """``n`` rotations: random, at gimbal lock of ``seq`` and 1e-12 and 1e-7 either side,
    identities and half turns, shuffled (so that every block of the kernel holds some)."""
    a = rng.uniform(-np.pi, np.pi, (n, 3))
    deltas = (-1e-7, -1e-12, 0.0, 1e-12, 1e-7)
    a[: n // 2, 1] = rng.choice([b + d for b in lock_middles(seq) for d in deltas], n // 2)
    R = pk.euler2r(seq, a)
    k = max(1, n // 8)
    R[:k] = np.eye(3)
    R[k : 2 * k] = [half_turn(v) for v in rng.normal(size=(k, 3))]
    return R[rng.permutation(n)]


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("n", [1, 5, _kernel_loops.BLOCK, 2 * _kernel_loops.BLOCK + 37])
def test_euler_angle_blocks(rng, monkeypatch, n, dtype) -> None:
    """Fewer poses than a block, a block, blocks and a partial one: every pose as on the
    NumPy path, 3x3 and 4x4, with and without the check; a bad pose in the last block
    hands the batch to the NumPy path, which raises its error at the pose's index."""
    for seq in ("ZYZ", "XYZ", "zyx", "YXY"):
        R = block_rotations(rng, n, seq.upper()).astype(dtype)
        T = np.tile(np.eye(4, dtype=dtype), (n, 1, 1))
        T[:, :3, :3], T[:, :3, 3] = R, rng.normal(size=(n, 3))
        for x, check in ((R, True), (T, True), (T, False)):
            assert_angles(*both(monkeypatch, pk.tr2euler, x, seq, check=check), 8)
        R[n - 1, 0] *= 1.01
        monkeypatch.setenv("POSEKIT_KERNELS", "always")
        with pytest.raises(
            ValueError, match=rf"expected a rotation .*\(at batch index \({n - 1},\)\)"
        ):
            pk.tr2euler(R, seq)
        T[n - 1, 2, 3] = np.nan
        with pytest.raises(ValueError, match=rf"finite.*\({n - 1}, 2, 3\)"):
            pk.tr2euler(T, seq, check=False)
        monkeypatch.delenv("POSEKIT_KERNELS")
    R = block_rotations(rng, n, "ZYZ").astype(dtype)
    got, want = both(monkeypatch, pk.tr2eul, R, flip=True)
    assert_angles(got, want, 8)


def test_euler_kernels_take_float32(rng, monkeypatch) -> None:
    """The angles' and the matrices' kernels run on float32 too (vectorised, they beat
    NumPy's float32 path)."""
    monkeypatch.setenv("POSEKIT_KERNELS", "always")
    R = pk.q2r(_unit(rng, 50))
    zyz = pk.core.euler.ZYZ
    assert _kernels.euler_angles(zyz, R, False, (0, 1, 2), "rad", (True, None)) is not None
    f32 = R.astype(np.float32)
    assert _kernels.euler_angles(zyz, f32, False, (0, 1, 2), "rad", (True, None)) is not None
    assert _kernels.euler_matrix(zyz, (f32[:, 0],), "rad", (0, 1, 2)).dtype == np.float32
    assert pk.tr2eul(f32).dtype == np.float32
    xyz = pk.core.euler.plan("XYZ")[0]  # flip: ZYZ's kernel only (the NumPy path else)
    assert _kernels.euler_angles(xyz, R, False, (0, 1, 2), "rad", (True, None), True) is None


@pytest.mark.parametrize("seq", SEQUENCES)
def test_euler_matrices_float32_and_degrees(rng, monkeypatch, seq) -> None:
    a = lock_angles(rng, seq)
    for dtype in DTYPES:
        x = a.astype(dtype)
        assert_ulps(*both(monkeypatch, pk.euler2r, seq, x), 4)
        assert_ulps(*both(monkeypatch, pk.euler2r, seq, np.degrees(x), unit="deg"), 4)


@pytest.mark.parametrize(
    "n",
    [1, 5, _kernel_loops.SOA_BLOCK - 1, _kernel_loops.SOA_BLOCK, 3 * _kernel_loops.SOA_BLOCK + 7],
)
def test_euler_matrices_of_any_batch_length(rng, monkeypatch, n) -> None:
    """The matrix (and angvec) kernels run in blocks: a batch shorter than one, or not a
    multiple."""
    a = rng.uniform(-10.0, 10.0, (n, 3))
    for dtype in DTYPES:
        monkeypatch.setenv("POSEKIT_KERNELS", "always")
        x = a.astype(dtype)
        assert _kernels.euler_matrix(pk.core.euler.ZYZ, (x,), "rad", (0, 1, 2)).dtype == dtype
        R, want = both(monkeypatch, pk.eul2r, a.astype(dtype))
        assert_ulps(R, want, 4)
        assert R.shape == (n, 3, 3)
        assert_ulps(*both(monkeypatch, pk.rpy2r, a.astype(dtype).reshape(1, n, 3)), 4)
        assert_ulps(*both(monkeypatch, pk.angvec2tr, x[:, 0].copy(), x), 4)


@pytest.mark.parametrize("dtype", DTYPES)
def test_euler_transforms_take_the_matrix_kernel(rng, monkeypatch, dtype) -> None:
    """eul2tr, euler2tr and rpy2tr: the matrix kernel's rotation (bit for bit), no
    translation, bottom row (0, 0, 0, 1)."""
    a = rng.uniform(-4.0, 4.0, (2, 700, 3)).astype(dtype)
    monkeypatch.setenv("POSEKIT_KERNELS", "always")
    k = _kernels.euler_matrix(pk.core.euler.ZYZ, (a,), "rad", (0, 1, 2), True)
    assert k.shape == (2, 700, 4, 4)
    for tr, r in [
        (pk.eul2tr, pk.eul2r),
        (lambda x: pk.euler2tr("YXZ", x, unit="deg"), lambda x: pk.euler2r("YXZ", x, unit="deg")),
        (lambda x: pk.rpy2tr(x, order="zyx"), lambda x: pk.rpy2r(x, order="zyx")),
    ]:
        T, want = both(monkeypatch, tr, a)
        assert_ulps(T, want, 4)
        monkeypatch.setenv("POSEKIT_KERNELS", "always")
        np.testing.assert_array_equal(T[..., :3, :3], r(a))
        np.testing.assert_array_equal(T[..., 3, :], np.broadcast_to([0, 0, 0, 1], (2, 700, 4)))
        np.testing.assert_array_equal(T[..., :3, 3], 0.0)


def test_angles_beyond_the_kernels_sine_take_the_numpy_path(rng, monkeypatch) -> None:
    """An angle beyond LIMIT (the range of the kernels' sine and cosine) is a bad pose: the
    whole batch runs on the NumPy path (libm), bit for bit; up to LIMIT the kernel runs.
    The Euler matrices and angvec2r (trexp keeps libm's sine)."""
    limit = _kernel_math.LIMIT
    mod = _kernels._module(False)
    a = rng.uniform(-np.pi, np.pi, (600, 3))
    for big in (np.nextafter(limit, np.inf), -3e6, 1e300):
        x = a.copy()
        x[400, 1] = big
        assert mod.mat_ZYZ_s(x, np.empty((600, 3, 3)), 1.0, 0, 1, 2) == 1
        got, want = both(monkeypatch, pk.eul2r, x)
        np.testing.assert_array_equal(got, want)
        got, want = both(monkeypatch, pk.rpy2r, x, order="zyx")
        np.testing.assert_array_equal(got, want)
        assert mod.angvec_s(x[:, 1].copy(), x, np.empty((600, 3, 3)), 1.0, 1e-30, 1e30) == 1
        got, want = both(monkeypatch, pk.angvec2r, x[:, 1].copy(), x)
        np.testing.assert_array_equal(got, want)
    x = a.copy()
    x[400] = (limit, -limit, limit)
    assert mod.mat_ZYZ_s(x, np.empty((600, 3, 3)), 1.0, 0, 1, 2) == 0
    assert mod.mat_ZYZ_s(x, np.empty((600, 3, 3)), 1.001, 0, 1, 2) == 1  # the unit's factor
    assert_ulps(*both(monkeypatch, pk.eul2r, x), 4)


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_non_finite_angles_are_the_numpy_paths_error(rng, monkeypatch, value) -> None:
    x = rng.uniform(-np.pi, np.pi, (3, 300, 3))
    x[2, 250, 1] = value
    monkeypatch.setenv("POSEKIT_KERNELS", "always")
    for f in (pk.eul2r, pk.rpy2r, lambda a: pk.euler2r("XZX", a, unit="deg")):
        for dtype in DTYPES:
            with pytest.raises(ValueError, match=r"angles: expected finite.*\(2, 250, 1\)"):
                f(x.astype(dtype))


@pytest.mark.parametrize("dtype", DTYPES)
def test_zyz_and_rpy(rng, monkeypatch, dtype) -> None:
    a = lock_angles(rng, "ZYZ").astype(dtype)
    R, want = both(monkeypatch, pk.eul2r, a)
    assert_ulps(R, want, 4)
    assert_angles(*both(monkeypatch, pk.tr2eul, R), 8)
    R = adversarial_rotations(rng).astype(dtype)
    assert_angles(*both(monkeypatch, pk.tr2eul, R), 8)
    got, want = both(monkeypatch, pk.tr2eul, R, flip=True, unit="deg")
    assert_angles(np.radians(got), np.radians(want), 8)
    for order in ("xyz", "zyx"):
        a = lock_angles(rng, "XYZ" if order == "xyz" else "ZYX").astype(dtype)
        R, want = both(monkeypatch, pk.rpy2r, a, order=order)
        assert_ulps(R, want, 4)
        assert_angles(*both(monkeypatch, pk.tr2rpy, R, order=order), 8)


def adversarial_rotvecs(rng: np.random.Generator, n: int = N) -> np.ndarray:
    """Rotation vectors: random, of every special angle about random axes (1e-12, pi -
    1e-12, pi), zero, and the rest random."""
    axes = rng.normal(size=(len(SPECIAL_ANGLES) * 8, 3))
    axes /= np.linalg.norm(axes, axis=-1, keepdims=True)
    special = np.repeat(np.array(SPECIAL_ANGLES), 8)[:, None] * axes
    return np.concatenate([special, np.zeros((2, 3)), rng.normal(size=(n, 3)) * 2.0])


@pytest.mark.parametrize("dtype", DTYPES)
def test_angvec2r_and_angvec2tr(rng, monkeypatch, dtype) -> None:
    w = adversarial_rotvecs(rng)
    theta = np.linalg.norm(w, axis=-1)
    theta[-10:] = rng.uniform(-50.0, 50.0, 10)  # any angle about any axis, negative too
    v = w * rng.uniform(0.1, 10.0, (len(w), 1))  # axes of any length, zero with angle 0
    theta, v = theta.astype(dtype), v.astype(dtype)
    assert_ulps(*both(monkeypatch, pk.angvec2r, theta, v), 4)
    got, want = both(monkeypatch, pk.angvec2tr, theta, v, unit="deg")
    assert_ulps(got, want, 4)
    np.testing.assert_array_equal(got[:, 3], want[:, 3])
    np.testing.assert_array_equal(got[:, :3, 3], 0.0)


@pytest.mark.parametrize("dtype", DTYPES)
def test_tr2angvec(rng, monkeypatch, dtype) -> None:
    R = adversarial_rotations(rng).astype(dtype)
    (t1, n1), (t2, n2) = both(monkeypatch, pk.tr2angvec, R)
    assert_ulps(t1, t2, 4)
    assert_ulps(n1, n2, 4)
    T = np.tile(np.eye(4, dtype=dtype), (len(R), 1, 1))
    T[:, :3, :3] = R
    (t1, n1), (t2, n2) = both(monkeypatch, pk.tr2angvec, T, unit="deg", check=False)
    assert_ulps(t1, t2, 4 * 180 / np.pi)
    assert_ulps(n1, n2, 4)
    i = len(R) - N - 3  # the identity: angle 0, axis 0
    assert t1[i] == 0.0
    assert np.all(n1[i] == 0.0)


@pytest.mark.parametrize("dtype", DTYPES)
def test_trexp_and_trlog(rng, monkeypatch, dtype) -> None:
    w = adversarial_rotvecs(rng).astype(dtype)
    assert_ulps(*both(monkeypatch, pk.trexp, w), 4)
    xi = np.concatenate([rng.normal(size=(len(w), 3)).astype(dtype), w], axis=-1)
    T, want = both(monkeypatch, pk.trexp, xi.reshape(2, -1, 6))
    assert_ulps(T, want, 4)
    np.testing.assert_array_equal(T[..., 3, :], want[..., 3, :])
    R = adversarial_rotations(rng).astype(dtype)
    for x in (T, R, T[..., :3, :3]):
        for twist in (False, True):
            assert_ulps(*both(monkeypatch, pk.trlog, x, twist), 8)
    assert_ulps(*both(monkeypatch, pk.trlog, T, check=False, twist=True), 8)


def test_trexp_hands_huge_and_tiny_vectors_to_the_numpy_path(rng, monkeypatch) -> None:
    """|ω|² outside the float range: the NumPy path rescales (issue 10), bit for bit."""
    n = rng.normal(size=(40, 3))
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    for scale in (1e-200, 1e200, 1e307):
        w = n * scale
        got, want = both(monkeypatch, pk.trexp, w)
        np.testing.assert_array_equal(got, want)
        theta = scale * np.linalg.norm(n, axis=-1)
        assert np.isfinite(got).all()
        got, want = both(monkeypatch, pk.angvec2r, theta, w)
        np.testing.assert_array_equal(got, want)
        R = pk.trexp(n * 1e-170)  # |q_v|² underflows: the NumPy path rescales it
        (t1, n1), (t2, n2) = both(monkeypatch, pk.tr2angvec, R)
        np.testing.assert_array_equal(n1, n2)
        np.testing.assert_allclose(n1, n, atol=1e-15)
        np.testing.assert_array_equal(t1, t2)
    monkeypatch.setenv("POSEKIT_KERNELS", "always")
    with pytest.raises(ValueError, match=r"x: expected a rotation vector whose norm"):
        pk.trexp(np.full((40, 3), 1.5e308))


def test_new_kernels_are_taken(rng, monkeypatch) -> None:
    """angvec2r, tr2angvec, trexp, trlog and homtrans run their kernels on a batch of a
    kernel dtype; other forms get None (the NumPy path)."""
    monkeypatch.setenv("POSEKIT_KERNELS", "always")
    w = rng.normal(size=(50, 3))
    T = pk.trexp(np.concatenate([w, w], axis=-1))
    theta = np.linalg.norm(w, axis=-1)
    assert _kernels.angvec(theta, w, "rad", False) is not None
    assert _kernels.angvec(theta[:1], w, "rad", False) is None  # broadcasting: NumPy
    assert _kernels.tr2angvec(T, "deg", True, None) is not None
    assert _kernels.trexp(w) is not None
    assert _kernels.trexp(w[:3]) is None  # (3, 3): a skew matrix, the NumPy path's test
    assert _kernels.trlog(T, True, True, None) is not None
    assert _kernels.trlog(T, 1, True, None) is None
    assert _kernels.homtrans(T, w) is not None
    assert _kernels.homtrans(T[0], w) is not None  # one transform, broadcast
    assert _kernels.homtrans(T[0], w[0]) is None  # one point: the single-pose path


def test_kernels_are_used_and_fall_back(rng, monkeypatch) -> None:
    """A batch of kernel dtype takes the kernel; other inputs get None (the NumPy path)."""
    monkeypatch.setenv("POSEKIT_KERNELS", "always")
    R = pk.q2r(_unit(rng, 50))
    assert _kernels.r2q(R, True, None) is not None
    assert _kernels.r2q(R.astype(np.float16), True, None) is None
    assert _kernels.r2q(R, 1, None) is None  # check not a bool: the NumPy path says so
    assert _kernels.qqmul(R[:, 0, :], R[:, 1, :]) is None  # wrong shapes
    monkeypatch.setenv("POSEKIT_KERNELS", "off")
    assert _kernels.r2q(R, True, None) is None
    monkeypatch.setenv("POSEKIT_KERNELS", "auto")
    assert _kernels.r2q(R, True, None) is None  # below the threshold
    big = np.tile(R, (_kernels.THRESHOLD // 50 + 1, 1, 1))
    assert _kernels.r2q(big, True, None) is not None


def test_always_requires_numba(monkeypatch) -> None:
    monkeypatch.setenv("POSEKIT_KERNELS", "always")
    monkeypatch.setitem(_kernels._STATE, "found", False)
    with pytest.raises(ImportError, match=r"POSEKIT_KERNELS=always needs numba"):
        pk.q2r(np.ones((5, 4)))


@pytest.mark.parametrize(
    ("f", "args", "message"),
    [
        (pk.r2q, ("R",), r"R: expected a rotation matrix .* \(at batch index \(2, 7\)\)"),
        (pk.tr2eul, ("R",), r"R: expected a rotation matrix .* \(at batch index \(2, 7\)\)"),
        (pk.tr2rpy, ("R",), r"R: expected a rotation matrix .* \(at batch index \(2, 7\)\)"),
        (pk.q2r, ("q",), r"q: expected a non-zero quaternion.*\(at batch index \(2, 7\)\)"),
        (pk.qvmul, ("q", "v"), r"q: expected a non-zero quaternion.*\(at batch index \(2, 7\)"),
        (pk.tr2angvec, ("R",), r"R: expected a rotation matrix .* \(at batch index \(2, 7\)\)"),
        (pk.trlog, ("R",), r"T: expected a rotation matrix .* \(at batch index \(2, 7\)\)"),
        (pk.trlog, ("T",), r"T: expected a rigid transform .* \(at batch index \(2, 7\)\)"),
        (
            pk.angvec2r,
            ("theta", "z"),
            r"v: expected a non-zero axis for a non-zero angle.*\(at batch index \(2, 7\)\)",
        ),
    ],
)
def test_errors_are_those_of_the_numpy_path(rng, monkeypatch, f, args, message) -> None:
    monkeypatch.setenv("POSEKIT_KERNELS", "always")
    data = {
        "R": pk.q2r(_unit(rng, 40)).reshape(4, 10, 3, 3),
        "q": _unit(rng, 40).reshape(4, 10, 4),
        "v": rng.normal(size=(4, 10, 3)),
        "T": pk.trexp(rng.normal(size=(4, 10, 6))),
        "theta": rng.uniform(0.1, 3.0, (4, 10)),
    }
    data["z"] = data["v"].copy()
    data["R"][2, 7] *= 1.01
    data["q"][2, 7] = data["z"][2, 7] = 0.0
    data["T"][2, 7, 3, 0] = 1e-3
    with pytest.raises(ValueError, match=message):
        f(*(data[a] for a in args))
    if f in (pk.angvec2r, pk.trlog) and args != ("R",):
        return
    data["R"][2, 7, 0, 0] = data["q"][2, 7, 0] = np.nan
    with pytest.raises(ValueError, match=r"expected finite numbers"):
        f(*(data[a] for a in args))


@pytest.mark.parametrize("check", [True, False])
@pytest.mark.parametrize("f", [pk.r2q, pk.tr2angvec, pk.trlog, pk.tr2eul])
def test_every_non_finite_entry_is_the_numpy_paths_error(rng, monkeypatch, f, check) -> None:
    """With ``check`` the rotation test alone catches a NaN or infinity among the nine
    rotation entries (its column's norm is not finite); the other seven entries of a 4x4
    are summed; without ``check`` all are."""
    monkeypatch.setenv("POSEKIT_KERNELS", "always")
    T = np.tile(np.eye(4), (40, 1, 1))
    T[:, :3, :3] = pk.q2r(_unit(rng, 40))
    for x in (T, T[:, :3, :3].copy()):
        for i, j in [(r, c) for r in range(len(x[0])) for c in range(len(x[0]))]:
            for value in (np.nan, np.inf, -np.inf):
                y = x.copy()
                y[7, i, j] = value
                with pytest.raises(ValueError, match=rf"expected finite.*\(7, {i}, {j}\)"):
                    f(y, check=check)


def test_kernel_conditions_are_branch_free(monkeypatch) -> None:
    """``and``/``or`` of comparisons in a formula become ``&``/``|`` in its kernel (no
    short-circuit branches; the same bools)."""
    text = _kernel_source.source("float")
    start = text.index("def single_rotation_ok(r, tol):")
    body = text[start : text.index("\n\n", start)]
    assert " and " not in body
    assert ") & (" in body
    assert "if type(t2) is float and t2 == F(0.0):" in text  # not a comparison of numbers


@pytest.mark.skipif(platform.machine() not in ("x86_64", "AMD64"), reason="x86 assembly")
def test_the_euler_angle_loop_is_vectorised() -> None:
    """The loop over a block computes several poses per instruction: packed divisions
    (atan2's, polar's) and packed square roots (hypot's) in its assembly."""
    text = _kernel_source.source("float").replace("cache=True", "cache=False")
    mod = _kernel_source.load(text)
    R = pk.q2r(_unit(np.random.default_rng(1), 40))
    out = np.empty(3 * len(R))
    assert (
        mod.ang_ZYZ_s(R.reshape(-1), len(R), out, 1e-4, True, 1e-6, False, False, 0, 1, 2, 1.0) == 0
    )
    np.testing.assert_allclose(out.reshape(-1, 3), pk.tr2eul(R), atol=1e-13)
    asm = mod.ang_ZYZ_s.inspect_asm(mod.ang_ZYZ_s.signatures[0])
    assert re.search(r"\bv?divpd\b", asm)
    assert re.search(r"\bv?sqrtpd\b", asm)


def test_unsafe_norms_take_the_rescaling_path(monkeypatch) -> None:
    q = np.tile([1e-200, 0.0, 0.0, 1e-200], (20, 1))
    got, want = both(monkeypatch, pk.q2r, q)
    np.testing.assert_array_equal(got, want)
    np.testing.assert_allclose(got[0], pk.rotz(np.pi / 2), atol=1e-15)


@pytest.mark.parametrize("dtype", DTYPES)
def test_threads_give_the_serial_result_bit_for_bit(rng, dtype) -> None:
    R = adversarial_rotations(rng).astype(dtype)
    q = _unit(rng, len(R)).astype(dtype)
    mod = _kernels._module(dtype == np.float32)
    M = np.tile(np.eye(4, dtype=dtype), (len(q), 1, 1))
    M[:, :3, :3], M[:, :3, 3] = R, R[:, 2, :]
    for name, inputs, k, params in [
        ("q2r", (q,), 9, (1e-30, 1e30)),
        ("qqmul", (q, q[::-1]), 4, ()),
        ("qvmul", (q, R[:, 0, :]), 3, (1e-30, 1e30)),
        ("homtrans_r", (R, R[:, 1, :]), 3, ()),
        ("homtrans", (M, R[:, 1, :]), 3, ()),
        ("trinv", (M,), 16, ()),
        ("compose", (M, M[::-1]), 16, ()),
    ]:
        flats = [np.ascontiguousarray(x).reshape(-1) for x in inputs]
        a, b = (np.empty(len(q) * k, dtype) for _ in range(2))
        assert getattr(mod, f"{name}_s")(flats[0], len(q), *flats[1:], a, *params) == 0
        assert getattr(mod, f"{name}_p")(flats[0], len(q), *flats[1:], b, *params) == 0
        np.testing.assert_array_equal(a, b)
    for name, args, shape in [
        ("angvec", (q[:, 0].copy(), R[:, 0, :].copy(), 1.0, 1e-30, 1e30), (3, 3)),
        ("trexp", (R[:, 0, :] * 3.0, 1e-30, 1e30), (3, 3)),
        ("mat_ZYZ", (R[:, 0, :] * 3.0, 1.0, 0, 1, 2), (3, 3)),
        ("mat_ZYX", (R[:, 1, :] * 100.0, np.pi / 180, 2, 1, 0), (3, 3)),
    ]:
        a, b = (np.empty((len(R), *shape), dtype) for _ in range(2))
        inputs = [x for x in args if isinstance(x, np.ndarray)]
        params = args[len(inputs) :]
        assert getattr(mod, f"{name}_s")(*inputs, a, *params) == 0
        assert getattr(mod, f"{name}_p")(*inputs, b, *params) == 0
        np.testing.assert_array_equal(a, b)
    T = np.tile(np.eye(4, dtype=dtype), (len(R), 1, 1))
    T[:, :3, :3] = R
    T[:, :3, 3] = R[:, 2, :]
    n = len(R)
    blocked = [("r2q", (4,), (4,), (1e-4, True)), ("trlog_v", (3,), (6,), (1e-4, True))]
    blocked += [("trlog_m", (9,), (16,), (1e-4, True))]
    blocked += [("tr2angvec", (1, 3), (1, 3), (1e-4, True, 1.0, 1e-30))]
    for seq in ("ZYZ", "XYZ", "YXY"):
        for zero_last, flip in ((False, False), (True, False), (False, True)):
            params = (1e-4, True, 1e-6, zero_last, flip, 2, 0, 1, 1.0)
            blocked.append((f"ang_{seq}", (3,), (3,), params))
    for name, sizes3, sizes4, params in blocked:
        for x, sizes in ((R, sizes3), (T, sizes4)):
            a, b = ([np.empty(n * k, dtype) for k in sizes] for _ in range(2))
            assert getattr(mod, f"{name}_s")(x.reshape(-1), n, *a, *params) == 0
            assert getattr(mod, f"{name}_p")(x.reshape(-1), n, *b, *params) == 0
            for u, v in zip(a, b, strict=True):
                np.testing.assert_array_equal(u, v)


def test_the_threaded_path_is_taken_and_respects_the_thread_count(rng, monkeypatch) -> None:
    R = adversarial_rotations(rng)
    monkeypatch.setenv("POSEKIT_KERNELS", "always")
    serial = pk.r2q(R)
    monkeypatch.setattr(_kernels, "PARALLEL", 100)
    threads = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = pk.r2q(R)
    finally:
        numba.set_num_threads(threads)
    np.testing.assert_array_equal(pk.r2q(R), serial)
    np.testing.assert_array_equal(one, serial)


def test_generated_source_follows_the_formulas(monkeypatch) -> None:
    """A changed formula is a new module text (so a new cache file), and the text holds
    the formula's own arithmetic."""
    text = _kernel_source.source("float")
    assert "def _hamilton(p, q):" in text
    assert "s1 * s2 - x1 * x2 - y1 * y2 - z1 * z2" in text
    assert "ops" not in text.replace("_ops_", "")
    assert "def rodrigues_axis(t, x, y, z, n2):" in text
    assert "def _abc_twist(parts, m):" in text  # the flag bound: one return length
    assert "_A = (F(1.0), F(-0.16666666666666666), " in text  # Taylor coefficients

    def _hamilton(p, q):
        return p

    import posekit.core.quaternions as quaternions

    monkeypatch.setattr(quaternions, "_hamilton", _hamilton)
    assert _kernel_source.source("float") != text
    f32 = _kernel_source.source("np.float32")
    assert "F = np.float32" in f32
    # the elementary functions compute in float64 also in a float32 kernel
    assert "_PIO2_1 = 1.5707963267341256\n" in f32
    assert "    w = 1.0 - hz\n" in f32
    inline = "@njit(forceinline=True, error_model='numpy')\n"
    assert inline + "def sincos(x):" in f32
    assert inline + "def matrix_ZYZ(a, b, c):" in f32


def test_import_posekit_does_not_import_numba() -> None:
    code = "import sys, posekit; print('numba' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
