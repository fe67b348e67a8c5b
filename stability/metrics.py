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
    """Per-step collision bookkeeping of a batch, fed by any backend.

    Each step a backend reports the per-run minimum pair distance (all pairs, and pairs of
    different groups) and the *contacts*: keys ``I * M + J`` (flat UAV indices, ``I < J``) of
    the pairs closer than the collision radius. A collision event is a pair entering the
    radius; events are split into pairs of the same group and pairs of different groups.
    """

    def __init__(self, runs: int, n: int, radius: float, group: np.ndarray) -> None:
        self.runs, self.n, self.radius = runs, n, radius
        self.size = runs * n
        self.group = np.asarray(group)  # (M,) group index of each flat UAV
        self.events_within = np.zeros(runs, dtype=np.int64)
        self.events_between = np.zeros(runs, dtype=np.int64)
        self.ever: np.ndarray = np.zeros(0, dtype=np.int64)
        self._current: np.ndarray = np.zeros(0, dtype=np.int64)
        self.min_separation = np.full(runs, np.inf)
        self.min_between = np.full(runs, np.inf)
        #: per run, the UAV-steps at which the safety filter changed the rules' command
        self.overrides = np.zeros(runs, dtype=np.int64)

    def record_overrides(self, counts: np.ndarray) -> None:
        """Add per-run counts of UAV-steps whose command the safety filter changed."""
        self.overrides += np.asarray(counts, dtype=np.int64)

    def record_minima(self, min_sep: np.ndarray, min_between: np.ndarray) -> None:
        """Merge per-run minima of one or more steps."""
        np.minimum(self.min_separation, min_sep, out=self.min_separation)
        np.minimum(self.min_between, min_between, out=self.min_between)

    def record_contacts(self, keys: np.ndarray) -> None:
        """One step's contacts (sorted unique keys ``I * M + J``, ``I < J``)."""
        fresh = keys[~np.isin(keys, self._current, assume_unique=True)]
        if len(fresh):
            I = fresh // self.size
            J = fresh % self.size
            same = self.group[I] == self.group[J]
            run = I // self.n
            np.add.at(self.events_within, run[same], 1)
            np.add.at(self.events_between, run[~same], 1)
            self.ever = np.union1d(self.ever, fresh)
        self._current = keys

    def update(self, I: np.ndarray, J: np.ndarray, dist: np.ndarray, same: np.ndarray) -> None:
        """Record one step from directed pairs ``I -> J`` with true distances ``dist`` that
        include every pair of the batch (all pairs, or every pair within the collision radius
        and the exact minima)."""
        min_sep = np.full(self.runs, np.inf)
        min_between = np.full(self.runs, np.inf)
        if len(dist):
            np.minimum.at(min_sep, I // self.n, dist)
            np.minimum.at(min_between, I[~same] // self.n, dist[~same])
        self.record_minima(min_sep, min_between)
        hit = (dist < self.radius) & (I < J)
        self.record_contacts(np.unique(I[hit] * self.size + J[hit]))

    def pairs_per_run(self) -> tuple[np.ndarray, ...]:
        """Pairs ``(i, j)`` (indices within the run, ``i < j``) ever in collision, per run."""
        I, J = self.ever // self.size, self.ever % self.size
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
        collided = np.bincount(self.ever // self.size // self.n, minlength=self.runs)
        return 1.0 - collided / pairs_per_run


def exact_minima(P: np.ndarray, group: np.ndarray) -> tuple[float, float]:
    """All-pairs minimum distance and minimum between groups of one run's positions
    ``(N, 3)``, by k-d tree queries (the fallback of a search that saw no close pair)."""
    n = len(P)
    if n < 2:
        return np.inf, np.inf
    dd, _ = cKDTree(P).query(P, k=2)
    sep = float(dd[:, 1].min())
    between = np.inf
    for g in np.unique(group):
        m = group == g
        if m.all():
            break
        d, _ = cKDTree(P[~m]).query(P[m], k=1)
        between = min(between, float(d.min()))
    return sep, between
