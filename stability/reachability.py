"""The pairwise unsafe set by Hamilton-Jacobi reachability, and its value tables.

The encounter of two UAVs (:mod:`swarmstab.derivations.encounter`, nondimensional, in the
paper's relative coordinates ``(r, delta_psi_1, delta_psi_2)``) is solved on a grid by
``hj_reachability`` (JAX, CPU): the backward reachable tube of the collision set
``r <= r_c``, the states from which UAV 2 can bring the pair into collision whatever UAV 1
does (``adversarial``), from which UAV 1 cannot avoid a UAV 2 that holds its course
(``non-cooperative``), or from which the two cannot avoid each other when both steer to
avoid (``cooperative``). Its value ``h`` is negative inside the tube and about the distance
(in turn radii) to it outside.

* Time: the tube is grown in steps of :data:`TIME_STEP` until a step moves the value near its
  zero level by less than :data:`TIME_TOL` (the tube has stopped growing); the time is
  reported.
* Grid: the range axis runs from ``r_c / 2`` to ``r_hi`` (:func:`range_bounds`; a tube that
  reaches its outer end is refused); both angles are periodic. :func:`unsafe_set` solves three
  grids (:data:`REFINEMENT` apart), reports each figure on each with its observed order, and a
  Richardson bound of the finest grid's error, which the safety filter adds to its margin.
* Store: value tables are kept in the user cache (``<cache>/reachability/<version>/``), keyed
  like the derivation store by a hash of this module and the derivation version; the
  simulator reads them without JAX.

Examples
--------
>>> from swarmstab.stability.reachability import EncounterParams
>>> p = EncounterParams(V=20.0, eta_H_max=4.905, R_c=10.0)
>>> round(p.turn_radius, 2), round(p.r_c, 4)
(81.55, 0.1226)
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import math
import os
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import brentq

from swarmstab.derivations.errors import CheckFailedError, InputError
from swarmstab.derivations.store import derivation_version
from swarmstab.support.checks import check_choice, check_integer, check_number

#: The three encounter modes (see the module docstring).
MODES = ("cooperative", "non-cooperative", "adversarial")
#: ``hj_reachability``'s accuracy settings (``SolverSettings.with_accuracy``).
ACCURACIES = ("low", "medium", "high", "very_high")
DEFAULT_ACCURACY = "very_high"
#: Nodes along each heading axis of the default (finest) grid.
DEFAULT_GRID = 48
#: Span of the range axis (turn radii) that gets as many nodes as a heading axis: the range
#: spacing is the same in every mode, and a longer axis gets more nodes (:func:`range_nodes`).
RANGE_UNIT = 1.4
#: The coarsest grid must have at least this many range cells across the collision circle
#: (its diameter ``2 r_c``).
MIN_CELLS_ACROSS = 2.5
#: Spacing ratio of the three grids of the convergence study.
REFINEMENT = 1.5
#: Growth step of the tube (nondimensional time, ``V / eta_H_max``), its stopping tolerance
#: (largest change in one step of the value near its zero level, within :data:`BAND_CELLS`
#: range cells of it, in turn radii) and limit. Far from the zero level the value keeps
#: creeping (the solver's numerical dissipation) long after the tube has stopped growing.
TIME_STEP = 0.25
TIME_TOL = 1e-3
BAND_CELLS = 3.0
MAX_TIME = 12.0
#: The tube may come no closer than this fraction of the range axis to its outer end.
EDGE_FRACTION = 0.1


@dataclass(frozen=True, kw_only=True)
class EncounterParams:
    """Dimensional parameters of an encounter.

    Parameters
    ----------
    V
        Speed of UAV 1 (m/s).
    eta_H_max
        Load-factor limit of the horizontal acceleration of both UAVs (m/s^2).
    R_c
        Collision radius (m).
    V2
        Speed of UAV 2 (m/s); ``None`` means ``V``.
    """

    V: float
    eta_H_max: float
    R_c: float
    V2: float | None = None

    def __post_init__(self) -> None:
        check_number("speed", self.V, "speed")
        check_number("eta_max", self.eta_H_max, "acceleration")
        check_number("radius", self.R_c, "range")
        if self.V2 is not None:
            check_number("speed2", self.V2, "speed")
        s = self.s
        if not 0.25 <= s <= 4.0:
            raise InputError(f"speed ratio V2/V must be within [0.25, 4], got {s:g}")
        if not 1e-3 <= self.r_c <= 2.0:
            raise InputError(f"radius = {self.R_c:g} m is {self.r_c:.3g} turn radii "
                             f"(V^2/eta_max = {self.turn_radius:.4g} m); it must be within "
                             f"[0.001, 2] turn radii")

    @property
    def turn_radius(self) -> float:
        """``L = V^2 / eta_H_max`` (m): the unit of length."""
        return self.V**2 / self.eta_H_max

    @property
    def time_unit(self) -> float:
        """``T = V / eta_H_max`` (s): the unit of time."""
        return self.V / self.eta_H_max

    @property
    def r_c(self) -> float:
        """Nondimensional collision radius ``R_c eta_H_max / V^2``."""
        return self.R_c / self.turn_radius

    @property
    def s(self) -> float:
        """Speed ratio ``V_2 / V_1``."""
        return 1.0 if self.V2 is None else self.V2 / self.V


# --- the grid ---------------------------------------------------------------------------------
def range_bounds(r_c: float, s: float, mode: str) -> tuple[float, float]:
    """The range axis ``[r_c / 2, r_hi]`` (turn radii).

    ``r_hi`` is a multiple of a distance the tube reaches head-on: 1.5 times the exact
    cooperative head-on distance (:func:`exact_head_on`), 1.4 times the non-cooperative one,
    and for ``adversarial`` 1.3 times ``(2 + r_c)(1 + s)/2`` (at ``s = 1`` an adversary that
    mirrors UAV 1's turns about the perpendicular bisector catches it head-on from
    ``2 + r_c``). A tube that comes closer than :data:`EDGE_FRACTION` of the axis to ``r_hi``
    is refused (:func:`solve_table`).
    """
    if mode == "adversarial":
        reach = 1.3 * (2.0 + r_c) * (1.0 + s) / 2.0
    else:
        reach = (1.5 if mode == "cooperative" else 1.4) * exact_head_on(r_c, s, mode)
    return 0.5 * r_c, reach


def range_nodes(n: int, r_c: float, s: float, mode: str) -> int:
    """Nodes of the range axis on a grid of ``n`` heading nodes: ``n`` per
    :data:`RANGE_UNIT` turn radii of the axis, at least 8."""
    lo, hi = range_bounds(r_c, s, mode)
    return max(8, round(n * (hi - lo) / RANGE_UNIT))


def grid_sizes(n: int) -> tuple[int, int, int]:
    """The three grids of the convergence study: ``n`` and ``n / 1.5``, ``n / 1.5^2`` rounded
    to even node counts (so that the head-on headings 0 and pi are nodes)."""
    def even(x: float) -> int:
        return int(2 * round(x / 2))

    return even(n / REFINEMENT**2), even(n / REFINEMENT), n


def check_grid(n: Any, r_c: float, s: float, mode: str) -> int:
    """Validate a grid size: an even integer in [12, 160] whose coarsest grid has
    :data:`MIN_CELLS_ACROSS` range cells across the collision circle."""
    check_integer("grid", n)
    if n % 2 or not 12 <= n <= 160:
        raise InputError(f"grid must be an even number of nodes within [12, 160], got {n!r}")
    lo, hi = range_bounds(r_c, s, mode)
    coarse = grid_sizes(n)[0]
    across = 2.0 * r_c / ((hi - lo) / (range_nodes(coarse, r_c, s, mode) - 1))
    if across < MIN_CELLS_ACROSS:
        raise InputError(f"grid = {n} is too coarse for the collision radius: its coarsest grid "
                         f"({coarse} nodes) has {across:.2f} range cells across the collision "
                         f"circle (r_c = {r_c:.4g} turn radii); at least "
                         f"{MIN_CELLS_ACROSS:g} are needed (raise --grid or --radius)")
    return n


# --- value tables -----------------------------------------------------------------------------
@dataclass(frozen=True)
class ValueTable:
    """The converged value ``h`` of one mode on one grid (nondimensional).

    ``values[i, j, l]`` is ``h(r_i, a_j, a_l)`` with ``r`` on ``linspace(r_lo, r_hi, n_r)`` and
    both relative headings on ``-pi + 2 pi j / n_a`` (periodic). ``h <= 0`` is the tube.
    """

    mode: str
    r_c: float
    s: float
    accuracy: str
    r_lo: float
    r_hi: float
    values: np.ndarray
    horizon: float
    converged: bool
    solve_seconds: float
    cached: bool = False
    history: tuple[tuple[float, float], ...] = field(default=())

    @property
    def r_axis(self) -> np.ndarray:
        return np.linspace(self.r_lo, self.r_hi, self.values.shape[0])

    @property
    def angle_axis(self) -> np.ndarray:
        n = self.values.shape[1]
        return -math.pi + 2.0 * math.pi * np.arange(n) / n

    @property
    def n(self) -> int:
        return self.values.shape[1]

    @functools.cached_property
    def gradient(self) -> np.ndarray:
        """``(3, n_r, n_a, n_a)``: ``dh/dr``, ``dh/da1``, ``dh/da2`` by central differences
        (one-sided at the range axis's ends, periodic in the angles)."""
        v = self.values
        dr = (self.r_hi - self.r_lo) / (v.shape[0] - 1)
        da = 2.0 * math.pi / v.shape[1]
        g_r = np.gradient(v, dr, axis=0)
        g_1 = (np.roll(v, -1, axis=1) - np.roll(v, 1, axis=1)) / (2 * da)
        g_2 = (np.roll(v, -1, axis=2) - np.roll(v, 1, axis=2)) / (2 * da)
        return np.stack([g_r, g_1, g_2])

    def packed(self) -> np.ndarray:
        """``(n_r, n_a, n_a, 4)`` float32: the value and its gradient at each node, together
        (one lookup of the filter reads 8 nodes of 16 bytes, not 32 scattered numbers)."""
        both = np.concatenate([self.values[None], self.gradient])
        return np.ascontiguousarray(np.moveaxis(both, 0, -1), dtype=np.float32)

    def head_on(self) -> float:
        """Smallest range (turn radii) from which a head-on pair (``delta_psi_1 = 0``,
        ``delta_psi_2 = pi``) avoids collision: the outermost zero of ``h`` on that line."""
        j0 = self.n // 2  # angle 0
        return _outer_zero(self.r_axis, self.values[:, j0, 0])  # angle -pi = pi

    def guaranteed_range(self) -> float:
        """The largest range (turn radii) of any state in the tube: from beyond it, UAV 1 can
        always avoid (in this mode)."""
        r = self.r_axis
        cols = self.values.reshape(self.values.shape[0], -1)
        inside = cols <= 0
        if not inside.any():
            return float("nan")
        best = 0.0
        for c in np.nonzero(inside.any(axis=0))[0]:
            best = max(best, _outer_zero(r, cols[:, c]))
        return best

    def unsafe_fraction(self) -> float:
        """Fraction of the grid's states inside the tube."""
        return float(np.mean(self.values <= 0))


def _outer_zero(r: np.ndarray, col: np.ndarray) -> float:
    """The largest ``r`` where the linear interpolant of ``col`` crosses zero from below."""
    inside = np.nonzero(col <= 0)[0]
    if inside.size == 0:
        return float("nan")
    i = inside[-1]
    if i == col.size - 1:
        return float(r[-1])
    a, b = col[i], col[i + 1]
    return float(r[i] + (r[i + 1] - r[i]) * (-a) / (b - a))


# --- the solver (JAX) -------------------------------------------------------------------------
def _require_solver() -> Any:
    try:
        import hj_reachability as hj
    except ImportError:
        raise InputError("the reachability solver needs hj-reachability and JAX, which are not "
                         "installed: pip install 'swarmstab[safety]'") from None
    return hj


@functools.lru_cache(maxsize=8)
def encounter_dynamics(mode: str, s: float) -> Any:
    """The derived encounter as an ``hj_reachability`` control- and disturbance-affine system.

    UAV 1's turn ``u_1`` is the control (it maximises ``h``) in every mode; UAV 2's ``u_2`` is a
    second control in ``cooperative``, the disturbance (minimising ``h``) in ``adversarial``,
    and zero in ``non-cooperative``. Drift and control directions are the lambdified
    :func:`swarmstab.derivations.encounter.derive_encounter` (no equation is typed here).
    """
    hj = _require_solver()
    import jax.numpy as jnp

    from swarmstab.stability.compiled import encounter_jax

    drift_fn, control_fn = encounter_jax()
    both = mode == "cooperative"
    lo = [-1.0, -1.0] if both else [-1.0]
    d_bound = 1.0 if mode == "adversarial" else 0.0

    class Encounter(hj.ControlAndDisturbanceAffineDynamics):  # type: ignore[name-defined]
        def __init__(self) -> None:
            super().__init__("max", "min",
                             hj.sets.Box(jnp.array(lo), -jnp.array(lo)),
                             hj.sets.Box(jnp.array([-d_bound]), jnp.array([d_bound])))

        def open_loop_dynamics(self, state: Any, time: Any) -> Any:
            return jnp.stack(drift_fn(state, s))

        def _columns(self, state: Any) -> Any:
            rows = control_fn(state, s)
            return jnp.array([[float(v) for v in row] for row in rows])

        def control_jacobian(self, state: Any, time: Any) -> Any:
            g = self._columns(state)
            return g if both else g[:, :1]

        def disturbance_jacobian(self, state: Any, time: Any) -> Any:
            return self._columns(state)[:, 1:2]

    return Encounter()


def solve_table(r_c: float, mode: str, s: float = 1.0, n: int = DEFAULT_GRID,
                accuracy: str = DEFAULT_ACCURACY,
                progress: Callable[[str], None] | None = None) -> ValueTable:
    """Solve the tube of one mode on an ``n``-node grid until it stops growing (needs JAX)."""
    hj = _require_solver()
    import jax.numpy as jnp

    check_choice("mode", mode, MODES)
    check_choice("accuracy", accuracy, ACCURACIES)
    r_lo, r_hi = range_bounds(r_c, s, mode)
    t0 = time.perf_counter()
    n_r = range_nodes(n, r_c, s, mode)
    grid = hj.Grid.from_lattice_parameters_and_boundary_conditions(
        hj.sets.Box(np.array([r_lo, -math.pi, -math.pi]), np.array([r_hi, math.pi, math.pi])),
        (n_r, n, n), periodic_dims=(1, 2))
    settings = hj.SolverSettings.with_accuracy(
        accuracy, hamiltonian_postprocessor=hj.solver.backwards_reachable_tube)
    dynamics = encounter_dynamics(mode, float(s))
    values = grid.states[..., 0] - r_c
    band = BAND_CELLS * (r_hi - r_lo) / (n_r - 1)
    t, converged, history = 0.0, False, []
    while -t < MAX_TIME:
        new = hj.step(settings, dynamics, grid, t, values, t - TIME_STEP, progress_bar=False)
        near = jnp.minimum(jnp.abs(new), jnp.abs(values)) < band
        change = float(jnp.max(jnp.where(near, jnp.abs(new - values), 0.0)))
        values, t = new, t - TIME_STEP
        history.append((-t, change))
        if progress is not None:
            progress(f"{mode} n={n}: t = {-t:.2f}, largest change {change:.2e}")
        if change < TIME_TOL:
            converged = True
            break
    table = ValueTable(mode=mode, r_c=r_c, s=s, accuracy=accuracy, r_lo=r_lo, r_hi=r_hi,
                       values=np.asarray(values, dtype=np.float64), horizon=-t,
                       converged=converged, solve_seconds=time.perf_counter() - t0,
                       history=tuple(history))
    extent = table.guaranteed_range()
    if math.isfinite(extent) and extent > r_hi - EDGE_FRACTION * (r_hi - r_lo):
        raise CheckFailedError(f"the {mode} tube reaches {extent:.3f} turn radii, within "
                               f"{EDGE_FRACTION:g} of the grid's end {r_hi:.3f}: the range "
                               f"axis is too short")
    return table


# --- the store --------------------------------------------------------------------------------
def store_dir() -> Path:
    """Directory of the value tables: ``$SWARMSTAB_TABLE_DIR`` if set, else ``reachability/``
    under the derivation store's root (``$SWARMSTAB_CACHE_DIR`` or the user cache directory),
    in a folder named by the key.

    The key is a hash of this module and the derivation version, not of the solver's version,
    so that a simulator without JAX reads the tables written where JAX was installed.
    """
    root = os.environ.get("SWARMSTAB_TABLE_DIR")
    if not root:
        cache = os.environ.get("SWARMSTAB_CACHE_DIR")
        if not cache:
            import platformdirs

            cache = platformdirs.user_cache_dir("swarmstab", appauthor=False)
        root = str(Path(cache) / "reachability")
    h = hashlib.sha256(Path(__file__).read_bytes())
    h.update(derivation_version().encode())
    return Path(root) / h.hexdigest()[:16]


def _entry(r_c: float, mode: str, s: float, n: int, accuracy: str) -> Path:
    key = repr((round(r_c, 12), mode, round(s, 12), n, accuracy))
    digest = hashlib.sha256(key.encode()).hexdigest()[:12]
    return store_dir() / f"{mode}-n{n}-{digest}.npz"


def _save(path: Path, table: ValueTable) -> None:
    with contextlib.suppress(OSError):
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=".npz")
        try:
            with os.fdopen(fd, "wb") as fh:
                np.savez(fh, values=table.values, r_lo=table.r_lo, r_hi=table.r_hi,
                         horizon=table.horizon, converged=table.converged,
                         solve_seconds=table.solve_seconds, r_c=table.r_c, s=table.s,
                         history=np.array(table.history).reshape(-1, 2))
            os.replace(tmp, path)
        finally:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)


