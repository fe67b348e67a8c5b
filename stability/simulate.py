"""Run a scenario (or a batch of seeded runs of it) and collect trajectories and metrics."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from swarmstab.derivations.errors import InputError
from swarmstab.stability.angles import wrap
from swarmstab.stability.budget import (
    MemoryEstimate,
    check_memory,
    check_time,
    chunk_steps,
    estimate_memory,
    estimate_seconds,
)
from swarmstab.stability.metrics import CollisionTracker, frame_metrics
from swarmstab.stability.neighbours import estimate_pairs, uses_kdtree
from swarmstab.stability.scenario import Scenario
from swarmstab.stability.streams import follow_keys, initial_generators, position_noise
from swarmstab.stability.swarm import initial_state, layout_of
from swarmstab.support.checks import check_integer

Progress = Callable[[int, int], None]


@dataclass(frozen=True)
class SimulationResult:
    """Trajectories and metrics of a batch of runs of one scenario (made by
    :func:`simulate`).

    Parameters
    ----------
    scenario, seeds
        What produced the result; run ``b`` used ``seeds[b]``.
    times
        Recorded times, shape ``(F,)``.
    states
        Recorded inertial states, shape ``(B, F, N, 5)``: x, y, z, psi, theta.
    group
        Group index of each UAV, shape ``(N,)``.
    series
        Frame metrics (see :mod:`swarmstab.stability.metrics`).
    min_separation, min_separation_between, safety
        Per-run values from the per-step pair distances.
    collisions, collisions_within, collisions_between
        Per-run counts of events (a pair entering the collision radius): all, within a
        group, between groups.
    collision_pairs
        Per run, the pairs ``(i, j)`` (UAV indices, ``i < j``) ever within the collision
        radius.
    overrides
        Per run, the UAV-steps at which the safety filter changed the rules' turn command (at
        the step start; zero without the filter).
    backend
        The backend that integrated it (``numpy`` or ``compiled``).
    """

    scenario: Scenario
    seeds: tuple[int, ...]
    times: np.ndarray
    states: np.ndarray
    group: np.ndarray
    series: dict[str, np.ndarray]
    min_separation: np.ndarray
    min_separation_between: np.ndarray
    collisions: np.ndarray
    collisions_within: np.ndarray
    collisions_between: np.ndarray
    safety: np.ndarray
    collision_pairs: tuple[np.ndarray, ...]
    overrides: np.ndarray | None = None
    backend: str = "numpy"

    @property
    def metrics(self) -> list[dict[str, Any]]:
        """Every run's :meth:`summary`, in the order of :attr:`seeds` (plain dicts)."""
        return [self.summary(b) for b in range(len(self.seeds))]

    def to_frame(self) -> Any:
        """:attr:`metrics` as a table.

        Returns
        -------
        pandas.DataFrame
            One row per run (per-group values stay lists); pandas, the ``frames`` extra, is
            imported only here.
        """
        try:
            import pandas as pd
        except ImportError as exc:  # an optional dependency
            raise InputError("to_frame needs pandas: pip install 'swarmstab[frames]'") from exc
        return pd.DataFrame(self.metrics)

    def plot(self, run: int = 0, fig: Any = None) -> Any:
        """The trajectory figure of one run (:func:`~swarmstab.stability.plotting.simulation_plot`).

        Parameters
        ----------
        run
            Which run of the batch.
        fig
            A matplotlib Figure to draw into (default: a new one).

        Returns
        -------
        matplotlib.figure.Figure
            The figure; the caller shows or saves it.
        """
        from swarmstab.stability.plotting import simulation_plot

        return simulation_plot(self, run, fig)

    def override_fraction(self, run: int = 0) -> float:
        """Fraction of the run's UAV-steps at which the safety filter changed the command.

        Parameters
        ----------
        run
            Which run of the batch.

        Returns
        -------
        float
            Between 0 and 1 (0 without the filter).
        """
        if self.overrides is None:
            return 0.0
        steps = self.scenario.steps * self.states.shape[2]
        return float(self.overrides[run]) / steps

    def collided_uavs(self, run: int = 0) -> dict[str, object]:
        """UAVs that came within the collision radius, from the pairs ever in collision.

        Parameters
        ----------
        run
            Which run of the batch.

        Returns
        -------
        dict
            ``within`` (per group: how many of its UAVs came within the radius of another UAV
            of the same group), ``within_pairs`` (pairs per group), ``between`` (per group:
            how many of its UAVs came within the radius of a UAV of another group) and
            ``between_pairs``.
        """
        pairs = self.collision_pairs[run]
        G = len(self.scenario.groups)
        within: list[set[int]] = [set() for _ in range(G)]
        between: list[set[int]] = [set() for _ in range(G)]
        within_pairs, between_pairs = [0] * G, 0
        for i, j in pairs:
            gi, gj = int(self.group[i]), int(self.group[j])
            if gi == gj:
                within[gi].update((int(i), int(j)))
                within_pairs[gi] += 1
            else:
                between[gi].add(int(i))
                between[gj].add(int(j))
                between_pairs += 1
        return {"within": [len(s) for s in within], "within_pairs": within_pairs,
                "between": [len(s) for s in between], "between_pairs": between_pairs}

    def summary(self, run: int = 0) -> dict[str, Any]:
        """Scalar summary of one run (JSON-ready): minima and maxima over the run.

        Parameters
        ----------
        run
            Which run of the batch.

        Returns
        -------
        dict
            The run's metrics. A value that does not exist is ``None`` and ``missing`` says
            why (a group of one UAV has no within-group distance; one group has no
            between-group distance).
        """
        s = self.series
        sc = self.scenario
        names = [g.name for g in sc.groups]
        missing: dict[str, str] = {}
        d_within: list[float | None] = []
        for g, grp in enumerate(sc.groups):
            if grp.size < 2:
                d_within.append(None)
                missing[f"d_min_within[{g}]"] = (f"group {grp.name} has one UAV: no pair "
                                                 f"within the group")
            else:
                d_within.append(float(np.min(s["d_min_within"][run][:, g])))
        between: float | None = None
        closest: float | None = None
        if len(names) > 1:
            between = float(np.min(s["d_min_between"][run]))
            closest = float(self.min_separation_between[run])
        else:
            for key in ("d_min_between", "min_separation_between"):
                missing[key] = "one group only: no between-group distance"
        collided = self.collided_uavs(run)
        return {
            "scenario": sc.name,
            "seed": self.seeds[run],
            "groups": names,
            "group_sizes": [g.size for g in sc.groups],
            "collision_radius": sc.collision_radius,
            "d_min_within": d_within,
            "d_min_between": between,
            "c_max": [float(v) for v in np.max(s["c_max"][run], axis=0)],
            "c_max_final": [float(v) for v in s["c_max"][run, -1]],
            "flock_size_final": [float(v) for v in s["flock_size"][run, -1]],
            "collisions": int(self.collisions[run]),
            "collisions_within": int(self.collisions_within[run]),
            "collisions_between": int(self.collisions_between[run]),
            "collided_within": collided["within"],
            "collided_between": collided["between"],
            "min_separation": float(self.min_separation[run]),
            "min_separation_between": closest,
            "safety": float(self.safety[run]),
            "order_mean": [float(v) for v in np.mean(s["order"][run], axis=0)],
            "heading_deviation_max_deg": [float(v) for v in
                                          np.degrees(np.max(s["heading_deviation"][run], axis=0))],
            "pitch_deviation_max_deg": [float(v) for v in
                                        np.degrees(np.max(s["pitch_deviation"][run], axis=0))],
            "override_fraction": self.override_fraction(run),
            "missing": missing,
        }


