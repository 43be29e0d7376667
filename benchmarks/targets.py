"""The issue's targets, as ratios within one run, and which of them a run misses.

Single calls: every conversion within 1.5x of the ``math``-then-NumPy floor; faster than
every peer on every case they share; ``SE3 * SE3`` within 2x of raw ``A @ B``.
Batches: at least as fast as scipy, pytransform3d and numpy-quaternion on every case they
share; peak extra memory at most 3x the output; r2q, q2r, qqmul, tr2eul and eul2r within
3x of the copy floor (reading the input once and writing the output once). And posekit
must be correct everywhere.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from .registry import FLOORS, LABELS
from .runner import Result

FLOOR_RATIO = 1.5
SE3_PRODUCT_RATIO = 2.0
MEMORY_RATIO = 3.0
COPY_RATIO = 3.0
#: The batch cases with a target against the copy floor (issue 12).
COPY_CASES = ("r2q", "q2r", "qqmul", "tr2eul", "eul2r")
#: The suffix of a float32 batch case (:mod:`benchmarks.cases_batch32`): same targets.
F32 = "_f32"
BATCH_PEERS = ("scipy", "scipy.fast", "pytransform3d", "pytransform3d.fast", "quaternion")


@dataclass(frozen=True)
class Verdict:
    """One target on one case: met or missed, with the numbers."""

    case: str
    target: str
    met: bool
    text: str


def _by_case(results: Iterable[Result]) -> dict[str, dict[str, Result]]:
    out: dict[str, dict[str, Result]] = {}
    for r in results:
        out.setdefault(r.case.ident, {})[r.lib] = r
    return out


def _unit(r: Result) -> tuple[float, str]:
    return (1e9, "ns/element") if r.case.kind == "batch" else (1e6, "µs")


def _ratio(
    case: str, target: str, mine: Result, other: Result, limit: float, strict: bool = False
) -> Verdict:
    scale, unit = _unit(mine)
    ratio = mine.median / other.median
    met = ratio < limit if strict else ratio <= limit
    at = f" (peer at N={other.n:,})" if other.n and other.n != mine.n else ""
    text = (
        f"posekit {mine.median * scale:.3g} {unit} vs {LABELS[other.lib]} "
        f"{other.median * scale:.3g} {unit}{at}: ratio {ratio:.2f}, target "
        f"{'<' if strict else '<='} {limit:g}"
    )
    return Verdict(case, target, met, text)


def _correct(case: str, mine: Result | None) -> Verdict | None:
    if mine is None:
        return None
    if mine.status in ("n/a",):
        return Verdict(case, "posekit has the operation", False, mine.detail)
    if mine.status != "ok":
        return Verdict(case, "posekit is correct", False, f"{mine.status}: {mine.detail}")
    return None


def _single(case: str, libs: dict[str, Result]) -> list[Verdict]:
    mine = libs.get("posekit")
    bad = _correct(case, mine)
    if bad is not None or mine is None:
        return [bad] if bad is not None else []
    out = []
    group = mine.case.group
    floor = libs.get("math")
    if group == "conversion" and floor is not None and floor.timed:
        out.append(_ratio(case, "within 1.5x of the math floor", mine, floor, FLOOR_RATIO))
    numpy = libs.get("numpy")
    if group == "se3_product" and numpy is not None and numpy.timed:
        out.append(_ratio(case, "SE3 * SE3 within 2x of A @ B", mine, numpy, SE3_PRODUCT_RATIO))
    for lib, r in libs.items():
        if lib not in FLOORS and lib != "posekit" and r.timed:
            out.append(_ratio(case, f"faster than {LABELS[lib]}", mine, r, 1.0, strict=True))
    return out


def _batch(case: str, libs: dict[str, Result]) -> list[Verdict]:
    mine = libs.get("posekit")
    bad = _correct(case, mine)
    if bad is not None or mine is None:
        return [bad] if bad is not None else []
    out = []
    for lib in BATCH_PEERS:
        r = libs.get(lib)
        if r is not None and r.timed:
            out.append(_ratio(case, f"as fast as {LABELS[lib]}", mine, r, 1.0))
    copy = libs.get("copy")
    if mine.case.name.removesuffix(F32) in COPY_CASES and copy is not None and copy.timed:
        out.append(_ratio(case, "within 3x of the copy floor", mine, copy, COPY_RATIO))
    if mine.mem is not None:
        out.append(
            Verdict(
                case,
                "temporaries at most 3x the output",
                mine.mem <= MEMORY_RATIO,
                f"posekit peak extra memory {mine.mem:.2f}x the output, target <= "
                f"{MEMORY_RATIO:g}x",
            )
        )
    return out


def evaluate(single: Iterable[Result], batch: Iterable[Result]) -> list[Verdict]:
    """Every target of every case that ran."""
    out: list[Verdict] = []
    for case, libs in _by_case(single).items():
        out.extend(_single(case, libs))
    for case, libs in _by_case(batch).items():
        out.extend(_batch(case, libs))
    return out
