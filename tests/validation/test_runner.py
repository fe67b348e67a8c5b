"""The runner's journal: resume, keys that cover every parameter, one record per task,
damaged journals, interruption, and worker processes that never outlive their parent."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from swarmstab.derivations.errors import InputError
from swarmstab.validation.journal import Journal
from swarmstab.validation.runner import Task, run_tasks


def _square(x, scale=1):
    return [{"x": x, "y": scale * x * x}]


def _rows_of(x, parts=5):
    return [{"x": x, "part": p} for p in range(parts)]


def _counted(x, log):
    with open(log, "a") as fh:
        fh.write(f"{x}\n")
    return [{"x": x}]


def _slow(x):
    time.sleep(3)
    return [{"x": x}]


def test_resume_runs_only_what_is_missing(tmp_path):
    log = tmp_path / "calls.txt"
    tasks = [Task(f"x={i}", _counted, {"x": i, "log": str(log)}) for i in range(4)]
    first = run_tasks("demo", tasks[:2], tmp_path, progress=False)
    again = run_tasks("demo", tasks, tmp_path, progress=False)
    assert [r["x"] for r in again] == [0, 1, 2, 3] and again[:2] == first
    assert log.read_text().split() == ["0", "1", "2", "3"]  # 0 and 1 ran once
    assert json.loads((tmp_path / "demo.json").read_text()) == again


def test_a_key_covers_every_parameter(tmp_path, capsys):
    """Same label, other parameters (the quick/full horizon case): not reused."""
    quick = run_tasks("radius", [Task("n=2", _square, {"x": 3, "scale": 1})], tmp_path,
                      progress=False)
    full = run_tasks("radius", [Task("n=2", _square, {"x": 3, "scale": 10})], tmp_path,
                     progress=False)
    assert quick[0]["y"] == 9 and full[0]["y"] == 90
    assert "from other parameters, code or backend ignored" in capsys.readouterr().err
    # and a changed seed count of the same label likewise
    assert Task("a", _square, {"x": 1}).hash("e") != Task("a", _square, {"x": 1.0 + 1e-16 + 1}
                                                          ).hash("e")


def test_a_task_is_one_record(tmp_path):
    """A task of five rows is journaled as one line: cut the journal inside it and the task
    runs again, whole (no 2-of-5 rows counted as done)."""
    tasks = [Task(f"x={i}", _rows_of, {"x": i}) for i in range(3)]
    rows = run_tasks("census", tasks, tmp_path, progress=False)
    path = tmp_path / "census.jsonl"
    lines = path.read_bytes().split(b"\n")
    assert len([ln for ln in lines if ln]) == 3
    path.write_bytes(lines[0] + b"\n" + lines[1][: len(lines[1]) // 2])  # torn second record
    again = run_tasks("census", tasks, tmp_path, progress=False)
    assert again == rows and len(again) == 15
    records = [json.loads(ln) for ln in path.read_bytes().split(b"\n")[2:] if ln]
    assert {r["task"] for r in records} == {"x=1", "x=2"}  # not glued onto the fragment


@pytest.mark.parametrize("junk", [b'{"x":1}', b"[1,2]", b"null", b"\xff\xfe\xfa", b"{", b"7"])
def test_damaged_lines_are_skipped_with_a_note(tmp_path, capsys, junk):
    tasks = [Task(f"x={i}", _square, {"x": i}) for i in range(2)]
    run_tasks("demo", tasks[:1], tmp_path, progress=False)
    with (tmp_path / "demo.jsonl").open("ab") as fh:
        fh.write(junk + b"\n")
    rows = run_tasks("demo", tasks, tmp_path, progress=False)
    assert [r["y"] for r in rows] == [0, 1]
    assert "damaged line(s) skipped" in capsys.readouterr().err


def test_a_directory_in_place_of_the_journal(tmp_path):
    (tmp_path / "demo.jsonl").mkdir()
    with pytest.raises(InputError, match="not a regular file"):
        run_tasks("demo", [Task("x=1", _square, {"x": 1})], tmp_path, progress=False)


def test_journal_reads_only_its_experiment(tmp_path):
    j = Journal(tmp_path / "a.jsonl", "a")
    j.append("t", "h1", [{"key": "t", "v": 1}])
    assert Journal(tmp_path / "a.jsonl", "b").read({"h1"}).foreign == 1
    assert Journal(tmp_path / "a.jsonl", "a").read({"h1"}).done == {"h1": [{"key": "t", "v": 1}]}


def _records(path):
    """The journal's records that parse (the damaged line of a test is left out)."""
    out = []
    for ln in path.read_bytes().split(b"\n"):
        try:
            out.append(json.loads(ln))
        except (ValueError, RecursionError):
            continue
    return out


def _rewrite(path, records):
    path.write_text("".join(json.dumps(r) + "\n" for r in records))


def _demo(tmp_path):
    tasks = [Task(f"x={i}", _square, {"x": i}) for i in range(4)]
    rows = run_tasks("demo", tasks, tmp_path, progress=False)
    return tasks, rows, tmp_path / "demo.jsonl"


@pytest.mark.parametrize("damage", [
    "empty rows", "empty row", "missing key", "nan", "flipped value", "deep nesting",
    "old format"])
