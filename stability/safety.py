"""The safety filter over the rules' turn command: a pairwise control barrier on the HJ value.

Each UAV first takes the horizontal acceleration ``eta_r`` of its rules (10)-(11). It then
checks every UAV it senses within ``rho``, of its own group and of the aliens, in the planar
encounter of :mod:`swarmstab.derivations.encounter`: the pair's state ``(r, delta_psi_1,
delta_psi_2)`` (this UAV is UAV 1; the perceived offset, as the rules see it) and the value
``h`` of the scenario's ``safety_mode`` (:mod:`swarmstab.stability.reachability`, read from
the store: no JAX at run time), trilinear in the table and its central-difference gradient.

The value is that of a collision circle inflated by the margin and the perception error,
``R_f = R_c + safety_margin + safety_noise_factor * sigma`` (the perceived positions of the
others are off by the noise, of standard deviation ``sigma`` per axis), and ``h~ = h - e`` with
``e`` the grid's error bound: the filter keeps each pair out of the tube of ``R_f`` with the
grid's error to spare. Every pair within the table's range ``r < r_hi`` gives the affine
constraint on this UAV's turn ``u = eta_H / eta_H_max``

    a + b u >= -gamma h~,    b = dh/d delta_psi_1,
    a = dh/dr r' - (dh/d delta_psi_1 + dh/d delta_psi_2) psi'      (the drift's part)

(the Hamiltonian is affine in the controls; ``r'`` and ``psi'`` are the derived drift,
:func:`swarmstab.stability.compiled.encounter_drift`), with the other UAV's part by mode (a
constraint binds only where ``gamma h~`` is below the largest ``|dh/dt|``, about ``1 + s``:
pairs far outside the tube are never constrained): ``non-cooperative`` takes it as holding
its course (no term), ``adversarial`` at its worst (``-|dh/d delta_psi_2| / s``),
``cooperative`` as doing its own half: each UAV of the pair enforces half of the drift and of
``gamma h~``, so that the two constraints add up to the pair's.

The command is the one closest to ``u_r = eta_r / eta_H_max`` in the intersection of the
constraints' intervals and ``[-1, 1]`` (the load-factor limit); where they conflict, it is the
``u`` that maximises the smallest slack ``min_k (a_k + gamma h~_k + b_k u)`` (a concave,
piecewise-linear function: bisection on the slope of its smallest line, :data:`BISECTIONS`
halvings).

3D: the filter acts on the horizontal turn, with the horizontal offsets and headings. A pair
whose vertical separation exceeds ``R_c + 2 V sin(theta_max) T_tube`` is left out: their
pitch limits cannot close it within the tube's time ``T_tube``, after which the tube holds
no more states. The horizontal model at full speed is an approximation in 3D (a climbing
UAV's horizontal speed is ``V cos theta``).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from swarmstab.stability.angles import wrap
from swarmstab.stability.compiled import encounter_drift
from swarmstab.stability.reachability import EncounterParams, unsafe_set
from swarmstab.stability.scenario import Scenario

#: Halvings of the max-min bisection where the constraints conflict (2^-50 of the range).
BISECTIONS = 50
#: Codes of the modes in the kernel.
MODE_CODES = {"cooperative": 0, "non-cooperative": 1, "adversarial": 2}
#: Names of the filter's scalar parameters, in the order of :attr:`FilterTable.params`.
FILTER_PARAMS = ("turn_radius", "r_lo", "r_hi", "error", "radius", "gamma", "mode", "s",
                 "dz_limit", "eta_H_max")


@dataclass(frozen=True)
class FilterTable:
    """What the filter reads: the packed value table and its scalars.

    Attributes
    ----------
    table
        ``(n_r, n_a, n_a, 4)`` float32: the value ``h`` and its gradient (``dh/dr``,
        ``dh/da1``, ``dh/da2``) at each node, nondimensional
        (:meth:`~swarmstab.stability.reachability.ValueTable.packed`).
    params
        The scalars :data:`FILTER_PARAMS` (lengths in turn radii, but ``turn_radius``,
        ``radius`` and ``dz_limit`` in m).
    """

    table: np.ndarray
    params: np.ndarray

    def param(self, name: str) -> float:
        return float(self.params[FILTER_PARAMS.index(name)])


def filter_radius(sc: Scenario) -> float:
    """The collision radius of the filter's table: ``R_c + safety_margin +
    safety_noise_factor * sigma`` (m)."""
    return sc.collision_radius + sc.safety_margin + sc.safety_noise_factor * sc.sigma


@functools.lru_cache(maxsize=16)
def encounter_filter_table(V: float, eta_H_max: float, R_f: float, mode: str, grid: int,
                           gamma: float, theta_max_deg: float, dims: int) -> FilterTable:
    """The filter's table of an encounter of collision radius ``R_f`` (:func:`filter_table`
    of a scenario's values)."""
    params = EncounterParams(V=V, eta_H_max=eta_H_max, R_c=R_f)
    result = unsafe_set(params, mode, grid)
    tab = result.table
    L = params.turn_radius
    tube_seconds = tab.horizon * params.time_unit
    dz_limit = (R_f + 2.0 * V * math.sin(math.radians(theta_max_deg)) * tube_seconds
                if dims == 3 else math.inf)
    values = {"turn_radius": L, "r_lo": tab.r_lo, "r_hi": tab.r_hi,
              "error": result.error_bound, "radius": R_f, "gamma": gamma,
              "mode": float(MODE_CODES[mode]), "s": params.s, "dz_limit": dz_limit,
              "eta_H_max": eta_H_max}
    return FilterTable(tab.packed(), np.array([values[n] for n in FILTER_PARAMS]))


