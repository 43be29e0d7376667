"""The ``xp`` fixture: one array library (and dtype, and jit or eager) per parameter.

Each parameter is a :class:`Backend` that turns NumPy test data into that library's
arrays, calls a posekit function (under ``jax.jit`` for ``jax-jit``), checks the kind,
dtype and device of what comes back and turns it into NumPy for the comparison with
posekit's NumPy result. A library that is not installed is skipped, saying so; CuPy is
skipped without a GPU.

Plain CPU tensors that need no gradient take the NumPy path (``posekit.core._torch_cpu``):
``torch-f32`` and ``torch-f64`` switch that off, so that these tests run the generic path
on eager PyTorch, as every test in this directory does unless it takes the
``torch-numpy-*`` parameters (the route users get by default).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest


class Backend:
    """One array library at one dtype; ``jit`` for calls traced by ``jax.jit``."""

    def __init__(self, name: str, xp: Any, dtype: Any, jit: bool = False) -> None:
        self.name, self.xp, self.dtype, self.jit = name, xp, dtype, jit
        self.np_dtype = np.float32 if "32" in str(dtype) else np.float64

    def __repr__(self) -> str:
        return self.name

    def asarray(self, a: Any) -> Any:
        if self.name == "numpy":
            return np.asarray(a, dtype=self.np_dtype)
        return self.xp.asarray(np.asarray(a, dtype=self.np_dtype), dtype=self.dtype)

    def call(self, f: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
        if not self.jit:
            return f(*args, **kwargs)
        import jax

        static = {i: a for i, a in enumerate(args) if isinstance(a, str)}
        arrays = [a for a in args if not isinstance(a, str)]

        def traced(*xs: Any) -> Any:
            it = iter(xs)
            return f(*(static[i] if i in static else next(it) for i in range(len(args))), **kwargs)

        return jax.jit(traced)(*arrays)

    def numpy(self, x: Any) -> np.ndarray:
        """``x`` as NumPy, after checking it is this library's array, dtype and device."""
        if self.name == "numpy":
            assert type(x) is np.ndarray or isinstance(x, np.floating), type(x)
        else:
            from array_api_compat import array_namespace, device

            assert not isinstance(x, np.ndarray), f"{self.name} call returned NumPy"
            assert array_namespace(x) is array_namespace(self.asarray(0.0)), type(x)
            assert device(x) == device(self.asarray(0.0))
        assert x.dtype == self.dtype or (self.name == "numpy" and x.dtype == self.np_dtype)
        if self.name.startswith("torch"):
            return x.detach().cpu().numpy()
        if self.name == "cupy":
            return x.get()
        return np.asarray(x)


def _make(name: str) -> Backend:
    if name == "numpy":
        return Backend(name, np, np.float64)
    if name == "array-api-strict":
        xp = pytest.importorskip("array_api_strict", reason="array-api-strict not installed")
        pytest.importorskip("array_api_compat", reason="array-api-compat not installed")
        return Backend(name, xp, xp.float64)
    if name.startswith("jax"):
        jax = pytest.importorskip("jax", reason="jax not installed")
        pytest.importorskip("array_api_compat", reason="array-api-compat not installed")
        jax.config.update("jax_enable_x64", True)
        import jax.numpy as jnp

        dtype = jnp.float32 if name.endswith("32") else jnp.float64
        return Backend(name, jnp, dtype, jit="jit" in name)
    if name.startswith("torch"):
        torch = pytest.importorskip("torch", reason="torch not installed")
        pytest.importorskip("array_api_compat", reason="array-api-compat not installed")
        return Backend(name, torch, torch.float32 if name.endswith("32") else torch.float64)
    cupy = pytest.importorskip("cupy", reason="cupy not installed")
    try:
        if cupy.cuda.runtime.getDeviceCount() < 1:
            raise RuntimeError("no device")
    except Exception as exc:
        pytest.skip(f"cupy: no usable GPU ({exc})")
    return Backend(name, cupy, cupy.float64)


BACKENDS = (
    "numpy",
    "array-api-strict",
    "jax",
    "jax-jit",
    "jax-f32",
    "torch-f32",
    "torch-f64",
    "torch-numpy-f32",
    "torch-numpy-f64",
    "cupy",
)


@pytest.fixture(params=BACKENDS)
def xp(request: pytest.FixtureRequest) -> Backend:
    """The array library under test (see :class:`Backend`)."""
    return _make(request.param)


@pytest.fixture(autouse=True)
def _torch_route(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> None:
    """The NumPy path for plain CPU tensors only with a ``torch-numpy-*`` parameter."""
    from posekit.core import _torch_cpu

    param = getattr(getattr(request.node, "callspec", None), "params", {}).get("xp", "")
    monkeypatch.setattr(_torch_cpu, "ENABLED", str(param).startswith("torch-numpy"))
