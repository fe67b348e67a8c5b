"""A small document model rendered twice: GitHub Markdown (``$$`` math) and one self-contained
HTML page (MathML via latex2mathml, SVG figures inlined, no network).

The HTML is laid out for a reader: a table of contents with anchors, captions on every table
and figure, inline code as ``<code>``, long expressions folded into ``<details>``, wide tables
that wrap instead of scrolling the page, matrix brackets drawn by CSS (so they stretch without
a math font), display equations that scroll sideways only when they must (never vertically),
and print rules that keep figures and table rows whole.
"""

from __future__ import annotations

import html
import re
from dataclasses import dataclass, field
from pathlib import Path

import latex2mathml.converter


@dataclass(frozen=True)
class Heading:
    level: int
    text: str
    anchor: str = ""  # derived from the text when empty


@dataclass(frozen=True)
class Para:
    text: str  # may hold inline math $...$ and inline code `...`


@dataclass(frozen=True)
class Math:
    latex: str
    anchor: str = ""  # an HTML id, for links to a numbered equation


@dataclass(frozen=True)
class Table:
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    caption: str = ""
    #: per column: a relative width (HTML ``<col>``), or 0 for automatic
    widths: tuple[int, ...] = ()
    #: per row: a CSS class for the HTML (``good``, ``bad`` ...), or ""
    classes: tuple[str, ...] = ()
    anchor: str = ""  # derived from the caption's number ("Table R6.2.") when empty


@dataclass(frozen=True)
class Figure:
    path: str  # relative to the report directory
    caption: str
    anchor: str = ""  # derived from the caption's number ("Figure R6.1.") when empty


@dataclass(frozen=True)
class Code:
    text: str


@dataclass(frozen=True)
class Contents:
    """The table of contents: the document's headings of ``levels`` (sections and their
    subsections), linked and nested; the headings carry their own numbers."""

    levels: tuple[int, ...] = field(default=(2, 3))


@dataclass(frozen=True)
class Item:
    """Blocks that belong together (one errata item), set off by a rule in the HTML; ``cls``
    colours the rule (``good``, ``bad`` or "")."""

    blocks: tuple[Heading | Para | Math | Code, ...]
    cls: str = ""


Block = Heading | Para | Math | Table | Figure | Code | Contents | Item
_INLINE = re.compile(r"\$([^$]+)\$|`([^`]+)`|\[([^\]]+)\]\(#([\w-]+)\)|\*\*([^*]+)\*\*")
#: LaTeX longer than this in a table cell is folded into ``<details>`` in the HTML.
FOLD_LENGTH = 160
#: Display math longer than this is set smaller (class ``long``), so that it fits the page.
LONG_MATH = 180
#: A caption's own number: ``Table R6.2.`` or ``Figure R8.1.`` (the report's, apart from the
#: paper's numbers).
_NUMBERED = re.compile(r"^(Table|Figure) (R(?:[A-Z]|\d+)(?:\.\d+)*[a-z]?)\b")


def caption_anchor(caption: str) -> str:
    """The HTML id of a numbered caption (``Table R6.2. ...`` -> ``table-r6-2``), or ``""``."""
    m = _NUMBERED.match(caption)
    if m is None:
        return ""
    return f"{m.group(1).lower()}-{m.group(2).lower().replace('.', '-')}"


def anchor_of(h: Heading) -> str:
    """The HTML id (and GitHub anchor) of a heading."""
    if h.anchor:
        return h.anchor
    text = re.sub(r"[^\w\s-]", "", h.text.lower())
    return re.sub(r"\s+", "-", text.strip())


def _brackets(mathml: str) -> str:
    """Draw matrix brackets with CSS: a fence pair around an ``mtable`` becomes a class on
    the table (``bmatrix`` for ``[ ]``, ``pmatrix`` for ``( )``)."""
    for open_, close, cls in (("[", "]", "bmatrix"), ("(", ")", "pmatrix")):
        mathml = re.sub(
            r'<mo stretchy="true" fence="true" form="prefix">' + re.escape(open_)
            + r"</mo><mtable>(.*?)</mtable>"
            + r'<mo stretchy="true" fence="true" form="postfix">' + re.escape(close) + "</mo>",
            f'<mtable class="{cls}">\\1</mtable>', mathml, flags=re.S)
    return mathml


