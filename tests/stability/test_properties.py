"""Invariants of short simulations of random valid scenarios (hypothesis).

Whatever the scenario: states stay finite, headings stay wrapped to (-pi, pi], pitch stays
within its limit, and every UAV flies at its constant speed V (the chord between two recorded
frames is at most the arc V * dt, and the kinematics' velocity has norm V).
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, reject, settings
from hypothesis import strategies as st

from swarmstab.derivations.errors import InputError
from swarmstab.stability.scenario import AVOIDANCE, SCHEMES, Group, Scenario, Weights
from swarmstab.stability.simulate import simulate
from swarmstab.stability.swarm import SwarmModel


@st.composite
def scenarios(draw) -> Scenario:
    dims = draw(st.sampled_from([2, 3]))
    n_groups = draw(st.integers(1, 2))
    groups = []
    for g in range(n_groups):
        groups.append(Group(
            name=f"G{g}", size=draw(st.integers(1, 5)),
            x=draw(st.floats(-500, 500)) + 800 * g, y=draw(st.floats(-500, 500)),
            z=draw(st.floats(-50, 50)) if dims == 3 else 0.0,
            heading_deg=draw(st.floats(-360, 360)),
            pitch_deg=draw(st.floats(-30, 30)) if dims == 3 else 0.0,
            spread=draw(st.floats(50, 300)), min_spacing=draw(st.floats(0, 20)),
            heading_spread_deg=draw(st.floats(0, 180))))
    weights = Weights(**{w: draw(st.floats(0, 1)) for w in ("w_c", "w_f", "w_h", "w_d", "w_a")})
    avoidance = draw(st.sampled_from(AVOIDANCE)) if n_groups > 1 else "none"
    fields = _fields(draw, dims, groups, weights, avoidance)
    try:
        return Scenario(**fields)
    except InputError:  # a drawn combination outside the documented ranges
        reject()


def _fields(draw, dims, groups, weights, avoidance) -> dict:
    return dict(
        name="drawn", dims=dims, groups=tuple(groups), V=draw(st.floats(5, 40)),
        k=draw(st.floats(0.2, 4)), rho=draw(st.floats(100, 1500)), weights=weights,
        avoidance=avoidance, scheme=draw(st.sampled_from(SCHEMES)),
        sigma=draw(st.sampled_from([0.0, 5.0])), eta_H_max=draw(st.floats(1, 20)),
        eta_V_max=draw(st.floats(1, 20)), theta_max_deg=draw(st.floats(35, 80)),
        integrator=draw(st.sampled_from(["rk4", "sampled"])), dt=0.1, horizon=3.0,
        record_every=2, seed=draw(st.integers(0, 1000)),
    )


@settings(max_examples=40, deadline=None)
@given(scenarios())
def test_short_runs_keep_their_invariants(sc):
    try:
        result = simulate(sc)
    except InputError:  # e.g. a group that cannot be placed at its spacing
        return
    S = result.states[0]
    assert np.all(np.isfinite(S))
    psi, theta = S[..., 3], S[..., 4]
    assert np.all(psi > -np.pi) and np.all(psi <= np.pi)
    assert np.all(np.abs(theta) <= np.radians(sc.theta_max_deg) + 1e-12)
    if sc.dims == 2:
        assert np.all(S[..., 2] == 0) and np.all(theta == 0)
    step = np.diff(result.times)
    chord = np.linalg.norm(np.diff(S[..., :3], axis=0), axis=-1)
    assert np.all(chord <= sc.V * step[:, None] * (1 + 1e-9))
    assert np.all(chord >= 0.5 * sc.V * step[:, None])  # turning at most 0.5 rad a step
    m = SwarmModel(sc, 1)
    zero = np.zeros(m.N)
    for frame in S:
        v = m.kinematics(frame, zero, zero)[:, :3]
        np.testing.assert_allclose(np.linalg.norm(v, axis=1), sc.V, rtol=1e-12)
