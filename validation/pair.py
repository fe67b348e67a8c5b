"""Two UAVs under cohesion alone in the inertial simulator: the setting of section 4.1."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from swarmstab.stability.frames import inertial_pair, relative_coordinates
from swarmstab.stability.scenario import Group, Scenario, Weights
from swarmstab.stability.simulate import simulate


def cohesion_scenario(n: int, V: float, k: float, dims: int = 3, w_c: float = 1.0,
                      eta_max: float | None = None, dt: float = 0.1,
                      horizon: float = 100.0) -> Scenario:
    """``n`` UAVs, one group, cohesion only, every UAV in range of every other.

    No load-factor limit unless ``eta_max`` is given (then on both axes); pitch limit 85 deg.
    ``d_min`` is irrelevant (no dispersion, cohesion over every neighbour).
    """
    limit = 1e6 if eta_max is None else eta_max  # 1e6 m/s^2: never reached, k pi ~ 3
    return Scenario(
        name=f"cohesion-n{n}", dims=dims, V=V, k=k, rho=1e7, d_min=1e-3,
        groups=(Group(name="A", size=n),), cohesion_zone="all",
        weights=Weights(w_c=w_c, w_f=0.0, w_h=0.0, w_d=0.0, w_a=0.0, w_av=0.0),
        eta_H_max=limit, eta_V_max=limit, theta_max_deg=85.0, dt=dt, horizon=horizon,
    )


def integrate(sc: Scenario, X0: np.ndarray, sample_every: int,
              backend: str = "auto") -> tuple[np.ndarray, np.ndarray]:
    """Integrate one run of ``sc`` from the inertial states ``X0`` (N, 5) with the simulator's
    driver; return the sample times and states ``(T, N, 5)`` every ``sample_every`` steps."""
    result = simulate(replace(sc, record_every=sample_every), seeds=[sc.seed], X0=X0,
                      backend=backend)
    return result.times, result.states[0]


def pair_relative_trajectory(x0: np.ndarray, V: float, k: float, dt: float, horizon: float,
                             sample: float) -> tuple[np.ndarray, np.ndarray]:
    """Simulate two inertial UAVs started at relative state ``x0``; return times and the
    relative trajectory ``(T, 6)``."""
    sc = cohesion_scenario(2, V, k, dt=dt, horizon=horizon)
    every = max(1, round(sample / dt))
    t, S = integrate(sc, inertial_pair(np.asarray(x0, float)), every)
    return t, relative_coordinates(S[:, 0], S[:, 1])
