"""The loops of the compiled kernels, as text: signature and body of each (the ``def``
line, the formulas they call and the compilation are :mod:`posekit.core._kernel_source`'s).

A loop reads pose ``i``'s entries (converted with ``F`` to the kernel's float type), tests
what the NumPy path would refuse or rescale (then the pose is counted in ``bad``: the
caller runs the NumPy path, which raises its error or handles the case), calls one formula
and writes the entries.

- The loops over rotations (:data:`BLOCKED`) and over quaternions, transforms and points
  (:data:`FLAT`) run in blocks with no branch on a value (a counted pose is computed too,
  its garbage discarded), over flat arrays with constant strides, and flag a block that
  holds such a pose (a ``bool``: an ``int64`` count is the loop's widest type, and LLVM
  gives float32 vectors half their lanes; but see :func:`blocked`).
- The loops over angles (:data:`MATRIX`, :data:`ELEMENTARY`, ``angvec``) copy a block into
  component-first buffers and run a straight-line inner loop on them.
- The loops that give Euler and RPY angles (:data:`STAGED`) are blocked loops split at the
  formulas' ``atan2``: the pairs of a chunk of poses first, then one loop of ``atan2``
  over them, then the angles.
- LLVM vectorises all of these. The others skip a counted pose (``continue``).

No maths lives here either.
"""

from __future__ import annotations

from typing import Any


def _tree(terms: list[str]) -> str:
    """The sum of ``terms`` added pairwise (a short chain of dependent additions)."""
    while len(terms) > 1:
        pairs = [terms[k : k + 2] for k in range(0, len(terms), 2)]
        terms = [f"({p[0]} + {p[1]})" if len(p) == 2 else p[0] for p in pairs]
    return terms[0]


#: Poses per block of the loops over angles, :data:`MATRIX` and ``angvec`` (their buffers
#: stay in the L1 cache).
SOA_BLOCK = 256

#: The end of a loop over angles' block (poses ``s`` to ``s + m``): the entries ``w``
#: ``(9, B)`` written back into ``out``, 3x3 or 4x4 (no translation), and the count.
_WRITE_BACK = """
        for j in range(m):
            for k in range(9):
                out[s + j, k // 3, k % 3] = w[k, j]
            if out.shape[1] == 4:
                for k in range(3):
                    out[s + j, k, 3] = out[s + j, 3, k] = 0.0
                out[s + j, 3, 3] = 1.0
    return bad
"""


def _soa_loop(params: str, floats: str, reads: list[str], call: str) -> str:
    """A loop over angles (``out`` 3x3, or 4x4 with no translation): per block of
    :data:`SOA_BLOCK` poses, ``reads`` (of pose ``s + j``) into the rows of ``u``, then
    ``call``, the inner block (:func:`_soa_block`: it writes the entries into ``w``
    ``(9, B)`` and returns the block's flag), and ``w`` is written back transposed.
    ``floats`` are the params converted with ``F``."""
    conv = f"{floats} = " + ", ".join(f"F({p})" for p in floats.split(", "))
    rows = "".join(f"\n            u[{r}, j] = {v}" for r, v in enumerate(reads))
    return (
        f"""({params}):
    {conv}
    n = out.shape[0]
    bad = 0
    for blk in prange((n + SOA_BLOCK - 1) // SOA_BLOCK):
        s = blk * SOA_BLOCK
        m = min(SOA_BLOCK, n - s)
        u = np.empty(({len(reads)}, SOA_BLOCK), out.dtype)
        w = np.empty((9, SOA_BLOCK), out.dtype)
        for j in range(m):{rows}
        bad += {call}"""
        + _WRITE_BACK
    )


def _soa_block(params: str, body: str) -> str:
    """The inner block of a loop over angles (one function for its serial and threaded
    loops: compiled once): a straight-line loop over contiguous rows (no ``continue``;
    sine and cosine of :mod:`posekit.core._kernel_math`) that LLVM vectorises. ``body``
    reads pose ``j``, sets the flag ``bad`` (a pose with an angle not finite or beyond
    ``LIMIT``: its entries are garbage, the caller runs the NumPy path) and computes the
    nine entries ``e``, written into ``w``."""
    writes = "".join(f"\n        w[{k}, j] = e[{k}]" for k in range(9))
    return f"""({params}):
    bad = False
    for j in range(m):{body}{writes}
    return bad
"""


