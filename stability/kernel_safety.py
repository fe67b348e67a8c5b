"""The safety filter in the compiled kernel: :mod:`swarmstab.stability.safety`, operation by
operation, for one UAV.

:func:`safety_turn` reads the same candidates as the rule evaluation (those within ``rho``, in
ascending batch index, the order of the NumPy path's pair lists), evaluates each pair's
constraint as :func:`swarmstab.stability.safety.pair_constraints` does (the trilinear table
of :func:`~swarmstab.stability.safety.interpolate`, the generated drift of
:mod:`swarmstab.stability.kernel_encounter`) and solves the turn as
:func:`~swarmstab.stability.safety.solve_turn`. The arc tangent and the planar norm are the
kernel's own (:mod:`swarmstab.stability.kernel_math`): the backends agree to rounding.

``sprm`` holds :data:`swarmstab.stability.safety.FILTER_PARAMS` in that order.

numba's on-disk cache of the kernel is keyed on :mod:`swarmstab.stability.kernel`'s source
file alone: after editing this module (inlined into the kernel), touch ``kernel.py`` so that
the kernel is compiled again (an install writes every file anew).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from swarmstab.stability.kernel_encounter import encounter_drift
from swarmstab.stability.kernel_math import atan2, hypot, wrap

PI = math.pi
TWO_PI = 2.0 * math.pi
#: Bisection halvings (:data:`swarmstab.stability.safety.BISECTIONS`).
BISECTIONS = 50


@njit(cache=True, inline="always", error_model="numpy")
def _lookup(table: np.ndarray, r_lo: float, r_hi: float, r: float, a1: float, a2: float,
            out: np.ndarray) -> None:
    """``out[0:4]``: the trilinear value and gradient of ``table`` (``(n_r, n_a, n_a, 4)``)
    at ``(r, a1, a2)``, the corners summed in the order of
    :func:`swarmstab.stability.safety.interpolate`."""
    n_r, n_a = table.shape[0], table.shape[1]
    dr = (r_hi - r_lo) / (n_r - 1)
    da = TWO_PI / n_a
    pr = (min(max(r, r_lo), r_hi) - r_lo) / dr
    i0 = min(int(pr), n_r - 2)  # pr >= 0: truncation is the floor
    wr = pr - i0
    p1 = (a1 + PI) / da
    p2 = (a2 + PI) / da
    f1 = math.floor(p1)
    f2 = math.floor(p2)
    w1 = p1 - f1
    w2 = p2 - f2
    j0 = int(f1) % n_a
    l0 = int(f2) % n_a
    j1 = (j0 + 1) % n_a
    l1 = (l0 + 1) % n_a
    for q in range(4):
        out[q] = 0.0
    for di in range(2):
        wi = wr if di == 1 else 1.0 - wr
        for dj in range(2):
            jj = j1 if dj == 1 else j0
            wj = w1 if dj == 1 else 1.0 - w1
            for dl in range(2):
                ll = l1 if dl == 1 else l0
                wl = w2 if dl == 1 else 1.0 - w2
                w = wi * wj * wl
                node = table[i0 + di, jj, ll]
                for q in range(4):
                    out[q] += w * node[q]


@njit(cache=True, error_model="numpy")
def safety_turn(i: int, eta_r: float, S: np.ndarray, cos_psi: float, sin_psi: float,
                nbr: np.ndarray, cand: np.ndarray, n_cand: int, cand_lo: int, rho: float,
                table: np.ndarray, sprm: np.ndarray, cons: np.ndarray,
                vals: np.ndarray) -> tuple[float, bool]:
    """``(eta_H, changed)`` of UAV ``i`` (heading's cosine and sine ``cos_psi``, ``sin_psi``):
    the filtered rules' command ``eta_r``.

    The candidates are those of :func:`swarmstab.stability.kernel.rule_commands` (``nbr[j]``:
    :data:`swarmstab.stability.kernel.RECORD`); ``cons`` is a ``(2, >= count)`` work array
    for the constraints, ``vals`` one of 4 for a lookup.
    """
    L, r_lo, r_hi = sprm[0], sprm[1], sprm[2]
    err, gamma = sprm[3], sprm[5]
    mode, s, dz_limit, eta_max = int(sprm[6]), sprm[7], sprm[8], sprm[9]
    px, py, pz, psi_i = S[0, i], S[1, i], S[2, i], S[3, i]
    dense = n_cand < 0
    count = -n_cand if dense else n_cand
    K = 0
    for c in range(count):
        j = cand_lo + c if dense else cand[cand_lo + c]
        if j == i:
            continue
        dx = nbr[j, 0] - px
        dy = nbr[j, 1] - py
        dh = hypot(dx, dy)
        r = dh / L
        if not r < r_hi:  # most candidates: beyond the table, no constraint
            continue
        dz = nbr[j, 2] - pz
        if not (abs(dz) <= dz_limit and dh > 0.0) or \
                math.sqrt(dx * dx + dy * dy + dz * dz) > rho:
            continue
        los = atan2(dy, dx)
        a1 = wrap(psi_i - los)
        a2 = wrap(nbr[j, 6] - los)
        _lookup(table, r_lo, r_hi, r, a1, a2, vals)
        h = vals[0] - err
        c_los, s_los = dx / dh, dy / dh
        c2, s2 = nbr[j, 3], nbr[j, 4]
        cos1, sin1 = cos_psi * c_los + sin_psi * s_los, sin_psi * c_los - cos_psi * s_los
        cos2, sin2 = c2 * c_los + s2 * s_los, s2 * c_los - c2 * s_los
        r_dot, los_dot = encounter_drift(max(r, r_lo), sin1, cos1, sin2, cos2, s)
        drift = vals[1] * r_dot - (vals[2] + vals[3]) * los_dot
        if mode == 0:
            cc = 0.5 * (drift + gamma * h)
        elif mode == 2:
            cc = drift - abs(vals[3]) / s + gamma * h
        else:
            cc = drift + gamma * h
        cons[0, K] = cc
        cons[1, K] = vals[2]
        K += 1
    if K == 0:
        return eta_r, False
    u_r = eta_r / eta_max
    lo, hi = -1.0, 1.0
    feasible = True
    for k in range(K):
        ck, bk = cons[0, k], cons[1, k]
        if bk > 0.0:
            lo = max(lo, -ck / bk)
        elif bk < 0.0:
            hi = min(hi, -ck / bk)
        elif ck < 0.0:
            feasible = False
    if feasible and lo <= hi:
        u = min(max(u_r, lo), hi)
    else:
        lo, hi = -1.0, 1.0
        for _ in range(BISECTIONS):
            mid = 0.5 * (lo + hi)
            best = np.inf
            slope = 0.0
            for k in range(K):
                g = cons[0, k] + cons[1, k] * mid
                if g < best:
                    best = g
                    slope = cons[1, k]
            if slope > 0.0:
                lo = mid
            else:
                hi = mid
        u = 0.5 * (lo + hi)
    if u != u_r:
        return u * eta_max, True
    return eta_r, False


__all__ = ["BISECTIONS", "safety_turn"]
