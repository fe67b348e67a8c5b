"""Errata verdicts, held against the hand analysis recorded here and independent numerics."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from swarmstab.derivations import avoidance, paper
from swarmstab.derivations.errata import VERDICTS, derive_errata, erratum, turn_table_row_effects
from swarmstab.derivations.symbols import V1, V2, R, V, k

# Verdicts from working each item by hand (see the issue note); the code must reach the same.
EXPECTED = {
    "32": "agrees", "33": "agrees", "34": "typo", "35": "agrees", "36": "agrees",
    "37": "agrees", "38": "agrees", "section 4.1 equilibrium": "agrees", "39": "error",
    "40": "error", "41": "agrees", "section 4.1 stability": "agrees", "44-46": "error",
    "51": "error", "54": "error", "55": "typo", "57": "error", "section 4.3": "error",
    "22": "error", "23": "agrees", "28": "error", "31": "error", "section 5.1 speed": "typo",
    "section 3.1 w_c": "error", "26": "ambiguous",
}


def test_every_item_is_well_formed():
    items = derive_errata()
    labels = [e.equation for e in items]
    assert len(labels) == len(set(labels))
    for e in items:
        assert e.verdict in VERDICTS
        assert e.printed and e.derived and e.consequence and e.evidence


@pytest.mark.parametrize(("label", "verdict"), sorted(EXPECTED.items()))
def test_verdict(label, verdict):
    assert erratum(label).verdict == verdict


def test_printed_39_is_unstable_numerically():
    """numpy on the printed matrix at V = 20, k = 1: a root in the right half plane."""
    R0 = 4 * 20.0**2 / (np.pi * 1.0)
    A = np.array(paper.JACOBIAN_39.expr.subs({V1: 20, V2: 20, k: 1, R: R0}), dtype=float)
    assert np.max(np.linalg.eigvals(A).real) > 1e-3
    assert "1 eigenvalue" in erratum("39").consequence


def test_printed_43_radius_is_wrong_for_three_uavs():
    """Three UAVs on a circle of radius r = 2V^2/(k pi) about their centroid are a distance
    3r/2 from the centroid of the other two (plane geometry), not 2V^2 n/(k pi) = 3r."""
    r = 1.0
    p = [np.array([np.cos(a), np.sin(a)]) * r for a in 2 * np.pi * np.arange(3) / 3]
    true_distance = np.linalg.norm((p[1] + p[2]) / 2 - p[0])
    printed = float(paper.STEADY_STATE_43.expr.subs({V: 1, k: 1, sp.Symbol("n", integer=True,
                    positive=True): 3})) * (np.pi / 2)  # in units of r = 2V^2/(k pi)
    assert true_distance == pytest.approx(1.5)
    assert printed == pytest.approx(3.0)


def test_printed_turn_table_rows():
    """Worked by hand: in the north sector f_1 = +1 turns west, toward X_ca when x >= X_ca."""
    effects = dict(turn_table_row_effects())
    assert effects[1] == "decreases" and effects[2] == "decreases"
    assert effects[3] == "increases"
    assert effects[6] == "decreases" and effects[7] == "decreases"


@settings(max_examples=200, deadline=None)
@given(st.floats(-np.pi / 4, 7 * np.pi / 4 - 1e-9), st.floats(-1e3, 1e3), st.floats(-1e3, 1e3))
def test_prose_turn_rule_increases_separation_everywhere(heading, dx, dy):
    """In every sector, the compared coordinate's separation grows after psi + f_1 pi/2."""
    h = sp.Float(heading, 30)
    f1 = avoidance.turn_direction(h, dx, dy)
    sector = avoidance.sector_of(h)
    offset = dx if sector.coordinate == "x" else dy
    new = heading + f1 * np.pi / 2
    rate = np.cos(new) if sector.coordinate == "x" else np.sin(new)
    sign = 1.0 if offset >= 0 else -1.0
    assert rate * sign >= np.sqrt(0.5) - 1e-9  # at least V cos(45 deg) of separation rate


def test_pitch_rule_climbs_above():
    assert avoidance.pitch_direction(5.0) == 1 and avoidance.pitch_direction(-5.0) == -1
