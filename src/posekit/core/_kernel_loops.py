"""The loops of the compiled kernels, as text: signature and body of each (the ``def``
line, the formulas they call and the compilation are :mod:`posekit.core._kernel_source`'s).

A loop reads pose ``i``'s entries (converted with ``F`` to the kernel's float type), tests
what the NumPy path would refuse or rescale (then the pose is counted in ``bad`` and
skipped: the caller runs the NumPy path, which raises its error or handles the case),
calls one formula and writes the entries. No maths lives here either.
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


#: The loop of a plan's matrix: angles ``(N, 3)``, in the order ``i0 i1 i2``, times ``f``.
MATRIX = """(x, out, f, i0, i1, i2):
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

#: The start of a loop over the matrices ``a`` (3x3 or 4x4) that reads a rotation: pose
#: ``i`` counted in ``bad`` and skipped if any entry is NaN or infinite or, with
#: ``check``, it is not a rotation to ``tol``; else its nine entries are ``r``. With
#: ``check`` the nine need no test of their own: a NaN or infinite entry makes its
#: column's squared norm NaN or infinite, which the test refuses. The sums that test the
#: other entries are pairwise (a chain of nine additions cost as much as Shepperd's method).
_READ_ROTATION = (
    """
        r = """
    + _reads("a")
    + """
        t = 0.0
        if a.shape[1] == 4:
            t = """
    + _tree([f"a[i, {j}, 3]" for j in range(3)] + [f"a[i, 3, {j}]" for j in range(4)])
    + """
        if not check:
            t = t + """
    + _tree([f"r[{j}]" for j in range(9)])
    + """
        if not (t - t == 0.0) or (check and not single_rotation_ok(r, tol)):
            bad += 1
            continue"""
)

#: After :data:`_READ_ROTATION` of a 4x4 ``a``: pose ``i`` counted and skipped if, with
#: ``check``, its bottom row is not ``(0, 0, 0, 1)`` to ``tol``.
_BOTTOM = """
        if check and a.shape[1] == 4:
            b0, b1, b2, b3 = F(a[i, 3, 0]), F(a[i, 3, 1]), F(a[i, 3, 2]), F(a[i, 3, 3])
            if not (max(abs(b0), abs(b1), abs(b2), abs(b3 - F(1.0))) <= tol):
                bad += 1
                continue"""

#: Poses per block of the blocked loops (:data:`ANGLES`).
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


def _flat_reads(a: str) -> str:
    """The nine rotation entries of pose i of ``a``, flat (``16 i`` + ... with ``hom``,
    ``9 i`` + ... without: constant strides once ``hom`` is constant)."""
    return (
        "("
        + ", ".join(
            f"F({a}[i * w + ({4 * r + c} if hom else {3 * r + c})])"
            for r in range(3)
            for c in range(3)
        )
        + ")"
    )


#: The block of a plan's angles (inlined into :data:`ANGLES`): poses ``s`` to ``s + m``
#: of the flat rotations (or transforms, ``hom``) ``a``, one straight-line loop, which
#: LLVM vectorises: the test (``nb`` counts the poses that fail; what such a pose gets is
#: garbage, the caller discards it and runs the NumPy path), the formula, the angles
#: ``e[i0], e[i1], e[i2]`` times ``g`` (chosen by selects) into the flat ``out``.
ANGLES_BLOCK = (
    """(a, out, s, m, tol, check, lock, zero_last, flip, hom, i0, i1, i2, g):
    w = 16 if hom else 9
    a, out = a[s * w : (s + m) * w], out[3 * s : 3 * (s + m)]
    nb = 0
    for i in range(m):
        r = """
    + _flat_reads("a")
    + """
        t = F(0.0)
        if hom:
            t = """
    + _tree([f"F(a[i * 16 + {k}])" for k in (3, 7, 11, 12, 13, 14, 15)])
    + """
        t = t if check else t + """
    + _tree([f"r[{j}]" for j in range(9)])
    + """
        ok = (t - t == 0.0) & (single_rotation_ok(r, tol) | (not check))
        nb += 0 if ok else 1
        e = PLAN(r, zero_last, lock)
        if flip:
            e = zyz_flip(r, e, lock)
"""
    + "".join(
        f"        out[3 * i + {c}] = (e[0] if {k} == 0 else (e[1] if {k} == 1 else e[2])) * g\n"
        for c, k in enumerate(("i0", "i1", "i2"))
    )
    + """    return nb
"""
)

