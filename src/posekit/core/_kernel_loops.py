"""The loops of the compiled kernels, as text: signature and body of each (the ``def``
line, the formulas they call and the compilation are :mod:`posekit.core._kernel_source`'s).

A loop reads pose ``i``'s entries (converted with ``F`` to the kernel's float type), tests
what the NumPy path would refuse or rescale (then the pose is counted in ``bad``: the
caller runs the NumPy path, which raises its error or handles the case), calls one formula
and writes the entries. The loops over rotations (:data:`BLOCKED`) do so in blocks with
no branch on a value (a counted pose is computed too, its garbage discarded), over flat
arrays with constant strides; the loops over angles (:data:`MATRIX`, ``angvec``) copy a
block into component-first buffers and run a straight-line inner loop on them: LLVM
vectorises both. The others skip a counted pose (``continue``). No maths lives here
either.
"""

from __future__ import annotations


def _top(a: str) -> str:
    """The twelve entries of the top three rows of the 4x4 pose i of ``a``."""
    return "(" + ", ".join(f"F({a}[i, {r}, {c}])" for r in range(3) for c in range(4)) + ")"


def _reads(a: str) -> str:
    """``(F(a[i, 0, 0]), F(a[i, 0, 1]), ...)``: the nine rotation entries of pose i."""
    return "(" + ", ".join(f"F({a}[i, {r}, {c}])" for r in range(3) for c in range(3)) + ")"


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

#: The loop of a plan's matrix (``out`` 3x3, or 4x4 with no translation): angles
#: ``(N, 3)``, in the order ``i0 i1 i2``, times ``f``.
#: Vectorised: per block of :data:`SOA_BLOCK` poses the angles are read into ``u`` ``(3, B)``,
#: :data:`MATRIX_BLOCK` writes the entries into ``w`` ``(9, B)``, and ``w`` is written
#: back transposed.
MATRIX = (
    """(x, out, f, i0, i1, i2):
    f = F(f)
    n = x.shape[0]
    bad = 0
    for blk in prange((n + SOA_BLOCK - 1) // SOA_BLOCK):
        s = blk * SOA_BLOCK
        m = min(SOA_BLOCK, n - s)
        u = np.empty((3, SOA_BLOCK), out.dtype)
        w = np.empty((9, SOA_BLOCK), out.dtype)
        for j in range(m):
            u[0, j] = F(x[s + j, i0]) * f
            u[1, j] = F(x[s + j, i1]) * f
            u[2, j] = F(x[s + j, i2]) * f
        bad += BLOCKFN(u, w, m)"""
    + _WRITE_BACK
)

#: Poses per block of the blocked loops (:data:`BLOCKED`).
BLOCK = 1024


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


#: The inner loop of :data:`MATRIX` (one function for its serial and threaded loops:
#: compiled once): a straight-line loop over contiguous rows (no ``continue``; sine and
#: cosine of :mod:`posekit.core._kernel_math`) that LLVM vectorises. A pose with an angle
#: not finite or beyond ``LIMIT`` is counted (its entries are garbage: the caller then
#: runs the NumPy path).
MATRIX_BLOCK = (
    """(u, w, m):
    bad = 0
    for j in range(m):
        a, b, c = u[0, j], u[1, j], u[2, j]
        bad += not ((abs(a) <= LIMIT) & (abs(b) <= LIMIT) & (abs(c) <= LIMIT))
        e = PLAN(a, b, c)
"""
    + "".join(f"        w[{k}, j] = e[{k}]\n" for k in range(9))
    + """    return bad
"""
)

#: The inner loops of blocked loops (as :data:`MATRIX_BLOCK`), each compiled once: name
#: and body. ``angvec_b``: the angle and axis ``u`` ``(4, B)`` to the entries ``w``; a
#: pose whose squared norm is outside ``[lo, hi]`` (the zero axis with angle 0 counts as
#: 1) or whose angle is not finite or beyond ``LIMIT`` is counted.
INNER = {
    "angvec_b": """(u, w, m, lo, hi):
    bad = 0
    for j in range(m):
        t, x, y, z = u[0, j], u[1, j], u[2, j], u[3, j]
        n2 = x * x + y * y + z * z
        n2 = F(1.0) if (x == 0.0) & (y == 0.0) & (z == 0.0) & (t == 0.0) else n2
        bad += not ((lo <= n2) & (n2 <= hi) & (abs(t) <= LIMIT))
        e = rodrigues_axis(t, x, y, z, n2)
"""
    + "".join(f"        w[{k}, j] = e[{k}]\n" for k in range(9))
    + """    return bad
""",
}

#: The start of a blocked loop's pose ``i`` (flat ``a``: 9 or, ``hom``, 16 entries a pose):
#: ``nb`` counts it if an entry is NaN or infinite or, with ``check``, it is not a rotation
#: to ``tol``; its nine rotation entries are ``r``. With ``check`` the nine need no test of
#: their own: a NaN or infinite entry makes its column's squared norm NaN or infinite,
#: which the test refuses. Pairwise sums test the other entries. No branch on a value.
_READ_ROTATION = (
    """
        r = ("""
    + ", ".join(_at(3 * r + c, 4 * r + c) for r in range(3) for c in range(3))
    + """)
        t = F(0.0)
        if hom:
            t = """
    + _tree([_at(k) for k in (3, 7, 11, 12, 13, 14, 15)])
    + """
        t = t if check else t + """
    + _tree([f"r[{j}]" for j in range(9)])
    + """
        ok = (t - t == 0.0) & (single_rotation_ok(r, tol) | (not check))
        nb += 0 if ok else 1"""
)

