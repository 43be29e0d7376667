"""The pictures of docs/gallery (shown by the README) come from the gallery scripts.

``docs/make_gallery.py`` maps each script of ``docs/examples`` to the files it writes;
sphinx-gallery runs the same scripts for the site. These tests keep the map complete and
run one script end to end.
"""

from __future__ import annotations

import ast
import importlib.util
from pathlib import Path
from types import ModuleType

import pytest

DOCS = Path(__file__).resolve().parents[1] / "docs"


@pytest.fixture(scope="module")
def make_gallery() -> ModuleType:
    pytest.importorskip("matplotlib")
    spec = importlib.util.spec_from_file_location("make_gallery", DOCS / "make_gallery.py")
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_gallery_picture_has_a_script(make_gallery: ModuleType) -> None:
    made = set(make_gallery.PICTURES.values()) | set(make_gallery.ANIMATIONS.values())
    assert {p.name for p in (DOCS / "gallery").iterdir()} == made
    for script in set(make_gallery.PICTURES) | set(make_gallery.ANIMATIONS):
        assert (DOCS / "examples" / script).is_file(), script


def test_every_example_has_a_title() -> None:
    scripts = sorted((DOCS / "examples").glob("*.py"))
    assert len(scripts) >= 7
    for script in scripts:
        doc = ast.get_docstring(ast.parse(script.read_text()))
        assert doc is not None, script.name
        title, underline = doc.strip().splitlines()[:2]
        assert set(underline) == {"="}, script.name
        assert len(underline) >= len(title), script.name


def test_a_script_writes_its_picture(make_gallery: ModuleType, tmp_path: Path) -> None:
    written = make_gallery.make("plot_frame.py", tmp_path)
    assert written == [tmp_path / "frame.png"]
    assert (tmp_path / "frame.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
