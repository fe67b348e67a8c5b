"""The report's Findings: verdicts that respect their intervals, one line per errata item with
its verdict, and links that resolve within the page."""

from __future__ import annotations

import re

import pytest

from swarmstab.derivations.errata import derive_errata
from swarmstab.report.findings import ERRATA_FINDING, VERDICT
from swarmstab.validation.census import majority


@pytest.mark.parametrize(("low", "high", "verdict"), [
    (0.3, 0.7, None),  # GCA at rho = 150 m: 0.5 [0.3, 0.7]
    (0.26, 0.66, None),  # a Table 2 "No" on an interval across 0.5
    (0.34, 0.74, None),  # a Table 2 "Yes" on an interval across 0.5
    (0.7, 0.97, True),
    (0.03, 0.3, False),
])
def test_a_verdict_whose_interval_straddles_its_threshold_is_inconclusive(low, high, verdict):
    assert majority(low, high) is verdict
    assert VERDICT[verdict] == {True: "holds", False: "fails", None: "inconclusive"}[verdict]


def test_the_findings_give_every_errata_item_its_verdict(built):
    out, _ = built
    md = (out / "derivation.md").read_text()
    findings = md[md.index("## Findings"):md.index("- [Findings](#findings)")]
    for e in derive_errata():
        label = f"({e.equation})" if e.equation[0].isdigit() else e.equation
        verdict = re.escape(ERRATA_FINDING[e.verdict])
        assert re.search(rf"\| {re.escape(label)} \| [^|]* \| {verdict} \| \[", findings), label
    assert md.index("## Findings") < md.index("## 1. The model")
    assert md.index("Result sizes:") > md.index("## 12. Readings")  # the bookkeeping at the end


def test_every_link_within_the_page_resolves(built):
    out, _ = built
    page = (out / "derivation.html").read_text()
    ids = set(re.findall(r"id='([^']+)'", page)) | set(re.findall(r'id="([^"]+)"', page))
    targets = set(re.findall(r"href='#([^']+)'", page))
    assert targets and targets <= ids, sorted(targets - ids)
