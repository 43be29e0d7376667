"""The C allocator's handling of large arrays, pinned for the timed runs.

A batch's output of a million poses (24 MB for three angles in float64) is allocated in
every timed call, by posekit, by the peers and by the copy floor alike. glibc's malloc
serves such a block either from fresh pages of its own (``mmap``; the first write to each
page then faults, a few ns per pose here) or from memory it freed before (no fault), and
which one it picks depends on the history of the process: its thresholds move with the
blocks freed so far (``mallopt(3)``, "dynamic mmap threshold"), and freed memory at the top
of the heap goes back to the system past the trim threshold. The same loop then measured
2x apart from one full run to the next.

:func:`pin` fixes both thresholds at the values a long-running process settles into:
blocks below 32 MiB (glibc's largest mmap threshold) come from the heap and freed memory
stays there, so repeated calls reuse it, as a program calling a conversion in a loop does;
blocks of 32 MiB and more are mapped afresh in every call, for every library alike. Every
variant of a case is measured under the same setting. Only glibc is pinned; elsewhere the
report says the allocator was left as it was.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import platform

#: mallopt's parameter numbers (malloc.h) and the pinned values.
M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3
MMAP_THRESHOLD = 32 << 20
TRIM_THRESHOLD = 1 << 30

_STATE: dict[str, str] = {}


def pin() -> str:
    """Pin glibc's mmap and trim thresholds (once per process); what was done, in words."""
    if "done" not in _STATE:
        _STATE["done"] = _pin()
    return _STATE["done"]


def _pin() -> str:
    if platform.libc_ver()[0] != "glibc":
        return "not glibc: left as it was"
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        ok = libc.mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD) == 1
        ok = ok and libc.mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD) == 1
    except (OSError, AttributeError):
        ok = False
    if not ok:
        return "glibc, mallopt refused: left as it was"
    return "glibc, pinned: mmap threshold 32 MiB, trim threshold 1 GiB (benchmarks/allocator.py)"