def initial_states(scenario: Scenario, seeds: Sequence[int], n_uavs: int,
                   X0: np.ndarray | None) -> np.ndarray:
    """Flat initial states ``(B * N, 5)``: drawn from each seed's generator, or ``X0`` given as
    ``(N, 5)`` (every run) or ``(B, N, 5)``, checked for shape and finiteness."""
    B = len(seeds)
    if X0 is None:
        return np.concatenate([initial_state(scenario, g) for g in initial_generators(seeds)])
    X = np.asarray(X0, dtype=float)
    if X.shape == (n_uavs, 5):
        X = np.broadcast_to(X, (B, n_uavs, 5))
    if X.shape != (B, n_uavs, 5):
        raise InputError(f"X0 must have shape ({n_uavs}, 5) or ({B}, {n_uavs}, 5), got "
                         f"{X.shape}")
    if not np.all(np.isfinite(X)):
        raise InputError("X0 must be finite")
    X = X.reshape(B * n_uavs, 5).copy()
    X[:, 3] = wrap(X[:, 3])
    return X


def step_draws(scenario: Scenario, seeds: Sequence[int], n_uavs: int, step0: int,
                count: int) -> tuple[np.ndarray | None, np.ndarray]:
    """Noise ``(count, M, 3)`` (``None`` without noise) and following keys ``(count, M)`` of
    steps ``step0 .. step0 + count - 1`` from the counter-based streams."""
    M = len(seeds) * n_uavs
    keys = np.empty((count, M), dtype=np.uint64)
    cache: dict[int, np.ndarray] = {}
    noise = None if scenario.sigma == 0 else np.empty((count, M, 3))
    for k in range(count):
        s = step0 + k
        epoch = int(np.floor(s * scenario.dt / scenario.redraw_interval + 1e-9))
        if epoch not in cache:
            cache[epoch] = follow_keys(seeds, epoch, n_uavs).reshape(M)
        keys[k] = cache[epoch]
        if noise is not None:
            eps = position_noise(seeds, s, n_uavs).reshape(M, 3) * scenario.sigma
            if scenario.dims == 2:
                eps[:, 2] = 0.0
            noise[k] = eps
    return noise, keys