def _load(path: Path, mode: str, accuracy: str) -> ValueTable | None:
    try:
        with np.load(path) as z:
            return ValueTable(mode=mode, r_c=float(z["r_c"]), s=float(z["s"]),
                              accuracy=accuracy, r_lo=float(z["r_lo"]), r_hi=float(z["r_hi"]),
                              values=np.array(z["values"], dtype=np.float64),
                              horizon=float(z["horizon"]), converged=bool(z["converged"]),
                              solve_seconds=float(z["solve_seconds"]), cached=True,
                              history=tuple(map(tuple, z["history"])))
    except (OSError, KeyError, ValueError, EOFError):
        return None  # absent or damaged: solved again


def value_table(r_c: float, mode: str, s: float = 1.0, n: int = DEFAULT_GRID,
                accuracy: str = DEFAULT_ACCURACY,
                progress: Callable[[str], None] | None = None) -> ValueTable:
    """The value table of one mode and grid: read from the store, else solved and stored."""
    path = _entry(r_c, mode, s, n, accuracy)
    found = _load(path, mode, accuracy)
    if found is not None and found.values.shape == (range_nodes(n, r_c, s, mode), n, n):
        return found
    table = solve_table(r_c, mode, s, n, accuracy, progress)
    _save(path, table)
    return table


