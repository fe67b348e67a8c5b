"""The Dask backend on a real ``distributed.LocalCluster`` (nothing mocked): the same rows as
the local pool, and a worker killed mid-run loses and duplicates nothing."""

from __future__ import annotations

import json
import os
import signal
import threading
import time

import pytest

from swarmstab.validation import radius, reproduce
from swarmstab.validation.runner import Task, run_tasks

distributed = pytest.importorskip("distributed", reason="dask.distributed is not installed "
                                  "(pip install 'swarmstab[cluster]')")


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as c:
        yield c


def _reduced_table1() -> list[Task]:
    return [t for t in reproduce.tasks("table1", quick=True, seeds=2)
            if t.kwargs["z_offset"] == 25.0]


def _reduced_radius() -> list[Task]:
    return [t for t in radius.tasks(quick=True) if t.kwargs["n_uavs"] == 2]


@pytest.mark.slow
@pytest.mark.parametrize("make", [_reduced_table1, _reduced_radius], ids=["table1", "radius"])
def test_cluster_rows_equal_the_local_pool(client, tmp_path, make):
    name = make.__name__
    local = run_tasks(name, make(), tmp_path / "local", jobs=2, progress=False)
    remote = run_tasks(name, make(), tmp_path / "cluster", progress=False, client=client)
    assert remote == local
    assert (tmp_path / "cluster" / f"{name}.jsonl").read_text().count("\n") == len(make())


def _sleepy(x):
    time.sleep(1.5)
    return [{"x": x, "pid": os.getpid()}]


@pytest.mark.slow
def test_a_killed_worker_loses_and_duplicates_nothing(client, tmp_path):
    tasks = [Task(f"x={i}", _sleepy, {"x": i}) for i in range(8)]
    result: dict[str, object] = {}

    def sweep() -> None:
        result["rows"] = run_tasks("sleepy", tasks, tmp_path, progress=False, client=client)

    runner = threading.Thread(target=sweep)
    runner.start()
    time.sleep(2.0)  # both workers are busy
    victim = next(iter(client.run(os.getpid).values()))
    os.kill(victim, signal.SIGKILL)
    runner.join(timeout=120)
    assert not runner.is_alive()
    rows = result["rows"]
    assert [r["x"] for r in rows] == list(range(8))
    records = [json.loads(ln) for ln in (tmp_path / "sleepy.jsonl").read_text().splitlines()]
    assert sorted(r["task"] for r in records) == sorted(t.key for t in tasks)
