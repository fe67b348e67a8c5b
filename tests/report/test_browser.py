"""The HTML report in a real browser: headless Chromium (Debian's package) driven by
Playwright. Skipped, with the reason, only when no Chromium can be found."""

from __future__ import annotations

import shutil

import pytest

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="no Chromium on this machine "
                                "(Debian: apt-get install chromium; .ci/run installs it)")
ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]


@pytest.fixture(scope="module")
def page(built):
    sync_api = pytest.importorskip("playwright.sync_api", reason="playwright is not installed")
    out, _ = built
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        pg = browser.new_page(viewport={"width": 1280, "height": 900})
        errors: list[str] = []
        pg.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
        pg.on("pageerror", lambda e: errors.append(str(e)))
        requests: list[str] = []
        pg.on("request", lambda r: requests.append(r.url))
        pg.goto((out / "derivation.html").as_uri())
        pg.wait_for_load_state("load")
        yield pg, errors, requests
        browser.close()


def test_no_horizontal_scrolling_at_1280(page):
    pg, _, _ = page
    assert pg.evaluate("document.documentElement.scrollWidth") <= 1280
    pg.evaluate("document.querySelectorAll('details').forEach(d => d.open = true)")
    assert pg.evaluate("document.documentElement.scrollWidth") <= 1280
    spinners = pg.evaluate("Array.from(document.querySelectorAll('.math'))"
                           ".filter(e => e.scrollHeight > e.clientHeight + 1).length")
    assert spinners == 0


def test_every_formula_has_a_box(page):
    pg, _, _ = page
    pg.evaluate("document.querySelectorAll('details').forEach(d => d.open = true)")
    total = pg.evaluate("document.querySelectorAll('math').length")
    empty = pg.evaluate("Array.from(document.querySelectorAll('math')).filter(m => {"
                        "const r = m.getBoundingClientRect(); return !(r.width > 0 && "
                        "r.height > 0)}).length")
    assert total > 100 and empty == 0


def test_matrix_brackets_stretch(page):
    pg, _, _ = page
    tables = pg.evaluate("Array.from(document.querySelectorAll('mtable.bmatrix')).map(t => {"
                         "const r = t.getBoundingClientRect(); return [r.height, "
                         "t.querySelectorAll('mtr').length]})")
    assert tables and all(h > 8 * rows for h, rows in tables)


def test_every_figure_is_rendered(page):
    pg, _, _ = page
    boxes = pg.evaluate("Array.from(document.querySelectorAll('figure svg')).map(s => {"
                        "const r = s.getBoundingClientRect(); return [r.width, r.height]})")
    assert boxes and all(w > 100 and h > 50 for w, h in boxes)


def test_inline_code_is_code(page):
    pg, _, _ = page
    assert pg.evaluate("document.querySelectorAll('p code').length") > 5
    assert "`" not in pg.evaluate("Array.from(document.querySelectorAll('p'))"
                                  ".map(p => p.textContent).join(' ')")


def test_no_console_errors_and_nothing_fetched(page):
    _, errors, requests = page
    assert errors == []
    assert all(u.startswith("file:") or u.startswith("data:") for u in requests), requests


def test_print_keeps_figures_whole(page, tmp_path):
    pg, _, _ = page
    pg.emulate_media(media="print")
    assert pg.evaluate("getComputedStyle(document.querySelector('figure')).breakInside") \
        == "avoid"
    pdf = tmp_path / "report.pdf"
    pg.pdf(path=str(pdf))
    assert pdf.stat().st_size > 10_000
    pg.emulate_media(media="screen")


def test_screenshot_of_every_section(page, tmp_path):
    pg, _, _ = page
    headings = pg.locator("h2")
    count = headings.count()
    assert count >= 8
    for i in range(count):
        headings.nth(i).scroll_into_view_if_needed()
        shot = tmp_path / f"section-{i + 1}.png"
        pg.screenshot(path=str(shot))
        assert shot.stat().st_size > 1000
