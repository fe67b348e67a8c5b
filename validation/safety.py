"""Experiment: the safety filter shown in simulation, pairs and swarms, against the rules alone.

Four kinds of task:

* ``unsafe-set``: each mode's unsafe set at the presets' encounter (V = 20 m/s, 0.5 g,
  R_c = 10 m) on the default grids: head-on distance (with its exact value), guaranteed range,
  their convergence over three grids, and slices of the set for the report's figure.

* ``pairs``: random pair states outside a mode's unsafe set (its value less the grid's error
  bound above zero, within the table's range), integrated in the
  inertial kinematics (1)-(5) (the filter's table of ``R_c`` plus its margin) with UAV 1
  commanding the worst nominal turn (pursuing UAV 2 at
  the limit) through the filter, and UAV 2 in the worst behaviour of the mode: holding its
  course (``non-cooperative``), running the same filter with the same nominal pursuit
  (``cooperative``), or turning at the limit down the gradient of ``h`` (``adversarial``, the
  adversary's optimal turn). None may come within ``R_c``. ``pairs-inside``: states inside the
  adversarial set (value below minus the error bound) with UAV 1 turning up the gradient (its
  optimal avoidance) and the adversary down it: the fraction that collides shows the set is
  tight, not merely conservative.
* ``swarm``: every Table 1 and Table 2 cell (as :mod:`swarmstab.validation.reproduce` builds
  them) and every preset, with the filter on and off, scored on collisions within and between
  groups, D_min, C_max, heading deviation, the filter's override fraction and Table 1's
  C/CA/GCA.
* ``stress``: dense random scenarios (two groups of up to 50 UAVs, random headings, offsets
  and noise of 0 or 2 m).

A collision that the filter lets happen is reported with its geometry (run, UAV pair, groups),
never hidden.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from swarmstab.derivations.errors import CheckFailedError
from swarmstab.stability.angles import wrap
from swarmstab.stability.compiled import agent_kinematics
from swarmstab.stability.integrate import rk4_step
from swarmstab.stability.reachability import EncounterParams, unsafe_set, unsafe_slices
from swarmstab.stability.safety import (
    encounter_filter_table,
    interpolate,
    pair_constraints,
    solve_turn,
)
from swarmstab.stability.scenario import PRESETS, Group, Scenario
from swarmstab.stability.simulate import simulate
from swarmstab.validation.census import wilson
from swarmstab.validation.outcomes import table1_outcomes
from swarmstab.validation.reproduce import SCHEMES
from swarmstab.validation.runner import Row, Task

#: The encounter of the pair tests: the presets' speed, load-factor limit and collision radius.
V, ETA_MAX, R_C = 20.0, 4.905, 10.0
#: The filter settings of the pair tests and the swarms (the scenario defaults).
DEFAULTS = Scenario(groups=(Group(name="A", size=1),))
PAIR_DT = 0.05
#: Seconds a pair is followed: past every tube time (the longest, adversarial, is about 9 s)
#: and long enough for the pursuit to come round again.
PAIR_HORIZON = 60.0

#: Columns of ``swarmstab validate safety`` as text.
TEXT_COLUMNS = (("case", "case"), ("safety", "safety"), ("runs", "runs"),
                ("coll. within", "collisions_within"), ("coll. between", "collisions_between"),
                ("D_min within (m)", "d_min_within"), ("D_min between (m)", "d_min_between"),
                ("override", "override_fraction"), ("C_max (m)", "c_max"),
                ("heading dev. (deg)", "heading_deviation_deg"))


def _table(mode: str, radius: float, grid: int | None = None) -> Any:
    """The filter's table of the pair tests (collision radius ``radius``; default grid)."""
    d = DEFAULTS
    return encounter_filter_table(V, ETA_MAX, radius, mode, grid or d.safety_grid,
                                  d.safety_gamma, d.theta_max_deg, 2)


def unsafe_set_case(mode: str) -> list[Row]:
    """The unsafe set of one mode: the figures of ``swarmstab safety --json`` and slices."""
    res = unsafe_set(EncounterParams(V=V, eta_H_max=ETA_MAX, R_c=R_C), mode,
                     DEFAULTS.safety_grid)
    row = {k: v for k, v in res.as_dict().items() if k not in ("solve_seconds", "cached")}
    row.update({"case": f"unsafe-set-{mode}", "kind": "unsafe-set", "safety": None,
                "runs": None, "slices": unsafe_slices(res)})
    return [row]