#: The loop of a plan's matrix: angles ``(N, 3)``, in the order ``i0 i1 i2``, times
#: ``f`` (``BLOCKFN``: the plan's :data:`MATRIX_BLOCK`).
MATRIX = _soa_loop(
    "x, out, f, i0, i1, i2", "f", [f"F(x[s + j, i{k}]) * f" for k in range(3)], "BLOCKFN(u, w, m)"
)

#: The loop of a rotation about a coordinate axis: angles ``(N,)`` times ``f``
#: (``BLOCKFN``: the axis's :data:`ELEMENTARY_BLOCK`).
ELEMENTARY = _soa_loop("x, out, f", "f", ["F(x[s + j]) * f"], "BLOCKFN(u, w, m)")

#: The inner block of :data:`ELEMENTARY` (``ENTRIES``: the formula of the axis, such as
#: ``rx_entries``).
ELEMENTARY_BLOCK = _soa_block(
    "u, w, m",
    """
        t = u[0, j]
        bad = bad | (not (abs(t) <= LIMIT))
        e = ENTRIES(t)""",
)

#: Poses per block of the blocked loops (:data:`BLOCKED`).
BLOCK = 1024

#: The params of a blocked or flat loop that a kernel converts to its float type with ``F``
#: (tolerances, factors, norm bounds); the others are arrays, flags and indices.
_FLOATS = ("tol", "lock", "g", "f", "lo", "hi")


def _flagged(call: str, flags: tuple[str, ...], indent: str) -> str:
    """``call`` under ``if`` statements on the (bool) ``flags``, one copy of it in each of
    their ``2^k`` branches: a function called with ``forceinline`` is inlined by LLVM into
    each, where the flags are known, and loses its branches on them (the loop it holds
    runs without them). numba types it once (the flags are variables, not literals)."""
    if not flags:
        return f"{indent}{call}\n"
    inner = _flagged(call, flags[1:], indent + "    ")
    return f"{indent}if {flags[0]}:\n{inner}{indent}else:\n{inner}"


def _at(k: int | str, hom_k: int | str | None = None) -> str:
    """``F(a[...])``: entry ``k`` of the flat 3x3 pose i (``hom_k`` of a 4x4 one)."""
    if hom_k is None:
        return f"F(a[16 * i + {k}])"
    return f"F(a[i * stride + ({hom_k} if hom else {k})])"


#: The inner block of :data:`MATRIX` (``PLAN``: the plan's ``matrix``).
MATRIX_BLOCK = _soa_block(
    "u, w, m",
    """
        a, b, c = u[0, j], u[1, j], u[2, j]
        bad = bad | (not ((abs(a) <= LIMIT) & (abs(b) <= LIMIT) & (abs(c) <= LIMIT)))
        e = PLAN(a, b, c)""",
)

#: The inner blocks of the loops over angles (as :data:`MATRIX_BLOCK`), each compiled once: name
#: and body. ``angvec_b``: the angle and axis ``u`` ``(4, B)`` to the entries ``w``; a
#: pose whose squared norm is outside ``[lo, hi]`` (the zero axis with angle 0 counts as
#: 1) or whose angle is not finite or beyond ``LIMIT`` is counted.
INNER = {
    "angvec_b": _soa_block(
        "u, w, m, lo, hi",
        """
        t, x, y, z = u[0, j], u[1, j], u[2, j], u[3, j]
        n2 = x * x + y * y + z * z
        n2 = F(1.0) if (x == 0.0) & (y == 0.0) & (z == 0.0) & (t == 0.0) else n2
        bad = bad | (not ((lo <= n2) & (n2 <= hi) & (abs(t) <= LIMIT)))
        e = rodrigues_axis(t, x, y, z, n2)""",
    ),
}

