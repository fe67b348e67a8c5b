"""Experiment 2: the steady circle of n UAVs under cohesion alone, measured in the simulator.

Initial conditions (documented recipe): UAVs uniform in a disc (2D) or ball (3D) of radius
300 m about the origin, at least 20 m apart, headings uniform in (-pi, pi], level; drawn from
the run's seed. Each run lasts ``horizon`` seconds and is continued, a horizon at a time (up
to four), while it is not settled; the measurement is taken over the last ``window``
fraction of a horizon. The reported ``horizon`` is the total run length.

Measured: the circle radius about the centroid (``measured_radius``) and each UAV's own turn
radius ``V cos(theta)/|psi'|`` (``turn_radius``); under an active load-factor limit the two
differ, because the equilibrium is then a neutral family (the circles' centres drift apart
and the radius about the centroid oscillates without settling, as the derived spectrum
``0, +- i eta_max/V`` says).

Settling criterion: over the window, the circle radius (mean horizontal distance of the UAVs
from their centroid) varies by less than 1 % (max - min over mean), the altitude spread is
below 1 m and |pitch| below 1e-3 rad.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from swarmstab.derivations import paper
from swarmstab.derivations import symbols as sym
from swarmstab.derivations.nuav import derive_steady_circle
from swarmstab.stability.scenario import Group
from swarmstab.stability.streams import initial_generators
from swarmstab.stability.swarm import initial_state
from swarmstab.validation.pair import cohesion_scenario, integrate
from swarmstab.validation.runner import Row, Task

WINDOW = 0.2
MAX_EXTENSION = 4  # an unsettled run is continued, a horizon at a time, up to 4 horizons
SPREAD, SPACING = 300.0, 20.0
SETTLE_RADIUS, SETTLE_ALTITUDE, SETTLE_PITCH = 0.01, 1.0, 1e-3
MERGE_DISTANCE = 5.0
#: The outcome classes of :func:`classify`, with their definitions (the report prints them).
OUTCOMES = {
    "single circle": "settled on one circle (radius variation below 1 %, altitude spread "
                     "below 1 m, |pitch| below 0.001 rad over the last 20 % of the run), every "
                     "UAV's radius within 2 % of the mean and no two UAVs closer than 5 m",
    "merged circle": "settled on one circle, but some UAVs fly on top of each other (closer "
                     "than 5 m)",
    "several radii": "settled, but the UAVs' radii differ by more than 2 %",
    "limit cycle": "not settled: the circle radius oscillates by the same amount in both "
                   "halves of the final window (a periodic, non-circular motion)",
    "unsettled": "not settled, and the oscillation is still changing after four horizons "
                 "(a transient)",
}
#: The classes that settle on one circle, where the measured radius is compared with (61).
ON_ONE_CIRCLE = ("single circle", "merged circle")


#: Columns of ``swarmstab validate radius`` as text: (header with unit, row key).
TEXT_COLUMNS = (("n", "n"), ("dims", "dims"), ("V (m/s)", "speed"), ("k", "gain"),
                ("w_c", "weight"), ("eta_max (m/s^2)", "eta_max"), ("seed", "seed"),
                ("measured radius (m)", "measured_radius"),
                ("derived 2V^2/(k pi w_c) (m)", "predicted_radius"),
                ("rel. error", "rel_error"), ("paper (4.3) (m)", "paper_value"),
                ("outcome", "outcome"))


def predicted_radius(V: float, gain: float, weight: float, eta_max: float | None) -> float:
    """The derived circle radius (``derive_steady_circle``), load-limited where it applies."""
    sc = derive_steady_circle()
    expr = sc.weighted_circle_radius if eta_max is None else \
        sc.load_limited_circle_radius.subs(sym.k, sym.w_c * sym.k)
    values = {sym.V: V, sym.k: gain, sym.w_c: weight}
    if eta_max is not None:
        values[sym.eta_H_max] = eta_max
    return float(expr.subs(values))


def classify(window: np.ndarray) -> tuple[str, dict[str, float]]:
    """Outcome of a run from its final window of states ``(T, N, 5)``: one of
    :data:`OUTCOMES` (defined there)."""
    P = window[..., :3]
    c = P.mean(axis=1, keepdims=True)
    r = np.hypot(P[..., 0] - c[..., 0], P[..., 1] - c[..., 1])  # (T, N)
    circle = r.mean(axis=1)
    variation = float((circle.max() - circle.min()) / circle.mean())
    half = len(circle) // 2
    first, second = circle[:half], circle[half:]
    persistence = float(np.ptp(second) / max(np.ptp(first), 1e-300)) if half > 1 else 0.0
    spread_z = float(np.max(P[..., 2].max(axis=1) - P[..., 2].min(axis=1)))
    pitch = float(np.max(np.abs(window[..., 4])))
    last = P[-1]
    d = np.linalg.norm(last[:, None] - last[None], axis=-1) + np.eye(len(last)) * 1e12
    closest = float(d.min())
    radii_spread = float((r[-1].max() - r[-1].min()) / r[-1].mean())
    metrics = {"radius_variation": variation, "altitude_spread": spread_z, "max_pitch": pitch,
               "closest_pair": closest, "radii_spread": radii_spread,
               "oscillation_persistence": persistence}
    if variation > SETTLE_RADIUS or spread_z > SETTLE_ALTITUDE or pitch > SETTLE_PITCH:
        vertical_settled = spread_z <= SETTLE_ALTITUDE and pitch <= SETTLE_PITCH
        if vertical_settled and variation > SETTLE_RADIUS and persistence > 0.5:
            return "limit cycle", metrics
        return "unsettled", metrics
    if radii_spread > 0.02:
        return "several radii", metrics
    if closest < MERGE_DISTANCE:
        return "merged circle", metrics
    return "single circle", metrics


def run_case(n_uavs: int, V: float, gain: float, weight: float, eta_max: float | None,
             dims: int, seed: int, horizon: float) -> list[Row]:
    """Simulate one case and measure it against the prediction."""
    sc = cohesion_scenario(n_uavs, V, gain, dims=dims, w_c=weight, eta_max=eta_max, dt=0.1,
                           horizon=horizon)
    sc = replace(sc, groups=(Group(name="A", size=n_uavs, spread=SPREAD, min_spacing=SPACING,
                                   heading_spread_deg=180.0),))
    X0 = initial_state(sc, initial_generators([seed])[0])
    t, S = integrate(sc, X0, sample_every=10)
    total = horizon
    window = S[t >= (1 - WINDOW) * horizon]
    outcome, metrics = classify(window)
    while outcome == "unsettled" and total < MAX_EXTENSION * horizon:
        t2, S2 = integrate(sc, S[-1], sample_every=10)  # run on, one more horizon
        t, S = t2[1:] + total, S2[1:]
        total += horizon
        window = S[t >= total - WINDOW * horizon]
        outcome, metrics = classify(window)
    P = window[-1, :, :3]
    c = P.mean(axis=0)
    radius = float(np.mean(np.hypot(P[:, 0] - c[0], P[:, 1] - c[1])))
    others = (P.sum(axis=0) - P) / (n_uavs - 1)
    to_others = float(np.mean(np.linalg.norm(others - P, axis=1)))
    psi = S[-2:, :, 3]
    turn = np.abs(np.angle(np.exp(1j * (psi[1] - psi[0])))) / (t[-1] - t[-2])
    eta_h = float(np.mean(turn * V * np.cos(S[-1, :, 4])))
    turn_radius = float(np.mean(V * np.cos(S[-1, :, 4]) / np.maximum(turn, 1e-300)))
    pred = predicted_radius(V, gain, weight, eta_max)
    printed_values = {sym.V: V, sym.k: gain * weight, sym.n: n_uavs}
    printed = float(paper.STEADY_STATE_43.expr.subs(printed_values))
    return [{
        "n": n_uavs, "speed": V, "gain": gain, "weight": weight, "eta_max": eta_max,
        "dims": dims, "seed": seed, "horizon": total, "window": WINDOW,
        "measured_radius": radius, "predicted_radius": pred,
        "rel_error": abs(radius - pred) / pred,
        "turn_radius": turn_radius, "turn_rel_error": abs(turn_radius - pred) / pred,
        "measured_to_centroid_of_others": to_others,
        "predicted_to_centroid_of_others": pred * n_uavs / (n_uavs - 1),
        "paper_value": printed, "altitude_spread": metrics["altitude_spread"],
        "max_pitch": metrics["max_pitch"], "eta_H": eta_h,
        "predicted_eta_H": min(gain * weight * math.pi / 2, eta_max or math.inf),
        "c_max": float(np.max(np.linalg.norm(P - c, axis=1))),
        "outcome": outcome, "settled": outcome in ON_ONE_CIRCLE,
        "settling_criterion": f"radius variation < {SETTLE_RADIUS:g}, altitude spread < "
                              f"{SETTLE_ALTITUDE:g} m, |pitch| < {SETTLE_PITCH:g} rad over the "
                              f"last {WINDOW:.0%} of the run",
        **{k_: v for k_, v in metrics.items() if k_ not in ("altitude_spread", "max_pitch")},
    }]


def tasks(quick: bool = False, n_values: list[int] | None = None, speed: float = 20.0,
          gain: float = 1.0, seed: int = 0, horizon: float | None = None) -> list[Task]:
    """The grid: n in {2, 3, 5, 10, 20, 50} in 2D and 3D at (V, k) = (20, 1), then sweeps of
    (V, k), of the weight, and of a load-factor limit at n = 3 (3D; and n = 2 in 2D)."""
    horizon = horizon or (400.0 if quick else 900.0)
    ns = n_values or ([2, 3, 5] if quick else [2, 3, 5, 10, 20, 50])
    cases: list[tuple[int, float, float, float, float | None, int]] = [
        (m, speed, gain, 1.0, None, d) for d in (2, 3) for m in ns]
    if not quick and n_values is None:
        cases += [(3, 20.0, 2.0, 1.0, None, 3), (3, 30.0, 1.0, 1.0, None, 3),
                  (3, 20.0, 0.5, 1.0, None, 3), (3, 20.0, 1.0, 0.5, None, 3),
                  (3, 20.0, 1.0, 1.0, 1.0, 3), (2, 20.0, 1.0, 1.0, 1.0, 2)]
    return [Task(f"n={m},V={v:g},k={g:g},w={w:g},eta={e},dims={d},seed={seed}", run_case,
                 dict(n_uavs=m, V=v, gain=g, weight=w, eta_max=e, dims=d, seed=seed,
                      horizon=horizon)) for m, v, g, w, e, d in cases]
