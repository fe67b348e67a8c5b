"""The safety filter: its 1-D solve against brute force, the table lookup, the 3D leave-out,
the two backends against each other, and zero collisions where the rules alone collide."""

from __future__ import annotations

import math
import sys
from dataclasses import replace

import numpy as np
import pytest

from swarmstab.derivations.errors import InputError
from swarmstab.stability import backends, safety
from swarmstab.stability.scenario import PRESETS
from swarmstab.stability.simulate import simulate

pytest.importorskip("hj_reachability")

#: A grid that resolves the presets' 10 m collision radius and solves in seconds.
GRID = 40


def _brute(u_r: float, c: np.ndarray, b: np.ndarray) -> float:
    u = np.linspace(-1.0, 1.0, 200_001)
    g = np.min(c[:, None] + b[:, None] * u[None, :], axis=0)
    ok = g >= 0
    if ok.any():
        return float(u[ok][np.argmin(np.abs(u[ok] - u_r))])
    return float(u[np.argmax(g)])


def test_solve_turn_against_brute_force(rng):
    for _ in range(300):
        k = int(rng.integers(1, 6))
        c, b = rng.normal(size=k), rng.normal(size=k)
        u_r = float(rng.uniform(-1.2, 1.2))
        got, want = safety.solve_turn(float(np.clip(u_r, -1, 1)), c, b), \
            _brute(float(np.clip(u_r, -1, 1)), c, b)
        assert abs(got - want) < 2e-5, (c, b, u_r, got, want)


def test_trilinear_lookup_is_exact_for_multilinear_tables(rng):
    n_r, n_a = 9, 12
    i, j, l_ = np.meshgrid(np.arange(n_r), np.arange(n_a), np.arange(n_a), indexing="ij")
    tab = np.stack([(1 + 0.3 * i) * (2 - 0.1 * j) * (0.5 + 0.2 * l_) * (1 + q)
                    for q in range(4)], axis=-1)
    r_lo, r_hi = 0.1, 1.7
    dr, da = (r_hi - r_lo) / (n_r - 1), 2 * math.pi / n_a
    fi = rng.uniform(0, n_r - 1, 200)
    fj = rng.uniform(0, n_a - 1, 200)  # inside the unwrapped cells
    fl = rng.uniform(0, n_a - 1, 200)
    got = safety.interpolate(tab, r_lo, r_hi, r_lo + fi * dr, -math.pi + fj * da,
                             -math.pi + fl * da)
    want = (1 + 0.3 * fi) * (2 - 0.1 * fj) * (0.5 + 0.2 * fl)
    for q in range(4):
        np.testing.assert_allclose(got[q], (1 + q) * want, rtol=1e-12)
    # periodic: a heading and the same heading plus 2 pi read the same value
    again = safety.interpolate(tab, r_lo, r_hi, r_lo + fi * dr, -math.pi + fj * da - 2 * math.pi,
                               -math.pi + fl * da + 2 * math.pi)
    np.testing.assert_allclose(again[0], got[0], rtol=1e-9)


@pytest.fixture(scope="module")
def table_3d():
    sc = replace(PRESETS["gca-3d"], safety="hj", safety_grid=GRID)
    return safety.filter_table(sc)


def test_3d_pairs_beyond_the_vertical_reach_are_left_out(table_3d):
    """Same horizontal geometry (head-on, 40 m): constrained up to the vertical separation
    that the pitch limits can close within the tube's time, not beyond it."""
    limit = table_3d.param("dz_limit")
    assert math.isfinite(limit) and limit > 10.0
    dz = np.array([0.0, limit * 0.999, limit * 1.001])
    active, _, _ = safety.pair_constraints(table_3d, np.full(3, 40.0), np.zeros(3), dz,
                                           np.zeros(3), np.full(3, math.pi))
    assert active.tolist() == [True, True, False]