#: The nine rotation entries ``r`` of pose ``i`` of a blocked loop (its first statement).
_READ_R = (
    """
        r = ("""
    + ", ".join(_at(3 * r + c, 4 * r + c) for r in range(3) for c in range(3))
    + ")"
)

#: The start of a blocked loop's pose ``i`` (flat ``a``: 9 or, ``hom``, 16 entries a pose):
#: ``ok`` is False if an entry is NaN or infinite or, with ``check``, it
#: is not a rotation to ``tol``; its nine rotation entries are ``r``. With ``check`` the
#: nine need no test of their own: a NaN or infinite entry makes its column's squared
#: norm NaN or infinite, which the test refuses. Pairwise sums test the other entries.
#: No branch on a value.
_READ_ROTATION = (
    _READ_R
    + """
        t = F(0.0)
        if hom:
            t = """
    + _tree([_at(k) for k in (3, 7, 11, 12, 13, 14, 15)])
    + """
        t = t if check else t + """
    + _tree([f"r[{j}]" for j in range(9)])
    + """
        ok = (t - t == 0.0) & (single_rotation_ok(r, tol) | (not check))
        nb = nb | (not ok)"""
)

#: After :data:`_READ_ROTATION` of a 4x4 pose: flagged if, with ``check``, its bottom row
#: is not ``(0, 0, 0, 1)`` to ``tol``.
_BOTTOM = (
    """
        if hom:
            bm = max(abs("""
    + "), abs(".join(_at(k) for k in (12, 13, 14))
    + "), abs("
    + _at(15)
    + """ - F(1.0)))
            nb = nb | (check & (not (bm <= tol)))"""
)


def _reads_flat(a: str, stride: int, ks: Any = None) -> str:
    """``(F(a[stride * i + k]), ...)``: entries ``ks`` (all ``stride`` by default) of pose
    i of the flat ``a``."""
    ks = range(stride) if ks is None else ks
    return "(" + ", ".join(f"F({a}[{stride} * i + {k}])" for k in ks) + ")"


def _writes(out: str, stride: int, values: list[str]) -> str:
    """Assignments of ``values`` to ``out[stride * i + k]``, k = 0, 1, ..."""
    return "".join(f"\n        {out}[{stride} * i + {k}] = {v}" for k, v in enumerate(values))


_ANGLES_PARAMS = "out, tol, check, lock, zero_last, flip, i0, i1, i2, g"
_ANGLES_WRITE = _writes(
    "out",
    3,
    [f"(e[0] if {k} == 0 else (e[1] if {k} == 1 else e[2])) * g" for k in ("i0", "i1", "i2")],
)

