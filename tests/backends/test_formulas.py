"""Formula functions are written once, against an operations object: no ``np.`` and no
``math.`` inside them (a test in the manner of tests/test_layering.py, on the AST), so
that they run unchanged on Python floats, NumPy and every array-API library."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

CORE = Path(__file__).resolve().parents[2] / "src" / "posekit" / "core"

#: module -> the formula functions in it
FORMULAS = {
    "rotations.py": ("_rx", "_ry", "_rz", "hom_entries", "skew_entries"),
    "../_checks/poses.py": ("gram_det",),
    "angvec.py": ("rodrigues",),
    "quaternions.py": (
        "r_entries",
        "_k_diagonal",
        "_k_column",
        "shepperd_select",
        "_hamilton",
        "_rotate",
    ),
    "lie.py": ("_series", "_cross", "_parts", "_abc", "_d", "_vmul", "_so3_log"),
}


def _functions(path: Path) -> dict[str, ast.FunctionDef]:
    tree = ast.parse(path.read_text())
    return {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}


@pytest.mark.parametrize(("module", "name"), [(m, f) for m, fs in FORMULAS.items() for f in fs])
def test_formula_uses_no_numpy_or_math(module: str, name: str) -> None:
    fn = _functions(CORE / module)[name]
    used = sorted(
        {
            f"{n.value.id}.{n.attr}"
            for n in ast.walk(fn)
            if isinstance(n, ast.Attribute)
            and isinstance(n.value, ast.Name)
            and n.value.id in ("np", "numpy", "math")
        }
    )
    assert not used, f"{module}:{name} uses {used}; use the ops argument instead"


def test_the_check_sees_numpy() -> None:
    src = "def f(x, xp):\n    return np.sqrt(x) + math.pi\n"
    fn = ast.parse(src).body[0]
    found = [n for n in ast.walk(fn) if isinstance(n, ast.Attribute)]
    assert {n.value.id for n in found if isinstance(n.value, ast.Name)} == {"np", "math"}
