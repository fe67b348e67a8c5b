"""Angle helpers: the one wrap, direction angles of offset vectors, circular means."""

from __future__ import annotations

from typing import overload

import numpy as np

TWO_PI = 2.0 * np.pi


@overload
def wrap(angle: float) -> float: ...
@overload
def wrap(angle: np.ndarray) -> np.ndarray: ...
def wrap(angle: np.ndarray | float) -> np.ndarray | float:
    """Wrap angles to (-pi, pi]: ``pi - ((pi - a) mod 2 pi)``, exact at both ends (arrays, or a
    float as a NumPy float)."""
    return np.pi - np.remainder(np.pi - angle, TWO_PI)


def arctan_azimuth(dx: np.ndarray, dy: np.ndarray) -> np.ndarray:
    """The printed azimuth ``arctan(dy/dx)`` of (12): in (-pi/2, pi/2], the quadrant lost;
    ``+-pi/2`` on the y axis (by the sign of ``dy``) and 0 at the origin."""
    dx, dy = np.asarray(dx, float), np.asarray(dy, float)
    safe = np.where(dx != 0, dx, 1.0)
    return np.where(dx != 0, np.arctan(dy / safe), np.sign(dy) * (0.5 * np.pi))


def azimuth(dx: np.ndarray, dy: np.ndarray, reading: str = "atan2") -> np.ndarray:
    """Azimuth of offsets ``(dx, dy)``: ``atan2`` (quadrant-correct) or the printed
    ``arctan`` of the ratio (:func:`arctan_azimuth`)."""
    return np.arctan2(dy, dx) if reading == "atan2" else arctan_azimuth(dx, dy)


def direction_angles(dx: np.ndarray, dy: np.ndarray, dz: np.ndarray, reading: str = "atan2"
                     ) -> tuple[np.ndarray, ...]:
    """Azimuth (:func:`azimuth`) and elevation of offset vectors, (12)-(13); the elevation's
    denominator is never negative, so atan2 and arctan agree on it."""
    return azimuth(dx, dy, reading), np.arctan2(dz, np.hypot(dx, dy))


def circular_mean(sin_sum: np.ndarray, cos_sum: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    """Direction of a sum of unit vectors; ``fallback`` where the sum vanishes."""
    degenerate = np.hypot(sin_sum, cos_sum) < 1e-12
    return np.where(degenerate, fallback, np.arctan2(sin_sum, cos_sum))
