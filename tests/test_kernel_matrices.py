"""The compiled kernels that build or combine matrices agree with the NumPy path: the
rotations about a coordinate axis (rotx, roty, rotz and their transforms), SO3 * SO3,
SE3 * SE3, trinv, and homtrans (N poses and N points, one pose and N points);
the float32 loops over rotations run on full-width vectors.

As tests/test_kernels.py: the kernel (forced) against the NumPy path
(``POSEKIT_KERNELS=off``) on random and adversarial angles, float64 and float32; an angle
the kernels' sine does not take, or not finite, hands the batch to the NumPy path; the
threaded loop is bit-identical to the serial one.
"""

from __future__ import annotations

import platform
import re

import numpy as np
import pytest

import posekit as pk
from posekit.core import _kernel_loops, _kernel_math, _kernel_source, _kernels
from strategies import SPECIAL_ANGLES

numba = pytest.importorskip("numba")

from test_kernels import DTYPES, assert_ulps, both  # noqa: E402 (after the skip)

FUNCTIONS = {
    "x": (pk.rotx, pk.trotx),
    "y": (pk.roty, pk.troty),
    "z": (pk.rotz, pk.trotz),
}


def angles(rng: np.random.Generator, n: int) -> np.ndarray:
    """Random angles in (-10, 10), the special angles (0, 1e-12, pi - 1e-12, pi, ...) of
    both signs, multiples of pi/2 and angles near the kernels' LIMIT, shuffled."""
    special = np.array([*SPECIAL_ANGLES, *(k * np.pi / 2 for k in range(-8, 9))])
    limit = _kernel_math.LIMIT
    edge = np.array([limit, -limit, np.nextafter(limit, 0.0), 1e5, -123456.789])
    x = np.concatenate([special, -special, edge, rng.uniform(-10.0, 10.0, n)])
    return rng.permutation(x)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(31)


@pytest.mark.parametrize("axis", "xyz")
@pytest.mark.parametrize("dtype", DTYPES)
def test_elementary_rotations_agree_with_the_numpy_path(rng, monkeypatch, axis, dtype) -> None:
    """Entries within 4 ulp of NumPy's (its cosine and sine are within about 1 ulp, as the
    kernels' are); the constant entries exactly 0 and 1 (no -0.0)."""
    rot, trot = FUNCTIONS[axis]
    x = angles(rng, 3000).astype(dtype)
    R, want = both(monkeypatch, rot, x)
    assert_ulps(R, want, 4)
    k = "xyz".index(axis)
    np.testing.assert_array_equal(R[:, k, k], 1.0)
    others = [j for j in range(3) if j != k]
    for j in others:
        assert not np.signbit(R[:, k, j]).any()
        assert not np.signbit(R[:, j, k]).any()
        np.testing.assert_array_equal(R[:, k, j], 0.0)
    T, want = both(monkeypatch, trot, np.degrees(x[:2000]).reshape(2, 1000), unit="deg")
    assert_ulps(T, want, 4)
    assert T.shape == (2, 1000, 4, 4)
    np.testing.assert_array_equal(T[..., 3, :], np.broadcast_to([0, 0, 0, 1], (2, 1000, 4)))
    np.testing.assert_array_equal(T[..., :3, 3], 0.0)


@pytest.mark.parametrize(
    "n", [1, 7, _kernel_loops.SOA_BLOCK - 1, _kernel_loops.SOA_BLOCK + 1, 2 * 256 + 3]
)
def test_any_batch_length(rng, monkeypatch, n) -> None:
    x = rng.uniform(-4.0, 4.0, n)
    for dtype in DTYPES:
        monkeypatch.setenv("POSEKIT_KERNELS", "always")
        assert _kernels.elementary("y", x.astype(dtype), "rad", False).dtype == dtype
        assert_ulps(*both(monkeypatch, pk.roty, x.astype(dtype)), 4)


def test_the_kernel_is_taken_where_it_should_be(rng, monkeypatch) -> None:
    monkeypatch.setenv("POSEKIT_KERNELS", "always")
    x = rng.uniform(-1.0, 1.0, 40)
    assert _kernels.elementary("x", x, "deg", True).shape == (40, 4, 4)
    assert _kernels.elementary("x", x.astype(np.float16), "rad", False) is None
    assert _kernels.elementary("x", np.float64(0.5), "rad", False) is None  # one angle
    assert _kernels.elementary("x", np.array(0.5), "rad", False) is None
    assert _kernels.elementary("x", x.tolist(), "rad", False) is None
    assert _kernels.elementary("x", x, "grad", False) is None  # the NumPy path's error
    with pytest.raises(ValueError, match="unit"):
        pk.rotx(x, unit="grad")
    monkeypatch.setenv("POSEKIT_KERNELS", "auto")
    assert _kernels.elementary("x", x, "rad", False) is None  # below the threshold
    big = np.resize(x, _kernels.THRESHOLD)
    assert _kernels.elementary("x", big, "rad", False) is not None


