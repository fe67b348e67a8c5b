"""Experiment 3: how often does cohesion alone put every UAV on one circle at one altitude?

For each n, many seeded random initial conditions (the recipe of :mod:`swarmstab.validation.radius`)
are simulated as ONE vectorised batch; each run's final window is classified by
:func:`swarmstab.validation.radius.classify`. Fractions carry 95 % Wilson score intervals.
"""

from __future__ import annotations

import math
from dataclasses import replace

from swarmstab.stability.scenario import Group
from swarmstab.stability.simulate import simulate
from swarmstab.validation.pair import cohesion_scenario
from swarmstab.validation.radius import SPACING, SPREAD, WINDOW, classify
from swarmstab.validation.runner import Row, Task

OUTCOMES = ("single circle", "merged circle", "several radii", "limit cycle", "unsettled")


#: Columns of ``swarmstab validate census`` as text: (header with unit, row key).
TEXT_COLUMNS = (("n", "n"), ("dims", "dims"), ("seeds", "seeds"), ("outcome", "outcome"),
                ("count", "count"), ("fraction", "fraction"), ("95% CI low", "ci_low"),
                ("95% CI high", "ci_high"))


def wilson(successes: int, total: int, z: float = 1.96) -> tuple[float, float]:
    """95 % Wilson score interval of a binomial fraction."""
    if total == 0:
        return (0.0, 1.0)
    p = successes / total
    centre = (p + z * z / (2 * total)) / (1 + z * z / total)
    half = z * math.sqrt(p * (1 - p) / total + z * z / (4 * total * total)) / (1 + z * z / total)
    return (max(0.0, centre - half), min(1.0, centre + half))


def majority(low: float, high: float, threshold: float = 0.5) -> bool | None:
    """Whether a fraction is above ``threshold``, judged by its interval ``[low, high]``:
    ``True`` when the whole interval lies above it, ``False`` when the whole interval lies
    below it, ``None`` (inconclusive) when the interval straddles it."""
    if low > threshold:
        return True
    if high < threshold:
        return False
    return None


def run_census(n_uavs: int, dims: int, seeds: int, horizon: float, V: float = 20.0,
               gain: float = 1.0) -> list[Row]:
    """Simulate ``seeds`` runs of n UAVs as one batch and count the outcomes."""
    sc = cohesion_scenario(n_uavs, V, gain, dims=dims, horizon=horizon)
    sc = replace(sc, record_every=10, groups=(Group(name="A", size=n_uavs, spread=SPREAD,
                                                    min_spacing=SPACING,
                                                    heading_spread_deg=180.0),))
    result = simulate(sc, seeds=list(range(seeds)))
    keep = result.times >= (1 - WINDOW) * horizon
    counts = dict.fromkeys(OUTCOMES, 0)
    for b in range(seeds):
        outcome, _ = classify(result.states[b, keep])
        counts[outcome] += 1
    rows = []
    for outcome in OUTCOMES:
        lo, hi = wilson(counts[outcome], seeds)
        rows.append({"n": n_uavs, "dims": dims, "speed": V, "gain": gain, "seeds": seeds,
                     "first_seed": 0, "horizon": horizon, "outcome": outcome,
                     "count": counts[outcome], "fraction": counts[outcome] / seeds,
                     "ci_low": lo, "ci_high": hi})
    return rows


def tasks(quick: bool = False) -> list[Task]:
    """n in {2, 3, 5, 10} (3D), 100 seeds each (quick: n in {3, 5}, 12 seeds)."""
    ns, seeds, horizon = ([3, 5], 12, 400.0) if quick else ([2, 3, 5, 10], 100, 900.0)
    return [Task(f"n={m},dims=3,seeds={seeds},horizon={horizon:g}", run_census,
                 dict(n_uavs=m, dims=3, seeds=seeds, horizon=horizon)) for m in ns]
