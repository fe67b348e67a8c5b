"""The readings of the paper's ambiguous items and the dispersion variants, on constructed
geometry: each level against hand-computed angles or a second (SymPy) evaluation of the
printed rows. The backends' agreement under every reading is in test_backends/test_swarm."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from swarmstab.derivations import paper
from swarmstab.derivations.errors import InputError
from swarmstab.stability.angles import arctan_azimuth, wrap
from swarmstab.stability.avoidance import turn_direction
from swarmstab.stability.scenario import PRESETS, Weights
from tests.stability.helpers import commands, one_group

K = 2.0
BIG = 1e6


def _sc(size, **kw):
    w = {k: kw.pop(k) for k in list(kw) if k.startswith("w_")}
    weights = Weights(**{"w_c": 0.0, "w_f": 0.0, "w_h": 0.0, "w_d": 0.0, "w_a": 0.0, **w})
    return one_group(size, dims=3, weights=weights, k=K, eta_H_max=BIG, eta_V_max=BIG,
                     cohesion_zone="all", **kw)


def _far_home(n):
    return np.tile([1e12, 0.0, 0.0], (n, 1))


def _heading_target(eta_H: float, heading: float, weight: float) -> float:
    """The required azimuth of a single rule from its command (the error is wrapped)."""
    return float(wrap(np.array(heading + eta_H / (K * weight))))


@pytest.mark.parametrize("dx, dy, expected", [
    (-1.0, 0.0, 0.0), (1.0, 1.0, math.pi / 4), (-1.0, -1.0, math.pi / 4),
    (-1.0, 1.0, -math.pi / 4), (0.0, 2.0, math.pi / 2), (0.0, -2.0, -math.pi / 2),
    (0.0, 0.0, 0.0)])
def test_arctan_reading_loses_the_quadrant(dx, dy, expected):
    assert float(arctan_azimuth(np.array(dx), np.array(dy))) == pytest.approx(expected)


def test_arctan_cohesion_turns_away_from_a_centroid_behind():
    # the centroid straight behind (west): atan2 says turn to pi, arctan says 0 (no turn)
    X = [[0, 0, 0, 0.3, 0], [-200, 0, 0, 0, 0]]
    for reading, target in (("atan2", math.pi), ("arctan", 0.0)):
        eta_H, _ = commands(_sc(2, w_c=1.0, azimuth=reading), X, _far_home(2))
        assert _heading_target(eta_H[0], 0.3, 1.0) == pytest.approx(wrap(np.array(target)))


def test_printed_22_mirrors_the_direction_about_the_x_axis():
    # the centroid 50 m at +45 deg: away is -135 deg; the printed ratio gives arctan(-1) = -45
    X = [[0, 0, 0, 0.0, 0], [50 / math.sqrt(2), 50 / math.sqrt(2), 0, 0, 0]]
    printed = float(sp.atan(sp.Rational(-1, 1)))  # arctan((Y_i - Y_C)/(X_C - X_i))
    for reading, target in (("corrected", -3 * math.pi / 4), ("printed", printed)):
        eta_H, _ = commands(_sc(2, w_d=1.0, eq22=reading), X, _far_home(2))
        assert _heading_target(eta_H[0], 0.0, 1.0) == pytest.approx(target)


def test_dispersion_variants_flee_the_centroid_the_nearest_or_the_weighted_point():
    # neighbours at (30, 0) and (0, -50), both inside d_min = 125
    X = [[0, 0, 0, 0.0, 0], [30, 0, 0, 0, 0], [0, -50, 0, 0, 0]]
    w1, w2 = 1 / 30**2, 1 / 50**2
    weighted = np.array([30 * w1, -50 * w2]) / (w1 + w2)
    expected = {"centroid": math.atan2(25, -15), "nearest": math.pi,
                "inverse-square": math.atan2(-weighted[1], -weighted[0])}
    for kind, target in expected.items():
        eta_H, _ = commands(_sc(3, w_d=1.0, dispersion=kind), X, _far_home(3))
        assert _heading_target(eta_H[0], 0.0, 1.0) == pytest.approx(target), kind


def test_nearest_dispersion_ignores_a_nearest_neighbour_beyond_d_min():
    X = [[0, 0, 0, 0.0, 0], [200, 0, 0, 0, 0]]
    eta_H, _ = commands(_sc(2, w_d=1.0, dispersion="nearest"), X, _far_home(2))
    assert eta_H[0] == 0.0


def test_arithmetic_mean_of_headings_fails_across_pi():
    # neighbours heading 170 and -170 deg: circular mean 180, arithmetic mean 0
    X = [[0, 0, 0, math.pi, 0], [0, 100, 0, math.radians(170), 0],
         [0, -100, 0, math.radians(-170), 0]]
    for mean, target in (("circular", math.pi), ("arithmetic", 0.0)):
        eta_H, _ = commands(_sc(3, w_a=1.0, angle_mean=mean), X, _far_home(3))
        assert abs(float(wrap(np.array(_heading_target(eta_H[0], math.pi, 1.0) - target)))) \
            < 1e-9


def test_arithmetic_following_mean_across_pi():
    # nearest at bearing 170 deg, the only other at -170 deg; whichever is drawn, the arithmetic
    # mean is one of 0 (both) or +-170 (one of them twice)
    X = [[0, 0, 0, 0.0, 0], [100 * math.cos(math.radians(170)), 100 * math.sin(math.radians(170)),
                             0, 0, 0],
         [200 * math.cos(math.radians(-170)), 200 * math.sin(math.radians(-170)), 0, 0, 0]]
    eta_H, _ = commands(_sc(3, w_f=1.0, angle_mean="arithmetic"), X, _far_home(3))
    target = _heading_target(eta_H[0], 0.0, 1.0)
    assert min(abs(target), abs(abs(target) - math.radians(170))) < 1e-9
    eta_C, _ = commands(_sc(3, w_f=1.0), X, _far_home(3))
    circ = _heading_target(eta_C[0], 0.0, 1.0)
    assert min(abs(abs(circ) - math.pi), abs(circ - math.radians(170))) < 1e-9


def _printed_f1(heading: sp.Expr, x, y, X_ca, Y_ca, last: bool) -> int:
    """Second evaluation of the printed table (28), with SymPy relations."""
    h = sp.Mod(heading, 2 * sp.pi)
    values = {"x": x, "y": y, "X_ca": X_ca, "Y_ca": Y_ca}
    f1 = 0
    for row in paper.TURN_TABLE_28:
        lo, hi = sp.Mod(row.lo, 2 * sp.pi), sp.Mod(row.hi, 2 * sp.pi)
        after = sp.Ge(h, lo) if row.lo_inclusive else sp.Gt(h, lo)
        before = sp.Le(h, hi) if row.hi_inclusive else sp.Lt(h, hi)
        inside = bool(after) and bool(before) if lo < hi else bool(after) or bool(before)
        a, b = values[row.coordinate], values[row.reference]
        side = a >= b if row.comparison == ">=" else a < b
        if inside and side:
            f1 = row.value
            if not last:
                break
    return f1


@settings(max_examples=80, deadline=None)
@given(st.integers(0, 359), st.floats(-500, 500), st.floats(-500, 500),
       st.floats(-500, 500), st.floats(-500, 500))
def test_printed_turn_table_readings_match_a_second_evaluation(deg, x, y, X_ca, Y_ca):
    heading = sp.pi * sp.Rational(2 * deg + 1, 360)  # odd half-degrees: off the row ends
    for reading in ("printed-first", "printed-last"):
        ours = turn_direction(np.array([float(heading)]), np.array([[x], [y], [0.0]]),
                              np.array([[X_ca], [Y_ca], [0.0]]), reading)[0]
        assert ours == _printed_f1(heading, x, y, X_ca, Y_ca, reading == "printed-last")


def test_printed_turn_table_turns_toward_the_alien_where_the_prose_turns_away():
    # heading north (90 deg), the UAV east of the alien centroid: the prose turns east (+x
    # grows, f_1 = -1 for a right turn), printed row 1 gives f_1 = +1 (west, toward it)
    h = np.array([math.pi / 2])
    own, alien = np.array([[10.0], [0.0], [0.0]]), np.zeros((3, 1))
    assert turn_direction(h, own, alien, "prose")[0] == -1
    assert turn_direction(h, own, alien, "printed-first")[0] == 1


def test_eq31_printed_allows_the_printed_distances():
    ica = PRESETS["ica-3d"]
    from dataclasses import replace
    with pytest.raises(InputError, match="d1 > d2"):
        replace(ica, d1=100.0, d2=200.0)
    sc = replace(ica, d1=100.0, d2=200.0, eq31="printed")
    assert (sc.d1, sc.d2) == (100.0, 200.0)
