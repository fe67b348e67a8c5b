"""The NumPy backend: the readable reference kernel behind :func:`~swarmstab.stability.simulate`.

A backend holds the batch's state between recorded frames and advances it by a number of
steps (:meth:`NumpyBackend.advance`), given the perceived-position noise and following keys of
those steps (drawn by the driver from the counter-based streams of
:mod:`swarmstab.stability.streams`). At every step it reports, before integrating, the per-run
minimum distances (exact all-pairs values, whatever the neighbour search) and the contacts
(pairs within the collision radius) to the shared
:class:`~swarmstab.stability.metrics.CollisionTracker`.
"""

from __future__ import annotations

import numpy as np

from swarmstab.stability.metrics import CollisionTracker, exact_minima
from swarmstab.stability.scenario import Scenario
from swarmstab.stability.swarm import SwarmModel


class NumpyBackend:
    """Per-step loop over the vectorised :class:`~swarmstab.stability.swarm.SwarmModel`.

    Parameters
    ----------
    scenario, X0
        The case and the initial states ``(B * N, 5)``.
    tracker
        Where each step's minima and contacts go.
    """

    name = "numpy"

    def __init__(self, scenario: Scenario, X0: np.ndarray, runs: int,
                 tracker: CollisionTracker) -> None:
        self.sc = scenario
        self.model = SwarmModel(scenario, runs)
        self.X = np.array(X0, dtype=float, copy=True)
        self.tracker = tracker
        self.psi_ref = self.X[:, 3].copy()
        self.theta_ref = self.X[:, 4].copy()
        self.engaged = np.zeros(self.model.M, dtype=bool)

    def _track(self, I: np.ndarray, J: np.ndarray, same: np.ndarray) -> None:
        """Minima and contacts at the step start, from the true positions."""
        m = self.model
        P = self.X[:, :3]
        D = P[J] - P[I]
        dist = np.sqrt(D[:, 0] * D[:, 0] + D[:, 1] * D[:, 1] + D[:, 2] * D[:, 2])
        sep = np.full(m.B, np.inf)
        between = np.full(m.B, np.inf)
        if len(dist):
            np.minimum.at(sep, I // m.N, dist)
            np.minimum.at(between, I[~same] // m.N, dist[~same])
        if m.kdtree:  # pairs beyond rho may be missing from the list: exact fallback
            for b in np.nonzero((sep > self.sc.rho) | (between > self.sc.rho))[0]:
                lo = b * m.N
                exact = exact_minima(P[lo:lo + m.N], m.layout.group)
                sep[b], between[b] = min(sep[b], exact[0]), min(between[b], exact[1])
        self.tracker.record_minima(sep, between)
        hit = (dist < self.sc.collision_radius) & (I < J)
        self.tracker.record_contacts(np.unique(I[hit] * m.M + J[hit]))

    def advance(self, step0: int, noise: np.ndarray, keys: np.ndarray) -> None:
        """Advance ``len(keys)`` steps from step ``step0``; ``noise`` is ``(steps, M, 3)``
        (or ``None`` without noise), ``keys`` ``(steps, M)``."""
        m = self.model
        zero = np.zeros((m.M, 3))
        for k in range(len(keys)):
            eps = zero if noise is None else noise[k]
            self.psi_ref = np.where(self.engaged, self.psi_ref, self.X[:, 3])
            self.theta_ref = np.where(self.engaged, self.theta_ref, self.X[:, 4])
            ctx = m.context(self.X, step0 + k, eps, keys[k], self.psi_ref, self.theta_ref)
            self._track(ctx.pairs.I, ctx.pairs.J, ctx.pairs.same)
            self.X = m.step(self.X, ctx)
            self.engaged = ctx.diagnostics["alien"]
            if "override" in ctx.diagnostics:
                self.tracker.record_overrides(
                    np.bincount(m.run[ctx.diagnostics["override"]], minlength=m.B))


__all__ = ["NumpyBackend"]
