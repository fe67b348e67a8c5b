"""Cached experiment results with provenance.

Each file ``report/results/<name>-<size>.json`` holds the rows of one experiment and its
provenance: the experiment, its size, the task keys (parameters and seeds) and the code
version, a hash of every source and data file the numbers depend on. A file whose provenance
does not match the current code is stale and is recomputed.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from stability.outputs import write_atomic
from validation import census, eigen_fit, nuav, radius, reproduce
from validation.runner import Row, Task, run_tasks

ROOT = Path(__file__).resolve().parent.parent
SOURCES = ("derivations", "stability", "validation")
#: Modules that cannot change a number (interface, drawing, benchmarking).
NOT_NUMERIC = {"cli.py", "plotting.py", "progress.py", "bench.py", "baseline.py", "figures.py",
               "reproduce_figures.py", "summary.py"}


def code_version() -> str:
    """SHA-256 over the sources the numbers depend on and the validation data."""
    h = hashlib.sha256()
    for package in SOURCES:
        for path in sorted((ROOT / package).rglob("*")):
            if path.name in NOT_NUMERIC:
                continue
            if path.suffix in (".py", ".csv") and "__pycache__" not in path.parts:
                h.update(str(path.relative_to(ROOT)).encode())
                h.update(path.read_bytes())
    return h.hexdigest()[:16]


def experiment_tasks(name: str, quick: bool) -> list[Task]:
    """The tasks of a report experiment at the report's sizes."""
    if name == "eigen":
        return eigen_fit.tasks(quick=quick)
    if name == "radius":
        return radius.tasks(quick=True)
    if name == "census":
        return census.tasks(quick=True)
    if name == "nuav":
        return nuav.tasks(quick=quick)
    return reproduce.tasks(name, quick=True, seeds=None if not quick else 2)


def load_or_compute(name: str, quick: bool, cache: Path, jobs: int = 1) -> tuple[list[Row],
                                                                                   dict]:
    """Rows of experiment ``name`` from ``cache`` if fresh, else computed and cached."""
    tasks = experiment_tasks(name, quick)
    provenance = {"experiment": name, "size": "quick" if quick else "report",
                  "tasks": [t.key for t in tasks], "code_version": code_version()}
    path = cache / f"{name}-{provenance['size']}.json"
    if path.exists():
        stored = json.loads(path.read_text())
        if stored.get("provenance") == provenance:
            return stored["rows"], provenance
    rows = run_tasks(name, tasks, None, jobs=jobs, progress=False)
    cache.mkdir(parents=True, exist_ok=True)
    write_atomic(path, lambda p: p.write_text(json.dumps(
        {"provenance": provenance, "rows": rows}, indent=1, sort_keys=True, allow_nan=False,
        default=str)))
    return rows, provenance
