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

from swarmstab.stability.outputs import write_atomic
from swarmstab.validation import census, eigen_fit, nuav, radius, reproduce
from swarmstab.validation.runner import Row, Task, run_tasks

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
    """The tasks of a report experiment at the report's sizes.

    The full report uses the quick validation/reproduction sizes (the full Monte Carlo stays
    with ``swarmstab validate`` / ``swarmstab reproduce``) and the full eigenvalue and n-UAV
    experiments; ``--quick`` keeps a subset of each, sized to build in under a minute here.
    """
    if name == "eigen":
        tasks = eigen_fit.tasks(quick=quick)
        return [t for t in tasks if t.kwargs["epsilon"] != 3e-2] if quick else tasks
    if name == "radius":
        tasks = radius.tasks(quick=True)
        return [t for t in tasks if t.kwargs["dims"] == 2 and t.kwargs["n_uavs"] <= 3] \
            if quick else tasks
    if name == "census":
        return [Task(t.key + ",report-quick", t.fn, {**t.kwargs, "seeds": 6, "horizon": 300.0})
                for t in census.tasks(quick=True) if t.kwargs["n_uavs"] == 3] if quick \
            else census.tasks(quick=True)
    if name == "nuav":
        return nuav.tasks(quick=quick)
    tasks = reproduce.tasks(name, quick=True, seeds=2 if quick else None)
    if not quick:
        return tasks
    keep = {"table1": lambda k: k.get("z_offset") == 25.0,
            "table2": lambda k: k.get("sigma") == 0.0,
            "sensor-range": lambda k: k.get("rho") == 600.0}.get(name, lambda k: True)
    return [t for t in tasks if keep(t.kwargs)]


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
