"""The journal of a sweep: one JSON line per finished task, so that a run can resume.

Each record holds a whole task: ``{"journal": 2, "experiment", "task", "hash", "backend",
"rows", "sha256"}``, written in one ``write`` and flushed, so a task is either in the journal
with all its rows or not at all. ``hash`` is the task's journal key: its
:func:`swarmstab.validation.provenance.task_hash` (the experiment, the function, every argument
and the code version) with the simulator backend that computed the rows (the backends agree to
rounding, and chaotic runs end apart: a row of one backend is never taken for the other's). A
record written under other parameters, another code version or another backend never matches
a current task, and is left alone (counted, and reported as ignored).

``sha256`` is the checksum of the record's rows (:func:`rows_checksum`). A record is taken only
if its rows are whole: the checksum matches, the rows are a non-empty list of non-empty
objects, each carries its task's key (the runner adds it), no value is NaN or infinite (the
runner writes them as ``null``), and every row of an experiment has the keys its other
records' rows have. Anything else (a verdict flipped by hand, ``rows = []``, ``[{}]``, a
missing key, a NaN) is damage: skipped, counted, reported, and its task recomputed.

Reading is forgiving and says so: a line that is not UTF-8, not JSON (or nested past what a
parser should follow), not an object, or not a record of this experiment (``{"x": 1}``,
``[1, 2]``, ``null``, a line torn by an interruption) is skipped and counted. Before
appending, a torn last line is closed with a newline, so the next record never glues onto the
fragment. A directory in the journal's place is bad input.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from swarmstab.derivations.errors import InputError

Row = dict[str, Any]
FORMAT = 2


def rows_checksum(rows: list[Row]) -> str:
    """SHA-256 of ``rows`` as canonical JSON (sorted keys, no NaN)."""
    text = json.dumps(rows, sort_keys=True, allow_nan=False, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def journal_key(task_hash: str, backend: str) -> str:
    """The key of a task's record: its hash and the backend that computes its rows."""
    return f"{task_hash}:{backend}"


def _no_constant(name: str) -> float:
    raise ValueError(f"non-finite value {name} in a journal record")


def _whole(record: dict[str, Any]) -> bool:
    """Whether a record's rows are whole (see the module's notes; keys are checked across
    records by :meth:`Journal.read`)."""
    rows = record.get("rows")
    if not (isinstance(rows, list) and rows and isinstance(record.get("task"), str)):
        return False
    if not all(isinstance(r, dict) and r and r.get("key") == record["task"] for r in rows):
        return False
    try:
        return record.get("sha256") == rows_checksum(rows)
    except (TypeError, ValueError):
        return False


def _misshapen(done: dict[str, list[Row]]) -> list[str]:
    """Records with a row that lacks a key which every row of at least two other records has
    (the experiment's shape, as its other records show it; a key only some rows carry, as an
    orbit that only found orbits have, is no evidence)."""
    common = {k: frozenset.intersection(*(frozenset(r) for r in rows))
              for k, rows in done.items()}
    if len(common) < 3:
        return []
    have: dict[str, int] = {}
    for keys in common.values():
        for name in keys:
            have[name] = have.get(name, 0) + 1
    return [k for k, keys in common.items()
            if any(name not in keys and n == len(common) - 1 for name, n in have.items())]


@dataclass
class JournalState:
    """What a journal held when it was read."""

    done: dict[str, list[Row]] = field(default_factory=dict)  # key -> rows
    damaged: int = 0
    foreign: int = 0  # records of other parameters, code versions, backends or experiments

    def describe(self, path: Path) -> str | None:
        """A note for the user, or ``None`` when there is nothing to say."""
        parts = []
        if self.damaged:
            parts.append(f"{self.damaged} damaged line(s) skipped (their tasks run again)")
        if self.foreign:
            parts.append(f"{self.foreign} record(s) from other parameters, code or backend "
                         "ignored")
        return f"journal {path}: " + "; ".join(parts) if parts else None


class Journal:
    """The journal file ``path`` of experiment ``experiment``."""

    def __init__(self, path: Path, experiment: str) -> None:
        self.path = path
        self.experiment = experiment
        if path.exists() and not path.is_file():
            raise InputError(f"journal {str(path)!r} is not a regular file")

    def read(self, wanted: set[str]) -> JournalState:
        """Records whose hash is in ``wanted``; the rest counted as damaged or foreign."""
        state = JournalState()
        if not self.path.exists():
            return state
        try:
            raw = self.path.read_bytes()
        except OSError as exc:
            raise InputError(f"journal {str(self.path)!r} cannot be read: {exc.strerror}") \
                from None
        for line in raw.split(b"\n"):
            if not line.strip():
                continue
            try:
                record = json.loads(line.decode("utf-8"), parse_constant=_no_constant)
            except (UnicodeDecodeError, ValueError, RecursionError):
                state.damaged += 1
                continue
            if not (isinstance(record, dict) and isinstance(record.get("hash"), str)):
                state.damaged += 1
                continue
            if record.get("experiment") != self.experiment or record["hash"] not in wanted \
                    or record.get("journal") != FORMAT:
                state.foreign += 1
                continue
            if not _whole(record):
                state.damaged += 1
                continue
            state.done[record["hash"]] = record["rows"]
        for key in _misshapen(state.done):
            del state.done[key]
            state.damaged += 1
        return state

    def append(self, task: str, key: str, rows: list[Row]) -> None:
        """Write one task's record under its journal ``key`` (closing a torn last line
        first)."""
        text = json.dumps({"journal": FORMAT, "experiment": self.experiment, "task": task,
                           "hash": key, "rows": rows, "sha256": rows_checksum(rows)},
                          allow_nan=False)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self.path.open("ab") as fh:
            if fh.tell() > 0:
                with self.path.open("rb") as rd:
                    rd.seek(-1, os.SEEK_END)
                    if rd.read(1) != b"\n":
                        fh.write(b"\n")
            fh.write(text.encode("utf-8") + b"\n")
            fh.flush()
            os.fsync(fh.fileno())


__all__ = ["FORMAT", "Journal", "JournalState", "Row", "journal_key", "rows_checksum"]
