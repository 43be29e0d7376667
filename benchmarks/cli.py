"""``python -m benchmarks``: run the cases, print progress, write the report, check targets."""

from __future__ import annotations

import argparse
import datetime
import fnmatch
import shlex
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from . import accuracy, allocator, backends, backends_libs, cases_batch, cases_single, machine
from .registry import LABELS, LIBS, Case
from .report import Run, as_json, markdown
from .runner import Result, run_case, run_sweep
from .targets import evaluate
from .timing import FULL, QUICK

DEFAULT_OUTPUT = machine.ROOT / "docs" / "benchmarks.md"
DEFAULT_ACCURACY = machine.ROOT / "docs" / "accuracy.md"
QUICK_RANDOM = 50


def parse(argv: Sequence[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        prog="python -m benchmarks",
        description="posekit against its peers, side by side, in one process.",
    )
    p.add_argument("--quick", action="store_true", help="small N, few rounds (seconds)")
    p.add_argument(
        "--only",
        metavar="PATTERN",
        help="comma-separated case names or globs, matched against 'r2q' and "
        "'single/r2q' (kinds: single, batch, sweep)",
    )
    p.add_argument(
        "--libs",
        metavar="LIST",
        help="comma-separated libraries to run (default all): " + ", ".join(LIBS),
    )
    p.add_argument("--no-sweep", action="store_true", help="skip the scaling sweep")
    p.add_argument(
        "--check", action="store_true", help="exit 1 if any target of the issue is missed"
    )
    p.add_argument(
        "--output",
        metavar="PATH",
        type=Path,
        help=f"Markdown report (default {DEFAULT_OUTPUT.relative_to(machine.ROOT)} for a "
        "full run; partial runs write nothing unless given)",
    )
    p.add_argument("--json", metavar="PATH", type=Path, help="also dump the results as JSON")
    p.add_argument(
        "--accuracy",
        action="store_true",
        help="instead of timing, measure float64 errors at adversarial rotations and write "
        f"{DEFAULT_ACCURACY.relative_to(machine.ROOT)} (or --output); with --quick, "
        f"{QUICK_RANDOM} random rotations instead of {accuracy.RANDOM}",
    )
    p.add_argument(
        "--backends",
        action="store_true",
        help="posekit on PyTorch and JAX against roma, kornia, pypose, scipy's array-API "
        "mode and jaxlie: speed and gradients, written to docs/backends-benchmarks.md and "
        "docs/backends-accuracy.md (or into the directory --output); --libs from: "
        + ", ".join(backends_libs.BY_KEY),
    )
    args = p.parse_args(argv)
    if args.backends:
        return _backends_libs(p, args)
    if args.libs:
        libs = tuple(s.strip() for s in args.libs.split(","))
        unknown = [lib for lib in libs if lib not in LIBS]
        if unknown:
            p.error(f"--libs: unknown {', '.join(unknown)}; choose from {', '.join(LIBS)}")
        args.libs = tuple(lib for lib in LIBS if lib in libs)
    else:
        args.libs = LIBS
    return args


def _backends_libs(p: argparse.ArgumentParser, args: argparse.Namespace) -> argparse.Namespace:
    if args.libs:
        libs = tuple(s.strip() for s in args.libs.split(","))
        unknown = [lib for lib in libs if lib not in backends_libs.BY_KEY]
        if unknown:
            p.error(
                f"--libs: unknown {', '.join(unknown)}; choose from "
                + ", ".join(backends_libs.BY_KEY)
            )
        args.libs = libs
    return args


def selected(case: Case, kind: str, patterns: Sequence[str]) -> bool:
    if not patterns:
        return True
    ident = f"{kind}/{case.name}"
    return any(
        p == kind or fnmatch.fnmatchcase(ident, p) or fnmatch.fnmatchcase(case.name, p)
        for p in patterns
    )


def _progress(results: Sequence[Result]) -> str:
    parts = []
    for r in results:
        scale, unit = (1e6, "µs") if r.case.kind == "single" else (1e9, "ns")
        if r.timed:
            parts.append(f"{LABELS[r.lib]} {r.median * scale:.3g} {unit}")
        elif r.status != "not installed":
            parts.append(f"{LABELS[r.lib]} {r.status}")
    n = f" N={results[0].n:,}" if results and results[0].case.kind == "sweep" else ""
    return f"{results[0].case.ident if results else '?'}{n}: " + ", ".join(parts)


def execute(args: argparse.Namespace) -> Run:
    settings = QUICK if args.quick else FULL
    allocator.pin()  # before the first timed call: every variant under the same setting
    patterns = [s.strip() for s in args.only.split(",")] if args.only else []
    start = time.perf_counter()
    run = Run(
        command=_command(),
        date=_now(),
        settings=settings.describe(),
        machine=machine.rows(args.libs),
        libs=args.libs,
        skipped=machine.skipped(args.libs),
    )
    for line in run.skipped:
        print(line, flush=True)
    for case in cases_single.cases():
        if selected(case, "single", patterns):
            rs = run_case(case, settings, args.libs)
            print(_progress(rs), flush=True)
            run.single += rs
    batch = cases_batch.cases()
    for case in batch:
        if selected(case, "batch", patterns):
            rs = run_case(case, settings, args.libs)
            print(_progress(rs), flush=True)
            run.batch += rs
    if not args.no_sweep:
        for case in batch:
            if case.name in cases_batch.SWEEP and selected(case, "sweep", patterns):
                rs = run_sweep(case, settings, args.libs)
                for n in settings.sweep:
                    print(_progress([r for r in rs if r.n == n or not r.n][:10]), flush=True)
                run.sweep += rs
    run.verdicts = evaluate(run.single, run.batch)
    run.load_after = machine.load()
    run.seconds = time.perf_counter() - start
    return run


def _command() -> str:
    return " ".join(["python -m benchmarks", *map(shlex.quote, sys.argv[1:])])


def _now() -> str:
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")


def run_accuracy(args: argparse.Namespace) -> int:
    """``--accuracy``: the error tables, written to docs/accuracy.md (or ``--output``)."""
    start = time.perf_counter()
    acc = accuracy.measure_all(QUICK_RANDOM if args.quick else accuracy.RANDOM)
    output = args.output or DEFAULT_ACCURACY
    output.parent.mkdir(parents=True, exist_ok=True)
    output.write_text(accuracy.markdown(acc, _command(), _now()), encoding="utf-8")
    worst = accuracy.posekit_worst(acc)
    print(f"posekit's largest error {worst:.1e}; {time.perf_counter() - start:.1f} s")
    print(f"wrote {output}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    args = parse(argv)
    if args.backends:
        return backends.run(args.quick, _command(), _now(), args.libs, args.output)
    if args.accuracy:
        return run_accuracy(args)
    run = execute(args)
    output = args.output
    partial = args.quick or args.only or args.libs != LIBS or args.no_sweep
    if output is None and not partial:
        output = DEFAULT_OUTPUT
    if output is not None:
        output.parent.mkdir(parents=True, exist_ok=True)
        output.write_text(markdown(run), encoding="utf-8")
        print(f"wrote {output}")
    else:
        print("partial run: no report written (give --output PATH to write one)")
    if args.json is not None:
        args.json.write_text(as_json(run), encoding="utf-8")
        print(f"wrote {args.json}")
    missed = [v for v in run.verdicts if not v.met]
    print(f"targets: {len(run.verdicts) - len(missed)} met, {len(missed)} missed")
    if args.check:
        for v in missed:
            print(f"MISS {v.case}: {v.target}: {v.text}")
        return 1 if missed else 0
    return 0
