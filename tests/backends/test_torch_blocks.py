"""PyTorch's eager fast path: long batches in blocks, matrices laid out component-first.

``generic_blocks`` (in ``posekit.core._generic``) runs long flat CPU batches in blocks of
``TORCH_BLOCK`` poses, writing each block's result straight into the output (or, under
autograd, concatenating); ``planar`` lays matrix inputs out component-first. Both must be
invisible: the same values as one unblocked call to a few ulp (PyTorch's vectorised and
scalar kernels of atan2, sqrt, ... round differently, and which one an entry meets depends
on the layout and on its place in the block), the same gradients, and
errors that name the batch index in the whole input. The block size and the planar
threshold are lowered here so that small batches take those paths.
"""

from __future__ import annotations

import numpy as np
import pytest

import posekit as pk
from posekit.core import _generic

torch = pytest.importorskip("torch", reason="torch is not installed")
pytest.importorskip("array_api_compat", reason="array-api-compat is not installed")

N = 1000  # > 2 blocks of 64 and not a multiple of 64: the last block is short


@pytest.fixture
def small_blocks(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(_generic, "TORCH_BLOCK", 64)
    monkeypatch.setattr(_generic, "PLANAR_MIN", 1)


def _rotations(n: int, dtype: object = torch.float64) -> object:
    R = pk.rand_r(0, (n,))  # seeded
    # the hard cases in among the random ones: identity, 180 degrees, near gimbal lock
    R[0] = np.eye(3)
    R[1] = pk.rotx(np.pi)
    R[2] = pk.angvec2r(np.pi, [1.0, 2.0, 3.0])
    R[3] = pk.rpy2r(0.1, np.pi / 2 - 1e-12, 0.3, order="zyx")
    return torch.from_numpy(R).to(dtype)


def _unblocked(monkeypatch: pytest.MonkeyPatch, f: object, *args: object) -> object:
    with monkeypatch.context() as m:
        m.setattr(_generic, "TORCH_BLOCK", 10**9)
        m.setattr(_generic, "PLANAR_MIN", 10**9)
        return f(*args)  # type: ignore[operator]


CASES = {
    "r2q": lambda R, q, w: pk.r2q(R),
    "r2q unchecked": lambda R, q, w: pk.r2q(R, check=False),
    "q2r": lambda R, q, w: pk.q2r(q),
    "q2tr": lambda R, q, w: pk.q2tr(q),
    "qqmul": lambda R, q, w: pk.qqmul(q, q.flip(0)),
    "qqmul broadcast": lambda R, q, w: pk.qqmul(q, q[7]),
    "qvmul": lambda R, q, w: pk.qvmul(q, w),
    "trexp": lambda R, q, w: pk.trexp(w),
    "trlog": lambda R, q, w: pk.trlog(R, twist=True),
    "tr2rpy": lambda R, q, w: pk.tr2rpy(R, order="zyx"),
    "tr2eul": lambda R, q, w: pk.tr2eul(R),
    "tr2angvec": lambda R, q, w: pk.tr2angvec(R),
    "homtrans": lambda R, q, w: pk.homtrans(pk.r2t(R), w),
    "trinv": lambda R, q, w: pk.trinv(pk.r2t(R)),
}


@pytest.mark.parametrize("dtype", [torch.float64, torch.float32], ids=["f64", "f32"])
@pytest.mark.parametrize("case", list(CASES))
def test_blocks_equal_one_call(
    case: str, dtype: object, small_blocks: None, monkeypatch: pytest.MonkeyPatch
) -> None:
    R = _rotations(N, dtype)
    q = pk.r2q(R)
    w = pk.trlog(R, twist=True) * 0.9
    got = CASES[case](R, q, w)
    want = _unblocked(monkeypatch, CASES[case], R, q, w)
    for g, e in zip(
        got if isinstance(got, tuple) else (got,),
        want if isinstance(want, tuple) else (want,),
        strict=True,
    ):
        assert type(g) is torch.Tensor
        assert g.dtype == dtype
        assert g.is_contiguous()
        tol = 2e-15 if dtype == torch.float64 else 2e-6
        torch.testing.assert_close(g, e, rtol=0, atol=tol)


def test_blocks_match_numpy(small_blocks: None) -> None:
    R = _rotations(N)
    np.testing.assert_allclose(pk.r2q(R).numpy(), pk.r2q(R.numpy()), rtol=0, atol=4e-16)
    np.testing.assert_allclose(
        pk.trlog(R, twist=True).numpy(), pk.trlog(R.numpy(), twist=True), rtol=0, atol=2e-15
    )


@pytest.mark.parametrize("case", ["r2q", "q2r", "trexp", "trlog", "qqmul"])
def test_blocks_under_autograd(
    case: str, small_blocks: None, monkeypatch: pytest.MonkeyPatch
) -> None:
    R = _rotations(N)
    q = pk.r2q(R)
    w = pk.trlog(R, twist=True) * 0.9
    x = {"r2q": R, "trlog": R, "q2r": q, "qqmul": q, "trexp": w}[case].clone().requires_grad_()

    def f(x: object) -> object:
        a = {"r2q": (x, q, w), "trlog": (x, q, w), "q2r": (R, x, w), "qqmul": (R, x, w)}
        return CASES[case](*a.get(case, (R, q, x)))

    weights = torch.linspace(-1.0, 2.0, 9)
    (g,) = torch.autograd.grad(
        (f(x).reshape(N, -1) * weights[: f(x).reshape(N, -1).shape[1]]).sum(), x
    )
    x2 = x.detach().clone().requires_grad_()
    out = _unblocked(monkeypatch, f, x2)
    (g2,) = torch.autograd.grad(
        (out.reshape(N, -1) * weights[: out.reshape(N, -1).shape[1]]).sum(), x2
    )
    assert torch.isfinite(g).all()
    torch.testing.assert_close(g, g2, rtol=0, atol=1e-12)


def test_block_errors_name_the_whole_batch_index(small_blocks: None) -> None:
    R = _rotations(N)
    R[777] = torch.diag(torch.tensor([1.0, 1.0, -1.0], dtype=torch.float64))
    with pytest.raises(ValueError, match=r"R: expected a rotation matrix.*batch index \(777,\)"):
        pk.r2q(R)
    R[777] = float("nan")
    with pytest.raises(ValueError, match=r"R: expected finite numbers.*batch index \(777,\)"):
        pk.r2q(R)
    q = pk.r2q(_rotations(N))
    q[901] = 0.0
    with pytest.raises(ValueError, match=r"q: expected a non-zero quaternion.*\(901,\)"):
        pk.q2r(q)


def test_planar_keeps_shape_and_values() -> None:
    a = torch.arange(2 * 600 * 9, dtype=torch.float64).reshape(2, 600, 3, 3)
    p = _generic.planar(a, 2)
    assert p.shape == a.shape
    assert torch.equal(p, a)
    assert p[..., 1, 2].is_contiguous()
    assert _generic.planar(p, 2) is p  # already planar: no second copy
    small = a[0, :10]
    assert _generic.planar(small, 2) is small  # below PLANAR_MIN: unchanged


def test_concurrent_calls_never_share_a_destination(small_blocks: None) -> None:
    """Blocks write into their own call's output, also with calls in several threads at
    once (the destination of a block is per thread)."""
    from concurrent.futures import ThreadPoolExecutor

    qs = [pk.r2q(_rotations(4 * N)) * (k + 1.0) for k in range(4)]
    want = [pk.q2r(q) for q in qs]
    with ThreadPoolExecutor(max_workers=4) as pool:
        for _ in range(20):
            got = list(pool.map(pk.q2r, qs))
            for g, w in zip(got, want, strict=True):
                torch.testing.assert_close(g, w, rtol=0, atol=2e-15)
