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
LIBS = "posekit,math,numpy,scipy"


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
    bad = [(r["case"], r["lib"], r["status"], r["detail"]) for r in results if r["status"] != "ok"]
    assert bad == []
    assert all(r["median"] > 0 for r in results)
    assert all(r["mem"] is not None for r in results if r["case"] == "batch/r2q")
    text = md.read_text(encoding="utf-8")
    for heading in ("## Single calls", "## Batches", "## Scaling", "## Targets", "## Details"):
        assert heading in text
    assert "| `r2q(R)` | **" in text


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