def _mathml(latex: str, display: bool) -> str:
    try:
        out = latex2mathml.converter.convert(latex, display="block" if display else "inline")
    except Exception:  # a formula the converter cannot read stays as source
        return f"<code>{html.escape(latex)}</code>"
    return _brackets(out)


def _inline_html(text: str) -> str:
    parts, last = [], 0
    for m in _INLINE.finditer(text):
        parts.append(html.escape(text[last:m.start()]))
        if m.group(1) is not None:
            parts.append(_mathml(m.group(1), display=False))
        elif m.group(2) is not None:
            parts.append(f"<code>{html.escape(m.group(2))}</code>")
        elif m.group(5) is not None:
            parts.append(f"<strong>{html.escape(m.group(5))}</strong>")
        else:  # a link within the page: [text](#anchor)
            parts.append(f"<a href='#{m.group(4)}'>{html.escape(m.group(3))}</a>")
        last = m.end()
    parts.append(html.escape(text[last:]))
    return "".join(parts)


def _cell_html(text: str, header: str) -> str:
    """A table cell; long LaTeX folds into ``<details>``, its summary naming what it holds
    (the column's header)."""
    latex = "".join(m.group(1) or "" for m in _INLINE.finditer(text))
    if len(latex) > FOLD_LENGTH:
        what = re.sub(r"\$[^$]*\$|`[^`]*`", "", header).strip() or "expression"
        return (f"<details><summary>show the {html.escape(what)}</summary>"
                f"{_inline_html(text)}</details>")
    return _inline_html(text)


def _md_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _flat(blocks: list[Block]) -> list[Block]:
    """The blocks with every :class:`Item` replaced by its own blocks."""
    return [x for b in blocks for x in (b.blocks if isinstance(b, Item) else (b,))]


def _headings(blocks: list[Block], levels: tuple[int, ...]) -> list[Heading]:
    return [b for b in _flat(blocks) if isinstance(b, Heading) and b.level in levels]


def to_markdown(blocks: list[Block]) -> str:
    """GitHub-flavoured Markdown with ``$$`` display math."""
    out: list[str] = []
    for b in _flat(blocks):
        # an explicit anchor (an errata item, a numbered table, figure or equation) as an HTML
        # anchor, since GitHub derives a heading's own from its text
        anchor = (b.anchor or caption_anchor(b.caption)) if isinstance(b, (Table, Figure)) \
            else b.anchor if isinstance(b, (Heading, Math)) else ""
        if anchor:
            out.append(f'<a id="{anchor}"></a>')
        if isinstance(b, Heading):
            out.append("#" * b.level + " " + b.text)
        elif isinstance(b, Contents):
            top = min(b.levels)
            out.append("\n".join(f"{'  ' * (h.level - top)}- [{h.text}](#{anchor_of(h)})"
                                 for h in _headings(blocks, b.levels)))
        elif isinstance(b, Para):
            out.append(b.text)
        elif isinstance(b, Math):
            out.append("$$\n" + b.latex + "\n$$")
        elif isinstance(b, Table):
            lines = [f"*{b.caption}*", ""] if b.caption else []
            lines.append("| " + " | ".join(_md_cell(h) for h in b.header) + " |")
            lines.append("|" + "---|" * len(b.header))
            lines += ["| " + " | ".join(_md_cell(c) for c in r) + " |" for r in b.rows]
            out.append("\n".join(lines))
        elif isinstance(b, Figure):
            out.append(f"![{b.caption}]({b.path})\n\n*{b.caption}*")
        elif isinstance(b, Code):
            out.append("```\n" + b.text + "\n```")
    return "\n\n".join(out) + "\n"


