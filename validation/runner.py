"""Run the tasks of an experiment: in parallel, with progress, resumable.

Each task has a unique ``key``; finished rows are appended to ``DIR/<experiment>.jsonl`` as
soon as they are done, so an interrupted run resumes from the rows already written. At the
end the rows are also written as ``<experiment>.csv`` and ``<experiment>.json`` (atomically).
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from swarmstab.stability.outputs import write_atomic
from swarmstab.stability.progress import ProgressBar

Row = dict[str, Any]


@dataclass(frozen=True)
class Task:
    """One unit of work: ``fn(**kwargs)`` returns a list of rows, each carrying ``key``."""

    key: str
    fn: Callable[..., list[Row]]
    kwargs: dict[str, Any]


def _run(task: Task) -> list[Row]:
    rows = task.fn(**task.kwargs)
    for r in rows:
        r.setdefault("key", task.key)
    return rows


def _load_done(path: Path) -> dict[str, list[Row]]:
    done: dict[str, list[Row]] = {}
    if not path.exists():
        return done
    for line in path.read_text().splitlines():
        line = line.strip()
        if not line:
            continue
        try:
            row = json.loads(line)
        except json.JSONDecodeError:
            continue  # a line cut by an interruption: its task is run again
        done.setdefault(row["key"], []).append(row)
    return done


def run_tasks(name: str, tasks: Sequence[Task], out: Path | None, jobs: int = 1,
              progress: bool | None = None) -> list[Row]:
    """Run ``tasks`` (skipping keys already in ``out``), return all rows in task order."""
    journal = out / f"{name}.jsonl" if out is not None else None
    done = _load_done(journal) if journal is not None else {}
    todo = [t for t in tasks if t.key not in done]
    bar = ProgressBar(f"validate {name}", enabled=progress)
    bar(len(tasks) - len(todo), len(tasks))

    def record(rows: list[Row]) -> None:
        done[rows[0]["key"] if rows else ""] = rows
        if journal is not None:
            with journal.open("a") as fh:
                for r in rows:
                    fh.write(json.dumps(r, allow_nan=False, default=_plain) + "\n")
        bar(len([t for t in tasks if t.key in done]), len(tasks))

    if jobs > 1 and len(todo) > 1:
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            futures = {pool.submit(_run, t): t for t in todo}
            for fut in as_completed(futures):
                rows = fut.result()
                for r in rows:
                    r["key"] = futures[fut].key
                record(rows or [{"key": futures[fut].key}])
    else:
        for t in todo:
            rows = _run(t)
            record(rows or [{"key": t.key}])
    rows = [r for t in tasks for r in done.get(t.key, []) if len(r) > 1]
    if out is not None:
        write_atomic(out / f"{name}.json", lambda p: p.write_text(
            json.dumps(rows, indent=1, allow_nan=False, default=_plain)))
        write_atomic(out / f"{name}.csv", lambda p: p.write_text(to_csv(rows)))
    return rows


def _plain(value: object) -> object:
    if isinstance(value, float) and value != value:
        return None
    if hasattr(value, "tolist"):
        return value.tolist()
    return str(value)


def to_csv(rows: list[Row]) -> str:
    """Rows as CSV text (lists are JSON-encoded in their cell)."""
    if not rows:
        return ""
    fields: list[str] = []
    for r in rows:
        fields.extend(k for k in r if k not in fields)
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=fields, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: json.dumps(v) if isinstance(v, (list, dict)) else v for k, v in r.items()})
    return buf.getvalue()
