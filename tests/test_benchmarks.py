"""Smoke tests of the benchmark harness (``python -m benchmarks``).

Only posekit, NumPy and scipy are assumed installed (the test extra), so the runs are
restricted to posekit, the two floors and scipy.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import posekit as pk

ROOT = Path(__file__).resolve().parent.parent
LIBS = "posekit,math,numpy,scipy,scipy.fast"


@pytest.fixture
def harness(monkeypatch: pytest.MonkeyPatch) -> object:
    monkeypatch.syspath_prepend(str(ROOT))
    import benchmarks.registry
    import benchmarks.runner
    import benchmarks.timing

    return benchmarks


def test_quick_run_checks_every_variant_and_writes_markdown(tmp_path: Path) -> None:
    md, js = tmp_path / "bench.md", tmp_path / "bench.json"
    done = subprocess.run(
        [
            *(sys.executable, "-m", "benchmarks", "--quick", "--only", "r2q,single/rotx"),
            *("--libs", LIBS, "--output", str(md), "--json", str(js)),
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    results = json.loads(js.read_text(encoding="utf-8"))["results"]
    seen = {(r["case"], r["lib"]) for r in results}
    assert {("single/rotx", "posekit"), ("batch/r2q", "scipy"), ("sweep/r2q", "numpy")} <= seen
    assert {("batch/r2q", "scipy.fast"), ("sweep/r2q", "scipy.fast")} <= seen
    bad = [(r["case"], r["lib"], r["status"], r["detail"]) for r in results if r["status"] != "ok"]
    assert bad == []
    assert all(r["median"] > 0 for r in results)
    assert all(r["mem"] is not None for r in results if r["case"] == "batch/r2q")
    text = md.read_text(encoding="utf-8")
    for heading in ("## Single calls", "## Batches", "## Scaling", "## Targets", "## Details"):
        assert heading in text
    assert "| `r2q(R)` | **" in text
    assert text.index("## Where posekit is slower") < text.index("## How to read the tables")
    assert "| scipy default | scipy fast path |" in text
    assert "`Rotation.from_matrix(R, assume_valid=True).as_quat(scalar_first=True)`" in text
    assert "= default" in text  # rotx: scipy has no faster call than its default


def _timed(case: object, lib: str, seconds: float) -> object:
    from benchmarks.peers import bound
    from benchmarks.registry import Variant
    from benchmarks.runner import Result

    return Result(case, Variant(lib, f"{lib} call", bound(pk.r2q, "R")), times=[seconds] * 3)


def test_where_posekit_is_slower_lists_exactly_the_cases_a_peer_wins(harness: object) -> None:
    from benchmarks.report import Run, losses, markdown

    won, lost = _r2q_case(pk.r2q, pk.r2q, pk.r2q, pk.r2q), _r2q_case(pk.r2q, pk.r2q, pk.r2q, pk.r2q)
    lost = type(lost)(**{**lost.__dict__, "name": "q2r", "title": "q2r(q)"})
    results = [
        _timed(won, "posekit", 1e-6),
        _timed(won, "scipy", 2e-6),
        _timed(won, "numpy", 0.5e-6),  # a floor: never a loss
        _timed(lost, "posekit", 3e-6),
        _timed(lost, "scipy", 4e-6),
        _timed(lost, "scipy.fast", 1e-6),
    ]
    pairs = losses(results)
    assert [(m.case.title, r.lib) for m, r in pairs] == [("q2r(q)", "scipy.fast")]
    run = Run("cmd", "now", "quick", [], ("posekit", "numpy", "scipy", "scipy.fast"), [])
    run.single = results
    text = markdown(run)
    top = text[text.index("## Where posekit is slower") : text.index("## How to read")]
    assert (
        "| `q2r(q)` | single call | 3 µs | scipy fast path | `scipy.fast call` | 1 µs | 3.00x |"
        in top
    )
    assert "`r2q(R)`" not in top
    # the r2q row shows "= default" in the fast column: scipy has no other call there
    row = next(line for line in text.splitlines() if line.startswith("| `r2q(R)` |"))
    assert row.endswith("| = default |")
    run.single = results[:3]
    assert "None: posekit is at least as fast" in markdown(run)


def _r2q_case(posekit: object, floor: object, peer: object, other: object) -> object:
    from benchmarks import inputs
    from benchmarks.peers import bound
    from benchmarks.registry import Case, Variant, same_quaternion

    return Case(
        "r2q",
        "r2q(R)",
        "single",
        "conversion",
        inputs.make("R"),
        same_quaternion,
        (
            Variant("posekit", "r2q(R)", bound(posekit, "R")),
            Variant("numpy", "floor", bound(floor, "R")),
            Variant("math", "wrong at 180", bound(peer, "R")),
            Variant("scipy", "conjugate", bound(other, "R")),
        ),
        inputs.rotation_edges,
    )


def _conjugate_r2q(R: np.ndarray) -> np.ndarray:  # the inverse rotation: wrong
    return pk.r2q(np.swapaxes(R, -1, -2))


def _r2q_but_180(R: np.ndarray) -> np.ndarray:  # wrong only where s = 0 (180 degrees)
    q = pk.r2q(R)
    return np.where(np.abs(q[..., :1]) < 1e-6, 1.0, q)


def test_wrong_variants_are_reported_and_not_timed(harness: object) -> None:
    from benchmarks.runner import run_case
    from benchmarks.timing import QUICK

    libs = ("posekit", "numpy", "math", "scipy")
    case = _r2q_case(pk.r2q, pk.r2q, _r2q_but_180, _conjugate_r2q)
    by_lib = {r.lib: r for r in run_case(case, QUICK, libs)}
    assert (by_lib["scipy"].status, by_lib["scipy"].times) == ("wrong", [])
    assert by_lib["math"].status == "edge"
    assert "180° about x" in by_lib["math"].detail
    assert len(by_lib["math"].times) == QUICK.single_rounds
    assert by_lib["posekit"].status == by_lib["numpy"].status == "ok"
    # posekit itself is judged by the NumPy floor
    case = _r2q_case(_conjugate_r2q, pk.r2q, pk.r2q, pk.r2q)
    by_lib = {r.lib: r for r in run_case(case, QUICK, libs)}
    assert by_lib["posekit"].status == "wrong"


def test_quantiles_interpolate_linearly(harness: object) -> None:
    from benchmarks.timing import quantiles

    assert quantiles([4.0, 1.0, 3.0, 2.0, 5.0]) == (2.0, 3.0, 4.0)
    assert quantiles([1.0, 2.0]) == (1.25, 1.5, 1.75)


def test_accuracy_smoke_posekit_at_rounding_everywhere(harness: object) -> None:
    from benchmarks import accuracy

    acc = accuracy.measure_all(n_random=20, libs=("posekit", "scipy"))
    assert [c.label for c in acc.columns] == ["posekit", "scipy"]
    labels = set(acc.rows)
    for want in (
        "identity",
        "1e-12 rad about x",
        "π − 1e-12 about generic axis",
        "π exactly about generic axis",
        "ZYZ θ = π",
        "RPY zyx pitch = −π/2",
        "random (max over 20, seeded)",
    ):
        assert want in labels
    for key, table in acc.cells.items():
        for label, row in zip(acc.rows, table, strict=True):
            cell = row[0]
            assert cell.status == "ok", (key, label, cell.detail)
            applies = key not in ("angle", "axis") or label.startswith(("random", "1e", "π"))
            if applies:
                assert cell.value is not None, (key, label)
                assert cell.value <= 4e-15, (key, label, cell.value)
    assert accuracy.posekit_worst(acc) <= 4e-15


def test_accuracy_references_are_exact_and_wrong_results_are_flagged(harness: object) -> None:
    import math
    from decimal import Decimal

    from benchmarks import accuracy
    from benchmarks import accuracy_points as ap

    for x in (1e-12, 0.3, 1.5, 3.0):
        s, c = ap.sin_cos(Decimal(x))
        assert abs(float(s) - math.sin(x)) <= 1e-16
        assert abs(float(c) - math.cos(x)) <= 2e-16
    n = ap.unit(ap.GENERIC)
    R = ap.to_float(ap.rodrigues(ap.PI, n))
    v = np.array([1.0, 2.0, 3.0]) / math.sqrt(14.0)
    assert np.abs(R - (2 * np.outer(v, v) - np.eye(3))).max() <= 4e-16
    p = ap.angle_axis_point("0.5 about z", Decimal("0.5"), (0, 0, 1))
    # the inverse rotation is wrong; (2π − θ, −n) is the same rotation, so correct
    assert accuracy.error(lambda R: R.T, "round trip", p) == pytest.approx(2 * math.sin(0.5))
    assert accuracy.error(lambda R: (2 * math.pi - 0.5, [0, 0, -1.0]), "axis", p) == 0.0
    assert accuracy.error(lambda R: (2 * math.pi - 0.5, [0, 0, -1.0]), "angle", p) < 1e-15
    assert accuracy.error(lambda R: (0.5, [0, 0, -1.0]), "axis", p) == 2.0
    assert accuracy.Cell(1e-3).text() == "**wrong** (1.0e-03)"
    assert accuracy.Cell(3.3e-16).text() == "3.3e-16"
    assert accuracy.Cell(status="n/a").text() == "n/a"


def test_accuracy_mode_writes_the_tables_with_the_command_on_top(tmp_path: Path) -> None:
    md = tmp_path / "accuracy.md"
    done = subprocess.run(
        [sys.executable, "-m", "benchmarks", "--accuracy", "--quick", "--output", str(md)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    text = md.read_text(encoding="utf-8")
    assert "Generated by `python -m benchmarks --accuracy --quick --output " in text.splitlines()[2]
    for heading in ("## Summary", "## R → quaternion → R", "## R → log → exp → R"):
        assert heading in text


def test_copy_floor_reads_every_input_and_writes_every_output(harness: object, monkeypatch) -> None:
    from benchmarks import floors_copy
    from benchmarks.cases_batch import cases
    from benchmarks.runner import run_case
    from benchmarks.targets import evaluate
    from benchmarks.timing import QUICK

    text = floors_copy.source(9, 4)
    assert all(f"a[i, {c}]" in text for c in range(9))
    assert all(f"out[i, {j}] =" in text for j in range(4))
    assert "out[i, 8] = a[i, 2]" in floors_copy.source(3, 9)
    by_name = {c.name: c for c in cases()}
    results = run_case(by_name["r2q"], QUICK, ("posekit", "copy"))
    copy = next(r for r in results if r.lib == "copy")
    assert copy.status == "ok"
    assert copy.timed
    assert copy.detail.startswith("not checked")
    x = by_name["r2q"].make(np.random.default_rng(1), 50)
    out = copy.variant.prepare(x)()
    assert out.shape == (50, 4)  # r2q: 9 numbers in, 4 out per pose
    if floors_copy.numba_here():  # entry 0 sums input entries 0, 4, 8
        np.testing.assert_allclose(out[:, 0], x["R"][:, 0, 0] + x["R"][:, 1, 1] + x["R"][:, 2, 2])
    verdicts = evaluate([], results)
    assert [v.target for v in verdicts if "copy floor" in v.target] == [
        "within 3x of the copy floor"
    ]
    results = run_case(by_name["angvec2r"], QUICK, ("posekit", "copy"))
    assert not [v for v in evaluate([], results) if "copy floor" in v.target]
    monkeypatch.setattr(floors_copy, "numba_here", lambda: False)
    approx = floors_copy.variant(by_name["r2q"].variants[0])
    assert "NumPy approximation" in approx.call
    out = approx.prepare(x)()
    assert out.shape == (50, 4)
    np.testing.assert_allclose(out[:, 3], x["R"].reshape(50, 9).sum(axis=1))


def test_kernel_bound_stubs_only_atan2(harness: object) -> None:
    from benchmarks import floors_copy, kernel_bound

    from posekit.core import _kernel_source as ks

    text = ks.source("float")
    stubbed = kernel_bound._stubbed(text)
    head = "def _km_atan2(y, x):\n"
    assert stubbed.count(head + kernel_bound.STUB + "\n\n") == 1
    # the rest of the text is the kernel's, untouched
    i = text.index(head)
    assert stubbed[:i] == text[:i]
    assert stubbed.endswith(text[text.index("\n\n", i + len(head)) :])
    row = {"dtype": "float64", "threads": 2, "width": "256-bit (ymm)"}
    lines = kernel_bound.table([{**row, "floor": 2.0, "kernel": 10.0, "stubbed": 3.0}])
    assert lines.splitlines()[-1] == (
        "| float64 | 2 | 256-bit (ymm) | 2.00 | 10.00 | 3.00 | 5.00x | 1.50x | 70% |"
    )
    if not floors_copy.numba_here():
        return
    rows = kernel_bound.measure(4096, reps=1, rounds=1)
    assert {r["dtype"] for r in rows} == {"float64", "float32"}
    for r in rows:
        assert r["width"] in ("scalar", "256-bit (ymm)", "512-bit (zmm)")
        assert all(r[k] > 0 for k in ("floor", "kernel", "stubbed"))


def test_allocator_pinned_once_and_said(harness: object) -> None:
    import platform

    from benchmarks import allocator, machine

    said = allocator.pin()
    assert allocator.pin() is said  # once per process
    if platform.libc_ver()[0] == "glibc":
        assert said.startswith("glibc, pinned: mmap threshold 32 MiB")
    else:
        assert "left as it was" in said
    assert ("allocator", said) in machine.rows(("posekit",))


def test_a_slow_first_call_does_not_set_the_calls_per_measurement(harness: object) -> None:
    """The first (checked) call of a kernel may compile (a cold numba cache): calibration
    times the calls after it, so a fast variant is still timed many calls a measurement."""
    import time

    from benchmarks.cases_batch import cases
    from benchmarks.registry import Variant
    from benchmarks.runner import Checker, Result, _time, check

    calls = []

    def prepare(x: object) -> object:
        def fn() -> None:
            calls.append(None)
            if len(calls) == 1:
                time.sleep(0.2)  # longer than the target, as a compilation is

        return fn

    v = Variant("copy", "sleeps once", prepare, read=lambda r: r, checked=False)
    case = next(c for c in cases() if c.name == "r2q")
    r = Result(case, v)
    fn = check(Checker(case, [v]), r, 10)
    assert fn is not None
    assert len(calls) == 1
    r.n = 10
    _time([r], [fn], 0.05, 3)
    assert r.number > 1000
    assert len(r.times) == 3
