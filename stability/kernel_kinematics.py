"""The agent kinematics (1)-(5) for the compiled kernel: GENERATED, do not edit.

Written by ``swarmstab.stability.compiled.kinematics_module_source()`` from the derived agent
model (``sympy.lambdify`` of :func:`swarmstab.derivations.agent.kinematics`, math module,
common subexpressions shared); the tests check that this file is what the generator writes
now. Regenerate with ``python -m swarmstab.stability.compiled``.
"""

from numba import njit


@njit(cache=True, inline="always", error_model="numpy")
def agent_rates(cos_psi, sin_psi, cos_theta, sin_theta, V, eta_H, eta_V):
    x0 = V*cos_theta
    x1 = 1/V
    return (cos_psi*x0, sin_psi*x0, V*sin_theta, eta_H*x1/cos_theta, eta_V*x1,)
