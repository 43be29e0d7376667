"""Tests of ``python -m benchmarks --backends``: its exact references, its failure reports
and a quick run with the peers.

The exact Jacobians the gradient table is judged by are checked against central
differences of scipy (the test-only oracle). The failure paths (a library that raises,
returns NumPy for a torch input, or does not import, a measuring process that dies) run
on fakes, so that nothing here depends on posekit running on torch or JAX yet. The quick
run needs torch and roma (the ``backends`` venv); without them it is skipped, saying so.
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from benchmarks import backends, backends_measure  # noqa: E402
from benchmarks import backends_points as bp  # noqa: E402
from benchmarks.backends_libs import Lib, Op, missing  # noqa: E402

Rotation = pytest.importorskip("scipy.spatial.transform").Rotation
H = 1e-6


def _central(f: Any, x: np.ndarray, move: Any) -> np.ndarray:
    cols = []
    for k in range(3):
        d = np.zeros(3)
        d[k] = H
        cols.append((f(move(x, d)) - f(move(x, -d))).ravel() / (2 * H))
    return np.stack(cols, 1)


def _along(R: np.ndarray, d: np.ndarray) -> np.ndarray:
    return R @ Rotation.from_rotvec(d).as_matrix()


# π - 1e-7 is not here: a step of 1e-6 crosses π (test_jr_inv_... covers it up to π)
GENERIC = [
    p for p in bp.points() if p.label in ("1e-8 rad", "rpy pitch 0.4", "rpy pitch 90° - 1e-7")
]


@pytest.mark.parametrize("p", GENERIC, ids=lambda p: p.label)
def test_exact_jacobians_match_central_differences_of_scipy(p: bp.Point) -> None:
    def quat(R: np.ndarray) -> np.ndarray:
        q = Rotation.from_matrix(R).as_quat(scalar_first=True)
        return -q if q @ p.q < 0 else q

    def exp(rv: np.ndarray) -> np.ndarray:
        return Rotation.from_rotvec(rv).as_matrix()

    def log(R: np.ndarray) -> np.ndarray:
        return Rotation.from_matrix(R).as_rotvec()

    def q2m(q: np.ndarray) -> np.ndarray:
        return Rotation.from_quat(q, scalar_first=True).as_matrix()

    def qmove(q: np.ndarray, d: np.ndarray) -> np.ndarray:
        return bp.hamilton(q, Rotation.from_rotvec(d).as_quat(scalar_first=True))

    cases = {
        "m2q": (quat, p.R, _along),
        "q2m": (q2m, p.q, qmove),
        "exp": (exp, p.rv, lambda x, d: x + d),
        "log": (log, p.R, _along),
    }
    for op, (f, x, move) in cases.items():
        exact = bp.jacobian(op, p, f(x).ravel())
        assert exact is not None
        np.testing.assert_allclose(exact, _central(f, x, move), atol=1e-8, err_msg=op)


def test_rpy_jacobian_matches_central_differences_and_none_at_the_lock() -> None:
    def rpy(R: np.ndarray) -> np.ndarray:
        return Rotation.from_matrix(R).as_euler("ZYX")[::-1]

    p = next(p for p in bp.points() if p.label == "rpy pitch 0.4")
    exact = bp.jacobian("rpy", p, rpy(p.R))
    assert exact is not None
    np.testing.assert_allclose(exact, _central(rpy, p.R, _along), atol=1e-8)
    lock = next(p for p in bp.points() if p.label == bp.LOCK)
    assert lock.rpy is not None
    assert bp.jacobian("rpy", lock, lock.rpy) is None


def test_points_agree_with_scipy_and_references_score_zero() -> None:
    for p in bp.points():
        np.testing.assert_allclose(
            Rotation.from_quat(p.q, scalar_first=True).as_matrix(), p.R, atol=4e-16, err_msg=p.label
        )
        np.testing.assert_allclose(Rotation.from_rotvec(p.rv).as_matrix(), p.R, atol=1e-15)
        assert bp.value_error("m2q", p, -p.q) == 0.0
        assert bp.value_error("log", p, p.rv) == 0.0
        if p.rpy is not None:
            assert bp.value_error("rpy", p, p.rpy) < 4e-16
            wrapped = bp.angle_error(p, p.rpy + np.array([0.0, 0.0, 2 * np.pi]))
            assert (wrapped is None) == (p.label == bp.LOCK)
            assert wrapped is None or wrapped < 1e-15
    pi_x = next(p for p in bp.points() if p.label == "pi about x")
    assert bp.value_error("log", pi_x, -pi_x.rv) == 0.0  # the sign is free at π only
    near = next(p for p in bp.points() if p.label == "pi - 1e-7")
    assert bp.value_error("log", near, -near.rv) > 5.0


def test_jr_inv_is_the_inverse_of_jr_up_to_pi() -> None:
    axis = np.array([1.0, 2.0, 3.0]) / np.sqrt(14)
    for theta in (0.0, 1e-12, 1e-4, 1.0, 3.0, np.pi - 1e-9):
        phi = theta * axis
        np.testing.assert_allclose(bp.jr(phi) @ bp.jr_inv(phi), np.eye(3), atol=1e-9)
    assert np.isfinite(bp.jr_inv(np.pi * axis)).all()


# -- failures are reported, not crashed ------------------------------------------------


def _raises(*_: Any) -> Any:
    raise TypeError("R: expected real numbers, got a fake array")


def _fake(key: str, call: Any, module: str = "numpy") -> Lib:
    ops = {op: Op(call, "fake") for op in ("m2q", "q2m", "qmul", "exp", "log", "rpy")}
    return Lib(key, key, "numpy", module, "numpy", lambda: ops)


def test_a_library_that_raises_or_is_missing_is_reported_per_case() -> None:
    fw = backends_measure.Framework("numpy")
    data = backends_measure.random_inputs(np.random.default_rng(1), 50)
    libs = [
        _fake("posekit.fake", _raises),
        _fake("peer.fake", lambda R: np.zeros((50, 4))),
        _fake("gone.fake", _raises, module="no_such_module_here"),
        _fake("numpy.ok", lambda R: R[..., 0, :].copy()),
    ]
    want = data["R"][..., 0, :]
    rows = backends_measure._speed_case(fw, libs, "m2q", "float64", data, want, 2, 1e-4)
    by = {r["lib"]: r for r in rows}
    assert by["posekit.fake"]["status"] == "error"
    assert by["posekit.fake"]["detail"].startswith("posekit: not yet available on numpy (TypeError")
    assert by["peer.fake"]["status"] == "wrong"
    assert "from posekit on NumPy" in by["peer.fake"]["detail"]
    assert by["gone.fake"]["status"] == "not installed"
    assert "no_such_module_here" in by["gone.fake"]["detail"]
    assert missing(libs[2]) == by["gone.fake"]["detail"]
    assert by["numpy.ok"]["status"] == "ok"
    assert by["numpy.ok"]["ns"] > 0


def test_a_result_of_the_wrong_array_kind_is_an_error_not_a_number() -> None:
    torch = pytest.importorskip("torch", reason="torch is not installed in this venv")
    fw = backends_measure.Framework("torch")
    lib = Lib("posekit.torch", "posekit on torch", "torch", "numpy", "numpy", dict)
    with pytest.raises(TypeError, match=r"returns numpy\.ndarray for a torch input"):
        fw.owned(lib, np.zeros(3))
    fw.owned(lib, torch.zeros(3))


def test_a_dead_measuring_process_is_one_error_row() -> None:
    rows = backends.measure("speed", "no-such-framework", backends.QUICK)
    assert len(rows) == 1
    assert rows[0]["status"] == "error"
    assert rows[0]["detail"].startswith("process failed: ")


def test_the_pages_show_failures_and_ratios() -> None:
    rows = [
        {"lib": "posekit.numpy", "op": "m2q", "dtype": "float64", "status": "ok", "ns": 100.0},
        {"lib": "roma", "op": "m2q", "dtype": "float64", "status": "ok", "ns": 150.0},
        {"lib": "posekit.torch", "op": "m2q", "dtype": "float64", "status": "error",
         "detail": "posekit: not yet available on torch (TypeError: x)"},
    ]  # fmt: skip
    text = backends.speed_markdown(rows, "python -m benchmarks --backends", "today", 1.0, 10)
    assert "| matrix → quaternion | error | 150 (1.50×†) |" in text
    assert "- **posekit on torch**, error: posekit: not yet available on torch" in text
    assert text.startswith("# Benchmarks on PyTorch and JAX")
    assert "`python -m benchmarks --backends`" in text
    cell = backends.accuracy_cell
    ok = {"status": "ok", "dtype": "float64", "value": 1e-16, "grad_finite": True,
          "grad_max": 1.0, "grad_err": 2e-16}  # fmt: skip
    assert cell(ok) == "1.0e-16 · 2.0e-16"
    assert cell({**ok, "grad_finite": False}) == "1.0e-16 · **NaN/inf grad**"
    assert cell({**ok, "value": float("nan")}).startswith("**NaN** · ")
    assert cell({**ok, "value": 0.3, "grad_err": 1.0}) == "**3.0e-01** · **1.0e+00**"
    assert cell({**ok, "grad_err": None}) == "1.0e-16 · \\|J\\| 1"


@pytest.mark.skipif(
    not all(importlib.util.find_spec(m) for m in ("torch", "roma", "jax")),
    reason="torch, roma and jax are installed only in the backends venv",
)
def test_quick_run_with_a_peer_writes_both_pages(tmp_path: Path) -> None:
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "benchmarks",
            "--backends",
            "--quick",
            "--libs",
            "roma,posekit.numpy,pytorch3d",
            "--output",
            str(tmp_path),
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    speed = (tmp_path / "backends-benchmarks.md").read_text(encoding="utf-8")
    acc = (tmp_path / "backends-accuracy.md").read_text(encoding="utf-8")
    row = next(line for line in speed.splitlines() if line.startswith("| matrix → quaternion"))
    assert row.count("×") == 2  # roma and posekit on NumPy timed, ratios given
    assert "**pytorch3d**, not installed" in speed
    assert "| rpy pitch 90° | " in acc
    assert "roma" in acc
    table = acc[acc.index("## matrix → roll-pitch-yaw (ZYX), float64") :]
    lock = next(line for line in table.splitlines() if line.startswith("| rpy pitch 90° |"))
    assert "NaN/inf grad" in lock  # roma's gradient at the gimbal lock


def test_accuracy_only_columns_are_not_timed_and_numpy_runs_beside_torch() -> None:
    torch_side = [lib.key for lib in backends_measure._libs("torch", None)]
    assert "posekit.numpy" in torch_side
    assert "scipy.torch.default" in torch_side
    timed = [lib.key for lib in backends_measure._libs("torch", None) if lib.timed]
    assert "scipy.torch.default" not in timed
    assert "posekit.torch" in timed
    assert "posekit.numpy" not in [lib.key for lib in backends_measure._libs("jax", None)]
