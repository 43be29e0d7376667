"""The loops of the compiled kernels, as text: signature and body of each (the ``def``
line, the formulas they call and the compilation are :mod:`posekit.core._kernel_source`'s).

A loop reads pose ``i``'s entries (converted with ``F`` to the kernel's float type), tests
what the NumPy path would refuse or rescale (then the pose is counted in ``bad`` and
skipped: the caller runs the NumPy path, which raises its error or handles the case),
calls one formula and writes the entries. No maths lives here either. The blocked loops
(:data:`MATRIX`, ``angvec``) skip nothing: they count such a pose and compute garbage for
it, in a loop LLVM vectorises (the caller discards the result when any is counted).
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


#: Poses per block of :data:`MATRIX` (the buffers of a block stay in the L1 cache).
BLOCK = 256

#: The loop of a plan's matrix (``out`` 3x3, or 4x4 with no translation): angles
#: ``(N, 3)``, in the order ``i0 i1 i2``, times ``f``.
#: Vectorised: per block of :data:`BLOCK` poses the angles are read into ``u`` ``(3, B)``,
#: :data:`MATRIX_BLOCK` writes the entries into ``w`` ``(9, B)``, and ``w`` is written
#: back transposed.
MATRIX = """(x, out, f, i0, i1, i2):
    f = F(f)
    n = x.shape[0]
    bad = 0
    for blk in prange((n + BLOCK - 1) // BLOCK):
        lo = blk * BLOCK
        m = min(BLOCK, n - lo)
        u = np.empty((3, BLOCK), out.dtype)
        w = np.empty((9, BLOCK), out.dtype)
        for j in range(m):
            u[0, j] = F(x[lo + j, i0]) * f
            u[1, j] = F(x[lo + j, i1]) * f
            u[2, j] = F(x[lo + j, i2]) * f
        bad += BLOCKFN(u, w, m)
        for j in range(m):
            for k in range(9):
                out[lo + j, k // 3, k % 3] = w[k, j]
            if out.shape[1] == 4:
                for k in range(3):
                    out[lo + j, k, 3] = out[lo + j, 3, k] = 0.0
                out[lo + j, 3, 3] = 1.0
    return bad
"""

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

#: The loop of a plan's angles: written in the order ``i0 i1 i2``, times ``g``.
ANGLES = (
    """(a, out, tol, check, lock, zero_last, flip, i0, i1, i2, g):
    tol, lock, g = F(tol), F(lock), F(g)
    bad = 0
    for i in prange(a.shape[0]):"""
    + _READ_ROTATION
    + """
        e = PLAN(r, zero_last, lock)
        if flip:
            e = zyz_flip(r, e, lock)
        out[i, 0], out[i, 1], out[i, 2] = e[i0] * g, e[i1] * g, e[i2] * g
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
    n = v.shape[0]
    bad = 0
    for blk in prange((n + BLOCK - 1) // BLOCK):
        s = blk * BLOCK
        m = min(BLOCK, n - s)
        u = np.empty((4, BLOCK), out.dtype)
        w = np.empty((9, BLOCK), out.dtype)
        for j in range(m):
            u[0, j] = F(th[s + j]) * f
            u[1, j], u[2, j], u[3, j] = F(v[s + j, 0]), F(v[s + j, 1]), F(v[s + j, 2])
        bad += angvec_b(u, w, m, lo, hi)
        for j in range(m):
            for k in range(9):
                out[s + j, k // 3, k % 3] = w[k, j]
            if out.shape[1] == 4:
                for k in range(3):
                    out[s + j, k, 3] = out[s + j, 3, k] = 0.0
                out[s + j, 3, 3] = 1.0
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
