"""Relative periodic orbits: the derived closed loop, the Floquet machinery on the circle
(exact eigenvalues), shooting from a census start, the scaling and the simulator check."""

from __future__ import annotations

import math

import numpy as np
import pytest

from swarmstab.derivations import symbols as sym
from swarmstab.derivations.linearize import derive_linearization
from swarmstab.stability import compiled, orbits
from swarmstab.stability.swarm import SwarmModel
from swarmstab.validation import orbits as orbit_experiment
from swarmstab.validation.pair import cohesion_scenario
from tests.stability.helpers import context

V, K = 20.0, 1.0


def test_derived_loop_equals_the_simulator(rng):
    """The symbolic closed loop and the simulator's rules (cohesion, every UAV in range, no
    limits) are two implementations of the same rates."""
    f, _ = compiled.cohesion_loop(3, 2)
    m = SwarmModel(cohesion_scenario(3, V, K, dims=2), 1)
    for _ in range(10):
        P = rng.uniform(-500, 500, (3, 2))
        psi = rng.uniform(-np.pi, np.pi, 3)
        X = np.column_stack([P, np.zeros(3), psi, np.zeros(3)])
        sim = m.rates(X, context(m, X))[:, [0, 1, 3]].ravel()
        np.testing.assert_allclose(f(orbits.pack(P, psi), V, K), sim, rtol=1e-10, atol=1e-12)


def test_floquet_multipliers_of_the_circle_are_exp_lambda_t():
    """Two UAVs on the circle are a periodic orbit of the inertial system (T = 2 pi/omega):
    the monodromy's eigenvalues are 1 (three symmetry directions) and exp(lambda T) for the
    derived planar eigenvalues."""
    r = 2 * V * V / (K * math.pi)
    T = 2 * math.pi / (K * math.pi / (2 * V))
    x0 = orbits.pack(np.array([[r, 0.0], [-r, 0.0]]), np.array([math.pi / 2, -math.pi / 2]))
    sol = orbits.flow(x0, T, 2, V, K)
    M = sol.y[6:, -1].reshape(6, 6)
    lin = derive_linearization()
    planar = [complex(e.subs({sym.V: V, sym.k: K}).evalf()) for m in lin.modes
              if m.plane == "horizontal" for e in m.eigenvalues]
    expected = np.sort_complex(np.concatenate([np.exp(np.array(planar) * T), [1, 1, 1]]))
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(M)), expected, atol=1e-8)


def _assert_closes(o: dict, n: int) -> None:
    """The orbit's start, flowed over its period, returns as g . sigma . x0."""
    x0 = np.array(o["x0"])
    end = orbits.flow(x0, o["period"], n, V, K, variational=False).y[:, -1]
    back = orbits.act(x0, n, o["phi"], np.array(o["shift"]), tuple(o["sigma"]))
    diff = end - back
    diff[2::3] = np.angle(np.exp(1j * diff[2::3]))
    assert np.max(np.abs(diff)) < 1e-6


@pytest.fixture(scope="module")
def census_orbit():
    row = orbit_experiment.orbit_case(3, V, K, 1, 2)[0]
    return row


def test_shooting_converges_from_the_census_start(census_orbit):
    o = census_orbit["orbit"]
    assert census_orbit["outcome"] == "limit cycle"
    assert o["shooting_residual"] < 1e-8 and o["newton_iterations"] <= 10
    _assert_closes(o, 3)


def test_orbit_scales_with_v_over_k_and_the_simulator_stays_on_it(census_orbit):
    o = census_orbit["orbit"]
    assert max(o["scaling_mismatch"].values()) < 1e-7
    assert o["simulator_deviation_m"] < 1e-3
    assert o["stable"] and len(o["symmetry_multipliers"]) == 1
    assert abs(complex(*o["symmetry_multipliers"][0]) - 1) < 1e-6
    assert o["scaled"]["period"] == pytest.approx(o["period"] * K / V)


def test_load_limited_circle_is_a_neutral_family():
    row = orbit_experiment.neutral_case(5.0, horizon=1500.0)[0]
    assert row["amplitude_ratio"] == pytest.approx(1.0, abs=1e-3)
    assert row["amplitude_over_epsilon"] == pytest.approx(1.0, abs=1e-3)


def test_a_run_that_settles_is_not_shot():
    """Two UAVs from the census start settle on the circle: a relative equilibrium is
    reported with its radii (both 2V^2/(k pi)), no orbit is shot."""
    row = orbit_experiment.orbit_case(2, V, K, 0, 2)[0]
    assert row["orbit"] is None and row["outcome"] == "single circle"
    np.testing.assert_allclose(row["radii"], 2 * V * V / (K * math.pi), rtol=1e-3)


def test_the_slow_motion_of_five_uavs_is_a_relative_periodic_orbit():
    """The census's "several radii" end for n = 5 is not a relative equilibrium: shooting
    from a long run of the same start converges to a relative periodic orbit on which the
    pairwise distances keep changing; it closes under the flow, the simulator stays on it, and
    it scales with V/k like the n = 3 orbit."""
    seed = orbit_experiment.first_seed_ending(5, V, K, 2, "several radii")
    assert seed is not None
    row = orbit_experiment.orbit_case(5, V, K, seed, 2, "several radii")[0]
    o = row["orbit"]
    assert row["outcome"] == "several radii" and o is not None
    _assert_closes(o, 5)
    assert o["max_distance"] - o["min_distance"] > 100.0  # the shape changes along it
    assert o["simulator_deviation_m"] < 1e-3
    assert max(o["scaling_mismatch"].values()) < 1e-7
