"""Each rule in isolation against hand-computed geometry, angle wrap, and the GCA turn rule."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from swarmstab.derivations import avoidance as sym_avoidance
from swarmstab.stability.angles import wrap
from swarmstab.stability.avoidance import turn_direction
from swarmstab.stability.scenario import Weights
from tests.stability.helpers import commands, one_group

K = 2.0
BIG = 1e6  # no load-factor limit in these hand-computed cases (k pi is a few m/s^2)


def _sc(size, **w):
    weights = Weights(**{"w_c": 0.0, "w_f": 0.0, "w_h": 0.0, "w_d": 0.0, "w_a": 0.0, **w})
    return one_group(size, dims=3, weights=weights, k=K, eta_H_max=BIG, eta_V_max=BIG,
                     cohesion_zone="all")


def _far_home(n):
    return np.tile([1e12, 0.0, 0.0], (n, 1))


def test_cohesion_pursues_the_centroid():
    # UAV 0 at the origin heading east; neighbours at (0, 100) and (0, 300): centroid north
    X = [[0, 0, 0, 0, 0], [0, 100, 0, 0, 0], [0, 300, 0, 0, 0]]
    eta_H, eta_V = commands(_sc(3, w_c=0.5), X, _far_home(3))
    assert eta_H[0] == pytest.approx(K * 0.5 * np.pi / 2)
    assert eta_V[0] == pytest.approx(0.0)


def test_cohesion_pitch_toward_a_higher_centroid():
    X = [[0, 0, 0, 0, 0], [100, 0, 100, 0, 0]]  # neighbour 45 degrees up, dead ahead
    eta_H, eta_V = commands(_sc(2, w_c=1.0), X, _far_home(2))
    assert eta_H[0] == pytest.approx(0.0, abs=1e-12)
    assert eta_V[0] == pytest.approx(K * np.pi / 4)


def test_dispersion_moves_away_inside_d_min():
    # neighbour 50 m to the north-east of UAV 0, inside d_min = 125: away is south-west
    X = [[0, 0, 0, np.pi, 0], [50 / np.sqrt(2), 50 / np.sqrt(2), 0, 0, 0]]
    eta_H, _ = commands(_sc(2, w_d=0.5), X, _far_home(2))
    expected = K * 0.5 * wrap(np.array(-3 * np.pi / 4 - np.pi))  # heading pi, target -3pi/4
    assert eta_H[0] == pytest.approx(float(expected))


def test_dispersion_ignores_neighbours_beyond_d_min():
    X = [[0, 0, 0, 0, 0], [0, 200, 0, 0, 0]]
    eta_H, _ = commands(_sc(2, w_d=0.5), X, _far_home(2))
    assert eta_H[0] == 0.0


def test_homing_turns_the_short_way_across_pi():
    # heading 179 deg, source at -179 deg bearing: a +2 deg turn, not -358
    X = [[0, 0, 0, np.radians(179), 0]]
    home = [[1000 * np.cos(np.radians(-179)), 1000 * np.sin(np.radians(-179)), 0]]
    eta_H, _ = commands(_sc(1, w_h=1.0), X, home)
    assert eta_H[0] == pytest.approx(K * np.radians(2), rel=1e-9)


def test_alignment_uses_the_circular_mean():
    # neighbours heading 170 and -170 deg: their mean heading is 180; UAV 0 flies 180
    X = [[0, 0, 0, np.pi, 0], [0, 100, 0, np.radians(170), 0], [0, -100, 0, np.radians(-170), 0]]
    eta_H, _ = commands(_sc(3, w_a=1.0), X, _far_home(3))
    assert eta_H[0] == pytest.approx(0.0, abs=1e-12)


def test_following_with_one_neighbour_pursues_it():
    X = [[0, 0, 0, 0, 0], [0, 100, 0, 0, 0]]  # nearest = random = the only neighbour
    eta_H, _ = commands(_sc(2, w_f=1.0), X, _far_home(2))
    assert eta_H[0] == pytest.approx(K * np.pi / 2)


def test_following_combines_nearest_and_random_by_circular_mean():
    # nearest straight east (50 m), the other north (100 m): the mean is 0 or 45 degrees
    X = [[0, 0, 0, 0, 0], [50, 0, 0, 0, 0], [0, 100, 0, 0, 0]]
    eta_H, _ = commands(_sc(3, w_f=1.0), X, _far_home(3))
    assert min(abs(eta_H[0]), abs(eta_H[0] - K * np.pi / 4)) < 1e-12


def test_coincident_uavs_have_no_direction():
    X = [[0, 0, 0, 0, 0], [0, 0, 0, 1.0, 0]]  # R = 0
    eta_H, eta_V = commands(_sc(2, w_c=1.0, w_f=1.0, w_d=1.0), X, _far_home(2))
    assert np.all(eta_H == 0) and np.all(eta_V == 0)


def test_empty_neighbourhood_leaves_only_homing():
    X = [[0, 0, 0, 0, 0], [5000, 0, 0, 0, 0]]  # out of rho = 600
    eta_H, _ = commands(_sc(2, w_c=1.0, w_f=1.0, w_d=1.0, w_a=1.0), X, _far_home(2))
    assert np.all(eta_H == 0)


def test_load_factor_limit_clips():
    X = [[0, 0, 0, 0, 0], [-100, 1, 0, 0, 0]]  # target almost straight behind
    sc = one_group(2, weights=Weights(w_c=1.0, w_f=0, w_h=0, w_d=0), k=K, eta_H_max=1.5,
                   cohesion_zone="all")
    eta_H, _ = commands(sc, X, _far_home(2))
    assert eta_H[0] == pytest.approx(1.5)


@settings(max_examples=200, deadline=None)
@given(st.floats(-1e4, 1e4, allow_nan=False))
def test_wrap_range_and_congruence(a):
    w = float(wrap(np.array(a)))
    assert -np.pi < w <= np.pi
    assert np.isclose(np.cos(w), np.cos(a), atol=1e-9) and np.isclose(np.sin(w), np.sin(a),
                                                                       atol=1e-9)


def test_wrap_endpoints():
    assert wrap(np.array(np.pi)) == np.pi and wrap(np.array(-np.pi)) == np.pi


@settings(max_examples=150, deadline=None)
@given(st.floats(-10, 10), st.floats(-500, 500), st.floats(-500, 500))
def test_vectorised_turn_rule_matches_the_derivation_table(heading, dx, dy):
    # The sectors' bounds are the odd multiples of pi/4; the float rule's are the doubles
    # nearest them, so a heading that is such a double lies on a bound there and just beside
    # it in exact arithmetic (hypothesis found fl(pi/4) itself): the readings may differ
    # within an ulp of a bound, and only there.
    assume(abs(math.remainder(heading - math.pi / 4, math.pi / 2)) > 1e-9)
    ours = turn_direction(np.array([heading]), np.array([[dx], [dy], [0.0]]),
                          np.zeros((3, 1)))[0]
    ref = sym_avoidance.turn_direction(sp.Float(heading, 30), dx, dy)
    assert ours == ref


@pytest.mark.parametrize("sector", range(4))
def test_gca_turn_increases_separation_in_every_region(sector):
    """Every region, both sides: after psi + f_1 pi/2 the compared coordinate separates."""
    s = sym_avoidance.TURN_SECTORS[sector]
    lo, hi = float(s.lo), float(s.hi)
    for heading in np.linspace(lo, hi, 9)[:-1]:
        for side in (-1.0, 1.0):
            ref = np.array([[side if s.coordinate == "x" else 0.3],
                            [side if s.coordinate == "y" else 0.3], [0.0]])
            f1 = turn_direction(np.array([heading]), ref * 100, np.zeros((3, 1)))[0]
            new = heading + f1 * np.pi / 2
            rate = np.cos(new) if s.coordinate == "x" else np.sin(new)
            assert rate * side > 0.7
