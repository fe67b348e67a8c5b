"""Where the report's figures go, and when one need not be drawn again.

A build draws every figure into its own directory. When the report it replaces was drawn from
the same rows by the same drawing code (the same :func:`figures_key`, which the report states
in its Build section), each figure that report holds is copied instead: the same inputs and
the same code give the same bytes (the builds are deterministic), and a fresh clone then writes
its report in seconds. ``swarmstab report --check`` always draws.
"""

from __future__ import annotations

import functools
import hashlib
import json
import re
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from swarmstab.support.outputs import write_atomic

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: The sentence of the Build section that carries the key (:func:`stated_key` reads it).
KEY_SENTENCE = "Figures key {key}."
_KEY = re.compile(r"Figures key ([0-9a-f]{16})\.")


def figures_key(results: dict[str, Any], quick: bool) -> str:
    """A hash of everything the figures are drawn from: the rows of every experiment, the
    drawing code (the report's modules and the two plotting modules, as code) and the
    matplotlib version."""
    import matplotlib

    from swarmstab.validation.provenance import ROOT, code_text

    h = hashlib.sha256(json.dumps(results, sort_keys=True, default=repr).encode())
    for path in sorted([*(ROOT / "report").glob("*.py"), ROOT / "stability" / "plotting.py",
                        ROOT / "validation" / "plots.py"]):
        h.update(code_text(path.read_text(encoding="utf-8")).encode())
    h.update(f"{matplotlib.__version__} {quick}".encode())
    return h.hexdigest()[:16]


def stated_key(report_dir: Path) -> str | None:
    """The figures key that the report in ``report_dir`` states, or ``None``."""
    md = report_dir / "derivation.md"
    if not md.is_file():
        return None
    found = _KEY.search(md.read_text(encoding="utf-8", errors="replace"))
    return found.group(1) if found else None


class FigureDir:
    """The build's figure directory ``path``; ``reuse``: the figures of the report being
    replaced when its key is this build's, else ``None``."""

    def __init__(self, path: Path, reuse: Path | None = None) -> None:
        self.path = path
        self.reuse = reuse
        path.mkdir(parents=True, exist_ok=True)

    def __truediv__(self, name: str) -> Path:
        return self.path / name

    def draw(self, path: Path, make: Callable[[], Figure]) -> None:
        """Write the figure ``make()`` returns to ``path`` (its format by the suffix), or copy
        the same file of :attr:`reuse`."""
        from swarmstab.stability.plotting import save_figure

        old = None if self.reuse is None else self.reuse / path.name
        if old is not None and old.is_file():
            write_atomic(path, functools.partial(shutil.copyfile, old))
        else:
            write_atomic(path, lambda tmp: save_figure(make(), tmp))


__all__ = ["KEY_SENTENCE", "FigureDir", "figures_key", "stated_key"]
