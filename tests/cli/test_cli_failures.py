"""Failures of the machine get their own exit status and one line, never exit 70."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from swarmstab import cli
from swarmstab.support.failures import WorkersLostError
from swarmstab.support.outputs import PLOT_FORMATS
from swarmstab.validation.runner import Task, run_tasks


def _swarmstab(*argv: str, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "swarmstab.cli", *argv], capture_output=True,
                          text=True, check=False, **kw)


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="no /dev/full")
@pytest.mark.parametrize("argv", [("errata",), ("eigen", "--speed", "20", "--gain", "1"),
                                  ("eigen", "--speed", "20", "--gain", "1", "--json")])
def test_a_full_disk_on_stdout_is_an_io_error(argv):
    with open("/dev/full", "w") as full:
        proc = subprocess.run([sys.executable, "-m", "swarmstab.cli", *argv], stdout=full,
                              stderr=subprocess.PIPE, text=True, check=False)
    assert proc.returncode == cli.EXIT_IOERR
    assert proc.stderr.strip().splitlines() == [
        f"swarmstab {argv[0]}: error: No space left on device"]


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="no /dev/full")
def test_with_stderr_closed_nothing_lands_in_stdout():
    with open("/dev/full", "w") as full:
        proc = subprocess.run([sys.executable, "-m", "swarmstab.cli", "eigen", "--speed", "20",
                               "--gain", "1", "--json"], stdout=full, stderr=subprocess.DEVNULL,
                              check=False)
    assert proc.returncode == cli.EXIT_IOERR
    proc = subprocess.run([sys.executable, "-m", "swarmstab.cli", "eigen", "--speed", "-1",
                           "--gain", "1", "--json"], capture_output=True, text=True,
                          check=False, stdin=subprocess.DEVNULL,
                          preexec_fn=lambda: os.close(2))
    assert proc.returncode == cli.EXIT_USAGE and proc.stdout == ""


def test_a_name_too_long_for_the_file_system_is_refused_before_the_work(tmp_path):
    plot = tmp_path / ("p" * 300 + ".png")
    proc = _swarmstab("simulate", "gca-2d-head-on", "--set", "horizon=1", "--quiet",
                      "--backend", "numpy", "--plot", str(plot))
    assert proc.returncode == cli.EXIT_USAGE
    assert "is 304 bytes; the file system takes at most 241" in proc.stderr
    assert not list(tmp_path.iterdir())


def _die(x: int) -> list[dict]:
    os.kill(os.getpid(), signal.SIGKILL)  # as the out-of-memory killer would
    return [{"x": x}]


def test_workers_that_keep_dying_are_named_as_such(tmp_path):
    tasks = [Task(f"x={i}", _die, {"x": i}) for i in range(2)]
    with pytest.raises(WorkersLostError, match="most likely out of memory"):
        run_tasks("dying", tasks, tmp_path, jobs=2, progress=False)


def test_the_cli_maps_lost_workers_and_os_errors(monkeypatch, capsys):
    def lost(args):
        raise WorkersLostError("the worker processes died 3 times")

    def disk(args):
        raise OSError(28, "No space left on device", "/out/table1.csv")

    for fn, code, line in ((lost, cli.EXIT_OSERR, "the worker processes died 3 times"),
                           (disk, cli.EXIT_IOERR,
                            "No space left on device: '/out/table1.csv'")):
        monkeypatch.setattr(cli, "_cmd_errata", fn)
        assert cli.main(["errata"]) == code
        assert capsys.readouterr().err == f"swarmstab errata: error: {line}\n"


@pytest.mark.parametrize("fmt", PLOT_FORMATS)
def test_every_plot_format_offered_is_written(tmp_path, fmt):
    """Each suffix --plot accepts is a file matplotlib writes (JPEG, TIFF and WebP take no
    metadata argument: they failed with exit 70)."""
    from swarmstab.stability.plotting import lines_plot, save_figure

    path = tmp_path / f"curve.{fmt}"
    save_figure(lines_plot({"a": (np.arange(3.0), np.ones(3))}, "x", "y", "t"), path)
    assert path.stat().st_size > 0


@pytest.mark.parametrize(("address", "needle"), [
    ("foo://bar", "foo:// is not a Dask protocol"),
    ("http://127.0.0.1:8787", "the dashboard's URL?"),
    ("tcp://", "it needs a host and a port"),
    ("tcp://host:port", "it needs a host and a port"),
    ("127.0.0.1:8786", "no scheme is not a Dask protocol"),
])
def test_a_malformed_scheduler_is_bad_input_and_leaves_no_out(tmp_path, capsys, address,
                                                              needle):
    out = tmp_path / "out"
    assert cli.main(["validate", "nuav", "--quick", "--quiet", "--scheduler", address,
                     "--out", str(out)]) == cli.EXIT_USAGE
    err = capsys.readouterr().err
    assert needle in err and repr(address) in err
    assert not out.exists()


@pytest.mark.slow
def test_an_unreachable_scheduler_is_unavailable_and_leaves_no_out(tmp_path, capsys):
    pytest.importorskip("distributed")
    out = tmp_path / "out"
    assert cli.main(["validate", "nuav", "--quick", "--quiet", "--scheduler",
                     "tcp://127.0.0.1:9", "--out", str(out)]) == cli.EXIT_UNAVAILABLE
    assert "cannot reach the Dask scheduler at 'tcp://127.0.0.1:9'" in capsys.readouterr().err
    assert not out.exists()


def test_a_killed_writers_temporary_file_is_removed_on_the_next_write(tmp_path):
    """SIGKILL skips every cleanup: the temporary sibling of a figure stays; the next write of
    that file removes it (and leaves other files alone)."""
    from swarmstab.support.outputs import write_text_atomic

    stale = tmp_path / ".eigen_overlay.png.k3j2x1.png"
    stale.write_bytes(b"half a figure")
    other = tmp_path / ".other.png.abc.png"
    other.write_bytes(b"another file's")
    write_text_atomic(tmp_path / "eigen_overlay.png", "whole")
    assert sorted(p.name for p in tmp_path.iterdir()) == [".other.png.abc.png",
                                                         "eigen_overlay.png"]


@pytest.mark.slow
@pytest.mark.parametrize("argv", [("validate", "radius", "--quiet", "--backend", "numpy"),
                                  ("reproduce", "table1", "--seeds", "20", "--quiet")])
def test_sigterm_ends_a_command_with_the_interrupt_status(tmp_path, argv):
    proc = subprocess.Popen([sys.executable, "-m", "swarmstab.cli", *argv, "--out",
                             str(tmp_path / "out")], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    import time

    time.sleep(6.0)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == cli.EXIT_INTERRUPT, err
    assert "interrupted" in err and "Traceback" not in err


@pytest.mark.parametrize(("argv", "make", "needle"), [
    (["validate", "nuav"], ("dir", "nuav.csv"), "must be a file, it is a directory"),
    (["validate", "nuav"], ("dir", "nuav.json"), "must be a file, it is a directory"),
    (["validate", "nuav"], ("file", "figures"), "must be a directory, it is a file"),
    (["validate", "eigen"], ("dir", "eigen_orders.json"), "must be a file, it is a directory"),
    (["reproduce", "table1"], ("dir", "table1_side_by_side.md"),
     "must be a file, it is a directory"),
    (["reproduce", "table2"], ("dir", "claims.json"), "must be a file, it is a directory"),
])
def test_a_target_of_the_wrong_kind_is_refused_before_any_work(tmp_path, capsys, monkeypatch,
                                                               argv, make, needle):
    from swarmstab.validation import runner

    def no_work(*a, **k):
        raise AssertionError("the work started")

    monkeypatch.setattr(runner, "run_tasks", no_work)
    kind, name = make
    (tmp_path / name).mkdir() if kind == "dir" else (tmp_path / name).write_text("x")
    before = sorted(p.name for p in tmp_path.iterdir())
    assert cli.main([*argv, "--quick", "--quiet", "--out", str(tmp_path)]) == cli.EXIT_USAGE
    assert needle in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_dangling_links_and_names_too_long_are_refused_up_front(tmp_path, capsys):
    link = tmp_path / "out"
    link.symlink_to(tmp_path / "nowhere")
    assert cli.main(["validate", "nuav", "--quick", "--out", str(link)]) == cli.EXIT_USAGE
    assert "dangling symbolic link" in capsys.readouterr().err
    long_dir = tmp_path / ("d" * 256)
    assert cli.main(["validate", "nuav", "--quick", "--out", str(long_dir)]) == cli.EXIT_USAGE
    assert "the file system takes at most 255" in capsys.readouterr().err
    plot = tmp_path / ("p" * 249 + ".png")  # fits, but its temporary sibling would not
    assert cli.main(["simulate", "gca-2d-head-on", "--quiet", "--plot", str(plot)]) == \
        cli.EXIT_USAGE
    assert "the file system takes at most 241" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


@pytest.mark.parametrize("values", ["1,,2", "1,2,", ",1"])
def test_an_empty_value_in_a_list_is_refused(capsys, values):
    assert cli.main(["locus", "V", "--values", values]) == cli.EXIT_USAGE
    assert f"--values has an empty value, got {values!r}" in capsys.readouterr().err


# --- the time and memory guards, from the command line -----------------------------------------
def test_a_simulation_of_hours_is_refused_and_force_lifts_the_limit():
    proc = _swarmstab("simulate", "gca-2d-head-on", "--runs", "1000000", "--backend", "numpy")
    assert proc.returncode == cli.EXIT_USAGE
    assert "gca-2d-head-on (1000000 runs of 8 UAVs, 2500 steps) needs about" in proc.stderr
    env = {**os.environ, "SWARMSTAB_TIME_LIMIT": "0.001"}
    argv = ("simulate", "gca-2d-head-on", "--set", "horizon=0.5", "--backend", "numpy",
            "--quiet", "--json")
    proc = _swarmstab(*argv, env=env)
    assert proc.returncode == cli.EXIT_USAGE and proc.stdout == ""
    assert "(estimated), more than the limit of 0 s (SWARMSTAB_TIME_LIMIT); pass --force" \
        in proc.stderr
    proc = _swarmstab(*argv, "--force", env=env)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["scenario"] == "gca-2d-head-on"


def test_a_large_swarm_at_a_fine_step_is_refused_at_once():
    """A group of 10,000 at dt = 1e-4 s (2.5e6 steps): refused before any UAV is placed."""
    proc = _swarmstab("simulate", "gca-2d-head-on", "--set", "group1.size=10000",
                      "--set", "group1.spread=8000", "--set", "dt=0.0001", "--quiet")
    assert proc.returncode == cli.EXIT_USAGE
    assert "(1 runs of 10004 UAVs, 2500000 steps)" in proc.stderr
    assert "would take about" in proc.stderr or "needs about" in proc.stderr


def test_a_sweep_of_hours_is_refused_before_its_first_task(tmp_path):
    """``validate basins --grid 1000`` (about 12 h): estimated from its tasks up front."""
    proc = _swarmstab("validate", "basins", "--grid", "1000", "--slice", "headings",
                      "--out", str(tmp_path), "--quiet", "--backend", "numpy")
    assert proc.returncode == cli.EXIT_USAGE
    assert "basins (500 tasks on 1 worker) would take about" in proc.stderr
    assert not (tmp_path / "basins.jsonl").exists()


def test_the_memory_guard_counts_the_workers_that_run_at_once(tmp_path):
    """``reproduce table1 --seeds 100000 --jobs 2``: a cell fits the limit alone, not twice."""
    env = {**os.environ, "SWARMSTAB_MEMORY_LIMIT": "30"}
    argv = ("reproduce", "table1", "--seeds", "100000", "--out", str(tmp_path), "--quiet",
            "--backend", "numpy")
    proc = _swarmstab(*argv, "--jobs", "2", env=env)
    assert proc.returncode == cli.EXIT_USAGE
    assert "shared by 2 tasks running at once (15 GiB each; use fewer --jobs)" in proc.stderr
    assert not (tmp_path / "table1.jsonl").exists()
    proc = _swarmstab(*argv, env=env)  # alone it fits the memory, and is refused for its time
    assert proc.returncode == cli.EXIT_USAGE
    assert "table1 (33 tasks on 1 worker) would take about" in proc.stderr


def test_the_progress_shows_the_estimate(monkeypatch):
    import io

    from swarmstab.support import progress

    monkeypatch.setattr(progress, "LOG_INTERVAL", 0.0)
    out = io.StringIO()
    bar = progress.Progress("simulate x", stream=out, bar=False)
    bar.estimate(4000.0)
    bar(1, 2)
    assert out.getvalue().startswith("simulate x (estimated 67 min): 1/2 (50%)")


def test_an_interrupt_lost_in_a_callback_from_c_still_ends_as_an_interrupt(monkeypatch, capsys):
    """A signal handler's exception raised inside a ctypes callback (numba's compiler) is
    dropped there; the command then fails later. The record of the signal turns that failure
    into the interrupt (exit 130), and a progress tick raises it again."""
    from swarmstab.support import failures, progress

    def lost(args):
        import ctypes

        def callback() -> None:  # a signal handler running inside a callback from C
            failures.note_signal("terminated")
            raise KeyboardInterrupt("terminated")

        ctypes.CFUNCTYPE(None)(callback)()  # ctypes drops it (sys.unraisablehook)
        raise RuntimeError("no compiled object yet for <Library '_offset'>")

    monkeypatch.setattr(cli, "_cmd_eigen", lost)
    assert cli.main(["eigen", "--speed", "20", "--gain", "1"]) == cli.EXIT_INTERRUPT
    assert capsys.readouterr().err.strip() == "swarmstab eigen: interrupted (terminated)"  # no
    # "Exception ignored ... Traceback" from the dropped one
    failures.clear_signals()
    bar = progress.Progress("x", enabled=False)
    bar(1, 2)
    failures.note_signal("interrupted")
    with pytest.raises(KeyboardInterrupt):
        bar(2, 2)
    failures.clear_signals()