def _pursuit(p_self: np.ndarray, psi_self: float, p_other: np.ndarray) -> float:
    """The worst nominal turn: toward the other UAV at the limit (``u`` in [-1, 1])."""
    los = math.atan2(p_other[1] - p_self[1], p_other[0] - p_self[0])
    return float(np.clip(4.0 * wrap(np.array(los - psi_self)), -1.0, 1.0))


def _filtered(ft: Any, p_self: np.ndarray, psi_self: float, p_other: np.ndarray,
              psi_other: float, u_r: float) -> float:
    d = p_other - p_self
    active, c, b = pair_constraints(ft, np.array([d[0]]), np.array([d[1]]), np.array([0.0]),
                                    np.array([psi_self]), np.array([psi_other]))
    return solve_turn(u_r, c[active], b[active]) if active[0] else u_r


def _gradient_turn(ft: Any, p1: np.ndarray, psi1: float, p2: np.ndarray, psi2: float,
                   axis: int, sign: float) -> float:
    """``sign * sign(dh/d delta_psi_axis)`` at the pair's state: up (+1) or down (-1) the
    value's gradient in one UAV's heading."""
    d = p2 - p1
    L = ft.param("turn_radius")
    los = math.atan2(d[1], d[0])
    v = interpolate(ft.table, ft.param("r_lo"), ft.param("r_hi"),
                    np.array([math.hypot(d[0], d[1]) / L]),
                    wrap(np.array([psi1 - los])), wrap(np.array([psi2 - los])))
    g = float(v[1 + axis, 0])
    return sign * (1.0 if g > 0 else -1.0 if g < 0 else 0.0)


def _pair_run(mode: str, ft: Any, state: tuple[float, float, float], horizon: float,
              policy: str) -> float:
    """Closest approach (m) of one pair from ``(r, a1, a2)`` (turn radii, rad) under
    ``policy``: ``filter`` (the filter against the mode's worst other UAV) or ``optimal``
    (both play the value's gradient: UAV 1 up, UAV 2 down)."""
    kin = agent_kinematics()
    L = ft.param("turn_radius")
    r, a1, a2 = state
    X = np.array([[0.0, 0.0, 0.0, a1, 0.0], [r * L, 0.0, 0.0, a2, 0.0]])

    def controls(Y: np.ndarray) -> np.ndarray:
        p1, p2 = Y[0, :2], Y[1, :2]
        s1, s2 = Y[0, 3], Y[1, 3]
        if policy == "optimal":
            return np.array([_gradient_turn(ft, p1, s1, p2, s2, 1, 1.0),
                             _gradient_turn(ft, p1, s1, p2, s2, 2, -1.0)])
        u1 = _filtered(ft, p1, s1, p2, s2, _pursuit(p1, s1, p2))
        if mode == "non-cooperative":
            u2 = 0.0
        elif mode == "cooperative":
            u2 = _filtered(ft, p2, s2, p1, s1, _pursuit(p2, s2, p1))
        else:
            u2 = _gradient_turn(ft, p1, s1, p2, s2, 2, -1.0)
        return np.array([u1, u2])

    def rates(Y: np.ndarray) -> np.ndarray:
        u = controls(Y)
        out = np.empty_like(Y)
        k = kin(Y[:, 3], Y[:, 4], V, u * ETA_MAX, np.zeros(2))
        for c in range(5):
            out[:, c] = k[c]
        return out

    closest = math.inf
    for _ in range(round(horizon / PAIR_DT)):
        closest = min(closest, float(np.hypot(*(X[1, :2] - X[0, :2]))))
        X = rk4_step(rates, X, PAIR_DT)
        X[:, 3] = wrap(X[:, 3])
    return min(closest, float(np.hypot(*(X[1, :2] - X[0, :2]))))


#: How deep inside the adversarial set the tightness test starts: the value below
#: ``-INSIDE_DEPTH r_c`` (the grid's own verdict that the closest approach under optimal play
#: is within half the collision radius).
INSIDE_DEPTH = 0.5


def _sample_states(ft: Any, count: int, seed: int,
                   inside: bool) -> list[tuple[float, float, float]]:
    """``count`` pair states ``(r, a1, a2)``: outside the tube (value less the error bound above
    zero) or, with ``inside``, deeper than :data:`INSIDE_DEPTH` in the tube and beyond the
    collision radius ``R_c``."""
    rng = np.random.default_rng(seed)
    r_lo, r_hi = ft.param("r_lo"), ft.param("r_hi")
    r_c = R_C / ft.param("turn_radius")
    err = ft.param("error")
    out: list[tuple[float, float, float]] = []
    for _ in range(1000):
        r = rng.uniform(r_c, 0.9 * r_hi, 256)
        a1 = rng.uniform(-math.pi, math.pi, 256)
        a2 = rng.uniform(-math.pi, math.pi, 256)
        h = interpolate(ft.table, r_lo, r_hi, r, a1, a2)[0]
        keep = (h < -INSIDE_DEPTH * r_c) & (r > 1.05 * r_c) if inside \
            else h - err > 0
        out += [(float(x), float(y), float(z)) for x, y, z in
                zip(r[keep], a1[keep], a2[keep], strict=True)]
        if len(out) >= count:
            return out[:count]
    raise CheckFailedError(f"found {len(out)} of {count} pair states "
                           f"{'inside' if inside else 'outside'} the unsafe set in 256000 draws")


