"""Basin atlases: deterministic images, independent of how the grid is cut into tasks, and the
mirror symmetry of the dynamics."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from swarmstab.validation import basins


def test_images_do_not_depend_on_the_blocks():
    one = basins.basin_block("headings", 6, 0, 6, 20.0, 1.0, 300.0)
    parts = [r for start in (0, 2, 4) for r in basins.basin_block("headings", 6, start, 2,
                                                                   20.0, 1.0, 300.0)]
    again = basins.basin_block("headings", 6, 0, 6, 20.0, 1.0, 300.0)
    assert np.array_equal(basins.image(one, "headings"), basins.image(parts, "headings"))
    assert one == again


def test_summary_fractions_add_up():
    rows = basins.summarise(basins.basin_block("position", 4, 0, 4, 20.0, 1.0, 300.0))
    assert abs(sum(r["fraction"] for r in rows) - 1.0) < 1e-12
    for r in rows:
        assert r["ci_low"] <= r["fraction"] <= r["ci_high"]


def test_the_mirror_image_of_a_circle_is_a_mirror_circle():
    """Reflecting a start in the x axis (y -> -y, psi -> -psi) reflects the run: a
    counter-clockwise circle becomes a clockwise one."""
    from swarmstab.stability.scenario import Group
    from swarmstab.stability.simulate import simulate
    from swarmstab.validation.pair import cohesion_scenario

    sc = replace(cohesion_scenario(3, 20.0, 1.0, dims=2, horizon=900.0), record_every=10,
                 groups=(Group(name="A", size=3),))
    X = basins.initial_states("headings", np.array([-2.0]), np.array([-1.0]), 20.0, 1.0)
    M = X.copy()
    M[..., 1] *= -1
    M[..., 3] *= -1
    res = simulate(sc, seeds=[0, 1], X0=np.concatenate([X, M]))
    keep = res.times >= 0.8 * 900.0
    a, b = (basins.outcome_of(res.states[i, keep]) for i in range(2))
    assert {a, b} == {"circle", "mirror circle"}
