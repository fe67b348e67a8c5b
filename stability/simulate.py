"""Run a scenario (or a batch of seeded runs of it) and collect trajectories and metrics."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from swarmstab.stability.metrics import CollisionTracker, frame_metrics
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

    def summary(self, run: int = 0) -> dict[str, object]:
        """Scalar summary of one run (JSON-ready): minima and maxima over the run."""
        s = self.series
        names = [g.name for g in self.scenario.groups]
        between = float(np.min(s["d_min_between"][run])) if len(names) > 1 else None
        return {
            "scenario": self.scenario.name,
            "seed": self.seeds[run],
            "groups": names,
            "d_min_within": [float(v) for v in np.min(s["d_min_within"][run], axis=0)],
            "d_min_between": between,
            "c_max": [float(v) for v in np.max(s["c_max"][run], axis=0)],
            "c_max_final": [float(v) for v in s["c_max"][run, -1]],
            "flock_size_final": [float(v) for v in s["flock_size"][run, -1]],
            "collisions": int(self.collisions[run]),
            "collisions_within": int(self.collisions_within[run]),
            "collisions_between": int(self.collisions_between[run]),
            "min_separation": float(self.min_separation[run]),
            "min_separation_between": float(self.min_separation_between[run])
            if len(names) > 1 else None,
            "safety": float(self.safety[run]),
            "order_mean": [float(v) for v in np.mean(s["order"][run], axis=0)],
            "heading_deviation_max_deg": [float(v) for v in
                                          np.degrees(np.max(s["heading_deviation"][run], axis=0))],
            "pitch_deviation_max_deg": [float(v) for v in
                                        np.degrees(np.max(s["pitch_deviation"][run], axis=0))],
        }


def simulate(scenario: Scenario, seeds: Sequence[int] | None = None,
             progress: Progress | None = None, record: bool = True) -> SimulationResult:
    """Integrate ``scenario`` for each seed (default: the scenario's own seed) as one batch.

    The same seed gives the same bytes whether run alone or inside a batch.
    """
    seeds = tuple(int(s) for s in (seeds if seeds is not None else [scenario.seed]))
    model = SwarmModel(scenario, len(seeds))
    streams = RunStreams(list(seeds), model.N)
    X = np.concatenate([initial_state(scenario, g) for g in streams.init])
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
    )
