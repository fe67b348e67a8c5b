"""A straightforward per-run, per-UAV Python-loop implementation of one simulator step.

It is the performance baseline of ``swarmstab bench`` and, in the tests, a second
implementation of the same rules that the vectorised simulator must reproduce. It follows
the scenario's readings (azimuth, angle means, (22), the dispersion point, the turn table of
(28)) and the norm in (26) and (31).
"""

from __future__ import annotations

import math

import numpy as np

from swarmstab.stability.angles import wrap
from swarmstab.stability.avoidance import turn_rows
from swarmstab.stability.rules import COINCIDENT, hashed_scores
from swarmstab.stability.swarm import StepContext, SwarmModel

TWO_PI = 2 * math.pi


def _azimuth(dx: float, dy: float, reading: str) -> float:
    if reading == "atan2":
        return math.atan2(dy, dx)
    if dx != 0:
        return math.atan(dy / dx)
    return math.copysign(math.pi / 2, dy) if dy != 0 else 0.0


def _angles(dx: float, dy: float, dz: float, reading: str = "atan2") -> tuple[float, float]:
    return _azimuth(dx, dy, reading), math.atan2(dz, math.hypot(dx, dy))


def _norm(v: list[float]) -> float:
    return math.sqrt(v[0] ** 2 + v[1] ** 2 + v[2] ** 2)


def _f1(heading: float, own: tuple[float, float], alien: tuple[float, float],
        reading: str) -> float:
    """f_1 of (28): the reading's rows, one by one (first match, or last for
    ``printed-last``); 0 where none matches."""
    h = heading % TWO_PI
    f1 = 0.0
    for lo, hi, lo_inc, hi_inc, coord, above, ref, value in turn_rows(reading).tolist():
        after = h > lo or (lo_inc == 1.0 and h == lo)
        before = h < hi or (hi_inc == 1.0 and h == hi)
        inside = (after and before) if lo < hi else (after or before)
        a, b = own[int(coord)], alien[int(ref)]
        if inside and ((a >= b) if above == 1.0 else (a < b)):
            f1 = value
            if reading != "printed-last":
                break
    return f1