@dataclass(frozen=True)
class RunEstimate:
    """What a simulation will cost (:func:`estimate_run`): its peak memory, its seconds, the
    steps drawn at once, and whether it searches neighbours on a grid (``cells``: its pairs
    are known only once the UAVs are placed)."""

    memory: MemoryEstimate
    seconds: float
    chunk: int
    cells: bool

    def check(self, what: str) -> None:
        """Refuse the run (:class:`~swarmstab.derivations.errors.InputError`) if it exceeds the
        memory or the time limit (:func:`~swarmstab.stability.budget.check_memory`,
        :func:`~swarmstab.stability.budget.check_time`)."""
        check_memory(self.memory, what)
        check_time(self.seconds, what)


def estimate_run(scenario: Scenario, runs: int, backend: str = "auto", record: bool = True,
                 positions: np.ndarray | None = None,
                 placed: bool | None = None) -> RunEstimate:
    """The cost of ``simulate(scenario, seeds)`` with ``runs`` seeds on ``backend``
    (:mod:`~swarmstab.stability.budget`'s models). ``positions`` ``(runs, N, 3)``: the placed
    UAVs, from which a large swarm's neighbour pairs are counted; without them the estimate of
    such a swarm is a lower bound (no pairs). ``placed``: the placement is done (not counted);
    by default, when ``positions`` are given."""
    from swarmstab.stability.backends import resolve_backend

    name = resolve_backend(backend)
    N = layout_of(scenario).n
    cells = uses_kdtree(N, scenario.neighbour_search, scenario.dense_limit)
    steps = scenario.steps
    n_frames = (steps // scenario.record_every + 2) if record else 2
    noisy = scenario.sigma != 0
    chunk = chunk_steps(scenario.record_every, runs, N, noisy, name)
    if not cells:
        pairs = float(runs * N * (N - 1))
    else:
        pairs = 0.0 if positions is None else estimate_pairs(positions, scenario.rho)
    memory = estimate_memory(runs, N, n_frames, pairs, chunk=chunk, noise=noisy, backend=name,
                             cells=cells)
    evaluations = 1 if scenario.integrator == "sampled" else 4
    seconds = estimate_seconds(name, runs, N, steps, pairs / (runs * N), evaluations,
                               cells=cells, frames=n_frames,
                               placed=positions is not None if placed is None else placed)
    return RunEstimate(memory, seconds, chunk, cells)


def simulate(scenario: Scenario, seeds: Sequence[int] | None = None,
             progress: Progress | None = None, record: bool = True,
             X0: np.ndarray | None = None, backend: str = "auto") -> SimulationResult:
    """Integrate ``scenario`` for each seed (default: the scenario's own seed) as one batch.

    The one driver loop of the simulator: it draws the per-step random numbers, lets the
    backend (``numpy``, ``compiled`` or ``auto``: compiled when numba imports) advance the
    batch from one recorded frame to the next, and collects frames and collision data. The
    same seed gives the same bytes whether run alone or inside a batch, whatever the
    neighbour search; both backends agree to rounding.

    Parameters
    ----------
    X0
        Initial states ``(N, 5)`` for every run or ``(B, N, 5)``; default: drawn from the
        scenario's recipe with each seed.
    record
        Keep every ``record_every``-th frame (else only the first and last).

    Before any state is drawn, the run's memory and time are estimated
    (:mod:`~swarmstab.stability.budget`) and a run over the limits is refused with
    :class:`~swarmstab.derivations.errors.InputError`; a large swarm's estimate is refined once
    it is placed. The random draws of a recording interval are made in chunks
    (:func:`~swarmstab.stability.budget.chunk_steps`): the same numbers, and the same bytes, as
    in one piece.
    """
    seeds = tuple(int(s) for s in (seeds if seeds is not None else [scenario.seed]))
    if not seeds:
        raise InputError("simulate needs at least one seed")
    for s in seeds:
        check_integer("seed", s, "seed")
    from swarmstab.stability.backends import make_backend, resolve_backend

    name = resolve_backend(backend)
    layout = layout_of(scenario)
    B, N = len(seeds), layout.n
    steps, every = scenario.steps, scenario.record_every
    what = f"simulating {scenario.name} ({B} runs of {N} UAVs, {steps} steps)"
    # a lower bound before the UAVs are placed (a large swarm's pairs are known once placed)
    plan = estimate_run(scenario, B, name, record)
    plan.check(what)
    X = initial_states(scenario, seeds, N, X0)
    if plan.cells:
        plan = estimate_run(scenario, B, name, record, X[:, :3].reshape(B, N, 3))
        plan.check(what)
    seconds, chunk = plan.seconds, plan.chunk
    show_estimate = getattr(progress, "estimate", None)  # a Progress shows it with the bar
    if show_estimate is not None:
        show_estimate(seconds)
    group = np.tile(layout.group, B)
    tracker = CollisionTracker(B, N, scenario.collision_radius, group)
    engine = make_backend(name, scenario, X, B, tracker)
    frames, times = [X.copy()], [0.0]
    done = 0
    while done < steps:
        end = min(done + every, steps)
        while done < end:  # the interval in chunks of draws (budget.chunk_steps)
            count = min(chunk, end - done)
            noise, keys = step_draws(scenario, seeds, N, done, count)
            engine.advance(done, noise, keys)
            del noise, keys
            done += count
            if progress is not None:
                progress(done, steps)
        if record or done == steps:
            frames.append(engine.X.copy())
            times.append(done * scenario.dt)
    states = np.stack([f.reshape(B, N, 5) for f in frames], axis=1)
    del frames
    series = frame_metrics(states, layout.group, layout.n_groups, layout.course)
    return SimulationResult(
        scenario=scenario,
        seeds=seeds,
        times=np.array(times),
        states=states,
        group=layout.group,
        series=series,
        min_separation=tracker.min_separation,
        min_separation_between=tracker.min_between,
        collisions=tracker.events,
        collisions_within=tracker.events_within,
        collisions_between=tracker.events_between,
        safety=tracker.safety(N * (N - 1) // 2),
        collision_pairs=tracker.pairs_per_run(),
        overrides=tracker.overrides.copy(),
        backend=name,
    )
