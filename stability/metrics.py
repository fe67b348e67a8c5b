"""Swarm metrics as time series and summaries (sections 5.1-5.3 and SwarmLab's order/safety).

* ``d_min_within`` (per group) and ``d_min_between``: the paper's D_min;
* ``c_max`` (per group): the largest distance of a UAV from its group centroid;
* ``flock_size`` (per group): the mean distance of its UAVs from the group centroid;
* ``heading_deviation``/``pitch_deviation`` (per group): mean |angle - original course|;
* ``order`` (per group): |mean unit velocity| (1 = aligned);
* from the per-step pair distances: ``min_separation`` over the run, ``collisions`` (events:
  a pair entering the collision radius) and ``safety`` (fraction of pairs never in collision).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from swarmstab.stability.angles import wrap

DENSE_METRICS_LIMIT = 1500


def _min_distances(P: np.ndarray, group: np.ndarray, n_groups: int) -> tuple[np.ndarray, float]:
    """Minimum pair distance within each group and between groups for one frame (N, 3)."""
    within = np.full(n_groups, np.inf)
    between = np.inf
    if len(P) <= DENSE_METRICS_LIMIT:
        d = np.linalg.norm(P[:, None, :] - P[None, :, :], axis=-1)
        np.fill_diagonal(d, np.inf)
        same = group[:, None] == group[None, :]
        for g in range(n_groups):
            m = group == g
            if m.sum() > 1:
                within[g] = d[np.ix_(m, m)].min()
        if n_groups > 1:
            between = float(np.where(same, np.inf, d).min())
        return within, between
    for g in range(n_groups):
        m = group == g
        if m.sum() > 1:
            dd, _ = cKDTree(P[m]).query(P[m], k=2)
            within[g] = dd[:, 1].min()
        if n_groups > 1:
            dd, _ = cKDTree(P[~m]).query(P[m], k=1)
            between = min(between, float(dd.min()))
    return within, between


def frame_metrics(states: np.ndarray, group: np.ndarray, n_groups: int,
                  course: np.ndarray) -> dict[str, np.ndarray]:
    """Time series over recorded frames for a batch: ``states`` is ``(B, F, N, 5)``.

    Returns arrays ``(B, F, G)`` for per-group series and ``(B, F)`` for ``d_min_between``.
    """
    B, F = states.shape[:2]
    out = {name: np.zeros((B, F, n_groups)) for name in
           ("d_min_within", "c_max", "flock_size", "heading_deviation", "pitch_deviation",
            "order")}
    out["d_min_between"] = np.zeros((B, F))
    members = [group == g for g in range(n_groups)]
    for g, m in enumerate(members):
        P = states[:, :, m, :3]
        c = P.mean(axis=2, keepdims=True)
        r = np.linalg.norm(P - c, axis=-1)
        out["c_max"][..., g] = r.max(axis=-1)
        out["flock_size"][..., g] = r.mean(axis=-1)
        psi, theta = states[:, :, m, 3], states[:, :, m, 4]
        out["heading_deviation"][..., g] = np.abs(wrap(psi - course[m, 0])).mean(axis=-1)
        out["pitch_deviation"][..., g] = np.abs(theta - course[m, 1]).mean(axis=-1)
        u = np.stack([np.cos(theta) * np.cos(psi), np.cos(theta) * np.sin(psi), np.sin(theta)],
                     axis=-1)
        out["order"][..., g] = np.linalg.norm(u.mean(axis=2), axis=-1)
    for b in range(B):
        for f in range(F):
            w, btw = _min_distances(states[b, f, :, :3], group, n_groups)
            out["d_min_within"][b, f] = w
            out["d_min_between"][b, f] = btw
    return out


class CollisionTracker:
    """Per-step collision bookkeeping from the true pair distances of each step.

    A collision event is a pair entering the collision radius; events are split into pairs of
    the same group and pairs of different groups.
    """

    def __init__(self, runs: int, n: int, radius: float) -> None:
        self.runs, self.n, self.radius = runs, n, radius
        self.events_within = np.zeros(runs, dtype=np.int64)
        self.events_between = np.zeros(runs, dtype=np.int64)
        self.ever: np.ndarray = np.zeros(0, dtype=np.int64)
        self._current: np.ndarray = np.zeros(0, dtype=np.int64)
        self.min_separation = np.full(runs, np.inf)
        self.min_between = np.full(runs, np.inf)

    def update(self, I: np.ndarray, J: np.ndarray, dist: np.ndarray, same: np.ndarray) -> None:
        """Record one step; ``I -> J`` are flat directed pairs with true distances ``dist``."""
        if len(dist):
            np.minimum.at(self.min_separation, I // self.n, dist)
            np.minimum.at(self.min_between, I[~same] // self.n, dist[~same])
        hit = (dist < self.radius) & (I < J)
        size = self.runs * self.n
        keys = I[hit] * size + J[hit]
        fresh = ~np.isin(keys, self._current)
        run = I[hit][fresh] // self.n
        np.add.at(self.events_within, run[same[hit][fresh]], 1)
        np.add.at(self.events_between, run[~same[hit][fresh]], 1)
        self._current = np.unique(keys)
        self.ever = np.union1d(self.ever, self._current)

    def pairs_per_run(self) -> tuple[np.ndarray, ...]:
        """Pairs ``(i, j)`` (indices within the run, ``i < j``) ever in collision, per run."""
        size = self.runs * self.n
        I, J = self.ever // size, self.ever % size
        run = I // self.n
        return tuple(np.column_stack([I[run == b] - b * self.n, J[run == b] - b * self.n])
                     for b in range(self.runs))

    @property
    def events(self) -> np.ndarray:
        """All collision events per run."""
        return self.events_within + self.events_between

    def safety(self, pairs_per_run: int) -> np.ndarray:
        """Fraction of each run's pairs never in collision."""
        if pairs_per_run == 0:
            return np.ones(self.runs)
        collided = np.bincount(self.ever // (self.runs * self.n) // self.n, minlength=self.runs)
        return 1.0 - collided / pairs_per_run
