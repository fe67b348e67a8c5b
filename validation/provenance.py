"""What a result row depends on: the code version and a task's full parameters, as hashes.

:func:`code_version` hashes every source and data file the numbers depend on (the numeric
modules of ``derivations``, ``stability`` and ``validation`` and the paper's tables);
:func:`task_hash` hashes one task's experiment, function and keyword arguments together with
that version. The journal of the runner and the report's result cache both key on them, so a
row computed under other parameters or other code is never taken for a current one.
"""

from __future__ import annotations

import functools
import hashlib
import json
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
SOURCES = ("derivations", "stability", "validation")
#: Modules that cannot change a number (interface, drawing, benchmarking, caching, text).
NOT_NUMERIC = {"cli.py", "plotting.py", "progress.py", "bench.py", "bench_cases.py",
               "baseline.py", "figures.py", "reproduce_figures.py", "summary.py", "store.py",
               "describe.py", "outputs.py", "plaintext.py", "__init__.py", "runner.py",
               "provenance.py", "cluster.py", "journal.py", "readings_text.py",
               "plots.py", "registry.py"}


@functools.lru_cache(maxsize=1)
def code_version() -> str:
    """SHA-256 (16 hex digits) over the sources the numbers depend on and the paper's data."""
    h = hashlib.sha256()
    for package in SOURCES:
        for path in sorted((ROOT / package).rglob("*")):
            if path.name in NOT_NUMERIC or "__pycache__" in path.parts:
                continue
            if path.suffix in (".py", ".csv"):
                h.update(str(path.relative_to(ROOT)).encode())
                h.update(path.read_bytes())
    return h.hexdigest()[:16]


def canonical(value: Any) -> Any:
    """``value`` as plain JSON data with a deterministic form (tuples as lists, floats as
    their ``repr``, dict keys sorted by ``json.dumps``)."""
    if isinstance(value, dict):
        return {str(k): canonical(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [canonical(v) for v in value]
    if isinstance(value, float):
        return repr(value)
    if value is None or isinstance(value, (bool, int, str)):
        return value
    return repr(value)


def task_hash(experiment: str, fn_name: str, kwargs: dict[str, Any]) -> str:
    """Hash of everything that determines a task's rows: the experiment, the function, every
    keyword argument and the code version."""
    text = json.dumps({"experiment": experiment, "fn": fn_name, "kwargs": canonical(kwargs),
                       "code": code_version()}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:24]


__all__ = ["NOT_NUMERIC", "ROOT", "canonical", "code_version", "task_hash"]
