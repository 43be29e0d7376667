"""Generate the API reference of posekit from ``posekit.__all__``, and refuse gaps.

The pages are written at every build (Sphinx's ``builder-inited``) into ``docs/api/``:
one page per module of functions, one per class with every public method and property,
one for the command line with its ``--help`` text as the build's own run prints it. A name
added to ``posekit.__all__`` or a public method added to a class appears without an edit
here. A public name without a docstring stops the build (:func:`undocumented`; the test
suite runs the same check).
"""

from __future__ import annotations

import inspect
import subprocess
import sys
from pathlib import Path
from typing import Any

import posekit

#: Titles of the function pages, by defining module; a module not listed gets its name.
TITLES = {
    "posekit.core.rotations": "Rotation matrices and skew-symmetric matrices",
    "posekit.core.transforms": "Homogeneous transforms",
    "posekit.core.euler": "Euler angles (ZYZ and all 12 sequences)",
    "posekit.core.rpy": "Roll, pitch, yaw",
    "posekit.core.twovec": "Two vectors",
    "posekit.core.angvec": "Angle and axis",
    "posekit.core.quaternions": "Quaternions",
    "posekit.core.lie": "Exponential, logarithm, twists, adjoint, Jacobians",
    "posekit.core.interp": "Interpolation",
    "posekit.core.average": "Averages and distances",
    "posekit.core.random": "Random poses",
    "posekit.printing": "Printing",
    "posekit.plot": "Plotting (posekit.plot)",
}

#: Modules whose functions are documented under their own module rather than ``posekit``.
OWN_NAMESPACE = {"posekit.plot"}


def public_functions() -> dict[str, list[str]]:
    """Functions of ``posekit.__all__``, by defining module, in the order of ``TITLES``,
    and the functions of ``posekit.plot.__all__`` (such as ``default_length``)."""
    groups: dict[str, list[str]] = {}
    for name in sorted(posekit.__all__):
        obj = getattr(posekit, name)
        if not inspect.isclass(obj):
            groups.setdefault(obj.__module__, []).append(name)
    for name in plot_functions():
        if name not in groups.setdefault("posekit.plot", []):
            groups["posekit.plot"].append(name)
    groups["posekit.plot"].sort()
    rank = {module: i for i, module in enumerate(TITLES)}
    return dict(sorted(groups.items(), key=lambda kv: (rank.get(kv[0], len(rank)), kv[0])))


def plot_functions() -> list[str]:
    """Functions of ``posekit.plot.__all__`` (matplotlib is imported only when they run)."""
    from posekit import plot

    return sorted(n for n in plot.__all__ if inspect.isfunction(getattr(plot, n)))


def public_classes() -> list[str]:
    """Classes of ``posekit.__all__``."""
    return sorted(n for n in posekit.__all__ if inspect.isclass(getattr(posekit, n)))


def public_members(cls: type) -> list[str]:
    """Public methods, properties and attributes of a class, inherited ones included."""
    return sorted(m for m in dir(cls) if not m.startswith("_"))


def _doc(owner: Any, name: str) -> str | None:
    raw = inspect.getattr_static(owner, name)
    if isinstance(raw, property):
        return raw.__doc__
    return inspect.getdoc(getattr(owner, name))


def undocumented() -> list[str]:
    """Every public name (function, class, class member, the CLI) without a docstring."""
    missing = [n for n in posekit.__all__ if not inspect.getdoc(getattr(posekit, n))]
    from posekit import plot

    missing += [f"plot.{n}" for n in plot_functions() if not inspect.getdoc(getattr(plot, n))]
    for cname in public_classes():
        cls = getattr(posekit, cname)
        missing += [f"{cname}.{m}" for m in public_members(cls) if not _doc(cls, m)]
    from posekit import cli

    if not inspect.getdoc(cli.main):
        missing.append("posekit.cli.main")
    return missing


def _target(name: str) -> str:
    if not hasattr(posekit, name):
        return f"posekit.plot.{name}"
    obj = getattr(posekit, name)
    module = obj.__module__
    return f"{module}.{name}" if module in OWN_NAMESPACE else f"posekit.{name}"


