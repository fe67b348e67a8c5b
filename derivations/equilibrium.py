"""Circular equilibria of two mutually pursuing UAVs (section 4.1) and what moves them.

All results are obtained from :func:`swarmstab.derivations.relative.derive_relative_model`; each
equilibrium carries its residual, which simplifies to exactly zero.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from swarmstab.derivations import agent
from swarmstab.derivations.errors import CheckFailedError
from swarmstab.derivations.relative import (
    DerivationStep,
    close_loop,
    derive_relative_model,
    equal_uavs,
)
from swarmstab.derivations.store import persistent
from swarmstab.derivations.symbols import (
    V1,
    V2,
    R,
    V,
    dphi,
    dpsi1,
    dpsi2,
    eta_H_max,
    k,
    k1,
    k2,
    omega,
    theta,
    theta1,
    theta2,
    w_c,
)

#: Direction of rotation: +1 counter-clockwise (the paper's equilibrium), -1 clockwise (mirror).
DIRECTIONS = {"counter-clockwise": 1, "clockwise": -1}


@dataclass(frozen=True)
class EquilibriumResult:
    """A circular equilibrium of the two-UAV relative model.

    Attributes
    ----------
    direction
        ``"counter-clockwise"`` (the paper's, ``delta_psi = (-pi/2, pi/2)``) or ``"clockwise"``.
    point
        State values, keyed by the symbols of :data:`swarmstab.derivations.symbols.STATE`.
    gain_condition
        Substitution for ``k_2`` under which the closed form holds (``V_1/k_1 = V_2/k_2``).
    separation
        ``R_0``, the distance between the UAVs.
    turn_rate
        Signed rate of rotation of the LOS (and of each heading), rad/s.
    circle_radii
        Radius of each UAV's circle about the common centre, ``V_i / |omega|``.
    residual
        The model's rates at the equilibrium; exactly zero.
    steps
        The derivation.
    """

    direction: str
    point: dict[sp.Symbol, sp.Expr]
    gain_condition: dict[sp.Symbol, sp.Expr]
    separation: sp.Expr
    turn_rate: sp.Expr
    circle_radii: tuple[sp.Expr, sp.Expr]
    residual: sp.Matrix
    steps: tuple[DerivationStep, ...]

    def equal(self) -> EquilibriumResult:
        """The same equilibrium for identical UAVs (``V_1 = V_2 = V``, ``k_1 = k_2 = k``)."""
        return EquilibriumResult(
            direction=self.direction,
            point={s: sp.simplify(equal_uavs(v)) for s, v in self.point.items()},
            gain_condition={},
            separation=sp.simplify(equal_uavs(self.separation)),
            turn_rate=sp.simplify(equal_uavs(self.turn_rate)),
            circle_radii=tuple(sp.simplify(equal_uavs(r)) for r in self.circle_radii),
            residual=sp.simplify(equal_uavs(self.residual)),
            steps=self.steps,
        )


def vertical_equilibrium_steps() -> tuple[dict[sp.Symbol, sp.Expr], tuple[DerivationStep, ...]]:
    """Solve the pitch equations: ``theta_1 = theta``, ``theta_2 = -theta``, then ``theta = 0``.

    With ``theta_1 = theta`` and ``theta_2 = -theta`` the LOS elevation rate factors as
    ``sin(theta) cos(theta)`` times a sum of non-negative terms that vanishes only when
    ``cos(delta_psi_1) = 1`` and ``cos(delta_psi_2) = -1`` (no circular motion), so
    ``theta = 0`` on the chart.
    """
    rhs = derive_relative_model().rhs
    t1 = sp.solve(rhs[4], theta1)[0]
    t2 = sp.solve(rhs[5], theta2)[0]
    elevation_rate = sp.factor(sp.simplify(rhs[3].subs({theta1: t1, theta2: t2})))
    steps = (
        DerivationStep("pitch", "theta_1' = 0 and theta_2' = 0", sp.Matrix([t1, t2])),
        DerivationStep("elevation", "LOS elevation rate with those pitches", elevation_rate),
    )
    zero = {theta: sp.Integer(0)}
    return {theta1: t1.subs(zero), theta2: t2.subs(zero), **zero}, steps


@persistent
def derive_circular_equilibrium(direction: str = "counter-clockwise") -> EquilibriumResult:
    """Derive the circular equilibrium in closed form.

    Steps: pitch equations give level flight; ``delta_psi_i' = 0`` makes each heading turn at
    the LOS rate ``omega``, which gives ``delta_psi_1 = -omega V_1/k_1`` and
    ``delta_psi_2 = pi - omega V_2/k_2``; ``R' = 0`` then reads
    ``V_2 cos(pi - omega tau_2) = V_1 cos(omega tau_1)`` with ``tau_i = V_i/k_i``. For
    ``tau_1 = tau_2 = tau`` it becomes ``(V_1 + V_2) cos(omega tau) = 0``, so
    ``omega tau = +- pi/2`` on the chart; the LOS rate equation then gives ``R_0``.

    Parameters
    ----------
    direction
        ``"counter-clockwise"`` (paper) or ``"clockwise"`` (the mirror equilibrium).
    """
    if direction not in DIRECTIONS:
        raise ValueError(f"direction must be one of {sorted(DIRECTIONS)}, got {direction!r}")
    sign = DIRECTIONS[direction]
    rhs = derive_relative_model().rhs
    level, steps = vertical_equilibrium_steps()
    horizontal = rhs.subs(level)
    los_rate = sp.simplify(derive_relative_model().relative_rates["psi_dot"].subs(level))
    # delta_psi_i' = psi_i' - omega = 0  ->  headings in terms of the turn rate omega
    d1 = sp.solve(sp.Eq(horizontal[1] + los_rate, omega), dpsi1)[0]
    d2 = sp.solve(sp.Eq(horizontal[2] + los_rate, omega), dpsi2)[0]
    tau = sp.Symbol("tau", positive=True)
    gain_condition = {k2: k1 * V2 / V1}
    range_rate = sp.simplify(horizontal[0].subs({dpsi1: d1, dpsi2: d2}).subs(gain_condition))
    range_rate_tau = sp.simplify(range_rate.subs(omega, tau * omega * k1 / V1))
    x = sp.Symbol("x", real=True)  # x = omega tau; the chart delta_psi_1 in (-pi, pi]
    roots = sp.solveset(range_rate_tau.subs(omega * tau, x), x, sp.Interval.Ropen(-sp.pi, sp.pi))
    chosen = [r for r in roots if sp.sign(r) == sign]
    if len(chosen) != 1:
        raise CheckFailedError(f"expected one root of R' = 0 per direction, got {roots}")
    w_eq = sp.simplify(chosen[0] * k1 / V1)  # omega = (omega tau) / tau_1
    d1_eq = sp.simplify(d1.subs(gain_condition).subs(omega, w_eq))
    d2_eq = sp.simplify(d2.subs(gain_condition).subs(omega, w_eq))
    R_eq = sp.solve(sp.Eq(los_rate.subs({dpsi1: d1_eq, dpsi2: d2_eq}), w_eq), R)[0]
    point = {R: sp.simplify(R_eq), dpsi1: d1_eq, dpsi2: d2_eq, **level}
    residual = sp.simplify(rhs.subs(gain_condition).subs(point))
    steps = (
        *steps,
        DerivationStep("headings", "delta_psi_i' = 0 with LOS rate omega", sp.Matrix([d1, d2])),
        DerivationStep("range", "R' = 0 with tau_1 = tau_2 (omega = tau omega' k_1/V_1)",
                       range_rate_tau),
        DerivationStep("turn rate", "root of cos(omega tau) on the chart", w_eq),
        DerivationStep("separation", "LOS rate equation", point[R]),
    )
    return EquilibriumResult(
        direction=direction,
        point=point,
        gain_condition=gain_condition,
        separation=point[R],
        turn_rate=w_eq,
        circle_radii=(sp.simplify(V1 / sp.Abs(w_eq)), sp.simplify(V2 / sp.Abs(w_eq))),
        residual=residual,
        steps=steps,
    )


def equilibrium_conditions() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Level-flight equilibrium conditions for arbitrary ``V_1, V_2, k_1, k_2``.

    Returns the three horizontal rates at ``theta = theta_1 = theta_2 = 0``; their common zeros
    are the circular equilibria. For ``V_1/k_1 != V_2/k_2`` the range condition is
    transcendental in the turn rate and is solved numerically (``swarmstab.stability.linear``).
    """
    level, _ = vertical_equilibrium_steps()
    horizontal = derive_relative_model().rhs.subs(level)
    return tuple(sp.simplify(horizontal[i]) for i in range(3))


@dataclass(frozen=True)
class WeightedGainResult:
    """Effect of a rule weight on the pursuit gain (superposition (10)-(11)).

    ``effective_gain`` is the gain of the equivalent single-rule pursuit law; ``residual`` is the
    difference of the two right-hand sides (exactly zero); ``separation`` and ``circle_radius``
    are the equal-UAV equilibrium values with the effective gain.
    """

    effective_gain: sp.Expr
    residual: sp.Matrix
    separation: sp.Expr
    circle_radius: sp.Expr


@persistent
def derive_weighted_gain() -> WeightedGainResult:
    """Cohesion alone with weight ``w_c``: (10) gives ``eta_H = k w_c (psi_C - psi)``.

    The weighted closed loop equals the unweighted one with ``k`` replaced by ``w_c k``, so
    every equilibrium and eigenvalue result holds with ``k -> w_c k``.
    """
    psi_own, theta_own, psi_req, theta_req = sp.symbols("psi_o theta_o psi_r theta_r", real=True)
    weighted = agent.kinematics(
        psi_own,
        theta_own,
        V,
        k * agent.superposed_error([w_c], [psi_req], psi_own),
        k * agent.superposed_error([w_c], [theta_req], theta_own),
    )
    k_eff = sp.Symbol("k_eff", positive=True)
    plain = agent.pursuit_rhs(psi_own, theta_own, V, k_eff, psi_req - psi_own,
                              theta_req - theta_own)
    gain = sp.solve(sp.Eq(weighted[3], plain[3]), k_eff)[0]
    residual = sp.simplify(weighted - plain.subs(k_eff, gain))
    eq = derive_circular_equilibrium().equal()
    return WeightedGainResult(
        effective_gain=gain,
        residual=residual,
        separation=sp.simplify(eq.separation.subs(k, gain)),
        circle_radius=sp.simplify(eq.circle_radii[0].subs(k, gain)),
    )


@dataclass(frozen=True)
class LoadLimitedEquilibriumResult:
    """Circular equilibria of identical UAVs under ``|eta_H| <= eta_H_max``.

    Attributes
    ----------
    threshold
        ``k pi / 2``: the horizontal acceleration the unlimited equilibrium needs. For
        ``eta_H_max >= threshold`` the equilibrium of :func:`derive_circular_equilibrium` is
        unchanged.
    family
        For ``eta_H_max < threshold``: the state along a one-parameter family of equilibria,
        parameterised by the phase gap ``Delta_phi`` of the UAVs on their common circle.
    phase_range
        ``(Delta_phi_min, Delta_phi_max)`` where both UAVs stay saturated.
    circle_radius, turn_rate
        ``V^2/eta_H_max`` and ``eta_H_max/V`` on the family.
    separation_at_opposition
        ``R`` at ``Delta_phi = pi`` (diametrically opposite UAVs).
    residual
        The saturated model's rates along the family; exactly zero.
    """

    threshold: sp.Expr
    family: dict[sp.Symbol, sp.Expr]
    phase_range: tuple[sp.Expr, sp.Expr]
    circle_radius: sp.Expr
    turn_rate: sp.Expr
    separation_at_opposition: sp.Expr
    residual: sp.Matrix


@persistent
def derive_load_limited_equilibrium() -> LoadLimitedEquilibriumResult:
    """Effect of a horizontal load-factor limit on the circular equilibrium.

    At the unlimited equilibrium each heading error is ``pi/2``, so ``|eta_H| = k pi/2``. Below
    that the law saturates: both UAVs turn at ``eta_H_max/V`` on one circle of radius
    ``V^2/eta_H_max``; constant range needs a common centre, and any phase gap ``Delta_phi``
    works while both heading errors (``Delta_phi/2`` and ``pi - Delta_phi/2``, by the
    tangent-chord angle) stay above ``eta_H_max/k``. The isolated equilibrium becomes a
    continuum.
    """
    eq = derive_circular_equilibrium().equal()
    e1 = -eq.point[dpsi1]  # heading error of UAV 1 at the unlimited equilibrium
    threshold = sp.simplify(k * e1)
    model = close_loop(eta_H_max, eta_H_max)
    family = {
        R: 2 * V**2 * sp.sin(dphi / 2) / eta_H_max,
        dpsi1: -dphi / 2,
        dpsi2: dphi / 2,
        theta: sp.Integer(0),
        theta1: sp.Integer(0),
        theta2: sp.Integer(0),
    }
    residual = sp.simplify(equal_uavs(model.rhs).subs(family))
    lo = sp.solve(sp.Eq(k * dphi / 2, eta_H_max), dphi)[0]
    hi = sp.solve(sp.Eq(k * (sp.pi - dphi / 2), eta_H_max), dphi)[0]
    return LoadLimitedEquilibriumResult(
        threshold=threshold,
        family=family,
        phase_range=(lo, hi),
        circle_radius=V**2 / eta_H_max,
        turn_rate=eta_H_max / V,
        separation_at_opposition=sp.simplify(family[R].subs(dphi, sp.pi)),
        residual=residual,
    )