# --- the unsafe set with its convergence study --------------------------------------------------
@dataclass(frozen=True)
class Figure:
    """One reported figure on the three grids, its observed order and error bound (turn
    radii)."""

    name: str
    values: tuple[float, float, float]
    order: float | None
    error_bound: float

    def as_dict(self, scale: float) -> dict[str, Any]:
        return {"values_m": [v * scale for v in self.values], "observed_order": self.order,
                "error_bound_m": self.error_bound * scale}


def observed_order(f: tuple[float, float, float], h: tuple[float, float, float]
                   ) -> tuple[float | None, float]:
    """Observed order ``p`` of a figure on grids of spacings ``h`` (coarse to fine) and the
    Richardson bound of the finest value's error, ``|f_2 - f_3| / ((h_2/h_3)^p - 1)``.

    The order solves ``(f_1 - f_2)/(f_2 - f_3) = (h_1^p - h_2^p)/(h_2^p - h_3^p)``; where the
    differences do not shrink monotonically there is no order (``None``) and the bound is the
    larger of the two differences.
    """
    d12, d23 = f[0] - f[1], f[1] - f[2]
    if d23 == 0.0:
        return None, abs(d12)
    ratio = d12 / d23
    if ratio <= 0 or abs(d12) <= abs(d23):
        return None, max(abs(d12), abs(d23))

    def gap(p: float) -> float:
        return (h[0]**p - h[1]**p) / (h[1]**p - h[2]**p) - ratio

    try:
        p = brentq(gap, 0.05, 12.0)
    except ValueError:
        return None, max(abs(d12), abs(d23))
    return p, abs(d23) / ((h[1] / h[2])**p - 1.0)


