"""One framework's measures, in a process of its own (``python -m benchmarks.backends_measure``).

``speed``: for each dtype and operation, every column of the framework is checked against
posekit's NumPy result on the same N random rotations, then the correct ones are timed
together in interleaved rounds (the minimum is kept: ns per pose). ``accuracy``: values and
Jacobians at the points of backends_points.py, eager and (JAX) under ``jax.jit``.

The parent (backends.py) sets the environment before this process imports anything:
``SCIPY_ARRAY_API=1``, ``XLA_FLAGS`` for one XLA thread, ``OMP_NUM_THREADS=1``. Results are
written as JSON to ``--out``.
"""

from __future__ import annotations

import argparse
import json
import math
import warnings
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from . import backends_points as bp
from .backends_libs import ACCURACY_OPS, ARGS, BY_KEY, LIBS, SPEED_OPS, Lib, Op, missing
from .timing import calibrate

SEED = 20241215
DTYPES = ("float32", "float64")
#: Largest deviation from posekit's NumPy result that passes the check before timing.
TOLERANCE = {"float32": 1e-4, "float64": 1e-9}


class Framework:
    """Conversions to and from one framework's arrays, and its synchronisation."""

    def __init__(self, name: str) -> None:
        self.name = name
        self.jit = True  # JAX: also measure under jax.jit
        if name == "torch":
            import torch

            torch.set_num_threads(1)
            self.array_type: Any = torch.Tensor
            self.xp: Any = torch
        elif name == "jax":
            import jax

            jax.config.update("jax_enable_x64", True)
            self.array_type = jax.Array
            self.xp = jax.numpy
        else:
            self.array_type, self.xp = np.ndarray, np

    def put(self, a: np.ndarray, dtype: str) -> Any:
        a = np.ascontiguousarray(a, dtype=dtype)
        if self.name == "torch":
            return self.xp.from_numpy(a)
        return self.xp.asarray(a)

    def get(self, x: Any) -> np.ndarray:
        if hasattr(x, "detach"):
            x = x.detach()
        return np.asarray(x, dtype=float)

    def sync(self, x: Any) -> Any:
        if self.name == "jax":
            import jax

            return jax.block_until_ready(x)
        return x

    def owned(self, lib: Lib, result: Any) -> None:
        """A result must be the framework's array, not a NumPy copy of it."""
        if not isinstance(result, self.array_type):
            kind = f"{type(result).__module__}.{type(result).__name__}"
            raise TypeError(f"returns {kind} for a {self.name} input")


def _describe(exc: BaseException) -> str:
    text = f"{type(exc).__name__}: {exc}".replace("\n", " ")
    return text if len(text) <= 200 else text[:197] + "..."


def _status(lib: Lib, text: str) -> str:
    if lib.key.startswith("posekit"):
        return f"posekit: not yet available on {lib.framework} ({text})"
    return text


