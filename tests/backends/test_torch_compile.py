"""The core conversions under ``torch.compile``: the compiled function gives the eager
values and gradients, as one graph (``fullgraph=True``), and follows the traced rule for
value checks (NaN in the poses a check refused, where an eager call raises).

Inductor compiles take seconds each, so most cases use the ``aot_eager`` backend (Dynamo's
graph capture and AOTAutograd's forward and backward graphs, without code generation) or
``eager`` (graph capture only); a few run the default ``inductor`` backend end to end.
``dynamic=False`` throughout, and ``torch._dynamo.reset()`` before each case, so that no
case meets the recompile limit of another.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import posekit as pk

torch = pytest.importorskip("torch", reason="torch not installed")
pytest.importorskip("array_api_compat", reason="array-api-compat not installed")

# Dynamo warns that it traces through array-api-compat's lru_cache'd type tests.
pytestmark = pytest.mark.filterwarnings("ignore:Dynamo detected a call to a `functools.lru_cache`")

RNG = np.random.default_rng(20261215)
N = 4


def _rotations() -> np.ndarray:
    w = RNG.normal(size=(N, 3))
    w[0] = 0.0  # the identity
    w[1] = [np.pi, 0.0, 0.0]  # a half turn
    return w


W = _rotations()
XI = np.concatenate([RNG.normal(size=(N, 3)), W], axis=-1)
R = pk.trexp(W)
T, T2 = pk.trexp(XI), pk.trexp(RNG.normal(size=(N, 6)))
Q, Q2 = pk.r2q(R), pk.r2q(pk.trexp(RNG.normal(size=(N, 3))))
P = RNG.normal(size=(N, 3))
ANGLES = RNG.normal(size=(N, 3))
ANGLES[2, 1] = np.pi / 2  # gimbal lock of rpy2r's inverse
S = np.array([0.0, 0.3, 0.7, 1.0])

#: name: (function, NumPy inputs with a leading batch axis of N)
CASES: dict[str, tuple[Callable[..., Any], tuple[np.ndarray, ...]]] = {
    "r2q": (pk.r2q, (R,)),
    "q2r": (pk.q2r, (Q,)),
    "qqmul": (pk.qqmul, (Q, Q2)),
    "qvmul": (pk.qvmul, (Q, P)),
    "qinv": (pk.qinv, (Q,)),
    "qunit": (pk.qunit, (2.0 * Q2,)),
    "qslerp": (pk.qslerp, (Q, Q2, S)),
    "trexp-se3": (pk.trexp, (XI,)),
    "trexp-so3": (pk.trexp, (W,)),
    "trlog-se3": (pk.trlog, (T,)),
    "trlog-so3": (pk.trlog, (R,)),
    "tr2rpy": (pk.tr2rpy, (R,)),
    "rpy2r": (pk.rpy2r, (ANGLES,)),
    "tr2eul": (pk.tr2eul, (R,)),
    "eul2r": (pk.eul2r, (ANGLES,)),
    "tr2angvec": (pk.tr2angvec, (R,)),
    "angvec2r": (pk.angvec2r, (S + 0.5, P)),
    "trinv": (pk.trinv, (T,)),
    "homtrans": (pk.homtrans, (T, P)),
    "trnorm": (pk.trnorm, (R + 1e-3,)),
    "trinterp": (pk.trinterp, (T, T2, S)),
}


@pytest.fixture(autouse=True)
def _fresh_dynamo() -> Any:
    torch._dynamo.reset()
    yield
    torch._dynamo.reset()


def _tensors(arrays: tuple[np.ndarray, ...], dtype: Any, single: bool, grad: bool) -> list[Any]:
    out = []
    for a in arrays:
        t = torch.tensor(a[1] if single else a, dtype=dtype)
        out.append(t.requires_grad_(grad))
    return out


def _outputs(r: Any) -> tuple[Any, ...]:
    return r if isinstance(r, tuple) else (r,)


def _check_values(got: Any, want: Any, dtype: Any) -> None:
    tol = 1e-5 if dtype == torch.float32 else 1e-12
    got, want = _outputs(got), _outputs(want)
    assert len(got) == len(want)
    for g, w in zip(got, want, strict=True):
        assert type(g) is torch.Tensor  # assert_close checks dtype and shape
        torch.testing.assert_close(g, w, atol=tol, rtol=tol, equal_nan=False)


def _grads(f: Callable[..., Any], xs: list[Any]) -> tuple[Any, ...]:
    """The gradient of a fixed random weighting of every output of ``f(*xs)``."""
    outs = _outputs(f(*xs))
    w = np.random.default_rng(7)
    loss = sum((o * torch.tensor(w.normal(size=o.shape), dtype=o.dtype)).sum() for o in outs)
    return torch.autograd.grad(loss, xs)


@pytest.mark.parametrize("name", list(CASES))
def test_compiled_values_and_gradients(name: str) -> None:
    """float64 batches through AOTAutograd, as one graph: eager values and gradients."""
    f, arrays = CASES[name]
    xs = _tensors(arrays, torch.float64, single=False, grad=True)
    g = torch.compile(f, backend="aot_eager", fullgraph=True, dynamic=False)
    _check_values(g(*xs), f(*xs), torch.float64)
    for a, b in zip(_grads(g, xs), _grads(f, xs), strict=True):
        assert bool(torch.isfinite(b).all()), name
        torch.testing.assert_close(a, b, atol=1e-12, rtol=1e-10)


@pytest.mark.parametrize("name", list(CASES))
def test_compiled_single_float32(name: str) -> None:
    """A single float32 pose (no batch axis) as one graph: the eager values."""
    f, arrays = CASES[name]
    xs = _tensors(arrays, torch.float32, single=True, grad=False)
    g = torch.compile(f, backend="eager", fullgraph=True, dynamic=False)
    _check_values(g(*xs), f(*xs), torch.float32)


@pytest.mark.filterwarnings("ignore::DeprecationWarning:torch")  # inductor's own imports
@pytest.mark.parametrize("name", ["q2r", "qqmul"])
def test_inductor_values_and_gradients(name: str) -> None:
    """The default backend, generated code included, float32: eager values and gradients."""
    f, arrays = CASES[name]
    xs = _tensors(arrays, torch.float32, single=False, grad=True)
    g = torch.compile(f, fullgraph=True, dynamic=False)
    _check_values(g(*xs), f(*xs), torch.float32)
    for a, b in zip(_grads(g, xs), _grads(f, xs), strict=True):
        torch.testing.assert_close(a, b, atol=1e-5, rtol=1e-5)


def _bad_rotations() -> Any:
    """R with pose 1 scaled (not a rotation) and pose 2 NaN."""
    bad = R.copy()
    bad[1] *= 2.0
    bad[2, 0, 0] = np.nan
    return torch.tensor(bad)


@pytest.mark.parametrize("f", [pk.r2q, pk.tr2rpy, pk.trlog])
def test_traced_checks_give_nan(f: Callable[..., Any]) -> None:
    """Under compile a refused pose gives NaN in its outputs only; eager calls raise."""
    bad = _bad_rotations()
    with pytest.raises(ValueError, match=r"expected a rotation matrix.*batch index \(1,\)"):
        f(bad[:2])
    with pytest.raises(ValueError, match="expected finite numbers"):
        f(bad[2])
    got = torch.compile(f, backend="eager", fullgraph=True, dynamic=False)(bad)
    assert bool(torch.isnan(got[1:3]).all())
    good = [0, 3]
    torch.testing.assert_close(got[good], f(bad[good]), atol=1e-12, rtol=0.0)


def test_traced_check_false_skips_the_check() -> None:
    """``check=False`` under compile: no NaN, the eager unchecked values."""
    bad = _bad_rotations()[:2]
    g = torch.compile(lambda m: pk.r2q(m, check=False), backend="eager", fullgraph=True)
    got = g(bad)
    assert bool(torch.isfinite(got).all())
    torch.testing.assert_close(got, pk.r2q(bad, check=False), atol=1e-12, rtol=0.0)


@pytest.mark.parametrize("name", ["trlog-se3", "trinterp"])  # the three checks with a tolerance
def test_dynamic_shapes(name: str) -> None:
    """``dynamic=True`` (symbolic shapes, and numbers Dynamo may hold as symbols: the
    checked readers' messages must not format a symbolic tolerance): one graph for two
    batch sizes, the eager values."""
    f, arrays = CASES[name]
    g = torch.compile(f, backend="eager", fullgraph=True, dynamic=True)
    for n in (N, 2):
        xs = [x[:n] for x in _tensors(arrays, torch.float64, single=False, grad=False)]
        _check_values(g(*xs), f(*xs), torch.float64)