def filter_table(sc: Scenario) -> FilterTable:
    """The filter's table for ``sc`` (the store's, or solved once and stored: needs JAX then)."""
    return encounter_filter_table(sc.V, sc.eta_H_max, filter_radius(sc), sc.safety_mode,
                                  sc.safety_grid, sc.safety_gamma, sc.theta_max_deg, sc.dims)


def interpolate(table: np.ndarray, r_lo: float, r_hi: float, r: np.ndarray, a1: np.ndarray,
                a2: np.ndarray) -> np.ndarray:
    """Trilinear values of the packed ``table`` (``(n_r, n_a, n_a, 4)``) at ``(r, a1, a2)``:
    shape ``(4, K)`` (the value and its three partial derivatives).

    ``r`` is held in ``[r_lo, r_hi]``; the angles are periodic. The corners are summed in the
    order of the compiled kernel's lookup (:mod:`swarmstab.stability.kernel_safety`).
    """
    n_r, n_a = table.shape[0], table.shape[1]
    dr = (r_hi - r_lo) / (n_r - 1)
    da = 2.0 * math.pi / n_a
    pr = (np.clip(r, r_lo, r_hi) - r_lo) / dr
    i0 = np.minimum(np.floor(pr).astype(np.int64), n_r - 2)
    wr = pr - i0
    p1 = (a1 + math.pi) / da
    p2 = (a2 + math.pi) / da
    f1, f2 = np.floor(p1), np.floor(p2)
    w1, w2 = p1 - f1, p2 - f2
    j0 = f1.astype(np.int64) % n_a
    l0 = f2.astype(np.int64) % n_a
    j1, l1 = (j0 + 1) % n_a, (l0 + 1) % n_a
    out = np.zeros((np.size(r), 4))
    for di, wi in ((0, 1.0 - wr), (1, wr)):
        for jj, wj in ((j0, 1.0 - w1), (j1, w1)):
            for ll, wl in ((l0, 1.0 - w2), (l1, w2)):
                out += (wi * wj * wl)[:, None] * table[i0 + di, jj, ll, :]
    return out.T


