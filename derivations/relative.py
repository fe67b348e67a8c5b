"""Two pursuing UAVs in relative (LOS) coordinates, derived from the inertial model.

The relative equations of section 4.1, the paper's (32)-(38), are obtained here by
differentiating the line-of-sight geometry of two inertial UAVs (agent model (1)-(5)) and
closing the loop with the pursuit law (6)-(9): UAV 1 pursues UAV 2 and UAV 2 pursues UAV 1,
which is the cohesion rule (12)-(13) for a pair. Nothing is transcribed from the paper.

Chart
-----
The derivation is valid on the chart ``R > 0``, ``|theta| < pi/2`` (so that
``sqrt(R^2 cos^2 theta) = R cos theta``), ``|theta_i| < pi/2`` (equation (4) defined), and on
the heading-error branches ``delta_psi_1 in (-pi, pi]`` and ``delta_psi_2 in [0, 2 pi)``, where
the wrap of the heading errors to (-pi, pi] is the identity. Both circular equilibria (the
counter-clockwise one at ``(-pi/2, pi/2)`` and the mirror one at ``(pi/2, 3 pi/2)``) lie inside.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from swarmstab.derivations import agent
from swarmstab.derivations.errors import CheckFailedError
from swarmstab.derivations.store import persistent
from swarmstab.derivations.symbols import (
    PARAMS,
    STATE,
    V1,
    V2,
    R,
    V,
    dpsi1,
    dpsi2,
    k,
    k1,
    k2,
    psi,
    psi1,
    psi2,
    t,
    theta,
    theta1,
    theta2,
)

#: Validity ranges of the relative chart, for documentation and the report.
CHART: dict[str, str] = {
    "R": "R > 0",
    "theta": "-pi/2 < theta < pi/2",
    "theta_i": "-pi/2 < theta_i < pi/2",
    "delta_psi_1": "-pi < delta_psi_1 <= pi  (wrap(psi - psi_1) = -delta_psi_1)",
    "delta_psi_2": "0 <= delta_psi_2 < 2 pi  (wrap(psi + pi - psi_2) = pi - delta_psi_2)",
}


@dataclass(frozen=True)
class DerivationStep:
    """One labelled step of a derivation, kept for the report."""

    label: str
    description: str
    expr: sp.Basic


@dataclass(frozen=True)
class LOSRatesResult:
    """Rates of the LOS range, azimuth and elevation of two UAVs flying (1)-(3).

    Expressions in ``R, psi, theta`` (LOS from UAV 1 to UAV 2) and the UAV angles
    ``psi_i, theta_i`` with speeds ``V_i``.
    """

    R_dot: sp.Expr
    psi_dot: sp.Expr
    theta_dot: sp.Expr
    steps: tuple[DerivationStep, ...]


@dataclass(frozen=True)
class RelativeModelResult:
    """Closed-loop two-UAV relative model.

    Attributes
    ----------
    state
        ``(R, delta_psi_1, delta_psi_2, theta, theta_1, theta_2)``, the order of (39).
    params
        ``(V_1, V_2, k_1, k_2)``.
    rhs
        Column of the state rates, in ``state`` and ``params`` only.
    rates
        Named rates in the variables of the paper's (32)-(38): ``R_dot``, ``psi_dot``,
        ``theta_dot``, ``psi1_dot``, ``theta1_dot``, ``psi2_dot``, ``theta2_dot`` (in terms of
        ``R, psi, theta, psi_i, theta_i``).
    relative_rates
        The same rates with ``psi_i = psi + delta_psi_i`` (``psi`` drops out).
    heading_errors
        The wrapped heading errors of UAV 1 and UAV 2 on the chart.
    steps
        The derivation, step by step.
    """

    state: tuple[sp.Symbol, ...]
    params: tuple[sp.Symbol, ...]
    rhs: sp.Matrix
    rates: dict[str, sp.Expr]
    relative_rates: dict[str, sp.Expr]
    heading_errors: tuple[sp.Expr, sp.Expr]
    steps: tuple[DerivationStep, ...]


def _inertial_positions() -> tuple[list[sp.Expr], list[sp.Expr]]:
    p1 = [sp.Function(name)(t) for name in ("x_1", "y_1", "z_1")]
    p2 = [sp.Function(name)(t) for name in ("x_2", "y_2", "z_2")]
    return p1, p2


def los_offset(R_: sp.Expr, psi_: sp.Expr, theta_: sp.Expr) -> list[sp.Expr]:
    """Cartesian LOS vector ``P_2 - P_1`` of range ``R`` at azimuth ``psi``, elevation ``theta``."""
    return [
        R_ * sp.cos(theta_) * sp.cos(psi_),
        R_ * sp.cos(theta_) * sp.sin(psi_),
        R_ * sp.sin(theta_),
    ]


@persistent
def derive_los_rates() -> LOSRatesResult:
    """Differentiate the LOS geometry of two inertial UAVs.

    Steps: (i) ``R = |P_2 - P_1|``, ``psi = atan2(dy, dx)``, ``theta = atan2(dz, rho)``;
    (ii) differentiate in time by the chain rule; (iii) replace the position derivatives by the
    kinematics (1)-(3) of each UAV; (iv) express the positions through ``(R, psi, theta)`` and
    simplify on the chart. The results correspond to the paper's (32), (33), (34).
    """
    p1, p2 = _inertial_positions()
    d = [b_ - a_ for a_, b_ in zip(p1, p2, strict=True)]
    R_geom = sp.sqrt(sum(c**2 for c in d))
    az, el = agent.los_angles(*d)
    v1 = agent.velocity(psi1, theta1, V1)
    v2 = agent.velocity(psi2, theta2, V2)
    velocity_subs = {sp.Derivative(p1[i], t): v1[i] for i in range(3)}
    velocity_subs.update({sp.Derivative(p2[i], t): v2[i] for i in range(3)})
    offset = los_offset(R, psi, theta)
    geometry_subs = {p2[i]: p1[i] + offset[i] for i in range(3)}
    steps = [
        DerivationStep("geometry", "LOS range, azimuth and elevation", sp.Matrix([R_geom, az, el]))
    ]
    rates = []
    for name, q in (("R", R_geom), ("psi", az), ("theta", el)):
        raw = sp.diff(q, t)
        closed = raw.subs(velocity_subs).subs(geometry_subs)
        simple = sp.simplify(closed).subs(sp.Abs(sp.cos(theta)), sp.cos(theta))
        simple = sp.simplify(simple)
        steps.append(DerivationStep(f"d{name}/dt", f"chain rule for {name}", raw))
        steps.append(DerivationStep(f"{name}_dot", f"{name} rate on the chart", simple))
        rates.append(simple)
    return LOSRatesResult(R_dot=rates[0], psi_dot=rates[1], theta_dot=rates[2],
                          steps=tuple(steps))


def reversed_los_residual() -> sp.Matrix:
    """Residual of the claim that the LOS from UAV 2 to UAV 1 is ``(psi + pi, -theta)``.

    UAV 2 pursues UAV 1, so its required heading and pitch are the angles of ``P_1 - P_2``.
    The returned column (unit-vector components of ``-(P_2 - P_1)/R`` minus those of the
    direction ``(psi + pi, -theta)``) simplifies to zero exactly.
    """
    back = [-c / R for c in los_offset(R, psi, theta)]
    claimed = [c / R for c in los_offset(R, psi + sp.pi, -theta)]
    return sp.Matrix([sp.simplify(a - b_) for a, b_ in zip(back, claimed, strict=True)])


def close_loop(
    eta_H_1: sp.Expr | None = None, eta_H_2: sp.Expr | None = None
) -> RelativeModelResult:
    """Close the loop: each UAV pursues the other, (6)-(9), and write the rates in (39)'s states.

    UAV 1's required angles are the LOS ``(psi, theta)``; UAV 2's are the reversed LOS
    ``(psi + pi, -theta)`` (see :func:`reversed_los_residual`). On the chart the wrapped
    heading errors are ``-delta_psi_1`` and ``pi - delta_psi_2``.

    Parameters
    ----------
    eta_H_1, eta_H_2
        Horizontal accelerations to use instead of the linear pursuit law (6), e.g. a
        saturated value ``eta_H_max`` on the branch where the load-factor limit is active.
        ``None`` keeps ``k_i`` times the heading error.
    """
    los = derive_los_rates()
    e_psi_1 = psi - psi1  # wrap is the identity on the chart
    e_psi_2 = psi + sp.pi - psi2
    rhs_1 = agent.pursuit_rhs(psi1, theta1, V1, k1, e_psi_1, theta - theta1)
    rhs_2 = agent.pursuit_rhs(psi2, theta2, V2, k2, e_psi_2, -theta - theta2)
    if eta_H_1 is not None:
        rhs_1[3] = agent.kinematics(psi1, theta1, V1, eta_H_1, 0)[3]
    if eta_H_2 is not None:
        rhs_2[3] = agent.kinematics(psi2, theta2, V2, eta_H_2, 0)[3]
    rates = {
        "R_dot": los.R_dot,
        "psi_dot": los.psi_dot,
        "theta_dot": los.theta_dot,
        "psi1_dot": rhs_1[3],
        "theta1_dot": rhs_1[4],
        "psi2_dot": rhs_2[3],
        "theta2_dot": rhs_2[4],
    }
    to_relative = {psi1: psi + dpsi1, psi2: psi + dpsi2}
    rel = {name: sp.simplify(expr.subs(to_relative)) for name, expr in rates.items()}
    rhs = sp.Matrix(
        [
            rel["R_dot"],
            rel["psi1_dot"] - rel["psi_dot"],
            rel["psi2_dot"] - rel["psi_dot"],
            rel["theta_dot"],
            rel["theta1_dot"],
            rel["theta2_dot"],
        ]
    )
    if psi in rhs.free_symbols:  # the LOS azimuth must drop out: rotation invariance about z
        raise CheckFailedError("relative model depends on the absolute LOS azimuth psi")
    pursuit = sp.Matrix(
        [rates["psi1_dot"], rates["theta1_dot"], rates["psi2_dot"], rates["theta2_dot"]]
    )
    steps = (
        *los.steps,
        DerivationStep("pursuit", "UAV 1 pursues UAV 2, UAV 2 pursues UAV 1", pursuit),
        DerivationStep("relative", "rates in the states of (39)", rhs),
    )
    return RelativeModelResult(
        state=STATE,
        params=PARAMS,
        rhs=rhs,
        rates=rates,
        relative_rates=rel,
        heading_errors=(sp.simplify(e_psi_1.subs(to_relative)), e_psi_2.subs(to_relative)),
        steps=steps,
    )


@persistent
def derive_relative_model() -> RelativeModelResult:
    """The closed-loop two-UAV relative model with the linear pursuit law (:func:`close_loop`)."""
    return close_loop()


def equal_uavs(expr: sp.Basic) -> sp.Basic:
    """Specialise to identical UAVs, ``V_1 = V_2 = V`` and ``k_1 = k_2 = k``."""
    return expr.subs({V1: V, V2: V, k1: k, k2: k})


@dataclass(frozen=True)
class PlanarModelResult:
    """The planar (2D) restriction of the relative model.

    ``invariance_residual`` holds the out-of-plane rates evaluated on the plane
    ``theta = theta_1 = theta_2 = 0``; they vanish identically, so the plane is invariant and
    the restriction is exact.
    """

    state: tuple[sp.Symbol, ...]
    rhs: sp.Matrix
    invariance_residual: sp.Matrix


def planar_restriction(rhs: sp.Matrix) -> PlanarModelResult:
    """Restrict a relative-model right-hand side (in :data:`STATE` order) to the plane."""
    plane = {theta: 0, theta1: 0, theta2: 0}
    on_plane = rhs.subs(plane)
    return PlanarModelResult(
        state=STATE[:3],
        rhs=sp.simplify(on_plane[:3, 0]),
        invariance_residual=sp.simplify(on_plane[3:, 0]),
    )