def test_angles_beyond_the_sine_or_not_finite_take_the_numpy_path(rng, monkeypatch) -> None:
    """Beyond LIMIT the batch runs on the NumPy path bit for bit; a non-finite angle is
    the NumPy path's error, naming its index."""
    mod = _kernels._module(False)
    x = rng.uniform(-3.0, 3.0, 600)
    for big in (np.nextafter(_kernel_math.LIMIT, np.inf), -3e6, 1e300):
        y = x.copy()
        y[400] = big
        assert mod.elem_z_s(y, np.empty((600, 3, 3)), 1.0) == 1
        got, want = both(monkeypatch, pk.rotz, y)
        np.testing.assert_array_equal(got, want)
    assert mod.elem_z_s(x, np.empty((600, 3, 3)), 1.0) == 0
    for value in (np.nan, np.inf):
        y = x.reshape(2, 300).copy()
        y[1, 250] = value
        monkeypatch.setenv("POSEKIT_KERNELS", "always")
        for dtype in DTYPES:
            with pytest.raises(ValueError, match=r"theta.*\(1, 250\)"):
                pk.trotx(y.astype(dtype))


@pytest.mark.parametrize("dtype", DTYPES)
def test_threads_give_the_serial_result_bit_for_bit(rng, dtype) -> None:
    mod = _kernels._module(dtype == np.float32)
    x = angles(rng, 5000).astype(dtype)
    for axis, n in (("x", 3), ("y", 4), ("z", 3)):
        a, b = (np.empty((len(x), n, n), dtype) for _ in range(2))
        assert getattr(mod, f"elem_{axis}_s")(x, a, np.pi / 180) == 0
        assert getattr(mod, f"elem_{axis}_p")(x, b, np.pi / 180) == 0
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("dtype", DTYPES)
def test_one_transform_many_points(rng, monkeypatch, dtype) -> None:
    """homtrans(T, P) of one T: the kernel that reads T once, serial and threaded bit for
    bit, on contiguous and strided points, with a transform or a rotation."""
    T = pk.trexp(rng.normal(size=6)).astype(dtype)
    P = (rng.normal(size=(3000, 3)) * 10.0).astype(dtype)
    for p in (P, P[::2], np.asfortranarray(P)):
        for t in (T, T[:3, :3]):
            got, want = both(monkeypatch, pk.homtrans, t, p)
            np.testing.assert_allclose(got, want, rtol=0, atol=40 * np.finfo(dtype).eps)
    mod = _kernels._module(dtype == np.float32)
    a, b = np.empty_like(P), np.empty_like(P)
    assert mod.homtrans1_s(T, P, a) == 0
    assert mod.homtrans1_p(T, P, b) == 0
    np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("dtype", DTYPES)
def test_so3_products(rng, monkeypatch, dtype) -> None:
    """SO3 * SO3 of THRESHOLD rotations or more: the kernel, NumPy's ``a @ b`` to 4 ulp
    (smaller batches are ``a @ b`` itself), serial and threaded bit for bit."""
    n = _kernels.THRESHOLD + 5
    R1 = pk.rand_r(rng, (n,)).astype(dtype)
    R2 = pk.rand_r(rng, (n,)).astype(dtype)
    assert _kernels.compose(R1, R2) is not None
    assert _kernels.compose(R1[:100], R2[:100]) is None
    got, want = both(monkeypatch, lambda a, b: (pk.SO3(a) * pk.SO3(b)).A, R1, R2)
    assert_ulps(got, want, 4)
    np.testing.assert_allclose(got, R1 @ R2, rtol=0, atol=4 * np.finfo(dtype).eps)
    small = (pk.SO3(R1[:100]) * pk.SO3(R2[:100])).A
    np.testing.assert_array_equal(small, R1[:100] @ R2[:100])
    mod = _kernels._module(dtype == np.float32)
    a, b = np.empty(9 * n, dtype), np.empty(9 * n, dtype)
    assert mod.compose_r_s(R1.reshape(-1), n, R2.reshape(-1), a) == 0
    assert mod.compose_r_p(R1.reshape(-1), n, R2.reshape(-1), b) == 0
    np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("dtype", DTYPES)
