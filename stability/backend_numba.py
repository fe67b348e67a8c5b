"""The compiled backend: the numba kernel of :mod:`swarmstab.stability.kernel` behind the
driver, with the same interface as :class:`~swarmstab.stability.backend_numpy.NumpyBackend`.

The kernel runs the time loop between two recorded frames in one call. It writes the contacts
of each step into a buffer sized for a few per UAV, and the cell list's candidates into one of
:attr:`CompiledBackend.cand_size` slots that it allocates in each call; a step with more
contacts, or a cell list larger than its buffer, makes the backend ask for more and repeat the
interval from the saved state, so no contact and no candidate is ever dropped.

A swarm on the cell list is kept in cell order: before each call the UAVs of every run are
sorted by the cell they are in (:meth:`CompiledBackend._reorder`), so that the neighbours a UAV
reads, and the next UAV's, are near in memory (at N = 1e5 the records do not fit the cache).
The kernel keeps the reference's order where it matters (its sums run in ascending batch index,
the random draw's labels and the contact keys are batch indices), so the order changes no
number; :attr:`CompiledBackend.X` is in batch order.
"""

from __future__ import annotations

import math
import time

import numpy as np

from swarmstab.derivations.errors import CheckFailedError
from swarmstab.stability import kernel
from swarmstab.stability.avoidance import turn_rows
from swarmstab.stability.metrics import CollisionTracker
from swarmstab.stability.neighbours import uses_kdtree
from swarmstab.stability.scenario import Scenario
from swarmstab.stability.swarm import layout_of, rules_in_use, weight_vectors

#: Batches of at least this many UAVs run the threaded kernel; smaller ones the serial one
#: (thread start-up per stage would cost more than it saves).
PARALLEL_MIN_UAVS = 500
#: Seconds spent in the first kernel call of this process (compilation or cache load).
FIRST_CALL_SECONDS: dict[str, float] = {}


#: Candidate slots per UAV that the cell list's buffer starts with (the bench's swarms, at
#: about 12 neighbours within rho, need up to 16 in their most crowded part of
#: :data:`~swarmstab.stability.kernel.CHUNK` UAVs); a list that does not fit makes the backend
#: ask for 1.25 times the need and repeat the interval.
CANDIDATES_PER_UAV = 24
#: Steps a cell list serves without noise (its skin covers the motion of that many steps;
#: with noise the list is rebuilt every step, as the perceived offsets change).
CELL_LIST_REUSE = 5


def parameters(sc: Scenario, runs: int, n_uavs: int, dense: bool) -> tuple[np.ndarray,
                                                                         np.ndarray]:
    """``prm`` and ``iprm`` of the kernel (:data:`swarmstab.stability.kernel.PRM`, ``IPRM``).

    A slot named after a scenario field holds that field (a choice field as its code,
    :func:`swarmstab.stability.kernel.code`); the others are derived here."""
    reuse = CELL_LIST_REUSE if sc.sigma == 0 else 1
    derived = {
        "rho_col": sc.collision_range, "rho_exp": sc.expansion_range,
        "theta_max": math.radians(sc.theta_max_deg), "skin": 2.0 * sc.V * sc.dt * reuse + 1e-9,
    }
    counts = {"vertical": 1 if sc.dims == 3 else 0, "N": n_uavs, "dense": 1 if dense else 0,
              "B": runs, "reuse": reuse}
    floats = [float(derived[n] if n in derived else getattr(sc, n)) for n in kernel.PRM]
    ints = [counts[n] if n in counts else kernel.code(n, getattr(sc, n)) for n in kernel.IPRM]
    return np.array(floats), np.array(ints, dtype=np.int64)


