"""The README carries the same metric definitions and input ranges as the code."""

from __future__ import annotations

from pathlib import Path

import pytest

from swarmstab.support.checks import RANGES
from swarmstab.support.describe import METRICS

README = Path(__file__).resolve().parent.parent / "README.md"
pytestmark = pytest.mark.skipif(not README.is_file(), reason="README.md is not beside tests/ "
                                "(the suite runs outside the checkout)")


def test_metric_definitions_match():
    text = README.read_text()
    for key, unit, definition in METRICS:
        row = f"| `{key}` | {unit} | {definition.replace('|', chr(92) + '|')} |"
        assert row in text, key


def test_ranges_match():
    text = README.read_text()
    for kind, r in RANGES.items():
        if kind == "seed":
            continue
        assert f"| {r.describe()} |" in text, kind


def test_no_placeholders():
    assert "TIME_" not in README.read_text() and "_TIME |" not in README.read_text()


def test_readings_factors_match():
    from swarmstab.validation.readings_factors import FACTORS

    text = README.read_text()
    for f in FACTORS:
        levels = " / ".join(f"{v:g}" if isinstance(v, float) else str(v) for v in f.levels)
        unit = f" {f.unit}" if f.unit else ""
        assert f"| `{f.name}` ({f.kind}) | {levels}{unit}: {f.text} |" in text, f.name
