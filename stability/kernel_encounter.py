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
def encounter_drift(r, sin_d1, cos_d1, sin_d2, cos_d2, s):
    return (-cos_d1 + cos_d2*s, -(-s*sin_d2 + sin_d1)/r,)
