"""Linearisation: symbolic Jacobian against finite differences, closed-form eigenvalues against
numpy, and the Routh-Hurwitz stability region."""

from __future__ import annotations

import numpy as np
import sympy as sp

from swarmstab.derivations.linearize import derive_linearization, derive_load_limited_linearization
from swarmstab.derivations.routh import positive_for
from swarmstab.derivations.symbols import V, b, k, lam
from swarmstab.stability import compiled
from tests.spectra import assert_same_spectrum


def _fd_jacobian(f, x, h=1e-6):
    x = np.asarray(x, float)
    J = np.empty((len(x), len(x)))
    for j in range(len(x)):
        e = np.zeros_like(x)
        e[j] = h * max(1.0, abs(x[j]))
        J[:, j] = (f(x + e) - f(x - e)) / (2 * e[j])
    return J


def test_symbolic_jacobian_matches_finite_differences(rng):
    """Central differences of the lambdified model; step 1e-6 relative gives O(1e-12) truncation
    against entries of order 1e-2..1e2, so atol 1e-7 is generous for round-off."""
    A = derive_linearization().jacobian
    A_fn = sp.lambdify((V, k), A, "numpy")
    f = compiled.relative_rhs()
    for _ in range(10):
        v, g = rng.uniform(5, 40), rng.uniform(0.2, 3)
        x0 = compiled.equilibrium_point()(v, g)
        J = _fd_jacobian(lambda x: f(x, (v, v, g, g)), x0)  # noqa: B023
        np.testing.assert_allclose(np.asarray(A_fn(v, g), float), J, atol=1e-7, rtol=1e-6)


def test_jacobian_off_equilibrium_matches_finite_differences(rng):
    """The lambdified symbolic Jacobian at arbitrary chart points, unequal UAVs."""
    f, jac = compiled.relative_rhs(), compiled.relative_jacobian()
    for _ in range(10):
        x = np.array([rng.uniform(100, 900), rng.uniform(-3, 3), rng.uniform(0.2, 6),
                      rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)])
        p = (rng.uniform(5, 40), rng.uniform(5, 40), rng.uniform(0.1, 3), rng.uniform(0.1, 3))
        J = _fd_jacobian(lambda y: f(y, p), x)  # noqa: B023
        np.testing.assert_allclose(jac(x, p), J, atol=1e-6, rtol=1e-5)


def test_closed_form_eigenvalues_match_numpy(rng):
    eig = compiled.closed_form_eigenvalues()
    jac = compiled.relative_jacobian()
    for _ in range(20):
        v, g = rng.uniform(1, 50), rng.uniform(0.05, 5)
        x0 = compiled.equilibrium_point()(v, g)
        numeric = np.linalg.eigvals(jac(x0, (v, v, g, g)))
        assert_same_spectrum(eig(v, g), numeric, atol=1e-10 * max(1, g / v))


def test_spectrum_of_unequal_uavs_depends_on_k1_over_v1_only():
    assert derive_linearization().char_poly_general_residual == 0


def test_damping_from_numeric_eigenvalues(rng):
    """zeta = -Re/|lambda| of numpy's eigenvalues against each mode's closed form."""
    lin = derive_linearization()
    v, g = 20.0, 1.0
    x0 = compiled.equilibrium_point()(v, g)
    numeric = np.linalg.eigvals(compiled.relative_jacobian()(x0, (v, v, g, g)))
    numeric_zeta = sorted(-numeric.real / np.abs(numeric))
    closed = []
    for m in lin.modes:
        closed += [float(m.damping.subs({V: v, k: g}))] * len(m.eigenvalues) * m.multiplicity
    np.testing.assert_allclose(sorted(closed), numeric_zeta, atol=1e-12)


def test_stable_for_all_positive_speed_and_gain():
    lin = derive_linearization()
    assert all(positive_for(c, [b]) for c in lin.stability_conditions)
    assert all(positive_for(h, [b]) for h in lin.hurwitz)


def test_factored_polynomial_equals_expanded():
    lin = derive_linearization()
    assert sp.expand(lin.char_poly_factored - lin.char_poly) == 0
    assert sp.degree(lin.char_poly, lam) == 6


def test_planar_polynomial_divides_full_polynomial():
    lin = derive_linearization()
    num, _ = sp.fraction(sp.together(lin.planar_char_poly))
    assert sp.rem(sp.expand(lin.char_poly), sp.expand(num), lam) == 0


def test_load_limited_spectrum_matches_numpy(rng):
    eig = compiled.load_limited_eigenvalues()
    point, jac = compiled.load_limited_point(), compiled.saturated_jacobian()
    for _ in range(10):
        v, g = rng.uniform(5, 40), rng.uniform(0.5, 3)
        eta = rng.uniform(0.1, 0.9) * g * np.pi / 2
        phase = rng.uniform(2 * eta / g, 2 * np.pi - 2 * eta / g)
        numeric = np.linalg.eigvals(jac(point(v, g, eta, phase), v, g, eta))
        assert_same_spectrum(eig(v, g, eta, phase), numeric, atol=1e-9)
    # one zero eigenvalue and an undamped pair at the turn rate: no asymptotic stability
    h = derive_load_limited_linearization().horizontal_char_poly
    eta_sym = sp.Symbol("eta_H_max", positive=True)
    assert sp.simplify(h - lam * (lam**2 + (eta_sym / V) ** 2)) == 0
