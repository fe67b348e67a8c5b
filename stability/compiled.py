"""The one bridge from SymPy to numbers: cached ``lambdify(..., cse=True)`` of derived objects.

Every numeric evaluation of a derived equation goes through this module; nothing here
re-types an equation.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import lru_cache
from typing import Any

import numpy as np
import sympy as sp

from swarmstab.derivations import agent
from swarmstab.derivations.equilibrium import (
    derive_circular_equilibrium,
    derive_load_limited_equilibrium,
)
from swarmstab.derivations.errors import CheckFailedError
from swarmstab.derivations.linearize import derive_linearization, derive_load_limited_linearization
from swarmstab.derivations.relative import close_loop, derive_relative_model, equal_uavs
from swarmstab.derivations.symbols import PARAMS, STATE, V, dphi, eta_H_max, k

ArrayFn = Callable[..., np.ndarray]


def _vector_fn(args: tuple, expr: sp.Matrix) -> ArrayFn:
    fn = sp.lambdify(args, expr, modules="numpy", cse=True)

    def call(*values: object) -> np.ndarray:
        return np.asarray(fn(*values), dtype=float).reshape(expr.shape).squeeze()

    return call


@lru_cache(maxsize=1)
def agent_kinematics() -> Callable[..., list[np.ndarray]]:
    """``(psi, theta, V, eta_H, eta_V) -> [x', y', z', psi', theta']``: the agent model (1)-(5),
    vectorised over arrays (the simulator's kinematics)."""
    psi, theta, V_, eta_H, eta_V = sp.symbols("psi theta V eta_H eta_V", real=True)
    expr = list(agent.kinematics(psi, theta, V_, eta_H, eta_V))
    return sp.lambdify((psi, theta, V_, eta_H, eta_V), expr, modules="numpy", cse=True)


KERNEL_KINEMATICS_HEADER = '''\
"""The agent kinematics (1)-(5) for the compiled kernel: GENERATED, do not edit.

Written by ``swarmstab.stability.compiled.kinematics_module_source()`` from the derived agent
model (``sympy.lambdify`` of :func:`swarmstab.derivations.agent.kinematics`, math module,
common subexpressions shared); the tests check that this file is what the generator writes
now. Regenerate with ``python -m swarmstab.stability.compiled``.
"""

from numba import njit


@njit(cache=True, inline="always", error_model="numpy")
'''


def kinematics_module_source() -> str:
    """Source of :mod:`swarmstab.stability.kernel_kinematics`: the lambdified agent model
    (1)-(5) as a numba function ``agent_rates(cos_psi, sin_psi, cos_theta, sin_theta, V, eta_H,
    eta_V) -> 5-tuple``: the model with ``cos(psi)``, ``sin(psi)``, ``cos(theta)`` and
    ``sin(theta)`` replaced by inputs, which the kernel computes once per stage and shares
    with the alignment rule."""
    import inspect

    psi, theta, V_, eta_H, eta_V = sp.symbols("psi theta V eta_H eta_V", real=True)
    trig = sp.symbols("cos_psi sin_psi cos_theta sin_theta", real=True)
    expr = tuple(e.subs({sp.cos(psi): trig[0], sp.sin(psi): trig[1], sp.cos(theta): trig[2],
                         sp.sin(theta): trig[3]})
                 for e in agent.kinematics(psi, theta, V_, eta_H, eta_V))
    if any(e.has(psi) or e.has(theta) for e in expr):
        raise CheckFailedError("agent kinematics depend on the angles other than through their "
                               "sines and cosines")
    fn = sp.lambdify((*trig, V_, eta_H, eta_V), expr, modules="math", cse=True)
    body = inspect.getsource(fn).replace("def _lambdifygenerated(", "def agent_rates(")
    return KERNEL_KINEMATICS_HEADER + body


@lru_cache(maxsize=1)
def relative_rhs() -> ArrayFn:
    """``f(state, params) -> rates`` of the derived two-UAV relative model (6 states)."""
    return _vector_fn((STATE, PARAMS), derive_relative_model().rhs)


@lru_cache(maxsize=1)
def relative_jacobian() -> ArrayFn:
    """``J(state, params)``: the symbolic Jacobian of the relative model, lambdified."""
    rhs = derive_relative_model().rhs
    return _vector_fn((STATE, PARAMS), rhs.jacobian(sp.Matrix(STATE)))


@lru_cache(maxsize=1)
def saturated_rhs() -> ArrayFn:
    """``f(state, V, k, eta_H_max)``: identical UAVs with both horizontal laws saturated."""
    return _vector_fn((STATE, V, k, eta_H_max), equal_uavs(close_loop(eta_H_max, eta_H_max).rhs))


@lru_cache(maxsize=1)
def saturated_jacobian() -> ArrayFn:
    """Jacobian of :func:`saturated_rhs`, lambdified."""
    rhs = equal_uavs(close_loop(eta_H_max, eta_H_max).rhs)
    return _vector_fn((STATE, V, k, eta_H_max), rhs.jacobian(sp.Matrix(STATE)))


@lru_cache(maxsize=2)
def equilibrium_point(direction: str = "counter-clockwise") -> ArrayFn:
    """``x0(V, k)``: the circular equilibrium of identical UAVs."""
    eq = derive_circular_equilibrium(direction).equal()
    return _vector_fn((V, k), sp.Matrix([eq.point[s] for s in STATE]))


@lru_cache(maxsize=1)
def load_limited_point() -> ArrayFn:
    """``x0(V, k, eta_H_max, Delta_phi)`` on the saturated family."""
    fam = derive_load_limited_equilibrium().family
    return _vector_fn((V, k, eta_H_max, dphi), sp.Matrix([fam[s] for s in STATE]))


@lru_cache(maxsize=1)
def closed_form_eigenvalues() -> Callable[[float, float], np.ndarray]:
    """``lambda(V, k)``: the six closed-form eigenvalues (complex)."""
    fn = sp.lambdify((V, k), list(derive_linearization().eigenvalues), modules="numpy", cse=True)
    return lambda v, g: np.asarray(fn(v, g), dtype=complex)


@lru_cache(maxsize=1)
def load_limited_eigenvalues() -> Callable[..., np.ndarray]:
    """``lambda(V, k, eta_H_max, Delta_phi)`` on the saturated family (complex)."""
    eig = list(derive_load_limited_linearization().eigenvalues)
    fn = sp.lambdify((V, k, eta_H_max, dphi), eig, modules="numpy", cse=True)
    return lambda *a: np.asarray(fn(*(complex(x) for x in a)), dtype=complex)


@lru_cache(maxsize=16)
def cohesion_loop(n: int, dims: int) -> tuple[ArrayFn, ArrayFn]:
    """``(f, J)``: the derived closed loop of ``n`` UAVs under cohesion
    (:func:`swarmstab.derivations.swarm_loop.derive_cohesion_loop`), ``f(x, V, k)`` and its
    Jacobian ``J(x, V, k)``, lambdified."""
    from swarmstab.derivations.swarm_loop import derive_cohesion_loop

    loop = derive_cohesion_loop(n, dims)
    args = (loop.state, V, k)
    return _vector_fn(args, loop.rhs), _vector_fn(args, loop.jacobian)


ENCOUNTER_HEADER = '''\
"""The planar encounter's drift for the safety filter: GENERATED, do not edit.

Written by ``swarmstab.stability.compiled.encounter_module_source()`` from the derived encounter
(:func:`swarmstab.derivations.encounter.derive_encounter`, its nondimensional drift: the range
rate and the LOS azimuth's rate, with the sines and cosines of the relative headings as inputs;
``sympy.lambdify``, math module). The NumPy filter evaluates the same expressions through
:func:`encounter_drift`; the tests check that this file is what the generator writes now.
Regenerate with ``python -m swarmstab.stability.compiled``.
"""

from numba import njit


@njit(cache=True, inline="always", error_model="numpy")
'''


def _encounter_drift_exprs() -> tuple[tuple[sp.Symbol, ...], tuple[sp.Expr, sp.Expr]]:
    """``(r, sin d1, cos d1, sin d2, cos d2, s) -> (r', psi')``: the derived drift of the
    nondimensional encounter, the LOS rate being ``-(delta_psi_1')`` at zero turn."""
    from swarmstab.derivations.encounter import derive_encounter, r, s
    from swarmstab.derivations.symbols import dpsi1, dpsi2

    enc = derive_encounter()
    trig = sp.symbols("sin_d1 cos_d1 sin_d2 cos_d2", real=True)
    swap = {sp.sin(dpsi1): trig[0], sp.cos(dpsi1): trig[1], sp.sin(dpsi2): trig[2],
            sp.cos(dpsi2): trig[3]}
    range_rate = enc.drift[0].subs(swap)
    los_rate = (-enc.drift[1]).subs(swap)
    if any(e.has(dpsi1) or e.has(dpsi2) for e in (range_rate, los_rate)):
        raise CheckFailedError("the encounter's drift depends on the relative headings other "
                               "than through their sines and cosines")
    if sp.simplify(enc.drift[1] - enc.drift[2]) != 0:
        raise CheckFailedError("the two relative headings do not share the LOS rate")
    return (r, *trig, s), (range_rate, los_rate)


@lru_cache(maxsize=1)
def encounter_drift() -> Callable[..., tuple[np.ndarray, np.ndarray]]:
    """``(r, sin d1, cos d1, sin d2, cos d2, s) -> (r', psi')`` of the derived nondimensional
    encounter (:mod:`swarmstab.derivations.encounter`), vectorised over arrays."""
    args, exprs = _encounter_drift_exprs()
    return sp.lambdify(args, exprs, modules="numpy", cse=True)


def encounter_jax() -> tuple[Callable[..., Any], Callable[..., Any]]:
    """``(drift(state, s), control(state, s))`` of the derived nondimensional encounter for
    JAX (the reachability solver): the 3-vector drift and the 3 x 2 control matrix."""
    from swarmstab.derivations.encounter import STATE_ND, derive_encounter, s

    enc = derive_encounter()
    drift = sp.lambdify((STATE_ND, s), list(enc.drift), modules="jax", cse=True)
    control = sp.lambdify((STATE_ND, s), enc.control.tolist(), modules="jax")
    return drift, control


def encounter_module_source() -> str:
    """Source of :mod:`swarmstab.stability.kernel_encounter`: :func:`encounter_drift` as a
    numba function ``encounter_drift(r, sin_d1, cos_d1, sin_d2, cos_d2, s) -> (r', psi')``."""
    import inspect

    args, exprs = _encounter_drift_exprs()
    fn = sp.lambdify(args, exprs, modules="math", cse=True)
    body = inspect.getsource(fn).replace("def _lambdifygenerated(", "def encounter_drift(")
    return ENCOUNTER_HEADER + body


if __name__ == "__main__":  # regenerate the kernel's kinematics module
    from pathlib import Path

    for name, source in (("kernel_kinematics.py", kinematics_module_source),
                         ("kernel_encounter.py", encounter_module_source)):
        target = Path(__file__).with_name(name)
        target.write_text(source())
        print(f"wrote {target}")
