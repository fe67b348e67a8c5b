"""The one fixed-step integrator of the simulator: classical RK4.

``rk4_step(f, X, dt)`` is shared by both uses: the faithful ODE (``f`` evaluates the rules at
every stage) and the ``sampled`` mode (``f`` holds the step-start commands). The compiled
kernel performs the same arithmetic in the same order.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np


def rk4_step(f: Callable[[np.ndarray], np.ndarray], X: np.ndarray, dt: float) -> np.ndarray:
    """``X + dt/6 (k1 + 2 k2 + 2 k3 + k4)`` with the four stages of classical RK4."""
    k1 = f(X)
    k2 = f(X + 0.5 * dt * k1)
    k3 = f(X + 0.5 * dt * k2)
    k4 = f(X + dt * k3)
    return X + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


__all__ = ["rk4_step"]
