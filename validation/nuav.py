"""Experiment 4: linear stability of the full n-UAV system about its circular motion.

In a frame rotating at the derived turn rate ``omega = k pi/(2V)`` about the swarm centroid,
the regular-polygon motion is an equilibrium of ``f_rot(x) = f(x) - omega G(x)``, where ``f``
are the simulator's inertial rates (cohesion alone) and ``G`` the generator of rotations
(``(-y, x, 0)`` on positions, ``1`` on headings). Its Jacobian (central differences of the
simulator's rates) has 5n eigenvalues. Neutral ones have a physical meaning:

* 0: the phase of the rotation (rotate the whole polygon);
* 0: a common altitude shift;
* +- i omega: a translation of the circle in the plane (a fixed offset rotates in this frame);
* further zeros for n >= 4: reshaping the polygon while its centroid stays at the centre
  (every arrangement on the circle with that centroid is an equilibrium: n phases less the
  two constraints ``sum exp(i phi_j) = 0``, so ``n - 2`` zeros with the phase, and ``n - 1``
  with the altitude shift, for n >= 3; for n = 2 the constraint is degenerate and there are
  two).

The paper claims (section 4.2) that the n-UAV case reduces to the two-UAV analysis; the
experiment reports whether the two-UAV eigenvalues appear in the n-UAV spectrum.
"""

from __future__ import annotations

import numpy as np

from swarmstab.derivations import symbols as sym
from swarmstab.derivations.nuav import derive_steady_circle
from swarmstab.stability import compiled
from swarmstab.stability.swarm import StepContext, SwarmModel
from swarmstab.validation.pair import cohesion_scenario
from swarmstab.validation.runner import Row, Task

NEUTRAL = 1e-7  # |lambda| (1/s) below which an eigenvalue counts as zero


#: Columns of ``swarmstab validate nuav`` as text: (header with unit, row key).
TEXT_COLUMNS = (("n", "n"), ("V (m/s)", "speed"), ("k", "gain"), ("turn rate (rad/s)",
                "turn_rate"), ("zero modes", "zero_modes"),
                ("translation modes", "translation_modes"),
                ("max Re, other modes (1/s)", "max_real_nonneutral"),
                ("contains the two-UAV spectrum", "contains_two_uav_spectrum"))


def polygon_state(n_uavs: int, radius: float) -> np.ndarray:
    """Regular polygon about the origin, counter-clockwise tangent headings, level."""
    phase = 2 * np.pi * np.arange(n_uavs) / n_uavs
    return np.column_stack([radius * np.cos(phase), radius * np.sin(phase), np.zeros(n_uavs),
                            phase + np.pi / 2, np.zeros(n_uavs)])


def rotating_jacobian(n_uavs: int, V: float, gain: float, h: float = 1e-6
                      ) -> tuple[np.ndarray, float, float]:
    """Jacobian of the rotating-frame rates at the polygon; also the equilibrium residual."""
    sc = derive_steady_circle()
    r = float(sc.circle_radius.subs({sym.V: V, sym.k: gain}))
    omega = float(sc.turn_rate.subs({sym.V: V, sym.k: gain}))
    m = SwarmModel(cohesion_scenario(n_uavs, V, gain, dims=3), 1)

    X0 = polygon_state(n_uavs, r)
    noise = np.zeros((m.M, 3))
    ctx = StepContext(m.pairs_for_step(X0, noise), noise, np.zeros(m.M, dtype=np.uint64),
                      X0[:, 3], X0[:, 4])

    def f_rot(x: np.ndarray) -> np.ndarray:
        X = x.reshape(m.M, 5)
        G = np.column_stack([-X[:, 1], X[:, 0], np.zeros(m.M), np.ones(m.M), np.zeros(m.M)])
        return (m.rates(X, ctx) - omega * G).ravel()

    x0 = X0.ravel()
    residual = float(np.max(np.abs(f_rot(x0))))
    J = np.empty((x0.size, x0.size))
    for j in range(x0.size):
        e = np.zeros_like(x0)
        e[j] = h * max(1.0, abs(x0[j]))
        J[:, j] = (f_rot(x0 + e) - f_rot(x0 - e)) / (2 * e[j])
    return J, omega, residual


def run_case(n_uavs: int, V: float, gain: float) -> list[Row]:
    """Spectrum of the n-UAV rotating-frame linearisation, classified."""
    J, omega, residual = rotating_jacobian(n_uavs, V, gain)
    ev = np.linalg.eigvals(J)
    scale = gain / V
    zero = np.abs(ev) < NEUTRAL * max(1.0, scale) * 1e3
    translation = (np.abs(ev.real) < 1e-6 * scale) & (np.abs(np.abs(ev.imag) - omega)
                                                      < 1e-6 * omega)
    neutral = zero | translation
    two = compiled.closed_form_eigenvalues()(V, gain)
    contains_two = all(np.min(np.abs(ev - lam)) < 1e-5 * scale for lam in two)
    extra = [e for e in ev[~neutral] if np.min(np.abs(two - e)) > 1e-5 * scale]
    ev_sorted = ev[np.lexsort((ev.imag, ev.real))]
    return [{
        "n": n_uavs, "speed": V, "gain": gain, "turn_rate": omega,
        "equilibrium_residual": residual,
        "eigenvalues": [[float(e.real), float(e.imag)] for e in ev_sorted],
        "zero_modes": int(zero.sum()), "translation_modes": int(translation.sum()),
        "max_real_nonneutral": float(np.max(ev.real[~neutral])) if np.any(~neutral) else None,
        "contains_two_uav_spectrum": bool(contains_two),
        "expected_zero_modes": n_uavs - 1 if n_uavs >= 3 else 2,
        "extra_eigenvalues": sorted({(round(float(e.real), 6), round(abs(float(e.imag)), 6))
                                     for e in extra}),
    }]


def tasks(quick: bool = False, V: float = 20.0, gain: float = 1.0) -> list[Task]:
    """n = 2..6 (quick: 2..4)."""
    ns = range(2, 5) if quick else range(2, 7)
    return [Task(f"n={m},V={V:g},k={gain:g}", run_case, dict(n_uavs=m, V=V, gain=gain))
            for m in ns]