STYLE = """
:root{--ink:#1d1f23;--rule:#c9ccd1;--soft:#f4f5f7;--good:#e3f4e1;--bad:#fbe3e1}
*{box-sizing:border-box}
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,"DejaVu Sans",sans-serif;
 color:var(--ink);max-width:72rem;margin:0 auto;padding:1rem 1.5rem;line-height:1.45}
h1,h2,h3{line-height:1.2}h2{border-bottom:1px solid var(--rule);padding-bottom:.2em;
 margin-top:2.2em}
math{font-family:"STIX Two Math","Latin Modern Math","DejaVu Math TeX Gyre","Cambria Math",
 math}
.math{overflow-x:auto;overflow-y:hidden;padding:.3em 0 .5em}
.math.long{font-size:.82em}
code{font-family:ui-monospace,"DejaVu Sans Mono",monospace;font-size:.92em;
 background:var(--soft);padding:0 .25em;border-radius:3px}
pre{background:var(--soft);padding:.6em .8em;border-radius:4px;overflow-x:auto}
pre code{background:none;padding:0}
table{border-collapse:collapse;font-size:.9rem;margin:.4em 0 1.2em;width:100%;
 table-layout:fixed}
table.auto{table-layout:auto;width:auto;max-width:100%}
caption{caption-side:top;text-align:left;font-weight:600;padding:.3em 0}
td,th{border:1px solid var(--rule);padding:3px 6px;vertical-align:top;
 overflow-wrap:anywhere}
th{background:var(--soft);text-align:left}
td math{max-width:100%}
tr.good td{background:var(--good)}tr.bad td{background:var(--bad)}
details summary{cursor:pointer;color:#35507a}
figure{margin:1em 0;break-inside:avoid;page-break-inside:avoid}
figure svg{max-width:100%;height:auto}
figcaption{font-size:.9rem;color:#444}
nav.toc{background:var(--soft);padding:.5em 1em;border-radius:4px}
nav.toc ul{margin:.2em 0;padding-left:1.2em;list-style:none}
nav.toc>ul{padding-left:0}nav.toc ul ul{font-size:.92em}
mtable.bmatrix,mtable.pmatrix{display:inline-table;width:auto;padding:.15em .55em;
 background-repeat:no-repeat}
mtable.bmatrix{background-image:linear-gradient(currentColor,currentColor),
 linear-gradient(currentColor,currentColor),linear-gradient(currentColor,currentColor),
 linear-gradient(currentColor,currentColor),linear-gradient(currentColor,currentColor),
 linear-gradient(currentColor,currentColor);
 background-size:1.5px 100%,1.5px 100%,.4em 1.5px,.4em 1.5px,.4em 1.5px,.4em 1.5px;
 background-position:left top,right top,left top,left bottom,right top,right bottom}
mtable.pmatrix{border-left:1.5px solid;border-right:1.5px solid;border-radius:.7em/50%}
.item{border-left:3px solid var(--rule);padding:.1em 0 .1em .9em;margin:1em 0}
.item.good{border-color:#6cb56a}.item.bad{border-color:#d9675d}.item p{margin:.3em 0}
.item h4{margin:.2em 0 .4em}
@media print{body{max-width:none;padding:0;font-size:10pt}
 .math,td,table,pre{overflow:visible!important}
 tr,figure,.math,.item h4{break-inside:avoid;page-break-inside:avoid}
 h2,h3,h4{break-after:avoid;page-break-after:avoid}
 details::details-content{content-visibility:visible;display:block}details>summary{display:none}
 a{color:inherit;text-decoration:none}}
"""


def _contents_html(headings: list[Heading], top: int) -> str:
    """Nested lists of linked headings (their own numbers shown, none added)."""
    out, depth = [], top - 1
    for h in headings:
        while depth < h.level:
            out.append("<ul>")
            depth += 1
        while depth > h.level:
            out.append("</ul>")
            depth -= 1
        out.append(f"<li><a href='#{anchor_of(h)}'>{html.escape(h.text)}</a></li>")
    out += ["</ul>"] * (depth - top + 1)
    return "".join(out)


_SVG_ID = re.compile(r"""\bid=(["'])([^"']+)\1""")


def _unique_svg_ids(svg: str, prefix: str) -> str:
    """Prefix every id of an inlined SVG and every reference to it (``url(#id)``,
    ``href="#id"``), so that ids stay unique across the page (matplotlib repeats them across
    figures, and within one for identical images: those get a suffix, their references keep
    the first)."""
    ids = {m.group(2) for m in _SVG_ID.finditer(svg)}
    if not ids:
        return svg
    names = "|".join(re.escape(i) for i in sorted(ids, key=len, reverse=True))
    seen: dict[str, int] = {}

    def rename(m: re.Match) -> str:  # a repeated id (identical images) gets a suffix
        seen[m.group(2)] = seen.get(m.group(2), 0) + 1
        again = f"-{seen[m.group(2)]}" if seen[m.group(2)] > 1 else ""
        return f"id={m.group(1)}{prefix}{m.group(2)}{again}{m.group(1)}"

    svg = re.sub(rf"""\bid=(["'])({names})\1""", rename, svg)
    svg = re.sub(rf"url\(#({names})\)", lambda m: f"url(#{prefix}{m.group(1)})", svg)
    return re.sub(rf"""(href=["'])#({names})(["'])""",
                  lambda m: f"{m.group(1)}#{prefix}{m.group(2)}{m.group(3)}", svg)


