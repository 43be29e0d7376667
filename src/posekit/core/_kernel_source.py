"""The source of the compiled kernels, generated from the formula functions, and its loading.

No maths lives here. For each kernel, :func:`source` copies the formula functions
(``r_entries``, ``shepperd_select``, ``_hamilton``, the Euler plans' methods, ...) with
:func:`inspect.getsource` and rewrites them mechanically (:class:`_Rewrite`: the ``ops``
argument becomes a module-level namespace of the :class:`~posekit.core._ops.ScalarOps`
functions, also copied; a float literal ``c`` becomes ``F(c)``, so that a float32 kernel
computes in float32 as NumPy does with Python floats; a returned list becomes a tuple; a
comprehension of known length becomes a tuple display; ``and``/``or`` of comparisons
become ``&``/``|``; a call of ``math.atan2`` or ``math.hypot``, and the ScalarOps ones,
becomes one of :mod:`posekit.core._kernel_math`'s vectorisable functions; every copy is
``forceinline``), then appends a loop over the poses
(:mod:`posekit.core._kernel_loops`: reads, one formula call, writes, a count of the poses
the validated path must see). The module is written to a file named by the hash
of its text, imported, and its loops compiled by numba with ``cache=True``: a changed
formula is a new file, so a stale cache cannot be read. Each loop is compiled twice,
serial and with ``prange`` (bit-identical: every pose is computed alone).
"""

from __future__ import annotations

import sys
from typing import Any

from ._kernel_loops import (
    BLOCK,
    BLOCKED,
    ELEMENTARY,
    ELEMENTARY_BLOCK,
    FLAT,
    INNER,
    LOOPS,
    MATRIX,
    MATRIX_BLOCK,
    SOA_BLOCK,
    STAGED,
    blocked,
    flat,
)


def load(text: str) -> Any:
    """The module of the kernel source ``text``, from a file named by its hash."""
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


def _formulas() -> list[Any]:
    """The formula functions the loops call (their dependencies follow them in)."""
    from .._checks import poses
    from . import angvec, euler, lie, quaternions, rotations, transforms

    return [
        transforms._inverse_entries,
        transforms.product_entries,
        transforms.rotation_product_entries,
        transforms.rotated_point,
        angvec.rodrigues_axis,
        angvec.quaternion_angvec,
        quaternions.r_entries,
        quaternions.shepperd_select,
        quaternions._hamilton,
        quaternions._rotate,
        poses.single_rotation_ok,
        euler._zyz_entries,
        euler.zyz_flip,
        lie._parts,
        lie._vmul,
        lie._so3_log,
        lie._d,
        *rotations.ELEMENTARY_ANGLE.values(),
        rotations.skew_entries,
        rotations.hom_entries,
    ]


def _vectorised() -> list[Any]:
    """The formulas that vectorised loops over angles call (besides the plans' ``matrix``):
    with the sine and cosine of :mod:`~posekit.core._kernel_math` (:data:`VECTOR`)."""
    from . import angvec, rotations

    return [angvec.rodrigues_axis, *rotations.ELEMENTARY_ANGLE.values()]


def _bound() -> list[tuple[Any, str, dict[str, Any]]]:
    """Formula functions copied with arguments bound to constants (a flag that changes
    the length of what they return): the function, the copy's name, the bindings."""
    from . import lie

    return [
        (lie._abc, "_abc_rot", {"twist": False}),
        (lie._abc, "_abc_twist", {"twist": True}),
    ]


