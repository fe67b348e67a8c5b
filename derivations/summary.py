"""The derived objects in display order, for ``swarmstab derive`` and the report."""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from swarmstab.derivations.equilibrium import (
    derive_circular_equilibrium,
    derive_load_limited_equilibrium,
    derive_weighted_gain,
)
from swarmstab.derivations.linearize import derive_linearization, derive_load_limited_linearization
from swarmstab.derivations.nuav import derive_steady_circle
from swarmstab.derivations.relative import derive_relative_model, planar_restriction
from swarmstab.derivations.symbols import STATE


@dataclass(frozen=True)
class DerivedObject:
    """One named derived expression with the section it belongs to."""

    section: str
    name: str
    expr: sp.Basic


def derived_objects() -> list[DerivedObject]:
    """Every derived object of issue scope, in the order a reader needs them."""
    model = derive_relative_model()
    out: list[DerivedObject] = []
    add = lambda sec, name, e: out.append(DerivedObject(sec, name, e))  # noqa: E731
    for name in ("R_dot", "psi_dot", "theta_dot", "psi1_dot", "theta1_dot", "psi2_dot",
                 "theta2_dot"):
        add("relative equations (32)-(38)", name, model.rates[name])
    add("relative equations (32)-(38)", "state", sp.Matrix(STATE))
    add("relative equations (32)-(38)", "rhs", model.rhs)
    for direction in ("counter-clockwise", "clockwise"):
        eq = derive_circular_equilibrium(direction)
        sec = f"equilibrium ({direction})"
        add(sec, "point", sp.Matrix([eq.point[s] for s in STATE]))
        add(sec, "gain condition k_2", eq.gain_condition and next(iter(eq.gain_condition.values())))
        add(sec, "separation R_0", eq.separation)
        add(sec, "turn rate", eq.turn_rate)
        add(sec, "circle radii", sp.Matrix(eq.circle_radii))
        add(sec, "residual", eq.residual)
    eq = derive_circular_equilibrium().equal()
    add("equilibrium (identical UAVs)", "separation R_0", eq.separation)
    add("equilibrium (identical UAVs)", "circle radius", eq.circle_radii[0])
    add("equilibrium (identical UAVs)", "turn rate", eq.turn_rate)
    wg = derive_weighted_gain()
    add("rule weight", "effective gain", wg.effective_gain)
    add("rule weight", "separation R_0", wg.separation)
    add("rule weight", "circle radius", wg.circle_radius)
    ll = derive_load_limited_equilibrium()
    add("load-factor limit", "threshold on eta_H_max", ll.threshold)
    add("load-factor limit", "family (below threshold)", sp.Matrix([ll.family[s] for s in STATE]))
    add("load-factor limit", "phase range", sp.Tuple(*ll.phase_range))
    add("load-factor limit", "circle radius", ll.circle_radius)
    add("load-factor limit", "separation at Delta_phi = pi", ll.separation_at_opposition)
    lin = derive_linearization()
    add("linearisation", "Jacobian (39)", lin.jacobian)
    add("linearisation", "Jacobian, unequal UAVs (k_2 = k_1 V_2/V_1)", lin.jacobian_general)
    add("linearisation", "characteristic polynomial (40), factored", lin.char_poly_factored)
    add("linearisation", "eigenvalues", sp.Matrix(lin.eigenvalues))
    for m in lin.modes:
        add("modes", f"{m.plane}: {sp.sstr(m.factor)}",
            sp.Tuple(sp.Tuple(*m.eigenvalues), m.damping, m.natural_frequency))
    add("stability", "Routh first column / a_0 (b = k/V)", sp.Matrix(lin.stability_conditions))
    add("stability", "Hurwitz determinants (b = k/V)", sp.Matrix(lin.hurwitz))
    planar = planar_restriction(model.rhs)
    add("planar restriction", "rhs", planar.rhs)
    add("planar restriction", "out-of-plane rates on the plane", planar.invariance_residual)
    add("planar restriction", "Jacobian", lin.planar_jacobian)
    add("planar restriction", "characteristic polynomial", lin.planar_char_poly)
    sat = derive_load_limited_linearization()
    add("load-factor limit", "horizontal char. polynomial on the family", sat.horizontal_char_poly)
    add("load-factor limit", "vertical char. polynomial on the family", sat.vertical_char_poly)
    sc = derive_steady_circle()
    add("n UAVs", "heading error on the circle", sc.heading_error)
    add("n UAVs", "turn rate", sc.turn_rate)
    add("n UAVs", "circle radius", sc.circle_radius)
    add("n UAVs", "distance to the centroid of the others", sc.distance_to_centroid_of_others)
    add("n UAVs", "circle radius with w_c", sc.weighted_circle_radius)
    add("n UAVs", "circle radius with eta_H_max", sc.load_limited_circle_radius)
    add("n UAVs", "Z_C,i - z_i", sc.altitude_offset)
    return out