def pair_case(mode: str, count: int, seed: int, inside: bool = False,
              grid: int | None = None) -> list[Row]:
    """Pair states of one mode under the filter (or, ``inside``, under optimal play); ``grid``
    overrides the default grid."""
    # outside: the filter's own table (R_c plus its margin); inside: the unsafe set of R_c
    ft = _table(mode, R_C if inside else R_C + DEFAULTS.safety_margin, grid)
    horizon = PAIR_HORIZON
    states = _sample_states(ft, count, seed, inside)
    policy = "optimal" if inside else "filter"
    closest = np.array([_pair_run(mode, ft, s, horizon, policy) for s in states])
    hit = closest < R_C
    lo, hi = wilson(int(hit.sum()), count)
    worst = int(np.argmin(closest))
    r, a1, a2 = states[worst]
    return [{"case": f"pairs-{mode}" + ("-inside" if inside else ""), "kind": "pairs",
             "mode": mode, "safety": "optimal play" if inside else "hj", "runs": count,
             "seed": seed, "collisions_within": int(hit.sum()), "collisions_between": 0,
             "collision_fraction": float(hit.mean()), "ci_low": lo, "ci_high": hi,
             "d_min_within": float(closest.min()), "d_min_between": None,
             "override_fraction": None, "c_max": None, "heading_deviation_deg": None,
             "worst_state": {"R_m": r * ft.param("turn_radius"), "delta_psi_1_deg":
                             math.degrees(a1), "delta_psi_2_deg": math.degrees(a2)},
             "horizon": horizon}]


# --- swarms ---------------------------------------------------------------------------------
def swarm_scenario(case: str, horizon: float) -> Scenario:
    """The scenario of a swarm case: ``table1:z=Z,scheme=S``, ``table2:M,sigma=S``,
    ``preset:NAME`` or ``stress:K``."""
    kind, _, spec = case.partition(":")
    if kind == "table1":
        parts = dict(p.split("=") for p in spec.split(","))
        return replace(PRESETS["gca-3d"], z_offset=float(parts["z"]),
                       scheme=SCHEMES[int(parts["scheme"])], horizon=horizon)
    if kind == "table2":
        method, _, sig = spec.partition(",sigma=")
        return replace(PRESETS["gca-3d" if method == "GCA" else "ica-3d"], sigma=float(sig),
                       horizon=horizon)
    if kind == "preset":
        return replace(PRESETS[spec], horizon=min(horizon, PRESETS[spec].horizon))
    if kind == "stress":
        return stress_scenario(int(spec), horizon)
    raise ValueError(case)


def stress_scenario(index: int, horizon: float) -> Scenario:
    """A dense random 2D encounter: two groups of 10-50 UAVs (150-400 m spread, 30 m apart),
    random courses crossing at a random angle with a random lateral offset, random
    avoidance (GCA or ICA), without noise or with 2 m of it (two levels: each noise level is a
    value table of its own)."""
    rng = np.random.default_rng(10_000 + index)
    sizes = rng.integers(10, 51, 2)
    spreads = rng.uniform(150.0, 400.0, 2)
    heading = float(rng.uniform(-180.0, 180.0))
    crossing = float(rng.uniform(90.0, 270.0))
    lateral = float(rng.uniform(-300.0, 300.0))
    gap = 2200.0
    h0, h1 = math.radians(heading), math.radians(heading + crossing)
    a = Group(name="A", size=int(sizes[0]), x=-gap / 2 * math.cos(h0),
              y=-gap / 2 * math.sin(h0), heading_deg=heading, spread=float(spreads[0]),
              min_spacing=30.0, heading_spread_deg=float(rng.uniform(0.0, 60.0)))
    b = Group(name="B", size=int(sizes[1]), x=-gap / 2 * math.cos(h1) - lateral * math.sin(h1),
              y=-gap / 2 * math.sin(h1) + lateral * math.cos(h1), heading_deg=heading + crossing,
              spread=float(spreads[1]), min_spacing=30.0,
              heading_spread_deg=float(rng.uniform(0.0, 60.0)))
    base = PRESETS["gca-2d-head-on" if rng.random() < 0.5 else "ica-2d-case1"]
    return replace(base, name=f"stress-{index}", groups=(a, b), horizon=horizon,
                   sigma=2.0 * float(rng.integers(0, 2)))


