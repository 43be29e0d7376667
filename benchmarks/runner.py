"""Run cases: check every variant against the reference, then time the correct ones together.

Per case: each variant that can run is prepared and its result compared with the
reference (posekit's result, itself compared with the NumPy floor's), on the generic input
and on the case's special inputs. A variant wrong on the generic input is reported "wrong"
and not timed; one wrong only on special inputs is timed and reported "edge" with the
inputs it gets wrong. Then all correct variants are timed in interleaved rounds and, for
batches, their peak memory is measured in one more call each.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from .registry import Case, Edge, Inputs, Timed, Variant
from .timing import Settings, calibrate, interleaved, once, quantiles, traced_call

SEED = 20240601
SWEEP_LIBS = ("posekit", "posekit.numpy", "numpy", "scipy", "scipy.fast")


@dataclass
class Result:
    """What one variant of one case gave."""

    case: Case
    variant: Variant
    status: str = "ok"  # ok | edge | wrong | error | n/a | not installed
    detail: str = ""
    times: list[float] = field(default_factory=list)  # s per call, or s per element
    n: int = 0  # elements per call (batches)
    number: int = 0  # calls per measurement
    mem: float | None = None  # peak extra memory / output size
    peak: int | None = None  # peak bytes traced during the first call (batches)

    @property
    def lib(self) -> str:
        return self.variant.lib

    @property
    def timed(self) -> bool:
        return self.status in ("ok", "edge") and bool(self.times)

    @property
    def median(self) -> float:
        return quantiles(self.times)[1]

    @property
    def spread(self) -> float:
        """Interquartile range relative to the median."""
        q1, q2, q3 = quantiles(self.times)
        return (q3 - q1) / q2 if q2 else 0.0

    def as_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {
            "case": self.case.ident,
            "lib": self.lib,
            "call": self.variant.call,
            "status": self.status,
            "detail": self.detail,
            "n": self.n,
            "number": self.number,
            "times": self.times,
            "mem": self.mem,
        }
        if self.timed:
            q1, q2, q3 = quantiles(self.times)
            d.update(median=q2, q1=q1, q3=q3)
        return d


def _describe(exc: BaseException) -> str:
    text = f"{type(exc).__name__}: {exc}".replace("\n", " ")
    return text if len(text) <= 160 else text[:157] + "..."


def error_of(case: Case, x: Inputs, ref: Any, got: Any) -> float:
    """``case.error``, infinite when the result cannot even be compared."""
    try:
        return float(case.error(x, ref, got))
    except Exception:
        return math.inf


def _nbytes(x: Any) -> int:
    if isinstance(x, tuple | list):
        return sum(_nbytes(v) for v in x)
    return int(np.asarray(x).nbytes)


@dataclass
class Outcome:
    """One checked call of a variant: its timed function, result and memory."""

    fn: Timed | None = None
    got: Any = None
    peak: int | None = None  # bytes, batches only
    error: str = ""


class Checker:
    """Inputs, and each variant's first call on them, per batch size (cached).

    The first call of every variant is its correctness check and, for batches, is traced
    for peak memory (it is not timed: it may compile). posekit's and the floor's first
    calls double as the references.
    """

    def __init__(self, case: Case, runnable: Sequence[Variant]) -> None:
        self.case = case
        by_lib = {v.lib: v for v in runnable}
        self.posekit = by_lib.get("posekit")
        self.floor = by_lib.get("numpy") or by_lib.get("math")
        self._inputs: dict[int, Inputs] = {}
        self._outcomes: dict[tuple[int, int], Outcome] = {}
        self._edges: list[tuple[Edge, Any, Any]] | None = None

    def inputs(self, n: int) -> Inputs:
        if n not in self._inputs:
            self._inputs[n] = self.case.make(np.random.default_rng(SEED), n)
        return self._inputs[n]

    def outcome(self, v: Variant, n: int) -> Outcome:
        key = (id(v), n)
        if key not in self._outcomes:
            o = Outcome()
            try:
                o.fn = v.prepare(self.inputs(n))
                if n:
                    result, _, o.peak = traced_call(o.fn)
                else:
                    result = o.fn()
                o.got = v.read(result)
            except Exception as exc:
                o.error = _describe(exc)
            self._outcomes[key] = o
        return self._outcomes[key]

    def _got(self, v: Variant | None, n: int) -> Any:
        if v is None:
            return None
        o = self.outcome(v, n)
        return None if o.error else o.got

    def reference(self, n: int) -> Any:
        """posekit's result (the floor's where posekit has none), what peers are judged by."""
        mine = self._got(self.posekit, n)
        return mine if mine is not None else self._got(self.floor, n)

    def floor_reference(self, n: int) -> Any:
        """The NumPy (or math) floor's result, what posekit is judged by."""
        return self._got(self.floor, n)

    def _edge_result(self, v: Variant | None, x: Inputs) -> Any:
        if v is None:
            return None
        try:
            return v.read(v.prepare(x)())
        except Exception:
            return None

    def edges(self) -> list[tuple[Edge, Any, Any]]:
        """The special inputs with posekit's and the floor's results on them."""
        if self._edges is None:
            self._edges = []
            for e in self.case.edges():
                mine = None if e.raises else self._edge_result(self.posekit, e.inputs)
                floor = None if e.raises else self._edge_result(self.floor, e.inputs)
                self._edges.append((e, floor if mine is None else mine, floor))
        return self._edges

    def judged_by_floor(self, v: Variant) -> bool:
        return v is self.posekit and self.floor is not None