@dataclass(frozen=True)
class UnsafeSetResult:
    """The unsafe set of one mode and its figures (made by :func:`unsafe_set`).

    Parameters
    ----------
    params
        The encounter.
    mode
        Its mode.
    tables
        The value tables on the three grids, coarsest first.
    figures
        ``head_on_distance`` and ``guaranteed_range`` on the three grids, with their observed
        orders and error bounds (turn radii).
    exact_head_on
        The closed-form head-on distance (turn radii), or ``None`` (adversarial).
    """

    params: EncounterParams
    mode: str
    tables: tuple[ValueTable, ValueTable, ValueTable]
    figures: dict[str, Figure]
    exact_head_on: float | None

    @property
    def table(self) -> ValueTable:
        """The finest grid's table (the one the filter uses)."""
        return self.tables[-1]

    @property
    def error_bound(self) -> float:
        """The larger error bound of the two figures (turn radii): the grid's error of the
        zero level of ``h``, which the filter adds to its margin."""
        return max(f.error_bound for f in self.figures.values())

    def as_dict(self) -> dict[str, Any]:
        """The JSON of ``swarmstab safety``.

        Returns
        -------
        dict
            Distances in metres (the head-on distance, exact and on the grids, the guaranteed
            range, the error bound), the grids and their convergence.
        """
        L = self.params.turn_radius
        return {
            "mode": self.mode,
            "V": self.params.V, "eta_max": self.params.eta_H_max, "radius": self.params.R_c,
            "speed_ratio": self.params.s,
            "turn_radius": L,
            "head_on_distance": self.figures["head_on_distance"].values[-1] * L,
            "head_on_exact": None if self.exact_head_on is None else self.exact_head_on * L,
            "guaranteed_range": self.figures["guaranteed_range"].values[-1] * L,
            "error_bound": self.error_bound * L,
            "tube_time": self.table.horizon * self.params.time_unit,
            "tube_converged": all(t.converged for t in self.tables),
            "grid": [list(t.values.shape) for t in self.tables],
            "range_axis_m": [self.table.r_lo * L, self.table.r_hi * L],
            "accuracy": self.table.accuracy,
            "convergence": {k: f.as_dict(L) for k, f in self.figures.items()},
            "solve_seconds": sum(t.solve_seconds for t in self.tables if not t.cached),
            "cached": all(t.cached for t in self.tables),
        }