#: The loop of a plan's angles: ``a`` the flat ``(N, 3, 3)`` rotations or ``(N, 4, 4)``
#: transforms (C order), ``out`` the flat ``(N, 3)`` angles, written in the order
#: ``i0 i1 i2``, times ``g``. Blocks of :data:`BLOCK` poses, each by :data:`ANGLES_BLOCK`
#: called with its flags constant.
ANGLES = (
    """(a, out, tol, check, lock, zero_last, flip, i0, i1, i2, g):
    tol, lock, g = F(tol), F(lock), F(g)
    n = out.shape[0] // 3
    hom = a.shape[0] == 16 * n
    bad = 0
    for blk in prange((n + BLOCK - 1) // BLOCK):
        s = blk * BLOCK
        m = min(BLOCK, n - s)
        nb = 0
"""
    + _flagged(
        "nb = BLOCK_PLAN(a, out, s, m, tol, check, lock, zero_last, flip, hom, i0, i1, i2, g)",
        ("zero_last", "flip", "hom"),
        "        ",
    )
    + """        bad += nb
    return bad
"""
)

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
    "r2q": """(a, out, tol, check):
    tol = F(tol)
    bad = 0
    for i in prange(a.shape[0]):"""
    + _READ_ROTATION
    + """
        q = shepperd_select(r)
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
    bad = 0
    for i in prange(v.shape[0]):
        t = F(th[i]) * f
        x, y, z = F(v[i, 0]), F(v[i, 1]), F(v[i, 2])
        n2 = x * x + y * y + z * z
        if x == 0.0 and y == 0.0 and z == 0.0 and t == 0.0:
            n2 = F(1.0)
        if not (lo <= n2 <= hi) or not (t - t == 0.0):
            bad += 1
            continue
        e = rodrigues_axis(t, x, y, z, n2)
        for j in range(9):
            out[i, j // 3, j % 3] = e[j]
        if out.shape[1] == 4:
            for j in range(3):
                out[i, j, 3] = out[i, 3, j] = 0.0
            out[i, 3, 3] = 1.0
    return bad
""",
    "tr2angvec": """(a, theta, axis, tol, check, f, lo):
    tol, f, lo = F(tol), F(f), F(lo)
    bad = 0
    for i in prange(a.shape[0]):"""
    + _READ_ROTATION
    + """
        w, x, y, z = shepperd_select(r)
        n2 = x * x + y * y + z * z
        if n2 < lo and not (x == 0.0 and y == 0.0 and z == 0.0):
            bad += 1
            continue
        e = quaternion_angvec(w, x, y, z, n2, F(1.0))
        theta[i] = e[0] / f
        axis[i, 0], axis[i, 1], axis[i, 2] = e[1], e[2], e[3]
    return bad
""",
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
    "trlog_v": """(a, out, tol, check):
    tol = F(tol)
    bad = 0
    for i in prange(a.shape[0]):"""
    + _READ_ROTATION
    + _BOTTOM
    + """
        w, theta = _so3_log(shepperd_select(r))
        if a.shape[1] == 4:
            t = (F(a[i, 0, 3]), F(a[i, 1, 3]), F(a[i, 2, 3]))
            v = _vmul(w, t, F(-0.5), _d(theta))
            out[i, 0], out[i, 1], out[i, 2] = v[0], v[1], v[2]
            out[i, 3], out[i, 4], out[i, 5] = w[0], w[1], w[2]
        else:
            out[i, 0], out[i, 1], out[i, 2] = w[0], w[1], w[2]
    return bad
""",
    "trlog_m": """(a, out, tol, check):
    tol = F(tol)
    bad = 0
    for i in prange(a.shape[0]):"""
    + _READ_ROTATION
    + _BOTTOM
    + """
        w, theta = _so3_log(shepperd_select(r))
        e = skew_entries(w[0], w[1], w[2])
        for j in range(9):
            out[i, j // 3, j % 3] = e[j]
        if a.shape[1] == 4:
            t = (F(a[i, 0, 3]), F(a[i, 1, 3]), F(a[i, 2, 3]))
            v = _vmul(w, t, F(-0.5), _d(theta))
            for j in range(3):
                out[i, j, 3] = v[j]
                out[i, 3, j] = 0.0
            out[i, 3, 3] = 0.0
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