def pair_constraints(ft: FilterTable, dx: np.ndarray, dy: np.ndarray, dz: np.ndarray,
                     psi_i: np.ndarray, psi_j: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per pair: whether it is constrained, and ``(c, b)`` of ``c + b u >= 0``.

    ``dx, dy, dz`` is the perceived offset of UAV j from UAV i (m), ``psi_i, psi_j`` their
    headings.
    """
    L, r_lo, r_hi = ft.param("turn_radius"), ft.param("r_lo"), ft.param("r_hi")
    err, gamma = ft.param("error"), ft.param("gamma")
    mode, s = int(ft.param("mode")), ft.param("s")
    rho = np.hypot(dx, dy)
    r = rho / L
    near = (r < r_hi) & (np.abs(dz) <= ft.param("dz_limit"))
    los = np.arctan2(dy, dx)
    a1 = wrap(psi_i - los)
    a2 = wrap(psi_j - los)
    # the relative headings' sines and cosines from the headings' and the LOS's (the kernel
    # has the headings' at hand): cos(psi - los) = cos psi cos los + sin psi sin los
    with np.errstate(invalid="ignore", divide="ignore"):
        c_los, s_los = dx / rho, dy / rho
    c1, s1 = np.cos(psi_i), np.sin(psi_i)
    c2, s2 = np.cos(psi_j), np.sin(psi_j)
    cos1, sin1 = c1 * c_los + s1 * s_los, s1 * c_los - c1 * s_los
    cos2, sin2 = c2 * c_los + s2 * s_los, s2 * c_los - c2 * s_los
    v = interpolate(ft.table, r_lo, r_hi, r, a1, a2)
    h = v[0] - err
    active = near & (rho > 0.0)  # coincident UAVs: no line of sight, no constraint
    r_dot, los_dot = encounter_drift()(np.maximum(r, r_lo), sin1, cos1, sin2, cos2, s)
    drift = v[1] * r_dot - (v[2] + v[3]) * los_dot
    if mode == MODE_CODES["cooperative"]:
        c = 0.5 * (drift + gamma * h)
    elif mode == MODE_CODES["adversarial"]:
        c = drift - np.abs(v[3]) / s + gamma * h
    else:
        c = drift + gamma * h
    return active, c, v[2]


def solve_turn(u_r: float, c: np.ndarray, b: np.ndarray) -> float:
    """The turn closest to ``u_r`` with ``c + b u >= 0`` for every row and ``|u| <= 1``; where
    none is, the ``u`` that maximises ``min(c + b u)`` (bisection, :data:`BISECTIONS`)."""
    lo, hi = -1.0, 1.0
    feasible = True
    for ck, bk in zip(c, b, strict=True):
        if bk > 0.0:
            lo = max(lo, -ck / bk)
        elif bk < 0.0:
            hi = min(hi, -ck / bk)
        elif ck < 0.0:
            feasible = False
    if feasible and lo <= hi:
        return min(max(u_r, lo), hi)
    lo, hi = -1.0, 1.0
    for _ in range(BISECTIONS):
        mid = 0.5 * (lo + hi)
        k = int(np.argmin(c + b * mid))
        if b[k] > 0.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def filter_commands(ft: FilterTable, eta_H: np.ndarray, I: np.ndarray, J: np.ndarray,
                    D: np.ndarray, psi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The filtered ``eta_H`` of every UAV and whether the filter changed it.

    ``I, J, D`` are the sensed pairs (UAV ``I`` senses ``J`` at the perceived offset ``D``,
    shape ``(3, K)``), in ascending ``(I, J)``; ``psi`` the headings.
    """
    eta_max = ft.param("eta_H_max")
    active, c, b = pair_constraints(ft, D[0], D[1], D[2], psi[I], psi[J])
    out = eta_H.copy()
    changed = np.zeros(eta_H.shape, dtype=bool)
    keep = np.nonzero(active)[0]
    if keep.size == 0:
        return out, changed
    Ia, ca, ba = I[keep], c[keep], b[keep]
    starts = np.flatnonzero(np.r_[True, Ia[1:] != Ia[:-1]])
    ends = np.r_[starts[1:], Ia.size]
    for s0, s1 in zip(starts, ends, strict=True):
        i = int(Ia[s0])
        u_r = eta_H[i] / eta_max
        u = solve_turn(u_r, ca[s0:s1], ba[s0:s1])
        if u != u_r:
            out[i] = u * eta_max
            changed[i] = True
    return out, changed


__all__ = ["BISECTIONS", "FILTER_PARAMS", "MODE_CODES", "FilterTable",
           "encounter_filter_table", "filter_commands", "filter_radius", "filter_table",
           "interpolate", "pair_constraints", "solve_turn"]
