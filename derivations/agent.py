"""One UAV in the inertial frame: kinematics (1)-(5) and the pursuit law (6)-(11).

The functions are generic in their arguments (SymPy expressions or symbols), so the same
objects serve the two-UAV relative derivation, the n-UAV analysis and the numeric simulator's
reference checks.
"""

from __future__ import annotations

from collections.abc import Sequence

import sympy as sp


def kinematics(
    psi: sp.Expr, theta: sp.Expr, V: sp.Expr, eta_H: sp.Expr, eta_V: sp.Expr
) -> sp.Matrix:
    """Rates of the inertial state (x, y, z, psi, theta), equations (1)-(5).

    Parameters
    ----------
    psi, theta
        Heading and pitch angle of the UAV (rad).
    V
        Constant speed (m/s).
    eta_H, eta_V
        Horizontal and vertical acceleration commands (m/s^2).

    Returns
    -------
    sympy.Matrix
        Column ``(x', y', z', psi', theta')``. Equation (4) is singular at ``cos(theta) = 0``.
    """
    return sp.Matrix(
        [
            V * sp.cos(theta) * sp.cos(psi),  # (1)
            V * sp.cos(theta) * sp.sin(psi),  # (2)
            V * sp.sin(theta),  # (3)
            eta_H / (V * sp.cos(theta)),  # (4)
            eta_V / V,  # (5)
        ]
    )


def velocity(psi: sp.Expr, theta: sp.Expr, V: sp.Expr) -> sp.Matrix:
    """Inertial velocity vector, the first three rows of (1)-(3)."""
    return kinematics(psi, theta, V, 0, 0)[:3, 0]


def los_angles(dx: sp.Expr, dy: sp.Expr, dz: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """Azimuth and elevation of the vector (dx, dy, dz), the geometry of (12)-(13).

    The paper writes ``arctan`` of a ratio; ``atan2`` is the quadrant-correct reading
    (see the errata item for (12)).
    """
    return sp.atan2(dy, dx), sp.atan2(dz, sp.sqrt(dx**2 + dy**2))


def pursuit_accelerations(
    heading_error: sp.Expr, pitch_error: sp.Expr, k: sp.Expr
) -> tuple[sp.Expr, sp.Expr]:
    """Pursuit law (6)-(7): accelerations proportional to the angle errors (8)-(9).

    The heading error must already be wrapped to (-pi, pi]; symbolically the caller states
    the branch on which the wrap is the identity.
    """
    return k * heading_error, k * pitch_error


def superposed_error(
    weights: Sequence[sp.Expr], required: Sequence[sp.Expr], current: sp.Expr
) -> sp.Expr:
    """Weighted superposition of rule outputs, equations (10)-(11).

    ``sum_i w_i (required_i - current)``; the same form serves the heading (10) and the
    pitch (11).
    """
    if len(weights) != len(required):
        raise ValueError(
            f"weights and required angles differ in length: {len(weights)} != {len(required)}"
        )
    return sp.Add(*[w * (r - current) for w, r in zip(weights, required, strict=True)])


def pursuit_rhs(
    psi: sp.Expr,
    theta: sp.Expr,
    V: sp.Expr,
    k: sp.Expr,
    heading_error: sp.Expr,
    pitch_error: sp.Expr,
) -> sp.Matrix:
    """Closed-loop inertial rates of a pursuing UAV: (1)-(5) driven by (6)-(9)."""
    eta_H, eta_V = pursuit_accelerations(heading_error, pitch_error, k)
    return kinematics(psi, theta, V, eta_H, eta_V)