def random_inputs(rng: np.random.Generator, n: int) -> dict[str, np.ndarray]:
    """N random rotations as matrices, quaternions (s >= 0), a second quaternion and
    rotation vectors (angles below π), float64, built here (not by posekit)."""
    q = rng.standard_normal((n, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    q *= np.where(q[:, :1] < 0, -1.0, 1.0)
    q2 = rng.standard_normal((n, 4))
    q2 /= np.linalg.norm(q2, axis=-1, keepdims=True)
    s, x, y, z = q.T
    R = np.stack(
        [
            1 - 2 * (y * y + z * z), 2 * (x * y - s * z), 2 * (x * z + s * y),
            2 * (x * y + s * z), 1 - 2 * (x * x + z * z), 2 * (y * z - s * x),
            2 * (x * z - s * y), 2 * (y * z + s * x), 1 - 2 * (x * x + y * y),
        ],
        axis=-1,
    ).reshape(n, 3, 3)  # fmt: skip
    axis = rng.standard_normal((n, 3))
    axis /= np.linalg.norm(axis, axis=-1, keepdims=True)
    rv = axis * rng.uniform(0.0, 3.0, (n, 1))
    return {"R": R, "q": q, "q2": q2, "rv": rv}


def deviation(op: str, ref: np.ndarray, got: np.ndarray) -> float:
    if ref.shape != got.shape:
        return math.inf
    d = np.abs(got - ref)
    if op in ("m2q", "qmul"):
        d = np.minimum(d.max(axis=-1), np.abs(got + ref).max(axis=-1))
    return float(np.max(np.where(np.isnan(d), np.inf, d))) if d.size else 0.0


# -- speed ------------------------------------------------------------------------------


def _prepare(fw: Framework, lib: Lib, op: Op, args: tuple[Any, ...]) -> Callable[[], Any]:
    """The timed call, compiled (JAX jit) and run once."""
    pre = op.pre(*args)
    call = op.call
    if lib.jit:
        import jax

        call = jax.jit(call)
    fn = (lambda: fw.sync(call(*pre))) if fw.name == "jax" else (lambda: call(*pre))
    return fn


def _libs(framework: str, keys: Sequence[str] | None) -> list[Lib]:
    # posekit on NumPy, the reference column, runs beside the torch columns
    frameworks = (framework, "numpy") if framework == "torch" else (framework,)
    return [
        lib for lib in LIBS if lib.framework in frameworks and (keys is None or lib.key in keys)
    ]


def speed(
    framework: str, n: int, rounds: int, target: float, keys: Sequence[str] | None = None
) -> list[dict[str, Any]]:
    fw = Framework(framework)
    data = random_inputs(np.random.default_rng(SEED), n)
    libs = [lib for lib in _libs(framework, keys) if lib.timed]
    out: list[dict[str, Any]] = []
    posekit_np = BY_KEY["posekit.numpy"].ops()
    refs = {op: posekit_np[op].full(*(data[a] for a in ARGS[op])) for op in SPEED_OPS}
    for dtype in DTYPES:
        for opname in SPEED_OPS:
            out += _speed_case(fw, libs, opname, dtype, data, refs[opname], rounds, target)
    return out


def _speed_case(
    fw: Framework,
    libs: list[Lib],
    opname: str,
    dtype: str,
    data: dict[str, np.ndarray],
    ref: np.ndarray,
    rounds: int,
    target: float,
) -> list[dict[str, Any]]:
    rows, fns = [], []
    for lib in libs:
        row: dict[str, Any] = {"lib": lib.key, "op": opname, "dtype": dtype, "status": "ok"}
        rows.append(row)
        why = missing(lib)
        if why is not None:
            row.update(status="not installed", detail=why)
            continue
        local = fw if lib.framework == fw.name else Framework("numpy")
        try:
            op = lib.ops()[opname]
            row["call"] = op.text
            fn = _prepare(local, lib, op, tuple(local.put(data[a], dtype) for a in ARGS[opname]))
            result = fn()
            local.owned(lib, result)
            err = deviation(opname, ref, local.get(op.post(result)))
        except Exception as exc:
            row.update(status="error", detail=_status(lib, _describe(exc)))
            continue
        row["error"] = err
        if not err <= TOLERANCE[dtype]:
            row.update(status="wrong", detail=f"max deviation {err:.1e} from posekit on NumPy")
            continue
        fns.append((row, fn))
    numbers = [calibrate(fn, target) for _, fn in fns]
    for r in range(rounds):
        for j in range(len(fns)):
            i = (j + r) % len(fns)
            row, fn = fns[i]
            t = _timed(fn, numbers[i])
            row["ns"] = min(row.get("ns", math.inf), t / len(next(iter(data.values()))) * 1e9)
    return rows


def _timed(fn: Callable[[], Any], number: int) -> float:
    import timeit

    return timeit.Timer(fn).timeit(number) / number


# -- accuracy and gradients --------------------------------------------------------------


def _tangent(xp: Any, kind: str, x0: Any, d: Any) -> Any:
    """The input moved by ``δ`` along the group (first order exact at δ = 0)."""
    if kind == "rv":
        return x0 + d
    zero = d[0] * 0
    if kind == "q":
        one = zero + 1
        s, v = x0[0], x0[1:]
        w = xp.stack([one, d[0] / 2, d[1] / 2, d[2] / 2], 0)
        return xp.stack(
            [
                s * w[0] - v[0] * w[1] - v[1] * w[2] - v[2] * w[3],
                s * w[1] + v[0] * w[0] + v[1] * w[3] - v[2] * w[2],
                s * w[2] - v[0] * w[3] + v[1] * w[0] + v[2] * w[1],
                s * w[3] + v[0] * w[2] - v[1] * w[1] + v[2] * w[0],
            ],
            0,
        )
    S = xp.stack(
        [
            xp.stack([zero, -d[2], d[1]], 0),
            xp.stack([d[2], zero, -d[0]], 0),
            xp.stack([-d[1], d[0], zero], 0),
        ],
        0,
    )
    eye = xp.eye(3, dtype=x0.dtype)
    return x0 @ (eye + S + S @ S / 2)


KIND = {"m2q": "R", "q2m": "q", "exp": "rv", "log": "R", "rpy": "R"}


def _input(op: str, p: bp.Point) -> np.ndarray:
    return {"R": p.R, "q": p.q, "rv": p.rv}[KIND[op]]


def _jacobians(fw: Framework, lib: Lib, f: Callable[[Any], Any], x0: Any, kind: str) -> dict:
    """Reverse-mode Jacobian along the tangent, per mode (eager; jit for JAX)."""
    d0 = fw.xp.zeros(3, dtype=x0.dtype)

    def g(d: Any) -> Any:
        return f(_tangent(fw.xp, kind, x0, d)[None]).reshape(-1)

    out: dict[str, Any] = {}
    if fw.name == "torch":
        import torch

        out["eager"] = lambda: torch.autograd.functional.jacobian(g, d0)
    else:
        import jax

        out["eager"] = lambda: jax.jacrev(g)(d0)
        if fw.jit:
            out["jit"] = lambda: jax.jit(jax.jacrev(g))(d0)
    return out


def _accuracy_row(
    fw: Framework, lib: Lib, op: Op, opname: str, p: bp.Point, dtype: str
) -> list[dict[str, Any]]:
    rows = []
    x0 = fw.put(_input(opname, p), dtype)
    modes: dict[str, Callable[[Any], Any]] = {"eager": op.full}
    if fw.name == "jax" and fw.jit:
        import jax

        modes["jit"] = jax.jit(op.full)
    for mode, f in modes.items():
        row: dict[str, Any] = {"lib": lib.key, "op": opname, "point": p.label, "call": op.text}
        row.update(dtype=dtype, mode=mode, status="ok")
        rows.append(row)
        try:
            result = f(x0[None])
            fw.owned(lib, result)
            got = fw.get(result).reshape(-1)
            row["value"] = bp.value_error(opname, p, got)
            if opname == "rpy":
                row["angles"] = bp.angle_error(p, got)
        except Exception as exc:
            row.update(status="error", detail=_status(lib, _describe(exc)))
            continue
        _gradient(fw, lib, op, opname, p, x0, got, mode, row)
    return rows


def _gradient(
    fw: Framework,
    lib: Lib,
    op: Op,
    opname: str,
    p: bp.Point,
    x0: Any,
    got: np.ndarray,
    mode: str,
    row: dict[str, Any],
) -> None:
    try:
        J = fw.get(_jacobians(fw, lib, op.full, x0, KIND[opname])[mode]())
    except Exception as exc:
        row["grad_detail"] = _describe(exc)
        return
    row["grad_finite"] = bool(np.isfinite(J).all())
    row["grad_max"] = float(np.max(np.abs(np.where(np.isfinite(J), J, 0.0))))
    ref = bp.jacobian(opname, p, got)
    if ref is not None and row["grad_finite"]:
        scale = max(1.0, float(np.abs(ref).max()))
        row["grad_err"] = float(np.abs(J - ref).max()) / scale


def accuracy(
    framework: str, keys: Sequence[str] | None = None, quick: bool = False
) -> list[dict[str, Any]]:
    """Rows per library, operation, dtype, point and mode; ``quick``: float64 and eager only."""
    fw = Framework(framework)
    fw.jit = not quick
    out: list[dict[str, Any]] = []
    pts = bp.points()
    dtypes = ("float64",) if quick else DTYPES
    for lib in _libs(framework, keys):
        if lib.framework != framework or not lib.accuracy:
            continue
        why = missing(lib)
        if why is not None:
            out.append({"lib": lib.key, "status": "not installed", "detail": why})
            continue
        ops = lib.ops()
        for opname in ACCURACY_OPS:
            if opname not in ops:
                continue
            for dtype in dtypes:
                for p in pts:
                    if bp.applies(opname, p):
                        out += _accuracy_row(fw, lib, ops[opname], opname, p, dtype)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m benchmarks.backends_measure")
    ap.add_argument("what", choices=("speed", "accuracy"))
    ap.add_argument("--framework", choices=("torch", "jax"), required=True)
    ap.add_argument("--n", type=int, default=10**4)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--target", type=float, default=0.005)
    ap.add_argument("--libs", help="comma-separated columns (default all)")
    ap.add_argument("--quick", action="store_true", help="accuracy: float64, eager only")
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    keys = args.libs.split(",") if args.libs else None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if args.what == "speed":
            rows = speed(args.framework, args.n, args.rounds, args.target, keys)
        else:
            rows = accuracy(args.framework, keys, args.quick)
    with open(args.out, "w", encoding="utf-8") as fh:
        json.dump(rows, fh)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
