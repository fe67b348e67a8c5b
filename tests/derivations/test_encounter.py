"""The derived planar encounter against the printed (32)-(33), independent geometry and its
symmetries."""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from swarmstab.derivations.encounter import (
    derive_encounter,
    eta1,
    eta2,
    from_inertial,
    printed_planar_residual,
    r,
    s,
    swapped,
    u1,
    u2,
)
from swarmstab.derivations.symbols import V1, V2, R, dpsi1, dpsi2, eta_H_max


def test_planar_rates_are_the_printed_32_33_on_the_plane():
    assert printed_planar_residual() == sp.zeros(2, 1)


def test_rates_match_finite_differences_of_inertial_motion(rng):
    """Two UAVs flying (1)-(4) for a short time by exact circular arcs: the change of
    ``from_inertial`` over the step against the derived rates (an independent geometry)."""
    enc = derive_encounter()
    rhs = sp.lambdify((R, dpsi1, dpsi2, V1, V2, eta1, eta2), list(enc.rhs))
    coords = sp.lambdify(sp.symbols("x1 y1 h1 x2 y2 h2"),
                         from_inertial(*sp.symbols("x1 y1 h1 x2 y2 h2")))

    def arc(x, y, h, v, w, t):  # exact solution of (1), (2), (4) at constant turn rate w
        return (x + v / w * (math.sin(h + w * t) - math.sin(h)),
                y - v / w * (math.cos(h + w * t) - math.cos(h)), h + w * t)

    for _ in range(20):
        x1, y1, h1 = rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-math.pi, math.pi)
        x2, y2, h2 = rng.uniform(100, 300), rng.uniform(-200, 200), rng.uniform(-math.pi, math.pi)
        v1, v2 = rng.uniform(10, 30), rng.uniform(10, 30)
        e1, e2 = rng.uniform(-5, 5), rng.uniform(-5, 5)
        dt = 1e-5
        a = np.array(coords(*arc(x1, y1, h1, v1, e1 / v1, -dt), *arc(x2, y2, h2, v2, e2 / v2, -dt)))
        b = np.array(coords(*arc(x1, y1, h1, v1, e1 / v1, dt), *arc(x2, y2, h2, v2, e2 / v2, dt)))
        fd = (b - a) / (2 * dt)
        state = coords(x1, y1, h1, x2, y2, h2)
        derived = np.array(rhs(*state, v1, v2, e1, e2), dtype=float)
        assert np.allclose(fd, derived, rtol=1e-6, atol=1e-6)


def test_nondimensional_form_is_the_rescaled_dimensional_one():
    enc = derive_encounter()
    L, T = V1**2 / eta_H_max, V1 / eta_H_max
    scale = {R: r * L, V2: s * V1, eta1: u1 * eta_H_max, eta2: u2 * eta_H_max}
    rescaled = sp.Matrix([enc.rhs[0] * T / L, enc.rhs[1] * T, enc.rhs[2] * T]).subs(scale)
    assert sp.simplify(rescaled - enc.nondimensional) == sp.zeros(3, 1)
    assert enc.nondimensional.free_symbols <= {r, s, u1, u2, dpsi1, dpsi2}
    assert sp.simplify(enc.drift + enc.control * sp.Matrix([u1, u2]) - enc.nondimensional) \
        == sp.zeros(3, 1)


def test_swapping_the_uavs_maps_the_rates_onto_each_other():
    """Seen from UAV 2 the state is ``(R, d2 - pi, d1 - pi)``; its rates must be the derived
    rates with the UAVs' speeds and controls exchanged."""
    enc = derive_encounter()
    st = swapped((R, dpsi1, dpsi2))
    exchange = {V1: V2, V2: V1, eta1: eta2, eta2: eta1}
    seen = enc.rhs.subs({dpsi1: st[1], dpsi2: st[2]}, simultaneous=True)
    seen = seen.subs(exchange, simultaneous=True)
    own = sp.Matrix([enc.rhs[0], enc.rhs[2], enc.rhs[1]])  # R' and the swapped headings' rates
    assert sp.simplify(seen - own) == sp.zeros(3, 1)
