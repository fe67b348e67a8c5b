"""The attractors the census finds, characterised: relative periodic orbits with their Floquet
multipliers, checked against the simulator and against the V/k scaling.

:func:`orbit_case` runs one census start (the census's recipe, 2D or 3D, with the given seed),
classifies its end, and, for a persistent non-circular motion ("limit cycle", or for n >= 4
the slow motion the census calls "several radii"), refines it into a relative periodic orbit
by Newton shooting (:mod:`swarmstab.stability.orbits`). It then checks

* the simulator: started on the orbit, the fixed-step RK4 simulator stays on it over ten
  periods of the distances (largest deviation of a pairwise distance, m);
* the scaling: every time scales with V/k and every length with V^2/k; the orbit found again at
  the gain ``2k`` (from the rescaled start) has the period, distances and multipliers the
  scaling predicts;
* in 3D: the altitudes and pitches have settled, and the multipliers of the vertical motion
  about the planar orbit (one is the vertical-translation symmetry at 1).

Circles and other settled states are reported as relative equilibria (their rotation rate and
radii) without shooting.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from swarmstab.derivations.errors import CheckFailedError
from swarmstab.stability import orbits
from swarmstab.stability.scenario import Group
from swarmstab.stability.simulate import simulate
from swarmstab.validation.census import SPACING, SPREAD, WINDOW
from swarmstab.validation.pair import cohesion_scenario
from swarmstab.validation.radius import classify
from swarmstab.validation.runner import Row, Task

HORIZON = 900.0
#: Length (s, at V^2/k = 400 m; scaled with V/k) of the run the shooting guess of n >= 4 is
#: taken from: their orbits are slow (periods of several hundred seconds, times the order of
#: the relabelling), so the census run is too short to hold one recurrence.
GUESS_HORIZON = 8000.0
#: Fraction of the guess run skipped as transient.
GUESS_SKIP = 0.25
#: Largest relative difference between the converged period and the run's recurrence for the
#: orbit to count as the run's own (else shooting found another orbit nearby).
PERIOD_MATCH = 0.05
#: Outcomes that are persistent motions, refined by shooting.
MOVING = ("limit cycle", "several radii")
#: Collision radius of the presets (m): the closest approach on an orbit is held against it.
COLLISION_RADIUS = 10.0


#: Samples of an orbit's stored path (:func:`orbit_path`).
PATH_SAMPLES = 240


def census_run(n: int, V: float, k: float, seed: int, dims: int, horizon: float = HORIZON,
               record_every: int = 2):
    """One run of the census recipe (cohesion alone, random start) with ``seed``; the spread
    and spacing of the start scale with V^2/k (the census's own values at V = 20, k = 1)."""
    sc = cohesion_scenario(n, V, k, dims=dims, horizon=horizon)
    sc = replace(sc, record_every=record_every, seed=seed,
                 groups=(Group(name="A", size=n, spread=SPREAD * (V * V / k) / 400.0,
                               min_spacing=SPACING * (V * V / k) / 400.0,
                               heading_spread_deg=180.0),))
    return sc, simulate(sc, seeds=[seed])


def _planar(states: np.ndarray) -> np.ndarray:
    return states[..., [0, 1, 3]]


def simulator_deviation(orbit: orbits.OrbitResult, periods: int = 10, dt: float = 0.05
                        ) -> float:
    """Largest deviation (m) of a pairwise distance between the RK4 simulator started on the
    orbit and the DOP853 orbit, over ``periods`` periods of the distances."""
    n, V, k = orbit.n, orbit.speed, orbit.gain
    T = orbit.distance_period * periods
    steps = max(1, round(T / dt))
    dt = T / steps
    sc = replace(cohesion_scenario(n, V, k, dims=2, dt=dt, horizon=steps * dt),
                 record_every=max(1, steps // 400))
    P, psi = orbits.unpack(np.array(orbit.x0), n)
    X0 = np.column_stack([P, np.zeros(n), psi, np.zeros(n)])
    sim = simulate(sc, X0=X0)
    ref = orbits.flow(np.array(orbit.x0), sim.times[-1], n, V, k, variational=False,
                      t_eval=sim.times)
    worst = 0.0
    for f in range(len(sim.times)):
        d_sim = orbits.distances(_planar(sim.states[0, f]).ravel(), n)
        d_ref = orbits.distances(ref.y[:, f], n)
        worst = max(worst, float(np.max(np.abs(d_sim - d_ref))))
    return worst


def orbit_path(orbit: orbits.OrbitResult, samples: int = PATH_SAMPLES) -> dict[str, list]:
    """The orbit's UAV positions over one period of its pair distances (``distance_period``,
    after which the shape returns up to a rotation and a translation), at ``samples`` evenly
    spaced times, for its figure: ``t`` (s), ``x`` and ``y`` (m, one list per time)."""
    n = orbit.n
    t = np.linspace(0.0, orbit.distance_period, samples)
    sol = orbits.flow(np.array(orbit.x0), orbit.distance_period, n, orbit.speed, orbit.gain,
                      variational=False, t_eval=t)
    positions = [orbits.unpack(sol.y[:, i], n)[0] for i in range(sol.y.shape[1])]
    return {"t": [round(float(v), 4) for v in sol.t],
            "x": [[round(float(v), 3) for v in P[:, 0]] for P in positions],
            "y": [[round(float(v), 3) for v in P[:, 1]] for P in positions]}


def scaling_check(orbit: orbits.OrbitResult) -> dict[str, float]:
    """Find the orbit again at the gain ``2k`` from the rescaled start: the period must halve,
    the distances halve, the multipliers stay. Returns the relative mismatches."""
    n, V, k = orbit.n, orbit.speed, orbit.gain
    P, psi = orbits.unpack(np.array(orbit.x0), n)
    x0 = orbits.pack(P / 2.0, psi)
    other = orbits.analyse(x0, orbit.period / 2.0, orbit.sigma, orbit.phi,
                           np.array(orbit.shift) / 2.0, V, 2.0 * k)
    mu_a = np.sort_complex(np.array([complex(*m) for m in orbit.multipliers]))
    mu_b = np.sort_complex(np.array([complex(*m) for m in other.multipliers]))
    return {"period": abs(other.period * 2.0 / orbit.period - 1.0),
            "min_distance": abs(other.min_distance * 2.0 / orbit.min_distance - 1.0),
            "max_distance": abs(other.max_distance * 2.0 / orbit.max_distance - 1.0),
            "multipliers": float(np.max(np.abs(mu_a - mu_b))) if len(mu_a) else 0.0}


def vertical_multipliers(orbit: orbits.OrbitResult) -> list[tuple[float, float]]:
    """Floquet multipliers of the vertical motion (altitudes and pitches) about the planar
    orbit, from the 3D variational equations with the derived 3D Jacobian."""
    from scipy.integrate import solve_ivp

    from swarmstab.stability import compiled

    n, V, k = orbit.n, orbit.speed, orbit.gain
    f3, J3 = compiled.cohesion_loop(n, 3)
    P, psi = orbits.unpack(np.array(orbit.x0), n)
    x3 = np.column_stack([P, np.zeros(n), psi, np.zeros(n)]).ravel()
    d = 5 * n

    def rhs(_t, y):
        x = y[:d]
        return np.concatenate([f3(x, V, k), (J3(x, V, k) @ y[d:].reshape(d, d)).ravel()])

    sol = solve_ivp(rhs, (0.0, orbit.period), np.concatenate([x3, np.eye(d).ravel()]),
                    method="DOP853", rtol=orbits.RTOL, atol=orbits.ATOL)
    M = sol.y[d:, -1].reshape(d, d)
    vert = [5 * i + c for i in range(n) for c in (2, 4)]
    Mv = M[np.ix_(vert, vert)]
    inv = np.argsort(orbit.sigma)
    perm = np.zeros((2 * n, 2 * n))
    for i, si in enumerate(inv):
        perm[2 * i:2 * i + 2, 2 * si:2 * si + 2] = np.eye(2)
    mu = np.linalg.eigvals(perm @ Mv)
    return [(float(m.real), float(m.imag)) for m in mu]


def orbit_case(n: int, V: float, k: float, seed: int | None, dims: int = 2,
               outcome: str = "limit cycle") -> list[Row]:
    """The attractor of one census start (see the module docstring), as one row; without a
    seed, the first seed (of 40) whose census run ends on ``outcome``.

    Persistent motions (:data:`MOVING`) are refined by shooting from the recurrences of the
    run (for n >= 4 of a longer run, :data:`GUESS_HORIZON`); settled ends are reported as
    relative equilibria (radii, closest pair: a merged circle has two UAVs at one point)."""
    searched = seed is None
    if seed is None:
        seed = first_seed_ending(n, V, k, dims, outcome)
        if seed is None:
            return [{"n": n, "dims": dims, "speed": V, "gain": k, "seed": None,
                     "outcome": f"no {outcome} in the first 40 seeds", "orbit": None}]
    sc, run = census_run(n, V, k, seed, dims)
    keep = run.times >= (1 - WINDOW) * sc.horizon
    window = run.states[0, keep]
    ended, metrics = classify(window)
    row: Row = {"n": n, "dims": dims, "speed": V, "gain": k, "seed": seed,
                "seed_searched": searched, "horizon": sc.horizon, "outcome": ended,
                "altitude_spread": metrics["altitude_spread"],
                "max_pitch": metrics["max_pitch"], "closest_pair": metrics["closest_pair"],
                "orbit": None}
    if ended not in MOVING:
        P = window[-1][:, :2]
        c = P.mean(axis=0)
        radii = np.hypot(*(P - c).T)
        row.update({"relative_equilibrium": ended != "unsettled",
                    "radii": sorted(float(r) for r in radii),
                    "within_collision_radius": metrics["closest_pair"] < COLLISION_RADIUS})
        return [row]
    if n >= 4:
        sc, run = census_run(n, V, k, seed, dims, horizon=GUESS_HORIZON * (V / k) / 20.0,
                             record_every=10)
        late = run.times >= GUESS_SKIP * sc.horizon
    else:
        late = run.times >= 0.4 * sc.horizon  # past the transient
    orbit, tried = None, []
    for x0, T, sigma, phi, shift in orbits.guess_candidates(run.times[late],
                                                            run.states[0, late], V, k,
                                                            limit=4 if n >= 4 else 6):
        try:
            candidate = orbits.analyse(x0, T, sigma, phi, shift, V, k)
        except CheckFailedError as exc:
            tried.append(f"T = {T:.4g} s, sigma = {sigma}: {exc}")
            continue
        # an orbit of the run: the recurrence it was shot at near the run's (UAVs that merged,
        # at distance 0, stay merged: the orbit is then one of fewer distinct UAVs, flagged);
        # its period is the minimal one, a divisor of that recurrence
        if abs(candidate.shot_period / T - 1) < PERIOD_MATCH:
            orbit = candidate
            break
        tried.append(f"T = {T:.4g} s, sigma = {sigma}: converged to another orbit (period "
                     f"{candidate.shot_period:.4g} s)")
    if orbit is None:
        P = run.states[0, late][..., :2]
        iu = np.triu_indices(n, 1)
        closest = float(np.linalg.norm(P[:, :, None] - P[:, None, :], axis=-1)[:, iu[0],
                                                                              iu[1]].min())
        row["closest_in_run"] = closest
        row["shooting"] = "did not converge from any recurrence of the run" + (
            f" (two UAVs come within {closest:.2g} m: where they meet, the direction to "
            "pursue is undefined and the loop is singular)" if closest < 1.0 else "") + \
            ": " + "; ".join(tried)
        return [row]
    d = orbit.as_dict()
    d["path"] = orbit_path(orbit)
    d["simulator_deviation_m"] = simulator_deviation(orbit)
    d["scaling_mismatch"] = scaling_check(orbit)
    d["within_collision_radius"] = orbit.min_distance < COLLISION_RADIUS
    d["merged_uavs"] = orbit.min_distance < 1e-6 * V * V / k
    if dims == 3:
        d["vertical_multipliers"] = vertical_multipliers(orbit)
    row["orbit"] = d
    for key in ("period", "shot_period", "distance_period", "min_distance", "max_distance",
                "stable", "shooting_residual"):
        row[key] = d[key]
    row["multipliers"] = d["multipliers"]
    return [row]


def neutral_case(epsilon: float, V: float = 20.0, k: float = 1.0, eta_max: float = 1.0,
                 horizon: float = 3000.0) -> list[Row]:
    """The load-limited circle (``eta_max < k pi/2``) perturbed by ``epsilon`` (m, UAV 1 moved
    outward): the derived spectrum there is marginal (a zero and an undamped pair,
    ``derive_load_limited_linearization``). Measured: the half peak-to-peak amplitude of the
    separation R over the first and the last 500 s of the run."""
    r = V * V / eta_max
    sc = replace(cohesion_scenario(2, V, k, dims=2, eta_max=eta_max, horizon=horizon),
                 record_every=5)
    X0 = np.array([[r, 0.0, 0.0, np.pi / 2, 0.0], [-r - epsilon, 0.0, 0.0, -np.pi / 2, 0.0]])
    res = simulate(sc, X0=X0)
    P = res.states[0, :, :, :2]
    R = np.linalg.norm(P[:, 0] - P[:, 1], axis=-1)
    first, last = R[res.times <= 500.0], R[res.times >= horizon - 500.0]
    a0, a1 = float(np.ptp(first) / 2), float(np.ptp(last) / 2)
    return [{"kind": "load-limited circle", "epsilon": epsilon, "speed": V, "gain": k,
             "eta_max": eta_max, "horizon": horizon, "separation": 2 * r,
             "amplitude_first": a0, "amplitude_last": a1, "amplitude_ratio": a1 / a0,
             "amplitude_over_epsilon": a0 / epsilon}]


def neutral_tasks(quick: bool = False) -> list[Task]:
    """The perturbation sizes of :func:`neutral_case`."""
    eps = (5.0,) if quick else (1.0, 5.0, 20.0)
    return [Task(f"eps={e:g}", neutral_case, {"epsilon": e}) for e in eps]


def first_seed_ending(n: int, V: float, k: float, dims: int, outcome: str = "limit cycle",
                      seeds: int = 40) -> int | None:
    """The first seed whose census run ends on ``outcome`` (``None`` among ``seeds``)."""
    for seed in range(seeds):
        sc, run = census_run(n, V, k, seed, dims, record_every=10)
        keep = run.times >= (1 - WINDOW) * sc.horizon
        if classify(run.states[0, keep])[0] == outcome:
            return seed
    return None


#: The report's cases: (n, dims, the census outcome whose first seed is refined). For n = 4
#: and 5 each non-circular outcome the census finds: the slow orbits on "several radii", the
#: "limit cycles" (where two UAVs meet) and the circle with merged UAVs.
CASES = ((3, 2, "limit cycle"), (3, 3, "limit cycle"),
         (4, 2, "several radii"), (4, 2, "limit cycle"), (4, 2, "merged circle"),
         (5, 2, "several radii"), (5, 2, "limit cycle"), (5, 2, "merged circle"))


def tasks(quick: bool = False, V: float = 20.0, k: float = 1.0, n: int | None = None,
          seed: int | None = None) -> list[Task]:
    """Orbit cases: :data:`CASES` (or, for one ``n``, its planar persistent motion: a limit
    cycle for n = 3, the slow orbit of "several radii" beyond), each at the given seed or the
    first seed ending on its outcome (:func:`first_seed_ending`)."""
    if n is not None:
        cases = [(n, 2, "limit cycle" if n <= 3 else "several radii")]
    else:
        cases = list(CASES[:1] if quick else CASES)
    return [Task(f"n={m},dims={dims},outcome={what},seed={seed}", orbit_case,
                 {"n": m, "V": V, "k": k, "seed": seed, "dims": dims, "outcome": what})
            for m, dims, what in cases]


#: Columns of ``swarmstab validate orbits`` as text.
TEXT_COLUMNS = (("n", "n"), ("dims", "dims"), ("seed", "seed"), ("outcome", "outcome"),
                ("period (s)", "period"), ("shot at (s)", "shot_period"),
                ("distance period (s)", "distance_period"),
                ("min distance (m)", "min_distance"), ("max distance (m)", "max_distance"),
                ("stable", "stable"), ("shooting residual", "shooting_residual"))

__all__ = ["census_run", "first_seed_ending", "neutral_case", "neutral_tasks", "orbit_case",
           "scaling_check",
           "simulator_deviation", "tasks", "vertical_multipliers"]
