"""Run a scenario (or a batch of seeded runs of it) and collect trajectories and metrics."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from swarmstab.derivations.errors import InputError
from swarmstab.stability.budget import check_memory, estimate_memory
from swarmstab.stability.checks import check_integer
from swarmstab.stability.metrics import CollisionTracker, frame_metrics
from swarmstab.stability.neighbours import count_pairs
from swarmstab.stability.scenario import Scenario
from swarmstab.stability.streams import RunStreams
from swarmstab.stability.swarm import StepContext, SwarmModel, initial_state

Progress = Callable[[int, int], None]


@dataclass(frozen=True)
class SimulationResult:
    """Trajectories and metrics of a batch of runs of one scenario.

    Attributes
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
    min_separation, min_separation_between, collisions, collisions_within,
    collisions_between, safety
        Per-run values from the per-step pair distances (events: a pair entering the
        collision radius).
    collision_pairs
        Per run, the pairs ``(i, j)`` (UAV indices, ``i < j``) ever within the collision
        radius.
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

    def collided_uavs(self, run: int = 0) -> dict[str, object]:
        """UAVs that came within the collision radius, from the pairs ever in collision.

        Returns ``within`` (per group: how many of its UAVs came within the radius of another
        UAV of the same group), ``within_pairs`` (pairs per group), ``between`` (per group: how
        many of its UAVs came within the radius of a UAV of another group) and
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

        A value that does not exist is ``None`` and ``missing`` says why (a group of one UAV
        has no within-group distance; one group has no between-group distance).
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
            "missing": missing,
        }


def simulate(scenario: Scenario, seeds: Sequence[int] | None = None,
             progress: Progress | None = None, record: bool = True) -> SimulationResult:
    """Integrate ``scenario`` for each seed (default: the scenario's own seed) as one batch.

    The same seed gives the same bytes whether run alone or inside a batch.
    """
    seeds = tuple(int(s) for s in (seeds if seeds is not None else [scenario.seed]))
    if not seeds:
        raise InputError("simulate needs at least one seed")
    for s in seeds:
        check_integer("seed", s, "seed")
    model = SwarmModel(scenario, len(seeds))
    n_frames = (scenario.steps // scenario.record_every + 2) if record else 2
    what = f"simulating {scenario.name} ({len(seeds)} runs of {model.N} UAVs)"
    if not model.kdtree:
        check_memory(estimate_memory(model.B, model.N, n_frames, model.B * model.N
                                     * (model.N - 1)), what)
    else:
        check_memory(estimate_memory(model.B, model.N, n_frames, 0), what)
    streams = RunStreams(list(seeds), model.N)
    X = np.concatenate([initial_state(scenario, g) for g in streams.init])
    if model.kdtree:  # the pair count of a large swarm is known once it is placed
        check_memory(estimate_memory(model.B, model.N, n_frames, 1.5 * count_pairs(
            X[:, :3].reshape(model.B, model.N, 3), scenario.rho)), what)
    tracker = CollisionTracker(model.B, model.N, scenario.collision_radius)
    steps, dt = scenario.steps, scenario.dt
    frames, times = [X.copy()], [0.0]
    keys = np.zeros(model.M, dtype=np.uint64)
    epoch = -1
    psi_ref, theta_ref = X[:, 3].copy(), X[:, 4].copy()
    engaged = np.zeros(model.M, dtype=bool)
    zero_noise = np.zeros((model.M, 3))
    for s in range(steps):
        t = s * dt
        if scenario.sigma > 0:
            noise = streams.noise().reshape(model.M, 3) * scenario.sigma
            if scenario.dims == 2:
                noise[:, 2] = 0.0
        else:
            noise = zero_noise
        e = int(np.floor(t / scenario.redraw_interval + 1e-9))
        if e != epoch:
            keys, epoch = streams.follow_keys().reshape(model.M), e
        pairs = model.pairs_for_step(X, noise, s)
        I, J = pairs.I, pairs.J
        D = X[J, :3] - X[I, :3]
        tracker.update(I, J, np.sqrt(np.einsum("ij,ij->i", D, D)), pairs.same)
        psi_ref = np.where(engaged, psi_ref, X[:, 3])
        theta_ref = np.where(engaged, theta_ref, X[:, 4])
        ctx = StepContext(pairs, noise, keys, psi_ref, theta_ref)
        X = model.step(X, ctx)
        engaged = ctx.diagnostics["alien"]
        if record and ((s + 1) % scenario.record_every == 0 or s + 1 == steps):
            frames.append(X.copy())
            times.append((s + 1) * dt)
        if progress is not None:
            progress(s + 1, steps)
    states = np.stack([f.reshape(model.B, model.N, 5) for f in frames], axis=1)
    lay = model.layout
    series = frame_metrics(states, lay.group, lay.n_groups, lay.course)
    n_pairs = model.N * (model.N - 1) // 2
    return SimulationResult(
        scenario=scenario,
        seeds=seeds,
        times=np.array(times),
        states=states,
        group=lay.group,
        series=series,
        min_separation=tracker.min_separation,
        min_separation_between=tracker.min_between,
        collisions=tracker.events,
        collisions_within=tracker.events_within,
        collisions_between=tracker.events_between,
        safety=tracker.safety(n_pairs),
        collision_pairs=tracker.pairs_per_run(),
    )
