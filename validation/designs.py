"""Two-level screening designs and their analysis: Plackett-Burman designs from Paley's
Hadamard matrices, fold-over to resolution IV, main effects with Lenth's margin of error, and
full factorials with their interactions.

References: R. E. A. C. Paley, "On orthogonal matrices" (1933), construction I; R. L. Plackett
and J. P. Burman (1946); R. V. Lenth, "Quick and easy analysis of unreplicated factorials",
Technometrics 31 (1989).
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy import stats

#: Primes q = 3 (mod 4) of Paley's construction I; each gives a Hadamard matrix of order q + 1.
PALEY_PRIMES = (3, 7, 11, 19, 23, 31, 43, 47, 59, 67, 71, 79, 83)


def paley_hadamard(q: int) -> np.ndarray:
    """Hadamard matrix of order ``q + 1`` (``H H^T = (q + 1) I``), Paley construction I.

    ``Q[i, j] = chi(j - i)`` with ``chi`` the quadratic character modulo the prime ``q``;
    ``H = I + [[0, 1^T], [-1, Q]]``.
    """
    if q not in PALEY_PRIMES:
        raise ValueError(f"q must be one of {PALEY_PRIMES}, got {q!r}")
    residues = {(x * x) % q for x in range(1, q)}
    chi = np.array([0] + [1 if r in residues else -1 for r in range(1, q)])
    Q = np.array([[chi[(j - i) % q] for j in range(q)] for i in range(q)])
    S = np.zeros((q + 1, q + 1), dtype=int)
    S[0, 1:] = 1
    S[1:, 0] = -1
    S[1:, 1:] = Q
    return np.eye(q + 1, dtype=int) + S


def plackett_burman(k: int) -> np.ndarray:
    """A two-level orthogonal design for ``k`` factors: ``N x k`` entries +-1, ``N`` the
    smallest Paley order above ``k``; every column is balanced and the columns are orthogonal
    (main effects are estimated independently; resolution III)."""
    if k < 1:
        raise ValueError(f"k must be at least 1, got {k!r}")
    q = next((q for q in PALEY_PRIMES if q >= k), None)
    if q is None:
        raise ValueError(f"at most {PALEY_PRIMES[-1]} factors, got {k}")
    H = paley_hadamard(q)
    H = H * H[:, :1]  # normalise: first column all +1
    return H[:, 1:k + 1]


def fold_over(design: np.ndarray) -> np.ndarray:
    """The design followed by its mirror image: main effects become clear of every
    two-factor interaction (resolution IV)."""
    return np.vstack([design, -design])


def full_factorial(m: int) -> np.ndarray:
    """All ``2^m`` runs of ``m`` two-level factors (+-1), the first factor varying slowest."""
    return np.array(list(itertools.product((-1, 1), repeat=m)), dtype=int).reshape(-1, m)


def contrasts(design: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Effect of each column: mean of ``y`` at +1 minus mean at -1 (balanced columns)."""
    X = np.asarray(design, float)
    return 2.0 * (X.T @ np.asarray(y, float)) / X.shape[0]


def lenth_margin(effects: np.ndarray, level: float = 0.95) -> tuple[float, float]:
    """Lenth's pseudo standard error of unreplicated effects and the margin of error at
    ``level`` (``t`` quantile with ``m / 3`` degrees of freedom): an effect is distinguished
    from noise and from the sparse others when it exceeds the margin."""
    a = np.abs(np.asarray(effects, float))
    if a.size == 0:
        return 0.0, 0.0
    s0 = 1.5 * float(np.median(a))
    small = a[a < 2.5 * s0]
    pse = 1.5 * float(np.median(small)) if small.size else 0.0
    d = max(a.size / 3.0, 1.0)
    return pse, float(stats.t.ppf(0.5 + level / 2, d)) * pse


def interaction_columns(design: np.ndarray) -> dict[tuple[int, int], np.ndarray]:
    """Products of every pair of columns (the two-factor interaction contrasts)."""
    k = design.shape[1]
    return {(i, j): design[:, i] * design[:, j] for i in range(k) for j in range(i + 1, k)}