def swarm_case(case: str, safety: str, seeds: int, horizon: float) -> list[Row]:
    """One swarm case at ``seeds`` seeds with the filter on (``hj``) or off (``none``)."""
    sc = replace(swarm_scenario(case, horizon), safety=safety)
    result = simulate(sc, seeds=list(range(seeds)))
    s = [result.summary(b) for b in range(seeds)]
    within = np.array([min((x for x in r["d_min_within"] if x is not None), default=np.inf)
                       for r in s])
    hit_within = int(np.sum(result.collisions_within > 0))
    hit_between = int(np.sum(result.collisions_between > 0))
    row: Row = {"case": case, "kind": case.partition(":")[0], "scenario": sc.name,
                "safety": safety, "runs": seeds, "horizon": sc.horizon,
                "n_uavs": sc.n_uavs, "sigma": sc.sigma,
                "collisions_within": int(result.collisions_within.sum()),
                "collisions_between": int(result.collisions_between.sum()),
                "runs_with_collision_within": hit_within,
                "runs_with_collision_between": hit_between,
                "collision_free_fraction": float(np.mean(result.collisions == 0)),
                "d_min_within": float(within.min()),
                "d_min_between": (float(result.min_separation_between.min())
                                  if len(sc.groups) > 1 else None),
                "override_fraction": float(np.mean([r["override_fraction"] for r in s])),
                "c_max": float(np.mean([max(r["c_max"]) for r in s])),
                "heading_deviation_deg": float(np.mean(
                    [max(r["heading_deviation_max_deg"]) for r in s]))}
    for name, k in (("within", hit_within), ("between", hit_between)):
        lo, hi = wilson(k, seeds)
        row[f"ci_low_collision_{name}"], row[f"ci_high_collision_{name}"] = lo, hi
    if row["kind"] == "table1":
        labels = table1_outcomes(result)
        for c in ("C", "CA", "GCA"):
            row[f"fraction_{c}"] = labels.count(c) / seeds
    row["collided"] = [
        {"seed": int(result.seeds[b]), "pairs": [[int(i), int(j)] for i, j in
                                                 result.collision_pairs[b]][:10]}
        for b in range(seeds) if result.collisions[b] > 0][:10]
    return [row]


def swarm_cases(quick: bool = False) -> list[str]:
    """Every Table 1 and Table 2 cell and every preset (quick: a preset whose rules-only run
    collides, and one Table 1 and one Table 2 cell)."""
    if quick:
        return ["preset:gca-2d-head-on", "table1:z=0,scheme=1", "table2:ICA,sigma=10"]
    cases = [f"table1:z={5 * i:g},scheme={s}" for i in range(11) for s in (1, 2, 3)]
    cases += [f"table2:{m},sigma={g:g}" for m in ("GCA", "ICA") for g in (0, 10, 20, 30, 40)]
    cases += [f"preset:{name}" for name in PRESETS]
    return cases


def tasks(quick: bool = False) -> list[Task]:
    """The unsafe sets, pairs of every mode (and the adversarial set from inside), the swarm
    cases with the filter on and off, and the stress cases."""
    count = 6 if quick else 40
    out = [Task(f"unsafe-set-{m}", unsafe_set_case, dict(mode=m))
           for m in ("cooperative", "non-cooperative", "adversarial")]
    out += [Task(f"pairs-{m},count={count}", pair_case, dict(mode=m, count=count, seed=1))
           for m in ("cooperative", "non-cooperative", "adversarial")]
    out.append(Task(f"pairs-adversarial-inside,count={count}", pair_case,
                    dict(mode="adversarial", count=count, seed=2, inside=True)))
    seeds, horizon = (3, 160.0) if quick else (20, 160.0)
    for case in swarm_cases(quick):
        for safety in ("none", "hj"):
            out.append(Task(f"{case},{safety},seeds={seeds}", swarm_case,
                            dict(case=case, safety=safety, seeds=seeds, horizon=horizon)))
    for k in range(1 if quick else 6):
        for safety in ("none", "hj"):
            out.append(Task(f"stress:{k},{safety}", swarm_case,
                            dict(case=f"stress:{k}", safety=safety, seeds=2 if quick else 5,
                                 horizon=120.0)))
    return out


__all__ = ["TEXT_COLUMNS", "pair_case", "stress_scenario", "swarm_case", "swarm_cases",
           "swarm_scenario", "tasks", "unsafe_set_case"]
