"""Linearisation at the circular equilibrium: Jacobian (39), characteristic polynomial (40),
closed-form eigenvalues, damping and the Routh-Hurwitz stability region.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from swarmstab.derivations.equilibrium import (
    derive_circular_equilibrium,
    derive_load_limited_equilibrium,
)
from swarmstab.derivations.errors import CheckFailedError
from swarmstab.derivations.relative import close_loop, derive_relative_model, equal_uavs
from swarmstab.derivations.routh import RouthResult, coefficients_of, hurwitz_minors, routh_array
from swarmstab.derivations.store import persistent
from swarmstab.derivations.symbols import STATE, V1, V, b, eta_H_max, k, k1, lam


@dataclass(frozen=True)
class ModeResult:
    """One factor of the characteristic polynomial and its modal data.

    ``factor`` is monic in ``lambda``; for a quadratic ``lambda^2 + 2 zeta w_n lambda + w_n^2``
    the damping ratio ``zeta`` and natural frequency ``w_n`` follow; a linear factor
    ``lambda + a`` is a real mode with ``zeta = 1`` and ``w_n = a``.
    """

    plane: str
    factor: sp.Expr
    multiplicity: int
    eigenvalues: tuple[sp.Expr, ...]
    damping: sp.Expr
    natural_frequency: sp.Expr


@dataclass(frozen=True)
class LinearizationResult:
    """Linear analysis of the two-UAV relative model at the counter-clockwise equilibrium.

    Attributes
    ----------
    jacobian_general
        Jacobian for ``V_1, V_2, k_1`` with ``k_2 = k_1 V_2 / V_1``.
    jacobian
        Jacobian for identical UAVs, in ``V, k`` (the paper's (39)).
    char_poly
        ``det(lambda I - A)``, expanded, for identical UAVs.
    char_poly_factored
        The same, factored.
    char_poly_general_residual
        ``det(lambda I - A_general)`` minus ``char_poly`` with ``k/V -> k_1/V_1``: exactly zero,
        so the spectrum depends on ``k_1/V_1`` only.
    modes
        The factors with their eigenvalues, damping ratios and natural frequencies.
    eigenvalues
        All six eigenvalues with multiplicity.
    routh
        Routh array of ``char_poly`` with ``k = b V``.
    stability_conditions
        First-column entries normalised by the first, written in ``b = k/V``.
    hurwitz
        Hurwitz determinants of ``char_poly`` in ``b = k/V``.
    planar_jacobian, planar_char_poly
        Restriction to the horizontal plane (states ``R, delta_psi_1, delta_psi_2``).
    """

    jacobian_general: sp.Matrix
    jacobian: sp.Matrix
    char_poly: sp.Expr
    char_poly_factored: sp.Expr
    char_poly_general_residual: sp.Expr
    modes: tuple[ModeResult, ...]
    eigenvalues: tuple[sp.Expr, ...]
    routh: RouthResult
    stability_conditions: tuple[sp.Expr, ...]
    hurwitz: tuple[sp.Expr, ...]
    planar_jacobian: sp.Matrix
    planar_char_poly: sp.Expr


def jacobian_at(rhs: sp.Matrix, point: dict[sp.Symbol, sp.Expr]) -> sp.Matrix:
    """Jacobian of ``rhs`` with respect to :data:`STATE`, evaluated at ``point``."""
    return sp.simplify(rhs.jacobian(sp.Matrix(STATE)).subs(point))


def mode_data(factor: sp.Expr) -> tuple[tuple[sp.Expr, ...], sp.Expr, sp.Expr]:
    """Eigenvalues, damping ratio and natural frequency of a monic factor in ``lambda``.

    A complex pair is written ``-zeta w_n +- i w_d`` with the damped frequency ``w_d > 0``.
    """
    coeffs = coefficients_of(factor, lam)
    if len(coeffs) == 2:
        return (sp.simplify(-coeffs[1]),), sp.Integer(1), sp.simplify(coeffs[1])
    if len(coeffs) == 3:
        _, c1, c0 = coeffs
        wn = sp.sqrt(c0)
        disc = sp.simplify(c1**2 / 4 - c0)
        if disc.is_negative:
            root = sp.I * sp.simplify(sp.sqrt(-disc))
        else:
            root = sp.simplify(sp.sqrt(disc))
        centre = sp.simplify(-c1 / 2)
        return (centre + root, centre - root), sp.simplify(c1 / (2 * wn)), sp.simplify(wn)
    raise ValueError(f"factor of degree {len(coeffs) - 1} is not first or second order: {factor}")


def _plane_of(factor: sp.Expr, horizontal: sp.Expr) -> str:
    return "horizontal" if sp.rem(horizontal, factor, lam) == 0 else "vertical"


@persistent
def derive_linearization() -> LinearizationResult:
    """Linearise at the counter-clockwise circular equilibrium and analyse the spectrum."""
    model = derive_relative_model()
    eq = derive_circular_equilibrium("counter-clockwise")
    A_general = jacobian_at(model.rhs.subs(eq.gain_condition), eq.point)
    eq_equal = eq.equal()
    A = jacobian_at(equal_uavs(model.rhs), eq_equal.point)
    I6 = sp.eye(6)
    char_poly = sp.expand((lam * I6 - A).det(method="berkowitz"))
    factored = sp.factor(char_poly, lam)
    general_poly = sp.expand((lam * I6 - A_general).det(method="berkowitz"))
    residual = sp.simplify(general_poly - char_poly.subs(k, k1 * V / V1))
    A_planar = A[:3, :3]
    horizontal_poly = sp.expand((lam * sp.eye(3) - A_planar).det(method="berkowitz"))
    planar_poly = sp.factor(horizontal_poly, lam)
    modes = []
    _, raw_factors = sp.factor_list(char_poly, lam)
    factors = [(sp.Poly(f, lam).monic().as_expr(), m) for f, m in raw_factors if f.has(lam)]
    for fac, mult in factors:
        roots, zeta, wn = mode_data(fac)
        if sp.rem(horizontal_poly, fac, lam) == 0 and mult > 1:
            planes = ("horizontal", "vertical")  # a shared real factor: one per block
            for plane in planes:
                modes.append(ModeResult(plane, fac, 1, roots, zeta, wn))
            continue
        modes.append(ModeResult(_plane_of(fac, horizontal_poly), fac, mult, roots, zeta, wn))
    eigenvalues = tuple(r for m in modes for r in m.eigenvalues for _ in range(m.multiplicity))
    # In b = k/V the coefficients are b^i times numbers (with pi), which keeps the exact
    # Routh array and Hurwitz determinants cheap and their signs decidable.
    coeffs = tuple(sp.expand(c.subs(k, b * V)) for c in coefficients_of(char_poly, lam))
    routh = routh_array(coeffs)
    conditions = routh.conditions()
    hurwitz = hurwitz_minors(coeffs)
    return LinearizationResult(
        jacobian_general=A_general,
        jacobian=A,
        char_poly=char_poly,
        char_poly_factored=factored,
        char_poly_general_residual=residual,
        modes=tuple(modes),
        eigenvalues=eigenvalues,
        routh=routh,
        stability_conditions=conditions,
        hurwitz=hurwitz,
        planar_jacobian=A_planar,
        planar_char_poly=planar_poly,
    )


@dataclass(frozen=True)
class LoadLimitedLinearizationResult:
    """Spectrum on the saturated family of :func:`derive_load_limited_equilibrium`.

    ``horizontal_char_poly`` is ``lambda (lambda^2 + (eta_H_max/V)^2)``: one zero eigenvalue
    along the family and an undamped pair at the turn rate. The linearisation therefore does
    not give asymptotic stability once ``eta_H_max < k pi/2``.
    """

    jacobian: sp.Matrix
    horizontal_char_poly: sp.Expr
    vertical_char_poly: sp.Expr
    eigenvalues: tuple[sp.Expr, ...]


@persistent
def derive_load_limited_linearization() -> LoadLimitedLinearizationResult:
    """Linearise the saturated closed loop along the load-limited equilibrium family."""
    fam = derive_load_limited_equilibrium()
    rhs = equal_uavs(close_loop(eta_H_max, eta_H_max).rhs)
    A = jacobian_at(rhs, fam.family)
    h = sp.factor(sp.simplify((lam * sp.eye(3) - A[:3, :3]).det()), lam)
    v = sp.factor(sp.simplify((lam * sp.eye(3) - A[3:, 3:]).det()), lam)
    if any(A[i, j] != 0 for i in range(3) for j in range(3, 6)) or any(
        A[i, j] != 0 for i in range(3, 6) for j in range(3)
    ):
        raise CheckFailedError("saturated Jacobian is not block diagonal")
    eig = tuple(sp.simplify(r) for r in sp.roots(sp.Poly(h, lam), multiple=True)) + tuple(
        sp.simplify(r) for r in sp.roots(sp.Poly(v, lam), multiple=True)
    )
    return LoadLimitedLinearizationResult(A, h, v, eig)