def test_trinv_and_se3_composition(rng, monkeypatch, dtype) -> None:
    T = pk.rand_tr(rng, (2, 1500)).astype(dtype)
    T2 = pk.rand_tr(rng, (2, 1500)).astype(dtype)
    assert_ulps(*both(monkeypatch, pk.trinv, T), 4)

    def product(a, b):
        return (pk.SE3(a) * pk.SE3(b)).A

    got, want = both(monkeypatch, product, T, T2)
    assert_ulps(got, want, 4)
    np.testing.assert_array_equal(got[..., 3, :], want[..., 3, :])
    T[1, 5, 0, 3] = np.inf
    monkeypatch.setenv("POSEKIT_KERNELS", "always")
    with pytest.raises(ValueError, match=r"T: expected finite numbers.*\(1, 5, 0, 3\)"):
        pk.trinv(T)


@pytest.mark.parametrize("dtype", DTYPES)
def test_homtrans(rng, monkeypatch, dtype) -> None:
    T = pk.rand_tr(rng, (2, 1500)).astype(dtype)
    p = (rng.normal(size=(2, 1500, 3)) * 10.0).astype(dtype)
    assert_ulps(*both(monkeypatch, pk.homtrans, T, p), 4 * 10)
    assert_ulps(*both(monkeypatch, pk.homtrans, T[..., :3, :3], p), 4 * 10)
    # one transform, a batch of points: the loop that reads the transform once
    assert_ulps(*both(monkeypatch, pk.homtrans, T[0, 0], p), 4 * 10)
    assert_ulps(*both(monkeypatch, pk.homtrans, T[0, 0, :3, :3], p), 4 * 10)


def test_the_generated_loop_calls_the_formula() -> None:
    """The kernel's block calls the copied formula (rotations.rx_entries), whose sine and
    cosine are one sincos of the angle (the vectorised loops' own, not libm's)."""
    text = _kernel_source.source("float")
    start = text.index("def rx_entries(t):")
    body = text[start : text.index("\n\n", start)]
    assert "sincos(t)" in body
    assert "_ops_cos" not in body
    assert "e = rx_entries(t)" in text


def _host_has(feature: str) -> bool:
    import llvmlite.binding as llvm

    return f"+{feature}" in llvm.get_host_cpu_features().flatten().split(",")


@pytest.mark.skipif(platform.machine() not in ("x86_64", "AMD64"), reason="x86 assembly")
def test_float32_loops_use_full_vectors() -> None:
    """The float32 loop over rotations (tr2eul's) runs eight poses per instruction where
    the machine has AVX2: packed float32 divisions on 256-bit registers. (A 64-bit
    count in the loop made LLVM choose four lanes, on 128-bit registers, as for float64.)
    The loops over quaternions are vectorised too."""
    if not _host_has("avx2"):
        pytest.skip("this machine has no AVX2: no 256-bit float32 vectors to look for")
    text = _kernel_source.source("np.float32").replace("cache=True", "cache=False")
    mod = _kernel_source.load(text)
    R = pk.q2r(np.random.default_rng(1).normal(size=(40, 4))).astype(np.float32)
    out = np.empty(3 * len(R), np.float32)
    flat = R.reshape(-1)
    assert mod.ang_ZYZ_s(flat, len(R), out, 1e-4, True, 1e-3, False, False, 0, 1, 2, 1.0) == 0
    np.testing.assert_allclose(out.reshape(-1, 3), pk.tr2eul(R.astype(np.float64)), atol=1e-5)
    asm = mod.ang_ZYZ_s.inspect_asm(mod.ang_ZYZ_s.signatures[0])
    assert re.search(r"\bvdivps\s+[^\n]*%ymm", asm)
    # the loops over quaternions too (q2r, qqmul: packed products)
    q = np.random.default_rng(2).normal(size=(40, 4)).astype(np.float32)
    assert mod.q2r_s(q.reshape(-1), 40, np.empty(360, np.float32), 1e-30, 1e30) == 0
    assert mod.qqmul_s(q.reshape(-1), 40, q.reshape(-1), np.empty(160, np.float32)) == 0
    for loop in (mod.q2r_s, mod.qqmul_s):
        asm = loop.inspect_asm(loop.signatures[0])
        assert re.search(r"\bvmulps\s+[^\n]*%[yz]mm", asm)
