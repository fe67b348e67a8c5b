"""Metrics on constructed configurations with known answers."""

from __future__ import annotations

import numpy as np

from swarmstab.stability.metrics import CollisionTracker, frame_metrics


def test_frame_metrics_of_a_known_configuration():
    # group 0: square of side 10 centred at 0, all heading east; group 1: one pair 50 m away
    P0 = np.array([[5, 5, 0], [-5, 5, 0], [-5, -5, 0], [5, -5, 0]], float)
    P1 = np.array([[55, 0, 0], [75, 0, 0]], float)
    states = np.zeros((1, 1, 6, 5))
    states[0, 0, :4, :3], states[0, 0, 4:, :3] = P0, P1
    states[0, 0, 4:, 3] = np.pi  # group 1 heads west
    group = np.array([0, 0, 0, 0, 1, 1])
    course = np.zeros((6, 2))
    course[4:, 0] = np.pi
    m = frame_metrics(states, group, 2, course)
    assert np.allclose(m["d_min_within"][0, 0], [10.0, 20.0])
    assert np.isclose(m["d_min_between"][0, 0], np.hypot(50, 5))
    assert np.allclose(m["c_max"][0, 0], [np.sqrt(50), 10.0])
    assert np.allclose(m["order"][0, 0], 1.0) and np.allclose(m["heading_deviation"], 0.0)


def test_collision_events_and_safety():
    t = CollisionTracker(runs=1, n=3, radius=10.0, group=np.zeros(3, dtype=int))
    I, J = np.array([0, 1, 0, 2, 1, 2]), np.array([1, 0, 2, 0, 2, 1])
    same = np.ones(6, dtype=bool)
    for d01 in (20.0, 5.0, 4.0, 30.0, 3.0):  # pair (0, 1) enters the radius twice
        t.update(I, J, np.array([d01, d01, 50, 50, 50, 50]), same)
    assert t.events_within[0] == 2 and t.events_between[0] == 0
    assert t.min_separation[0] == 3.0
    assert np.isclose(t.safety(3)[0], 2 / 3)


def test_contacts_split_by_group_and_run():
    """Keys I*M + J of two runs of three UAVs (groups 0, 0, 1): a between-group pair of run 1
    enters once, a within-group pair of run 0 enters, leaves and enters again."""
    t = CollisionTracker(runs=2, n=3, radius=10.0, group=np.array([0, 0, 1, 0, 0, 1]))
    M = 6
    within0, between1 = 0 * M + 1, 4 * M + 5
    for keys in ([within0], [within0, between1], [between1], [within0, between1]):
        t.record_contacts(np.array(keys, dtype=np.int64))
    assert list(t.events_within) == [2, 0] and list(t.events_between) == [0, 1]
    assert [p.tolist() for p in t.pairs_per_run()] == [[[0, 1]], [[1, 2]]]