#: The loops that read rotations (or transforms), in blocks of :data:`BLOCK` poses:
#: ``name: (params, outputs, flags, body)``. A kernel is ``name(a, n, *params)`` with
#: ``a`` the flat C-order ``(n, 3, 3)`` or ``(n, 4, 4)`` (``hom``) and flat outputs;
#: ``outputs`` are the params sliced per block with their entries per pose; ``flags``,
#: and ``hom``, are made constant per block (:func:`_flagged`). ``body`` follows
#: :data:`_READ_ROTATION`: straight-line code, which LLVM vectorises (a counted pose's
#: results are garbage: the caller discards them and runs the NumPy path).
BLOCKED: dict[str, tuple[str, tuple[tuple[str, str], ...], tuple[str, ...], str]] = {
    "r2q": (
        "out, tol, check",
        (("out", "4"),),
        (),
        "\n        q = shepperd_select(r)" + _writes("out", 4, [f"q[{k}]" for k in range(4)]),
    ),
    "tr2angvec": (
        "theta, axis, tol, check, f, lo",
        (("theta", "1"), ("axis", "3")),
        (),
        """
        w, x, y, z = shepperd_select(r)
        n2 = x * x + y * y + z * z
        nb = nb | ((n2 < lo) & ((x != 0.0) | (y != 0.0) | (z != 0.0)))
        e = quaternion_angvec(w, x, y, z, n2, F(1.0))
        theta[i] = e[0] / f"""
        + _writes("axis", 3, ["e[1]", "e[2]", "e[3]"]),
    ),
    "trlog_v": (
        "out, tol, check",
        (("out", "(6 if hom else 3)"),),
        (),
        _BOTTOM
        + """
        w, theta = _so3_log(shepperd_select(r))
        if hom:
            t = ("""
        + ", ".join(_at(k) for k in (3, 7, 11))
        + """)
            v = _vmul(w, t, F(-0.5), _d(theta))"""
        + _writes("out", 6, ["v[0]", "v[1]", "v[2]", "w[0]", "w[1]", "w[2]"]).replace(
            "\n", "\n    "
        )
        + """
        else:"""
        + _writes("out", 3, ["w[0]", "w[1]", "w[2]"]).replace("\n", "\n    "),
    ),
    "trlog_m": (
        "out, tol, check",
        (("out", "(16 if hom else 9)"),),
        (),
        _BOTTOM
        + """
        w, theta = _so3_log(shepperd_select(r))
        e = skew_entries(w[0], w[1], w[2])
        if hom:
            t = ("""
        + ", ".join(_at(k) for k in (3, 7, 11))
        + """)
            v = _vmul(w, t, F(-0.5), _d(theta))"""
        + _writes(
            "out",
            16,
            [f"e[{j}]" for j in range(3)]
            + ["v[0]"]
            + [f"e[{j}]" for j in range(3, 6)]
            + ["v[1]"]
            + [f"e[{j}]" for j in range(6, 9)]
            + ["v[2]"]
            + ["F(0.0)"] * 4,
        ).replace("\n", "\n    ")
        + """
        else:"""
        + _writes("out", 9, [f"e[{j}]" for j in range(9)]).replace("\n", "\n    "),
    ),
}


#: The loops over rotations that give a plan's angles (``PAIRS``, ``FINISH``: its
#: ``pairs`` and ``finish``), as :data:`BLOCKED` (``"ang"``; ``"ang_ZYZ"`` also takes
#: ``flip``, :func:`~posekit.core.euler.zyz_flip`, which ZYZ's alone does: fewer loops to
#: compile), in three passes over every :data:`SOA_BLOCK` poses of a block: the rotations
#: read and tested and the three ``(y, x)`` pairs of each written component-first into
#: ``ys``, ``xs``; one loop of ``atan2`` over the ``3 * SOA_BLOCK`` pairs (contiguous, in
#: the L1 cache); the angles finished from them and written in the order i0 i1 i2, times
#: g. The results are those of one pass with the ``atan2`` inline, bit for bit (every
#: value is computed as before), which was slower: its inner loop, about 980
#: instructions for four poses on AVX2, spent about 270 of them on spilled values.
#: Measured against it (N = 1e6, AMD Zen 3, AVX2, ns per pose, 1 and 2 threads):
#: ``tr2eul`` 45 -> 31 and 33 -> 19 (float64), 29 -> 17 and 15 -> 10 (float32); of 4x4
#: input, 32 -> 34 and 24 -> 26 (float64: no gain), 25 -> 19 and 16 -> 12 (float32);
#: ``tr2rpy`` 34 -> 32 and 16 -> 15 (float64), 16 -> 14 and 13 -> 11 (float32). LLVM
#: vectorises the ``atan2`` pass; the others, whose loads have a stride of 9 or 16,
#: stay scalar in some of the loops.
STAGED: dict[str, tuple[str, tuple[tuple[str, str], ...], tuple[str, ...], str]] = {
    "ang": (_ANGLES_PARAMS, (("out", "3"),), (), ""),
    "ang_ZYZ": (
        _ANGLES_PARAMS,
        (("out", "3"),),
        (),
        "\n        if flip:"
        + _READ_R.replace("\n", "\n    ")
        + "\n            e = zyz_flip(r, e, lock)",
    ),
}

