"""Plain PyTorch CPU tensors that need no gradient take the NumPy path
(``posekit.core._torch_cpu``); every other tensor takes the generic path."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import posekit as pk
from posekit.core import _generic, _torch_cpu

torch = pytest.importorskip("torch", reason="torch not installed")
pytest.importorskip("array_api_compat", reason="array-api-compat not installed")


@pytest.fixture(autouse=True)
def _route_on(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(_torch_cpu, "ENABLED", True)  # the conftest switches it off


def _no_generic(monkeypatch: pytest.MonkeyPatch) -> None:
    def refuse(*args: Any, **kwargs: Any) -> Any:
        raise AssertionError("the generic path was taken")

    monkeypatch.setattr(_generic, "generic_in", refuse)


def _rotations(n: int, dtype: Any = np.float64) -> np.ndarray:
    return pk.rand_r(np.random.default_rng(5), (n,)).astype(dtype)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_plain_tensors_take_the_numpy_path(monkeypatch: pytest.MonkeyPatch, dtype: Any) -> None:
    """Bit for bit the NumPy result, as tensors of the input's dtype, without the generic
    path (a single pose too: float32 in, float32 out)."""
    _no_generic(monkeypatch)
    R = _rotations(7, dtype)
    for f, args in [
        (pk.r2q, (R,)),
        (pk.q2r, (pk.r2q(R),)),
        (pk.qqmul, (pk.r2q(R), pk.r2q(R[::-1].copy()))),
        (pk.tr2rpy, (R,)),
        (pk.trlog, (R,)),
        (pk.tr2angvec, (R,)),
        (pk.isrot, (R,)),
        (pk.rpy2r, (np.array([0.1, -0.2, 0.3], dtype),)),
        (pk.t2r, (pk.r2t(R),)),
        (pk.trnorm, (R,)),
        (pk.homtrans, (pk.r2t(R), np.ones((7, 3), dtype))),
        (pk.qmean, (pk.r2q(R),)),
        (pk.angdist, (R, R[::-1].copy())),
    ]:
        want = f(*args)
        got = f(*(torch.from_numpy(a) for a in args))
        for w, g in zip(
            want if isinstance(want, tuple) else (want,),
            got if isinstance(got, tuple) else (got,),
            strict=True,
        ):
            assert isinstance(g, torch.Tensor), f
            w = np.asarray(w)
            if w.dtype.kind == "f":
                assert g.dtype == (torch.float32 if dtype == np.float32 else torch.float64), f
                np.testing.assert_array_equal(g.numpy(), w.astype(dtype), err_msg=str(f))
            else:
                np.testing.assert_array_equal(g.numpy(), w, err_msg=str(f))


def test_the_numpy_paths_errors(monkeypatch: pytest.MonkeyPatch) -> None:
    _no_generic(monkeypatch)
    R = _rotations(5)
    R[3, 0, 0] = 2.0
    with pytest.raises(ValueError, match=r"R: expected a rotation matrix.*\(3,\)"):
        pk.r2q(torch.from_numpy(R))
    with pytest.raises(ValueError, match=r"q: expected a non-zero quaternion"):
        pk.q2r(torch.zeros(4, 4, dtype=torch.float64))


def test_other_tensors_take_the_generic_path() -> None:
    """A gradient recorded; integers made float64 (the generic path's rule); the
    functorch wrappers of torch.func.vmap are not read as NumPy."""
    R = torch.from_numpy(_rotations(4))
    q = pk.r2q(R).requires_grad_()
    out = pk.q2r(q)
    assert out.grad_fn is not None
    out.sum().backward()
    assert q.grad is not None
    assert torch.isfinite(q.grad).all()
    assert pk.q2r(torch.tensor([1, 0, 0, 0])).dtype == torch.float64

    def probe(x: Any) -> Any:
        assert _torch_cpu._array(x, torch) is _torch_cpu._NO
        return x

    torch.func.vmap(probe)(R)


def test_not_taken_while_compiling(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(torch.compiler, "is_compiling", lambda: True)
    q = torch.from_numpy(pk.r2q(_rotations(3)))
    assert not _torch_cpu.takes((q,), {})


def test_switched_off_the_generic_path_runs(monkeypatch: pytest.MonkeyPatch) -> None:
    """``ENABLED = False`` (what the other backend tests set) really takes the generic
    path: the test above cannot pass by the NumPy path alone."""
    monkeypatch.setattr(_torch_cpu, "ENABLED", False)
    _no_generic(monkeypatch)
    with pytest.raises(AssertionError, match="generic path was taken"):
        pk.q2r(torch.from_numpy(pk.r2q(_rotations(3))))
