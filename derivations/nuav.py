"""n UAVs that each pursue the centroid of the others: section 4.2 and 4.3.

Two parts:

* :func:`derive_steady_circle` derives the steady circular motion directly from the agent
  model: the direction to the centroid of the others always points at the centroid of the
  whole swarm, so on a circle about it each heading error is ``pi/2``, the turn rate is
  ``k pi/(2V)`` and the radius ``2 V^2/(k pi)`` for every ``n``.
* :func:`check_paper_reduction` holds the steps of the paper's virtual-leader reduction
  (42)-(60) against exact computations for concrete ``n``.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from swarmstab.derivations import agent
from swarmstab.derivations.errors import CheckFailedError
from swarmstab.derivations.store import persistent
from swarmstab.derivations.symbols import V, eta_H_max, k, n, w_c


@dataclass(frozen=True)
class SteadyCircleResult:
    """Steady circular motion of ``n`` identical UAVs under cohesion alone.

    Attributes
    ----------
    centroid_direction_residual
        ``(C_others - P_i) - n/(n-1) (C - P_i)`` for symbolic ``n``: exactly zero, so the LOS to
        the centroid of the others is the direction to the swarm centroid ``C``.
    heading_error
        Wrapped error between the LOS and the tangent heading on a counter-clockwise circle.
    turn_rate
        ``k pi/(2V)`` from (4) and (6) with that error.
    circle_radius
        ``V / turn_rate = 2 V^2/(k pi)``, independent of ``n``.
    distance_to_centroid_of_others
        ``n/(n-1)`` times the radius.
    weighted_circle_radius
        With cohesion weight ``w_c``: ``k -> w_c k``.
    load_limited_circle_radius
        ``max(2 V^2/(k pi), V^2/eta_H_max)`` under ``|eta_H| <= eta_H_max``.
    altitude_offset
        ``Z_C,i - z_i`` expressed through the swarm mean altitude: ``n/(n-1) (z_mean - z_i)``.
    polygon_residuals
        For concrete ``n``, regular-polygon checks (exact): LOS perpendicular to the velocity,
        on its left, and at distance ``n r/(n-1)``.
    """

    centroid_direction_residual: sp.Matrix
    heading_error: sp.Expr
    turn_rate: sp.Expr
    circle_radius: sp.Expr
    distance_to_centroid_of_others: sp.Expr
    weighted_circle_radius: sp.Expr
    load_limited_circle_radius: sp.Expr
    altitude_offset: sp.Expr
    polygon_residuals: dict[int, tuple[sp.Expr, sp.Expr, sp.Expr]]


def _polygon(count: int, r: sp.Expr) -> tuple[list[sp.Matrix], list[sp.Expr]]:
    """Regular ``count``-gon of radius ``r`` about the origin with counter-clockwise headings."""
    phases = [2 * sp.pi * j / count for j in range(count)]
    points = [sp.Matrix([r * sp.cos(p), r * sp.sin(p), 0]) for p in phases]
    headings = [p + sp.pi / 2 for p in phases]
    return points, headings


def centroid_of_others(points: list[sp.Matrix], i: int) -> sp.Matrix:
    """Centroid of every point but ``points[i]`` (the cohesion target (12)-(13) at full view)."""
    others = [p for j, p in enumerate(points) if j != i]
    return sum(others, sp.zeros(3, 1)) / len(others)


@persistent
def derive_steady_circle(polygon_sizes: tuple[int, ...] = (2, 3, 4, 5, 6)) -> SteadyCircleResult:
    """Derive the n-UAV steady circle under cohesion alone (section 4.3)."""
    S = sp.Matrix(sp.symbols("S_x S_y S_z", real=True))  # sum of all positions
    P = sp.Matrix(sp.symbols("p_x p_y p_z", real=True))  # UAV i
    C = S / n
    C_others = (S - P) / (n - 1)
    residual = sp.simplify((C_others - P) - n / (n - 1) * (C - P))

    phi, r = sp.Symbol("phi", real=True), sp.Symbol("r", positive=True)
    position = sp.Matrix([r * sp.cos(phi), r * sp.sin(phi), 0])  # on a circle about C = 0
    heading = phi + sp.pi / 2  # counter-clockwise tangent
    los_heading = phi + sp.pi  # the LOS to C points back along the radius ...
    los_residual = sp.simplify(-position / r - agent.velocity(los_heading, 0, 1))
    if los_residual != sp.zeros(3, 1):  # ... as this identity confirms
        raise CheckFailedError(f"LOS to the centroid is not at phi + pi: {los_residual}")
    error = sp.simplify(los_heading - heading)  # pi/2, inside (-pi, pi]: no wrap needed
    turn_rate = agent.pursuit_rhs(heading, 0, V, k, error, 0)[3]
    radius = sp.solve(sp.Eq(V / r, turn_rate), r)[0]
    others_distance = sp.simplify(n / (n - 1) * radius)

    z_i = sp.Symbol("z_i", real=True)
    z_sum = sp.Symbol("Z_sum", real=True)  # sum of all altitudes
    altitude_offset = sp.simplify((z_sum - z_i) / (n - 1) - z_i)
    z_mean = sp.Symbol("z_mean", real=True)
    altitude_offset = sp.simplify(altitude_offset.subs(z_sum, n * z_mean))

    polygon = {}
    rr = sp.Symbol("r", positive=True)
    for count in polygon_sizes:
        points, headings = _polygon(count, rr)
        los = centroid_of_others(points, 0) - points[0]
        vel = agent.velocity(headings[0], 0, 1)
        dot = sp.simplify(los.dot(vel))
        cross = sp.simplify(vel[0] * los[1] - vel[1] * los[0] - los.norm())  # left and |LOS|
        dist = sp.simplify(los.norm() - sp.Rational(count, count - 1) * rr)
        polygon[count] = (dot, cross, dist)

    return SteadyCircleResult(
        centroid_direction_residual=residual,
        heading_error=error,
        turn_rate=turn_rate,
        circle_radius=radius,
        distance_to_centroid_of_others=others_distance,
        weighted_circle_radius=radius.subs(k, w_c * k),
        load_limited_circle_radius=sp.Max(radius, V**2 / eta_H_max),
        altitude_offset=altitude_offset,
        polygon_residuals=polygon,
    )


@dataclass(frozen=True)
class ReductionCheckResult:
    """The paper's virtual-leader reduction (42)-(60) against exact values, for one ``n``.

    Attributes
    ----------
    n
        Number of UAVs.
    leader_speed
        Speed of the centroid of the others at the regular-polygon steady state (the
        reduction assumes ``V``).
    mean_distance, centroid_distance
        The paper's (44) (mean of the distances) and the true distance to the centroid of the
        others, both at the steady state with radius ``r``.
    sum_51_own_identity, sum_51_printed
        ``sum_{j != 1} psi_CC,j`` evaluated with the paper's own identity
        ``psi_ij = pi - psi_ji`` and the printed right side of (51).
    sum_51_true_identity
        The same sum with the true relation ``psi_ji = psi_ij + pi``: it depends on the LOS
        angles among the other UAVs, so no formula in ``psi_1j`` alone exists for ``n > 2``.
    sum_57_exact, sum_57_printed
        ``sum_{j != 1} theta_CC,j`` with ``theta_ji = -theta_ij`` and the printed (57).
    """

    n: int
    leader_speed: sp.Expr
    mean_distance: sp.Expr
    centroid_distance: sp.Expr
    sum_51_own_identity: sp.Expr
    sum_51_printed: sp.Expr
    sum_51_true_identity: sp.Expr
    sum_57_exact: sp.Expr
    sum_57_printed: sp.Expr


def _los_sums(count: int, relation: str, angle: str) -> tuple[sp.Expr, list[sp.Symbol]]:
    """``sum_{j != 1} (1/(n-1)) sum_{m != j} a_jm`` for LOS angles ``a`` under ``relation``."""
    base = {}
    for i in range(1, count + 1):
        for j in range(i + 1, count + 1):
            base[(i, j)] = sp.Symbol(f"{angle}_{i}{j}", real=True)

    def a(i: int, j: int) -> sp.Expr:
        if i < j:
            return base[(i, j)]
        if relation == "paper":  # psi_ij = pi - psi_ji (printed before (51))
            return sp.pi - base[(j, i)]
        if relation == "true":  # psi_ji = psi_ij + pi (mod 2 pi)
            return base[(j, i)] + sp.pi
        if relation == "elevation":  # theta_ji = -theta_ij
            return -base[(j, i)]
        raise ValueError(relation)

    total = sum(
        sp.Rational(1, count - 1) * sum(a(j, m) for m in range(1, count + 1) if m != j)
        for j in range(2, count + 1)
    )
    first_row = [base[(1, j)] for j in range(2, count + 1)]
    return sp.expand(total), first_row


def check_paper_reduction(count: int) -> ReductionCheckResult:
    """Evaluate each step of the paper's n-UAV reduction for ``count`` UAVs."""
    if count < 2:
        raise ValueError(f"n must be at least 2, got {count}")
    r = sp.Symbol("r", positive=True)
    points, headings = _polygon(count, r)
    velocities = [agent.velocity(h, 0, V) for h in headings]
    leader_velocity = sum(velocities[1:], sp.zeros(3, 1)) / (count - 1)
    leader_speed = sp.simplify(leader_velocity.norm())
    dists = [sp.simplify((p - points[0]).norm()) for p in points[1:]]
    mean_distance = sp.nsimplify(sp.simplify(sum(dists) / (count - 1)))
    centroid_distance = sp.simplify((centroid_of_others(points, 0) - points[0]).norm())

    own, row = _los_sums(count, "paper", "psi")
    true, _ = _los_sums(count, "true", "psi")
    printed_51 = sp.pi * (count - 1) + sum(row)
    exact_57, row_t = _los_sums(count, "elevation", "theta")
    printed_57 = -sum(row_t)
    return ReductionCheckResult(
        n=count,
        leader_speed=leader_speed,
        mean_distance=mean_distance,
        centroid_distance=centroid_distance,
        sum_51_own_identity=own,
        sum_51_printed=sp.expand(printed_51),
        sum_51_true_identity=true,
        sum_57_exact=exact_57,
        sum_57_printed=printed_57,
    )
