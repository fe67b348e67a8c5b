"""Angle helpers: the one wrap, direction angles of offset vectors, circular means."""

from __future__ import annotations

import numpy as np

TWO_PI = 2.0 * np.pi


def wrap(angle: np.ndarray) -> np.ndarray:
    """Wrap angles to (-pi, pi]: ``pi - ((pi - a) mod 2 pi)``, exact at both ends."""
    return np.pi - np.remainder(np.pi - angle, TWO_PI)


def direction_angles(dx: np.ndarray, dy: np.ndarray, dz: np.ndarray) -> tuple[np.ndarray, ...]:
    """Azimuth and elevation of offset vectors, the quadrant-correct (12)-(13) (atan2)."""
    return np.arctan2(dy, dx), np.arctan2(dz, np.hypot(dx, dy))


def circular_mean(sin_sum: np.ndarray, cos_sum: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    """Direction of a sum of unit vectors; ``fallback`` where the sum vanishes."""
    degenerate = np.hypot(sin_sum, cos_sum) < 1e-12
    return np.where(degenerate, fallback, np.arctan2(sin_sum, cos_sum))
