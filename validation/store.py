"""The results store: every experiment's rows with their provenance, owned by validation.

Each file ``validation/results/<name>-<size>.json`` holds the rows of one experiment of the
registry (:mod:`swarmstab.validation.registry`) at one of the report's sizes (``quick`` for the
report's ``--quick``, ``report`` for the full Monte Carlo) and its provenance: the experiment,
its size, the task keys (parameters and seeds), their hashes, the code version (a hash of
every source and data file the numbers depend on) and the simulator backend that computed
them (the compiled kernel where numba imports; the backends agree to rounding over short runs
but chaotic runs end at different numbers, :mod:`swarmstab.validation.backends`). A file
whose provenance does not match the current code is stale and is recomputed. Readers (the
report's sections, ``swarmstab errata``) ask for rows here; nothing else writes them.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

from swarmstab.support.outputs import write_atomic
from swarmstab.validation import registry
from swarmstab.validation.provenance import code_version
from swarmstab.validation.runner import Row, Task, run_tasks

ROOT = Path(__file__).resolve().parent.parent
#: The store's file suffix of each report size, and the registry size it runs.
SIZES = {"quick": "report-quick", "report": "report"}


def experiment_tasks(name: str, quick: bool) -> list[Task]:
    """The tasks of experiment ``name`` at the report's sizes (the registry's ``report`` and
    ``report-quick``): the full report carries the full Monte Carlo; ``--quick`` keeps a subset
    of each, sized to build in a few minutes, and its report says which
    (:func:`describe_sizes`)."""
    return registry.get(name).tasks("report-quick" if quick else "report")


def describe_sizes(name: str, rows: list[Row]) -> str:
    """The size of an experiment's result as a phrase, computed from its rows."""
    seeds = sorted({int(r["seeds"]) for r in rows if "seeds" in r})
    per = f", {'/'.join(str(s) for s in seeds)} seeds per cell" if seeds else ""
    return f"{len(rows)} row{'' if len(rows) == 1 else 's'}{per}"


def in_checkout() -> bool:
    """Whether the package runs from a source checkout (``pyproject.toml`` beside the
    folders), where the committed caches live and are rewritten."""
    return (ROOT / "pyproject.toml").is_file() and (ROOT / "validation" / "store.py").is_file()


def committed_dir() -> Path:
    """The results shipped with the code (``validation/results``, package data)."""
    return Path(__file__).resolve().parent / "results"


def writable_dir() -> Path:
    """Where recomputed results are written: the committed directory in a checkout, else the
    user cache directory (an installed package never writes into site-packages)."""
    if in_checkout():
        return committed_dir()
    import platformdirs

    root = os.environ.get("SWARMSTAB_CACHE_DIR") or platformdirs.user_cache_dir(
        "swarmstab", appauthor=False)
    return Path(root) / "results"


def journal_dir(name: str, quick: bool) -> Path:
    """Where an experiment that runs its own sweep journals its tasks (the user cache
    directory, never the checkout): a rebuild interrupted there resumes."""
    import platformdirs

    root = os.environ.get("SWARMSTAB_CACHE_DIR") or platformdirs.user_cache_dir(
        "swarmstab", appauthor=False)
    return Path(root) / "journals" / f"{name}-{'quick' if quick else 'report'}"


def _read(path: Path) -> dict | None:
    """A cache file's content, or ``None`` (with a note) if it is missing or damaged."""
    if not path.is_file():
        return None
    try:
        stored = json.loads(path.read_text(encoding="utf-8"))
        if not isinstance(stored, dict) or not isinstance(stored.get("rows"), list):
            raise ValueError("no rows")
        return stored
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        print(f"results store: {path} is damaged ({type(exc).__name__}); recomputing",
              file=sys.stderr)
        return None


def experiment_version(tasks: list[Task]) -> str:
    """The code version of an experiment: of the modules its task functions import
    (:func:`~swarmstab.validation.provenance.code_version`), so that a change elsewhere leaves
    its rows current."""
    modules = sorted({t.fn.__module__ for t in tasks})
    return "+".join(code_version(m) for m in modules)


def backend() -> str:
    """The simulator backend this process computes with (``$SWARMSTAB_BACKEND``, else the
    compiled kernel where numba imports)."""
    from swarmstab.stability.backends import resolve_backend

    return resolve_backend("auto")


def cached_rows(name: str, quick: bool = False) -> list[Row] | None:
    """The rows of a report experiment if a fresh cache holds them (nothing is computed)."""
    stored = cached(name, quick)
    return None if stored is None else stored["rows"]


def cached(name: str, quick: bool = False) -> dict | None:
    """A report experiment's fresh cache (``rows`` and ``provenance``), or ``None``."""
    tasks = experiment_tasks(name, quick)
    for directory in dict.fromkeys((writable_dir(), committed_dir())):
        stored = _read(directory / f"{name}-{'quick' if quick else 'report'}.json")
        if stored is None:
            continue
        prov = stored.get("provenance") or {}
        if prov.get("code_version") == experiment_version(tasks) and \
                prov.get("backend") == backend() and \
                prov.get("task_hashes") == [t.hash(name) for t in tasks]:
            return stored
    return None


def load_or_compute(name: str, quick: bool, jobs: int = 1,
                    scheduler: str | None = None) -> tuple[list[Row], dict]:
    """Rows of experiment ``name`` from the cache if fresh, else computed and cached.

    Says on stderr whether the rows come from the cache or are recomputed, and why.
    """
    tasks = experiment_tasks(name, quick)
    provenance = {"experiment": name, "size": "quick" if quick else "report",
                  "tasks": [t.key for t in tasks],
                  "task_hashes": [t.hash(name) for t in tasks],
                  "code_version": experiment_version(tasks), "backend": backend()}
    filename = f"{name}-{provenance['size']}.json"
    reason = "no cached results"
    for directory in dict.fromkeys((writable_dir(), committed_dir())):
        stored = _read(directory / filename)
        if stored is None:
            continue
        if stored.get("provenance") == provenance:
            print(f"report: {name}: cached ({directory / filename})", file=sys.stderr)
            return stored["rows"], provenance
        old = stored.get("provenance") or {}
        reason = ("code changed" if old.get("code_version") != provenance["code_version"]
                  else "backend changed" if old.get("backend") != provenance["backend"]
                  else "tasks changed")
    print(f"report: {name}: recomputing {len(tasks)} tasks ({reason})", file=sys.stderr)
    if registry.get(name).runs_own_sweep:
        # an experiment that runs its own sweep: it gets the pool and a journal to resume from
        rows = tasks[0].fn(**tasks[0].kwargs, jobs=jobs, scheduler=scheduler,
                           out=journal_dir(name, quick))
    else:
        rows = run_tasks(name, tasks, None, jobs=jobs, progress=None, scheduler=scheduler)
    target = writable_dir()
    target.mkdir(parents=True, exist_ok=True)
    write_atomic(target / filename, lambda p: p.write_text(json.dumps(
        {"provenance": provenance, "rows": rows}, indent=1, sort_keys=True, allow_nan=False,
        default=str)))
    return rows, provenance