#: A block of :data:`STAGED` (``CHUNK``: the function it calls, per :data:`SOA_BLOCK`
#: poses, on its slice of the arrays: indices from 0, as LLVM needs to vectorise).
_STAGED_BLOCK = """
    ys = np.zeros(3 * SOA_BLOCK, out.dtype)
    xs = np.zeros(3 * SOA_BLOCK, out.dtype)
    ts = np.empty(3 * SOA_BLOCK, out.dtype)
    for ch in range((m + SOA_BLOCK - 1) // SOA_BLOCK):
        c0 = ch * SOA_BLOCK
        mc = min(SOA_BLOCK, m - c0)
        ac, oc = a[c0 * stride : (c0 + mc) * stride], out[c0 * 3 : (c0 + mc) * 3]
        nb = nb | CHUNK(ac, oc, PARAMS, mc, hom, ys, xs, ts)
    return nb
"""

#: The three passes of a chunk of :data:`STAGED` (``FINISH_MORE``: what the loop does
#: after ``FINISH``); the flag ``nb`` as in :data:`BLOCKED`.
_STAGED_CHUNK = (
    """
    stride = 16 if hom else 9
    nb = FLAG
    for i in range(m):"""
    + _READ_ROTATION
    + """
        p = PAIRS(r, zero_last, lock)
        ys[i], xs[i] = p[0], p[1]
        ys[SOA_BLOCK + i], xs[SOA_BLOCK + i] = p[2], p[3]
        ys[2 * SOA_BLOCK + i], xs[2 * SOA_BLOCK + i] = p[4], p[5]
    for j in range(3 * SOA_BLOCK):
        ts[j] = _ops_atan2(ys[j], xs[j])
    for i in range(m):
        e = FINISH((ts[i], ts[SOA_BLOCK + i], ts[2 * SOA_BLOCK + i]))FINISH_MORE"""
    + _ANGLES_WRITE
    + """
    return nb
"""
)


#: Loops over flat C-order arrays of quaternions, transforms and points, in blocks of
#: :data:`BLOCK` (the branch-free form of :data:`BLOCKED`, which LLVM vectorises:
#: constant strides, no ``continue``, a block's bad pose flagged with a ``bool``):
#: ``name: (params, (array, entries a pose)..., body)``.
#: A kernel is ``name(a, n, *rest)`` for params ``a, *rest`` (``a`` flat, holding ``n``
#: poses); the block's body reads pose ``i`` and sets ``nb``.
FLAT: dict[str, tuple[str, tuple[tuple[str, int], ...], str]] = {
    "q2r": (
        "a, out, lo, hi",
        (("a", 4), ("out", 9)),
        """
        w, x, y, z = """
        + _reads_flat("a", 4)
        + """
        n2 = w * w + x * x + y * y + z * z
        nb = nb | (not ((lo <= n2) & (n2 <= hi)))
        e = r_entries(w, x, y, z, F(2.0) / n2)"""
        + _writes("out", 9, [f"e[{k}]" for k in range(9)]),
    ),
    "qqmul": (
        "a, b, out",
        (("a", 4), ("b", 4), ("out", 4)),
        """
        p = """
        + _reads_flat("a", 4)
        + """
        q = """
        + _reads_flat("b", 4)
        + """
        t = ((p[0] + p[1]) + (p[2] + p[3])) + ((q[0] + q[1]) + (q[2] + q[3]))
        nb = nb | (not (t - t == 0.0))
        e = _hamilton(p, q)"""
        + _writes("out", 4, [f"e[{k}]" for k in range(4)]),
    ),
    "trinv": (
        "a, out",
        (("a", 16), ("out", 16)),
        """
        e = """
        + _reads_flat("a", 16)
        + """
        t = """
        + _tree([f"e[{k}]" for k in range(16)])
        + """
        nb = nb | (not (t - t == 0.0))
        o = _inverse_entries(e)"""
        + _writes("out", 16, [f"o[{k}]" for k in range(16)]),
    ),
    # SE3 * SE3 (the classes hold valid poses: nothing to test)
    "compose": (
        "a, b, out",
        (("a", 16), ("b", 16), ("out", 16)),
        """
        e = product_entries("""
        + f"{_reads_flat('a', 16, range(12))}, {_reads_flat('b', 16, range(12))})"
        + _writes("out", 16, [f"e[{k}]" for k in range(12)] + ["F(0.0)"] * 3 + ["F(1.0)"]),
    ),
    # SO3 * SO3
    "compose_r": (
        "a, b, out",
        (("a", 9), ("b", 9), ("out", 9)),
        """
        e = rotation_product_entries("""
        + f"{_reads_flat('a', 9)}, {_reads_flat('b', 9)})"
        + _writes("out", 9, [f"e[{k}]" for k in range(9)]),
    ),
    # N transforms and N points (homtrans_r: N rotations), the points as they are
    "homtrans": (
        "a, p, out",
        (("a", 16), ("p", 3), ("out", 3)),
        """
        e = rotated_point("""
        + f"{_reads_flat('a', 16, (0, 1, 2, 4, 5, 6, 8, 9, 10))}, {_reads_flat('p', 3)[1:-1]})"
        + _writes("out", 3, [f"e[{k}] + F(a[16 * i + {4 * k + 3}])" for k in range(3)]),
    ),
    "homtrans_r": (
        "a, p, out",
        (("a", 9), ("p", 3), ("out", 3)),
        """
        e = rotated_point("""
        + f"{_reads_flat('a', 9)}, {_reads_flat('p', 3)[1:-1]})"
        + _writes("out", 3, [f"e[{k}]" for k in range(3)]),
    ),
    "qvmul": (
        "a, b, out, lo, hi",
        (("a", 4), ("b", 3), ("out", 3)),
        """
        q = """
        + _reads_flat("a", 4)
        + """
        v = """
        + _reads_flat("b", 3)
        + """
        n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]  # as the NumPy path
        t = v[0] + v[1] + v[2]
        nb = nb | (not ((lo <= n2) & (n2 <= hi) & (t - t == 0.0)))
        e = _rotate(q, v, F(2.0) / n2)"""
        + _writes("out", 3, [f"e[{k}]" for k in range(3)]),
    ),
}


