"""The planar encounter of two constant-speed UAVs with bounded turn rates, derived.

This is the model of the reachability analysis (:mod:`swarmstab.stability.reachability`): two
UAVs fly (1)-(4) in a plane (``theta = theta_1 = theta_2 = 0``) at constant speeds ``V_1``,
``V_2``; each turns at ``psi_i' = eta_i / V_i`` (4) with its horizontal acceleration bounded
by the load-factor limit, ``|eta_i| <= eta_H_max``. Nothing here is the pursuit law: the turn
rates are free controls.

Coordinates are the paper's relative ones of section 4.1, restricted to the plane: the range
``R`` of the line of sight (LOS) from UAV 1 to UAV 2 and the headings relative to it,
``delta_psi_i = psi_i - psi``. The collision set ``|r| <= R_c`` is then the face ``R <= R_c``
of the state space, which a grid in ``(R, delta_psi_1, delta_psi_2)`` resolves exactly (in
Cartesian body-frame coordinates, the choice of ``Air3d``, the circle cuts the cells).

The rates come from :func:`swarmstab.derivations.relative.derive_los_rates` (the LOS geometry
differentiated along (1)-(3)) at zero pitch, and the relative headings' rates from (4); they
are held against the paper's (32)-(33) on the plane (:func:`printed_planar_residual`).

Nondimensional form: lengths in turn radii ``L = V_1^2 / eta_H_max``, time in
``T = V_1 / eta_H_max``, so that UAV 1 flies at speed 1 and turns at ``u_1 in [-1, 1]``, UAV
2 at the speed ratio ``s = V_2 / V_1`` with ``u_2 in [-1, 1]`` turning at ``u_2 / s``. The
collision radius becomes ``r_c = R_c eta_H_max / V_1^2``; a value function depends only on
``r_c``, the mode and ``s``.

Examples
--------
>>> from swarmstab.derivations.encounter import derive_encounter
>>> enc = derive_encounter()
>>> enc.nondimensional[0]
s*cos(delta_psi_2) - cos(delta_psi_1)
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from swarmstab.derivations import agent
from swarmstab.derivations.paper import RELATIVE
from swarmstab.derivations.relative import derive_los_rates
from swarmstab.derivations.store import persistent
from swarmstab.derivations.symbols import (
    V1,
    V2,
    R,
    dpsi1,
    dpsi2,
    eta_H_max,
    psi,
    psi1,
    psi2,
    theta,
    theta1,
    theta2,
)

#: The controls: the horizontal accelerations of UAV 1 and UAV 2 (m/s^2), and their
#: nondimensional forms ``u_i = eta_i / eta_H_max``.
eta1, eta2 = sp.symbols("eta_1 eta_2", real=True)
u1, u2 = sp.symbols("u_1 u_2", real=True)
#: Speed ratio ``V_2 / V_1`` and the nondimensional range ``R eta_H_max / V_1^2``.
s = sp.Symbol("s", positive=True)
r = sp.Symbol("r", positive=True)
#: Plane of the encounter.
PLANE = {theta: 0, theta1: 0, theta2: 0}
#: State of the encounter, in the order of the value tables' axes.
STATE = (R, dpsi1, dpsi2)
#: Nondimensional state.
STATE_ND = (r, dpsi1, dpsi2)


@dataclass(frozen=True)
class EncounterResult:
    """The planar encounter, dimensional and nondimensional.

    Attributes
    ----------
    rhs
        ``(R', delta_psi_1', delta_psi_2')`` in ``R, delta_psi_i, V_i, eta_i`` (m, rad, s).
    los_rate
        ``psi'``, the LOS azimuth's rate.
    nondimensional
        The same rates in ``r, delta_psi_i, s, u_i`` (lengths in ``V_1^2/eta_H_max``, time in
        ``V_1/eta_H_max``).
    drift, control
        The control-affine split of ``nondimensional``: ``drift + control @ (u_1, u_2)``.
    """

    rhs: sp.Matrix
    los_rate: sp.Expr
    nondimensional: sp.Matrix
    drift: sp.Matrix
    control: sp.Matrix


@persistent
def derive_encounter() -> EncounterResult:
    """Derive the planar encounter from (1)-(4) and make it nondimensional.

    Steps: (i) the LOS rates of :func:`~swarmstab.derivations.relative.derive_los_rates` on
    the plane; (ii) the turn rates ``psi_i' = eta_i / V_i`` of (4) at zero pitch;
    (iii) ``delta_psi_i' = psi_i' - psi'`` with ``psi_i = psi + delta_psi_i`` (the absolute
    azimuth drops out); (iv) ``R = r V_1^2/eta_H_max``, ``V_2 = s V_1``,
    ``eta_i = u_i eta_H_max`` and the rates times ``T = V_1/eta_H_max`` (lengths divided by
    ``L``).
    """
    los = derive_los_rates()
    to_relative = {psi1: psi + dpsi1, psi2: psi + dpsi2}
    R_dot = sp.simplify(los.R_dot.subs(PLANE).subs(to_relative))
    psi_dot = sp.simplify(los.psi_dot.subs(PLANE).subs(to_relative))
    turn1 = agent.kinematics(psi1, 0, V1, eta1, 0)[3]
    turn2 = agent.kinematics(psi2, 0, V2, eta2, 0)[3]
    rhs = sp.Matrix([R_dot, turn1 - psi_dot, turn2 - psi_dot])
    if psi in rhs.free_symbols:
        from swarmstab.derivations.errors import CheckFailedError

        raise CheckFailedError("the planar encounter depends on the absolute LOS azimuth")
    L = V1**2 / eta_H_max
    T = V1 / eta_H_max
    scale = {R: r * L, V2: s * V1, eta1: u1 * eta_H_max, eta2: u2 * eta_H_max}
    nd = sp.simplify(sp.Matrix([rhs[0] * T / L, rhs[1] * T, rhs[2] * T]).subs(scale))
    nd = sp.Matrix([sp.simplify(e) for e in nd])
    control = nd.jacobian([u1, u2])
    drift = sp.simplify(nd - control * sp.Matrix([u1, u2]))
    return EncounterResult(rhs=rhs, los_rate=psi_dot, nondimensional=nd, drift=drift,
                           control=control)


def printed_planar_residual() -> sp.Matrix:
    """The derived ``R'`` and ``psi'`` minus the paper's (32)-(33) on the plane (zero)."""
    enc = derive_encounter()
    to_relative = {psi1: psi + dpsi1, psi2: psi + dpsi2}
    printed = [RELATIVE[label].expr.subs(PLANE).subs(to_relative) for label in ("32", "33")]
    return sp.Matrix([sp.simplify(enc.rhs[0] - printed[0]),
                      sp.simplify(enc.los_rate - printed[1])])