def plans() -> dict[str, Any]:
    """The twelve intrinsic Euler plans (extrinsic sequences use them reversed)."""
    from .euler import plan

    seqs = ("XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ", "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
    return {seq: plan(seq)[0] for seq in seqs}


def source(float_type: str) -> str:
    """The text of the kernel module: the formulas, rewritten, and the loops.

    ``float_type`` is what a float literal becomes (``"float"`` or ``"np.float32"``).
    """
    from . import _kernel_math
    from ._ops import ScalarOps

    done: dict[str, str] = {}
    consts: dict[str, Any] = {}
    for attr in ("atan2", "hypot", "sqrt", "cos", "sin", "wrap", "polar", "where"):
        _copy(getattr(ScalarOps, attr), f"_ops_{attr}", done, consts)
    for attr in VECTOR:  # the vectorised loops' sine and cosine
        _copy(getattr(_kernel_math, attr), f"_vec_{attr}", done, consts)
    vectorised = _vectorised()
    for f in _formulas():
        _copy(f, f.__name__, done, consts, vector=f in vectorised)
    for f, name, bind in _bound():
        _copy(f, name, done, consts, bind=bind)
    for seq, p in plans().items():
        for method in ("matrix", "pairs", "finish"):
            f = getattr(type(p), method)
            _copy(f, f"{method}_{seq}", done, consts, p, vector=method == "matrix")
    head = [
        "# generated by posekit.core._kernels from posekit's formula functions; do not edit",
        "import math",
        "import numpy as np",
        "from numba import njit, prange",
        f"F = {float_type}",
        f"LIMIT = {_kernel_math.LIMIT!r}",
        f"BLOCK = {BLOCK}",
        f"SOA_BLOCK = {SOA_BLOCK}",
        *(f"{k} = {_const(v)}" for k, v in sorted(consts.items())),
    ]
    for name, body in INNER.items():
        done[name] = f"@{_INLINE}\ndef {name}{body}"
    bodies = dict(LOOPS)
    blocks = []
    for name in [*BLOCKED, *(f"ang_{seq}" for seq in plans())]:
        spec = name if name in BLOCKED or name in STAGED else "ang"
        loop, funcs = blocked(spec, f"{name}_block")
        bodies[name] = loop
        seq = name[4:]
        for fname, text in funcs.items():  # the chunks before the blocks that call them
            body = text.replace("PAIRS", f"pairs_{seq}").replace("FINISH", f"finish_{seq}")
            blocks.append(f"@{_INLINE}\ndef {fname}{body}")
    for name in FLAT:
        loop, inner = flat(name, f"{name}_block")
        bodies[name] = loop
        blocks.append(f"@{_INLINE}\ndef {name}_block{inner}")
    for seq in plans():
        block = MATRIX_BLOCK.replace("PLAN", f"matrix_{seq}")
        done[f"mat_{seq}_b"] = f"@{_INLINE}\ndef mat_{seq}_b{block}"
        bodies[f"mat_{seq}"] = MATRIX.replace("BLOCKFN", f"mat_{seq}_b")
    from .rotations import ELEMENTARY_ANGLE

    for axis, f in ELEMENTARY_ANGLE.items():
        done[f"elem_{axis}_b"] = f"@{_INLINE}\ndef elem_{axis}_b" + ELEMENTARY_BLOCK.replace(
            "ENTRIES", f.__name__
        )
        bodies[f"elem_{axis}"] = ELEMENTARY.replace("BLOCKFN", f"elem_{axis}_b")
    loops = [
        f'@njit(cache=True, error_model="numpy"{par})\ndef {name}_{s}{body}'
        for name, body in bodies.items()
        for s, par in (("s", ""), ("p", ", parallel=True"))
    ]
    return "\n\n\n".join(["\n".join(head), *done.values(), *blocks, *loops]) + "\n"


class _Exact(tuple):  # type: ignore[type-arg]
    """A constant of :mod:`~posekit.core._kernel_math`: written as it is (float64)."""


def _const(v: Any) -> str:
    """The text of a constant: ``F(v)`` for a float, a tuple of those for a tuple (an
    :class:`_Exact` constant as it is)."""
    if isinstance(v, _Exact):
        return repr(v[0])
    if isinstance(v, tuple):
        return "(" + "".join(f"F({e!r}), " for e in v) + ")"
    return f"F({v!r})"


#: The decorator of a copied formula: inlined by LLVM into the loop that calls it (where a
#: loop of straight-line code vectorises; numba's own ``inline="always"`` compiles 10 times
#: slower), and no zero-divisor test on its divisions (error_model "numpy").
_INLINE = 'njit(forceinline=True, error_model="numpy")'


def _copy(
    f: Any,
    name: str,
    done: dict[str, str],
    consts: dict[str, Any],
    this: Any = None,
    bind: dict[str, Any] | None = None,
    vector: bool = False,
) -> None:
    """Add the rewritten source of ``f`` under ``name``, and of what it calls, to ``done``.

    With ``this``, ``f`` is a method specialised to the object ``this``: its attributes
    (numbers, tuples, functions) become constants and calls, comprehensions over them
    unroll. ``bind`` maps arguments of ``f`` to constants: they leave the signature and
    their uses become the constants (numba then drops the branches they rule out).
    ``vector``: ``f`` runs in a vectorised loop over angles, with the sine and cosine of
    :mod:`~posekit.core._kernel_math` (:data:`VECTOR`; a sine and a cosine of one angle
    from one ``sincos``).
    Module-level floats and tuples of floats that ``f`` reads become constants ``F(...)``;
    those of :data:`~posekit.core._kernel_math.FLOAT64`'s functions and their literals stay
    float64 (``exact``; the public ones round what they return to ``F``).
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
        g = _libm_twin(fname)
        if g is not None:
            _copy(g, f"_km_{fname}", done, consts)
        done[name] = f"{name} = {'_km_' if g is not None else 'math.'}{fname}"
        return
    fn = ast.parse(textwrap.dedent(inspect.getsource(f))).body[0]
    if not isinstance(fn, ast.FunctionDef):
        raise TypeError(f"posekit kernels: cannot compile {f!r}")
    from . import _kernel_math as km

    exact = f.__module__ == km.__name__ and f.__name__ in km.FLOAT64
    rw = _Rewrite(exact)
    if this is not None:
        fn = _specialise(fn, this, rw.names)
    if bind:
        fn.args.args = [a for a in fn.args.args if a.arg not in bind]
        for k, v in bind.items():
            fn = _substitute(fn, ast.Name(k, ast.Load()), ast.Constant(v))
    fn = rw.visit(_unroll(fn))
    if vector:
        fn = _share_sincos(_substitute_ops(fn))
    if exact and not f.__name__.startswith("_"):
        fn = _round_returns(fn)
    fn.name, fn.decorator_list = name, [ast.parse(_INLINE, mode="eval").body]
    done[name] = ""  # placeholder: recursion stops here, order follows dependencies
    for g in sorted(rw.names):
        v = f.__globals__.get(g, getattr(this, "__dict__", {}).get(g))
        if g.startswith("_km_"):
            v = _libm_twin(g[4:])
        if isinstance(v, types.FunctionType):
            _copy(v, g, done, consts)
        elif isinstance(v, float) or (
            isinstance(v, tuple) and v and all(type(e) is float for e in v)
        ):
            v = _Exact((v,)) if exact else v
            if consts.setdefault(g, v) != v:
                raise ValueError(f"posekit kernels: two constants named {g}")
            consts[g] = v
    body = ast.unparse(ast.fix_missing_locations(fn))
    done.pop(name)
    done[name] = body


class _Rewrite:
    """The mechanical rewrite of a formula for numba (see the module docstring)."""

    OPS = ("ops", "xp")

    def __init__(self, exact: bool = False) -> None:
        self.names: set[str] = set()
        self.exact = exact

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
                m = n.value
                if isinstance(m, ast.Name) and m.id == "math" and _libm_twin(n.attr):
                    self.names.add(f"_km_{n.attr}")
                    return ast.Name(f"_km_{n.attr}", ast.Load())
                s.generic_visit(n)
                return n

            def visit_Name(s, n: ast.Name) -> Any:
                self.names.add(n.id)
                return n

            def visit_Constant(s, n: ast.Constant) -> Any:
                if type(n.value) is float and not self.exact:
                    return ast.Call(ast.Name("F", ast.Load()), [n], [])
                return n

            def visit_BoolOp(s, n: ast.BoolOp) -> Any:
                s.generic_visit(n)
                if not all(_is_comparison(v) for v in n.values):
                    return n
                op: Any = ast.BitAnd() if isinstance(n.op, ast.And) else ast.BitOr()
                out = n.values[0]
                for v in n.values[1:]:
                    out = ast.BinOp(out, op, v)
                return out

            def visit_Return(s, n: ast.Return) -> Any:
                if isinstance(n.value, ast.List):
                    n.value = ast.Tuple(n.value.elts, ast.Load())
                s.generic_visit(n)
                return n

        return T().visit(node)


def _libm_twin(name: str) -> Any:
    """The function of :mod:`posekit.core._kernel_math` that replaces ``math.<name>`` in
    every kernel (a vectorisable one), or None; the sine and cosine (:data:`VECTOR`) only
    in the vectorised loops over angles (in a scalar loop libm's are faster)."""
    import math
    import types

    from . import _kernel_math as km

    g = getattr(km, name, None)
    ok = isinstance(g, types.FunctionType) and g.__module__ == km.__name__
    return g if ok and hasattr(math, name) and name not in VECTOR else None


def _specialise(fn: Any, this: Any, names: set[str]) -> Any:
    """``fn`` (a method's AST) with ``self`` dropped and ``self.x`` replaced by the value of
    ``this.x`` (a function by its name, recorded in ``names``)."""
    import ast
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

    fn.args.args = [a for a in fn.args.args if a.arg != "self"]
    return Bind().visit(fn)


#: The elementary functions of :mod:`~posekit.core._kernel_math` that the functions of
#: a vectorised loop over angles (``vector``) call in place of ScalarOps' (libm's, scalar:
#: faster in a loop that LLVM does not vectorise).
VECTOR = ("sin", "cos")


def _substitute_ops(fn: Any) -> Any:
    """``fn`` calling ``_vec_f`` (:data:`VECTOR`) in place of ``_ops_f``."""
    import ast

    names = {f"_ops_{f}": f"_vec_{f}" for f in VECTOR}

    class Sub(ast.NodeTransformer):
        def visit_Name(self, n: ast.Name) -> Any:
            return ast.Name(names[n.id], n.ctx) if n.id in names else n

    return Sub().visit(fn)


def _share_sincos(fn: Any) -> Any:
    """``fn`` with the sine and cosine of one name in one statement taken from one
    ``sincos`` (:mod:`~posekit.core._kernel_math`'s): a reduction for both, and half the
    code for numba to inline (LLVM would merge the two, numba would not)."""
    import ast

    kinds = {"_vec_sin": 0, "_vec_cos": 1}

    def pairs(stmt: Any) -> set[str]:
        seen: dict[str, set[str]] = {}
        for n in ast.walk(stmt):
            if (
                isinstance(n, ast.Call)
                and isinstance(n.func, ast.Name)
                and n.func.id in kinds
                and len(n.args) == 1
                and isinstance(n.args[0], ast.Name)
            ):
                seen.setdefault(n.args[0].id, set()).add(n.func.id)
        return {k for k, v in seen.items() if len(v) == 2}

    class Use(ast.NodeTransformer):
        def __init__(self, names: set[str]) -> None:
            self.names = names

        def visit_Call(self, n: ast.Call) -> Any:
            self.generic_visit(n)
            if isinstance(n.func, ast.Name) and n.func.id in kinds:
                arg = n.args[0] if n.args else None
                if isinstance(arg, ast.Name) and arg.id in self.names:
                    sc = ast.Name(f"_sc_{arg.id}", ast.Load())
                    return ast.Subscript(sc, ast.Constant(kinds[n.func.id]), ast.Load())
            return n

    body = []
    for stmt in fn.body:
        names = pairs(stmt)
        for x in sorted(names):
            call = ast.Call(ast.Name("sincos", ast.Load()), [ast.Name(x, ast.Load())], [])
            body.append(ast.Assign([ast.Name(f"_sc_{x}", ast.Store())], call))
        body.append(Use(names).visit(stmt) if names else stmt)
    fn.body = body
    return fn


def _round_returns(fn: Any) -> Any:
    """``fn`` with each returned value (each element of a returned tuple) ``F(...)``."""
    import ast

    def f(e: Any) -> Any:
        return ast.Call(ast.Name("F", ast.Load()), [e], [])

    for n in ast.walk(fn):
        if isinstance(n, ast.Return) and n.value is not None:
            v = n.value
            n.value = (
                ast.Tuple([f(e) for e in v.elts], ast.Load()) if isinstance(v, ast.Tuple) else f(v)
            )
    return fn


def _unroll(fn: Any) -> Any:
    """``fn`` with every comprehension over a constant tuple, a ``range`` of constants or a
    name bound earlier to a tuple display replaced by the tuple of its elements (numba then
    keeps them in registers, not in a list), and ``tuple(...)`` of a tuple by the tuple."""
    import ast
    import copy

    lengths: dict[str, int] = {}

    class Unroll(ast.NodeTransformer):
        def visit_Assign(self, n: ast.Assign) -> Any:
            self.generic_visit(n)
            for t in n.targets:
                if isinstance(t, ast.Name):
                    lengths.pop(t.id, None)
                    if isinstance(n.value, ast.Tuple):
                        lengths[t.id] = len(n.value.elts)
            return n

        def comp(self, n: Any) -> Any:
            self.generic_visit(n)
            (g,) = n.generators
            it = g.iter
            values: Any = None
            if isinstance(it, ast.Constant) and isinstance(it.value, tuple):
                values = [ast.Constant(v) for v in it.value]
            elif (
                isinstance(it, ast.Call)
                and isinstance(it.func, ast.Name)
                and it.func.id == "range"
                and all(isinstance(a, ast.Constant) for a in it.args)
            ):
                bounds: Any = [getattr(a, "value", 0) for a in it.args]
                values = [ast.Constant(v) for v in range(*bounds)]
            elif isinstance(it, ast.Name) and it.id in lengths:
                values = [
                    ast.Subscript(ast.Name(it.id, ast.Load()), ast.Constant(k), ast.Load())
                    for k in range(lengths[it.id])
                ]
            if g.ifs or values is None:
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

    return Unroll().visit(fn)


def _substitute(node: Any, target: Any, value: Any) -> Any:
    """``node`` with the names of ``target`` (a name, or a tuple of names for a constant
    tuple) replaced by ``value`` (an expression)."""
    import ast
    import copy

    if isinstance(target, ast.Name):
        binding = {target.id: value}
    else:
        binding = {t.id: ast.Constant(v) for t, v in zip(target.elts, value.value, strict=True)}

    class Sub(ast.NodeTransformer):
        def visit_Name(self, n: ast.Name) -> Any:
            return copy.deepcopy(binding[n.id]) if n.id in binding else n

    return Sub().visit(node)


def _is_comparison(node: Any) -> bool:
    """Whether ``node`` is a comparison of numbers (``<``, ``==``, ...: a bool)."""
    import ast

    kinds = (ast.Lt, ast.LtE, ast.Gt, ast.GtE, ast.Eq, ast.NotEq)
    return isinstance(node, ast.Compare) and all(isinstance(o, kinds) for o in node.ops)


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