#: Opens every folded item before printing (a closed ``<details>`` prints closed), and closes
#: those it opened afterwards.
PRINT_SCRIPT = """<script>
(function(){var opened=[];
addEventListener('beforeprint',function(){document.querySelectorAll('details:not([open])')
.forEach(function(d){d.open=true;opened.push(d);});});
addEventListener('afterprint',function(){opened.forEach(function(d){d.open=false;});
opened=[];});})();
</script>"""


def _block_html(b: Block, root: Path, document: list[Block], figures: list[int]) -> str:
    """One block as HTML (``figures`` counts the figures so far, for their SVG ids)."""
    if isinstance(b, Item):
        inner = "".join(_block_html(x, root, document, figures) for x in b.blocks)
        return f"<section class='{f'item {b.cls}'.strip()}'>{inner}</section>"
    if isinstance(b, Heading):
        return f"<h{b.level} id='{anchor_of(b)}'>{_inline_html(b.text)}</h{b.level}>"
    if isinstance(b, Contents):
        return ("<nav class='toc'><strong>Contents</strong>"
                f"{_contents_html(_headings(document, b.levels), min(b.levels))}</nav>")
    if isinstance(b, Para):
        return f"<p>{_inline_html(b.text)}</p>"
    if isinstance(b, Math):
        long = len(b.latex) > LONG_MATH and "matrix" not in b.latex  # a matrix is narrow
        cls = "math long" if long else "math"
        ident = f" id='{b.anchor}'" if b.anchor else ""
        return f"<div class='{cls}'{ident}>{_mathml(b.latex, display=True)}</div>"
    if isinstance(b, Table):
        cols = ""
        if b.widths:
            total = sum(b.widths)
            cols = "<colgroup>" + "".join(
                f"<col style='width:{100 * w / total:.1f}%'>" if w else "<col>"
                for w in b.widths) + "</colgroup>"
        caption = f"<caption>{_inline_html(b.caption)}</caption>" if b.caption else ""
        head = "".join(f"<th>{_inline_html(h)}</th>" for h in b.header)
        rows = []
        for k, r in enumerate(b.rows):
            cls = b.classes[k] if k < len(b.classes) and b.classes[k] else ""
            attr = f" class='{cls}'" if cls else ""
            rows.append(f"<tr{attr}>" + "".join(
                f"<td>{_cell_html(c, h)}</td>" for c, h in zip(r, b.header, strict=True))
                + "</tr>")
        layout = "" if b.widths else " class='auto'"
        anchor = b.anchor or caption_anchor(b.caption)
        ident = f" id='{anchor}'" if anchor else ""
        return (f"<table{layout}{ident}>{caption}{cols}<thead><tr>{head}</tr></thead>"
                f"<tbody>{''.join(rows)}</tbody></table>")
    if isinstance(b, Figure):
        figures.append(1)
        svg = (root / b.path).read_text()
        svg = _unique_svg_ids(svg[svg.index("<svg"):], f"f{len(figures)}-")  # no XML prolog
        anchor = b.anchor or caption_anchor(b.caption)
        ident = f" id='{anchor}'" if anchor else ""
        return (f"<figure{ident}>{svg}<figcaption>{_inline_html(b.caption)}</figcaption>"
                "</figure>")
    return f"<pre><code>{html.escape(b.text)}</code></pre>"


def to_html(blocks: list[Block], root: Path, title: str) -> str:
    """One self-contained HTML page: MathML math, inline SVG figures, no network."""
    figures: list[int] = []
    body = [_block_html(b, root, blocks, figures) for b in blocks]
    return ("<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
            "<meta name='viewport' content='width=device-width, initial-scale=1'>"
            f"<title>{html.escape(title)}</title><style>{STYLE}</style>{PRINT_SCRIPT}"
            "</head><body>\n" + "\n".join(body) + "\n</body></html>\n")


__all__ = [
    "Block",
    "Code",
    "Contents",
    "Figure",
    "Heading",
    "Item",
    "Math",
    "Para",
    "Table",
    "anchor_of",
    "caption_anchor",
    "to_html",
    "to_markdown",
]
