"""The package's layers: imports point down, no private name crosses a module, and
`import posekit` stays light.

The layers, bottom up (:data:`LAYERS`), and what each may import at module level:

- ``checks``: argument coercion and every validator (``_checks``; the validity of poses,
  tolerances and the rotation test, in ``_checks.poses``), on NumPy alone;
- ``ops``: the operations objects, assembly and input adapters, dispatch and blocking
  (``core._ops``), the generic path (``core._generic``), the compiled kernels, Dask and
  plain PyTorch CPU tensors on the NumPy path (``core._torch_cpu``);
  they may import ``checks``;
- ``formulas``: the core modules, one per representation; they may import ``checks``,
  ``ops`` and the formula modules before them;
- ``printing``: the text forms; it may import everything below;
- ``classes``: the shared base of every class (``_pose``), the rotation mixin, the
  quaternion classes, the base of SO3 and SE3 (``_pose.matrices``) and the matrix
  classes; everything below;
- ``front``: ``plot``, the command line and the package's public face.

Within a layer a module may import the modules listed before it. Inside functions (lazy
imports) and under ``TYPE_CHECKING`` (never run) anything may be reached, save ``plot``,
which only the classes (and the front) may reach; matplotlib and scipy are imported only
there. Private names (a leading underscore) stay in their module: what another module
needs is public in the package (its module's name keeps the underscore).
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "posekit"

LAYERS = {
    "checks": ["_checks", "_checks.poses"],
    "ops": [
        "core",
        "core._kernel_math",
        "core._kernel_loops",
        "core._kernel_source",
        "core._kernels",
        "core._torch_cpu",
        "core._ops",
        "core._generic",
        "core._dask",
    ],
    "formulas": [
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
    ],
    "printing": ["printing"],
    "classes": [
        "_pose",
        "_rotations",
        "_quaternion",
        "quaternion",
        "_pose.matrices",
        "so3",
        "se3",
        "twist",
    ],
    "front": ["plot", "_cli_report", "cli", "__main__", "__init__"],
}
ORDER = [m for modules in LAYERS.values() for m in modules]
THIRD_PARTY_OK = {
    "numpy",
    "__future__",
    "typing",
    "collections",
    "math",
    "functools",
    "contextlib",  # loaded by NumPy already
    "types",  # loaded by NumPy (and functools) already
    "operator",
    "sys",
}


def rank(module: str) -> int:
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
        or (isinstance(f, ast.If) and ast.unparse(f.test) == "TYPE_CHECKING")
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
            assert module in LAYERS["classes"] + LAYERS["front"], (
                f"posekit.{module} line {line} reaches posekit.plot"
            )


def private_imports(path: Path) -> list[str]:
    """``from posekit... import _name`` in a file (module-level or not), for a name that is
    not a module: ``name (line)``."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.ImportFrom):
            continue
        if node.level == 0 and not (node.module or "").startswith("posekit"):
            continue
        for alias, target in zip(node.names, resolve(path, node), strict=True):
            private = alias.name.startswith("_") and not alias.name.startswith("__")
            if private and not target.endswith("." + alias.name) and target != alias.name:
                found.append(f"{alias.name} (line {node.lineno})")
    return found


@pytest.mark.parametrize("path", FILES, ids=[module_name(p) for p in FILES])
def test_no_private_name_crosses_modules(path: Path) -> None:
    found = private_imports(path)
    assert not found, f"posekit.{module_name(path)} imports private names: {', '.join(found)}"


def test_import_posekit_is_light() -> None:
    code = (
        "import sys, posekit; "
        "bad = [m for m in ('matplotlib', 'scipy') if m in sys.modules]; "
        "print(','.join(bad))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


#: NumPy and float calls through every layer (functions, classes, printing, a refusal).
NUMPY_CALLS = """
import sys, numpy as np, posekit as pk
R = pk.rpy2r(0.1, 0.2, 0.3)
T = pk.trotx(0.4) @ pk.transl(1.0, 2.0, 3.0)
Rs = pk.rand_r(np.random.default_rng(0), 5)
q = pk.r2q(R); pk.q2r(q); pk.tr2eul(R); pk.tr2rpy(Rs); pk.r2q(Rs); pk.qmean(pk.r2q(Rs))
pk.trlog(T); pk.trexp(pk.trlog(T)); pk.trinterp(T, T, 0.5); pk.tr2angvec(R.tolist())
pk.angvec2r(0.3, [1, 0, 0]); pk.oa2r([0, 1, 0], [0, 0, 1]); pk.qqmul(q, q); pk.trnorm(R)
a = pk.SE3(T) * pk.SE3.Rx(0.2); pk.SO3(Rs).inv(); pk.UnitQuaternion(q) * pk.UnitQuaternion(q)
pk.Twist3(a).exp(0.5); str(a); pk.trprint(T)
try:
    pk.r2q(np.zeros((3, 3)))
except ValueError:
    pass
print("posekit.core._generic" in sys.modules)
"""


def test_numpy_paths_never_import_the_generic_path() -> None:
    """The generic path (:mod:`posekit.core._generic`) is imported only when an array of
    another library arrives: NumPy arrays, lists and floats never load it."""
    out = subprocess.run(
        [sys.executable, "-c", NUMPY_CALLS], capture_output=True, text=True, check=True
    )
    assert out.stdout.split()[-1] == "False", out.stdout


def validators(path: Path) -> list[str]:
    """Module-level functions of a file named as validators (``check...``, ``_check...``,
    ``raise_...``)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return [
        f"{n.name} (line {n.lineno})"
        for n in tree.body
        if isinstance(n, ast.FunctionDef) and n.name.lstrip("_").startswith(("check", "raise_"))
    ]


@pytest.mark.parametrize("path", FILES, ids=[module_name(p) for p in FILES])
def test_validators_live_in_checks(path: Path) -> None:
    """Every validator is in ``_checks`` (its room): other modules call them."""
    if module_name(path).split(".")[0] == "_checks":
        return
    found = validators(path)
    assert not found, f"posekit.{module_name(path)} defines validators: {', '.join(found)}"
