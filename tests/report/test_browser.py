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


#: Elements that scroll (overflow auto or scroll) although their content overflows them: a
#: scrollbar under non-overlay scrollbars (Windows, many Linux desktops, print).
SCROLLING = """sel => Array.from(document.querySelectorAll(sel)).filter(e => {
  const cs = getComputedStyle(e);
  const scrolls = v => v === 'auto' || v === 'scroll';
  return (scrolls(cs.overflowX) && e.scrollWidth > e.clientWidth + 1)
      || (scrolls(cs.overflowY) && e.scrollHeight > e.clientHeight + 1)
      || (cs.overflowX === 'hidden' && e.scrollWidth > e.clientWidth + 1);
}).map(e => e.textContent.slice(0, 60))"""


def test_no_math_element_scrolls_or_is_clipped(page):
    """Every formula, in a table cell or on a line of its own (the errata's printed and derived
    expressions among them), fits its box at 1280 px: no scrollbar, nothing clipped."""
    pg, _, _ = page
    pg.evaluate("document.querySelectorAll('details').forEach(d => d.open = true)")
    assert pg.evaluate(SCROLLING, "math, .math, td, th") == []
    items = pg.evaluate("document.querySelectorAll('section.item .math').length")
    assert items > 20
    assert pg.evaluate(SCROLLING, "section.item, section.item *") == []


def test_numbered_tables_and_figures_have_anchors(page):
    pg, _, _ = page
    unanchored = pg.evaluate("""Array.from(document.querySelectorAll('table, figure'))
      .filter(e => /^(Table|Figure) R[0-9A]/.test((e.querySelector('caption, figcaption')
        || {textContent: ''}).textContent) && !e.id).length""")
    assert unanchored == 0
    assert pg.evaluate("document.querySelectorAll('[id^=eq-]').length") > 30


def test_svg_ids_are_unique_across_the_page(page):
    pg, _, _ = page
    ids = pg.evaluate("Array.from(document.querySelectorAll('[id]')).map(e => e.id)")
    assert len(ids) == len(set(ids))
    # and every reference inside an SVG finds its own figure's element
    broken = pg.evaluate("""Array.from(document.querySelectorAll('svg [href], svg [*|href]'))
      .map(e => e.getAttribute('href') || e.getAttribute('xlink:href'))
      .filter(h => h && h.startsWith('#') && !document.getElementById(h.slice(1)))""")
    assert broken == []


def test_contents_list_the_subsections_numbered_once(page):
    pg, _, _ = page
    entries = pg.evaluate("Array.from(document.querySelectorAll('nav.toc a'))"
                          ".map(a => a.textContent)")
    assert any(e.startswith("6.2 ") for e in entries)
    assert pg.evaluate("document.querySelectorAll('nav.toc ol').length") == 0  # no 1. 1.
    assert pg.evaluate("getComputedStyle(document.querySelector('nav.toc li')).listStyleType") \
        == "none"


def test_print_opens_the_folded_items_and_keeps_the_contents(page, tmp_path):
    pg, _, _ = page
    pg.evaluate("document.querySelectorAll('details').forEach(d => d.open = false)")
    pg.emulate_media(media="print")
    try:
        hidden = pg.evaluate("""Array.from(document.querySelectorAll('details')).filter(d => {
          const inner = d.querySelector('math, p, span');
          return !inner || inner.getBoundingClientRect().height === 0; }).length""")
        assert hidden == 0
        assert pg.evaluate("getComputedStyle(document.querySelector('nav.toc')).display") \
            != "none"
        assert pg.evaluate(SCROLLING, "math, .math, td, pre") == []
    finally:
        pg.emulate_media(media="screen")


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