def test_a_damaged_record_is_reported_and_recomputed(tmp_path, capsys, damage):
    """A record whose rows are not whole is never kept: its task runs again and the final rows
    are the undamaged ones."""
    tasks, rows, path = _demo(tmp_path)
    records = _records(path)
    r = records[1]
    if damage == "empty rows":
        r["rows"] = []
    elif damage == "empty row":
        r["rows"] = [{}]
    elif damage == "missing key":  # checksum recomputed: the shape alone shows it
        del r["rows"][0]["y"]
        from swarmstab.validation.journal import rows_checksum
        r["sha256"] = rows_checksum(r["rows"])
    elif damage == "flipped value":  # valid JSON, changed content
        r["rows"][0]["y"] = -1
    elif damage == "old format":
        r["journal"] = 1
    if damage == "nan":
        text = json.dumps(r).replace('"y": 1', '"y": NaN')
        assert "NaN" in text
    elif damage == "deep nesting":
        text = "[" * 100_000 + "]" * 100_000
    else:
        text = json.dumps(r)
    lines = [json.dumps(x) for x in records]
    lines[1] = text
    path.write_text("\n".join(lines) + "\n")
    again = run_tasks("demo", tasks, tmp_path, progress=False)
    assert again == rows
    err = capsys.readouterr().err
    assert ("damaged line(s) skipped" in err) or ("ignored" in err and damage == "old format")
    kept = [x for x in _records(path) if x.get("journal") == 2 and x["rows"]]
    assert len(kept) >= len(records)  # the task ran again and was journaled


def test_the_backend_is_part_of_the_journal_key(tmp_path, monkeypatch, capsys):
    """Rows of one backend are never reused for the other: a sweep into the same --out with
    another backend runs every task again."""
    from swarmstab.stability.backends import ENV

    calls = []
    square = _square

    def counting(x):
        calls.append(x)
        return square(x)

    monkeypatch.setattr(sys.modules[__name__], "_square", counting)
    tasks = [Task(f"x={i}", _square_by_name, {"x": i}) for i in range(3)]
    monkeypatch.setenv(ENV, "numpy")
    run_tasks("demo", tasks, tmp_path, progress=False)
    run_tasks("demo", tasks, tmp_path, progress=False)  # resumed: nothing runs
    assert len(calls) == 3
    monkeypatch.setenv(ENV, "compiled")
    run_tasks("demo", tasks, tmp_path, progress=False)
    assert len(calls) == 6
    assert {r["hash"].rsplit(":", 1)[1] for r in _records(tmp_path / "demo.jsonl")} == \
        {"numpy", "compiled"}


def _square_by_name(x):
    return sys.modules[__name__]._square(x)


def test_non_finite_values_are_journaled_as_null(tmp_path):
    rows = run_tasks("nan", [Task("x", _nan, {"x": 1})], tmp_path, progress=False)
    assert rows[0]["v"] is None


def _nan(x):
    return [{"x": x, "v": float("nan")}]


SWEEP = """
import pathlib, signal, sys
# Ctrl-C as in a terminal, also when the test runs in a background job (which ignores SIGINT)
signal.signal(signal.SIGINT, signal.default_int_handler)
from swarmstab.validation.runner import Task, run_tasks
from tests.validation.test_runner import _slow
try:
    run_tasks("slow", [Task(f"x={i}", _slow, {"x": i}) for i in range(8)],
              pathlib.Path(sys.argv[1]), jobs=2, progress=False)
except KeyboardInterrupt as exc:  # as the CLI does
    print(f"interrupted: {exc}", file=sys.stderr)
    sys.exit(130)
"""


def _children(pid: int) -> list[int]:
    out = subprocess.run(["ps", "-o", "pid=", "--ppid", str(pid)], capture_output=True,
                         text=True, check=False).stdout
    return [int(p) for p in out.split()]


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    stat = Path(f"/proc/{pid}/stat")
    return not (stat.exists() and stat.read_text().split()[2] == "Z")


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGKILL])
def test_interrupting_a_parallel_sweep(tmp_path, sig):
    """Ctrl-C or SIGTERM stops the sweep at once (not after the 8 queued 3 s tasks) with the
    finished tasks journaled; after SIGKILL of the parent its workers exit too."""
    proc = subprocess.Popen([sys.executable, "-c", SWEEP, str(tmp_path)],
                            cwd=Path(__file__).resolve().parents[2], stderr=subprocess.PIPE,
                            text=True)
    deadline = time.monotonic() + 60
    workers: list[int] = []
    while time.monotonic() < deadline and len(workers) < 2:
        time.sleep(0.2)
        workers = _children(proc.pid)
    assert workers, "the pool did not start"
    time.sleep(4)  # a first pair of tasks has finished
    start = time.monotonic()
    proc.send_signal(sig)
    proc.wait(timeout=30)
    assert time.monotonic() - start < 10
    if sig != signal.SIGKILL:
        err = proc.stderr.read()
        assert proc.returncode == 130 and "Traceback" not in err and "interrupted" in err
    for _ in range(50):
        if not any(_alive(w) for w in workers):
            break
        time.sleep(0.2)
    assert not any(_alive(w) for w in workers)
    journal = tmp_path / "slow.jsonl"
    done = [json.loads(ln) for ln in journal.read_text().splitlines()] if journal.exists() \
        else []
    assert 1 <= len(done) < 8
