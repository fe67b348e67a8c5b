"""Hand-written NumPy reference implementations, used ONLY as test oracles.

They re-implement the paper's inertial kinematics (1)-(5), the cohesion pursuit law (6)-(9),
(12)-(13), and the LOS geometry, independently of the SymPy derivation, so that the tests can
hold the derivation against something it was not produced from.
"""

from __future__ import annotations

import numpy as np


def wrap(angle: np.ndarray | float) -> np.ndarray | float:
    """Wrap to (-pi, pi]."""
    a = np.mod(np.asarray(angle) + np.pi, 2 * np.pi) - np.pi
    return np.where(a == -np.pi, np.pi, a)


def los(p_from: np.ndarray, p_to: np.ndarray) -> tuple[float, float, float]:
    """Range, azimuth and elevation of ``p_to - p_from``."""
    d = np.asarray(p_to, float) - np.asarray(p_from, float)
    rho = np.hypot(d[0], d[1])
    return float(np.linalg.norm(d)), float(np.arctan2(d[1], d[0])), float(np.arctan2(d[2], rho))


def velocity(psi: float, theta: float, V: float) -> np.ndarray:
    """Equations (1)-(3)."""
    return V * np.array([np.cos(theta) * np.cos(psi), np.cos(theta) * np.sin(psi), np.sin(theta)])


def pursuit_rates(state: np.ndarray, target: np.ndarray, V: float, k: float) -> np.ndarray:
    """Rates of (x, y, z, psi, theta) of a UAV pursuing the point ``target``."""
    psi, theta = state[3], state[4]
    _, az, el = los(state[:3], target)
    eta_H = k * wrap(az - psi)
    eta_V = k * (el - theta)
    return np.concatenate([velocity(psi, theta, V), [eta_H / (V * np.cos(theta)), eta_V / V]])


def swarm_cohesion_rates(states: np.ndarray, V: float, k: float) -> np.ndarray:
    """Every UAV pursues the centroid of all the others; ``states`` has shape (n, 5)."""
    n = len(states)
    out = np.empty_like(states)
    total = states[:, :3].sum(axis=0)
    for i in range(n):
        target = (total - states[i, :3]) / (n - 1)
        out[i] = pursuit_rates(states[i], target, V, k)
    return out


def relative_coordinates(s1: np.ndarray, s2: np.ndarray) -> np.ndarray:
    """(R, delta_psi_1, delta_psi_2, theta, theta_1, theta_2) of two inertial states.

    ``delta_psi_1`` is wrapped to (-pi, pi] and ``delta_psi_2`` to [0, 2 pi): the chart of
    the derivation.
    """
    R, az, el = los(s1[:3], s2[:3])
    d1 = float(wrap(s1[3] - az))
    d2 = float(np.mod(s2[3] - az, 2 * np.pi))
    return np.array([R, d1, d2, el, s1[4], s2[4]])
