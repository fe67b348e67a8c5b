"""The report's first section, "Findings": one line per equation and claim of the paper that the
report checks, with its verdict (holds, fails, inconclusive, or a reading where the paper is
ambiguous), the number behind it and a link to the section that shows it. Every line is made
from the same objects and rows as the sections it links to; a row's three-valued verdict
(``True``, ``False``, ``None`` where a 95 % interval straddles its threshold) is the
experiment's own (:func:`swarmstab.validation.census.majority`)."""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence

from swarmstab.derivations.errata import ErratumResult
from swarmstab.derivations.plaintext import latex_to_text
from swarmstab.report.render import Block, Heading, Para, Table, anchor_of

PAPER = ("\"Collision avoidance between UAV clusters using swarm intelligence techniques\" "
         "(the project's seed text, which names no journal or year)")
#: An errata verdict as a finding.
ERRATA_FINDING = {"agrees": "holds", "typo": "fails (typo)", "error": "fails",
                  "ambiguous": "ambiguous (reading chosen)"}
#: A three-valued verdict of a result row (``True``, ``False``, ``None``) as a finding.
VERDICT = {True: "holds", False: "fails", None: "inconclusive"}


def _g(x: float | None, digits: int = 3) -> str:
    return "-" if x is None else f"{float(x):.{digits}g}"


def erratum_anchor(label: str) -> str:
    """The HTML id of an errata item: ``eq-32``, ``eq-section-4-3``."""
    return "eq-" + re.sub(r"[^a-z0-9]+", "-", label.lower()).strip("-")


def _link(text: str, blocks: Sequence[Block], prefix: str) -> str:
    for b in blocks:
        if isinstance(b, Heading) and b.text.startswith(prefix):
            return f"[{text}](#{anchor_of(b)})"
    return text


Row = tuple[str, ...]


def _claim_rows(claims: list[dict], link: Callable[[str, str], str]) -> list[Row]:
    rows: list[Row] = []
    for c in claims:
        interval = c.get("interval")
        value = c["measured"]
        if interval:
            measured = f"{_g(value)} [{_g(interval[0])}, {_g(interval[1])}]"
        else:
            measured = ("none" if value is None else ", ".join(_g(v) for v in value)
                        if isinstance(value, list) else _g(value))
        rows.append((c["source"], f"{measured} ({c['criterion']})", VERDICT[c["holds"]],
                     link("7.5", "7.5 ")))
    return rows


def three_way(flags: Sequence[bool | None]) -> tuple[int, int, int]:
    """How many of the three-valued verdicts ``flags`` agree (True), differ (False) and are
    inconclusive (None)."""
    a, b, c = (sum(1 for f in flags if f is v) for v in (True, False, None))
    return a, b, c


def encounter_counts(rows: Sequence[dict]) -> tuple[int, int, int]:
    """Of the encounter rows: how many agree (the paper's outcome, no collision within a
    group), how many have the paper's outcome, and how many have a collision within a group."""
    return (sum(1 for r in rows if r["agree"]), sum(1 for r in rows if r["agree_outcome"]),
            sum(1 for r in rows if r["collisions_within"]))


def _tally(flags: Sequence[bool | None]) -> tuple[str, str]:
    """``agrees in a, differs in b, inconclusive in c`` and the overall verdict: holds when
    all agree, fails when one differs, else inconclusive."""
    a, b, c = three_way(flags)
    verdict = "holds" if a == len(flags) else "fails" if b else "inconclusive"
    return f"agrees in {a}, differs in {b}, inconclusive (interval across 0.5) in {c}", verdict


def _table_rows(res: dict, link: Callable[[str, str], str]) -> list[Row]:
    t1, t2, enc = res["table1"], res["table2"], res["encounters"]
    rows: list[Row] = []
    text, verdict = _tally([r["agree"] for r in t1])
    rows.append((f"Table 1: the outcome class of {len(t1)} cells (Z_D, scheme), the paper's "
                 "class in most runs", text, verdict, link("7.1", "7.1 ")))
    for suffix, what in (("_within", "the paper's within-group D_min"),
                         ("", "the between-group D_min")):
        text, verdict = _tally([r[f"agree{suffix}"] for r in t2])
        rows.append((f"Table 2: success of {len(t2)} cells (method, sigma), by {what}", text,
                     verdict, link("7.2", "7.2 ")))
    agree, outcome, colliding = encounter_counts(enc)
    rows.append((f"Trajectory figures ({len(enc)}): the outcome their prose states, with no "
                 "collision within a group (the paper: a non-zero D_min ensures none)",
                 f"the outcome agrees in {outcome}; UAVs of one group collide in {colliding}; "
                 f"both hold in {agree} of {len(enc)}",
                 "holds" if agree == len(enc) else "fails", link("8", "8. ")))
    return rows


def findings_section(res: dict, errata: Sequence[ErratumResult], claims: list[dict],
                     blocks: Sequence[Block]) -> list[Block]:
    """The Findings section from the errata items, the claims' rows (``claims_summary``) and
    the result rows; ``blocks``: the report's other sections, for the links."""
    def link(text: str, prefix: str) -> str:
        return _link(text, blocks, prefix)

    def finding(e: ErratumResult) -> str:  # the consequence, or the evidence where none
        text = latex_to_text(e.evidence if e.consequence.startswith("none") else e.consequence)
        return text if len(text) < 160 else text[:157] + "..."

    rows: list[Row] = [(f"({e.equation})" if e.equation[0].isdigit() else e.equation, finding(e),
             ERRATA_FINDING[e.verdict], f"[3: item](#{erratum_anchor(e.equation)})")
                       for e in errata]
    rows += _claim_rows(claims, link)
    rows += _table_rows(res, link)
    counts = {v: sum(1 for r in rows if r[2].startswith(v))
              for v in ("holds", "fails", "inconclusive", "ambiguous")}
    return [
        Heading(2, "Findings"),
        Para(f"The paper: {PAPER}. One line per printed equation and quantitative claim that "
             "this report checks: its verdict, the number behind it and the section with the "
             "evidence. Of the " + str(len(rows)) + " lines, " + ", ".join(
                 f"{c} {word}" for word, c in zip(
                     ("hold", "fail", "are inconclusive", "are ambiguous (a reading chosen)"),
                     counts.values(), strict=True)) + ". A verdict judged on a fraction is "
             "inconclusive when the fraction's 95 % interval contains its threshold: its seeds "
             "cannot tell success from failure."),
        Table(("item", "what we find", "verdict", "section"), tuple(rows),
              caption="Table R0.1. The paper's equations and claims, checked.",
              widths=(18, 58, 12, 12),
              classes=tuple("good" if r[2] == "holds" else "bad" if r[2].startswith("fails")
                            else "" for r in rows)),
    ]


__all__ = ["ERRATA_FINDING", "PAPER", "VERDICT", "encounter_counts", "erratum_anchor",
           "findings_section", "three_way"]
