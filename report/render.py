"""A tiny document model rendered twice: GitHub Markdown (``$$`` math) and self-contained
HTML (MathML via latex2mathml, SVG figures inlined)."""

from __future__ import annotations

import html
import re
from dataclasses import dataclass
from pathlib import Path

import latex2mathml.converter


@dataclass(frozen=True)
class Heading:
    level: int
    text: str


@dataclass(frozen=True)
class Para:
    text: str  # may hold inline math $...$


@dataclass(frozen=True)
class Math:
    latex: str


@dataclass(frozen=True)
class Table:
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]


@dataclass(frozen=True)
class Figure:
    path: str  # relative to the report directory
    caption: str


@dataclass(frozen=True)
class Code:
    text: str


Block = Heading | Para | Math | Table | Figure | Code
_INLINE = re.compile(r"\$([^$]+)\$")


def _mathml(latex: str, display: bool) -> str:
    try:
        out = latex2mathml.converter.convert(latex, display="block" if display else "inline")
    except Exception:
        return f"<code>{html.escape(latex)}</code>"
    return out


def _inline_html(text: str) -> str:
    parts, last = [], 0
    for m in _INLINE.finditer(text):
        parts.append(html.escape(text[last:m.start()]))
        parts.append(_mathml(m.group(1), display=False))
        last = m.end()
    parts.append(html.escape(text[last:]))
    return "".join(parts)


def _md_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def to_markdown(blocks: list[Block]) -> str:
    """GitHub-flavoured Markdown with ``$$`` display math."""
    out: list[str] = []
    for b in blocks:
        if isinstance(b, Heading):
            out.append("#" * b.level + " " + b.text)
        elif isinstance(b, Para):
            out.append(b.text)
        elif isinstance(b, Math):
            out.append("$$\n" + b.latex + "\n$$")
        elif isinstance(b, Table):
            out.append("| " + " | ".join(_md_cell(h) for h in b.header) + " |\n|"
                       + "---|" * len(b.header) + "\n"
                       + "\n".join("| " + " | ".join(_md_cell(c) for c in r) + " |"
                                   for r in b.rows))
        elif isinstance(b, Figure):
            out.append(f"![{b.caption}]({b.path})\n\n*{b.caption}*")
        elif isinstance(b, Code):
            out.append("```\n" + b.text + "\n```")
    return "\n\n".join(out) + "\n"


def to_html(blocks: list[Block], root: Path, title: str) -> str:
    """One self-contained HTML page: MathML math, inline SVG figures, no network."""
    body: list[str] = []
    for b in blocks:
        if isinstance(b, Heading):
            body.append(f"<h{b.level}>{html.escape(b.text)}</h{b.level}>")
        elif isinstance(b, Para):
            body.append(f"<p>{_inline_html(b.text)}</p>")
        elif isinstance(b, Math):
            body.append(f"<div class='math'>{_mathml(b.latex, display=True)}</div>")
        elif isinstance(b, Table):
            head = "".join(f"<th>{_inline_html(h)}</th>" for h in b.header)
            rows = "".join("<tr>" + "".join(f"<td>{_inline_html(c)}</td>" for c in r)
                           + "</tr>" for r in b.rows)
            body.append(f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>")
        elif isinstance(b, Figure):
            svg = (root / b.path).read_text()
            svg = svg[svg.index("<svg"):]  # drop the XML prolog and doctype
            body.append(f"<figure>{svg}<figcaption>{html.escape(b.caption)}</figcaption>"
                        "</figure>")
        elif isinstance(b, Code):
            body.append(f"<pre><code>{html.escape(b.text)}</code></pre>")
    style = ("body{font-family:sans-serif;max-width:70em;margin:auto;padding:1em}"
             "table{border-collapse:collapse;font-size:90%}td,th{border:1px solid #bbb;"
             "padding:2px 6px;vertical-align:top}figure svg{max-width:100%;height:auto}"
             ".math{overflow-x:auto}")
    return ("<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
            f"<title>{html.escape(title)}</title><style>{style}</style></head><body>\n"
            + "\n".join(body) + "\n</body></html>\n")