def baseline_commands(m: SwarmModel, X: np.ndarray, ctx: StepContext, run: int,
                      uavs: range | None = None) -> list[tuple[float, float]]:
    """``(eta_H, eta_V)`` of the UAVs ``uavs`` (default all) of run ``run``, one by one."""
    sc = m.sc
    N = m.N
    base = run * N
    out = []
    wn = [sc.weights.w_c, sc.weights.w_f, sc.weights.w_h, sc.weights.w_d, sc.weights.w_a,
          sc.weights.w_av]
    aw = sc.alien_weights
    wa = [sc.ica_w_c if sc.avoidance == "ica" else aw.w_c, aw.w_f, aw.w_h, aw.w_d, aw.w_a,
          aw.w_av]
    tmax = math.radians(sc.theta_max_deg)
    for i in range(N) if uavs is None else uavs:
        gi = base + i
        px, py, pz, psi, theta = (float(v) for v in X[gi])
        nb: list[tuple[int, list[float], float]] = []
        al: list[tuple[int, list[float], float]] = []
        for j in range(N):
            if j == i:
                continue
            gj = base + j
            d = [X[gj, c] + ctx.noise[gj, c] - X[gi, c] for c in range(3)]
            dist = math.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)
            if dist > sc.rho:
                continue
            (nb if m.group[gi] == m.group[gj] else al).append((j, d, dist))

        def centroid(items: list) -> list[float]:
            return [sum(it[1][c] for it in items) / len(items) for c in range(3)]

        own = centroid(nb) if nb else [0.0, 0.0, 0.0]
        alien = bool(al) and sc.avoidance != "none"
        a_off = centroid(al) if al else [0.0, 0.0, 0.0]
        a_dist = math.sqrt(sum(v * v for v in a_off))
        if sc.avoid_reference == "original":
            pref, tref = float(ctx.psi_ref[gi]), float(ctx.theta_ref[gi])
        else:
            pref, tref = psi, theta
        w_av = 1.0 if alien and a_dist <= sc.collision_range else 0.0
        if sc.scheme == "conflict-free":
            f = len(nb) / (len(nb) + 1.0)
            ref = [own[0] * f, own[1] * f, own[2] * f]
        else:
            ref = [0.0, 0.0, 0.0]
        f1 = _f1(pref, (px + ref[0], py + ref[1]), (px + a_off[0], py + a_off[1]),
                 sc.turn_table)
        f2 = 1.0 if ref[2] >= a_off[2] else -1.0
        psi_av = wrap(pref + f1 * math.pi / 2)
        th_av = min(max(tref + f2 * math.pi / 2, -tmax), tmax) if m.vertical else 0.0
        boost = False
        if sc.avoidance == "gca" and sc.scheme == "cohesion-enhancement" and alien and nb:
            if math.hypot(own[0], own[1]) > sc.boundary_h or abs(own[2]) > sc.boundary_v:
                boost, w_av = True, 0.0
        dmin = sc.d_min
        if sc.avoidance == "ica":
            dmin = sc.d1 if (alien and a_dist <= sc.expansion_range) else sc.d2
        close = [it for it in nb if it[2] < dmin]
        W = list(wa if alien else wn)
        if boost:
            W[0] = sc.w_c_boost
        targets = []
        coh = nb if sc.cohesion_zone == "all" else [it for it in nb if it[2] >= dmin]
        az = sc.azimuth
        if coh and _norm(centroid(coh)) > COINCIDENT:
            cx_, cy_, cz_ = centroid(coh)
            targets.append((W[0], *_angles(cx_, cy_, cz_, az)))
        if nb:
            nearest = min(nb, key=lambda it: (it[2], it[0]))
            keys = np.full(len(nb), ctx.keys[gi], dtype=np.uint64)
            labels = np.array([it[0] for it in nb], dtype=np.uint64)
            scores = hashed_scores(keys, labels)
            rnd = min(zip(scores, nb, strict=True), key=lambda z: (z[0], z[1][0]))[1]
            pn, tn = _angles(nearest[1][0], nearest[1][1], nearest[1][2], az)
            pr, tr = _angles(rnd[1][0], rnd[1][1], rnd[1][2], az)
            s, c = math.sin(pn) + math.sin(pr), math.cos(pn) + math.cos(pr)
            pf = pn if math.hypot(s, c) < 1e-12 else math.atan2(s, c)
            if sc.angle_mean == "arithmetic":
                pf = 0.5 * (pn + pr)
            if nearest[2] > COINCIDENT:
                targets.append((W[1], pf, 0.5 * (tn + tr)))
            sa = sum((math.sin(X[base + it[0], 3]) for it in nb), 0.0)
            ca = sum((math.cos(X[base + it[0], 3]) for it in nb), 0.0)
            pa = psi if math.hypot(sa, ca) < 1e-12 else math.atan2(sa, ca)
            if sc.angle_mean == "arithmetic":
                pa = sum(float(X[base + it[0], 3]) for it in nb) / len(nb)
            targets.append((W[4], pa, sum(X[base + it[0], 4] for it in nb) / len(nb)))
        h = m.home[:, gi]
        if _norm([h[0] - px, h[1] - py, h[2] - pz]) > COINCIDENT:
            targets.append((W[2], *_angles(h[0] - px, h[1] - py, h[2] - pz, az)))
        c_off = None
        if close and sc.dispersion == "centroid":
            c_off = centroid(close)
        elif close and sc.dispersion == "nearest":
            c_off = min(close, key=lambda it: (it[2], it[0]))[1]
        elif sc.dispersion == "inverse-square":
            heavy = [(1.0 / (it[2] * it[2]), it[1]) for it in close if it[2] > COINCIDENT]
            if heavy:
                total = sum(w for w, _ in heavy)
                c_off = [sum(w * d[c] for w, d in heavy) / total for c in range(3)]
        if c_off is not None and _norm(c_off) > COINCIDENT:
            if sc.eq22 == "printed":  # the printed ratio: azimuth of (dx, -dy)
                targets.append((W[3], *_angles(c_off[0], -c_off[1], -c_off[2], az)))
            else:
                targets.append((W[3], *_angles(-c_off[0], -c_off[1], -c_off[2], az)))
        dpsi = W[5] * w_av * wrap(psi_av - psi)
        dth = W[5] * w_av * (th_av - theta)
        for w, p_r, t_r in targets:
            dpsi += w * wrap(p_r - psi)
            dth += w * (min(max(t_r, -tmax), tmax) - theta)
        if not m.vertical:
            dth = 0.0
        eta_H = min(max(sc.k * dpsi, -sc.eta_H_max), sc.eta_H_max)
        eta_V = min(max(sc.k * dth, -sc.eta_V_max), sc.eta_V_max)
        out.append((eta_H, eta_V))
    return out


def _rates(m: SwarmModel, X: np.ndarray, ctx: StepContext, runs: range) -> np.ndarray:
    V = m.sc.V
    out = np.zeros_like(X)
    for b in runs:
        for i, (eh, ev) in enumerate(baseline_commands(m, X, ctx, b)):
            g = b * m.N + i
            psi, theta = X[g, 3], X[g, 4]
            ct = math.cos(theta)
            out[g] = (V * ct * math.cos(psi), V * ct * math.sin(psi), V * math.sin(theta),
                      eh / (V * ct), ev / V)
    return out


def baseline_step(m: SwarmModel, X: np.ndarray, ctx: StepContext,
                  runs: range | None = None) -> np.ndarray:
    """One RK4 step with the rules evaluated at every stage, run by run, UAV by UAV.

    ``runs`` limits the work to some runs (the benchmark times a subset); the others are
    returned unchanged.
    """
    runs = range(m.B) if runs is None else runs
    dt = m.sc.dt
    k1 = _rates(m, X, ctx, runs)
    k2 = _rates(m, X + 0.5 * dt * k1, ctx, runs)
    k3 = _rates(m, X + 0.5 * dt * k2, ctx, runs)
    k4 = _rates(m, X + dt * k3, ctx, runs)
    Y = X + (dt / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)
    for b in runs:
        for i in range(m.N):
            g = b * m.N + i
            Y[g, 3] = wrap(Y[g, 3])
            Y[g, 4] = min(max(Y[g, 4], -math.radians(m.sc.theta_max_deg)),
                          math.radians(m.sc.theta_max_deg))
    return Y


__all__ = ["baseline_commands", "baseline_step"]