def unsafe_set(params: EncounterParams, mode: str = "cooperative", n: int = DEFAULT_GRID,
               accuracy: str = DEFAULT_ACCURACY,
               progress: Callable[[str], None] | None = None) -> UnsafeSetResult:
    """The unsafe set of an encounter by Hamilton-Jacobi reachability, on three grids.

    Parameters
    ----------
    params
        Speeds, load-factor limit and collision radius.
    mode
        ``cooperative`` (both UAVs steer to avoid), ``non-cooperative`` (UAV 2 holds its
        course) or ``adversarial`` (UAV 2 steers to collide).
    n
        Nodes of the finest grid per axis (:func:`grid_sizes` gives the three).
    accuracy
        The solver's accuracy (:data:`ACCURACIES`).
    progress
        Called with a line of text as each value table is solved or loaded.

    Returns
    -------
    UnsafeSetResult
        The value tables, the head-on distance and the guaranteed range with their observed
        orders and error bounds, and the exact head-on distance where it exists.
    """
    check_choice("mode", mode, MODES)
    check_choice("accuracy", accuracy, ACCURACIES)
    check_grid(n, params.r_c, params.s, mode)
    sizes = grid_sizes(n)
    tables = tuple(value_table(params.r_c, mode, params.s, m, accuracy, progress)
                   for m in sizes)
    spacing = tuple(2 * math.pi / m for m in sizes)
    figures = {}
    for name, get in (("head_on_distance", ValueTable.head_on),
                      ("guaranteed_range", ValueTable.guaranteed_range)):
        vals = tuple(get(t) for t in tables)
        order, bound = observed_order(vals, spacing)  # type: ignore[arg-type]
        figures[name] = Figure(name, vals, order, bound)  # type: ignore[arg-type]
    exact = None
    if mode in ("cooperative", "non-cooperative"):
        exact = exact_head_on(params.r_c, params.s, mode)
    return UnsafeSetResult(params, mode, tables, figures, exact)  # type: ignore[arg-type]


