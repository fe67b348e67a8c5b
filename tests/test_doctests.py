"""Every ``>>>`` example of the package runs, under the module's installed name (the folders
``derivations/``, ``stability/``, ... install as ``swarmstab.*``, so pytest's
``--doctest-modules`` on the folders would import them under other names)."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import swarmstab


def _modules() -> list[str]:
    names = ["swarmstab"]
    for package in ("swarmstab", "swarmstab.derivations", "swarmstab.stability",
                    "swarmstab.validation", "swarmstab.report"):
        pkg = importlib.import_module(package)
        names += [m.name for m in pkgutil.walk_packages(pkg.__path__, package + ".")]
    return sorted(set(names))


def _with_examples() -> list[str]:
    out = []
    for name in _modules():
        module = importlib.import_module(name)
        if any(t.examples for t in doctest.DocTestFinder().find(module, name)):
            out.append(name)
    return out


@pytest.mark.parametrize("name", _with_examples())
def test_the_examples_of_a_module_run(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE,
                             verbose=False)
    assert result.attempted > 0
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples of {name} failed"


def test_the_api_has_runnable_examples():
    assert {"swarmstab", "swarmstab.api", "swarmstab.safety"} <= set(_with_examples())
    assert swarmstab.__all__