class CompiledBackend:
    """The batch's state in SoA arrays and the compiled kernel that advances it."""

    name = "compiled"

    def __init__(self, scenario: Scenario, X0: np.ndarray, runs: int,
                 tracker: CollisionTracker) -> None:
        lay = layout_of(scenario)
        self.sc, self.B, self.N = scenario, runs, lay.n
        self.M = runs * lay.n
        self.tracker = tracker
        self.S = np.ascontiguousarray(np.asarray(X0, float).T)  # (5, M)
        self.psi_ref = self.S[3].copy()
        self.theta_ref = self.S[4].copy()
        self.engaged = np.zeros(self.M, dtype=np.bool_)
        self.group = np.ascontiguousarray(np.tile(lay.group, runs).astype(np.int64))
        self.home = np.ascontiguousarray(np.tile(lay.home, (runs, 1)).T)
        self.dense = not uses_kdtree(lay.n, scenario.neighbour_search, scenario.dense_limit)
        self.prm, self.iprm = parameters(scenario, runs, lay.n, self.dense)
        self.w_nom, self.w_alien = weight_vectors(scenario)
        self.used = rules_in_use(scenario, self.w_nom, self.w_alien)
        self.turn = np.ascontiguousarray(turn_rows(scenario.turn_table), dtype=np.float64)
        self.cap = max(8, 4 * lay.n)
        self.cand_size = 1 if self.dense else CANDIDATES_PER_UAV * self.M
        self.fn = kernel.advance_cells if not self.dense else (
            kernel.advance_parallel if self.M >= PARALLEL_MIN_UAVS else kernel.advance_serial)
        self.orig = np.arange(self.M, dtype=np.int64)  # batch index of the UAV at each position
        if scenario.safety == "hj":
            from swarmstab.stability.safety import filter_table

            ft = filter_table(scenario)
            self.stable, self.sprm = ft.table, ft.params
        else:  # one signature: a dummy table, never read
            self.stable = np.zeros((2, 1, 1, 4), dtype=np.float32)
            self.sprm = np.zeros(10)

    @property
    def X(self) -> np.ndarray:
        """The state as ``(M, 5)`` rows (x, y, z, psi, theta), in batch order (a copy)."""
        X = np.empty((self.M, 5))
        X[self.orig] = self.S.T
        return X

    def _reorder(self) -> None:
        """Cell list only: sort the UAVs of every run by their cell (side ``rho`` plus the
        skin; :func:`swarmstab.stability.kernel.cell_order`), carrying every per-UAV array and
        ``orig`` along."""
        if self.dense:
            return
        side = self.prm[kernel.PRM.index("rho")] + self.prm[kernel.PRM.index("skin")]
        perm = kernel.cell_order(self.S, self.B, self.N, side)
        if np.array_equal(perm, np.arange(self.M)):
            return  # nothing moved to another cell
        for name in ("S", "home", "psi_ref", "theta_ref", "engaged", "group", "orig"):
            # take: for the (5, M) state 7x faster than fancy indexing and a contiguous copy
            setattr(self, name, np.take(getattr(self, name), perm, axis=-1))

    def _call(self, noise: np.ndarray, keys: np.ndarray, contacts: np.ndarray,
              n_contacts: np.ndarray, overrides: np.ndarray) -> int:
        args = (self.S, self.psi_ref, self.theta_ref, self.engaged, self.group, self.orig,
                self.home, noise, keys, self.prm, self.iprm, self.w_nom, self.w_alien,
                self.used, self.turn, self.tracker.min_separation,
                self.tracker.min_between, contacts, n_contacts, self.cand_size,
                self.stable, self.sprm, overrides)
        variant = {kernel.advance_serial: "serial", kernel.advance_parallel: "parallel",
                   kernel.advance_cells: "cells"}[self.fn]
        if variant not in FIRST_CALL_SECONDS:
            start = time.perf_counter()
            out = int(self.fn(*args))
            FIRST_CALL_SECONDS[variant] = time.perf_counter() - start
            return out
        return int(self.fn(*args))

    def advance(self, step0: int, noise: np.ndarray | None, keys: np.ndarray) -> None:
        """Advance ``len(keys)`` steps (see :meth:`NumpyBackend.advance`)."""
        n = len(keys)
        self._reorder()
        eps = np.zeros((n, 3, 0)) if noise is None else \
            np.ascontiguousarray(np.transpose(noise, (0, 2, 1))[:, :, self.orig])
        keys = np.ascontiguousarray(keys, dtype=np.uint64)  # batch order: the kernel maps it
        saved = [a.copy() for a in (self.S, self.psi_ref, self.theta_ref, self.engaged,
                                    self.tracker.min_separation, self.tracker.min_between)]
        while True:
            contacts = np.empty((self.B, n, self.cap), dtype=np.int64)  # read below n_contacts
            n_contacts = np.zeros((self.B, n), dtype=np.int64)
            overrides = np.zeros(self.M, dtype=np.int64)  # per position: steps changed
            need = self._call(eps, keys, contacts, n_contacts, overrides)
            if need == kernel.NOT_FINITE:
                raise CheckFailedError(
                    f"compiled backend: a UAV's position is not finite within steps {step0} to "
                    f"{step0 + n} of scenario {self.sc.name!r}; the cell list cannot place it")
            overflow = int(n_contacts.max(initial=0)) > self.cap
            if need == 0 and not overflow:
                break
            if need > 0:
                self.cand_size = need + need // 4
            if overflow:
                self.cap = int(n_contacts.max())
            for a, b in zip((self.S, self.psi_ref, self.theta_ref, self.engaged,
                             self.tracker.min_separation, self.tracker.min_between), saved,
                            strict=True):
                a[...] = b
        self.tracker.record_overrides(overrides.reshape(self.B, self.N).sum(axis=1))
        width = int(n_contacts.max(initial=0))  # the buffer's columns in use
        kept = np.arange(width)[None, :] < n_contacts[:, :, None]  # (B, steps, width)
        for k in range(n):  # sorted: the kernel writes them in position order
            self.tracker.record_contacts(np.sort(contacts[:, k, :width][kept[:, k]]))


__all__ = ["CANDIDATES_PER_UAV", "FIRST_CALL_SECONDS", "PARALLEL_MIN_UAVS", "CompiledBackend",
           "parameters"]