def test_head_on_pair_is_turned_and_a_receding_one_is_not(table_3d):
    eta = np.zeros(2)
    I, J = np.array([0, 1]), np.array([1, 0])
    D = np.array([[40.0, -40.0], [0.0, 0.0], [0.0, 0.0]])
    out, changed = safety.filter_commands(table_3d, eta, I, J, D, np.array([0.0, math.pi]))
    assert changed.all() and np.all(np.abs(out) > 0)
    out, changed = safety.filter_commands(table_3d, eta, I, J, D, np.array([math.pi, 0.0]))
    assert not changed.any()


def test_filter_needs_no_jax_once_the_table_is_stored(table_3d, monkeypatch):
    safety.encounter_filter_table.cache_clear()
    monkeypatch.setitem(sys.modules, "hj_reachability", None)  # import fails
    sc = replace(PRESETS["gca-3d"], safety="hj", safety_grid=GRID)
    again = safety.filter_table(sc)
    assert np.array_equal(again.table, table_3d.table)


@pytest.mark.parametrize("field, value, message", [
    ("safety", "cbf", "safety must be one of"), ("safety_mode", "friendly", "safety_mode"),
    ("safety_grid", 13, "even"), ("safety_gamma", 0.0, "safety_gamma"),
    ("safety_margin", -1.0, "safety_margin"),
])
def test_bad_filter_settings_are_refused(field, value, message):
    with pytest.raises(InputError, match=message):
        replace(PRESETS["gca-2d-head-on"], **{"safety": "hj", field: value})


@pytest.mark.skipif(not backends.numba_available(), reason="numba does not import")
@pytest.mark.parametrize("name, sigma, mode", [
    ("gca-2d-head-on", 0.0, "cooperative"), ("ica-2d-case2", 5.0, "non-cooperative"),
    ("gca-3d", 0.0, "adversarial"), ("cohesion-3d-circle", 0.0, "cooperative"),
])
def test_backends_agree_with_the_filter_on(name, sigma, mode):
    from tests.stability.test_backends import assert_same_runs

    sc = replace(PRESETS[name], safety="hj", safety_grid=GRID, safety_mode=mode, sigma=sigma,
                 horizon=40.0, record_every=5)
    a = simulate(sc, seeds=[0, 1], backend="compiled")
    b = simulate(sc, seeds=[0, 1], backend="numpy")
    assert_same_runs(a, b)
    assert np.array_equal(a.overrides, b.overrides)


@pytest.mark.skipif(not backends.numba_available(), reason="numba does not import")
def test_filter_removes_the_rules_collisions_in_the_head_on_preset():
    sc = replace(PRESETS["gca-2d-head-on"], safety_grid=GRID)
    seeds = [0, 1, 2]
    off = simulate(sc, seeds=seeds, backend="compiled")
    on = simulate(replace(sc, safety="hj"), seeds=seeds, backend="compiled")
    assert off.collisions.sum() > 0  # the rules alone collide within the groups
    assert on.collisions.sum() == 0
    assert np.all(on.min_separation >= sc.collision_radius + sc.safety_margin * 0.9)
    assert np.all(on.overrides > 0)


def test_kernel_encounter_module_is_what_the_generator_writes(rng):
    from pathlib import Path

    from swarmstab.stability import compiled
    from swarmstab.stability.kernel_encounter import encounter_drift

    path = Path(compiled.__file__).with_name("kernel_encounter.py")
    assert path.read_text() == compiled.encounter_module_source()
    ref = compiled.encounter_drift()
    for _ in range(20):
        r, a1, a2, s = rng.uniform(0.05, 3), rng.uniform(-4, 4), rng.uniform(-4, 4), \
            rng.uniform(0.3, 3)
        args = (r, math.sin(a1), math.cos(a1), math.sin(a2), math.cos(a2), s)
        np.testing.assert_allclose(encounter_drift(*args), ref(*args), rtol=1e-14)
        # and against the encounter's own definition: r' = s cos a2 - cos a1 at zero turn
        assert abs(encounter_drift(*args)[0] - (s * math.cos(a2) - math.cos(a1))) < 1e-14
