"""Routh-Hurwitz stability test for polynomials with symbolic or numeric coefficients.

SymPy (1.14) has no Routh-Hurwitz routine; this module provides the Routh array with the two
classical special cases:

* a zero in the first column (row not all zero) is replaced by a small positive ``epsilon``
  and the sign pattern read in the limit ``epsilon -> 0+``;
* a row of zeros is replaced by the derivative of the auxiliary polynomial formed from the
  row above (roots symmetric about the origin).

It also gives the Hurwitz determinants (the leading principal minors of the Hurwitz matrix),
the second, independent form of the same criterion used in the tests.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import sympy as sp

EPS = sp.Symbol("epsilon", positive=True)


@dataclass(frozen=True)
class RouthResult:
    """Routh array of a polynomial.

    Attributes
    ----------
    coefficients
        Polynomial coefficients, highest power first.
    array
        Rows of the Routh array (each padded to equal length).
    first_column
        First entry of each row; may contain ``epsilon``.
    used_epsilon, used_auxiliary
        Whether a special case occurred.
    """

    coefficients: tuple[sp.Expr, ...]
    array: tuple[tuple[sp.Expr, ...], ...]
    first_column: tuple[sp.Expr, ...]
    used_epsilon: bool
    used_auxiliary: bool

    def conditions(self) -> tuple[sp.Expr, ...]:
        """Expressions that must all be positive for Hurwitz stability (leading one normalised)."""
        lead = self.first_column[0]
        return tuple(sp.simplify(c / lead) for c in self.first_column)

    def sign_changes(self) -> int:
        """Number of sign changes in the first column = roots with positive real part.

        Only for numeric coefficients (``epsilon`` is resolved as ``0+``). With an auxiliary
        polynomial, roots on the imaginary axis are not counted.
        """
        signs = [_limit_sign(c) for c in self.first_column]
        return sum(1 for a, b in itertools.pairwise(signs) if a != b)

    def is_hurwitz(self) -> bool:
        """True when every root has a negative real part (numeric coefficients only)."""
        if self.used_auxiliary:
            return False  # roots symmetric about the origin: some lie on or right of the axis
        signs = [_limit_sign(c) for c in self.first_column]
        return all(s == signs[0] for s in signs) and not self.used_epsilon


def _limit_sign(value: sp.Expr) -> int:
    """Sign of a first-column entry; with ``epsilon``, the sign as ``epsilon -> 0+``."""
    expr = sp.sympify(value)
    if expr.has(EPS):
        for order in range(6):  # sign of the leading term of the expansion in epsilon
            lim = sp.limit(expr / EPS**order, EPS, 0, "+")
            if lim != 0:
                expr = lim
                break
        if expr.is_infinite:
            return 1 if expr == sp.oo else -1
    if not expr.is_number:
        raise TypeError(f"sign of a symbolic Routh entry is undecidable here: {value}")
    if expr == 0:
        raise ValueError("zero Routh pivot after the epsilon limit")
    return 1 if expr > 0 else -1


def coefficients_of(poly: sp.Expr, var: sp.Symbol) -> tuple[sp.Expr, ...]:
    """Coefficients of ``poly`` in ``var``, highest power first."""
    return tuple(sp.Poly(sp.expand(poly), var).all_coeffs())


def routh_array(coefficients: Sequence[sp.Expr]) -> RouthResult:
    """Build the Routh array of ``a_0 s^n + a_1 s^(n-1) + ... + a_n``.

    Parameters
    ----------
    coefficients
        ``[a_0, ..., a_n]`` with ``a_0 != 0``.
    """
    coeffs = [sp.sympify(c) for c in coefficients]
    if not coeffs or coeffs[0] == 0:
        raise ValueError(f"leading coefficient must be non-zero, got {coefficients!r}")
    degree = len(coeffs) - 1
    width = degree // 2 + 1
    row0 = coeffs[0::2] + [sp.Integer(0)] * (width - len(coeffs[0::2]))
    row1 = coeffs[1::2] + [sp.Integer(0)] * (width - len(coeffs[1::2]))
    rows = [row0, row1]
    used_eps = used_aux = False
    for r in range(2, degree + 1):
        above, top = rows[-1], rows[-2]
        if all(sp.simplify(c) == 0 for c in above):
            # row of zeros: auxiliary polynomial from `top`, order degree - (r - 2)
            order = degree - (r - 2)
            powers = [order - 2 * j for j in range(width)]
            above = [sp.expand(top[j] * p) if p > 0 else sp.Integer(0)
                     for j, p in enumerate(powers)]
            above = [a for a in above] + [sp.Integer(0)] * (width - len(above))
            rows[-1] = above
            used_aux = True
        pivot = above[0]
        if sp.simplify(pivot) == 0:
            pivot = EPS
            above = [EPS, *above[1:]]
            rows[-1] = above
            used_eps = True
        new = [
            sp.simplify((pivot * top[j + 1] - top[0] * above[j + 1]) / pivot)
            for j in range(width - 1)
        ] + [sp.Integer(0)]
        rows.append(new)
    if len(rows) > degree + 1:
        rows = rows[: degree + 1]
    return RouthResult(
        coefficients=tuple(coeffs),
        array=tuple(tuple(r) for r in rows),
        first_column=tuple(r[0] for r in rows),
        used_epsilon=used_eps,
        used_auxiliary=used_aux,
    )


def hurwitz_minors(coefficients: Sequence[sp.Expr]) -> tuple[sp.Expr, ...]:
    """Leading principal minors ``Delta_1 .. Delta_n`` of the Hurwitz matrix.

    With ``a_0 > 0`` all roots have negative real parts iff every minor is positive.
    """
    a = [sp.sympify(c) for c in coefficients]
    degree = len(a) - 1

    def coeff(i: int) -> sp.Expr:
        return a[i] if 0 <= i <= degree else sp.Integer(0)

    H = sp.Matrix(degree, degree, lambda i, j: coeff(2 * (j + 1) - (i + 1)))
    return tuple(sp.factor(H[:m, :m].det()) for m in range(1, degree + 1))


def positive_for(expr: sp.Expr, positive_symbols: Sequence[sp.Symbol]) -> bool | None:
    """Decide ``expr > 0`` when every symbol in ``positive_symbols`` is positive.

    Returns ``True``/``False`` when SymPy's assumptions decide it, ``None`` otherwise.
    """
    dummies = {s: sp.Symbol(f"_{s.name}_pos", positive=True) for s in positive_symbols}
    return sp.simplify(sp.sympify(expr).subs(dummies)).is_positive