def flat(name: str, block: str) -> tuple[str, str]:
    """The signatures and bodies of the loop ``name`` of :data:`FLAT` and of its block
    (called ``block``; forceinline: the arrays sliced to the block, so that the index
    ``i`` counts from 0, as LLVM needs), the blocks threaded with ``prange``."""
    params, widths, body = FLAT[name]
    floats = [p for p in params.split(", ") if p in _FLOATS]
    conv = "".join(f"\n    {p} = F({p})" for p in floats)
    slices = "".join(f"\n    {a} = {a}[s * {k} : (s + m) * {k}]" for a, k in widths)
    inner = f"""({params}, s, m):{slices}
    nb = False
    for i in range(m):{body}
    return nb
"""
    first, rest = params.split(", ", 1)
    loop = f"""({first}, n, {rest}):{conv}
    bad = 0
    for blk in prange((n + BLOCK - 1) // BLOCK):
        s = blk * BLOCK
        m = min(BLOCK, n - s)
        bad += {block}({params}, s, m)
    return bad
"""
    return loop, inner


def blocked(name: str, block: str) -> tuple[str, dict[str, str]]:
    """The signature and body of the blocked loop ``name`` of :data:`BLOCKED` (or
    :data:`STAGED`) and those of the functions it calls, by name: its blocks (``block``
    for 3x3 rotations and ``block + "_h"`` for 4x4 transforms; forceinline) and, for
    :data:`STAGED`, their chunks (``+ "_c"``); the floats of the params converted with
    ``F``, the blocks threaded with ``prange``.

    The two blocks differ in the type of their flag ``nb`` only: ``bool`` for 3x3 input,
    ``int64`` for 4x4 (measured, float32 and float64: a 3x3 loop runs up to 2x faster
    with a ``bool``, where an ``int64`` is the loop's widest type and halves float32's
    vector lanes; a 4x4 loop, which reads every 16th entry, up to 3x slower with it)."""
    params, outs, flags, body = BLOCKED[name] if name in BLOCKED else STAGED[name]
    floats = [p for p in params.split(", ") if p in _FLOATS]
    slices = "".join(f"\n    {o} = {o}[s * {k} : (s + m) * {k}]" for o, k in outs)
    inner = f"""(a, {params}, s, m, hom):
    stride = 16 if hom else 9
    a = a[s * stride : (s + m) * stride]{slices}
    nb = FLAG"""
    funcs = {}
    if name in BLOCKED:
        inner += f"""
    for i in range(m):{_READ_ROTATION}{body}
    return nb
"""
    else:
        rest = params.split(", ", 1)[1]  # after out
        chunk = f"(a, out, {rest}, m, hom, ys, xs, ts):" + _STAGED_CHUNK.replace(
            "FINISH_MORE", body
        )
        for suffix, flag in (("", "False"), ("_h", "0")):
            funcs[f"{block}{suffix}_c"] = chunk.replace("FLAG", flag)
        inner += _STAGED_BLOCK.replace("PARAMS", rest)
    funcs[block] = inner.replace("FLAG", "False").replace("CHUNK", f"{block}_c")
    funcs[f"{block}_h"] = inner.replace("FLAG", "0").replace("CHUNK", f"{block}_h_c")
    conv = ", ".join(floats) + " = " + ", ".join(f"F({p})" for p in floats)
    call = f"(a, {params}, s, m, "
    loop = (
        f"""(a, n, {params}):
    {conv}
    bad = 0
    for blk in prange((n + BLOCK - 1) // BLOCK):
        s = blk * BLOCK
        m = min(BLOCK, n - s)
        nb = 0
        if a.shape[0] == 16 * n:
"""
        + _flagged(f"nb = {block}_h{call}True)", flags, "            ")
        + "        else:\n"
        + _flagged(f"nb = {block}{call}False)", flags, "            ")
        + """        bad += nb
    return bad
"""
    )
    return loop, funcs


