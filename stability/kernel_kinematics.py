"""The agent kinematics (1)-(5) for the compiled kernel: GENERATED, do not edit.

Written by ``swarmstab.stability.compiled.kinematics_module_source()`` from the derived agent
model (``sympy.lambdify`` of :func:`swarmstab.derivations.agent.kinematics`, math module,
common subexpressions shared); the tests check that this file is what the generator writes
now. Regenerate with ``python -m swarmstab.stability.compiled``.
"""

from math import cos, sin

from numba import njit


@njit(cache=True, inline="always")
def agent_rates(psi, theta, V, eta_H, eta_V):
    x0 = cos(theta)
    x1 = V*x0
    x2 = 1/V
    return (x1*cos(psi), x1*sin(psi), V*sin(theta), eta_H*x2/x0, eta_V*x2,)
