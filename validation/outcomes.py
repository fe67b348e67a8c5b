"""Outcome classes of the paper's collision-avoidance experiments, with stated criteria.

Table 1 (:func:`table1_outcome`):

* ``C`` (collision): some pair of UAVs of different groups comes closer than the collision
  radius at some integrator step;
* ``CA`` (collision avoided, group structure lost): no such pair, but at some recorded frame a
  UAV is farther than ``structure_radius`` from its group's centroid (it has left its group,
  as in the paper's Figure 15b);
* ``GCA`` (group-wise collision avoidance): neither.

Table 2 (:func:`table2_success`), "in terms of D_min and C_max as the paper does": success when
D_min stays above ``d_safe`` (the 20 m of section 5.3) and every group's C_max stays below the
sensor range rho ("the group is said to be stable"). D_min is read two ways, reported side by
side: the paper's definition, "the minimum distance between two UAVs in a group"
(:func:`min_within_groups`), and the minimum distance between UAVs of different groups (over
every integrator step), which is what collision avoidance between clusters is about.
"""

from __future__ import annotations

import numpy as np

from swarmstab.stability.simulate import SimulationResult

STRUCTURE_RADIUS = 300.0  # m: half the fixed sensor range of section 5 (600 m)
D_SAFE = 20.0  # m: section 5.3


def table1_outcome(collisions_between: int, c_max: np.ndarray,
                   structure_radius: float = STRUCTURE_RADIUS) -> str:
    """Classify one run from its between-group collision count and C_max series ``(F, G)``."""
    if collisions_between > 0:
        return "C"
    if np.max(c_max) > structure_radius:
        return "CA"
    return "GCA"


def table1_outcomes(result: SimulationResult, structure_radius: float = STRUCTURE_RADIUS
                    ) -> list[str]:
    """:func:`table1_outcome` for every run of a batch."""
    return [table1_outcome(int(result.collisions_between[b]), result.series["c_max"][b],
                           structure_radius) for b in range(len(result.seeds))]


def table2_success(d_min: float, c_max: np.ndarray, rho: float,
                   d_safe: float = D_SAFE) -> bool:
    """Success of one run from its D_min (either reading) and its C_max series ``(F, G)``."""
    return bool(d_min > d_safe and np.max(c_max) < rho)


def min_within_groups(result: SimulationResult) -> np.ndarray:
    """Per run, the paper's D_min: the smallest distance between two UAVs of one group, over
    the recorded frames and all groups (``inf`` where no group has two UAVs)."""
    series = result.series["d_min_within"]  # (B, F, G), inf for a group of one
    return np.min(series.reshape(series.shape[0], -1), axis=1)
