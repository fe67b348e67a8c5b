"""Small builders for simulator tests."""

from __future__ import annotations

import numpy as np

from swarmstab.stability.scenario import Group, Scenario, Weights
from swarmstab.stability.swarm import StepContext, SwarmModel


def one_group(size: int = 3, dims: int = 3, **kw) -> Scenario:
    defaults = dict(name="t", dims=dims, groups=(Group(name="A", size=size),),
                    weights=Weights(w_c=0.5, w_f=0.0, w_h=0.7, w_d=0.5, w_a=0.0))
    defaults.update(kw)
    return Scenario(**defaults)


def context(m: SwarmModel, X: np.ndarray, keys: np.ndarray | None = None,
            noise: np.ndarray | None = None) -> StepContext:
    noise = np.zeros((m.M, 3)) if noise is None else noise
    keys = np.arange(m.M, dtype=np.uint64) * np.uint64(7919) if keys is None else keys
    return m.context(X, 0, noise, keys, X[:, 3].copy(), X[:, 4].copy())


def commands(sc: Scenario, X: np.ndarray, home: np.ndarray | None = None):
    """eta_H, eta_V of one run whose states are the rows of ``X``."""
    m = SwarmModel(sc, 1)
    if home is not None:
        m.home = np.ascontiguousarray(np.asarray(home, float).T)
    return m.commands(np.asarray(X, float), context(m, np.asarray(X, float)))
