"""The package's layers: imports point down, and `import posekit` stays light.

Layers, bottom up: ``_checks``; the core modules in their order; ``printing``; the classes;
``plot``; the command line. A module may import its own layer's earlier modules and any
lower layer at module level. Inside functions (lazy imports) a class may also reach
``plot``, and anything may reach matplotlib or scipy.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "posekit"

CORE = [
    "core._kernel_loops",
    "core._kernel_source",
    "core._kernels",
    "core._ops",
    "core._dask",
    "core.rotations",
    "core.transforms",
    "core.euler",
    "core.rpy",
    "core.quaternions",
    "core.angvec",
    "core.twovec",
    "core.lie",
    "core.interp",
    "core.random",
    "core.average",
]
ORDER = [
    "_checks",
    "core",
    *CORE,
    "printing",
    "_pose",
    "_rotations",
    "_quaternion",
    "quaternion",
    "so3",
    "se3",
    "twist",
]
TOP = {"plot": 100, "_cli_report": 100.5, "cli": 101, "__main__": 102, "__init__": 103}
THIRD_PARTY_OK = {
    "numpy",
    "__future__",
    "typing",
    "collections",
    "math",
    "functools",
    "contextlib",  # loaded by NumPy already
    "operator",
    "sys",
}


def rank(module: str) -> int:
    if module in TOP:
        return TOP[module]
    if module in ORDER:
        return ORDER.index(module)
    raise AssertionError(f"module posekit.{module} is not placed in a layer in {__file__}")


def module_name(path: Path) -> str:
    rel = path.relative_to(SRC).with_suffix("")
    parts = [p for p in rel.parts if p != "__init__"] or ["__init__"]
    return ".".join(parts)


def package_of(path: Path) -> list[str]:
    return list(path.relative_to(SRC).parent.parts)


MODULES = {module_name(p) for p in SRC.rglob("*.py")}


def resolve(path: Path, node: ast.ImportFrom) -> list[str]:
    """Posekit-relative modules imported by a ``from ... import`` statement."""
    if node.level == 0:
        target = (node.module or "")[len("posekit") :].lstrip(".")
    else:
        pkg = package_of(path)
        pkg = pkg[: len(pkg) - (node.level - 1)]
        target = ".".join([*pkg, *([node.module] if node.module else [])])
    out = []
    for alias in node.names:
        sub = f"{target}.{alias.name}" if target else alias.name
        out.append(sub if sub in MODULES else target or "__init__")
    return out


def imports(path: Path) -> tuple[list[tuple[str, int]], list[tuple[str, int]]]:
    """(module-level, function-level) imports of a file: (name, line)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    top: list[tuple[str, int]] = []
    lazy: list[tuple[str, int]] = []
    function_lines = {
        n.lineno
        for f in ast.walk(tree)
        if isinstance(f, (ast.FunctionDef, ast.AsyncFunctionDef))
        for n in ast.walk(f)
        if isinstance(n, (ast.Import, ast.ImportFrom))
    }
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found = [(a.name, node.lineno) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level == 0 and not (node.module or "").startswith("posekit"):
                found = [(node.module or "", node.lineno)]
            else:
                found = [("posekit." + n, node.lineno) for n in resolve(path, node)]
        else:
            continue
        (lazy if node.lineno in function_lines else top).extend(found)
    return top, lazy


FILES = sorted(SRC.rglob("*.py"))


@pytest.mark.parametrize("path", FILES, ids=[module_name(p) for p in FILES])
def test_imports_point_down(path: Path) -> None:
    module = module_name(path)
    top, lazy = imports(path)
    here = rank(module)
    for name, line in top:
        if name.startswith("posekit."):
            target = name[len("posekit.") :]
            assert rank(target) < here or target == module, (
                f"posekit.{module} line {line} imports posekit.{target}, a higher layer"
            )
        elif module != "cli" and module != "plot" and module != "__main__":
            root = name.split(".")[0]
            assert root in THIRD_PARTY_OK, (
                f"posekit.{module} line {line} imports {name} at module level"
            )
    for name, line in lazy:
        target = name[len("posekit.") :] if name.startswith("posekit.") else ""
        if target == "plot":
            assert module in ORDER[ORDER.index("printing") + 1 :], (
                f"posekit.{module} line {line} reaches posekit.plot"
            )


def test_import_posekit_is_light() -> None:
    code = (
        "import sys, posekit; "
        "bad = [m for m in ('matplotlib', 'scipy') if m in sys.modules]; "
        "print(','.join(bad))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
