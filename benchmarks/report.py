"""The Markdown report (``docs/benchmarks.md``) and the JSON dump of a run."""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from .registry import FAST, FLOORS, LABELS, LIBS
from .runner import Result
from .targets import Verdict


@dataclass
class Run:
    """Everything one invocation measured."""

    command: str
    date: str
    settings: str
    machine: list[tuple[str, str]]
    libs: tuple[str, ...]
    skipped: list[str]
    single: list[Result] = field(default_factory=list)
    batch: list[Result] = field(default_factory=list)
    sweep: list[Result] = field(default_factory=list)
    verdicts: list[Verdict] = field(default_factory=list)
    load_after: str = ""
    seconds: float = 0.0


READING = """\
- Every library runs in this one process, the variants of a case in interleaved rounds
  (round-robin, each round starting one variant later). Cells give the median; the details
  at the end give the interquartile range, the minimum and how many calls each
  measurement made.
- In parentheses: **posekit's time divided by that column's**; below 1 posekit is faster.
- Floors: *math floor* computes the numbers with `math` on Python floats and builds the
  NumPy result (the least a Python function returning an array can spend); *NumPy floor* is
  the same maths written directly with NumPy, without validation; *copy floor* (batches)
  reads each pose's input once and writes its output once, with sums for arithmetic, in a
  loop compiled as posekit's kernels are (numba; a NumPy approximation, so labelled, without
  it): no implementation can be faster. *posekit check=False* is
  posekit's own call without the validity test of a function that reads a rotation (the
  difference is what refusing a non-rotation costs); like the floors it is a reference, not
  a peer.
- Inputs: generic random poses (seeded). Before timing, every variant's result is mapped to
  posekit's conventions and checked (absolute tolerance 1e-9) against posekit's result
  (itself checked against the NumPy floor), or, for angles, by rebuilding the rotation from
  them; then on special inputs (identity, 180 degrees, just short of it, tiny angles,
  gimbal lock; for checked constructors, invalid matrices that must be rejected).
  **wrong**: wrong on generic inputs, not timed. **error**: raised, not timed. A number
  marked **(edge)** was timed but is wrong at some special inputs (see the notes).
- Class-based libraries hold the input beforehand in the container that stores that
  representation (spatialmath's `SO3` holds matrices, numpy-quaternion arrays hold
  quaternions); a constructor that converts (scipy's `Rotation.from_matrix`) is timed.
  Products, inverses and point transforms of poses time the operation on prepared objects.
- Two columns for scipy and pytransform3d: the *default* call (what their documentation
  shows first: scipy's `Rotation.from_matrix(R)` orthogonalises its input, pytransform3d's
  single-pose functions validate theirs) and the *fast path*, the library's fastest
  equivalent call: input trusted (`assume_valid=True`, `RigidTransform(T,
  normalize=False)`, `check=False`), or an object prepared beforehand where the object
  stores the input (`Rotation.as_matrix()` on a `Rotation` built from the quaternions).
  posekit's readers trust or only check their input and never repair it, so the fast path
  is the like-with-like comparison; *= default* marks a case whose default call is already
  the fastest. Per case, *What is timed* at the end lists every column's timed call and
  what was built beforehand.
- Batches: nanoseconds per element at N poses. A variant whose single call would exceed
  the cap (a Python loop over poses) runs at a smaller N, shown in the cell. Every variant
  allocates its output in the timed call; glibc's thresholds for large blocks are pinned
  (the *allocator* row above, `benchmarks/allocator.py`): an output below 32 MiB reuses
  memory freed by the call before, as in a program calling a conversion in a loop, and a
  larger one is mapped afresh (and page-faulted) in every call. Unpinned, glibc's choice
  depends on the run's history, and the same loop measured 2x apart from run to run.
- Peak extra memory: tracemalloc's peak during one call (NumPy reports its buffers to it)
  minus the size of the result in posekit's layout, as a multiple of that size.
  Allocations a library makes outside Python's and NumPy's allocators are not seen;
  *not seen* marks a library whose peak was below the size of its own result.
"""


