"""Per-experiment code versions: a module's version covers exactly the numeric modules it
imports (at the top, inside functions, or named as a string), so that a change recomputes the
experiments it touches and no others."""

from __future__ import annotations

from pathlib import Path

import pytest

from swarmstab.validation import provenance


@pytest.fixture
def tree(tmp_path, monkeypatch):
    files = {
        "derivations/__init__.py": "",
        "derivations/algebra.py": "X = 1\n",
        "derivations/errata.py": "from swarmstab.derivations import algebra\n",
        "stability/__init__.py": "",
        "stability/kernel.py": "K = 2\n",
        "stability/backends.py": "def make():\n    return 'swarmstab.stability.kernel'\n",
        "stability/plotting.py": "import swarmstab.stability.kernel\n",  # NOT_NUMERIC
        "validation/__init__.py": "",
        "validation/data/table1.csv": "z,scheme\n0,1\n",
        "validation/sim.py": "def run():\n    from swarmstab.stability.backends import make\n"
                             "    from swarmstab.stability import plotting\n",
        "validation/alone.py": "import math\n",
    }
    for name, text in files.items():
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    monkeypatch.setattr(provenance, "ROOT", tmp_path)
    provenance.module_sources.cache_clear()
    provenance.code_version.cache_clear()
    provenance._file_code.cache_clear()
    yield tmp_path
    provenance.module_sources.cache_clear()
    provenance.code_version.cache_clear()
    provenance._file_code.cache_clear()


def _names(paths: tuple[Path, ...], root: Path) -> set[str]:
    return {str(p.relative_to(root)) for p in paths}


def test_the_sources_of_a_module_follow_every_kind_of_import(tree):
    got = _names(provenance.module_sources("swarmstab.validation.sim"), tree)
    assert got == {"validation/__init__.py", "validation/sim.py", "stability/__init__.py",
                   "stability/backends.py", "stability/kernel.py", "stability/plotting.py"}
    assert _names(provenance.module_sources("swarmstab.derivations.errata"), tree) == {
        "derivations/__init__.py", "derivations/errata.py", "derivations/algebra.py"}


def _edit(tree: Path, name: str) -> dict[str, str]:
    before = {m: provenance.code_version(m) for m in
              ("swarmstab.validation.sim", "swarmstab.derivations.errata",
               "swarmstab.validation.alone", None)}
    with (tree / name).open("a") as fh:
        fh.write("CHANGED = 1\n")
    provenance.code_version.cache_clear()
    provenance._file_code.cache_clear()
    return {str(m): before[m] != provenance.code_version(m) for m in before}


def test_a_change_moves_the_versions_of_the_modules_that_import_it_only(tree):
    assert _edit(tree, "stability/kernel.py") == {
        "swarmstab.validation.sim": True, "swarmstab.derivations.errata": False,
        "swarmstab.validation.alone": False, "None": True}


def test_a_change_to_the_derivations_leaves_the_simulations_current(tree):
    assert _edit(tree, "derivations/algebra.py") == {
        "swarmstab.validation.sim": False, "swarmstab.derivations.errata": True,
        "swarmstab.validation.alone": False, "None": True}


def test_a_module_that_cannot_change_a_number_moves_no_version(tree):
    assert not any(_edit(tree, "stability/plotting.py").values())


def test_the_paper_data_belong_to_every_version(tree):
    assert all(_edit(tree, "validation/data/table1.csv").values())


def test_the_real_experiments_import_what_they_simulate_with():
    sources = {p.name for p in provenance.module_sources("swarmstab.validation.reproduce")}
    assert {"kernel.py", "backend_numba.py", "backend_numpy.py", "rules.py"} <= sources
    assert "errata.py" not in sources


def test_a_module_counts_by_its_code_not_its_documentation():
    """Docstrings, comments and blank lines move no version; a changed statement does."""
    from swarmstab.validation.provenance import code_text

    base = 'def f(x):\n    return x + 1\n\n\nY = 2  # two\n'
    documented = ('"""A module."""\n\n\ndef f(x):\n    """Add one.\n\n    More text.\n    """\n'
                  '    # the increment\n    return x + 1\n\n\n#: the value\nY = 2\n'
                  '"""Y\'s doc."""\n')
    assert code_text(documented) == code_text(base)
    assert code_text(base + '__all__ = [\n    "f",\n]\n__all__ += ["Y"]\n') == code_text(base)
    assert code_text(base.replace("x + 1", "x + 2")) != code_text(base)
    # a '#' inside a string is code, not a comment
    assert code_text('s = "#a"\n') != code_text('s = "#b"\n')


def test_every_numeric_module_reads_as_code():
    from swarmstab.validation.provenance import PACKAGES, ROOT, code_text

    for package in PACKAGES:
        for path in (ROOT / package).rglob("*.py"):
            text = code_text(path.read_text(encoding="utf-8"))
            compile(text, str(path), "exec")  # what is left is still a valid module