#: Relative headings ``psi_2 - psi_1`` (deg) of the slices of :func:`unsafe_slices`.
SLICE_HEADINGS = (180.0, 135.0, 90.0, 0.0)


def unsafe_slices(result: UnsafeSetResult, headings_deg: tuple[float, ...] = SLICE_HEADINGS,
                  size: int = 241) -> list[dict[str, Any]]:
    """The boundary of the unsafe set in UAV 1's body frame (x along its heading, y to its
    left, metres): where UAV 2 may be for the pair to be unable to avoid collision.

    Parameters
    ----------
    result
        An unsafe set (:func:`unsafe_set`).
    headings_deg
        The relative headings ``psi_2 - psi_1`` (deg) of the slices.
    size
        Points per axis of the slices' sampling grid.

    Returns
    -------
    list of dict
        One slice per heading: ``heading_deg`` and ``lines``, the zero level of ``h`` (finest
        grid, trilinear) as polylines of points rounded to 1 cm.
    """
    import contourpy

    from swarmstab.stability.safety import interpolate  # the filter's own lookup

    tab = result.table
    L = result.params.turn_radius
    packed = tab.packed()
    extent = tab.r_hi * L
    xs = np.linspace(-extent, extent, size)
    X, Y = np.meshgrid(xs, xs)
    R = np.hypot(X, Y) / L
    bearing = np.arctan2(Y, X)
    out = []
    for rel in headings_deg:
        a1 = math.pi - np.remainder(math.pi + bearing, 2 * math.pi)
        a2 = math.pi - np.remainder(math.pi - (math.radians(rel) - bearing), 2 * math.pi)
        h = interpolate(packed, tab.r_lo, tab.r_hi, R.ravel(), a1.ravel(), a2.ravel())[0]
        h = np.where(R.ravel() <= tab.r_hi, h, 1.0).reshape(R.shape)
        lines: Any = contourpy.contour_generator(xs, xs, h).lines(0.0)
        out.append({"heading_deg": rel, "lines": [np.round(seg, 2).tolist() for seg in lines]})
    return out