def _num(v: float) -> str:
    if v >= 1000:
        return f"{v:,.0f}"
    return f"{v:.3g}"


class _Notes:
    """Numbered footnotes, one per distinct text."""

    def __init__(self) -> None:
        self.texts: list[str] = []

    def ref(self, text: str) -> str:
        if text not in self.texts:
            self.texts.append(text)
        return f"[{self.texts.index(text) + 1}]"


def _cell(r: Result | None, mine: Result | None, scale: float, notes: _Notes) -> str:
    if r is None:
        return "—"
    if r.status == "same":
        return "= default"
    what = f"{LABELS[r.lib]}, {r.case.ident}: {r.variant.call}"
    if r.status in ("wrong", "error"):
        return f"{r.status} {notes.ref(f'{what} — {r.detail}')}"
    if r.status == "n/a":
        return f"n/a {notes.ref(r.detail)}"
    if r.status == "not installed":
        return "skipped"
    if not r.timed:
        return "?"
    text = _num(r.median * scale)
    if r.lib == "posekit":
        text = f"**{text}**"
    elif mine is not None and mine.timed:
        text += f" ({mine.median / r.median:.2f})"
    if r.case.kind == "batch" and r.n and r.n != _full_n(r, mine):
        text += f" at N=10^{round(math.log10(r.n))}"
    if r.status == "edge":
        text += f" (edge) {notes.ref(f'{what} — {r.detail}')}"
    return text


def _or_default(libs: dict[str, Result], col: str) -> Result | None:
    """The result in column ``col``; in a fast-path column without a variant of its own, a
    marker that the library's default call is already its fast path."""
    if col in libs or col not in FAST or FAST[col] not in libs:
        return libs.get(col)
    base = libs[FAST[col]]
    return Result(base.case, base.variant, status="same")


def _full_n(r: Result, mine: Result | None) -> int:
    return mine.n if mine is not None and mine.n else r.n


def _grouped(results: Iterable[Result]) -> dict[str, dict[str, Result]]:
    out: dict[str, dict[str, Result]] = {}
    for r in results:
        out.setdefault(r.case.ident, {})[r.lib] = r
    return out


def _columns(results: Sequence[Result]) -> list[str]:
    present = {r.lib for r in results}
    return [lib for lib in LIBS if lib in present]


def _table(results: Sequence[Result], scale: float, notes: _Notes) -> list[str]:
    cols = _columns(results)
    lines = [
        "| case | " + " | ".join(LABELS[c] for c in cols) + " |",
        "|---|" + "---|" * len(cols),
    ]
    for libs in _grouped(results).values():
        any_r = next(iter(libs.values()))
        mine = libs.get("posekit")
        cells = [_cell(_or_default(libs, c), mine, scale, notes) for c in cols]
        lines.append(f"| `{any_r.case.title}` | " + " | ".join(cells) + " |")
    return lines


def _memory(results: Sequence[Result]) -> list[str]:
    cols = _columns(results)
    lines = [
        "| case | " + " | ".join(LABELS[c] for c in cols) + " |",
        "|---|" + "---|" * len(cols),
    ]
    for libs in _grouped(results).values():
        any_r = next(iter(libs.values()))
        cells = []
        for c in cols:
            r = libs.get(c)
            if r is None or not r.timed:
                cells.append("—")
            elif r.mem is None:
                cells.append("not seen")
            else:
                cells.append(f"{r.mem:.2f}x")
        lines.append(f"| `{any_r.case.title}` | " + " | ".join(cells) + " |")
    return lines


def _sweep(results: Sequence[Result]) -> list[str]:
    out: list[str] = []
    by_case: dict[str, list[Result]] = {}
    for r in results:
        by_case.setdefault(r.case.title, []).append(r)
    for title, rs in by_case.items():
        cols = _columns(rs)
        out += [
            f"`{title}`, ns per element:",
            "",
            "| N | " + " | ".join(LABELS[c] for c in cols) + " |",
            "|---|" + "---|" * len(cols),
        ]
        for n in sorted({r.n for r in rs if r.n}):
            row = {r.lib: r for r in rs if r.n == n}
            cells = [_num(row[c].median * 1e9) if c in row and row[c].timed else "—" for c in cols]
            out.append(f"| 10^{round(math.log10(n))} | " + " | ".join(cells) + " |")
        out.append("")
    return out


