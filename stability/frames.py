"""Coordinate conversions of simulator output."""

from __future__ import annotations

import numpy as np

from swarmstab.stability.angles import wrap


def relative_coordinates(s1: np.ndarray, s2: np.ndarray) -> np.ndarray:
    """The relative state ``(R, delta_psi_1, delta_psi_2, theta, theta_1, theta_2)`` of two
    inertial state arrays ``(..., 5)``, on the chart of the derivation
    (``delta_psi_1`` in (-pi, pi], ``delta_psi_2`` in [0, 2 pi))."""
    d = s2[..., :3] - s1[..., :3]
    rho = np.hypot(d[..., 0], d[..., 1])
    az = np.arctan2(d[..., 1], d[..., 0])
    return np.stack([np.sqrt(rho**2 + d[..., 2] ** 2), wrap(s1[..., 3] - az),
                     np.mod(s2[..., 3] - az, 2 * np.pi), np.arctan2(d[..., 2], rho),
                     s1[..., 4], s2[..., 4]], axis=-1)


def inertial_pair(x: np.ndarray) -> np.ndarray:
    """Two inertial states with relative state ``x``: UAV 1 at the origin, LOS azimuth 0."""
    R, d1, d2, th, t1, t2 = x
    return np.array([[0.0, 0.0, 0.0, d1, t1],
                     [R * np.cos(th), 0.0, R * np.sin(th), d2, t2]])
