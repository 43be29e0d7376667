"""The API reference is generated from ``posekit.__all__`` and covers every public name.

docs/_ext/posekit_apigen.py writes the reference pages at each Sphinx build and stops the
build on a public name without a docstring; these tests run the same generator and check
without Sphinx, so the suite catches a gap before the site is built.
"""

from __future__ import annotations

import importlib.util
import inspect
from pathlib import Path
from types import ModuleType

import pytest

import posekit
from posekit import SE3

EXT = Path(__file__).resolve().parents[1] / "docs" / "_ext" / "posekit_apigen.py"


@pytest.fixture(scope="module")
def apigen() -> ModuleType:
    spec = importlib.util.spec_from_file_location("posekit_apigen", EXT)
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def pages(apigen: ModuleType) -> dict[str, str]:
    return apigen.pages()  # type: ignore[no-any-return]


def test_every_public_name_has_a_docstring(apigen: ModuleType) -> None:
    assert apigen.undocumented() == []


def test_a_new_name_without_a_docstring_is_found(
    apigen: ModuleType, monkeypatch: pytest.MonkeyPatch
) -> None:
    def tr2new(T: object) -> object:
        return T

    monkeypatch.setattr(posekit, "tr2new", tr2new, raising=False)
    monkeypatch.setattr(posekit, "__all__", [*posekit.__all__, "tr2new"])
    assert apigen.undocumented() == ["tr2new"]


def test_a_new_method_without_a_docstring_is_found(
    apigen: ModuleType, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(SE3, "twirl", lambda self: self, raising=False)
    assert apigen.undocumented() == ["SE3.twirl"]


def test_every_function_is_on_a_page(pages: dict[str, str]) -> None:
    text = "\n".join(pages.values())
    for name in posekit.__all__:
        obj = getattr(posekit, name)
        directive = "autoclass" if inspect.isclass(obj) else "autofunction"
        target = (
            f"{obj.__module__}.{name}" if obj.__module__ == "posekit.plot" else f"posekit.{name}"
        )
        assert f".. {directive}:: {target}\n" in text, name


def test_every_function_of_posekit_plot_is_on_the_plot_page(pages: dict[str, str]) -> None:
    from posekit import plot

    page = pages["functions-plot.rst"]
    names = [n for n in plot.__all__ if inspect.isfunction(getattr(plot, n))]
    assert "default_length" in names
    for name in names:
        assert f".. autofunction:: posekit.plot.{name}\n" in page, name


def test_every_public_member_is_listed(pages: dict[str, str]) -> None:
    for name in ("SE3", "SO3", "Quaternion", "UnitQuaternion", "Twist3"):
        page = pages[f"class-{name}.rst"]
        members = [m for m in dir(getattr(posekit, name)) if not m.startswith("_")]
        assert members
        for m in members:
            assert f"\n      {m}\n" in page, f"{name}.{m}"


def test_a_new_function_gets_a_page_without_an_edit(
    apigen: ModuleType, monkeypatch: pytest.MonkeyPatch
) -> None:
    def tr2new(T: object) -> object:
        """Return T."""
        return T

    tr2new.__module__ = "posekit.core.newthing"
    monkeypatch.setattr(apigen, "_help", lambda *args: "")
    monkeypatch.setattr(posekit, "tr2new", tr2new, raising=False)
    monkeypatch.setattr(posekit, "__all__", [*posekit.__all__, "tr2new"])
    page = apigen.pages()["functions-core-newthing.rst"]
    assert ".. autofunction:: posekit.tr2new" in page


def test_the_cli_page_holds_the_usage_of_this_build(pages: dict[str, str]) -> None:
    page = pages["cli.rst"]
    assert "usage: posekit show [options] TERM [TERM ...]" in page
    assert ".. autofunction:: posekit.cli.main" in page
