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


def _item(items, label):
    return next(e for e in items if e.equation == label)


def test_computed_verdicts_follow_the_printed_facts(monkeypatch):
    """Each computed verdict flips when the printed fact it rests on is replaced by the
    derived one (the builders run on the patched paper data, outside the store)."""
    from swarmstab.derivations import errata

    P = paper
    monkeypatch.setitem(P.RULES, "22", P.PrintedItem(
        "22", "corrected", sp.atan((P.Y_i - P.Y_C) / (P.X_i - P.X_C))))
    monkeypatch.setitem(P.RULES, "23", P.PrintedItem(
        "23", "sign flipped", sp.atan((P.Z_C - P.Z_i) / sp.sqrt((P.X_C - P.X_i)**2
                                                              + (P.Y_C - P.Y_i)**2))))
    monkeypatch.setitem(P.RULES, "12", P.PrintedItem(
        "12", "atan2", sp.atan2(P.Y_C - P.Y_i, P.X_C - P.X_i)))
    rules = errata._item_rules()
    assert _item(rules, "22").verdict == "agrees"
    assert _item(rules, "23").verdict == "error"
    assert _item(rules, "12").verdict == "agrees"

    lhs, _ = P.NUAV["55"].expr
    j = sp.Symbol("j", integer=True, positive=True)
    corrected = k / (P.n - 1) * (-sp.Sum(P.theta_j[j], (j, 1, P.n - 1))
                                 + sp.Sum(P.theta_CC[j], (j, 1, P.n - 1)))
    monkeypatch.setitem(P.NUAV, "55", P.PrintedItem("55", "corrected", (lhs, corrected)))
    assert _item(errata._item_nuav(), "55").verdict == "agrees"

    section5 = dict(P.SECTION_5)
    section5["5.1 speed"] = P.PrintedItem("section 5.1 speed", "V = 20 m/s",
                                          values={"V": 20, "unit": "m s^-1"})
    raised = {"nominal": {"w_c": 0.25, "w_h": 0.7}, "alien": {"w_c": 0.5, "w_h": 0.35}}
    section5["5.1 weights"] = P.PrintedItem("w", "w", values=raised)
    section5["5.2 weights"] = P.PrintedItem("w", "w", values=raised)
    monkeypatch.setattr(P, "SECTION_5", section5)
    items = errata._item_31_and_section5()
    assert _item(items, "section 5.1 speed").verdict == "agrees"
    assert _item(items, "section 3.1 w_c").verdict == "agrees"


def test_reduction_verdicts_against_plane_geometry():
    """Independent of the SymPy checks: three UAVs on a unit circle, 120 degrees apart. The
    mean distance to the others (the printed (44)) is sqrt(3); the distance to their
    centroid is 3/2; the centroid of the others moves at V/2 (the printed (54) assumes V)."""
    p = [np.array([np.cos(a), np.sin(a)]) for a in 2 * np.pi * np.arange(3) / 3]
    mean = (np.linalg.norm(p[1] - p[0]) + np.linalg.norm(p[2] - p[0])) / 2
    true = np.linalg.norm((p[1] + p[2]) / 2 - p[0])
    v = [np.array([-np.sin(a), np.cos(a)]) for a in 2 * np.pi * np.arange(3) / 3]
    leader = np.linalg.norm((v[1] + v[2]) / 2)
    assert mean == pytest.approx(np.sqrt(3)) and true == pytest.approx(1.5)
    assert leader == pytest.approx(0.5)
    assert erratum("44-46").verdict == "error" and erratum("54").verdict == "error"


def test_every_item_says_what_it_rests_on():
    from swarmstab.derivations.errata import BASES

    items = derive_errata()
    assert {e.basis for e in items} <= set(BASES)
    # the prose readings are labelled as such
    assert erratum("26").basis == "reading of prose"
    assert erratum("22").basis == "computation"
