"""The document model's rendering: numbered anchors, nested contents, unique SVG ids, errata
items, folds named by what they hold."""

from __future__ import annotations

import re

from swarmstab.report.render import (
    Contents,
    Figure,
    Heading,
    Item,
    Math,
    Para,
    Table,
    caption_anchor,
    to_html,
    to_markdown,
)
from swarmstab.report.render import _unique_svg_ids as unique_svg_ids


def test_numbered_captions_get_anchors_and_the_papers_numbers_do_not():
    assert caption_anchor("Table R6.2. Radius.") == "table-r6-2"
    assert caption_anchor("Figure R7.2 (the paper's Figures 19 and 22).") == "figure-r7-2"
    assert caption_anchor("Table RA.1. Table 1, cell by cell.") == "table-ra-1"
    assert caption_anchor("Figure 5. (a) GCA trajectory") == ""  # the paper's own number


def test_svg_ids_are_prefixed_with_their_references_and_repeats_numbered():
    svg = ('<svg><defs><path id="m1"/><image id="img"/><image id="img"/></defs>'
           '<use xlink:href="#m1"/><g clip-path="url(#m1)"/></svg>')
    out = unique_svg_ids(svg, "f3-")
    assert re.findall(r'id="([^"]+)"', out) == ["f3-m1", "f3-img", "f3-img-2"]
    assert 'xlink:href="#f3-m1"' in out and "url(#f3-m1)" in out


def test_contents_nest_the_subsections_without_adding_numbers(tmp_path):
    blocks = [Contents(), Heading(2, "1. One"), Heading(3, "1.1 Sub"), Heading(2, "2. Two")]
    page = to_html(blocks, tmp_path, "t")
    nav = page[page.index("<nav"):page.index("</nav>")]
    assert "<ol" not in nav
    assert re.sub(r"\s", "", nav).count("<ul>") == 2  # the sections, and one nested list
    assert nav.index("1. One") < nav.index("1.1 Sub") < nav.index("2. Two")
    md = to_markdown(blocks)
    assert "- [1. One](#1-one)\n  - [1.1 Sub](#11-sub)\n- [2. Two](#2-two)" in md


def test_an_item_and_its_anchors_in_both_renderings(tmp_path):
    item = Item((Heading(4, "(32): agrees", anchor="eq-32"), Para("**Printed:**"),
                 Math(r"\dot R = V")), "good")
    page = to_html([item], tmp_path, "t")
    assert "<section class='item good'><h4 id='eq-32'>" in page
    assert "<strong>Printed:</strong>" in page
    md = to_markdown([item, Table(("a",), (("1",),), caption="Table R1.1. x.")])
    assert '<a id="eq-32"></a>\n\n#### (32): agrees' in md
    assert '<a id="table-r1-1"></a>' in md


def test_a_long_cell_folds_under_the_name_of_its_column(tmp_path):
    long = "$" + " + ".join(f"x_{{{i}}}" for i in range(60)) + "$"
    page = to_html([Table(("derived expression",), ((long,),))], tmp_path, "t")
    assert "<summary>show the derived expression</summary>" in page
    assert "characters of LaTeX" not in page


def test_a_figure_is_inlined_with_its_anchor(tmp_path):
    (tmp_path / "f.svg").write_text('<?xml version="1.0"?>\n<svg><path id="p"/></svg>')
    page = to_html([Figure("f.svg", "Figure R1.1. A figure.")], tmp_path, "t")
    assert "<figure id='figure-r1-1'><svg><path id=\"f1-p\"/></svg>" in page