#: The loops: signature and body (the ``def name_s`` is added by :func:`source`). Each
#: returns the number of poses that the NumPy path must see (its checks, its rescaling).
LOOPS = {
    "angvec": _soa_loop(
        "th, v, out, f, lo, hi",
        "f, lo, hi",
        ["F(th[s + j]) * f", "F(v[s + j, 0])", "F(v[s + j, 1])", "F(v[s + j, 2])"],
        "angvec_b(u, w, m, lo, hi)",
    ),
    # one transform (or rotation) a for all the points: its entries read once, a loop
    # over contiguous points that LLVM vectorises
    "homtrans1": """(a, p, out):
    r = ("""
    + ", ".join(f"F(a[{r}, {c}])" for r in range(3) for c in range(3))
    + """)
    if a.shape[0] == 4:
        t0, t1, t2 = F(a[0, 3]), F(a[1, 3]), F(a[2, 3])
        for i in prange(p.shape[0]):
            e = rotated_point(r, F(p[i, 0]), F(p[i, 1]), F(p[i, 2]))
            out[i, 0], out[i, 1], out[i, 2] = e[0] + t0, e[1] + t1, e[2] + t2
    else:
        for i in prange(p.shape[0]):
            e = rotated_point(r, F(p[i, 0]), F(p[i, 1]), F(p[i, 2]))
            out[i, 0], out[i, 1], out[i, 2] = e[0], e[1], e[2]
    return 0
""",
    "trexp": """(a, out, lo, hi):
    lo, hi = F(lo), F(hi)
    bad = 0
    for i in prange(a.shape[0]):
        k = a.shape[1] - 3
        x, y, z = F(a[i, k]), F(a[i, k + 1]), F(a[i, k + 2])
        n2 = x * x + y * y + z * z
        if not (lo <= n2 <= hi) and not (x == 0.0 and y == 0.0 and z == 0.0):
            bad += 1
            continue
        r = math.sqrt(n2)
        if k == 0:
            c = _abc_rot(_parts(r, r), F(1.0))
            e = rodrigues(c[0], c[1], x, y, z)
            for j in range(9):
                out[i, j // 3, j % 3] = e[j]
        else:
            c = _abc_twist(_parts(r, r), F(1.0))
            e = rodrigues(c[0], c[1], x, y, z)
            u = (F(a[i, 0]), F(a[i, 1]), F(a[i, 2]))
            t = _vmul((x, y, z), u, c[2], c[3])
            e = hom_entries(e, t)
            for j in range(16):
                out[i, j // 4, j % 4] = e[j]
    return bad
""",
}
