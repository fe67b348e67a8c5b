"""The Routh-Hurwitz helper on polynomials with known root locations."""

from __future__ import annotations

import numpy as np
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from swarmstab.derivations.routh import coefficients_of, hurwitz_minors, routh_array

s = sp.Symbol("s")


def _poly(roots):
    return sp.expand(sp.prod([s - r for r in roots]))


real_root = st.integers(-6, 6).filter(lambda x: x != 0)
complex_pair = st.tuples(st.integers(-5, 5).filter(lambda x: x != 0), st.integers(1, 5))


@settings(max_examples=40, deadline=None)
@given(st.lists(real_root, min_size=1, max_size=4), st.lists(complex_pair, max_size=2))
def test_sign_changes_count_right_half_plane_roots(reals, pairs):
    roots = [sp.Integer(r) for r in reals]
    for re, im in pairs:
        roots += [re + sp.I * im, re - sp.I * im]
    result = routh_array(coefficients_of(_poly(roots), s))
    rhp = sum(1 for r in roots if sp.re(r) > 0)
    if not result.used_auxiliary:
        assert result.sign_changes() == rhp
    assert result.is_hurwitz() == (rhp == 0)


@settings(max_examples=30, deadline=None)
@given(st.lists(real_root, min_size=1, max_size=5))
def test_hurwitz_minors_positive_iff_stable(reals):
    coeffs = coefficients_of(_poly([sp.Integer(r) for r in reals]), s)
    minors = hurwitz_minors(coeffs)
    assert all(m > 0 for m in minors) == all(r < 0 for r in reals)


def test_zero_pivot_uses_epsilon():
    coeffs = [1, 1, 2, 2, 3]  # s^4 + s^3 + 2 s^2 + 2 s + 3: zero pivot in row 3
    result = routh_array(coeffs)
    assert result.used_epsilon
    assert result.sign_changes() == int(np.sum(np.roots(coeffs).real > 0)) == 2


def test_row_of_zeros_uses_auxiliary_polynomial():
    roots = [sp.I, -sp.I, -1, -2]  # (s^2 + 1)(s + 1)(s + 2): roots on the axis
    result = routh_array(coefficients_of(_poly(roots), s))
    assert result.used_auxiliary
    assert result.sign_changes() == 0
    assert not result.is_hurwitz()


def test_symbolic_second_order():
    a, b = sp.symbols("a b", positive=True)
    result = routh_array([1, a, b])
    assert result.conditions() == (1, a, b)
