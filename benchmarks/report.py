"""The Markdown report (``docs/benchmarks.md``) and the JSON dump of a run."""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from .registry import LABELS, LIBS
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
  the same maths written directly with NumPy, without validation.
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
- Batches: nanoseconds per element at N poses. A variant whose single call would exceed
  the cap (a Python loop over poses) runs at a smaller N, shown in the cell.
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
        cells = [_cell(libs.get(c), mine, scale, notes) for c in cols]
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
        "by hand (run it again).",
        "",
        "| | |",
        "|---|---|",
        *(f"| {k} | {v} |" for k, v in run.machine),
        f"| load average after | {run.load_after} |",
        f"| settings | {run.settings} |",
        "",
        *([f"- {line}" for line in run.skipped] + [""] if run.skipped else []),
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