# --- exact head-on distances ----------------------------------------------------------------------
def head_on_gap(d: float, r_c: float, s: float, mode: str) -> float:
    """Closest approach minus ``r_c`` of a head-on pair started ``d`` apart, UAV 1 turning at
    the limit at once and UAV 2 holding its course (``non-cooperative``) or turning at the
    limit the mirror way (``cooperative``); nondimensional.

    UAV 1 turns on a circle of radius 1, UAV 2 (speed ``s``, turn rate ``1/s``) on one of
    radius ``s^2``. The closest approach is the minimum over the time of the first pass, taken
    on a fine sample refined by a bounded scalar minimisation.
    """
    from scipy.optimize import minimize_scalar

    def dist(t: float) -> float:
        x1, y1 = math.sin(t), 1.0 - math.cos(t)
        if mode == "cooperative":
            w = 1.0 / s
            x2, y2 = d - s * math.sin(w * t) / w, -(1.0 - math.cos(w * t)) * s / w
        else:
            x2, y2 = d - s * t, 0.0
        return math.hypot(x2 - x1, y2 - y1)

    horizon = math.pi  # half a turn: after it UAV 1 flies away from the meeting point
    ts = np.linspace(0.0, horizon, 2001)
    ds = np.array([dist(t) for t in ts])
    i = int(np.argmin(ds))
    lo, hi = ts[max(i - 1, 0)], ts[min(i + 1, ts.size - 1)]
    best = minimize_scalar(dist, bounds=(lo, hi), method="bounded",
                           options={"xatol": 1e-12})
    return min(float(best.fun), float(ds[i])) - r_c


@functools.lru_cache(maxsize=64)
def exact_head_on(r_c: float, s: float, mode: str) -> float:
    """The smallest head-on distance from which the pair avoids collision when UAV 1 (and in
    ``cooperative`` UAV 2) turns at the limit at once: the root of :func:`head_on_gap` in
    ``d``.

    Parameters
    ----------
    r_c
        Collision radius, in turn radii (:attr:`EncounterParams.r_c`).
    s
        Speed ratio ``V_2 / V_1``.
    mode
        ``cooperative`` or ``non-cooperative`` (the adversarial pair has no closed form).

    Returns
    -------
    float
        The distance, in turn radii.
    """
    return float(brentq(lambda d: head_on_gap(d, r_c, s, mode), r_c, r_c + 4.0 * (1 + s),
                        xtol=1e-12))


__all__ = ["ACCURACIES", "DEFAULT_ACCURACY", "DEFAULT_GRID", "MODES", "SLICE_HEADINGS",
           "EncounterParams",
           "Figure", "UnsafeSetResult", "ValueTable", "check_grid", "encounter_dynamics",
           "exact_head_on", "grid_sizes", "head_on_gap", "observed_order", "range_bounds",
           "solve_table", "store_dir", "unsafe_set", "unsafe_slices", "value_table"]
