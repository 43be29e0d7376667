"""Clocks: timeit-style interleaved repeats, and peak memory through tracemalloc."""

from __future__ import annotations

import gc
import math
import time
import timeit
import tracemalloc
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from .registry import Timed


@dataclass(frozen=True)
class Settings:
    """How long to measure.

    Single calls: ``rounds`` measurements per variant, each of ``number`` calls chosen so
    that it lasts about ``single_target`` seconds. Batches: N = ``batch_n`` elements,
    ``batch_rounds`` measurements of at least ``batch_target`` seconds; a variant whose one
    call would exceed ``batch_cap`` seconds at N (a Python loop over poses) runs at the
    largest power of ten whose call takes at most ``batch_slow`` seconds, and the table
    says so.
    """

    quick: bool
    single_target: float
    single_rounds: int
    batch_n: int
    batch_rounds: int
    batch_target: float
    batch_cap: float
    batch_slow: float
    sweep: tuple[int, ...]
    sweep_rounds: int

    def describe(self) -> str:
        return (
            f"single calls: {self.single_rounds} rounds of about "
            f"{self.single_target * 1e3:g} ms each per variant; batches: N = "
            f"{self.batch_n:,}, {self.batch_rounds} rounds (a variant slower than "
            f"{self.batch_cap:g} s a call runs at the N that takes {self.batch_slow:g} s); "
            "scaling: N = " + ", ".join(f"10^{round(math.log10(n))}" for n in self.sweep)
        )


FULL = Settings(
    quick=False,
    single_target=0.025,
    single_rounds=7,
    batch_n=10**6,
    batch_rounds=3,
    batch_target=0.05,
    batch_cap=1.0,
    batch_slow=0.3,
    sweep=tuple(10**k for k in range(2, 8)),
    sweep_rounds=3,
)
QUICK = Settings(
    quick=True,
    single_target=0.002,
    single_rounds=3,
    batch_n=10**4,
    batch_rounds=3,
    batch_target=0.005,
    batch_cap=0.3,
    batch_slow=0.03,
    sweep=(10**2, 10**3, 10**4),
    sweep_rounds=3,
)


def once(fn: Timed) -> float:
    """Seconds of one call, garbage collection off."""
    return timeit.Timer(fn).timeit(1)


def calibrate(fn: Timed, target: float) -> int:
    """The number of calls that makes one measurement last about ``target`` seconds."""
    number = 1
    while True:
        t = timeit.Timer(fn).timeit(number)
        if t >= 0.2 * target or number >= 10**7:
            return max(1, round(number * target / max(t, 1e-9)))
        number *= 10 if t < 0.02 * target else 2


def interleaved(fns: Sequence[Timed], numbers: Sequence[int], rounds: int) -> list[list[float]]:
    """Seconds per call of each function: ``rounds`` rounds, round-robin over the functions.

    Each round starts one function later, so that no variant always runs first (or right
    after a given other one).
    """
    times: list[list[float]] = [[] for _ in fns]
    k = len(fns)
    for r in range(rounds):
        for j in range(k):
            i = (j + r) % k
            t = timeit.Timer(fns[i]).timeit(numbers[i])
            times[i].append(t / numbers[i])
    return times


def traced_call(fn: Timed) -> tuple[Any, float, int]:
    """One call under tracemalloc: its result, seconds, and the peak bytes allocated.

    NumPy reports its buffers to tracemalloc. The result is alive at the end of the call,
    so it is part of the peak.
    """
    gc.collect()
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        base, _ = tracemalloc.get_traced_memory()
        start = time.perf_counter()
        result = fn()
        seconds = time.perf_counter() - start
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    return result, seconds, peak - base


def quantiles(values: Sequence[float]) -> tuple[float, float, float]:
    """Lower quartile, median and upper quartile (linear interpolation)."""
    v = sorted(values)

    def at(p: float) -> float:
        x = p * (len(v) - 1)
        lo = math.floor(x)
        hi = min(lo + 1, len(v) - 1)
        return v[lo] + (v[hi] - v[lo]) * (x - lo)

    return at(0.25), at(0.5), at(0.75)
