"""Rotation vectors of any finite norm on every array library: the generic path rescales
ω by a power of two where |ω|² leaves the float range (GenericOps.scale_free), as NumPy
does, so trexp, trjacl and trjacr match NumPy to rounding for |ω| from the smallest
subnormal to 1e308 (float32: its own range), under jax.jit too (no branch on values)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import posekit as pk


def _vectors(dtype: Any, n: int = 64) -> np.ndarray:
    """Random directions with norms log-uniform over the whole range, and the ends."""
    rng = np.random.default_rng(2026)
    info = np.finfo(dtype)
    lo, hi = np.log2(float(info.smallest_subnormal)), np.log2(float(info.max)) - 1.0
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    w = d * np.exp2(rng.uniform(lo, hi, size=(n, 1)))
    ends = [
        [float(info.smallest_subnormal), 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [float(info.max) / 2, float(info.max) / 4, -float(info.max) / 2],
        [np.sqrt(float(info.max)) * 2, 0.0, 1.0],  # |ω|² just overflows
        [np.sqrt(float(info.smallest_normal)) / 2, 0.0, 0.0],  # |ω|² subnormal
        [0.3, -0.2, 0.1],
    ]
    return np.vstack([w, ends]).astype(dtype)


def _close(got: np.ndarray, want: np.ndarray, w: np.ndarray, dtype: Any) -> None:
    """Equal to rounding: each matrix relative to max(1, its largest entry), as its
    entries are sums of terms of that size, and to the rounding of θ = |ω| itself (an
    ulp of θ turns the rotation by θ eps: libraries that fuse ``a * a + b``, as XLA
    does, or order a sum otherwise give θ to an ulp, not bit for bit; beyond ~1e16 the
    angle means no more than that float). Under jax.jit XLA on the CPU flushes subnormal
    results to zero: an absolute error below the smallest normal."""
    eps = float(np.finfo(dtype).eps)
    assert got.shape == want.shape
    assert np.isfinite(got).all()
    size = np.abs(want).max(axis=(-2, -1))
    om = w[..., -3:].astype(np.float64)
    big = np.maximum(np.abs(om).max(axis=-1), np.finfo(np.float64).tiny)
    theta = big * np.linalg.norm(om / big[..., None], axis=-1)  # |ω| without overflow
    err = np.abs(got - want).max(axis=(-2, -1)) / np.maximum(1.0, size)
    bound = 16 * eps * np.maximum(1.0, theta)
    assert (err <= bound).all(), (err / bound).max()


def _axis_fixed(got: np.ndarray, w: np.ndarray, dtype: Any) -> None:
    """exp([ω]x) and both Jacobians (and their inverses) leave the axis n = ω / |ω| fixed:
    ``X n = n`` to rounding at every finite |ω|, whatever the angle's last bit."""
    eps = float(np.finfo(dtype).eps)
    om = w[..., -3:].astype(np.float64)
    big = np.abs(om).max(axis=-1, keepdims=True)
    keep = big[..., 0] > 0.0
    n = om[keep] / big[keep]
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    block = got[keep][..., -3:, -3:].astype(np.float64)
    if got.shape[-1] == 4:
        block = got[keep][..., :3, :3].astype(np.float64)
    Xn = np.einsum("...ij,...j->...i", block, n)
    size = np.maximum(1.0, np.abs(block).max(axis=(-2, -1)))
    assert (np.abs(Xn - n).max(axis=-1) <= 16 * eps * size).all()


CASES = {
    "trexp": lambda x: pk.trexp(x),
    "trexp-skew": lambda x: pk.trexp(pk.skew(x)),
    "trexp-twist": lambda x: pk.trexp(x),
    "trjacl": lambda x: pk.trjacl(x),
    "trjacr": lambda x: pk.trjacr(x),
    "trjacl-inv": lambda x: pk.trjacl(x, inv=True),
    "trjacl-twist": lambda x: pk.trjacl(x),
    "trjacr-twist": lambda x: pk.trjacr(x),
}


@pytest.mark.parametrize("case", CASES)
def test_any_finite_norm_matches_numpy(xp: Any, case: str) -> None:
    w = _vectors(xp.np_dtype)
    if case.endswith("twist"):
        w = np.concatenate([np.ones_like(w), w], axis=-1)
    if case == "trexp-skew":
        # skew's own check compares |S + Sᵀ| to |S|: away from the top of the range
        w = w[np.abs(w).max(axis=-1) < 0.01 * float(np.finfo(xp.np_dtype).max)]
    f = CASES[case]
    want = f(w)
    finite = np.isfinite(want).all(axis=tuple(range(1, want.ndim)))
    assert finite.all(), np.flatnonzero(~finite)
    got = xp.numpy(xp.call(f, xp.asarray(w)))
    _close(got, want, w, xp.np_dtype)
    _axis_fixed(got, w, xp.np_dtype)


def test_so3_exp_takes_huge_vectors(xp: Any) -> None:
    if xp.jit:
        pytest.skip("the classes are tested under jit in tests/test_classes_backends.py")
    w = _vectors(xp.np_dtype)
    got = pk.SO3.Exp(xp.asarray(w))
    _close(xp.numpy(got.A), pk.SO3.Exp(w).A, w, xp.np_dtype)


def test_torch_gradients_are_correct_at_ordinary_points() -> None:
    torch = pytest.importorskip("torch")
    pytest.importorskip("array_api_compat")
    rng = np.random.default_rng(7)
    w = np.vstack([rng.normal(size=(4, 3)), [[0.0, 0.0, 0.0], [1e-9, 0.0, 0.0]]])
    x = torch.tensor(w, requires_grad=True)
    for f in (pk.trexp, pk.trjacl, lambda v: pk.trjacr(v, inv=True)):
        assert torch.autograd.gradcheck(f, (x[:4],))
        (g,) = torch.autograd.grad(f(x).sum(), x)
        assert torch.isfinite(g).all()
    # at a rescaled (huge) point the gradient is finite
    big = torch.tensor([[3e200, -1e200, 2e199]], dtype=torch.float64, requires_grad=True)
    (g,) = torch.autograd.grad(pk.trexp(big)[..., 0, 1].sum(), big)
    assert torch.isfinite(g).all()
