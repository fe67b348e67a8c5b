"""The HJ unsafe sets against exact head-on distances, brute-force optimal control, the
solver's invariances and the store.

The grids are small (a 30 m collision radius resolves on 24 nodes) but for the one test that
holds the default grid to its 1 % target (slow).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from swarmstab.derivations.errors import InputError
from swarmstab.stability import reachability as rc
from swarmstab.stability.compiled import agent_kinematics
from swarmstab.stability.integrate import rk4_step

pytest.importorskip("hj_reachability")

SMALL = rc.EncounterParams(V=20.0, eta_H_max=4.905, R_c=30.0)
SMALL_GRID = 24


def _closest(d: float, s: float, mode: str, u1: float, horizon: float) -> float:
    """Closest approach (turn radii) of a head-on pair integrated with the agent kinematics:
    UAV 1 turning at ``u1``, UAV 2 straight or (cooperative) mirroring; a second
    implementation of :func:`reachability.head_on_gap`."""
    kin = agent_kinematics()
    X = np.array([[0.0, 0.0, 0.0, 0.0, 0.0], [d, 0.0, 0.0, math.pi, 0.0]])
    speeds = np.array([1.0, s])
    turn = np.array([u1, u1 if mode == "cooperative" else 0.0])
    dt, best = 1e-3, math.inf

    def f(Y):
        k = kin(Y[:, 3], Y[:, 4], speeds, turn, np.zeros(2))
        return np.stack(k, axis=1)

    for _ in range(int(horizon / dt)):
        best = min(best, float(np.hypot(*(X[1, :2] - X[0, :2]))))
        X = rk4_step(f, X, dt)
    return best


@pytest.mark.parametrize("mode", ["cooperative", "non-cooperative"])
@pytest.mark.parametrize("s", [1.0, 1.5])
def test_exact_head_on_distance_is_where_the_turning_pair_grazes_the_circle(mode, s):
    r_c = 0.1226
    d = rc.exact_head_on(r_c, s, mode)
    assert abs(_closest(d, s, mode, 1.0, 3.0) - r_c) < 1e-5
    # turning the other way is the same by symmetry; any smaller start collides
    assert _closest(0.99 * d, s, mode, 1.0, 3.0) < r_c


def test_head_on_turning_at_once_beats_every_bang_bang_policy():
    """Brute force over UAV 1's bang-bang turns with up to two switches (non-cooperative):
    none avoids from 0.995 of the exact head-on distance."""
    r_c = 0.1226
    d = 0.995 * rc.exact_head_on(r_c, 1.0, "non-cooperative")
    kin = agent_kinematics()
    dt = 2e-3
    switches = np.linspace(0.0, 1.2, 13)
    best = 0.0
    for first in (1.0, -1.0):
        for t1 in switches:
            for t2 in switches[switches >= t1]:
                X = np.array([[0.0, 0.0, 0.0, 0.0, 0.0], [d, 0.0, 0.0, math.pi, 0.0]])
                closest = math.inf
                for k in range(int(1.6 / dt)):
                    t = k * dt
                    u = first if t < t1 else (-first if t < t2 else first)
                    closest = min(closest, float(np.hypot(*(X[1, :2] - X[0, :2]))))
                    rates = np.stack(kin(X[:, 3], X[:, 4], np.ones(2), np.array([u, 0.0]),
                                         np.zeros(2)), axis=1)
                    X = X + dt * rates
                best = max(best, closest)
    assert best < r_c


@pytest.fixture(scope="module")
def small_sets():
    return {m: rc.unsafe_set(SMALL, m, SMALL_GRID) for m in rc.MODES}


def test_small_grid_head_on_within_its_error_bound_of_the_exact_value(small_sets):
    for mode in ("cooperative", "non-cooperative"):
        res = small_sets[mode]
        fig = res.figures["head_on_distance"]
        exact = res.exact_head_on
        assert res.table.converged
        # the grid over-approximates the tube (the safe side) ...
        assert fig.values[-1] >= exact - 1e-3
        # ... and its Richardson bound covers the error (times the usual safety factor 3)
        assert abs(fig.values[-1] - exact) <= 3 * fig.error_bound + 1e-3, (mode, fig, exact)


def test_modes_are_ordered_cooperative_inside_non_cooperative_inside_adversarial(small_sets):
    """Both UAVs avoiding can do what one can; a UAV holding its course is one choice of the
    adversary: the tubes nest (up to the grids' error)."""
    ho = {m: small_sets[m].figures["head_on_distance"].values[-1] for m in rc.MODES}
    assert ho["cooperative"] < ho["non-cooperative"] < ho["adversarial"]


def test_adversary_mirroring_catches_from_two_turn_radii_head_on(small_sets):
    """An adversary that mirrors UAV 1's turns about the perpendicular bisector keeps the two
    at equal ordinates, ``x_2 = d - x_1``; UAV 1 gets at most one turn radius ahead, so the
    pair collides from ``d <= 2 + r_c``: the adversarial tube holds that head-on line."""
    res = small_sets["adversarial"]
    tab = res.table
    assert res.figures["head_on_distance"].values[-1] >= 2.0 + SMALL.r_c - res.error_bound - 0.05
    assert tab.converged


def test_cooperative_value_is_symmetric_in_the_two_uavs(small_sets):
    """Seen from UAV 2 the state is ``(r, d2 - pi, d1 - pi)``; with equal UAVs the cooperative
    game is the same game, so its value is too (a shift by half the nodes on each axis)."""
    v = small_sets["cooperative"].table.values
    n = v.shape[1]
    swapped = np.roll(np.roll(np.swapaxes(v, 1, 2), -n // 2, axis=1), -n // 2, axis=2)
    assert np.max(np.abs(swapped - v)) < 2e-3


def test_grid_verdict_against_brute_force_bang_bang_from_sampled_states(small_sets):
    """Non-cooperative: from sampled states clearly inside (h < -2e) no bang-bang turn of UAV
    1 with up to two switches avoids; from states clearly outside (h > 2e) one of them does."""
    from swarmstab.stability.safety import interpolate

    res = small_sets["non-cooperative"]
    tab, err = res.table, max(res.error_bound, 0.02)
    packed = tab.packed()
    rng = np.random.default_rng(5)
    r = rng.uniform(SMALL.r_c, 0.8 * tab.r_hi, 4000)
    a1 = rng.uniform(-math.pi, math.pi, 4000)
    a2 = rng.uniform(-math.pi, math.pi, 4000)
    h = interpolate(packed, tab.r_lo, tab.r_hi, r, a1, a2)[0]
    inside = np.nonzero(h < -2 * err)[0][:6]
    outside = np.nonzero((h > 2 * err) & (h < 0.3))[0][:6]
    assert inside.size == 6 and outside.size == 6
    times = np.linspace(0.0, 2.0, 9)
    dt = 5e-3

    def best_closest(k: int) -> float:
        best = 0.0
        for first in (1.0, -1.0):
            for t1 in times:
                for t2 in times[times >= t1]:
                    p1, h1 = np.zeros(2), a1[k]
                    p2, h2 = np.array([r[k], 0.0]), a2[k]
                    closest = r[k]
                    for step in range(int(2.5 / dt)):
                        t = step * dt
                        u = first if t < t1 else (-first if t < t2 else first)
                        p1 = p1 + dt * np.array([math.cos(h1), math.sin(h1)])
                        h1 += dt * u
                        p2 = p2 + dt * np.array([math.cos(h2), math.sin(h2)])
                        closest = min(closest, float(np.hypot(*(p2 - p1))))
                    best = max(best, closest)
        return best

    for k in inside:
        assert best_closest(k) < SMALL.r_c + 0.02, (r[k], a1[k], a2[k], h[k])
    for k in outside:
        assert best_closest(k) > SMALL.r_c, (r[k], a1[k], a2[k], h[k])


def test_tables_are_stored_and_read_back(small_sets):
    again = rc.value_table(SMALL.r_c, "cooperative", 1.0, SMALL_GRID)
    assert again.cached
    assert np.array_equal(again.values, small_sets["cooperative"].table.values)


def test_observed_order_of_a_known_sequence():
    h = (2 * math.pi / 16, 2 * math.pi / 24, 2 * math.pi / 36)
    f = tuple(1.0 + 0.7 * x**2 for x in h)
    p, bound = rc.observed_order(f, h)  # type: ignore[arg-type]
    assert p is not None and abs(p - 2.0) < 1e-8
    assert abs(bound - (f[2] - 1.0)) < 1e-10


@pytest.mark.parametrize("grid, message", [(13, "even"), (10, "even"), (200, "even"),
                                           (12, "too coarse")])
def test_bad_grids_are_refused(grid, message):
    with pytest.raises(InputError, match=message):
        rc.check_grid(grid, rc.EncounterParams(V=20.0, eta_H_max=4.905, R_c=10.0).r_c, 1.0,
                      "cooperative")


@pytest.mark.parametrize("kwargs, message", [
    (dict(V=-1.0, eta_H_max=4.9, R_c=10.0), "speed"),
    (dict(V=20.0, eta_H_max=4.9, R_c=10.0, V2=200.0), "speed ratio"),
    (dict(V=20.0, eta_H_max=4.9, R_c=500.0), "turn radii"),
])
def test_bad_encounters_are_refused(kwargs, message):
    with pytest.raises(InputError, match=message):
        rc.EncounterParams(**kwargs)


@pytest.mark.slow
@pytest.mark.parametrize("mode", ["cooperative", "non-cooperative"])
def test_default_grid_head_on_within_one_percent_of_exact(mode):
    res = rc.unsafe_set(rc.EncounterParams(V=20.0, eta_H_max=4.905, R_c=10.0), mode)
    ho = res.figures["head_on_distance"].values[-1]
    assert abs(ho / res.exact_head_on - 1.0) < 0.01
    assert all(t.converged for t in res.tables)
