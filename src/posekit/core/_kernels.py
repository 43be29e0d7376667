"""Compiled kernels (numba) for the NumPy batch paths, generated from the formula functions.

No maths lives here. For each kernel, :func:`source` copies the scalar formula functions
the single-pose fast paths run (``_r_entries``, ``_shepperd_single``, ``_hamilton``, ...)
with :func:`inspect.getsource`, rewrites them mechanically (:class:`_Rewrite`: the ``ops``
argument becomes a module-level namespace of the :class:`~posekit.core._ops.ScalarOps`
functions, also copied; a float literal ``c`` becomes ``F(c)``, so that a float32 kernel
computes in float32 as NumPy does with Python floats; a returned list becomes a tuple) and
appends a loop over the poses (:data:`_LOOPS`: reads, one formula call, writes, a count of
the poses the validated path must see). The module is written to a file named by the hash
of its text, imported, and its loops compiled by numba with ``cache=True``: a changed
formula is a new file, so a stale cache cannot be read. Each loop is compiled twice,
serial and with ``prange`` (bit-identical: every pose is computed alone).

Kernels run only on a NumPy array of float64 or float32 (the Euler angles: float64, as
NumPy's vectorised float32 trigonometry is as fast) with at least :data:`THRESHOLD` poses,
and only if numba is installed (``pip install "posekit[fast]"``); numba is imported
at the first such call. Environment: ``POSEKIT_KERNELS=off`` disables them,
``POSEKIT_KERNELS=always`` uses them from one pose on and requires numba (the test suite's
second run). Value checks: a kernel reports how many poses fail (not finite, not a
rotation, a quaternion of unsafe norm); if any does, the caller runs the NumPy path, which
raises the error it always raises (or handles the rare case, such as a rescaled norm).
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np

#: Poses from which a batch takes a compiled kernel (measured: below it, the call's fixed
#: cost is not repaid).
THRESHOLD = 2048
#: Poses from which the kernel's loop runs on numba's threads (``numba.set_num_threads``).
PARALLEL = 32768

_STATE: dict[str, Any] = {}


def mode() -> str:
    """``POSEKIT_KERNELS``: ``"auto"`` (default), ``"always"`` or ``"off"``."""
    import os

    m = os.environ.get("POSEKIT_KERNELS", "auto").strip().lower()
    return m if m in ("always", "off") else "auto"


def available() -> bool:
    """Whether numba can be imported (looked up once, without importing it)."""
    found = _STATE.get("found")
    if found is None:
        import importlib.util

        found = _STATE["found"] = importlib.util.find_spec("numba") is not None
    return bool(found)


def wanted(n: int) -> bool:
    """Whether a batch of ``n`` poses takes the compiled kernels."""
    m = mode()
    if m == "off":
        return False
    if m == "always":
        if not available():
            raise ImportError(
                "POSEKIT_KERNELS=always needs numba: pip install 'posekit[fast]' "
                "(or unset POSEKIT_KERNELS)"
            )
        return n >= 1
    return n >= THRESHOLD and available()


#: The dtypes the kernels are compiled for.
DTYPES = (np.dtype(np.float64), np.dtype(np.float32))


def takes(x: object) -> bool:
    """Whether the batch ``x`` (the first array argument of a blocked batch function,
    flat: ``(N, ...)``) goes whole to a kernel rather than in blocks."""
    return type(x) is np.ndarray and x.dtype in DTYPES and wanted(len(x))


def _flat(x: object, trailing: tuple[int, ...]) -> Any:
    """``x`` as ``(N, *trailing)`` if it is an ndarray of a kernel dtype and N takes the
    kernels, else None."""
    if type(x) is not np.ndarray or x.dtype not in DTYPES:
        return None
    k = len(trailing)
    if x.ndim <= k or x.shape[x.ndim - k :] != trailing:
        return None
    n = math.prod(x.shape[: x.ndim - k])
    return x.reshape(n, *trailing) if wanted(n) else None


def r2q(R: object, check: object, atol: object) -> Any:
    """:func:`~posekit.r2q` of a batch by the kernel, or None (then the NumPy path runs)."""
    a = _flat(R, (3, 3))
    if a is None:
        a = _flat(R, (4, 4))
    if a is None or type(check) is not bool:
        return None
    from .rotations import default_atol

    try:
        tol = default_atol(a, atol)
    except (TypeError, ValueError):
        return None
    out = np.empty((len(a), 4), a.dtype)
    if run("r2q", len(a), a, out, tol, check):
        return None
    return out.reshape(*R.shape[:-2], 4)  # type: ignore[attr-defined]


#: The range of ``|q|²`` the kernels take as it is (the NumPy path rescales outside it).
_SAFE = {np.dtype(np.float64): (1e-280, 1e280), np.dtype(np.float32): (1e-30, 1e30)}


def q2r(q: object) -> Any:
    """:func:`~posekit.q2r` of a batch by the kernel, or None."""
    a = _flat(q, (4,))
    if a is None:
        return None
    out = np.empty((len(a), 3, 3), a.dtype)
    if run("q2r", len(a), a, out, *_SAFE[a.dtype]):
        return None
    return out.reshape(*q.shape[:-1], 3, 3)  # type: ignore[attr-defined]


def _pair(x: object, y: object, tx: tuple[int, ...], ty: tuple[int, ...]) -> Any:
    """Two arrays with the same batch shape and dtype, flat, or None."""
    if type(x) is not np.ndarray or type(y) is not np.ndarray or x.dtype != y.dtype:
        return None
    if x.shape[: x.ndim - len(tx)] != y.shape[: y.ndim - len(ty)]:
        return None
    a, b = _flat(x, tx), _flat(y, ty)
    return None if a is None or b is None else (a, b)


def qqmul(q1: object, q2: object) -> Any:
    """:func:`~posekit.qqmul` of two batches of one shape by the kernel, or None."""
    ab = _pair(q1, q2, (4,), (4,))
    if ab is None:
        return None
    out = np.empty((len(ab[0]), 4), ab[0].dtype)
    if run("qqmul", len(out), *ab, out):
        return None
    return out.reshape(q1.shape)  # type: ignore[attr-defined]


def qvmul(q: object, v: object) -> Any:
    """:func:`~posekit.qvmul` of two batches of one shape by the kernel, or None."""
    ab = _pair(q, v, (4,), (3,))
    if ab is None:
        return None
    out = np.empty((len(ab[0]), 3), ab[0].dtype)
    if run("qvmul", len(out), *ab, out, *_SAFE[ab[0].dtype]):
        return None
    return out.reshape(v.shape)  # type: ignore[attr-defined]


def _seq(p: Any) -> str:
    """The intrinsic sequence of the Euler plan ``p`` (an extrinsic one's is reversed)."""
    names = _STATE.get("plans")
    if names is None:
        names = _STATE["plans"] = {(v.read, v.third, v.proper): k for k, v in _plans().items()}
    return str(names[p.read, p.third, p.proper])


def euler_matrix(p: Any, args: tuple[object, ...], unit: object, order: tuple[int, ...]) -> Any:
    """``p.matrix`` of the angles ``args`` (one ``(..., 3)`` array, taken in ``order``) in
    ``unit`` by the kernel, as ``(..., 3, 3)``, or None."""
    a = _flat(args[0], (3,)) if len(args) == 1 else None
    if a is None or a.dtype != DTYPES[0]:  # float32: NumPy's vectorised trigonometry
        return None
    from .._checks import unit_factor

    try:
        f = unit_factor(unit)
    except ValueError:
        return None
    out = np.empty((len(a), 3, 3), a.dtype)
    if run(f"mat_{_seq(p)}", len(a), a, out, f, *order):
        return None
    return out.reshape(*args[0].shape[:-1], 3, 3)  # type: ignore[attr-defined]


def euler_angles(
    p: Any,
    R: object,
    zero_last: bool,
    order: tuple[int, ...],
    unit: object,
    checks: Any,
    flip: bool = False,
) -> Any:
    """``p.extract`` of the rotations ``R`` by the kernel, angles in ``order`` and ``unit``
    as ``(..., 3)``, or None; ``checks`` is ``(check, atol)``; ``flip`` (ZYZ only) gives
    the other solution (:func:`~posekit.core.euler.zyz_flip`)."""
    check, atol = checks
    a = _flat(R, (3, 3))
    if a is None:
        a = _flat(R, (4, 4))
    if a is None or a.dtype != DTYPES[0] or type(check) is not bool or type(flip) is not bool:
        return None
    from .._checks import unit_factor
    from .euler import lock_tol
    from .rotations import default_atol

    try:
        tol, g = default_atol(a, atol), 1.0 / unit_factor(unit)
    except (TypeError, ValueError):
        return None
    out = np.empty((len(a), 3), a.dtype)
    args = (a, out, tol, check, lock_tol(a.dtype), zero_last, flip, *order, g)
    if run(f"ang_{_seq(p)}", len(a), *args):
        return None
    return out.reshape(*R.shape[:-2], 3)  # type: ignore[attr-defined]


def _top(a: str) -> str:
    """The twelve entries of the top three rows of the 4x4 pose i of ``a``."""
    return "(" + ", ".join(f"F({a}[i, {r}, {c}])" for r in range(3) for c in range(4)) + ")"


def trinv(T: object) -> Any:
    """:func:`~posekit.trinv` of a batch by the kernel, or None."""
    a = _flat(T, (4, 4))
    if a is None:
        return None
    out = np.empty_like(a)
    if run("trinv", len(a), a, out):
        return None
    return out.reshape(T.shape)  # type: ignore[attr-defined]


def compose(a: Any, b: Any) -> Any:
    """``a @ b`` of two batches of rigid transforms ``(..., 4, 4)`` of one shape and dtype
    (the classes' ``SE3 * SE3``) by the kernel, or None. The values are not checked (the
    classes hold valid poses). Only from :data:`THRESHOLD` poses, also under
    ``POSEKIT_KERNELS=always``: the product then differs from NumPy's ``a @ b`` by rounding
    (a few ulp), and smaller batches stay equal to it."""
    if type(a) is not np.ndarray or a.ndim < 3 or math.prod(a.shape[:-2]) < THRESHOLD:
        return None
    ab = _pair(a, b, (4, 4), (4, 4))
    if ab is None or a.shape != b.shape:
        return None
    out = np.empty_like(ab[0])
    run("compose", len(out), *ab, out)
    return out.reshape(a.shape)


def run(name: str, n: int, *args: Any) -> int:
    """Run kernel ``name`` over ``n`` poses (serial or threaded); the count of bad poses."""
    module = _module(args[0].dtype.itemsize == 4)
    loop = getattr(module, f"{name}_{'p' if n >= PARALLEL else 's'}")
    return int(loop(*args))


def _module(f32: bool) -> Any:
    key = "f32" if f32 else "f64"
    mod = _STATE.get(key)
    if mod is None:
        mod = _STATE[key] = _load(source("np.float32" if f32 else "float"))
    return mod


def _load(text: str) -> Any:
    import hashlib
    import importlib.util

    digest = hashlib.sha256(text.encode()).hexdigest()[:16]
    path = _cache_dir() / f"posekit_kernels_{digest}.py"
    if not path.exists():
        tmp = path.with_suffix(f".{id(text)}.tmp")
        tmp.write_text(text, encoding="utf-8")
        tmp.replace(path)
    spec = importlib.util.spec_from_file_location(path.stem, path)
    if spec is None or spec.loader is None:
        raise ImportError(f"posekit kernels: cannot import {path}")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[path.stem] = mod
    spec.loader.exec_module(mod)
    return mod


def _cache_dir() -> Any:
    import os
    import tempfile
    from pathlib import Path

    base = os.environ.get("POSEKIT_CACHE_DIR") or os.environ.get("XDG_CACHE_HOME")
    root = Path(base) if base else Path.home() / ".cache"
    path = root / "posekit" if not os.environ.get("POSEKIT_CACHE_DIR") else root
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError:
        path = Path(tempfile.gettempdir()) / "posekit-kernels"
        path.mkdir(parents=True, exist_ok=True)
    return path


# -- the generated source ------------------------------------------------------------


def _formulas() -> list[Any]:
    """The formula functions the loops call (their dependencies follow them in)."""
    from . import euler, quaternions, rotations, transforms

    return [
        transforms._inverse_entries,
        transforms.product_entries,
        quaternions._r_entries,
        quaternions._shepperd_single,
        quaternions._hamilton,
        quaternions._rotate,
        rotations.single_rotation_ok,
        euler._zyz_entries,
        euler._zyz_angles,
        euler.zyz_flip,
    ]


def _plans() -> dict[str, Any]:
    """The twelve intrinsic Euler plans (extrinsic sequences use them reversed)."""
    from .euler import plan

    seqs = ("XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ", "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
    return {seq: plan(seq)[0] for seq in seqs}


def source(float_type: str) -> str:
    """The text of the kernel module: the formulas, rewritten, and the loops.

    ``float_type`` is what a float literal becomes (``"float"`` or ``"np.float32"``).
    """
    from ._ops import ScalarOps

    done: dict[str, str] = {}
    consts: dict[str, float] = {}
    for attr in ("atan2", "hypot", "sqrt", "cos", "sin", "wrap", "polar", "where"):
        _copy(getattr(ScalarOps, attr), f"_ops_{attr}", done, consts)
    for f in _formulas():
        _copy(f, f.__name__, done, consts)
    for seq, p in _plans().items():
        for method in ("matrix", "extract"):
            _copy(getattr(type(p), method), f"{method}_{seq}", done, consts, p)
    head = [
        "# generated by posekit.core._kernels from posekit's formula functions; do not edit",
        "import math",
        "import numpy as np",
        "from numba import njit, prange",
        f"F = {float_type}",
        *(f"{k} = F({v!r})" for k, v in sorted(consts.items())),
    ]
    bodies = dict(_LOOPS)
    for seq in _plans():
        bodies[f"mat_{seq}"] = _MATRIX.replace("PLAN", f"matrix_{seq}")
        bodies[f"ang_{seq}"] = _ANGLES.replace("PLAN", f"extract_{seq}")
    loops = [
        f"@njit(cache=True{par})\ndef {name}_{s}{body}"
        for name, body in bodies.items()
        for s, par in (("s", ""), ("p", ", parallel=True"))
    ]
    return "\n\n\n".join(["\n".join(head), *done.values(), *loops]) + "\n"


def _copy(
    f: Any, name: str, done: dict[str, str], consts: dict[str, float], this: Any = None
) -> None:
    """Add the rewritten source of ``f`` under ``name``, and of what it calls, to ``done``.

    With ``this``, ``f`` is a method specialised to the object ``this``: its attributes
    (numbers, tuples, functions) become constants and calls, comprehensions over them
    unroll.
    """
    import ast
    import inspect
    import math
    import textwrap
    import types

    if name in done:
        return
    if not isinstance(f, types.FunctionType):  # a math builtin (math.sqrt, ...)
        fname = str(getattr(f, "__name__", ""))
        if getattr(math, fname, None) is not f:
            raise TypeError(f"posekit kernels: cannot compile {f!r}")
        done[name] = f"{name} = math.{fname}"
        return
    fn = ast.parse(textwrap.dedent(inspect.getsource(f))).body[0]
    if not isinstance(fn, ast.FunctionDef):
        raise TypeError(f"posekit kernels: cannot compile {f!r}")
    rw = _Rewrite()
    if this is not None:
        fn = _specialise(fn, this, rw.names)
    fn = rw.visit(fn)
    fn.name, fn.decorator_list = name, [ast.Name("njit", ast.Load())]
    done[name] = ""  # placeholder: recursion stops here, order follows dependencies
    for g in sorted(rw.names):
        v = f.__globals__.get(g, getattr(this, "__dict__", {}).get(g))
        if isinstance(v, types.FunctionType):
            _copy(v, g, done, consts)
        elif isinstance(v, float):
            consts[g] = v
    body = ast.unparse(ast.fix_missing_locations(fn))
    done.pop(name)
    done[name] = body


class _Rewrite:
    """The mechanical rewrite of a formula for numba (see the module docstring)."""

    OPS = ("ops", "xp")

    def __init__(self) -> None:
        self.names: set[str] = set()

    def visit(self, node: Any) -> Any:
        import ast

        class T(ast.NodeTransformer):
            def visit_FunctionDef(s, n: ast.FunctionDef) -> Any:
                n.args.args = [a for a in n.args.args if a.arg not in self.OPS]
                for a in n.args.args:
                    a.annotation = None
                n.returns = None
                n.body = [b for b in n.body if not _is_docstring(b)] or [ast.Pass()]
                s.generic_visit(n)
                return n

            def visit_Call(s, n: ast.Call) -> Any:
                n.args = [a for a in n.args if not _is_ops(a)]
                s.generic_visit(n)
                return n

            def visit_Attribute(s, n: ast.Attribute) -> Any:
                if _is_ops(n.value):
                    return ast.Name(f"_ops_{n.attr}", ast.Load())
                s.generic_visit(n)
                return n

            def visit_Name(s, n: ast.Name) -> Any:
                self.names.add(n.id)
                return n

            def visit_Constant(s, n: ast.Constant) -> Any:
                if type(n.value) is float:
                    return ast.Call(ast.Name("F", ast.Load()), [n], [])
                return n

            def visit_Return(s, n: ast.Return) -> Any:
                if isinstance(n.value, ast.List):
                    n.value = ast.Tuple(n.value.elts, ast.Load())
                s.generic_visit(n)
                return n

        return T().visit(node)


def _specialise(fn: Any, this: Any, names: set[str]) -> Any:
    """``fn`` (a method's AST) with ``self`` dropped and ``self.x`` replaced by the value of
    ``this.x`` (a function by its name, recorded in ``names``); a comprehension over a
    constant tuple becomes the tuple of its elements, ``tuple(...)`` of one the tuple."""
    import ast
    import copy
    import types

    class Bind(ast.NodeTransformer):
        def visit_Attribute(self, n: ast.Attribute) -> Any:
            if isinstance(n.value, ast.Name) and n.value.id == "self":
                v = getattr(this, n.attr)
                if isinstance(v, types.FunctionType):
                    names.add(v.__name__)
                    return ast.Name(v.__name__, ast.Load())
                return ast.Constant(v)
            return self.generic_visit(n)

    class Unroll(ast.NodeTransformer):
        def comp(self, n: Any) -> Any:
            self.generic_visit(n)
            (g,) = n.generators
            values: Any = g.iter.value if isinstance(g.iter, ast.Constant) else None
            if g.ifs or not isinstance(values, tuple):
                return n
            elts = [_substitute(copy.deepcopy(n.elt), g.target, v) for v in values]
            return ast.Tuple(elts, ast.Load())

        def visit_ListComp(self, n: ast.ListComp) -> Any:
            return self.comp(n)

        def visit_GeneratorExp(self, n: ast.GeneratorExp) -> Any:
            return self.comp(n)

        def visit_Call(self, n: ast.Call) -> Any:
            self.generic_visit(n)
            f, a = n.func, n.args
            if isinstance(f, ast.Name) and f.id == "tuple" and a and isinstance(a[0], ast.Tuple):
                return a[0]
            return n

    fn.args.args = [a for a in fn.args.args if a.arg != "self"]
    return Unroll().visit(Bind().visit(fn))


def _substitute(node: Any, target: Any, value: Any) -> Any:
    """``node`` with the names of ``target`` (a name or a tuple of names) bound to
    ``value`` as constants."""
    import ast

    if isinstance(target, ast.Name):
        binding = {target.id: value}
    else:
        binding = {t.id: v for t, v in zip(target.elts, value, strict=True)}

    class Sub(ast.NodeTransformer):
        def visit_Name(self, n: ast.Name) -> Any:
            return ast.Constant(binding[n.id]) if n.id in binding else n

    return Sub().visit(node)


def _is_ops(node: Any) -> bool:
    import ast

    return isinstance(node, ast.Name) and node.id in _Rewrite.OPS


def _is_docstring(node: Any) -> bool:
    import ast

    return (
        isinstance(node, ast.Expr)
        and isinstance(node.value, ast.Constant)
        and isinstance(node.value.value, str)
    )


def _reads(a: str) -> str:
    """``(F(a[i, 0, 0]), F(a[i, 0, 1]), ...)``: the nine rotation entries of pose i."""
    return "(" + ", ".join(f"F({a}[i, {r}, {c}])" for r in range(3) for c in range(3)) + ")"


#: The loop of a plan's matrix: angles ``(N, 3)``, in the order ``i0 i1 i2``, times ``f``.
_MATRIX = """(x, out, f, i0, i1, i2):
    f = F(f)
    bad = 0
    for i in prange(x.shape[0]):
        a, b, c = F(x[i, i0]) * f, F(x[i, i1]) * f, F(x[i, i2]) * f
        if not (a + b + c - (a + b + c) == 0.0):
            bad += 1
            continue
        e = PLAN(a, b, c)
        for j in range(9):
            out[i, j // 3, j % 3] = e[j]
    return bad
"""

#: The loop of a plan's angles: written in the order ``i0 i1 i2``, times ``g``.
_ANGLES = (
    """(a, out, tol, check, lock, zero_last, flip, i0, i1, i2, g):
    tol, lock, g = F(tol), F(lock), F(g)
    bad = 0
    for i in prange(a.shape[0]):
        t = 0.0
        for j in range(a.shape[1]):
            for m in range(a.shape[2]):
                t += a[i, j, m]
        r = """
    + _reads("a")
    + """
        if not (t - t == 0.0) or (check and not single_rotation_ok(r, tol)):
            bad += 1
            continue
        e = PLAN(r, zero_last, lock)
        if flip:
            e = zyz_flip(r, e, lock)
        out[i, 0], out[i, 1], out[i, 2] = e[i0] * g, e[i1] * g, e[i2] * g
    return bad
"""
)

#: The loops: signature and body (the ``def name_s`` is added by :func:`source`). Each
#: returns the number of poses that the NumPy path must see (its checks, its rescaling).
_LOOPS = {
    "trinv": """(a, out):
    bad = 0
    for i in prange(a.shape[0]):
        t = 0.0
        for j in range(4):
            for m in range(4):
                t += a[i, j, m]
        if not (t - t == 0.0):
            bad += 1
            continue
        e = _inverse_entries("""
    + _top("a")
    + """)
        for j in range(16):
            out[i, j // 4, j % 4] = e[j]
    return bad
""",
    "compose": """(a, b, out):
    for i in prange(a.shape[0]):
        e = product_entries("""
    + _top("a")
    + ", "
    + _top("b")
    + """)
        for j in range(12):
            out[i, j // 4, j % 4] = e[j]
        out[i, 3, 0], out[i, 3, 1], out[i, 3, 2], out[i, 3, 3] = 0.0, 0.0, 0.0, 1.0
    return 0
""",
    "r2q": """(a, out, tol, check):
    tol = F(tol)
    bad = 0
    for i in prange(a.shape[0]):
        t = 0.0
        for j in range(a.shape[1]):
            for m in range(a.shape[2]):
                t += a[i, j, m]
        r = """
    + _reads("a")
    + """
        if not (t - t == 0.0) or (check and not single_rotation_ok(r, tol)):
            bad += 1
            continue
        q = _shepperd_single(r)
        for j in range(4):
            out[i, j] = q[j]
    return bad
""",
    "q2r": """(a, out, lo, hi):
    lo, hi = F(lo), F(hi)
    bad = 0
    for i in prange(a.shape[0]):
        w, x, y, z = F(a[i, 0]), F(a[i, 1]), F(a[i, 2]), F(a[i, 3])
        n2 = w * w + x * x + y * y + z * z
        if not (lo <= n2 <= hi):
            bad += 1
            continue
        e = _r_entries(w, x, y, z, F(2.0) / n2)
        for j in range(9):
            out[i, j // 3, j % 3] = e[j]
    return bad
""",
    "qqmul": """(a, b, out):
    bad = 0
    for i in prange(a.shape[0]):
        p = (F(a[i, 0]), F(a[i, 1]), F(a[i, 2]), F(a[i, 3]))
        q = (F(b[i, 0]), F(b[i, 1]), F(b[i, 2]), F(b[i, 3]))
        t = p[0] + p[1] + p[2] + p[3] + q[0] + q[1] + q[2] + q[3]
        if not (t - t == 0.0):
            bad += 1
            continue
        e = _hamilton(p, q)
        for j in range(4):
            out[i, j] = e[j]
    return bad
""",
    "qvmul": """(a, b, out, lo, hi):
    lo, hi = F(lo), F(hi)
    bad = 0
    for i in prange(a.shape[0]):
        q = (F(a[i, 0]), F(a[i, 1]), F(a[i, 2]), F(a[i, 3]))
        v = (F(b[i, 0]), F(b[i, 1]), F(b[i, 2]))
        n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]
        t = v[0] + v[1] + v[2]
        if not (lo <= n2 <= hi) or not (t - t == 0.0):
            bad += 1
            continue
        e = _rotate(q, v, F(2.0) / n2)
        for j in range(3):
            out[i, j] = e[j]
    return bad
""",
}
