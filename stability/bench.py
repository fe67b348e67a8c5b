"""``swarmstab bench``: agent-steps per second of the simulator against the loop baseline.

Cases: one swarm of N = 10, 100, 1000, 10000 UAVs, and a batch of 1000 runs of N = 20. The
default mode is measured (RK4, rules at every stage). The baseline is
:func:`swarmstab.stability.baseline.baseline_step`, timed on the same states in the same process;
for large cases it is timed on a subset of runs (batch) or extrapolated from a subset of UAVs
(its cost per UAV is linear in N), which the ``baseline_note`` of each row states.

Every figure is the best of three timings, for ours and for the baseline alike.

Density: the swarm cases place N UAVs uniformly in a square sized for about 12 neighbours
within the sensor range, so the neighbour search, not an all-to-all sensing, is measured.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass, replace

import numpy as np

from swarmstab.derivations.errors import CheckFailedError
from swarmstab.stability.baseline import baseline_commands, baseline_step
from swarmstab.stability.scenario import Group, Scenario, Weights
from swarmstab.stability.streams import RunStreams
from swarmstab.stability.swarm import StepContext, SwarmModel, initial_state

NEIGHBOURS = 12.0


@dataclass(frozen=True)
class BenchRow:
    """One benchmark case: ours and the baseline's figure, both measured in this run, and
    their ratio (``speedup`` > 1: ours is faster).

    ``unit`` is ``agent-steps/s`` for the simulator cases (higher is better) and ``s`` for the
    start-up cases (wall time of one command, lower is better; ``speedup`` is then
    baseline time / our time).
    """

    case: str
    backend: str
    n: int
    runs: int
    steps: int
    value: float
    baseline_value: float
    speedup: float
    unit: str
    baseline_note: str

    def as_dict(self) -> dict[str, object]:
        """Plain mapping for JSON output."""
        return asdict(self)


def bench_scenario(n: int) -> Scenario:
    """A single 2-group 3D swarm of ``n`` UAVs with all rules and GCA active."""
    rho = 300.0
    side = math.sqrt(n * math.pi * rho**2 / NEIGHBOURS)  # ~12 neighbours within rho
    half = [n // 2, n - n // 2]
    groups = tuple(
        Group(name=f"G{i}", size=max(1, size), x=(-1 if i == 0 else 1) * side / 4, y=0.0,
              spread=side / 2, min_spacing=0.0, heading_deg=0.0 if i == 0 else 180.0,
              heading_spread_deg=30.0)
        for i, size in enumerate(half) if size > 0
    )
    return Scenario(name=f"bench-{n}", dims=3, groups=groups, rho=rho, d_min=60.0,
                    avoidance="gca" if len(groups) > 1 else "none",
                    weights=Weights(w_c=0.4, w_f=0.1, w_h=0.7, w_d=0.5, w_a=0.1),
                    dt=0.1, horizon=1.0)


def _prepare(sc: Scenario, runs: int) -> tuple[SwarmModel, np.ndarray, RunStreams]:
    m = SwarmModel(sc, runs)
    streams = RunStreams(list(range(runs)), m.N)
    if sc.groups[0].min_spacing == 0.0 and m.N > 50:  # uniform fill without rejection cost
        runs_X: list[np.ndarray] = []
        for g in streams.init:
            P = []
            for grp in sc.groups:
                u = g.uniform(-1, 1, (grp.size, 3)) * grp.spread
                u[:, 2] *= 0.05
                P.append(np.column_stack([u[:, 0] + grp.x, u[:, 1] + grp.y, u[:, 2],
                                          np.radians(grp.heading_deg)
                                          + g.uniform(-0.5, 0.5, grp.size),
                                          np.zeros(grp.size)]))
            runs_X.append(np.concatenate(P))
        X = np.concatenate(runs_X)
    else:
        X = np.concatenate([initial_state(sc, g) for g in streams.init])
    return m, X, streams


REPEATS = 3  # every timing is the best of REPEATS (the machine is shared: noise is one-sided)


def _time_ours(m: SwarmModel, X: np.ndarray, streams: RunStreams, steps: int) -> float:
    keys = streams.follow_keys().reshape(m.M)
    noise = np.zeros((m.M, 3))
    best = np.inf
    for _ in range(REPEATS):
        Y = X.copy()
        m._pairs_cache = (-1, None)
        start = time.perf_counter()
        for s in range(steps):
            pairs = m.pairs_for_step(Y, noise, s)
            ctx = StepContext(pairs, noise, keys, Y[:, 3], Y[:, 4])
            Y = m.step(Y, ctx)
        best = min(best, time.perf_counter() - start)
    return best


def _time_baseline(m: SwarmModel, X: np.ndarray, streams: RunStreams, n_runs: int | None,
                   n_uavs: int | None) -> tuple[float, int]:
    """Seconds of baseline work and the agent-steps it covered, timed on a subset.

    ``n_runs`` times whole RK4 steps of the first runs; ``n_uavs`` times the four rule
    evaluations of an RK4 step for the first UAVs of run 0 (the kinematics are negligible).
    """
    keys = streams.follow_keys().reshape(m.M)
    noise = np.zeros((m.M, 3))
    pairs = m.pairs_for_step(X, noise)
    ctx = StepContext(pairs, noise, keys, X[:, 3], X[:, 4])
    best = np.inf
    for _ in range(REPEATS):
        start = time.perf_counter()
        if n_uavs is None:
            runs = range(n_runs if n_runs is not None else m.B)
            baseline_step(m, X, ctx, runs)
            agents = len(runs) * m.N
        else:
            for _ in range(4):
                baseline_commands(m, X, ctx, 0, range(n_uavs))
            agents = n_uavs
        best = min(best, time.perf_counter() - start)
    return best, agents


def run_bench(quick: bool = False, only: str | None = None) -> list[BenchRow]:
    """Measure every case; ``quick`` uses fewer steps and smaller baseline samples; ``only``
    is ``simulator`` or ``startup`` to measure one family."""
    if only == "startup":
        return startup_rows(quick)
    rows = []
    sizes = (10, 100, 1000, 10000)
    for n in sizes:
        sc = bench_scenario(n)
        m, X, streams = _prepare(sc, 1)
        steps = (3 if quick else 10) if n >= 1000 else (10 if quick else 40)
        _time_ours(m, X, streams, 1)  # warm-up (caches, allocations)
        t = _time_ours(m, X, streams, steps)
        ours = n * steps / t
        if n <= 100:
            tb, agents = _time_baseline(m, X, streams, None, None)
            note = "full step"
        else:
            sample = 10 if quick else 30
            tb, agents = _time_baseline(m, X, streams, None, sample)
            note = f"{sample} of {n} UAVs timed (cost per UAV is linear in N)"
        base = agents / tb
        rows.append(BenchRow(f"swarm N={n}", "numpy", n, 1, steps, ours, base, ours / base,
                             "agent-steps/s", note))
    sc = replace(bench_scenario(20), groups=tuple(replace(g, spread=400.0)
                                                  for g in bench_scenario(20).groups))
    runs = 1000
    m, X, streams = _prepare(sc, runs)
    steps = 3 if quick else 10
    _time_ours(m, X, streams, 1)
    t = _time_ours(m, X, streams, steps)
    ours = runs * m.N * steps / t
    sample = 3 if quick else 10
    tb, agents = _time_baseline(m, X, streams, sample, None)
    base = agents / tb
    rows.append(BenchRow(f"batch {runs} x N=20", "numpy", m.N, runs, steps, ours, base,
                         ours / base, "agent-steps/s", f"{sample} of {runs} runs timed"))
    if only is None:
        rows += startup_rows(quick)
    return rows


#: Closed-form commands timed by :func:`startup_rows` (their targets with a warm store:
#: eigen < 1.5 s, errata and locus < 3 s).
STARTUP_COMMANDS = (("eigen", "--speed", "20", "--gain", "1"), ("errata",),
                    ("locus", "V", "--values", "5:60:12"), ("derive",))


def _wall(argv: tuple[str, ...], env: dict[str, str]) -> float:
    start = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "swarmstab.cli", *argv], env=env,
                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                          check=False)
    elapsed = time.perf_counter() - start
    if proc.returncode != 0:
        raise CheckFailedError(f"bench: swarmstab {' '.join(argv)} failed: "
                               f"{proc.stderr.strip()[-200:]}")
    return elapsed


def startup_rows(quick: bool = False, commands: tuple[tuple[str, ...], ...] = STARTUP_COMMANDS
                 ) -> list[BenchRow]:
    """Wall time of each closed-form command in a fresh process with a warm derivation store,
    against the same command deriving everything afresh (``SWARMSTAB_NO_CACHE=1``)."""
    rows = []
    with tempfile.TemporaryDirectory() as store:
        env = {**os.environ, "SWARMSTAB_CACHE_DIR": store}
        env.pop("SWARMSTAB_NO_CACHE", None)
        cold = {**env, "SWARMSTAB_NO_CACHE": "1"}
        for argv in commands:
            _wall(argv, env)  # fills the store
            warm = min(_wall(argv, env) for _ in range(REPEATS))
            base = min(_wall(argv, cold) for _ in range(1 if quick else REPEATS))
            rows.append(BenchRow(f"startup: {argv[0]}", "store", 0, 1, 1, warm, base,
                                 base / warm, "s", "the same command deriving afresh"))
    return rows
