"""n UAVs pursuing the centroid of the others: the steady circle, held against a NumPy swarm."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

from swarmstab.derivations.nuav import check_paper_reduction, derive_steady_circle
from swarmstab.derivations.symbols import V, k, n
from tests import oracles


def test_direction_to_centroid_of_others_is_the_swarm_centroid():
    sc = derive_steady_circle()
    assert sc.centroid_direction_residual == sp.zeros(3, 1)
    for residuals in sc.polygon_residuals.values():
        assert residuals == (0, 0, 0)


def test_radius_independent_of_n_and_distance_to_centroid():
    sc = derive_steady_circle()
    assert not sc.circle_radius.has(n)
    assert sp.simplify(sc.distance_to_centroid_of_others / sc.circle_radius - n / (n - 1)) == 0


@pytest.mark.parametrize("count", [3, 5])
def test_numpy_swarm_on_the_derived_circle_stays_on_it(count):
    """Oracle swarm started on a regular polygon of the derived radius: every UAV keeps that
    distance from the centroid over two turns (DOP853, rtol 1e-10; allowed drift 1e-6 r)."""
    V_, k_ = 20.0, 1.0
    r = float(derive_steady_circle().circle_radius.subs({V: V_, k: k_}))
    phases = 2 * np.pi * np.arange(count) / count
    states = np.column_stack([r * np.cos(phases), r * np.sin(phases), np.zeros(count),
                              phases + np.pi / 2, np.zeros(count)])
    period = 2 * np.pi * r / V_
    sol = solve_ivp(lambda _t, y: oracles.swarm_cohesion_rates(y.reshape(count, 5), V_, k_).ravel(),
                    (0, 2 * period), states.ravel(), method="DOP853", rtol=1e-10, atol=1e-8)
    final = sol.y[:, -1].reshape(count, 5)
    centre = final[:, :3].mean(axis=0)
    np.testing.assert_allclose(np.linalg.norm(final[:, :3] - centre, axis=1), r, rtol=1e-6)


@pytest.mark.parametrize("count", [2, 3, 4, 5])
def test_reduction_checks(count):
    chk = check_paper_reduction(count)
    assert sp.simplify(chk.leader_speed - V / (count - 1)) == 0
    # exact (57): the paper's printed sum is (n-1) times the exact one
    assert sp.simplify(chk.sum_57_printed - (count - 1) * chk.sum_57_exact) == 0
    if count == 2:
        assert sp.simplify(chk.sum_51_true_identity - chk.sum_51_printed) == 0
        assert sp.simplify(chk.mean_distance - chk.centroid_distance) == 0
    else:
        assert sp.simplify(chk.sum_51_own_identity - chk.sum_51_printed) != 0
        assert sp.simplify(chk.mean_distance - chk.centroid_distance) != 0
