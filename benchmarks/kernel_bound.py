"""What bounds the tr2eul kernel: its three ``atan2``, measured.

``python -m benchmarks.kernel_bound`` times, in one process and interleaved, on N random
rotations (float64 and float32, one thread and numba's threads):

- the copy floor (:mod:`benchmarks.floors_copy`: read 9 and write 3 numbers per pose);
- the ``tr2eul`` kernel as posekit generates it (``ang_ZYZ``, the loop ``tr2eul`` calls,
  with the same arguments);
- the same kernel text with its ``atan2`` (:func:`posekit.core._kernel_math.atan2`)
  replaced by a division ``y / x``: everything else (the loads, the rotation check, the
  ``hypot``, the undoing of the first angle, the stores) is unchanged.

The difference of the last two is what the three ``atan2`` of a pose cost; the last one
is how near the floor the kernel could get with a free ``atan2``. The header says which
vector width LLVM used (``zmm``: 512 bits, ``ymm``: 256), read off the compiled loop:
numba targets 256-bit vectors on AVX-512 CPUs unless ``NUMBA_CPU_FEATURES`` says
otherwise (docs/install.md). Needs numba; the stubbed kernel's values are wrong by design
and never leave this script.
"""

from __future__ import annotations

import argparse
import os
import re
import time
from typing import Any

import numpy as np

from . import allocator, floors_copy

STUB = "    return y / x"


def _stubbed(text: str) -> str:
    """The kernel source ``text`` with the body of posekit's atan2 replaced by ``y / x``."""
    head = "def _km_atan2(y, x):\n"
    i = text.index(head) + len(head)
    j = text.index("\n\n", i)
    return text[:i] + STUB + text[j:]


def _width(mod: Any, flat: Any, args: tuple[Any, ...]) -> str:
    """The vector width of the serial loop (the threaded one runs the same blocks; numba
    compiles its body apart, where inspect_asm does not show it), compiled afresh: numba
    does not show the code of a cached function."""
    import numba

    fn = numba.njit(error_model="numpy")(mod.ang_ZYZ_s.py_func)
    fn(flat[:9], 1, np.empty(3, flat.dtype), *args)
    asm = "\n".join(fn.inspect_asm().values())
    # the wider of the registers most of its divisions and products use
    ops = re.findall(r"\bv(?:div|mul)p[sd]\s+[^\n]*?\b([yz]mm)", asm)
    if not ops:
        return "scalar"
    return "512-bit (zmm)" if ops.count("zmm") > ops.count("ymm") else "256-bit (ymm)"


def _best(call: Any, reps: int) -> float:
    call()
    best = float("inf")
    for _ in range(reps):
        t = time.perf_counter()
        call()
        best = min(best, time.perf_counter() - t)
    return best


def _calls(R: np.ndarray, ftype: str) -> tuple[dict[str, Any], str]:
    """The three timed calls on the rotations ``R`` and the kernel's vector width."""
    from posekit.core import _kernel_source as ks
    from posekit.core import _kernels
    from posekit.core.euler import lock_tol

    n, dtype = len(R), R.dtype
    text = ks.source(ftype)
    mods = {"kernel": ks.load(text), "stubbed": ks.load(_stubbed(text))}
    a, tol = _kernels._rotations(R, True, None)
    flat = _kernels._flat_c(a)
    args = (tol, True, lock_tol(a.dtype), False, False, 0, 1, 2, 1.0)

    def kernel(mod: Any) -> Any:
        loop = mod.ang_ZYZ_p

        def call() -> np.ndarray:
            out = np.empty(n * 3, dtype)
            loop(flat, n, out, *args)
            return out

        return call

    floor_loop = floors_copy._loop(9, 3, True)
    src = np.ascontiguousarray(R.reshape(n, 9))

    def floor() -> np.ndarray:
        out = np.empty((n, 3), dtype)
        floor_loop(src, out)
        return out

    calls = {"floor": floor, **{k: kernel(m) for k, m in mods.items()}}
    return calls, _width(mods["kernel"], flat, args)


def measure(n: int, reps: int = 9, rounds: int = 3) -> list[dict[str, Any]]:
    """Rows of ns per pose: floor, kernel, kernel with atan2 stubbed, per dtype and threads."""
    import numba

    import posekit as pk

    rows = []
    R64 = pk.rand_r(np.random.default_rng(0), (n,))
    for dtype, ftype in ((np.float64, "float"), (np.float32, "np.float32")):
        calls, width = _calls(R64.astype(dtype), ftype)
        for threads in sorted({1, numba.config.NUMBA_NUM_THREADS}):
            numba.set_num_threads(threads)
            best = {k: float("inf") for k in calls}
            for _ in range(rounds):  # interleaved: the machine's drift hits all alike
                for k, c in calls.items():
                    best[k] = min(best[k], _best(c, reps))
            ns = {k: v / n * 1e9 for k, v in best.items()}
            rows.append({"dtype": np.dtype(dtype).name, "threads": threads, "width": width, **ns})
    return rows


def table(rows: list[dict[str, Any]]) -> str:
    """The rows as a Markdown table."""
    lines = [
        "| dtype | threads | vectors | copy floor | tr2eul kernel | atan2 stubbed "
        "| kernel / floor | stubbed / floor | atan2's share |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        f, k, s = r["floor"], r["kernel"], r["stubbed"]
        lines.append(
            f"| {r['dtype']} | {r['threads']} | {r['width']} | {f:.2f} | {k:.2f} | {s:.2f} "
            f"| {k / f:.2f}x | {s / f:.2f}x | {(k - s) / k:.0%} |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.kernel_bound", description=__doc__)
    p.add_argument("--n", type=int, default=1_000_000, help="poses (default 1e6)")
    args = p.parse_args(argv)
    if not floors_copy.numba_here():
        p.error("needs numba (pip install -e '.[bench]')")
    pinned = allocator.pin()
    rows = measure(args.n)
    feats = os.environ.get("NUMBA_CPU_FEATURES")
    print(f"N = {args.n}, ns per pose, best of interleaved runs; allocator: {pinned}")
    print("NUMBA_CPU_FEATURES:", "unset" if feats is None else f"set ({feats[-40:]!r} at its end)")
    print(table(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
