"""The built site as a reader sees it, in headless Chromium (through Playwright).

Needs the built site (``sphinx-build -W docs docs/_build/html``, or ``POSEKIT_DOCS_HTML``),
the ``playwright`` package (``pip install -e ".[docs]"``) and a Chromium binary (Debian's
``chromium``; Playwright's own browser downloads are not used). Where one of them is
missing the tests skip and say which; with ``POSEKIT_DOCS_BROWSER=require`` (as in
``.ci/run``) they fail instead. Screenshots go to ``docs/_build/screenshots``.
"""

from __future__ import annotations

import functools
import http.server
import os
import shutil
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[1]
SITE = Path(os.environ.get("POSEKIT_DOCS_HTML", ROOT / "docs" / "_build" / "html"))
SHOTS = ROOT / "docs" / "_build" / "screenshots"
REQUIRED = os.environ.get("POSEKIT_DOCS_BROWSER") == "require"


def _missing(reason: str) -> None:
    if REQUIRED:
        pytest.fail(f"POSEKIT_DOCS_BROWSER=require, but {reason}")
    pytest.skip(reason)


def _chromium() -> str | None:
    for name in (os.environ.get("CHROMIUM", ""), "chromium", "chromium-browser", "google-chrome"):
        if name and (found := shutil.which(name)):
            return found
    return None


@pytest.fixture(scope="module")
def site() -> Iterator[str]:
    """The built site served over HTTP on a free local port; yields its base URL."""
    if not (SITE / "index.html").exists():
        _missing(f"no built site at {SITE} (run: sphinx-build -W docs docs/_build/html)")
    handler = functools.partial(_QuietHandler, directory=str(SITE))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}"
    finally:
        server.shutdown()
        server.server_close()


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: Any) -> None:
        pass


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        _missing("playwright is not installed (pip install -e '.[docs]')")
    executable = _chromium()
    if executable is None:
        _missing("no Chromium binary on PATH (apt-get install chromium)")
    with sync_playwright() as p:
        b = p.chromium.launch(
            executable_path=executable, args=["--headless", "--no-sandbox", "--disable-gpu"]
        )
        try:
            yield b
        finally:
            b.close()


@pytest.fixture
def page(browser: Any) -> Iterator[Any]:
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    pg = context.new_page()
    errors: list[str] = []
    pg.on("pageerror", lambda exc: errors.append(str(exc)))
    yield pg
    context.close()
    assert errors == [], f"JavaScript errors: {errors}"


def _shot(pg: Any, name: str) -> None:
    SHOTS.mkdir(parents=True, exist_ok=True)
    pg.screenshot(path=str(SHOTS / f"{name}.png"), full_page=False)


def _broken_images(pg: Any) -> list[str]:
    pg.wait_for_load_state("load")
    return pg.eval_on_selector_all(  # type: ignore[no-any-return]
        "img", "imgs => imgs.filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.src)"
    )


def test_index(site: str, page: Any) -> None:
    page.goto(f"{site}/index.html")
    assert "posekit" in page.title()
    assert page.locator("img[src*='chain.png']").count() == 1
    assert _broken_images(page) == []
    assert page.get_by_role("link", name="API reference").count() > 0
    _shot(page, "index")


def test_guide_page_has_executed_output_and_rendered_maths(site: str, page: Any) -> None:
    page.goto(f"{site}/guide/euler.html")
    assert page.get_by_role("heading", name="Singular configurations and gimbal lock").count()
    assert "-3.0416" in page.content()  # the notes' worked example, printed by the build
    page.wait_for_selector("mjx-container", timeout=15_000)  # MathJax typeset the formulas
    assert page.locator("mjx-container").count() >= 3
    _shot(page, "guide-euler")


def test_api_page(site: str, page: Any) -> None:
    page.goto(f"{site}/api/functions-core-euler.html")
    entry = page.locator("[id='posekit.tr2eul']")
    assert entry.count() == 1
    entry.scroll_into_view_if_needed()
    assert "flip" in page.locator("dl.py.function").filter(has=entry).inner_text()
    _shot(page, "api-euler")


def test_gallery_renders_with_images(site: str, page: Any) -> None:
    page.goto(f"{site}/auto_examples/index.html")
    thumbs = page.locator(".sphx-glr-thumbcontainer")
    assert thumbs.count() >= 7
    assert _broken_images(page) == []
    _shot(page, "gallery")
    page.goto(f"{site}/auto_examples/plot_gimbal_lock.html")
    assert page.locator("img.sphx-glr-single-img").count() == 1
    assert _broken_images(page) == []
    _shot(page, "gallery-gimbal-lock")


def test_search_finds_tr2eul(site: str, page: Any) -> None:
    page.goto(f"{site}/index.html")
    box = page.locator("input[name='q']").first
    box.fill("tr2eul")
    box.press("Enter")
    page.wait_for_url("**/search.html?q=tr2eul*")
    hit = page.locator("#search-results a", has_text="tr2eul").first
    hit.wait_for(timeout=15_000)
    assert "functions-core-euler" in (hit.get_attribute("href") or "")
    _shot(page, "search-tr2eul")


def test_quaternion_guide_runs_the_toolbox_lines(site: str, page: Any) -> None:
    page.goto(f"{site}/guide/quaternions.html")
    heading = page.get_by_role("heading", name="quaternion objects")
    assert heading.count() == 1
    text = page.inner_text("article")
    assert "q = Quaternion(R)" in text
    assert "q.plot()" in text
    assert "0.9689 < 0, 0, 0.2474 >" in text  # print(q), printed by the build
    assert page.locator("img").count() >= 1  # the frame drawn by q.plot()
    assert _broken_images(page) == []
    heading.scroll_into_view_if_needed()
    _shot(page, "guide-quaternions")


def test_migration_page_shows_the_interp_refusal(site: str, page: Any) -> None:
    page.goto(f"{site}/migration-scipy.html")
    assert "pass n=5 or s=np.linspace(0, 1, 5)" in page.content()
    _shot(page, "migration-scipy")
    page.goto(f"{site}/migration-spatialmath.html")
    assert "T.interp(T1, n=10)" in page.inner_text("article")
    _shot(page, "migration-spatialmath")


def test_accuracy_page(site: str, page: Any) -> None:
    page.goto(f"{site}/accuracy.html")
    assert page.locator("table").count() >= 1
    assert "python -m benchmarks --accuracy" in page.inner_text("article")
    _shot(page, "accuracy")


def test_unitquaternion_api_page(site: str, page: Any) -> None:
    page.goto(f"{site}/api/class-UnitQuaternion.html")
    for member in ("angle", "SO3", "SE3", "interp", "printline", "norm", "plot"):
        assert page.locator(f"[id='posekit.UnitQuaternion.{member}']").count() == 1, member
    _shot(page, "api-unitquaternion")