#: After :data:`_READ_ROTATION` of a 4x4 pose: counted if, with ``check``, its bottom row
#: is not ``(0, 0, 0, 1)`` to ``tol``.
_BOTTOM = (
    """
        if hom:
            bm = max(abs("""
    + "), abs(".join(_at(k) for k in (12, 13, 14))
    + "), abs("
    + _at(15)
    + """ - F(1.0)))
            nb += 1 if check & (not (bm <= tol)) else 0"""
)


def _writes(out: str, stride: int, values: list[str]) -> str:
    """Assignments of ``values`` to ``out[stride * i + k]``, k = 0, 1, ..."""
    return "".join(f"\n        {out}[{stride} * i + {k}] = {v}" for k, v in enumerate(values))


_ANGLES_PARAMS = "out, tol, check, lock, zero_last, flip, i0, i1, i2, g"
_ANGLES_WRITE = _writes(
    "out",
    3,
    [f"(e[0] if {k} == 0 else (e[1] if {k} == 1 else e[2])) * g" for k in ("i0", "i1", "i2")],
)
_ANGLES_BODY = "\n        e = PLAN(r, zero_last, lock)" + _ANGLES_WRITE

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
        nb += 1 if (n2 < lo) & ((x != 0.0) | (y != 0.0) | (z != 0.0)) else 0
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
    # a plan's angles (PLAN: its extract), written in the order i0 i1 i2, times g; flip
    # (zyz_flip) only in ZYZ's (the one plan that takes it: fewer loops to compile)
    "ang": (_ANGLES_PARAMS, (("out", "3"),), ("zero_last",), _ANGLES_BODY),
    "ang_ZYZ": (
        _ANGLES_PARAMS,
        (("out", "3"),),
        ("zero_last", "flip"),
        _ANGLES_BODY.replace(
            _ANGLES_WRITE,
            "\n        if flip:\n            e = zyz_flip(r, e, lock)" + _ANGLES_WRITE,
        ),
    ),
}


def blocked(name: str, block: str) -> tuple[str, str]:
    """The signatures and bodies of the blocked loop ``name`` of :data:`BLOCKED` and of
    its block (called ``block``; forceinline): the floats of the params converted with
    ``F``, the blocks threaded with ``prange``."""
    params, outs, flags, body = BLOCKED[name]
    floats = [p for p in params.split(", ") if p in ("tol", "lock", "g", "f", "lo")]
    slices = "".join(f"\n    {o} = {o}[s * {k} : (s + m) * {k}]" for o, k in outs)
    inner = f"""(a, {params}, s, m, hom):
    stride = 16 if hom else 9
    a = a[s * stride : (s + m) * stride]{slices}
    nb = 0
    for i in range(m):{_READ_ROTATION}{body}
    return nb
"""
    conv = ", ".join(floats) + " = " + ", ".join(f"F({p})" for p in floats)
    loop = (
        f"""(a, n, {params}):
    {conv}
    hom = a.shape[0] == 16 * n
    bad = 0
    for blk in prange((n + BLOCK - 1) // BLOCK):
        s = blk * BLOCK
        m = min(BLOCK, n - s)
        nb = 0
"""
        + _flagged(f"nb = {block}(a, {params}, s, m, hom)", (*flags, "hom"), "        ")
        + """        bad += nb
    return bad
"""
    )
    return loop, inner


#: The loops: signature and body (the ``def name_s`` is added by :func:`source`). Each
#: returns the number of poses that the NumPy path must see (its checks, its rescaling).
LOOPS = {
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
    "q2r": """(a, out, lo, hi):
    lo, hi = F(lo), F(hi)
    bad = 0
    for i in prange(a.shape[0]):
        w, x, y, z = F(a[i, 0]), F(a[i, 1]), F(a[i, 2]), F(a[i, 3])
        n2 = w * w + x * x + y * y + z * z
        if not (lo <= n2 <= hi):
            bad += 1
            continue
        e = r_entries(w, x, y, z, F(2.0) / n2)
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
    "angvec": """(th, v, out, f, lo, hi):
    f, lo, hi = F(f), F(lo), F(hi)
    n = v.shape[0]
    bad = 0
    for blk in prange((n + SOA_BLOCK - 1) // SOA_BLOCK):
        s = blk * SOA_BLOCK
        m = min(SOA_BLOCK, n - s)
        u = np.empty((4, SOA_BLOCK), out.dtype)
        w = np.empty((9, SOA_BLOCK), out.dtype)
        for j in range(m):
            u[0, j] = F(th[s + j]) * f
            u[1, j], u[2, j], u[3, j] = F(v[s + j, 0]), F(v[s + j, 1]), F(v[s + j, 2])
        bad += angvec_b(u, w, m, lo, hi)"""
    + _WRITE_BACK,
    "homtrans": """(a, p, out):
    for i in prange(p.shape[0]):
        x, y, z = F(p[i, 0]), F(p[i, 1]), F(p[i, 2])
        e = rotated_point("""
    + _reads("a")
    + """, x, y, z)
        if a.shape[2] == 4:
            for j in range(3):
                out[i, j] = e[j] + F(a[i, j, 3])
        else:
            for j in range(3):
                out[i, j] = e[j]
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