def _title(text: str) -> str:
    return f"{text}\n{'=' * len(text)}\n"


def _slug(module: str) -> str:
    return module.removeprefix("posekit.").replace(".", "-")


def _function_page(module: str, names: list[str]) -> str:
    namespace = module if module in OWN_NAMESPACE else "posekit"
    lines = [_title(TITLES.get(module, module)), f".. currentmodule:: {namespace}\n"]
    lines += [".. autosummary::\n", *[f"   {n}" for n in names], ""]
    lines += [f".. autofunction:: {_target(n)}\n" for n in names]
    return "\n".join(lines)


def _class_page(cname: str) -> str:
    cls = getattr(posekit, cname)
    members = public_members(cls)
    lines = [_title(f"{cname}"), ".. currentmodule:: posekit\n"]
    lines += [
        f".. autoclass:: posekit.{cname}",
        f"   :members: {', '.join(members)}",
        "   :inherited-members:",
        "   :undoc-members:",
        "",
        "   .. rubric:: Methods and properties",
        "",
        "   .. autosummary::",
        "",
        *[f"      {m}" for m in members],
        "",
    ]
    return "\n".join(lines)


def _help(*args: str) -> str:
    run = subprocess.run(
        [sys.executable, "-m", "posekit", *args], capture_output=True, text=True, check=True
    )
    return "\n".join("   " + line if line else "" for line in run.stdout.splitlines())


def _cli_page() -> str:
    return "\n".join(
        [
            _title("The posekit command"),
            "``posekit show TERM...`` prints a pose in every representation. The text below",
            "is what ``posekit --help`` and ``posekit show --help`` print, run by this build.\n",
            "::\n",
            "   $ posekit --help",
            _help("--help"),
            "",
            "::\n",
            "   $ posekit show --help",
            _help("show", "--help"),
            "",
            ".. autofunction:: posekit.cli.main",
            "",
        ]
    )


def pages() -> dict[str, str]:
    """The generated pages, ``{file name: reST text}``."""
    functions = public_functions()
    out = {f"functions-{_slug(m)}.rst": _function_page(m, n) for m, n in functions.items()}
    out.update({f"class-{c}.rst": _class_page(c) for c in public_classes()})
    out["cli.rst"] = _cli_page()
    rows = []
    for names in functions.values():
        rows += [f"   {_target(n).removeprefix('posekit.')}" for n in names]
    rows += [f"   {c}" for c in public_classes()]
    toc = sorted(Path(f).stem for f in out)
    out["index.rst"] = "\n".join(
        [
            _title("API reference"),
            "Every public name of posekit, generated from ``posekit.__all__`` and the numpydoc",
            "docstrings. Functions take one pose or a batch (leading dimensions); the classes",
            "hold one array each. Conventions: :doc:`/conventions`.\n",
            ".. currentmodule:: posekit\n",
            ".. autosummary::\n",
            *sorted(rows, key=lambda r: r.rsplit(".", 1)[-1].lower()),
            "",
            ".. toctree::",
            "   :maxdepth: 1\n",
            *[f"   {t}" for t in toc],
            "",
        ]
    )
    return out


def write(outdir: Path) -> None:
    """Write the pages, touching only files whose text changed (keeps rebuilds short)."""
    outdir.mkdir(parents=True, exist_ok=True)
    wanted = pages()
    for stale in {p.name for p in outdir.glob("*.rst")} - set(wanted):
        (outdir / stale).unlink()
    for name, text in wanted.items():
        path = outdir / name
        if not path.exists() or path.read_text() != text:
            path.write_text(text)


def _generate(app: Any) -> None:
    from sphinx.errors import ExtensionError

    missing = undocumented()
    if missing:
        raise ExtensionError(f"public names without a docstring: {', '.join(missing)}")
    write(Path(app.srcdir) / "api")


def setup(app: Any) -> dict[str, Any]:
    app.connect("builder-inited", _generate)
    return {"parallel_read_safe": True}