def from_inertial(x1: sp.Expr, y1: sp.Expr, h1: sp.Expr, x2: sp.Expr, y2: sp.Expr,
                  h2: sp.Expr) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """``(R, delta_psi_1, delta_psi_2)`` of two inertial UAVs ``(x_i, y_i, psi_i)``.

    The relative headings are returned unwrapped (``psi_i - atan2``); the numeric side wraps
    them to ``(-pi, pi]``.
    """
    dx, dy = x2 - x1, y2 - y1
    az = sp.atan2(dy, dx)
    return sp.sqrt(dx**2 + dy**2), h1 - az, h2 - az


def to_inertial(R_: sp.Expr, d1: sp.Expr, d2: sp.Expr, los: sp.Expr = 0
                ) -> tuple[sp.Expr, ...]:
    """Inertial states ``(x_1, y_1, psi_1, x_2, y_2, psi_2)`` of an encounter state, with UAV
    1 at the origin and the LOS at azimuth ``los`` (the encounter is invariant to both)."""
    return (sp.Integer(0), sp.Integer(0), los + d1, R_ * sp.cos(los), R_ * sp.sin(los),
            los + d2)


def swapped(state: tuple[sp.Expr, sp.Expr, sp.Expr]) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """The same encounter seen from UAV 2: the LOS reverses (``psi + pi``), so
    ``(R, d1, d2) -> (R, d2 - pi, d1 - pi)``."""
    R_, d1, d2 = state
    return R_, d2 - sp.pi, d1 - sp.pi


__all__ = ["STATE", "STATE_ND", "EncounterResult", "derive_encounter", "eta1", "eta2",
           "from_inertial", "printed_planar_residual", "r", "s", "swapped", "to_inertial",
           "u1", "u2"]
