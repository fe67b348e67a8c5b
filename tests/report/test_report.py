"""The derivation report: builds in a temporary directory, covers every errata label,
renders MathML, and ``--check`` notices a changed file."""

from __future__ import annotations

import html.parser
import re
import shutil
from pathlib import Path

import pytest

from swarmstab.derivations.errata import derive_errata
from swarmstab.derivations.errors import InputError
from swarmstab.report import build as report_build


def test_report_builds_with_every_part(built):
    out, files = built
    names = {p.name for p in files}
    assert {"derivation.md", "derivation.html"} <= names
    assert any(p.suffix == ".svg" for p in files)
    md = (out / "derivation.md").read_text()
    for heading in ("The model", "Relative equations", "printed equations", "Equilibrium",
                    "n UAVs", "Validation", "Reproduction", "Readings"):
        assert heading in md
    assert "$$" in md


def test_every_errata_item_has_its_block_with_its_verdict(built):
    out, _ = built
    md = (out / "derivation.md").read_text()
    page = (out / "derivation.html").read_text()
    for e in derive_errata():
        label = f"({e.equation})" if e.equation[0].isdigit() else e.equation
        assert f"#### {label}: {e.verdict}\n" in md, label
        assert f"Verdict: **{e.verdict}**, by {e.basis}." in md, label
    # English in the errata is prose beside the math, or \text{} inside it: no run of five
    # letters is left in a formula once its commands and \text{} parts are taken out
    errata = md[md.index("## 3. "):md.index("## 4. ")]
    for formula in re.findall(r"\$\$?([^$]+)\$\$?", errata):
        bare = re.sub(r"\\(text|mathrm|operatorname|rm|begin|end)\s*\{[^}]*\}|\\[A-Za-z]+",
                      " ", formula)
        assert not re.search(r"[A-Za-z]{5,}", bare), formula[:80]
    assert "<details>" not in page[page.index("id='eq-32'"):page.index("id='eq-33'")]


class _Collector(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.tags: list[str] = []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)


def test_html_parses_and_has_mathml_and_figures(built):
    out, _ = built
    page = (out / "derivation.html").read_text()
    parser = _Collector()
    parser.feed(page)
    assert parser.tags.count("math") > 50 and "svg" in parser.tags and "table" in parser.tags
    assert not re.search(r"""(src|href)=["']https?://""", page)  # nothing to fetch


def test_build_is_deterministic(built, tmp_path):
    _, files = built
    again = report_build.build(tmp_path, quick=True)
    for a, b in zip(sorted(files), sorted(again), strict=True):
        assert a.read_bytes() == b.read_bytes(), a.name


def test_check_detects_a_changed_file(built, tmp_path):
    out, _ = built
    committed = tmp_path / "committed"
    shutil.copytree(out, committed)
    assert report_build.check(quick=True, committed_dir=committed) == []
    (committed / "derivation.md").write_text("edited\n")
    assert report_build.check(quick=True, committed_dir=committed) == ["derivation.md"]


def test_check_flags_stray_figures_and_wrong_kind(built, tmp_path):
    out, _ = built
    committed = tmp_path / "committed"
    shutil.copytree(out, committed)
    (committed / "figures" / "stray.svg").write_text("<svg/>")
    assert report_build.check(quick=True, committed_dir=committed) == [
        "figures/stray.svg (not part of the build)"]
    with pytest.raises(InputError, match="holds a quick build"):
        report_build.check(quick=False, committed_dir=committed)


def test_damaged_results_cache_is_recomputed(tmp_path, monkeypatch, capsys):
    from swarmstab.validation import store as cache

    good = cache.committed_dir() / "nuav-quick.json"
    (tmp_path / "nuav-quick.json").write_text(good.read_text()[:50])
    monkeypatch.setattr(cache, "writable_dir", lambda: tmp_path)
    rows, _ = cache.load_or_compute("nuav", quick=True)
    assert "damaged" in capsys.readouterr().err
    assert rows  # read from the committed cache after the damaged one


def test_the_report_computes_nothing_while_it_writes(tmp_path):
    """From stored rows the build simulates nothing, derives nothing and computes no locus:
    no call reaches the simulator's driver, SymPy's simplification or the eigenvalue locus
    (all of them run in the experiments, whose rows the store holds)."""
    import cProfile
    import pstats

    profiler = cProfile.Profile()
    profiler.runcall(report_build.build, tmp_path, quick=True)
    called = {(Path(file).as_posix(), name)
              for file, _, name in pstats.Stats(profiler).stats}  # type: ignore[attr-defined]
    forbidden = [(f, n) for f, n in called
                 if (f.endswith("stability/simulate.py") and n == "simulate")
                 or (f.endswith("stability/linear.py") and n == "eigen_locus")
                 or (f.endswith("sympy/simplify/simplify.py") and n == "simplify")
                 or (f.endswith("validation/runner.py") and n == "run_tasks")]
    assert forbidden == []


def test_a_rebuild_from_the_same_rows_copies_the_figures_and_check_draws(built, tmp_path,
                                                                         monkeypatch):
    """Building over a report with the same figures key draws nothing (the figures are the
    same bytes); ``--check`` draws every figure itself."""
    from swarmstab.report import figure_dir
    from swarmstab.stability import plotting

    out, files = built
    again = tmp_path / "again"
    shutil.copytree(out, again)
    drawn: list[str] = []
    real = plotting.save_figure
    monkeypatch.setattr(plotting, "save_figure",
                        lambda fig, path, **kw: (drawn.append(str(path)), real(fig, path, **kw)))
    rebuilt = report_build.build(again, quick=True)
    assert drawn == []
    for a, b in zip(sorted(files), sorted(rebuilt), strict=True):
        assert a.read_bytes() == b.read_bytes(), a.name
    assert figure_dir.stated_key(again) == figure_dir.stated_key(out) is not None
    assert report_build.check(quick=True, committed_dir=again) == []
    assert len(drawn) == sum(1 for p in files if p.suffix == ".svg")
