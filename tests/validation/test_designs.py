"""Screening designs: Hadamard identities, orthogonality, resolution IV of the fold-over,
effects of constructed responses, Lenth's margin."""

from __future__ import annotations

import numpy as np
import pytest

from swarmstab.validation import designs


@pytest.mark.parametrize("q", designs.PALEY_PRIMES)
def test_paley_matrix_is_hadamard(q):
    H = designs.paley_hadamard(q)
    assert set(np.unique(H)) == {-1, 1}
    np.testing.assert_array_equal(H @ H.T, (q + 1) * np.eye(q + 1, dtype=int))


@pytest.mark.parametrize("k", [1, 3, 7, 11, 18, 19, 23])
def test_plackett_burman_columns_are_balanced_and_orthogonal(k):
    D = designs.plackett_burman(k)
    assert D.shape[1] == k and D.shape[0] > k
    np.testing.assert_array_equal(D.sum(axis=0), 0)
    np.testing.assert_array_equal(D.T @ D, D.shape[0] * np.eye(k, dtype=int))


@pytest.mark.parametrize("k", [3, 7, 11, 18])
def test_fold_over_clears_main_effects_of_every_two_factor_interaction(k):
    D = designs.fold_over(designs.plackett_burman(k))
    for col in designs.interaction_columns(D).values():
        assert np.all(D.T @ col == 0)
    # the plain design (resolution III) does alias some of them
    pb = designs.plackett_burman(k)
    if k >= 3:
        assert any(np.any(pb.T @ c != 0) for c in designs.interaction_columns(pb).values())


def test_effects_of_a_linear_response_are_twice_its_coefficients():
    D = designs.fold_over(designs.plackett_burman(7))
    y = 3.0 + 2.0 * D[:, 0] - 0.5 * D[:, 4] + 1.5 * D[:, 1] * D[:, 2]  # with an interaction
    eff = designs.contrasts(D, y)
    expected = np.zeros(7)
    expected[0], expected[4] = 4.0, -1.0
    np.testing.assert_allclose(eff, expected, atol=1e-12)  # the interaction leaves them alone


def test_full_factorial_recovers_an_interaction():
    X = designs.full_factorial(3)
    assert len({tuple(r) for r in X}) == 8
    y = 1.0 + X[:, 0] * X[:, 2]
    cols = designs.interaction_columns(X)
    assert designs.contrasts(cols[(0, 2)][:, None], y)[0] == pytest.approx(2.0)
    assert designs.contrasts(cols[(0, 1)][:, None], y)[0] == pytest.approx(0.0)


def test_lenth_margin_separates_a_sparse_large_effect():
    rng = np.random.default_rng(4)
    eff = rng.normal(0.0, 0.1, 18)
    eff[3] = 2.0
    pse, margin = designs.lenth_margin(eff)
    assert 0.0 < pse < 0.3
    active = np.abs(eff) > margin
    assert active[3] and active.sum() == 1
    # definition: s0 = 1.5 median |c|, PSE = 1.5 median of |c| < 2.5 s0, t with m/3 df
    a = np.abs(eff)
    s0 = 1.5 * np.median(a)
    assert pse == pytest.approx(1.5 * np.median(a[a < 2.5 * s0]))


def test_designs_refuse_what_they_cannot_build():
    with pytest.raises(ValueError):
        designs.paley_hadamard(5)  # 5 = 1 (mod 4)
    with pytest.raises(ValueError):
        designs.plackett_burman(0)
    assert all(q % 4 == 3 and all(q % d for d in range(2, q)) for q in designs.PALEY_PRIMES)
