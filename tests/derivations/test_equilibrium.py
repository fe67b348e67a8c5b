"""Circular equilibria: exact residuals, an independent numeric root, and the inertial flow."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve

from swarmstab.derivations.equilibrium import (
    derive_circular_equilibrium,
    derive_load_limited_equilibrium,
    derive_weighted_gain,
    equilibrium_conditions,
)
from swarmstab.derivations.symbols import STATE, V1, V2, V, dpsi1, dpsi2, eta_H_max, k, k1, w_c
from swarmstab.stability import compiled
from tests import oracles


@pytest.mark.parametrize("direction", ["counter-clockwise", "clockwise"])
def test_residual_is_exactly_zero(direction):
    eq = derive_circular_equilibrium(direction)
    assert eq.residual == sp.zeros(6, 1)
    assert eq.equal().residual == sp.zeros(6, 1)


def test_mirror_equilibrium_has_same_separation_and_opposite_rotation():
    ccw = derive_circular_equilibrium("counter-clockwise")
    cw = derive_circular_equilibrium("clockwise")
    assert sp.simplify(ccw.separation - cw.separation) == 0
    assert sp.simplify(ccw.turn_rate + cw.turn_rate) == 0


def test_closed_form_against_numeric_root_of_the_conditions(rng):
    """fsolve on the level-flight conditions, from a perturbed guess, finds the closed form."""
    conds = sp.lambdify(((sp.Symbol("R", positive=True), dpsi1, dpsi2), (V1, V2, k1,
                         sp.Symbol("k_2", positive=True))), list(equilibrium_conditions()))
    eq = derive_circular_equilibrium()
    closed = sp.lambdify((V1, V2, k1), [eq.point[s] for s in STATE[:3]])
    for _ in range(10):
        v1, v2, g1 = rng.uniform(5, 40), rng.uniform(5, 40), rng.uniform(0.2, 3)
        g2 = g1 * v2 / v1
        x_ref = np.array(closed(v1, v2, g1), dtype=float)
        guess = x_ref * (1 + rng.uniform(-0.05, 0.05, 3))
        root = fsolve(lambda x: conds(x, (v1, v2, g1, g2)), guess, xtol=1e-13)  # noqa: B023
        np.testing.assert_allclose(root, x_ref, rtol=1e-9)


def test_inertial_pair_started_on_the_equilibrium_keeps_its_range():
    """Two oracle UAVs placed on the derived circle fly it: R stays R_0 (solve_ivp, rtol 1e-11).

    Over three turns the drift allowed is 1e-6 R_0, far above the integrator's error and far
    below any real departure (a wrong radius changes R at order 1 within one turn).
    """
    V_, k_ = 20.0, 1.0
    x0 = compiled.equilibrium_point()(V_, k_)
    R0 = x0[0]
    s1 = np.array([0.0, 0.0, 0.0, x0[1], 0.0])  # LOS along +x: psi_1 = delta_psi_1
    s2 = np.array([R0, 0.0, 0.0, x0[2], 0.0])

    def rhs(_t, y):
        a, b_ = y[:5], y[5:]
        return np.concatenate([oracles.pursuit_rates(a, b_[:3], V_, k_),
                               oracles.pursuit_rates(b_, a[:3], V_, k_)])

    period = 2 * np.pi * 2 * V_ / (np.pi * k_)
    sol = solve_ivp(rhs, (0, 3 * period), np.concatenate([s1, s2]), method="DOP853",
                    rtol=1e-11, atol=1e-9, dense_output=True)
    times = np.linspace(0, 3 * period, 50)
    ranges = [np.linalg.norm(sol.sol(t)[5:8] - sol.sol(t)[:3]) for t in times]
    np.testing.assert_allclose(ranges, R0, rtol=1e-6)


def test_weight_scales_the_gain():
    wg = derive_weighted_gain()
    assert wg.residual == sp.zeros(5, 1)
    assert sp.simplify(wg.effective_gain - w_c * k) == 0
    eq = derive_circular_equilibrium().equal()
    assert sp.simplify(wg.separation - eq.separation.subs(k, w_c * k)) == 0


def test_load_limited_family():
    ll = derive_load_limited_equilibrium()
    assert ll.residual == sp.zeros(6, 1)
    # closed form: the unlimited law needs |eta_H| = k |heading error| = k pi/2
    assert sp.simplify(ll.threshold - k * sp.pi / 2) == 0
    lo, hi = ll.phase_range
    # the family is non-empty exactly below the threshold
    assert sp.simplify((hi - lo).subs(eta_H_max, ll.threshold)) == 0
    assert sp.simplify(ll.separation_at_opposition - 2 * V**2 / eta_H_max) == 0


def test_load_limited_family_matches_saturated_oracle(rng):
    """Points of the family are rest points of the saturated rates (lambdified, independent
    of the symbolic substitution)."""
    f = compiled.saturated_rhs()
    point = compiled.load_limited_point()
    for _ in range(10):
        v, g = rng.uniform(5, 40), rng.uniform(0.5, 3)
        eta = rng.uniform(0.1, 0.9) * g * np.pi / 2
        lo, hi = 2 * eta / g, 2 * np.pi - 2 * eta / g
        phase = rng.uniform(lo, hi)
        x = point(v, g, eta, phase)
        np.testing.assert_allclose(f(x, v, g, eta), 0, atol=1e-12)
        # both UAVs really are saturated there: |k e_i| >= eta
        assert g * (-x[1]) >= eta - 1e-12 and g * (np.pi - x[2]) >= eta - 1e-12
