"""The derived relative model against independent NumPy geometry and the printed equations."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from swarmstab.derivations import paper
from swarmstab.derivations.relative import (
    derive_los_rates,
    derive_relative_model,
    planar_restriction,
    reversed_los_residual,
)
from swarmstab.derivations.symbols import (
    PARAMS,
    STATE,
    V1,
    V2,
    R,
    psi,
    psi1,
    psi2,
    theta,
    theta1,
    theta2,
)
from swarmstab.stability import compiled
from tests import oracles

LOS_ARGS = (R, psi, theta, psi1, theta1, psi2, theta2, V1, V2)


def _random_pair(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, float, float]:
    p1 = rng.uniform(-500, 500, 3)
    p2 = p1 + rng.uniform(-400, 400, 3)
    s1 = np.concatenate([p1, [rng.uniform(-np.pi, np.pi), rng.uniform(-1.2, 1.2)]])
    s2 = np.concatenate([p2, [rng.uniform(-np.pi, np.pi), rng.uniform(-1.2, 1.2)]])
    return s1, s2, rng.uniform(5, 40), rng.uniform(5, 40)


def test_los_rates_match_numerical_derivative_of_inertial_geometry(rng):
    """The check that the derivation is independent of the paper.

    Positions move along their velocities (1)-(3); the LOS range and angles are computed with
    NumPy and differentiated by central differences. Step h = 1e-3 s against rates of order
    V/R ~ 0.1 1/s: the truncation error is O(h^2 |q'''|) ~ 1e-9 relative; tolerance 1e-7.
    """
    los = derive_los_rates()
    fns = [sp.lambdify(LOS_ARGS, e, "numpy") for e in (los.R_dot, los.psi_dot, los.theta_dot)]
    h = 1e-3
    for _ in range(50):
        s1, s2, va, vb = _random_pair(rng)
        v1, v2 = oracles.velocity(s1[3], s1[4], va), oracles.velocity(s2[3], s2[4], vb)
        plus = oracles.los(s1[:3] + h * v1, s2[:3] + h * v2)
        minus = oracles.los(s1[:3] - h * v1, s2[:3] - h * v2)
        numeric = [(plus[0] - minus[0]) / (2 * h),
                   float(oracles.wrap(plus[1] - minus[1])) / (2 * h),
                   (plus[2] - minus[2]) / (2 * h)]
        Rn, az, el = oracles.los(s1[:3], s2[:3])
        args = (Rn, az, el, s1[3], s1[4], s2[3], s2[4], va, vb)
        derived = [f(*args) for f in fns]
        np.testing.assert_allclose(derived, numeric, rtol=1e-7, atol=1e-9)


def test_closed_loop_rates_match_inertial_flow(rng):
    """The full 6-state relative model against the inertial closed loop (oracle).

    Each UAV pursues the other with atan2 and wrapped errors; the relative coordinates of the
    inertial states are differentiated along the inertial flow (central differences,
    h = 1e-4 s; tolerance 1e-6 relative for the same truncation argument).
    """
    f = compiled.relative_rhs()
    h = 1e-4
    for _ in range(40):
        s1, s2, va, vb = _random_pair(rng)
        ka, kb = rng.uniform(0.2, 3), rng.uniform(0.2, 3)
        # keep inside the chart: delta_psi_2 away from the 0 / 2 pi cut
        x = oracles.relative_coordinates(s1, s2)
        if not 0.2 < x[2] < 2 * np.pi - 0.2 or abs(x[1]) > np.pi - 0.2:
            continue
        r1 = oracles.pursuit_rates(s1, s2[:3], va, ka)
        r2 = oracles.pursuit_rates(s2, s1[:3], vb, kb)
        xp = oracles.relative_coordinates(s1 + h * r1, s2 + h * r2)
        xm = oracles.relative_coordinates(s1 - h * r1, s2 - h * r2)
        numeric = (xp - xm) / (2 * h)
        derived = f(x, (va, vb, ka, kb))
        np.testing.assert_allclose(derived, numeric, rtol=1e-6, atol=1e-8)


def test_relative_model_is_rotation_invariant():
    """The absolute LOS azimuth drops out: only STATE and PARAMS remain."""
    rhs = derive_relative_model().rhs
    assert rhs.free_symbols <= set(STATE) | set(PARAMS)


def test_reversed_los_is_psi_plus_pi_and_minus_theta():
    assert reversed_los_residual() == sp.zeros(3, 1)


@pytest.mark.parametrize("label", ["32", "33", "35", "36", "37", "38"])
def test_printed_relative_equations_agree(label):
    rates = derive_relative_model().rates
    k = sp.Symbol("k", positive=True)
    derived = rates[paper.RELATIVE_RATE_OF[label]].subs(
        {sp.Symbol("k_1", positive=True): k, sp.Symbol("k_2", positive=True): k}
    )
    diff = sp.expand(sp.expand_trig(paper.RELATIVE[label].expr - derived))
    assert sp.simplify(diff) == 0


def test_printed_34_differs_and_is_fixed_by_a_plus_sign():
    derived = derive_relative_model().rates["theta_dot"]
    printed = paper.RELATIVE["34"].expr
    assert sp.simplify(sp.expand_trig(printed - derived)) != 0
    fixed = (
        -V2 * sp.cos(theta2) * sp.sin(theta) * sp.cos(psi2 - psi)
        + V2 * sp.sin(theta2) * sp.cos(theta)
        + V1 * sp.cos(theta1) * sp.sin(theta) * sp.cos(psi1 - psi)
        - V1 * sp.sin(theta1) * sp.cos(theta)
    ) / R
    assert sp.simplify(sp.expand(sp.expand_trig(fixed - derived))) == 0


def test_lambdified_matches_subs_evalf(rng):
    rhs = derive_relative_model().rhs
    f = compiled.relative_rhs()
    for _ in range(5):
        x = [rng.uniform(100, 900), rng.uniform(-3, 3), rng.uniform(0.1, 6.1),
             rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)]
        p = [rng.uniform(5, 40), rng.uniform(5, 40), rng.uniform(0.1, 3), rng.uniform(0.1, 3)]
        subs = dict(zip(STATE + PARAMS, x + p, strict=True))
        ref = np.array([float(e.subs(subs).evalf(30)) for e in rhs])
        np.testing.assert_allclose(f(x, p), ref, rtol=1e-12, atol=1e-14)


def test_planar_restriction_is_exact():
    planar = planar_restriction(derive_relative_model().rhs)
    assert planar.invariance_residual == sp.zeros(3, 1)
    assert planar.rhs.free_symbols.isdisjoint({theta, theta1, theta2})