def _targets(verdicts: Sequence[Verdict]) -> list[str]:
    missed = [v for v in verdicts if not v.met]
    out = [f"{len(verdicts) - len(missed)} met, {len(missed)} missed.", ""]
    if missed:
        out += ["Missed:", ""]
        out += [f"- `{v.case}` {v.target}: {v.text}" for v in missed]
        out.append("")
    met = [v for v in verdicts if v.met]
    if met:
        out += ["Met:", ""]
        out += [f"- `{v.case}` {v.target}: {v.text}" for v in met]
    return out


def _unit(r: Result) -> tuple[float, str]:
    return (1e6, "µs") if r.case.kind == "single" else (1e9, "ns/element")


def _where(r: Result) -> str:
    kind = {"single": "single call", "batch": "batch"}.get(r.case.kind, "scaling")
    n = f", N = 10^{round(math.log10(r.n))}" if r.case.kind == "sweep" and r.n else ""
    return f"{kind}{n}"


def losses(results: Sequence[Result]) -> list[tuple[Result, Result]]:
    """(posekit, peer) for every case where a peer's median is below posekit's."""
    out = []
    groups: dict[tuple[str, int], dict[str, Result]] = {}
    for r in results:
        groups.setdefault((r.case.ident, r.n if r.case.kind == "sweep" else 0), {})[r.lib] = r
    for libs in groups.values():
        mine = libs.get("posekit")
        if mine is None or not mine.timed:
            continue
        for lib, r in libs.items():
            if lib != "posekit" and lib not in FLOORS and r.timed and r.median < mine.median:
                out.append((mine, r))
    return out


def _slower(run: Run) -> list[str]:
    rs = run.single + run.batch + run.sweep
    lost = losses(rs)
    out = [
        "## Where posekit is slower",
        "",
        "Generated from this run's medians: every case where a peer's call, by its default "
        "or its fast path, takes less time than posekit's (the floors are not peers; the "
        "targets below judge posekit against them). What each call times is listed under "
        "*What is timed, per case*.",
        "",
    ]
    if lost:
        out += [
            "| case | where | posekit | faster peer | its timed call | its time | posekit / peer |",
            "|---|---|---|---|---|---|---|",
        ]
        kinds = {"single": 0, "batch": 1, "sweep": 2}
        order = {r.case.ident: i for i, r in enumerate(rs)}

        def key(pair: tuple[Result, Result]) -> tuple[int, int, int, float]:
            mine, r = pair
            return (kinds[mine.case.kind], order[mine.case.ident], mine.n, r.median / mine.median)

        for mine, r in sorted(lost, key=key):
            scale, unit = _unit(mine)
            out.append(
                f"| `{mine.case.title}` | {_where(mine)} | {_num(mine.median * scale)} {unit} "
                f"| {LABELS[r.lib]} | `{r.variant.call}` | {_num(r.median * scale)} {unit} "
                f"| {mine.median / r.median:.2f}x |"
            )
        ops = len({m.case.title for m, _ in lost})
        out += ["", f"{len(lost)} row(s); {ops} operation(s) where a peer is faster somewhere."]
    else:
        out.append("None: posekit is at least as fast as every peer on every case they share.")
    bad = [r for r in rs if r.lib == "posekit" and not r.timed]
    if bad:
        out += ["", "posekit not timed (wrong, error or missing) at: "]
        out[-1] += ", ".join(f"`{r.case.ident}` ({r.status})" for r in bad) + "."
    return [*out, ""]


