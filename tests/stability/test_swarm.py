"""The vectorised simulator: symbolic kinematics, invariances, a second implementation,
determinism, convergence order, presets and the head-on claim."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

from swarmstab.derivations import agent
from swarmstab.stability.baseline import baseline_step
from swarmstab.stability.scenario import PRESETS, Weights
from swarmstab.stability.simulate import simulate
from swarmstab.stability.streams import follow_keys, initial_generators, position_noise
from swarmstab.stability.swarm import SwarmModel, initial_state
from tests.stability.helpers import context, one_group


def test_kinematics_match_the_symbolic_agent_model(rng):
    psi, theta, V, eH, eV = sp.symbols("psi theta V eta_H eta_V", real=True)
    ref = sp.lambdify((psi, theta, V, eH, eV), agent.kinematics(psi, theta, V, eH, eV), "numpy")
    sc = one_group(20)
    m = SwarmModel(sc, 1)
    X = np.column_stack([rng.uniform(-1e3, 1e3, (20, 3)), rng.uniform(-np.pi, np.pi, 20),
                         rng.uniform(-1.2, 1.2, 20)])
    eta_H, eta_V = rng.normal(0, 3, 20), rng.normal(0, 3, 20)
    ours = m.kinematics(X, eta_H, eta_V)
    for i in range(20):
        expected = np.asarray(ref(X[i, 3], X[i, 4], sc.V, eta_H[i], eta_V[i]), float).ravel()
        np.testing.assert_allclose(ours[i], expected, rtol=1e-13, atol=1e-13)


def _two_group_state(sc, seed=3):
    return initial_state(sc, initial_generators([seed])[0])


def _close_pair_scenario(**kw):
    base = replace(PRESETS["gca-3d"], **kw)
    return replace(base, groups=(replace(base.groups[0], x=-250), replace(base.groups[1], x=250)),
                   weights=replace(base.weights, w_a=0.2))


@pytest.mark.parametrize("extra", [{}, {"scheme": "conflict-free", "sigma": 15.0},
                                   {"scheme": "cohesion-enhancement", "avoid_reference": "original",
                                    "cohesion_zone": "all"}, {"avoidance": "ica"},
                                   {"azimuth": "arctan", "eq22": "printed"},
                                   {"angle_mean": "arithmetic", "dispersion": "nearest"},
                                   {"dispersion": "inverse-square", "avoidance": "ica"},
                                   {"turn_table": "printed-first", "d_min": 300.0},
                                   {"turn_table": "printed-last", "avoid_reference": "original",
                                    "dispersion": "nearest", "d_min": 300.0}])
def test_vectorised_step_equals_the_python_loop_implementation(extra):
    """Second implementation: one RK4 step of the loop baseline, same inputs (rtol 1e-12)."""
    sc = _close_pair_scenario(**extra)
    m = SwarmModel(sc, 2)
    X = np.concatenate([initial_state(sc, g) for g in initial_generators([5, 6])])
    noise = position_noise([5, 6], 0, m.N).reshape(m.M, 3) * sc.sigma
    ctx = m.context(X, 0, noise, follow_keys([5, 6], 0, m.N).reshape(m.M), X[:, 3] + 0.2,
                    X[:, 4])
    np.testing.assert_allclose(m.step(X, ctx), baseline_step(m, X, ctx), rtol=1e-12,
                               atol=1e-12)


def _rotate(X, home, alpha):
    c, s = np.cos(alpha), np.sin(alpha)
    Rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    Y = X.copy()
    Y[:, :3] = X[:, :3] @ Rz.T
    Y[:, 3] = X[:, 3] + alpha
    return Y, home @ Rz.T


def test_rotation_about_z_and_translation_leave_commands_unchanged(rng):
    """Without avoidance (whose sector rule is tied to the axes by the paper) the commands are
    invariant under rotating or translating the whole scene."""
    sc = replace(_close_pair_scenario(avoidance="none"), dims=3)
    m = SwarmModel(sc, 1)
    X = _two_group_state(sc)
    home = m.home.T.copy()
    eta = m.commands(X, context(m, X))
    for alpha in rng.uniform(-np.pi, np.pi, 3):
        Y, h = _rotate(X, home, alpha)
        m2 = SwarmModel(sc, 1)
        m2.home = np.ascontiguousarray(h.T)
        np.testing.assert_allclose(m2.commands(Y, context(m2, Y)), eta, atol=1e-9)
    shift = rng.uniform(-1e3, 1e3, 3)
    Y = X.copy()
    Y[:, :3] += shift
    m3 = SwarmModel(sc, 1)
    m3.home = np.ascontiguousarray((home + shift).T)
    np.testing.assert_allclose(m3.commands(Y, context(m3, Y)), eta, atol=1e-9)


def test_relabelling_permutes_the_commands(rng):
    sc = _close_pair_scenario(weights=Weights(w_c=0.4, w_f=0.3, w_h=0.7, w_d=0.5, w_a=0.2))
    m = SwarmModel(sc, 1)
    X = _two_group_state(sc)
    keys = rng.integers(0, 2**63, m.M, dtype=np.uint64)
    eta_H, eta_V = m.commands(X, context(m, X, keys))
    perm = rng.permutation(m.M)
    p = SwarmModel(sc, 1)
    p.group, p.label = m.group[perm], m.label[perm]
    p.home = np.ascontiguousarray(m.home[:, perm])
    ph, pv = p.commands(X[perm], context(p, X[perm], keys[perm]))
    np.testing.assert_allclose(ph, eta_H[perm], atol=1e-12)
    np.testing.assert_allclose(pv, eta_V[perm], atol=1e-12)


def test_same_seed_same_bytes_whatever_the_batch():
    sc = replace(PRESETS["gca-2d-head-on"], horizon=30.0, sigma=10.0)
    alone = simulate(sc, seeds=[7])
    batch = simulate(sc, seeds=[5, 6, 7, 8])
    again = simulate(sc, seeds=[7])
    assert alone.states.tobytes() == again.states.tobytes()
    assert alone.states[0].tobytes() == batch.states[2].tobytes()
    assert simulate(sc, seeds=[8]).states.tobytes() != alone.states.tobytes()


@pytest.mark.parametrize("backend", ["numpy", "compiled"])
def test_kdtree_and_all_pairs_agree_bit_for_bit(backend):
    """The neighbour search only narrows the candidates; sums run in index order either way."""
    sc = replace(PRESETS["gca-3d"], horizon=20.0, sigma=20.0)
    a = simulate(replace(sc, neighbour_search="all-pairs"), backend=backend)
    b = simulate(replace(sc, neighbour_search="kdtree"), backend=backend)
    assert a.states.tobytes() == b.states.tobytes()
    assert a.min_separation.tobytes() == b.min_separation.tobytes()


@pytest.mark.parametrize("backend", ["numpy", "compiled"])
def test_minima_are_all_pairs_values_alone_or_in_a_batch(backend):
    """The k-d tree/cell-list path: groups 1600 m apart (beyond rho plus any skin at first),
    noisy; the reported minima equal the all-pairs ones and do not depend on the batch."""
    base = PRESETS["gca-2d-head-on"]
    sc = replace(base, sigma=150.0, horizon=60.0,
                 groups=(replace(base.groups[0], x=-800.0), replace(base.groups[1], x=800.0)))
    dense = simulate(replace(sc, neighbour_search="all-pairs"), seeds=[1], backend=backend)
    alone = simulate(replace(sc, neighbour_search="kdtree"), seeds=[1], backend=backend)
    batch = simulate(replace(sc, neighbour_search="kdtree"), seeds=list(range(6)),
                     backend=backend)
    # an independent all-pairs minimum over the recorded frames bounds the per-step one
    P = dense.states[0, :, :, :3]
    na = sc.groups[0].size
    frames_min = min(np.linalg.norm(P[f][:na, None] - P[f][None, na:], axis=-1).min()
                     for f in range(len(P)))
    assert dense.min_separation_between[0] <= frames_min + 1e-12
    for other in (alone.min_separation_between[0], batch.min_separation_between[1]):
        assert other == dense.min_separation_between[0]
    assert alone.states[0].tobytes() == batch.states[1].tobytes()


def test_rk4_converges_at_fourth_order():
    """Smooth case: four UAVs abreast under cohesion (all neighbours) and homing, no range
    switching (rho huge), no saturation, no error near +-pi over the 10 s horizon. Fixed-step
    RK4 against DOP853 at rtol 1e-13: halving dt must cut the error ~16x (order > 3.8)."""
    sc = one_group(4, dims=3, weights=Weights(w_c=0.5, w_f=0, w_h=0.7, w_d=0, w_a=0),
                   cohesion_zone="all", eta_H_max=1e6, eta_V_max=1e6, k=2.0, rho=1e5)
    X0 = np.array([[0, -150, 0, 0.2, 0.05], [20, -50, 10, -0.1, 0],
                   [-10, 50, -10, 0.1, -0.05], [5, 150, 5, -0.2, 0.02]], float)
    m = SwarmModel(sc, 1)
    ctx = context(m, X0)
    T = 10.0

    def rhs(_t, y):
        return m.rates(y.reshape(m.M, 5), ctx).ravel()

    ref = solve_ivp(rhs, (0, T), X0.ravel(), method="DOP853", rtol=1e-13, atol=1e-11)
    ref = ref.y[:, -1].reshape(m.M, 5)
    errors = []
    for dt in (0.5, 0.25, 0.125):
        X = X0.copy()
        stepper = SwarmModel(replace(sc, dt=dt), 1)
        for _ in range(round(T / dt)):
            X = stepper.step(X, ctx)
        diff = X - ref
        diff[:, 3] = (diff[:, 3] + np.pi) % (2 * np.pi) - np.pi
        errors.append(np.max(np.abs(diff)))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders > 3.8), (errors, orders)


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_every_preset_runs(name):
    sc = replace(PRESETS[name], horizon=15.0)
    result = simulate(sc)
    s = result.summary()
    assert result.states.shape[2] == sc.n_uavs and np.all(np.isfinite(result.states))
    assert s["min_separation"] >= 0 and len(s["c_max"]) == len(sc.groups)
    # the kinematics (1)-(5) with the load-factor limits: between two frames T apart a UAV
    # flies at speed V on a path whose direction turns at most at omega = |eta_max| / V, so
    # its chord is at most V T and at least the chord of the tightest turn, 2 V/omega
    # sin(omega T/2) (rounding and the RK4 step aside: 1e-9 relative)
    T = np.diff(result.times)[:, None]
    chord = np.linalg.norm(np.diff(result.states[0, :, :, :3], axis=0), axis=-1)
    eta = np.hypot(sc.eta_H_max, sc.eta_V_max if sc.dims == 3 else 0.0)
    omega = eta / sc.V
    assert np.all(omega * T <= np.pi)
    assert np.all(chord <= sc.V * T * (1 + 1e-9))
    assert np.all(chord >= 2 * sc.V / omega * np.sin(omega * T / 2) * (1 - 1e-9))
    if sc.dims == 2:
        assert np.all(result.states[..., 2] == 0) and np.all(result.states[..., 4] == 0)


def test_head_on_gca_avoids_and_beats_no_avoidance():
    sc = PRESETS["gca-2d-head-on"]
    gca = simulate(sc).summary()
    none = simulate(replace(sc, avoidance="none")).summary()
    assert gca["collisions_between"] == 0
    assert gca["d_min_between"] > none["d_min_between"]


def test_noise_is_perceived_not_flown():
    """With sigma > 0 the true trajectories stay kinematic (speed V), only commands differ."""
    sc = replace(PRESETS["gca-2d-head-on"], horizon=10.0, record_every=1)
    clean, noisy = simulate(sc), simulate(replace(sc, sigma=30.0))
    v = np.linalg.norm(np.diff(noisy.states[0, :, :, :3], axis=0), axis=-1) / sc.dt
    assert np.allclose(v, sc.V, rtol=2e-3)
    assert not np.allclose(clean.states, noisy.states)


def test_sampled_controller_mode_converges_to_the_rules_at_every_stage():
    """Holding the rules' command over a step (``sampled``) is a first-order approximation of
    evaluating them at every RK4 stage: the two differ, and their largest difference over 5 s
    shrinks at least as fast as the step (measured: 0.33, 0.23, 0.078 m for dt = 0.1, 0.05,
    0.025 s; a ratio of 4.3 over a factor 4 in dt; asserted: more than 2)."""
    gaps = []
    for dt in (0.1, 0.025):
        sc = replace(PRESETS["gca-3d"], horizon=5.0, dt=dt)
        a, b = simulate(sc), simulate(replace(sc, integrator="sampled"))
        gaps.append(np.max(np.abs(a.states[0, ..., :3] - b.states[0, ..., :3])))
    assert gaps[1] > 0 and gaps[0] / gaps[1] > 2.0, gaps
