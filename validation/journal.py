"""The journal of a sweep: one JSON line per finished task, so that a run can resume.

Each record holds a whole task: ``{"journal": 1, "experiment", "task", "hash", "rows"}``,
written in one ``write`` and flushed, so a task is either in the journal with all its rows or
not at all. ``hash`` is :func:`swarmstab.validation.provenance.task_hash`: a record written
under other parameters or another code version never matches a current task, and is left
alone (counted, and reported as ignored).

Reading is forgiving and says so: a line that is not UTF-8, not JSON, not an object, or not a
record of this experiment (``{"x": 1}``, ``[1, 2]``, ``null``, a line torn by an interruption)
is skipped and counted. Before appending, a torn last line is closed with a newline, so the
next record never glues onto the fragment. A directory in the journal's place is bad input.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from swarmstab.derivations.errors import InputError

Row = dict[str, Any]
FORMAT = 1


@dataclass
class JournalState:
    """What a journal held when it was read."""

    done: dict[str, list[Row]] = field(default_factory=dict)  # hash -> rows
    damaged: int = 0
    foreign: int = 0  # records of other parameters, code versions or experiments

    def describe(self, path: Path) -> str | None:
        """A note for the user, or ``None`` when there is nothing to say."""
        parts = []
        if self.damaged:
            parts.append(f"{self.damaged} damaged line(s) skipped")
        if self.foreign:
            parts.append(f"{self.foreign} record(s) from other parameters or code ignored")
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
                record = json.loads(line.decode("utf-8"))
            except (UnicodeDecodeError, ValueError):
                state.damaged += 1
                continue
            if not (isinstance(record, dict) and record.get("journal") == FORMAT
                    and isinstance(record.get("hash"), str)
                    and isinstance(record.get("rows"), list)
                    and all(isinstance(r, dict) for r in record["rows"])):
                state.damaged += 1
                continue
            if record.get("experiment") != self.experiment or record["hash"] not in wanted:
                state.foreign += 1
                continue
            state.done[record["hash"]] = record["rows"]
        return state

    def append(self, task: str, hash_: str, rows: list[Row]) -> None:
        """Write one task's record (closing a torn last line first)."""
        text = json.dumps({"journal": FORMAT, "experiment": self.experiment, "task": task,
                           "hash": hash_, "rows": rows}, allow_nan=False)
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


__all__ = ["FORMAT", "Journal", "JournalState", "Row"]
