"""The closed loop of n UAVs under cohesion alone, in inertial coordinates, and its Jacobian.

Each UAV flies the kinematics (1)-(5) with the pursuit law (6)-(9) aimed at the centroid of the
other UAVs, (12)-(13) with every other UAV in range, weight 1, no load-factor limit. The
heading error is the wrapped difference of the LOS azimuth and the heading, written without a
branch cut away from +-pi:

    wrap(atan2(dy, dx) - psi) = atan2(dy cos psi - dx sin psi, dx cos psi + dy sin psi),

so the right-hand side is smooth along any orbit whose heading errors stay inside (-pi, pi)
and the Jacobian (the variational equations of the orbit analysis) is its exact derivative.
The state is ordered UAV by UAV: ``(x, y, psi)`` in the plane, ``(x, y, z, psi, theta)`` in 3D.

Examples
--------
>>> loop = derive_cohesion_loop(2, 2)
>>> loop.state[:3]
(x_0, y_0, psi_0)
>>> loop.jacobian.shape
(6, 6)
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from swarmstab.derivations import agent
from swarmstab.derivations.errors import InputError
from swarmstab.derivations.store import persistent
from swarmstab.derivations.symbols import V, k


@dataclass(frozen=True)
class CohesionLoopResult:
    """Right-hand side and Jacobian of n UAVs under cohesion (see the module docstring).

    Attributes
    ----------
    n, dims
        Number of UAVs and dimension (2: planar, the vertical law off; 3).
    state
        The state symbols in order.
    rhs
        Column of the rates, same order.
    jacobian
        ``d rhs / d state``.
    """

    n: int
    dims: int
    state: tuple[sp.Symbol, ...]
    rhs: sp.Matrix
    jacobian: sp.Matrix


def heading_error(dx: sp.Expr, dy: sp.Expr, psi: sp.Expr) -> sp.Expr:
    """``wrap(atan2(dy, dx) - psi)`` as one smooth arc tangent (the module docstring)."""
    return sp.atan2(dy * sp.cos(psi) - dx * sp.sin(psi), dx * sp.cos(psi) + dy * sp.sin(psi))


@persistent
def derive_cohesion_loop(n: int, dims: int) -> CohesionLoopResult:
    """Derive the closed loop of ``n`` UAVs under cohesion in ``dims`` dimensions."""
    if n < 2 or dims not in (2, 3):
        raise InputError(f"the cohesion loop needs n >= 2 and dims 2 or 3, got n={n}, "
                         f"dims={dims}")
    x = sp.symbols(f"x_0:{n}", real=True)
    y = sp.symbols(f"y_0:{n}", real=True)
    z = sp.symbols(f"z_0:{n}", real=True) if dims == 3 else (sp.Integer(0),) * n
    psi = sp.symbols(f"psi_0:{n}", real=True)
    theta = sp.symbols(f"theta_0:{n}", real=True) if dims == 3 else (sp.Integer(0),) * n
    state: list[sp.Symbol] = []
    rates: list[sp.Expr] = []
    for i in range(n):
        others = [j for j in range(n) if j != i]
        cx = sum(x[j] for j in others) / (n - 1)
        cy = sum(y[j] for j in others) / (n - 1)
        cz = sum(z[j] for j in others) / (n - 1)
        dx, dy, dz = cx - x[i], cy - y[i], cz - z[i]
        e_psi = heading_error(dx, dy, psi[i])
        e_theta = sp.atan2(dz, sp.sqrt(dx**2 + dy**2)) - theta[i] if dims == 3 else 0
        eta_H, eta_V = agent.pursuit_accelerations(e_psi, e_theta, k)
        xd, yd, zd, psid, thetad = agent.kinematics(psi[i], theta[i], V, eta_H, eta_V)
        if dims == 3:
            state += [x[i], y[i], z[i], psi[i], theta[i]]
            rates += [xd, yd, zd, psid, thetad]
        else:
            state += [x[i], y[i], psi[i]]
            rates += [xd, yd, psid]
    rhs = sp.Matrix(rates)
    return CohesionLoopResult(n, dims, tuple(state), rhs, rhs.jacobian(sp.Matrix(state)))


__all__ = ["CohesionLoopResult", "derive_cohesion_loop", "heading_error"]