def _check_edges(checker: Checker, v: Variant) -> list[str]:
    failed = []
    by_floor = checker.judged_by_floor(v)
    for edge, mine, floor in checker.edges():
        ref = floor if by_floor else mine
        try:
            got = v.read(v.prepare(edge.inputs)())
        except Exception as exc:
            if not edge.raises:
                failed.append(f"{edge.label} ({_describe(exc)})")
            continue
        if edge.raises:
            failed.append(f"does not reject {edge.label}")
            continue
        err = error_of(checker.case, edge.inputs, ref, got)
        if not err <= checker.case.atol:
            failed.append(f"{edge.label} (error {err:.1e})")
    return failed


def check(checker: Checker, r: Result, n: int) -> Timed | None:
    """Check ``r``'s variant at batch size ``n`` (0: single); the timed call if correct."""
    v = r.variant
    o = checker.outcome(v, n)
    if o.error:
        r.status, r.detail = "error", o.error
        return None
    r.peak = o.peak
    if not v.checked:
        r.detail = "not checked: reads the input and writes the output, no maths"
        return o.fn
    ref = checker.floor_reference(n) if checker.judged_by_floor(v) else checker.reference(n)
    err = error_of(checker.case, checker.inputs(n), ref, o.got)
    if not err <= checker.case.atol:
        r.status, r.detail = "wrong", f"max error {err:.1e} on generic inputs"
        return None
    failed = _check_edges(checker, v)
    if failed:
        r.status, r.detail = "edge", "wrong at: " + "; ".join(failed)
    return o.fn


def _batch_size(checker: Checker, r: Result, settings: Settings) -> int:
    """N, or for a variant too slow at N (a Python loop) the power of ten it can afford."""
    full = settings.batch_n
    probe = min(1000, full)
    try:
        fn = r.variant.prepare(checker.inputs(probe))
        fn()
        per = once(fn) / probe
    except Exception:
        return full  # check() reports the error
    if per * full <= settings.batch_cap:
        return full
    return int(max(100, min(full, 10 ** math.floor(math.log10(settings.batch_slow / per)))))


def _unavailable(case: Case, libs: Sequence[str]) -> tuple[list[Result], list[Variant]]:
    results, runnable = [], []
    for v in case.variants:
        if v.lib not in libs:
            continue
        why = v.missing()
        r = Result(case, v)
        if why is not None:
            r.status = "n/a" if v.lib == "posekit" else "not installed"
            r.detail = why
        else:
            runnable.append(v)
        results.append(r)
    return results, runnable


def run_case(case: Case, settings: Settings, libs: Sequence[str]) -> list[Result]:
    """Check, time and (batches) measure the memory of every variant of ``case``.

    Warnings of the libraries (scipy's gimbal-lock warning at the special inputs, say) are
    silenced: the check judges the result, not the messages.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return _run_case(case, settings, libs)


def _run_case(case: Case, settings: Settings, libs: Sequence[str]) -> list[Result]:
    results, runnable = _unavailable(case, libs)
    checker = Checker(case, runnable)
    batch = case.kind == "batch"
    fns: list[Timed] = []
    timed: list[Result] = []
    for r in results:
        if r.status != "ok":
            continue
        n = _batch_size(checker, r, settings) if batch else 0
        fn = check(checker, r, n)
        if fn is not None:
            r.n = n
            fns.append(fn)
            timed.append(r)
    target = settings.batch_target if batch else settings.single_target
    rounds = settings.batch_rounds if batch else settings.single_rounds
    _time(timed, fns, target, rounds)
    for r in timed:
        out = _nbytes(checker.reference(r.n)) if batch else 0
        if out and r.peak is not None and r.peak - out > -0.01 * out:
            r.mem = (r.peak - out) / out
        # else a peak below the result's own size: allocations out of tracemalloc's sight
    return results


def _time(timed: Sequence[Result], fns: Sequence[Timed], target: float, rounds: int) -> None:
    """Interleaved rounds; times per element for batches (``r.n`` elements a call).

    A variant whose second call already lasts ``target`` is timed one call a measurement;
    not its first (checked) call, which may hold a one-off cost: numba compiling a kernel
    (posekit's, the copy floor's) whose cache is cold, which made every kernel case of a
    run after a change of the kernel source a median of three single calls."""
    numbers = [1 if once(fn) >= target else calibrate(fn, target) for fn in fns]
    for r, number, times in zip(timed, numbers, interleaved(fns, numbers, rounds), strict=True):
        r.number = number
        r.times = [t / r.n for t in times] if r.n else times


def run_sweep(case: Case, settings: Settings, libs: Sequence[str]) -> list[Result]:
    """Cost per element of ``case`` (a batch case) for each N of the sweep."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return _run_sweep(case, settings, libs)


def _run_sweep(case: Case, settings: Settings, libs: Sequence[str]) -> list[Result]:
    chosen = [lib for lib in libs if lib in SWEEP_LIBS]
    case = replace(case, kind="sweep")
    out: list[Result] = []
    for n in settings.sweep:
        results, runnable = _unavailable(case, chosen)
        checker = Checker(case, runnable)
        fns, timed = [], []
        for r in results:
            if r.status == "ok" and (fn := check(checker, r, n)) is not None:
                r.n = n
                fns.append(fn)
                timed.append(r)
        _time(timed, fns, settings.batch_target, 1 if n >= 10**7 else settings.sweep_rounds)
        out.extend(results)
        del checker, fns
    return out
