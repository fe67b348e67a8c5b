"""Certified separation, as the public API names it (``ss.safety``): the unsafe set of two UAVs
with bounded turn rates by Hamilton-Jacobi reachability, and its figure.

Examples
--------
>>> import swarmstab as ss
>>> params = ss.safety.EncounterParams(V=20.0, eta_H_max=4.905, R_c=10.0)
>>> round(ss.safety.exact_head_on(params.r_c, params.s, "cooperative") * params.turn_radius, 1)
58.0
"""

from __future__ import annotations

from swarmstab.stability.plotting import unsafe_set_plot
from swarmstab.stability.reachability import (
    MODES,
    EncounterParams,
    UnsafeSetResult,
    exact_head_on,
    unsafe_set,
    unsafe_slices,
)

__all__ = ["MODES", "EncounterParams", "UnsafeSetResult", "exact_head_on", "unsafe_set",
           "unsafe_set_plot", "unsafe_slices"]
