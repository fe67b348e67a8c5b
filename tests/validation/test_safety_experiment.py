"""The safety experiment at reduced size: pairs started outside the filter's tube never
collide, the adversarial set is tight from inside, and the filter removes the head-on
preset's collisions that the rules alone make."""

from __future__ import annotations

import pytest

from swarmstab.stability import backends
from swarmstab.validation import safety

pytest.importorskip("hj_reachability")
GRID = 40


@pytest.mark.parametrize("mode", ["non-cooperative", "cooperative"])
def test_pairs_outside_the_tube_never_collide(mode):
    row = safety.pair_case(mode, count=3, seed=4, grid=GRID)[0]
    assert row["runs"] == 3 and row["collisions_within"] == 0
    assert row["d_min_within"] > safety.R_C


def test_adversary_collides_from_inside_its_set():
    row = safety.pair_case("adversarial", count=3, seed=2, inside=True, grid=GRID)[0]
    assert row["collisions_within"] >= 2, row


@pytest.mark.skipif(not backends.numba_available(), reason="numba does not import")
def test_swarm_case_with_and_without_the_filter():
    rows = {s: safety.swarm_case("preset:gca-2d-head-on", s, seeds=2, horizon=160.0)[0]
            for s in ("none", "hj")}
    assert rows["none"]["runs_with_collision_within"] > 0
    assert rows["hj"]["runs_with_collision_within"] == 0
    assert rows["hj"]["runs_with_collision_between"] == 0
    assert rows["hj"]["override_fraction"] > 0 == rows["none"]["override_fraction"]


def test_quick_tasks_hold_a_colliding_filter_off_case_and_its_twin():
    keys = [t.key for t in safety.tasks(quick=True)]
    assert "preset:gca-2d-head-on,none,seeds=3" in keys
    assert "preset:gca-2d-head-on,hj,seeds=3" in keys