def _timed_calls(results: Sequence[Result]) -> list[str]:
    out = [
        "## What is timed, per case",
        "",
        "The timed call of each column; *beforehand* is work done once, untimed, before the "
        "rounds (an object built from the input, a layout changed). The fast path is a "
        "peer's fastest equivalent call: one that trusts its input or only checks it, as "
        "posekit's readers do (`assume_valid=True`, `check=False`), or works on an object "
        "prepared beforehand where that object stores the input (scipy's `Rotation` stores "
        "quaternions); *= default* means the default call is already the fastest.",
        "",
    ]
    seen: set[str] = set()
    for ident, libs in _grouped(results).items():
        if ident in seen:
            continue
        seen.add(ident)
        any_r = next(iter(libs.values()))
        parts = []
        for lib in LIBS:
            r = libs.get(lib)
            if r is None or r.status == "not installed":
                continue
            before = f" (beforehand: `{r.variant.before}`)" if r.variant.before else ""
            parts.append(f"{LABELS[lib]} `{r.variant.call}`{before}")
        out.append(f"- `{any_r.case.title}` ({any_r.case.kind}): " + "; ".join(parts) + ".")
    return [*out, ""]


def _details(results: Sequence[Result]) -> list[str]:
    lines = [
        "| case | library | call | median | IQR / median | min | calls x rounds | N | mem "
        "| check |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in results:
        scale, unit = (1e9, "ns") if r.case.kind != "single" else (1e6, "µs")
        if r.timed:
            q2 = r.median
            nums = (
                f"{_num(q2 * scale)} {unit}",
                f"{r.spread * 100:.1f}%",
                f"{_num(min(r.times) * scale)}",
                f"{r.number} x {len(r.times)}",
            )
        else:
            nums = ("", "", "", "")
        mem = f"{r.mem:.2f}x" if r.mem is not None else ""
        n = f"{r.n:,}" if r.n else ""
        lines.append(
            f"| {r.case.ident} | {LABELS[r.lib]} | `{r.variant.call}` | "
            + " | ".join(nums)
            + f" | {n} | {mem} | {r.status} |"
        )
    return lines


def markdown(run: Run) -> str:
    """The whole report."""
    notes = _Notes()
    out = [
        "# Benchmarks: posekit and its peers",
        "",
        f"Generated by `{run.command}` on {run.date} in {run.seconds:.0f} s; do not edit "
        "by hand (run it again). Errors at adversarial rotations: "
        "[accuracy.md](accuracy.md) (`python -m benchmarks --accuracy`).",
        "",
        "| | |",
        "|---|---|",
        *(f"| {k} | {v} |" for k, v in run.machine),
        f"| load average after | {run.load_after} |",
        f"| settings | {run.settings} |",
        "",
        *([f"- {line}" for line in run.skipped] + [""] if run.skipped else []),
        *_slower(run),
        "## How to read the tables",
        "",
        READING,
    ]
    if run.single:
        out += ["## Single calls, µs per call", "", *_table(run.single, 1e6, notes), ""]
    if run.batch:
        n = max(r.n for r in run.batch)
        out += [
            f"## Batches, ns per element (N = {n:,})",
            "",
            *_table(run.batch, 1e9, notes),
            "",
            "### Peak extra memory, multiples of the output size",
            "",
            *_memory(run.batch),
            "",
        ]
    if run.sweep:
        out += ["## Scaling: cost per element against N", "", *_sweep(run.sweep)]
    if run.verdicts:
        out += ["## Targets", "", *_targets(run.verdicts), ""]
    if notes.texts:
        out += ["## Notes", "", *(f"{i + 1}. {t}" for i, t in enumerate(notes.texts)), ""]
    out += _timed_calls(run.single + run.batch)
    out += ["## Details", "", *_details(run.single + run.batch + run.sweep), ""]
    return "\n".join(out)


def as_json(run: Run) -> str:
    """A machine-readable dump of the run."""
    data: dict[str, Any] = {
        "command": run.command,
        "date": run.date,
        "settings": run.settings,
        "machine": dict(run.machine),
        "skipped": run.skipped,
        "results": [r.as_dict() for r in run.single + run.batch + run.sweep],
        "verdicts": [v.__dict__ for v in run.verdicts],
    }
    return json.dumps(data, indent=1, ensure_ascii=False)
